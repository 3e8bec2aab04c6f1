//! The frequency side of the table: bin frequencies, the radial mask and spectral weights,
//! the scalar 2D FFT, and the measured spectral slope the oracles compare with −γ.

use rustfft::num_complex::Complex;
use rustfft::{FftDirection, FftPlannerScalar};

use super::{NoiseFilter, NoiseParams, NoiseTable};

/// numpy's `fftfreq(n)[index]`: the signed frequency of DFT bin `index` of an `n`-point
/// transform, in cycles per sample, in `[−½, ½)`.
pub fn fft_frequency(n: usize, index: usize) -> f64 {
    let signed = if index < n.div_ceil(2) { index as f64 } else { index as f64 - n as f64 };
    signed / n as f64
}

/// Radial frequency `f = sqrt(fp² + fq²)` of 2D bin `(p, q)` of a `rows × slices` grid.
pub fn radial_frequency(rows: usize, slices: usize, p: usize, q: usize) -> f64 {
    libm::hypot(fft_frequency(rows, p), fft_frequency(slices, q))
}

/// Whether the mask keeps bin `(p, q)`. Compared as `(P·K)² + (Q·T)² ≤ (c·T)²` with
/// `P, Q` the signed integer bin indices (multiply `f² ≤ (c/K)²` by `T²K²`): the left side is
/// an exact integer, so a bin exactly on the cut-off (e.g. `f = 0.5` for `c = 128, K = 256`)
/// is classified exactly, not by the rounding of a square root.
fn mask_keeps(filter: NoiseFilter, cutoff: f64, rows: usize, slices: usize, p: usize, q: usize) -> bool {
    let signed =
        |n: usize, i: usize| -> f64 { if i < n.div_ceil(2) { i as f64 } else { i as f64 - n as f64 } };
    let lhs = (signed(rows, p) * slices as f64).powi(2) + (signed(slices, q) * rows as f64).powi(2);
    let rhs = (cutoff * rows as f64).powi(2);
    match filter {
        NoiseFilter::None => true,
        NoiseFilter::LowPass => lhs <= rhs,
        NoiseFilter::HighPass => lhs > rhs,
    }
}

/// The spectral weight `a(f) · mask(f)` of SPEC §4 for every bin of the grid, row-major.
pub(super) fn spectral_weights(params: &NoiseParams, gamma: f64) -> Vec<f64> {
    let (rows, slices) = (params.rows, params.slices);
    let mut weights = Vec::with_capacity(rows * slices);
    for p in 0..rows {
        for q in 0..slices {
            let weight = if p == 0 && q == 0 {
                0.0 // a(0) = 0: the table has zero mean
            } else if mask_keeps(params.filter, params.cutoff, rows, slices, p, q) {
                libm::pow(radial_frequency(rows, slices, p, q), -gamma / 2.0)
            } else {
                0.0
            };
            weights.push(weight);
        }
    }
    weights
}

/// In-place 2D DFT of a row-major `rows × slices` grid: every row (length `slices`), then
/// every column (length `rows`). Unnormalised in both directions, like rustfft.
pub(super) fn fft2_in_place(data: &mut [Complex<f64>], rows: usize, slices: usize, direction: FftDirection) {
    let mut planner = FftPlannerScalar::<f64>::new();
    let row_fft = planner.plan_fft(slices, direction);
    // The buffer length is a multiple of `slices`, so rustfft transforms each row in turn.
    row_fft.process(data);
    let column_fft = planner.plan_fft(rows, direction);
    let mut column = vec![Complex::new(0.0, 0.0); rows];
    for q in 0..slices {
        for (p, value) in column.iter_mut().enumerate() {
            *value = data[p * slices + q];
        }
        column_fft.process(&mut column);
        for (p, value) in column.iter().enumerate() {
            data[p * slices + q] = *value;
        }
    }
}

/// Forward 2D DFT (unnormalised) of a real row-major `rows × slices` grid.
///
/// # Panics
/// If `values.len() != rows · slices`.
pub fn fft2(values: &[f64], rows: usize, slices: usize) -> Vec<Complex<f64>> {
    assert_eq!(values.len(), rows * slices, "fft2: grid size mismatch");
    let mut data: Vec<Complex<f64>> = values.iter().map(|&v| Complex::new(v, 0.0)).collect();
    fft2_in_place(&mut data, rows, slices, FftDirection::Forward);
    data
}

/// Least-squares slope of `ln |FFT2 N|²` against `ln f` over every bin with
/// `2 / min(T, K) ≤ f ≤ 0.45` (SPEC §9). For a table from [`synthesize`](super::synthesize) with no bin of that
/// band masked out, the expectation is `−γ`. Returns NaN if fewer than two bins qualify.
pub fn spectrum_slope(table: &NoiseTable) -> f64 {
    let low = 2.0 / table.rows.min(table.slices) as f64;
    spectrum_slope_between(table, low, 0.45)
}

/// [`spectrum_slope`] over the closed band `low ≤ f ≤ high` (cycles per sample).
pub fn spectrum_slope_between(table: &NoiseTable, low: f64, high: f64) -> f64 {
    let spectrum = fft2(&table.values, table.rows, table.slices);
    let (mut n, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in 0..table.rows {
        for q in 0..table.slices {
            let f = radial_frequency(table.rows, table.slices, p, q);
            if f < low || f > high || f == 0.0 {
                continue;
            }
            let x = libm::log(f);
            let y = libm::log(spectrum[p * table.slices + q].norm_sqr());
            n += 1.0;
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
        }
    }
    if n < 2.0 {
        return f64::NAN;
    }
    (n * sxy - sx * sy) / (n * sxx - sx * sx)
}
