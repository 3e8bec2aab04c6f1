//! Adaptive supersampling: where to shoot samples within each pixel, and how to average them.
//!
//! With 1 sample per axis, each pixel takes one sample at its centre. With `n ≥ 2`, every
//! pixel corner is sampled once (shared by the four pixels that meet there, so this costs
//! about one sample per pixel), a pixel whose four corners agree is their mean, and a pixel
//! whose corners differ by more than the threshold in encoded brightness gets an `n × n` grid
//! of sample centres inside it, averaged with equal weight together with its four corners.
//! Water is smooth almost everywhere: the extra samples go to the tank's silhouette, glints,
//! crests and floor stripes (about 3 % of the pixels of the timing example's frame). Detail that falls entirely between
//! four agreeing corners (a glint smaller than a pixel) is missed; a threshold of 0 resamples
//! every pixel and so gives plain `n × n` supersampling.
//!
//! Every decision depends only on the samples of that pixel, so the image does not depend on
//! the thread count, and image rows whose samples are equal come out equal.

use rayon::prelude::*;

use super::color::LinearRgb;
use super::frame::LinearFrame;
use super::options::RenderOptions;

/// What one sample sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sample {
    /// Radiance, linear.
    pub color: LinearRgb,
    /// Distance from the eye to the water along the sample's ray, metres (∞: none).
    pub distance: f64,
}

/// A corner sample with its brightness, worked out once for the four pixels that share it.
#[derive(Clone, Copy, Debug)]
struct Corner {
    sample: Sample,
    /// Gamma-2 encoded luminance in [0, 1]: the scale on which a difference is visible.
    brightness: f64,
}

impl Corner {
    fn new(sample: Sample) -> Self {
        let color = sample.color;
        // Rec. 709 luminance weights.
        let luminance = 0.2126 * color.red + 0.7152 * color.green + 0.0722 * color.blue;
        Self {
            sample,
            // A NaN compares false with everything: it never triggers refinement.
            brightness: luminance.clamp(0.0, 1.0).sqrt(),
        }
    }
}

/// Shade a `width × height` image by calling `shade(x, y)` at continuous image points (pixel
/// centres at `i + ½`), supersampled per `options`.
pub(crate) fn sample_image<F>(width: usize, height: usize, options: &RenderOptions, shade: F) -> LinearFrame
where
    F: Fn(f64, f64) -> Sample + Sync,
{
    let mut frame = LinearFrame::new(width, height);
    let per_axis = options.samples_per_axis();
    if per_axis == 1 {
        rows_in_parallel(&mut frame, |row, column| shade(column as f64 + 0.5, row as f64 + 0.5));
        return frame;
    }
    let corners_per_row = width + 1;
    let mut corners = vec![
        Corner::new(Sample { color: LinearRgb::BLACK, distance: f64::INFINITY });
        corners_per_row * (height + 1)
    ];
    corners.par_chunks_mut(corners_per_row).enumerate().for_each(|(row, corners)| {
        for (column, corner) in corners.iter_mut().enumerate() {
            *corner = Corner::new(shade(column as f64, row as f64));
        }
    });
    let offsets = options.sample_offsets();
    let weight = 1.0 / (offsets.len() + 4) as f64;
    let threshold = options.antialias_threshold.max(0.0);
    rows_in_parallel(&mut frame, |row, column| {
        let at = |dx: usize, dy: usize| corners[(row + dy) * corners_per_row + column + dx];
        let four = [at(0, 0), at(1, 0), at(0, 1), at(1, 1)];
        let (darkest, brightest) =
            four.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), corner| {
                (low.min(corner.brightness), high.max(corner.brightness))
            });
        let nearest = four.iter().map(|corner| corner.sample.distance).fold(f64::INFINITY, f64::min);
        if brightest - darkest <= threshold {
            let sum = four.iter().fold(LinearRgb::BLACK, |sum, corner| sum + corner.sample.color);
            return Sample { color: sum * 0.25, distance: nearest };
        }
        // The corners are already paid for: average them in with the interior grid.
        let corner_sum = four.iter().fold(LinearRgb::BLACK, |sum, corner| sum + corner.sample.color);
        let (mut sum, mut distance) = (corner_sum, nearest);
        for &(offset_x, offset_y) in &offsets {
            let sample = shade(column as f64 + offset_x, row as f64 + offset_y);
            sum = sum + sample.color;
            distance = distance.min(sample.distance);
        }
        Sample { color: sum * weight, distance }
    });
    frame
}

/// Fill `frame` row by row in parallel with `pixel(row, column)`.
fn rows_in_parallel(frame: &mut LinearFrame, pixel: impl Fn(usize, usize) -> Sample + Sync) {
    let width = frame.width;
    frame.colors.par_chunks_mut(width).zip(frame.distances.par_chunks_mut(width)).enumerate().for_each(
        |(row, (colors, distances))| {
            for (column, (color, distance)) in colors.iter_mut().zip(distances).enumerate() {
                let sample = pixel(row, column);
                *color = sample.color;
                *distance = sample.distance;
            }
        },
    );
}
