//! The fixed-point core against the float64 literal eq. (5)–(7) on the synthetic scene.
//!
//! # The error bound, derived from the quantisation
//!
//! The core computes `h_q = round(Σ w_l ŷ_l / Σ w_l)` with integer weights
//! `w_l = w_x · w_z`, `w_x = floor(2^qx g_x + ½)`, `w_z = floor(2^qz g_z + ½)`, and heights
//! `ŷ_l = round((y_l − rest) / Δ)` in quanta Δ. Against the exact
//! `h = Σ G_l y_l / Σ G_l` (G = g_x g_z) the error splits into
//!
//! 1. height quantisation: `|Δ ŷ_l − (y_l − rest)| <= Δ/2`, so at most `Δ/2` in the mean;
//! 2. weight quantisation: `h_w − h = Σ (w_l − 2^{qx+qz} G_l)(y_l − h) / Σ w_l` (the exact
//!    weights' deviations sum to zero), and
//!    `|w_x w_z − 2^{qx+qz} g_x g_z| <= ½ w_z + ½ 2^qx g_x <= ½ (2^qz + 2^qx)`, while every
//!    `w_l >= 2^{qx+qz} G_min − ½(2^qz + 2^qx)` with `G_min = exp(−(1.5² + 1²)/(2σ²))`; so at most
//!    `ε_w · max_l |y_l − h|` with `ε_w = ½(2^qz + 2^qx) / (2^{qx+qz} G_min − ½(2^qz + 2^qx))`,
//!    and `max |y_l − h|` is at most the spread of the heights in the cell's window;
//! 3. the column records (format version 3): each column's mean height is stored rounded, at
//!    most `Δ/2` in the mean, and each line's term `floor(a · h / 2^16)` loses below one unit
//!    of `S_num`, at most `L · 2^16 / S_den` quanta for `L` lines, with
//!    `S_den >= 2^{qx+qz} G_min − ½(2^qz + 2^qx)` in a window that holds a particle;
//! 4. the final rounding: at most `Δ/2`.
//!
//! Total, per cell: `|Δ h_q − (h − rest)| <= Δ (3/2 + L · 2^16 / S_den,min) + ε_w · spread(window)`,
//! asserted per cell. With Δ ≈ H/32000 and the weight bits the bake picks, that worst case of
//! every term at once stays below `H / 1000`, and the errors' 99.9th percentile below the
//! issue's target of `H / 2000` (both asserted).

use waveslice_bake::blob_info::{noise_table, reference_params};
use waveslice_bake::reference::{self, FramePolicy};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings, Surge};
use waveslice_tests::{bake_or_panic, small_scene};

const N: usize = 64;
const K: usize = 128;

#[test]
fn fixed_point_heights_match_the_float64_literal_reference_within_the_quantisation_bound() {
    let (wave, sequence, settings) = small_scene(N as u32, K as u32, 96);
    let (bytes, report) = bake_or_panic(&sequence, &settings);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let fields = *blob.fields();
    let mut animator = Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap();
    let params = reference_params(&fields);

    let (qx, qz) = (report.weight_bits_x as i32, animator.z_weight_bits() as i32);
    let sigma = params.sigma;
    let g_min = (-(1.5f64 * 1.5 + 1.0) / (2.0 * sigma * sigma)).exp();
    let weight_slack = 0.5 * (2f64.powi(qz) + 2f64.powi(qx));
    let eps_w = weight_slack / (2f64.powi(qx + qz) * g_min - weight_slack);
    // Height extremes of every frame's particles in every column's x window.
    let dx = params.length_x / N as f64;
    let extremes: Vec<Vec<(f64, f64)>> = sequence
        .frames
        .iter()
        .map(|frame| {
            (0..N)
                .map(|n| {
                    let inside = frame.surface.iter().filter(|p| (p[0] / dx - (n as f64 + 0.5)).abs() <= 1.5);
                    inside.fold((f64::MAX, f64::MIN), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])))
                })
                .collect()
        })
        .collect();
    let quantum = fields.height_quantum;
    let wave_height = wave.wave_height();

    let (mut worst, mut worst_ratio) = (0.0f64, 0.0f64);
    let mut errors = Vec::new();
    for step in 0..12 {
        let tau = U16F16::from_num(step as f64 * 0.37 + 0.05);
        animator.set_clock(tau);
        let lines: Vec<usize> = (0..2 * K - 1).map(|j| animator.line_frame(j).unwrap() as usize).collect();
        let expected = reference::heights_for_frames(&sequence.frames, &lines, &params);
        let mut row = [0i16; N];
        for m in 0..N {
            let report = animator.row(m, &mut row).unwrap();
            let window = reference::window_lines(&params, m);
            let mut empty = 0;
            for (n, &q) in row.iter().enumerate() {
                let (lo, hi) = window
                    .iter()
                    .map(|&(j, _)| extremes[lines[j]][n])
                    .fold((f64::MAX, f64::MIN), |(lo, hi), (a, b)| (lo.min(a), hi.max(b)));
                let spread = if hi >= lo { hi - lo } else { 0.0 };
                let floor_quanta =
                    window.len() as f64 * 65536.0 / (2f64.powi(qx + qz) * g_min - weight_slack);
                let bound = quantum * (1.5 + floor_quanta) + eps_w * spread;
                // The worst case of every term at once, at the window's largest spread: the
                // design bound. The target, H/2000, is asserted on the errors below.
                assert!(bound <= wave_height / 1000.0, "derived bound {bound} exceeds H/1000");
                assert_eq!(animator.last_row_empty(n), expected.empty_at(n, m), "empty flag at ({n}, {m})");
                empty += expected.empty_at(n, m) as u32;
                let got = fields.rest_level + q as f64 * quantum;
                let err = (got - expected.height(n, m)).abs();
                worst = worst.max(err);
                errors.push(err);
                worst_ratio = worst_ratio.max(err / bound);
                assert!(
                    err <= bound,
                    "cell ({n}, {m}) at tau {tau}: |{got} - {}| = {err} > {bound}",
                    expected.height(n, m)
                );
            }
            assert_eq!(report.empty_cells, empty);
        }
    }
    // The bound is not vacuous: the observed error uses a real part of it.
    errors.sort_by(f64::total_cmp);
    let p999 = errors[errors.len() * 999 / 1000];
    println!(
        "worst error {worst:.3e} m = H/{:.0}, {:.0} % of its bound; p99.9 H/{:.0} over {} cells",
        wave_height / worst,
        100.0 * worst_ratio,
        wave_height / p999,
        errors.len()
    );
    assert!(p999 <= wave_height / 2000.0, "p99.9 error {p999} above the H/2000 target");
    assert!(worst > 0.0 && worst_ratio > 0.05, "worst {worst}, ratio to bound {worst_ratio}");
    // The README's Measured table quotes this run's figures.
    let quoted = format!(
        "p99.9 error H/{}, max H/{}",
        crate::m4_counts::three_digits(wave_height / p999),
        crate::m4_counts::three_digits(wave_height / worst)
    );
    let readme = include_str!("../../../README.md");
    assert!(readme.contains(&quoted), "README.md's Measured table must quote \"{quoted}\"");
}

#[test]
fn slice_frames_agree_with_the_float64_sampler_except_at_exact_rounding_ties() {
    let (_, sequence, settings) = small_scene(N as u32, K as u32, 96);
    let (bytes, _) = bake_or_panic(&sequence, &settings);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let fields = *blob.fields();
    let mut animator = Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap();
    let params = reference_params(&fields);
    assert_eq!(params.policy, FramePolicy::Clamp);
    let table = noise_table(&blob);
    let mut compared = 0;
    for step in 0..400u32 {
        let tau = U16F16::from_bits(step * 2731);
        animator.set_clock(tau);
        let expected = reference::line_frames(&table, tau.to_num::<f64>(), &params, fields.frames as usize);
        for (j, &e) in expected.iter().enumerate() {
            let got = animator.line_frame(j).unwrap() as usize;
            if got != e {
                // Only a tie within float64 rounding of the reference may differ, by one frame.
                let kappa = j as f64 / 2.0;
                let t = tau.to_num::<f64>();
                let x = (t + params.fluctuation * table.bilinear(t, kappa)) * params.speed + 0.5;
                assert!(
                    (x - x.round()).abs() < 1e-9 && got.abs_diff(e) == 1,
                    "line {j} at tau {t}: {got} vs {e}"
                );
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 400 * (2 * K - 1));
}

#[test]
fn a_flat_surface_is_reproduced_exactly_in_fixed_point() {
    let (_, mut sequence, settings) = small_scene(N as u32, K as u32, 8);
    let level = sequence.scales.rest_level + 0.0371;
    for frame in &mut sequence.frames {
        frame.surface.iter_mut().for_each(|p| p[1] = level);
    }
    let (bytes, _) = bake_or_panic(&sequence, &settings);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let quantum = blob.fields().height_quantum;
    let expected = ((level - blob.fields().rest_level) / quantum).round() as i16;
    let mut animator = Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap();
    let mut field = Box::new([[0i16; N]; N]);
    for tau in [0.0, 1.3, 7.7] {
        animator.set_clock(U16F16::from_num(tau));
        let report = animator.fill(&mut field);
        assert_eq!(report.empty_cells, 0);
        assert!(field.iter().flatten().all(|&h| h == expected), "flat surface not exact at tau {tau}");
    }
}

#[test]
fn with_no_fluctuation_every_row_is_the_same_plain_duplication() {
    let (_, sequence, mut settings) = small_scene(N as u32, K as u32, 32);
    settings.sampling.fluctuation = 0.0;
    let (bytes, _) = bake_or_panic(&sequence, &settings);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let mut animator = Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap();
    let mut field = Box::new([[0i16; N]; N]);
    animator.set_clock(U16F16::from_num(5.5));
    animator.fill(&mut field);
    // Interior rows see the same window pattern; only the two edge rows lose lines.
    for m in 2..N - 2 {
        assert_eq!(field[m], field[N / 2], "row {m} differs under F = 0");
    }
    let mut settings_f = Settings::from_blob(&blob);
    settings_f.fluctuation = waveslice_core::fixed::types::U2F14::from_num(0.3);
    animator.set_settings(settings_f).unwrap();
    animator.set_clock(U16F16::from_num(5.5));
    animator.fill(&mut field);
    assert!((2..N - 2).any(|m| field[m] != field[N / 2]), "F = 0.3 should break the uniformity");
}

#[test]
fn each_real_slice_exposes_the_splashes_of_the_frame_it_shows() {
    let (_, sequence, settings) = small_scene(N as u32, K as u32, 96);
    let (bytes, _) = bake_or_panic(&sequence, &settings);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let fields = *blob.fields();
    let mut animator = Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap();
    animator.set_clock(U16F16::from_num(4.4));
    let q = fields.height_quantum;
    let mut total = 0;
    for k in 0..K as u16 {
        let frame = animator.line_frame(2 * k as usize).unwrap() as usize;
        let placed: Vec<_> = animator.slice_splashes(k).collect();
        let expected = &sequence.frames[frame].splash;
        assert_eq!(placed.len(), expected.len(), "slice {k}");
        for (p, e) in placed.iter().zip(expected) {
            assert_eq!(p.slice, k);
            // Stored to within half a quantum of the frame's particle (x from 0, y from rest).
            assert!((p.particle.x as f64 * q - e[0]).abs() <= q / 2.0 + 1e-12);
            assert!((fields.rest_level + p.particle.y as f64 * q - e[1]).abs() <= q / 2.0 + 1e-12);
            assert!((p.particle.vy as f64 * q - e[3]).abs() <= q / 2.0 + 1e-12);
        }
        total += placed.len();
    }
    assert!(total > 0);
}
