//! The water surface as the renderer sees it: a borrowed grid of heights, sampled bilinearly,
//! with normals from central differences. Finding where a ray meets it is `ray_march`'s job.

use super::error::{MAX_EXTENT_M, RenderError};
use super::vector::Vec3;

/// A height field in metres, row-major: `heights[m * columns + n]` is the absolute water
/// surface y at cell centre `((n + ½)·length_x/columns, (m + ½)·length_z/rows)`; x along the
/// wave, z transverse, y up. The tank spans `[0, length_x] × [0, length_z]`.
#[derive(Clone, Copy, Debug)]
pub struct HeightFieldView<'a> {
    /// Cells along x (≥ 1).
    pub columns: usize,
    /// Cells along z (≥ 1).
    pub rows: usize,
    /// Tank length along x, metres (> 0).
    pub length_x: f64,
    /// Tank width along z, metres (> 0).
    pub length_z: f64,
    /// `columns · rows` surface heights y, metres, row-major.
    pub heights: &'a [f64],
    /// Height of the still surface, metres (the camera aims at it).
    pub rest_level: f64,
    /// Tank bottom y, metres: refraction depth is `surface − floor`. Must lie below every height.
    pub floor: f64,
    /// Foam cover per cell, 0 (none) to 1 (white water), row-major like `heights`; `None`: no
    /// foam. The shader whitens and roughens the water by it (`WaterOptics::foam_color`).
    pub foam: Option<&'a [f64]>,
}

impl HeightFieldView<'_> {
    /// Check the view is consistent: at least one cell, `heights.len() == columns · rows`,
    /// positive finite lengths, finite heights, and a floor below the lowest height.
    ///
    /// The render functions panic with this message on an invalid view; call this first to
    /// turn bad input into an error before any work starts.
    pub fn validate(&self) -> Result<(), RenderError> {
        let invalid = |reason: String| Err(RenderError::InvalidHeightField { reason });
        if self.columns == 0 || self.rows == 0 {
            return invalid("it has no cells (columns and rows must both be at least 1)".into());
        }
        if self.columns.checked_mul(self.rows) != Some(self.heights.len()) {
            return invalid(format!(
                "heights.len() = {} is not columns × rows = {} × {}",
                self.heights.len(),
                self.columns,
                self.rows
            ));
        }
        let length = |length: f64| length > 0.0 && length <= MAX_EXTENT_M;
        if !length(self.length_x) || !length(self.length_z) {
            return invalid(format!(
                "length_x = {:e} m and length_z = {:e} m must be in (0, {MAX_EXTENT_M:e}] m",
                self.length_x, self.length_z
            ));
        }
        let level = |y: f64| y.abs() <= MAX_EXTENT_M;
        if !level(self.rest_level) || !level(self.floor) {
            return invalid(format!(
                "rest_level = {:e} m and floor = {:e} m must be within ±{MAX_EXTENT_M:e} m",
                self.rest_level, self.floor
            ));
        }
        let at = |i: usize| (i % self.columns, i / self.columns);
        if let Some((i, h)) = self.heights.iter().enumerate().find(|(_, h)| !level(**h)) {
            let (column, row) = at(i);
            return invalid(format!(
                "the height at column {column}, row {row} is {h:e} m: heights must be finite and within ±{MAX_EXTENT_M:e} m"
            ));
        }
        if let Some(foam) = self.foam {
            if foam.len() != self.heights.len() {
                return invalid(format!(
                    "foam.len() = {} is not columns × rows = {} × {}",
                    foam.len(),
                    self.columns,
                    self.rows
                ));
            }
            if let Some((i, f)) = foam.iter().enumerate().find(|(_, f)| !(0.0..=1.0).contains(*f)) {
                let (column, row) = at(i);
                return invalid(format!(
                    "the foam at column {column}, row {row} is {f}: foam must be in 0..=1"
                ));
            }
        }
        if let Some((i, h)) = self.heights.iter().enumerate().find(|(_, h)| **h <= self.floor) {
            let (column, row) = at(i);
            return invalid(format!(
                "the height at column {column}, row {row} is {h} m, at or below the floor {} m \
                 (the water would have no depth there)",
                self.floor
            ));
        }
        Ok(())
    }

    /// Cell size along x, metres.
    pub fn cell_x(&self) -> f64 {
        self.length_x / self.columns as f64
    }

    /// Cell size along z, metres.
    pub fn cell_z(&self) -> f64 {
        self.length_z / self.rows as f64
    }
}

/// A validated view with its per-frame constants: cell sizes and the surface slopes at the
/// cell centres.
#[derive(Clone, Debug)]
pub(crate) struct SurfaceSampler<'a> {
    pub field: HeightFieldView<'a>,
    along_x: GridAxis,
    along_z: GridAxis,
    /// `(∂h/∂x, ∂h/∂z)` at each cell centre by central differences, row-major like the heights.
    slopes: Vec<(f64, f64)>,
}

impl<'a> SurfaceSampler<'a> {
    /// # Panics
    /// If the view is invalid (see [`HeightFieldView::validate`]).
    pub fn new(field: &HeightFieldView<'a>) -> Self {
        if let Err(error) = field.validate() {
            panic!("{error}");
        }
        Self {
            field: *field,
            along_x: GridAxis::new(field.columns, field.cell_x()),
            along_z: GridAxis::new(field.rows, field.cell_z()),
            slopes: centre_slopes(field),
        }
    }

    /// Bilinear surface height at (`x`, `z`), clamped to the outermost cell centres.
    ///
    /// Interpolation is `a + (b − a)·t`, so equal neighbours give their value exactly: a field
    /// whose rows are all equal samples identically at every z, bit for bit.
    pub fn height(&self, x: f64, z: f64) -> f64 {
        let (column, column_next, along_x) = self.along_x.locate(x);
        let (row, row_next, along_z) = self.along_z.locate(z);
        let heights = self.field.heights;
        let width = self.field.columns;
        let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let near = lerp(heights[row * width + column], heights[row * width + column_next], along_x);
        let far = lerp(heights[row_next * width + column], heights[row_next * width + column_next], along_x);
        lerp(near, far, along_z)
    }

    /// Foam cover at (`x`, `z`), 0..=1, bilinear like the heights (0 without foam).
    pub fn foam(&self, x: f64, z: f64) -> f64 {
        let Some(foam) = self.field.foam else { return 0.0 };
        let (column, column_next, along_x) = self.along_x.locate(x);
        let (row, row_next, along_z) = self.along_z.locate(z);
        let width = self.field.columns;
        let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let near = lerp(foam[row * width + column], foam[row * width + column_next], along_x);
        let far = lerp(foam[row_next * width + column], foam[row_next * width + column_next], along_x);
        lerp(near, far, along_z)
    }

    /// Unit surface normal at (`x`, `z`): the central-difference slopes at the four nearest
    /// cell centres, blended bilinearly like the heights.
    ///
    /// Blending slopes rather than differencing the bilinear height gives normals that vary
    /// continuously across cell edges (no faceting in highlights) at a quarter of the lookups.
    pub fn normal(&self, x: f64, z: f64) -> Vec3 {
        let (column, column_next, along_x) = self.along_x.locate(x);
        let (row, row_next, along_z) = self.along_z.locate(z);
        let width = self.field.columns;
        let slopes = &self.slopes;
        let lerp = |a: (f64, f64), b: (f64, f64), t: f64| (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        let near = lerp(slopes[row * width + column], slopes[row * width + column_next], along_x);
        let far = lerp(slopes[row_next * width + column], slopes[row_next * width + column_next], along_x);
        let (slope_x, slope_z) = lerp(near, far, along_z);
        Vec3::new(-slope_x, 1.0, -slope_z).normalized()
    }
}

/// `(∂h/∂x, ∂h/∂z)` at every cell centre: central differences over the two neighbours, one-sided
/// at the walls (where a neighbour is missing the span is one cell, not two). Rows that are all
/// equal give ∂h/∂z = 0 exactly.
fn centre_slopes(field: &HeightFieldView) -> Vec<(f64, f64)> {
    let (columns, rows) = (field.columns, field.rows);
    let height = |column: usize, row: usize| field.heights[row * columns + column];
    // A single cell along an axis has no neighbour: its slope along that axis is 0.
    let slope = |before: f64, after: f64, cells_apart: usize, cell: f64| {
        if cells_apart == 0 { 0.0 } else { (after - before) / (cells_apart as f64 * cell) }
    };
    let mut slopes = Vec::with_capacity(columns * rows);
    for row in 0..rows {
        let (above, below) = (row.saturating_sub(1), (row + 1).min(rows - 1));
        for column in 0..columns {
            let (left, right) = (column.saturating_sub(1), (column + 1).min(columns - 1));
            slopes.push((
                slope(height(left, row), height(right, row), right - left, field.cell_x()),
                slope(height(column, above), height(column, below), below - above, field.cell_z()),
            ));
        }
    }
    slopes
}

/// One axis of the grid, with what locating a position on it needs worked out once.
#[derive(Clone, Copy, Debug)]
struct GridAxis {
    /// 1 / cell size, 1/m.
    inverse_cell: f64,
    /// Index of the last cell.
    last: usize,
    /// The same, as a float.
    last_as_float: f64,
}

impl GridAxis {
    fn new(count: usize, cell: f64) -> Self {
        Self { inverse_cell: 1.0 / cell, last: count - 1, last_as_float: (count - 1) as f64 }
    }

    /// The two cell centres to blend for `position` (metres) and the weight of the second,
    /// clamped so positions beyond the outer centres take the edge value.
    fn locate(&self, position: f64) -> (usize, usize, f64) {
        let centred = position * self.inverse_cell - 0.5;
        // Plain comparisons rather than `f64::clamp`, whose NaN and argument checks cost more
        // than the rest of this function; a NaN position falls through and casts to cell 0.
        let centred = if centred < 0.0 {
            0.0
        } else if centred > self.last_as_float {
            self.last_as_float
        } else {
            centred
        };
        // `centred` is in [0, last] and `last` < 2^31 (a grid that large would not fit in
        // memory as f64), so truncation is the floor and the i32 holds it. Through i32 because
        // the saturating float-to-u64 cast and the u64-to-float conversion back cost several
        // instructions more; `f64::floor` would be a library call on baseline x86-64 (no
        // SSE4.1). This runs several million times a frame.
        let lower = centred as i32;
        let fraction = centred - f64::from(lower);
        let lower = lower as usize;
        let upper = if lower < self.last { lower + 1 } else { lower };
        (lower, upper, fraction)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A unit-square view of `heights` over a floor at 0 and a rest level at 0.5 (also the
    /// ray marcher's tests' field).
    pub(crate) fn view(heights: &[f64], columns: usize, rows: usize) -> HeightFieldView<'_> {
        HeightFieldView {
            columns,
            rows,
            length_x: 1.0,
            length_z: 1.0,
            heights,
            rest_level: 0.5,
            floor: 0.0,
            foam: None,
        }
    }

    #[test]
    fn bilinear_height_hits_cell_centres_and_interpolates_between() {
        let heights = [0.1, 0.3, 0.5, 0.9];
        let sampler = SurfaceSampler::new(&view(&heights, 2, 2));
        assert_eq!(sampler.height(0.25, 0.25), 0.1);
        assert!((sampler.height(0.75, 0.75) - 0.9).abs() < 1e-15);
        assert!((sampler.height(0.5, 0.25) - 0.2).abs() < 1e-15);
        assert!((sampler.height(0.5, 0.5) - 0.45).abs() < 1e-15);
        // Clamped beyond the outer centres.
        assert_eq!(sampler.height(-3.0, 0.0), 0.1);
    }

    #[test]
    fn normal_of_a_plane_is_exact_away_from_walls() {
        // h = 0.2 + 0.1·x sampled at centres of an 8 × 8 grid: slope 0.1 along x.
        let heights: Vec<f64> = (0..64).map(|i| 0.2 + 0.1 * ((i % 8) as f64 + 0.5) / 8.0).collect();
        let sampler = SurfaceSampler::new(&view(&heights, 8, 8));
        let normal = sampler.normal(0.5, 0.5);
        let expected = Vec3::new(-0.1, 1.0, 0.0).normalized();
        assert!((normal - expected).length() < 1e-12, "{normal:?}");
    }

    #[test]
    fn validation_names_the_problem() {
        let heights = [0.5; 3];
        let error = view(&heights, 2, 2).validate().unwrap_err();
        assert!(error.to_string().contains("columns × rows"), "{error}");
        let below_floor = [0.5, -0.1, 0.5, 0.5];
        assert!(view(&below_floor, 2, 2).validate().is_err());
        assert!(view(&[], 0, 0).validate().is_err());
        let heights = [0.5; 4];
        let short = [0.0; 3];
        let error = HeightFieldView { foam: Some(&short), ..view(&heights, 2, 2) }.validate().unwrap_err();
        assert!(error.to_string().contains("foam.len() = 3"), "{error}");
        let bright = [0.0, 0.2, 1.5, 0.0];
        let error = HeightFieldView { foam: Some(&bright), ..view(&heights, 2, 2) }.validate().unwrap_err();
        assert!(error.to_string().contains("column 0, row 1 is 1.5"), "{error}");
    }

    #[test]
    fn foam_is_sampled_bilinearly_and_absent_without_it() {
        let heights = [0.5; 4];
        let foam = [0.0, 1.0, 0.0, 1.0];
        let sampler = SurfaceSampler::new(&HeightFieldView { foam: Some(&foam), ..view(&heights, 2, 2) });
        assert_eq!(sampler.foam(0.25, 0.25), 0.0);
        assert_eq!(sampler.foam(0.75, 0.5), 1.0);
        assert!((sampler.foam(0.5, 0.7) - 0.5).abs() < 1e-15);
        assert_eq!(SurfaceSampler::new(&view(&heights, 2, 2)).foam(0.75, 0.5), 0.0);
    }
}
