//! SPEC §9 oracles for the float64 reference of eq. (5)–(7) (SPEC §5, §6).

use std::time::Instant;

use waveslice_bake::fbm::{NoiseFilter, NoiseParams, NoiseTable, SplitMix64, synthesize};
use waveslice_bake::reference::{
    FramePolicy, ReferenceField, ReferenceParams, frame_of_line, heights, heights_for_frames,
    heights_separable, line_frames, profiles, window_lines,
};
use waveslice_frames::SurfaceFrame;

// ---------------------------------------------------------------------------------------------
// Helpers

fn table(rows: usize, slices: usize, beta: f64, filter: NoiseFilter, seed: u64) -> NoiseTable {
    synthesize(&NoiseParams { rows, slices, beta, gamma: None, cutoff: slices as f64 / 2.0, filter, seed })
        .unwrap()
}

fn mesh(columns: usize, rows: usize, slices: usize, inserted: bool) -> ReferenceParams {
    ReferenceParams { columns, rows, slices, inserted, ..ReferenceParams::default() }
}

fn uniform(rng: &mut SplitMix64, low: f64, high: f64) -> f64 {
    low + (high - low) * rng.next_uniform()
}

/// `count` surface particles with x uniform in `x_range` and y uniform in `y_range`, plus a few
/// splash particles (which must never matter).
fn random_frame(
    rng: &mut SplitMix64,
    count: usize,
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> SurfaceFrame {
    let surface = (0..count)
        .map(|_| [uniform(rng, x_range.0, x_range.1), uniform(rng, y_range.0, y_range.1)])
        .collect();
    let splash = (0..5).map(|_| [uniform(rng, x_range.0, x_range.1), 9.0, 1.0, -1.0]).collect();
    SurfaceFrame { surface, splash }
}

fn random_line_frames(rng: &mut SplitMix64, p: &ReferenceParams, frame_count: usize) -> Vec<usize> {
    (0..p.line_count()).map(|_| ((rng.next_u64() >> 11) as usize) % frame_count).collect()
}

/// SPEC §6 z test, written here from the formula: `|(j + 1)·M − (2m + 1)·K| ≤ w_z·K` for the
/// default `w_z = 2`, i.e. `≤ 2K`.
fn z_offset(j: usize, m: usize, p: &ReferenceParams) -> Option<i64> {
    let offset = (j as i64 + 1) * p.rows as i64 - (2 * m as i64 + 1) * p.slices as i64;
    assert_eq!(p.window_z, 2.0, "helper assumes the default window");
    (offset.abs() <= 2 * p.slices as i64).then_some(offset)
}

fn doubled(p: &ReferenceParams, line: usize) -> usize {
    if p.inserted { line } else { 2 * line }
}

fn assert_fields_close(a: &ReferenceField, b: &ReferenceField, relative: f64, label: &str) {
    assert_eq!(a.empty, b.empty, "{label}: empty flags differ");
    let mut worst: f64 = 0.0;
    for (x, y) in a.heights.iter().zip(&b.heights) {
        let error = (x - y).abs() / y.abs().max(f64::MIN_POSITIVE);
        worst = worst.max(error);
    }
    assert!(worst <= relative, "{label}: worst relative difference {worst:e} > {relative:e}");
}

// ---------------------------------------------------------------------------------------------
// Geometry

#[test]
fn interior_window_holds_four_real_and_five_inserted_lines() {
    // SPEC §6: K = 256, M = 128, window 3Δx × 2Δz.
    let p = ReferenceParams::default();
    for m in 1..127 {
        let lines = window_lines(&p, m);
        let js: Vec<usize> = lines.iter().map(|&(line, _)| line).collect();
        assert_eq!(js, ((4 * m - 3)..=(4 * m + 5)).collect::<Vec<_>>(), "row {m}");
        assert_eq!(js.iter().filter(|j| *j % 2 == 0).count(), 4);
        // The outermost (inserted) lines sit exactly on the window edges, Δz_l/Δz = ±1.
        assert_eq!(lines.first().unwrap().1, -1.0);
        assert_eq!(lines.last().unwrap().1, 1.0);
    }
    // Row 0 loses the lines below z = 0.
    assert_eq!(window_lines(&p, 0).len(), 6);
    // Without inserted slices: line k at z = (k + ½)Lz/K, 4 lines per interior window.
    let q = ReferenceParams { inserted: false, ..p };
    assert_eq!(q.line_count(), 256);
    assert_eq!(q.line_z(3), 3.5 / 256.0);
    assert_eq!(q.kappa(3), 3.0);
    assert_eq!(window_lines(&q, 10).len(), 4);
    assert_eq!(p.line_count(), 511);
    assert_eq!(p.kappa(7), 3.5);
}

// ---------------------------------------------------------------------------------------------
// The literal form is eq. (7) over particles

/// Eq. (7) cell by cell, as plainly as it can be written: distances in metres, every line,
/// every particle, no window bookkeeping shared with the module.
fn brute_force(frames: &[SurfaceFrame], chosen: &[usize], p: &ReferenceParams) -> Vec<Option<f64>> {
    let (dx, dz) = (p.length_x / p.columns as f64, p.length_z / p.rows as f64);
    let mut out = Vec::new();
    for m in 0..p.rows {
        for n in 0..p.columns {
            let (px, pz) = ((n as f64 + 0.5) * dx, (m as f64 + 0.5) * dz);
            let (mut num, mut den) = (0.0, 0.0);
            for (line, &s) in chosen.iter().enumerate() {
                let j = doubled(p, line);
                if z_offset(j, m, p).is_none() {
                    continue;
                }
                let z = (j + 1) as f64 * p.length_z / (2 * p.slices) as f64;
                for &[x, y] in &frames[s].surface {
                    if (x - px).abs() <= 1.5 * dx {
                        let g = (-(((x - px) / dx).powi(2) + ((z - pz) / dz).powi(2))
                            / (2.0 * p.sigma * p.sigma))
                            .exp();
                        num += g * y;
                        den += g;
                    }
                }
            }
            out.push((den > 0.0).then(|| num / den));
        }
    }
    out
}

#[test]
fn literal_form_matches_a_brute_force_reading_of_eq7() {
    let mut rng = SplitMix64::new(101);
    for inserted in [true, false] {
        let p = ReferenceParams { length_x: 2.0, length_z: 1.5, ..mesh(24, 16, 20, inserted) };
        let frames: Vec<SurfaceFrame> =
            (0..6).map(|_| random_frame(&mut rng, 60, (-0.1, 2.1), (0.2, 0.8))).collect();
        let chosen = random_line_frames(&mut rng, &p, frames.len());
        let field = heights_for_frames(&frames, &chosen, &p);
        let expected = brute_force(&frames, &chosen, &p);
        for (cell, want) in expected.iter().enumerate() {
            match want {
                None => {
                    assert!(field.empty[cell]);
                    assert_eq!(field.heights[cell], p.rest_level);
                }
                Some(h) => {
                    assert!(!field.empty[cell]);
                    let got = field.heights[cell];
                    assert!((got - h).abs() <= 1e-13 * h.abs(), "cell {cell}: {got} vs {h}");
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Separability (SPEC §3): separable vs literal ≤ 1e-12 relative

#[test]
fn separable_form_equals_literal_form() {
    let mut rng = SplitMix64::new(202);
    for (inserted, count) in [(true, 150), (false, 150), (true, 1500)] {
        let p = ReferenceParams { length_x: 3.0, length_z: 2.0, ..mesh(64, 48, 96, inserted) };
        let frames: Vec<SurfaceFrame> =
            (0..8).map(|_| random_frame(&mut rng, count, (-0.2, 3.2), (0.2, 0.8))).collect();
        let chosen = random_line_frames(&mut rng, &p, frames.len());
        let literal = heights_for_frames(&frames, &chosen, &p);
        let separable = heights_separable(&frames, &chosen, &p);
        assert_fields_close(&separable, &literal, 1e-12, &format!("inserted={inserted} count={count}"));
    }
    // Particles on the half-cell lattice: many sit exactly on a window edge (|u| = 1.5); both
    // forms must make the same closed-window decision.
    let p = mesh(32, 16, 16, true);
    let dx = p.cell_x();
    let frames: Vec<SurfaceFrame> = (0..3)
        .map(|s| SurfaceFrame {
            surface: (0..=64)
                .map(|i| [i as f64 * dx / 2.0, 0.3 + 0.01 * ((i * (s + 1)) % 7) as f64])
                .collect(),
            splash: vec![],
        })
        .collect();
    let chosen = random_line_frames(&mut rng, &p, frames.len());
    assert_fields_close(
        &heights_separable(&frames, &chosen, &p),
        &heights_for_frames(&frames, &chosen, &p),
        1e-12,
        "lattice",
    );
}

#[test]
fn profiles_are_the_x_part_of_the_kernel() {
    // One particle at the centre of column 5: Num = g_x(u)·y, Den = g_x(u) for u = 0, ±1,
    // nothing at |u| = 2 > 1.5.
    let p = mesh(16, 4, 4, true);
    let frame = SurfaceFrame {
        surface: vec![[5.5 * p.cell_x(), 0.4]],
        splash: vec![[5.5 * p.cell_x(), 3.0, 0.0, 0.0]],
    };
    let (num, den) = profiles(&frame, &p);
    let g1 = (-1.0_f64 / 8.0).exp();
    assert_eq!(den[5], 1.0);
    assert!((den[4] - g1).abs() < 1e-16 && (den[6] - g1).abs() < 1e-16);
    assert_eq!(den[3], 0.0);
    assert_eq!(den[7], 0.0);
    assert!((num[4] - 0.4 * g1).abs() < 1e-16);
}

// ---------------------------------------------------------------------------------------------
// Constant surface: h = c within 1e-15 |c|

#[test]
fn flat_surface_is_reproduced() {
    let mut rng = SplitMix64::new(303);
    let p = mesh(64, 64, 128, true);
    // 200 particles per frame give about 9 per window, 2 000 about 90 (≈ 800 terms per cell):
    // enough for plain summation to drift past 1e-15.
    for (count, c) in
        [(200, 0.731_058_578_630_004_9), (200, -3.3e-3), (2000, 12.5), (2000, 1.0e6 + 0.1), (2000, 0.1)]
    {
        let frames: Vec<SurfaceFrame> = (0..5)
            .map(|_| {
                let mut frame = random_frame(&mut rng, count, (0.0, 1.0), (0.0, 1.0));
                frame.surface.iter_mut().for_each(|particle| particle[1] = c);
                frame
            })
            .collect();
        let chosen = random_line_frames(&mut rng, &p, frames.len());
        for (form, field) in [
            ("literal", heights_for_frames(&frames, &chosen, &p)),
            ("separable", heights_separable(&frames, &chosen, &p)),
        ] {
            assert!(field.empty.iter().all(|e| !e), "{form}: dense frames leave no empty cell");
            let worst = field.heights.iter().map(|h| (h - c).abs()).fold(0.0, f64::max);
            assert!(worst <= 1e-15 * c.abs(), "{form} c={c} count={count}: |h − c| = {worst:e}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Splashes and empty windows

#[test]
fn splash_particles_never_enter_the_heights() {
    let mut rng = SplitMix64::new(404);
    let p = mesh(32, 16, 16, true);
    let frames: Vec<SurfaceFrame> =
        (0..4).map(|_| random_frame(&mut rng, 80, (0.0, 1.0), (0.2, 0.8))).collect();
    let bare: Vec<SurfaceFrame> =
        frames.iter().map(|f| SurfaceFrame { surface: f.surface.clone(), splash: vec![] }).collect();
    assert!(frames.iter().all(|f| !f.splash.is_empty()));
    let chosen = random_line_frames(&mut rng, &p, frames.len());
    assert_eq!(heights_for_frames(&frames, &chosen, &p), heights_for_frames(&bare, &chosen, &p));
    assert_eq!(heights_separable(&frames, &chosen, &p), heights_separable(&bare, &chosen, &p));
}

#[test]
fn empty_windows_report_the_rest_level() {
    let mut rng = SplitMix64::new(505);
    let rest_level = -0.125;
    // Particles only in x ∈ [0, 0.4]: columns whose 3Δx window misses them are empty.
    let p = ReferenceParams { rest_level, ..mesh(32, 8, 8, true) };
    let frames: Vec<SurfaceFrame> =
        (0..3).map(|_| random_frame(&mut rng, 100, (0.0, 0.4), (0.2, 0.8))).collect();
    let chosen = random_line_frames(&mut rng, &p, frames.len());
    let dx = p.cell_x();
    for field in [heights_for_frames(&frames, &chosen, &p), heights_separable(&frames, &chosen, &p)] {
        for m in 0..p.rows {
            for n in 0..p.columns {
                let reached = window_lines(&p, m).iter().any(|&(line, _)| {
                    frames[chosen[line]]
                        .surface
                        .iter()
                        .any(|&[x, _]| (x / dx - (n as f64 + 0.5)).abs() <= 1.5)
                });
                assert_eq!(field.empty_at(n, m), !reached, "cell ({n}, {m})");
                if !reached {
                    assert_eq!(field.height(n, m), rest_level);
                }
            }
        }
        let empties = field.empty.iter().filter(|e| **e).count();
        assert!(empties > 0 && empties < field.empty.len(), "{empties} empty cells");
    }

    // A frame with no surface particles (splashes only): every cell empty.
    let only_splash = SurfaceFrame { surface: vec![], splash: vec![[0.5, 0.5, 0.0, 0.0]] };
    let field = heights_for_frames(&[only_splash], &vec![0; p.line_count()], &p);
    assert!(field.empty.iter().all(|e| *e));
    assert!(field.heights.iter().all(|h| *h == rest_level));

    // Rows that no slice line reaches: K = 2 real slices at z = ¼, ¾ on a 16-row mesh.
    let sparse = ReferenceParams { rest_level, ..mesh(8, 16, 2, false) };
    let dense_frame = random_frame(&mut rng, 200, (0.0, 1.0), (0.2, 0.8));
    let field = heights_for_frames(&[dense_frame], &[0, 0], &sparse);
    for m in 0..16 {
        let row_has_line = [0usize, 2].iter().any(|&j| z_offset(j, m, &sparse).is_some());
        for n in 0..8 {
            assert_eq!(field.empty_at(n, m), !row_has_line, "cell ({n}, {m})");
        }
    }
    assert!(field.empty_at(0, 0) && !field.empty_at(0, 4));
}

// ---------------------------------------------------------------------------------------------
// Slice sampling, eq. (5): inserted slices, offset bound, monotonicity, policy

#[test]
fn inserted_slices_get_their_own_frames() {
    let noise = table(16, 32, 0.0, NoiseFilter::None, 606);
    let p = ReferenceParams { fluctuation: 0.5, speed: 8.0, ..mesh(16, 16, 32, true) };
    let frame_count = 200;
    // Every frame has the same particle x positions (4 per cell) and a flat height that names
    // the frame, y = s / 100: the height then reveals which frames the window mixed.
    let frames: Vec<SurfaceFrame> = (0..frame_count)
        .map(|s| SurfaceFrame {
            surface: (0..64).map(|i| [(i as f64 + 0.5) / 64.0, s as f64 / 100.0]).collect(),
            splash: vec![],
        })
        .collect();
    let tau = 5.25;
    let chosen = line_frames(&noise, tau, &p, frame_count);

    // Eq. (5) by hand at κ = j/2, from the table's entries.
    let n = |i: usize, k: usize| noise.values[(i % 16) * 32 + (k % 32)];
    for (j, &s) in chosen.iter().enumerate() {
        let (k0, fk) = (j / 2, if j % 2 == 1 { 0.5 } else { 0.0 });
        let along = |i: usize| (1.0 - fk) * n(i, k0) + fk * n(i, k0 + 1);
        let value = 0.75 * along(5) + 0.25 * along(6);
        let expected = ((tau + 0.5 * value) * 8.0 + 0.5).floor() as usize;
        assert_eq!(s, expected, "line {j}");
    }
    let own = (1..chosen.len() - 1)
        .step_by(2)
        .filter(|&j| chosen[j] != chosen[j - 1] && chosen[j] != chosen[j + 1])
        .count();
    assert!(own > 5, "only {own} inserted lines differ from both neighbours");

    // Heights: Σ_j g_z·y(s_j) / Σ_j g_z (the x part is the same in every frame and cancels).
    let field = heights_for_frames(&frames, &chosen, &p);
    let weighted = |heights_of_line: &dyn Fn(usize) -> f64, m: usize| {
        let (mut num, mut den) = (0.0, 0.0);
        for j in 0..p.line_count() {
            if let Some(offset) = z_offset(j, m, &p) {
                let dz = offset as f64 / (2 * p.slices) as f64;
                let g = (-(dz * dz) / 8.0).exp();
                num += g * heights_of_line(j);
                den += g;
            }
        }
        num / den
    };
    let own_height = |j: usize| chosen[j] as f64 / 100.0;
    let averaged_height = |j: usize| {
        if j % 2 == 1 { (chosen[j - 1] + chosen[j + 1]) as f64 / 200.0 } else { chosen[j] as f64 / 100.0 }
    };
    let mut distinguishable: f64 = 0.0;
    for m in 0..p.rows {
        let want = weighted(&own_height, m);
        for col in 0..p.columns {
            let got = field.height(col, m);
            assert!((got - want).abs() <= 1e-13 * want.abs(), "cell ({col}, {m}): {got} vs {want}");
        }
        distinguishable = distinguishable.max((weighted(&averaged_height, m) - want).abs());
    }
    // Averaging the neighbours instead would have given a visibly different field.
    assert!(distinguishable > 1e-3, "neighbour average indistinguishable: {distinguishable}");
}

#[test]
fn offset_is_bounded_by_f_a_peak_plus_half_exactly() {
    // Dyadic F, A and τ make τ·A and the bound exact, so the comparison needs no slack.
    for noise in [table(16, 256, 2.0, NoiseFilter::LowPass, 707), table(16, 64, 0.0, NoiseFilter::None, 708)]
    {
        let peak = noise.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(peak, 1.0);
        for fluctuation in [0.25, 0.5, 1.0] {
            for speed in [64.0, 4096.0] {
                let p = ReferenceParams { fluctuation, speed, ..mesh(8, 8, noise.slices, true) };
                // τA ≤ 16·4096 < S − 1, so clamping can only pull s towards τA.
                let frame_count = 1 << 20;
                let bound = fluctuation * speed * peak + 0.5;
                let mut largest: f64 = 0.0;
                for q in 0..=16 * 128 {
                    let tau = q as f64 / 128.0;
                    for (line, s) in line_frames(&noise, tau, &p, frame_count).into_iter().enumerate() {
                        let offset = (s as f64 - tau * speed).abs();
                        assert!(
                            offset <= bound,
                            "F={fluctuation} A={speed} τ={tau} line {line}: {offset} > {bound}"
                        );
                        largest = largest.max(offset);
                    }
                }
                // The bound is nearly reached: F really enters.
                assert!(largest >= 0.9 * fluctuation * speed, "largest offset {largest}");
            }
        }
    }
}

/// Smallest frame step `s(τ + δ) − s(τ)` over every line along a fine τ sweep that covers
/// every row and the wrap (τ ∈ [0, T + 1]); negative means a frame went backwards.
fn smallest_frame_step(noise: &NoiseTable, fluctuation: f64) -> i64 {
    let speed = 1.0e6; // a drop of (F·drop − 1)·A ≥ 10³ frames per row cannot hide
    let p = ReferenceParams { fluctuation, speed, ..mesh(8, 8, noise.slices, true) };
    let frame_count = ((noise.rows + 3) as f64 * speed) as usize; // never clamps above
    let steps_per_row = 64;
    let mut previous = line_frames(noise, 0.0, &p, frame_count);
    let mut smallest = i64::MAX;
    for q in 1..=(noise.rows + 1) * steps_per_row {
        let tau = q as f64 / steps_per_row as f64;
        let current = line_frames(noise, tau, &p, frame_count);
        for (now, before) in current.iter().zip(&previous) {
            smallest = smallest.min(*now as i64 - *before as i64);
        }
        previous = current;
    }
    smallest
}

#[test]
fn frames_are_monotone_iff_f_times_max_drop_is_at_most_one() {
    let mut constraint6_not_enough = false;
    for noise in [
        table(16, 32, 0.0, NoiseFilter::None, 801),
        table(16, 64, 1.0, NoiseFilter::None, 802),
        table(16, 256, 2.0, NoiseFilter::LowPass, 803),
    ] {
        let drop = noise.max_drop();
        let below = 0.999 / drop;
        let above = 1.001 / drop;
        assert!(noise.monotonicity(below).monotone && !noise.monotonicity(above).monotone);
        let step = smallest_frame_step(&noise, below);
        assert!(step >= 0, "β table drop {drop}: F = {below} went backwards by {step}");
        let step = smallest_frame_step(&noise, above);
        assert!(step < 0, "drop {drop}: F = {above} never went backwards");
        // F ≤ ½ suffices for any peak-normalised table.
        assert!(smallest_frame_step(&noise, 0.5) >= 0);
        let verdict = noise.monotonicity(above);
        constraint6_not_enough |= verdict.within_constraint6 && !verdict.monotone;
    }
    // The white table shows SPEC §5's point: F·max|N| ≤ 1 yet frames go backwards.
    assert!(constraint6_not_enough);
}

#[test]
fn clamp_and_wrap_policies_and_round_half_up() {
    let noise = table(16, 64, 2.0, NoiseFilter::LowPass, 909);
    let base = ReferenceParams { fluctuation: 0.3, speed: 10.0, ..mesh(8, 8, 64, true) };
    let frame_count = 50;
    let raw = |tau: f64, line: usize| -> i64 {
        ((tau + 0.3 * noise.bilinear(tau, line as f64 / 2.0)) * 10.0 + 0.5).floor() as i64
    };
    let clamp = ReferenceParams { policy: FramePolicy::Clamp, ..base };
    let wrap = ReferenceParams { policy: FramePolicy::Wrap, ..base };
    let (mut saw_above, mut saw_below) = (false, false);
    for tau in [0.0, 0.1, 7.0, 12.34] {
        for line in 0..base.line_count() {
            let s = raw(tau, line);
            saw_above |= s > 49;
            saw_below |= s < 0;
            assert_eq!(frame_of_line(&noise, tau, line, &clamp, frame_count) as i64, s.clamp(0, 49));
            assert_eq!(frame_of_line(&noise, tau, line, &wrap, frame_count) as i64, s.rem_euclid(50));
        }
    }
    assert!(saw_above && saw_below, "the sweep must leave [0, S−1] on both sides");

    // Ties go up: F = 0, A = 1 gives s = floor(τ + ½).
    let plain = ReferenceParams { fluctuation: 0.0, speed: 1.0, ..base };
    assert_eq!(frame_of_line(&noise, 2.5, 0, &plain, 10), 3);
    assert_eq!(frame_of_line(&noise, 2.499_999, 0, &plain, 10), 2);
    assert_eq!(frame_of_line(&noise, 9.5, 0, &plain, 10), 9); // 10 clamped to S − 1
    let plain_wrap = ReferenceParams { policy: FramePolicy::Wrap, ..plain };
    assert_eq!(frame_of_line(&noise, 9.5, 0, &plain_wrap, 10), 0); // 10 mod 10

    // A negative tie also goes up (floor(x + ½), not round-half-away): with N(0, 0) = −1,
    // F = ½, A = 5, τ = 0 the value is −2.5, so s = −2, wrapped to 8 (round() would give 7).
    let hand_made = NoiseTable { rows: 2, slices: 2, values: vec![-1.0, 0.5, 0.25, 1.0] };
    let tie =
        ReferenceParams { fluctuation: 0.5, speed: 5.0, policy: FramePolicy::Wrap, ..mesh(4, 4, 2, true) };
    assert_eq!(frame_of_line(&hand_made, 0.0, 0, &tie, 10), 8);
}

#[test]
fn heights_composes_eq5_and_eq7() {
    let mut rng = SplitMix64::new(1001);
    let noise = table(16, 32, 2.0, NoiseFilter::LowPass, 1002);
    let p = ReferenceParams { speed: 2.0, ..mesh(16, 16, 32, true) };
    let frames: Vec<SurfaceFrame> =
        (0..40).map(|_| random_frame(&mut rng, 60, (0.0, 1.0), (0.2, 0.8))).collect();
    let tau = 6.75;
    let chosen = line_frames(&noise, tau, &p, frames.len());
    assert_eq!(heights(&frames, &noise, tau, &p), heights_for_frames(&frames, &chosen, &p));
}

// ---------------------------------------------------------------------------------------------
// Parameters and speed

#[test]
fn every_bad_parameter_is_named() {
    let good = ReferenceParams::default();
    let cases = [
        (ReferenceParams { columns: 0, ..good }, "columns"),
        (ReferenceParams { rows: 0, ..good }, "rows"),
        (ReferenceParams { slices: 0, ..good }, "slices"),
        (ReferenceParams { length_x: 0.0, ..good }, "length_x"),
        (ReferenceParams { length_z: f64::NAN, ..good }, "length_z"),
        (ReferenceParams { sigma: 0.0, ..good }, "sigma"),
        (ReferenceParams { window_x: 0.5, ..good }, "window_x"),
        (ReferenceParams { window_z: 0.9, ..good }, "window_z"),
        (ReferenceParams { fluctuation: -0.1, ..good }, "fluctuation"),
        (ReferenceParams { speed: 0.0, ..good }, "speed"),
        (ReferenceParams { rest_level: f64::INFINITY, ..good }, "rest_level"),
    ];
    for (bad, field) in cases {
        let error = bad.validate().expect_err(field);
        assert_eq!(error.0.key, field);
        assert!(error.to_string().contains(field) && error.to_string().contains("allowed"));
    }
    assert!(good.validate().is_ok());
}

/// A paper-sized field (the size the speed/accuracy chart measures) is complete and inside
/// the particles' height range. Its time is printed for information only: timings belong to
/// the criterion benches, never to test assertions.
#[test]
fn paper_size_field_is_complete_and_within_the_particle_heights() {
    // 128 × 128 mesh, K = 256 with inserted slices, 300 surface particles per frame.
    let mut rng = SplitMix64::new(1111);
    let noise = table(16, 256, 2.0, NoiseFilter::LowPass, 1112);
    let p = ReferenceParams { speed: 4.0, ..ReferenceParams::default() };
    let frames: Vec<SurfaceFrame> =
        (0..80).map(|_| random_frame(&mut rng, 300, (0.0, 1.0), (0.2, 0.8))).collect();
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        let field = heights(&frames, &noise, 7.3, &p);
        best = best.min(start.elapsed().as_secs_f64());
        assert_eq!(field.heights.len(), 128 * 128);
        for (h, &empty) in field.heights.iter().zip(&field.empty) {
            assert!(
                empty || (0.2 - 1e-12..=0.8 + 1e-12).contains(h),
                "height {h} outside the particles' range"
            );
        }
    }
    println!("literal reference, 128×128, K = 256, 300 particles/frame: {:.1} ms", best * 1e3);
}
