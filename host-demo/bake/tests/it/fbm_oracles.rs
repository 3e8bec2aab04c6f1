//! SPEC §9 oracles for the float64 fBm table (SPEC §4).
//!
//! The spectra here come from a naive separable DFT written in this file, not from the
//! module's rustfft path, so the synthesis is checked against an independent transform.

use std::f64::consts::PI;

use rustfft::num_complex::Complex;
use waveslice_bake::fbm::{
    NoiseError, NoiseFilter, NoiseParams, NoiseTable, SplitMix64, spectrum_slope, synthesize, white_noise,
    write_csv,
};
use waveslice_bake::{Given, RangeError};

// ---------------------------------------------------------------------------------------------
// Independent helpers

/// numpy's fftfreq, written from its definition: bins `0 .. ⌈n/2⌉` are `i/n`, the rest `(i−n)/n`.
fn fftfreq(n: usize, i: usize) -> f64 {
    if 2 * i < n { i as f64 / n as f64 } else { (i as f64 - n as f64) / n as f64 }
}

fn signed_bin(n: usize, i: usize) -> i64 {
    if 2 * i < n { i as i64 } else { i as i64 - n as i64 }
}

/// Whether the SPEC §4 mask keeps bin (p, q) for an integer cut-off `c`: `f ≤ c/K` for the
/// low-pass, `f > c/K` for the high-pass, decided exactly as `(P·K)² + (Q·T)² ≤ (c·T)²`.
fn kept(filter: NoiseFilter, cutoff: i64, rows: usize, slices: usize, p: usize, q: usize) -> bool {
    let lhs = (signed_bin(rows, p) * slices as i64).pow(2) + (signed_bin(slices, q) * rows as i64).pow(2);
    let rhs = (cutoff * rows as i64).pow(2);
    match filter {
        NoiseFilter::None => true,
        NoiseFilter::LowPass => lhs <= rhs,
        NoiseFilter::HighPass => lhs > rhs,
    }
}

/// `a(f) · mask(f)` from SPEC §4: `f^(−γ/2)`, 0 at DC and outside the mask.
fn amplitude(params: &NoiseParams, p: usize, q: usize) -> f64 {
    let (rows, slices) = (params.rows, params.slices);
    if (p, q) == (0, 0) || !kept(params.filter, params.cutoff as i64, rows, slices, p, q) {
        return 0.0;
    }
    let f = (fftfreq(rows, p).powi(2) + fftfreq(slices, q).powi(2)).sqrt();
    f.powf(-params.effective_gamma() / 2.0)
}

/// Naive DFT along one axis of a row-major grid, `sign = −1` forward, `+1` inverse
/// (unnormalised). Twiddles use `(index · t) mod n` so that their angles stay exact.
fn dft_axis(
    data: &[Complex<f64>],
    rows: usize,
    slices: usize,
    along_slices: bool,
    sign: f64,
) -> Vec<Complex<f64>> {
    let n = if along_slices { slices } else { rows };
    let twiddle: Vec<Complex<f64>> =
        (0..n).map(|r| Complex::from_polar(1.0, sign * 2.0 * PI * r as f64 / n as f64)).collect();
    let mut out = vec![Complex::new(0.0, 0.0); rows * slices];
    for p in 0..rows {
        for q in 0..slices {
            let mut sum = Complex::new(0.0, 0.0);
            for t in 0..n {
                let (value, frequency_index) =
                    if along_slices { (data[p * slices + t], q) } else { (data[t * slices + q], p) };
                sum += value * twiddle[(frequency_index * t) % n];
            }
            out[p * slices + q] = sum;
        }
    }
    out
}

fn dft2(data: &[Complex<f64>], rows: usize, slices: usize, sign: f64) -> Vec<Complex<f64>> {
    let along = dft_axis(data, rows, slices, true, sign);
    dft_axis(&along, rows, slices, false, sign)
}

fn real_to_complex(values: &[f64]) -> Vec<Complex<f64>> {
    values.iter().map(|&v| Complex::new(v, 0.0)).collect()
}

fn params(rows: usize, slices: usize, beta: f64, filter: NoiseFilter, cutoff: f64, seed: u64) -> NoiseParams {
    NoiseParams { rows, slices, beta, gamma: None, cutoff, filter, seed }
}

// ---------------------------------------------------------------------------------------------
// White noise pinning (SPEC §4)

/// Seed 0, first output, by hand from the SPEC §4 constants:
///
/// ```text
/// state = 0 + 0x9E3779B97F4A7C15                  = 0x9E3779B97F4A7C15
/// z ^= z >> 30                                    = 0x9E3779BB07979AF0
/// z *= 0xBF58476D1CE4E5B9 (mod 2^64)              = 0x6F68261B57E7A770
/// z ^= z >> 27                                    = 0x6F682616BAE3641A
/// z *= 0x94D049BB133111EB (mod 2^64)              = 0xE220A838BF5C9DDE
/// z ^= z >> 31                                    = 0xE220A8397B1DCDAF
/// ```
///
/// Outputs 2 to 4 the same way from states `2·0x9E37…`, `3·0x9E37…`, `4·0x9E37…`; they are
/// also the published outputs of Vigna's `splitmix64.c` for seed 0.
#[test]
fn splitmix64_matches_hand_computed_outputs() {
    // The intermediate steps of the first output, spelled out.
    let state: u64 = 0x9E37_79B9_7F4A_7C15;
    let step1 = state ^ (state >> 30);
    assert_eq!(step1, 0x9E37_79BB_0797_9AF0);
    let step2 = step1.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    assert_eq!(step2, 0x6F68_261B_57E7_A770);
    let step3 = step2 ^ (step2 >> 27);
    assert_eq!(step3, 0x6F68_2616_BAE3_641A);
    let step4 = step3.wrapping_mul(0x94D0_49BB_1331_11EB);
    assert_eq!(step4, 0xE220_A838_BF5C_9DDE);
    assert_eq!(step4 ^ (step4 >> 31), 0xE220_A839_7B1D_CDAF);

    let mut generator = SplitMix64::new(0);
    assert_eq!(generator.next_u64(), 0xE220_A839_7B1D_CDAF);
    assert_eq!(generator.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    assert_eq!(generator.next_u64(), 0x06C4_5D18_8009_454F);
    assert_eq!(generator.next_u64(), 0xF88B_B8A8_724C_81EC);

    // Uniform = top 53 bits · 2^−53: 0xE220A8397B1DCDAF >> 11 = 7956156453446585.
    let mut generator = SplitMix64::new(0);
    assert_eq!(generator.next_uniform(), 7_956_156_453_446_585.0 / 2f64.powi(53));
    assert_eq!(generator.next_uniform(), 3_886_858_653_415_212.0 / 2f64.powi(53));
}

#[test]
fn box_muller_pairs_cos_then_sin_row_major() {
    let outputs =
        [0xE220_A839_7B1D_CDAF_u64, 0x6E78_9E6A_A1B9_65F4, 0x06C4_5D18_8009_454F, 0xF88B_B8A8_724C_81EC];
    let uniform = |z: u64| (z >> 11) as f64 / 2f64.powi(53);
    let pair = |a: u64, b: u64| {
        let u1 = 1.0 - uniform(a);
        let u2 = uniform(b);
        let r = libm::sqrt(-2.0 * libm::log(u1));
        [r * libm::cos(2.0 * PI * u2), r * libm::sin(2.0 * PI * u2)]
    };
    let expected: Vec<f64> = [pair(outputs[0], outputs[1]), pair(outputs[2], outputs[3])].concat();
    let noise = white_noise(0, 2, 2);
    assert_eq!(noise, expected, "row-major [r cos, r sin] from (u_a, u_b) pairs");
    // The swapped reading (u1 = 1 − u_b, u2 = u_a) must be a different sequence, or this
    // test could not tell the orders apart.
    let swapped = pair(outputs[1], outputs[0]);
    assert_ne!(noise[0], swapped[0]);

    // An odd count drops the last sine: the stream is a prefix of a longer one.
    let odd = white_noise(5, 3, 3);
    assert_eq!(odd.len(), 9);
    assert_eq!(odd[..], white_noise(5, 2, 5)[..9]);
}

#[test]
fn white_noise_is_standard_normal() {
    // 65 536 samples: the sample mean has standard error 1/256 and the variance √(2/n) ≈ 0.0055.
    let noise = white_noise(42, 256, 256);
    let n = noise.len() as f64;
    let mean = noise.iter().sum::<f64>() / n;
    let variance = noise.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    assert!(mean.abs() < 5.0 / 256.0, "mean {mean}");
    assert!((variance - 1.0).abs() < 5.0 * (2.0 / n).sqrt(), "variance {variance}");
}

// ---------------------------------------------------------------------------------------------
// Amplitude law: FFT2(N) · max|x| = a ⊙ FFT2(w), ≤ 1e-12 relative (SPEC §9)

fn check_amplitude_law(params: &NoiseParams) {
    let (rows, slices) = (params.rows, params.slices);
    let table = synthesize(params).expect("valid parameters");
    let w = white_noise(params.seed, rows, slices);
    let spectrum_w = dft2(&real_to_complex(&w), rows, slices, -1.0);
    let expected: Vec<Complex<f64>> = (0..rows * slices)
        .map(|index| spectrum_w[index] * amplitude(params, index / slices, index % slices))
        .collect();
    // x = Re IFFT2(a ⊙ FFT2(w)), by the same naive transform, normalised by 1/(T·K).
    let x: Vec<f64> =
        dft2(&expected, rows, slices, 1.0).iter().map(|c| c.re / (rows * slices) as f64).collect();
    let peak = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));

    let spectrum_n = dft2(&real_to_complex(&table.values), rows, slices, -1.0);
    let scale = expected.iter().fold(0.0_f64, |m, c| m.max(c.norm()));
    let worst = spectrum_n.iter().zip(&expected).map(|(n, e)| (n * peak - e).norm()).fold(0.0_f64, f64::max);
    assert!(
        worst <= 1e-12 * scale,
        "{params:?}: |FFT2(N)·max|x| − a⊙FFT2(w)| = {worst:e}, relative {:e}",
        worst / scale
    );
}

#[test]
fn amplitude_law_paper_size_unfiltered() {
    check_amplitude_law(&params(16, 256, 2.0, NoiseFilter::None, 128.0, 1));
}

#[test]
fn amplitude_law_paper_size_low_pass_with_bins_on_the_cutoff() {
    // fc = 0.5: every Nyquist bin of the K axis lies exactly on the cut-off.
    check_amplitude_law(&params(16, 256, 2.0, NoiseFilter::LowPass, 128.0, 2));
    // fc = 100/256: (p, q) = (0, ±100) lies exactly on it.
    check_amplitude_law(&params(16, 256, 2.5, NoiseFilter::LowPass, 100.0, 3));
}

#[test]
fn amplitude_law_odd_sizes_high_pass_and_explicit_gamma() {
    let mut odd = params(9, 15, 2.5, NoiseFilter::HighPass, 4.0, 4);
    odd.gamma = Some(3.5);
    check_amplitude_law(&odd);
    check_amplitude_law(&params(32, 32, 0.0, NoiseFilter::LowPass, 10.0, 5));
}

#[test]
fn gamma_defaults_to_beta() {
    let by_default = synthesize(&params(16, 64, 2.0, NoiseFilter::LowPass, 32.0, 9)).unwrap();
    let mut explicit = params(16, 64, 2.0, NoiseFilter::LowPass, 32.0, 9);
    explicit.gamma = Some(2.0);
    assert_eq!(by_default, synthesize(&explicit).unwrap());
    explicit.gamma = Some(3.0); // Peitgen & Saupe's β + 1
    assert_ne!(by_default, synthesize(&explicit).unwrap());
}

// ---------------------------------------------------------------------------------------------
// Spectrum slope: −γ within the SPEC §9 tolerance, one seed each

/// Where the SPEC tolerances sit: ln of a periodogram value is ln a² + ln|W|², and ln|W|²
/// (|W|² exponential) scatters with variance π²/6 independently of f, so the fitted slope is
/// unbiased with standard error √(π²/6 / (n · var ln f)), n the independent bins of the band.
/// Measured over seeds 0..200: standard deviation 0.112 (16 × 256), 0.035 (128²),
/// 0.015 (256²), so the tolerances are 3.1σ, 4.3σ and 6.5σ (max over the 200 seeds: 0.34,
/// 0.099, 0.051). The residual depends on the seed only, not on γ.
fn check_slope(rows: usize, slices: usize, gamma: f64, tolerance: f64, seed: u64) {
    // The paper's low-pass at fc = 0.5 leaves the whole fitted band [2/min(T,K), 0.45] intact.
    let table =
        synthesize(&params(rows, slices, gamma, NoiseFilter::LowPass, slices as f64 / 2.0, seed)).unwrap();
    let slope = spectrum_slope(&table);
    assert!(
        (slope + gamma).abs() <= tolerance,
        "{rows}×{slices} γ = {gamma}: slope {slope}, want −γ ± {tolerance}"
    );
}

#[test]
fn spectrum_slope_16_by_256() {
    check_slope(16, 256, 2.0, 0.35, 11);
    check_slope(16, 256, 1.0, 0.35, 12);
}

#[test]
fn spectrum_slope_128_squared() {
    check_slope(128, 128, 2.5, 0.15, 13);
    check_slope(128, 128, 0.0, 0.15, 14);
}

#[test]
fn spectrum_slope_256_squared() {
    check_slope(256, 256, 2.0, 0.10, 15);
}

// ---------------------------------------------------------------------------------------------
// Filters: removed-side energy ≤ 1e-20 of the total, mean ≤ 1e-15, max|N| = 1

fn removed_energy_ratio(table: &NoiseTable, filter: NoiseFilter, cutoff: i64) -> f64 {
    let (rows, slices) = (table.rows, table.slices);
    let spectrum = dft2(&real_to_complex(&table.values), rows, slices, -1.0);
    let mut removed = 0.0;
    let mut total = 0.0;
    for (index, value) in spectrum.iter().enumerate() {
        let energy = value.norm_sqr();
        total += energy;
        if !kept(filter, cutoff, rows, slices, index / slices, index % slices) {
            removed += energy;
        }
    }
    removed / total
}

#[test]
fn filters_remove_their_side_keep_zero_mean_and_unit_peak() {
    for (rows, slices, beta, filter, cutoff) in [
        (16, 256, 2.0, NoiseFilter::LowPass, 128),
        (16, 256, 2.0, NoiseFilter::HighPass, 128),
        (128, 128, 2.5, NoiseFilter::LowPass, 64),
        (128, 128, 2.5, NoiseFilter::HighPass, 32),
        (16, 256, 0.0, NoiseFilter::LowPass, 40),
    ] {
        let label = format!("{rows}×{slices} β={beta} {filter} c={cutoff}");
        let table = synthesize(&params(rows, slices, beta, filter, cutoff as f64, 21)).unwrap();
        let ratio = removed_energy_ratio(&table, filter, cutoff);
        assert!(ratio <= 1e-20, "{label}: removed-side energy ratio {ratio:e}");
        let mean = table.values.iter().sum::<f64>() / table.values.len() as f64;
        assert!(mean.abs() <= 1e-15, "{label}: mean {mean:e}");
        let peak = table.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(peak, 1.0, "{label}: max|N|");

        // The same measure on the unfiltered table is far from zero: the check can fail.
        let unfiltered =
            synthesize(&params(rows, slices, beta, NoiseFilter::None, cutoff as f64, 21)).unwrap();
        let leak = removed_energy_ratio(&unfiltered, filter, cutoff);
        assert!(leak > 1e-4, "{label}: unfiltered removed-side ratio only {leak:e}");
    }
}

// ---------------------------------------------------------------------------------------------
// Errors name the field and the range

#[test]
fn every_bad_parameter_is_a_typed_error_naming_its_field() {
    let good = params(16, 256, 2.0, NoiseFilter::LowPass, 128.0, 0);
    let cases: Vec<(NoiseParams, &str)> = vec![
        (NoiseParams { rows: 0, ..good }, "rows"),
        (NoiseParams { rows: 1, ..good }, "rows"),
        (NoiseParams { slices: 0, ..good }, "slices"),
        (NoiseParams { slices: 1, ..good }, "slices"),
        (NoiseParams { rows: 1 << 14, slices: 1 << 13, ..good }, "too large"),
        (NoiseParams { rows: usize::MAX, slices: 3, ..good }, "too large"),
        (NoiseParams { beta: f64::NAN, ..good }, "beta"),
        (NoiseParams { beta: -0.1, ..good }, "beta"),
        (NoiseParams { beta: 6.5, ..good }, "beta"),
        (NoiseParams { gamma: Some(f64::NAN), ..good }, "gamma"),
        (NoiseParams { gamma: Some(7.0), ..good }, "gamma"),
        (NoiseParams { cutoff: 0.0, ..good }, "cutoff"),
        (NoiseParams { cutoff: -1.0, ..good }, "cutoff"),
        (NoiseParams { cutoff: f64::NAN, ..good }, "cutoff"),
        // fc = 0.5/256 is below the lowest nonzero frequency 1/256: only DC would remain.
        (NoiseParams { cutoff: 0.5, ..good }, "removes every frequency"),
        // fc = 1000/256 is above the highest frequency √(½² + ½²).
        (NoiseParams { cutoff: 1000.0, filter: NoiseFilter::HighPass, ..good }, "removes every frequency"),
    ];
    for (bad, needle) in cases {
        let error = synthesize(&bad).expect_err(&format!("{bad:?} must be rejected"));
        let message = error.to_string();
        assert!(message.contains(needle), "{bad:?}: message {message:?} lacks {needle:?}");
        assert!(message.contains("need") || message.contains("choose"), "{message:?} gives no range");
    }
    // The closed ends of the ranges are accepted.
    for edge in [
        NoiseParams { beta: 0.0, ..good },
        NoiseParams { beta: 6.0, ..good },
        NoiseParams { rows: 2, slices: 2, ..good },
        NoiseParams { cutoff: 1.0, ..good }, // fc = 1/256 keeps the lowest frequency
    ] {
        synthesize(&edge).unwrap_or_else(|e| panic!("{edge:?} rejected: {e}"));
    }
    assert!(matches!(
        synthesize(&NoiseParams { beta: -1.0, ..good }),
        Err(NoiseError::OutOfRange(RangeError { key: "beta", value, .. })) if value == Given::Float(-1.0)
    ));
}

// ---------------------------------------------------------------------------------------------
// Table accessors, monotonicity figures, CSV

#[test]
fn lookup_is_exact_on_the_grid_bilinear_between_and_periodic() {
    let table = synthesize(&params(16, 64, 2.0, NoiseFilter::LowPass, 32.0, 31)).unwrap();
    for (i, k) in [(0, 0), (3, 17), (15, 63)] {
        assert_eq!(table.at(i, k), table.values[i * 64 + k]);
        assert_eq!(table.bilinear(i as f64, k as f64), table.at(i, k));
        // Periodic: shift by whole periods (dyadic, so the shifted coordinate is exact).
        assert_eq!(table.bilinear(i as f64 + 32.0, k as f64 - 64.0), table.at(i, k));
        assert_eq!(table.at(i + 16, k + 128), table.at(i, k));
    }
    // Midpoints: the average of the two (or four) neighbours, the wrap included.
    let (i, k) = (15, 63);
    let mid_slice = table.bilinear(i as f64, k as f64 + 0.5);
    assert!((mid_slice - (table.at(i, k) + table.at(i, 0)) / 2.0).abs() < 1e-15);
    let centre = table.bilinear(i as f64 + 0.5, k as f64 + 0.5);
    let average = (table.at(15, 63) + table.at(15, 0) + table.at(0, 63) + table.at(0, 0)) / 4.0;
    assert!((centre - average).abs() < 1e-15);
    // A quarter of the way along τ.
    let quarter = table.bilinear(2.25, 5.0);
    assert!((quarter - (0.75 * table.at(2, 5) + 0.25 * table.at(3, 5))).abs() < 1e-15);
}

#[test]
fn max_drop_matches_a_brute_force_scan_and_drives_the_verdicts() {
    for beta in [0.0, 1.0, 2.0] {
        let table = synthesize(&params(16, 32, beta, NoiseFilter::None, 16.0, 41)).unwrap();
        let (rows, slices) = (16, 32);
        let n = |i: usize, k: usize| table.values[(i % rows) * slices + (k % slices)];
        let mut expected = f64::NEG_INFINITY;
        for i in 0..rows {
            for k in 0..slices {
                expected = expected.max(n(i, k) - n(i + 1, k));
                if k + 1 < slices {
                    let inserted = |i: usize| (n(i, k) + n(i, k + 1)) / 2.0;
                    expected = expected.max(inserted(i) - inserted(i + 1));
                }
            }
        }
        let drop = table.max_drop();
        assert!((drop - expected).abs() <= 1e-15, "β={beta}: {drop} vs {expected}");
        assert!(drop > 0.0 && drop <= 2.0, "peak-normalised: 0 < drop ≤ 2, got {drop}");

        let below = table.monotonicity(0.999 / drop);
        assert!(below.monotone);
        assert_eq!(below.max_drop, drop);
        let above = table.monotonicity(1.001 / drop);
        assert!(!above.monotone);
        // F ≤ ½ always suffices for a peak-normalised table (drop ≤ 2).
        assert!(table.monotonicity(0.5).monotone);
        assert!(table.monotonicity(1.0).within_constraint6);
        assert!(!table.monotonicity(1.001).within_constraint6);
    }
}

#[test]
fn csv_has_t_lines_of_k_values_that_round_trip_bit_exactly() {
    let table = synthesize(&params(16, 256, 2.0, NoiseFilter::LowPass, 128.0, 51)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("noise.csv");
    write_csv(&table, &path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 16);
    let parsed: Vec<f64> = lines
        .iter()
        .flat_map(|line| {
            let fields: Vec<f64> = line.split(',').map(|v| v.parse::<f64>().unwrap()).collect();
            assert_eq!(fields.len(), 256);
            fields
        })
        .collect();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&parsed), bits(&table.values));
}

/// FNV-1a over the bits of every entry: pins the synthesis (white noise, weights, scalar FFT)
/// so that any change to the numbers is seen. Value recorded from this implementation.
fn digest(values: &[f64]) -> u64 {
    let mut hash = 0xCBF2_9CE4_8422_2325_u64;
    for byte in values.iter().flat_map(|v| v.to_bits().to_le_bytes()) {
        hash = (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01B3);
    }
    hash
}

#[test]
fn synthesis_is_deterministic_and_seeded() {
    let defaults = NoiseParams::default();
    let a = synthesize(&defaults).unwrap();
    let b = synthesize(&defaults).unwrap();
    assert_eq!(digest(&a.values), digest(&b.values));
    let other = synthesize(&NoiseParams { seed: 1, ..defaults }).unwrap();
    assert_ne!(digest(&a.values), digest(&other.values));
    // Golden value (x86-64, rustfft 6.4.1 scalar planner, libm 0.2.16). The synthesis uses
    // only IEEE-exact operations plus pure-Rust libm, so other hosts must agree; if a
    // dependency update changes it, find out why before re-recording.
    assert_eq!(digest(&a.values), 0x826f_2206_c6e7_8828, "default table digest changed");
}
