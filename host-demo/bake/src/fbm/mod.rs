//! The fBm noise table of SPEC §4, in float64.
//!
//! The table `N(i, k)` has `T` rows (time, in noise rows) and `K` columns (slices), is periodic
//! in both axes, and is made by Fourier filtering of pinned white noise:
//!
//! ```text
//! N = P(Re IFFT2(a(f) · mask(f) · FFT2(w)))      a(f) = f^(−γ/2), a(0) = 0
//! f = sqrt(fp² + fq²)  (cycles per sample; fp = fftfreq(T), fq = fftfreq(K))
//! P(x) = x / max|x|   (peak normalisation: mean stays 0, max|N| = 1 exactly)
//! ```
//!
//! The 2D power spectrum of `N` is then `∝ f^−γ`; the default `γ = β` follows the paper's
//! "power spectrum inversely proportional to f^β" (SPEC §4). The optional mask is a sharp
//! radial low- or high-pass at `fc = c / K` cycles per sample.
//!
//! Determinism: the white noise is SplitMix64 plus Box–Muller exactly as SPEC §4 pins it,
//! evaluated with the pure-Rust `libm` (not the platform's maths library), and the FFT uses
//! rustfft's scalar planner (the default planner picks AVX/SSE code at run time, whose last
//! bits may differ from machine to machine). The same seed therefore gives the same table,
//! bit for bit, on every host.
//!
//! ```
//! use waveslice_bake::fbm::{synthesize, NoiseParams, NoiseFilter};
//! let params = NoiseParams { rows: 16, slices: 256, beta: 2.0, gamma: None, cutoff: 128.0,
//!                            filter: NoiseFilter::LowPass, seed: 7 };
//! let table = synthesize(&params).unwrap();
//! let peak = table.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
//! assert_eq!(peak, 1.0);
//! assert!(table.monotonicity(0.3).monotone);
//! ```

use std::fmt;

use rustfft::FftDirection;
pub use waveslice_core::rng::SplitMix64;
use waveslice_range::{Given, RangeError};

mod spectrum;
mod table;
mod white_noise;

pub use spectrum::{fft_frequency, fft2, radial_frequency, spectrum_slope, spectrum_slope_between};
use spectrum::{fft2_in_place, spectral_weights};
pub use table::{Monotonicity, NoiseTable, write_csv};
pub use white_noise::white_noise;

/// Smallest accepted table side: a periodic axis of one sample has no frequencies but DC,
/// which `a(0) = 0` removes, so nothing would be left.
pub const MIN_SIDE: usize = 2;

/// Largest accepted number of table entries `T · K` (2^26, 1 GiB of complex f64 work space);
/// the paper uses 16 × 256 = 4096.
pub const MAX_ENTRIES: usize = 1 << 26;

/// Accepted range of the spectral exponents β and γ (closed). 0 is white noise; beyond 6 the
/// table is a smooth bump dominated by the lowest frequency and nothing is gained.
pub const EXPONENT_RANGE: (f64, f64) = (0.0, 6.0);

/// The radial pass filter of SPEC §4 (sharp mask at `fc = c / K` cycles per sample): the
/// core's [`NoiseFilter`], which the blob header records, so the table and its metadata agree.
pub use waveslice_core::blob::NoiseFilter;

/// Parameters of the fBm table (SPEC §4). Defaults: the paper's surging wave (Table 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseParams {
    /// Rows `T` (the time axis, in noise rows). Default 16; range `2 ..`, `T · K ≤ 2^26`.
    pub rows: usize,
    /// Columns `K` (one per real slice). Default 256; range `2 ..`, `T · K ≤ 2^26`.
    pub slices: usize,
    /// The paper's β (noise correlation; 0 is white noise). Default 2.0; range `[0, 6]`.
    pub beta: f64,
    /// Exponent γ of the 2D power spectrum `∝ f^−γ`. `None` (default) means `γ = β`;
    /// Peitgen & Saupe's 1D convention would be `Some(β + 1)`. Range `[0, 6]`.
    pub gamma: Option<f64>,
    /// Cut-off `c`, so that `fc = c / K` cycles per sample. Default 128; range `(0, ∞)`.
    /// Ignored by [`NoiseFilter::None`] but still validated.
    pub cutoff: f64,
    /// The pass filter. Default [`NoiseFilter::LowPass`].
    pub filter: NoiseFilter,
    /// Seed of the pinned white noise (SPEC §4). Default 0.
    pub seed: u64,
}

impl Default for NoiseParams {
    fn default() -> Self {
        NoiseParams {
            rows: 16,
            slices: 256,
            beta: 2.0,
            gamma: None,
            cutoff: 128.0,
            filter: NoiseFilter::LowPass,
            seed: 0,
        }
    }
}

impl NoiseParams {
    /// The spectral exponent actually used: γ if given, else β.
    pub fn effective_gamma(&self) -> f64 {
        self.gamma.unwrap_or(self.beta)
    }

    /// Checks every field against its documented range; the error names the field.
    pub fn validate(&self) -> Result<(), NoiseError> {
        let out_of_range = |field, value: Given, allowed| Err(RangeError::new(field, value, allowed).into());
        if self.rows < MIN_SIDE {
            return out_of_range("rows", self.rows.into(), format!("rows ≥ {MIN_SIDE}"));
        }
        if self.slices < MIN_SIDE {
            return out_of_range("slices", self.slices.into(), format!("slices ≥ {MIN_SIDE}"));
        }
        match self.rows.checked_mul(self.slices) {
            Some(entries) if entries <= MAX_ENTRIES => {}
            _ => {
                return Err(NoiseError::TooLarge { rows: self.rows, slices: self.slices });
            }
        }
        let (low, high) = EXPONENT_RANGE;
        let in_range = |v: f64| v >= low && v <= high; // false for NaN
        if !in_range(self.beta) {
            return out_of_range("beta", self.beta.into(), format!("{low} ≤ beta ≤ {high}"));
        }
        if let Some(gamma) = self.gamma
            && !in_range(gamma)
        {
            return out_of_range("gamma", gamma.into(), format!("{low} ≤ gamma ≤ {high}"));
        }
        if self.cutoff.is_nan() || self.cutoff <= 0.0 {
            return out_of_range("cutoff", self.cutoff.into(), "cutoff > 0".to_string());
        }
        Ok(())
    }
}

/// Why a table could not be made. Each variant names the field and its allowed range.
#[derive(Debug, Clone, PartialEq)]
pub enum NoiseError {
    /// A parameter outside its range: `rows` or `slices` below [`MIN_SIDE`], β or γ NaN or
    /// outside [`EXPONENT_RANGE`], the cut-off not a number > 0. Its key is the field of
    /// [`NoiseParams`].
    OutOfRange(RangeError),
    /// `T · K` above [`MAX_ENTRIES`] (or overflowing `usize`).
    TooLarge {
        /// The requested rows.
        rows: usize,
        /// The requested slices.
        slices: usize,
    },
    /// The mask keeps no frequency other than DC (which `a(0) = 0` removes anyway), so the
    /// table would be all zeros and could not be peak-normalised.
    FilterRemovesEverything {
        /// The filter.
        filter: NoiseFilter,
        /// The cut-off `c`.
        cutoff: f64,
        /// `fc = c / K` in cycles per sample.
        cutoff_frequency: f64,
        /// The highest radial frequency of the grid, `sqrt(fp_max² + fq_max²)`.
        max_frequency: f64,
    },
}

impl fmt::Display for NoiseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // The noise's own wording ("need"), older than the shared type's "(allowed: …)".
            NoiseError::OutOfRange(RangeError { key, value, allowed }) => {
                write!(f, "noise {key} = {value} is out of range: need {allowed}")
            }
            NoiseError::TooLarge { rows, slices } => {
                write!(f, "noise table {rows} × {slices} is too large: need rows · slices ≤ {MAX_ENTRIES}")
            }
            NoiseError::FilterRemovesEverything { filter, cutoff, cutoff_frequency, max_frequency } => {
                write!(
                    f,
                    "noise filter {filter} with cutoff c = {cutoff} (fc = {cutoff_frequency} cycles/sample) \
                 removes every frequency of the table (nonzero frequencies lie in \
                 (0, {max_frequency}]): choose another cutoff"
                )
            }
        }
    }
}

impl std::error::Error for NoiseError {}

impl From<RangeError> for NoiseError {
    fn from(e: RangeError) -> Self {
        NoiseError::OutOfRange(e)
    }
}

/// The fBm table of SPEC §4 (see the module docs for the formula).
///
/// Errors: any field out of range ([`NoiseParams::validate`]), or a mask that keeps nothing
/// ([`NoiseError::FilterRemovesEverything`]).
pub fn synthesize(params: &NoiseParams) -> Result<NoiseTable, NoiseError> {
    params.validate()?;
    let (rows, slices) = (params.rows, params.slices);
    let weights = spectral_weights(params, params.effective_gamma());
    let removes_everything = || {
        let max_frequency =
            libm::hypot(fft_frequency(rows, rows / 2).abs(), fft_frequency(slices, slices / 2).abs());
        NoiseError::FilterRemovesEverything {
            filter: params.filter,
            cutoff: params.cutoff,
            cutoff_frequency: params.cutoff / slices as f64,
            max_frequency,
        }
    };
    if weights.iter().all(|&w| w == 0.0) {
        return Err(removes_everything());
    }

    let noise = white_noise(params.seed, rows, slices);
    let mut spectrum = fft2(&noise, rows, slices);
    for (value, &weight) in spectrum.iter_mut().zip(&weights) {
        *value *= weight;
    }
    fft2_in_place(&mut spectrum, rows, slices, FftDirection::Inverse);
    // The weights are even in (p, q) → (−p, −q), so the inverse is real up to rounding: take Re.
    let scale = 1.0 / (rows * slices) as f64;
    let mut values: Vec<f64> = spectrum.iter().map(|c| c.re * scale).collect();

    let peak = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if peak == 0.0 || !peak.is_finite() {
        return Err(removes_everything());
    }
    // P(x) = x / max|x|: the peak entry becomes ±1 exactly (x/x = 1 in IEEE arithmetic).
    for value in &mut values {
        *value /= peak;
    }
    Ok(NoiseTable { rows, slices, values })
}
