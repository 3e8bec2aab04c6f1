//! The numbers a figure prints next to its pictures: how much a tile varies across the slices
//! (plain duplication does not vary at all), and which clocks a scene's frames can show
//! without clamping.

/// The transverse variation of a height field in millimetres: for every mesh column (fixed
/// x), the standard deviation of the heights along z, averaged over the columns.
///
/// `heights` is row-major, one row per z (`rows × columns` values, in metres). A surface
/// that is the same 2D profile copied along z (plain duplication, F = 0) gives exactly 0.
pub fn transverse_variation_mm(heights: &[f64], columns: usize) -> f64 {
    let rows = heights.len().checked_div(columns).unwrap_or(0);
    if rows == 0 {
        return 0.0;
    }
    let column_sd = |n: usize| {
        // Deviations from the column's first height: exactly 0 for a copied profile, where the
        // mean of equal values need not round back to the value itself.
        let first = heights[n];
        let deviations = || heights.iter().skip(n).step_by(columns).take(rows).map(move |h| h - first);
        let mean = deviations().sum::<f64>() / rows as f64;
        (deviations().map(|d| (d - mean).powi(2)).sum::<f64>() / rows as f64).sqrt()
    };
    (0..columns).map(column_sd).sum::<f64>() / columns as f64 * 1000.0
}

/// The clocks (in noise rows) at which every slice's frame lies inside the stored frames for
/// a fluctuation up to `fluctuation`, so that no tile shows a clamped (repeated) end frame.
///
/// Slice frames are `floor((τ + F·N) · A + ½)` (SPEC §5) with `|N| ≤ 1` (the tables are
/// peak-normalised, SPEC §4), so τ must keep `(τ − F) · A ≥ 0` and `(τ + F) · A ≤ S − 1`.
/// `None` if no clock does (fewer than `2 F` noise rows of frames).
pub fn covered_clocks(frames: usize, speed: f64, fluctuation: f64) -> Option<(f64, f64)> {
    let last_row = frames.checked_sub(1)? as f64 / speed;
    let (first, last) = (fluctuation, last_row - fluctuation);
    (first <= last).then_some((first, last))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_copied_along_z_has_no_transverse_variation() {
        let profile = [0.10, 0.12, 0.15, 0.11];
        let copied: Vec<f64> = (0..8).flat_map(|_| profile).collect();
        assert_eq!(transverse_variation_mm(&copied, profile.len()), 0.0);
    }

    #[test]
    fn a_one_millimetre_square_wave_along_z_varies_by_half_a_millimetre() {
        // Rows alternate between +1 mm and 0: the standard deviation is 0.5 mm in every column.
        let field: Vec<f64> = (0..6).flat_map(|m| [0.001 * (m % 2) as f64; 3]).collect();
        assert!((transverse_variation_mm(&field, 3) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn covered_clocks_keep_every_offset_inside_the_frames() {
        // 801 frames at 200 per row: 4 rows; F = 0.5 leaves [0.5, 3.5].
        assert_eq!(covered_clocks(801, 200.0, 0.5), Some((0.5, 3.5)));
        // 288 frames at 400 per row are less than one row: no clock covers F = 0.5.
        assert_eq!(covered_clocks(288, 400.0, 0.5), None);
        assert_eq!(covered_clocks(0, 400.0, 0.0), None);
    }
}
