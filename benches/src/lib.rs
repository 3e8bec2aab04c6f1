//! Shared fixtures of the benchmarks and of the speed-against-accuracy chart
//! (`src/bin/speed_accuracy.rs`).
//!
//! Everything runs on the built-in synthetic scene ([`SyntheticWave::default`], 256 frames) with
//! the paper's surging parameters (Table 4/5: LPF, c = K/2, β = 2, F = 0.3, σ = 2, window
//! 3Δx × 2Δz), at the paper's mesh size 128 × 128. The methods compared:
//!
//! | method | where |
//! |---|---|
//! | float64 literal eq. (7) over particles (the yardstick) | [`reference::heights_for_frames`] |
//! | float64 separable form, profiles built per call | [`reference::heights_separable`] |
//! | float64 separable form, profiles baked once | [`separable`] |
//! | fixed-point core, K = 256 with inserted slices | [`waveslice_core::Animator`] |
//! | fixed-point core, K = 256 without inserted slices | the same, blob baked with `inserted = false` |
//! | fixed-point core, K = 128 | the same, blob baked at K = 128 |
//! | **wrong on purpose**: normalise each slice, then average in z (SPEC §3) | [`normalise_first_shortcut`] |
//! | **wrong on purpose**: inserted slice = mean of its neighbours' profiles (SPEC §5) | [`ghost_inserted_shortcut`] |
//!
//! The two shortcuts exist only to be measured: they are what a reader of the paper might
//! write, and SPEC §3 and §5 say why they are not eq. (7).

use waveslice_bake::animation::AnimationSettings;
use waveslice_bake::baker::bake_sequence;
use waveslice_bake::reference::{self, ReferenceParams};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::fixed_point::Q16_ONE;
use waveslice_core::{Animator, Blob};
use waveslice_frames::synthetic::SyntheticWave;
use waveslice_frames::{FrameSequence, SurfaceFrame};

/// Mesh side N = M of every benchmark here (the paper's 128 × 128).
pub const SIDE: usize = 128;

/// Criterion ids (`full_id`) of the benchmarks the chart reads, in table order.
pub mod ids {
    /// The criterion group of the two float64 reference functions (flat sampling: slow calls).
    pub const REFERENCE_GROUP: &str = "f64 reference";
    /// The float64 literal eq. (7), one rayon thread (function id in [`REFERENCE_GROUP`]).
    pub const REFERENCE_LITERAL_FN: &str = "literal eq7 128x128 K=256 (1 thread)";
    /// `reference::heights_separable`, one rayon thread: it builds the profiles it needs per call.
    pub const REFERENCE_SEPARABLE_FN: &str = "separable 128x128 K=256 (1 thread, profiles per call)";
    /// Full id of [`REFERENCE_LITERAL_FN`].
    pub const REFERENCE_LITERAL: &str = "f64 reference/literal eq7 128x128 K=256 (1 thread)";
    /// Full id of [`REFERENCE_SEPARABLE_FN`].
    pub const REFERENCE_SEPARABLE: &str =
        "f64 reference/separable 128x128 K=256 (1 thread, profiles per call)";
    /// [`super::separable`] on baked profiles.
    pub const SEPARABLE_BAKED: &str = "f64 separable baked profiles 128x128 K=256";
    /// The core at the paper's sizes; this id is `benches/animation_step.rs`'s.
    pub const CORE: &str = "frame 128x128 K=256 (set_clock + all rows)";
    /// The core without inserted slices.
    pub const CORE_NO_INSERTED: &str = "core frame 128x128 K=256 no inserted slices";
    /// The core at K = 128.
    pub const CORE_K128: &str = "core frame 128x128 K=128";
    /// [`super::normalise_first_shortcut`].
    pub const NORMALISE_FIRST: &str = "f64 normalise-first shortcut 128x128 K=256";
    /// [`super::ghost_inserted_shortcut`].
    pub const GHOST_INSERTED: &str = "f64 ghost inserted shortcut 128x128 K=256";
}

/// The synthetic wave and its frames (the same scene `animation_step.rs` benchmarks).
pub fn scene() -> (SyntheticWave, FrameSequence) {
    let wave = SyntheticWave::default();
    let sequence = FrameSequence { scales: wave.scales(), frames: wave.frames() };
    (wave, sequence)
}

/// The paper's surging settings at `SIDE × SIDE`, K = `slices`, with the 16 noise rows spanning
/// the stored frames (as `animation_step.rs` sets them).
pub fn surging_settings(sequence: &FrameSequence, slices: u32, inserted: bool) -> AnimationSettings {
    let mut settings = AnimationSettings::default();
    settings.mesh.columns = SIDE as u32;
    settings.mesh.rows = SIDE as u32;
    settings.slices.count = slices;
    settings.slices.inserted = inserted;
    settings.noise.cutoff = slices as f64 / 2.0;
    settings.sampling.speed = Some((sequence.frames.len() as f64 - 1.0) / settings.noise.rows as f64);
    settings
}

/// Bakes the scene at K = `slices`; panics with the baker's message on failure.
pub fn surging_blob(sequence: &FrameSequence, slices: u32, inserted: bool) -> Vec<u8> {
    let settings = surging_settings(sequence, slices, inserted);
    bake_sequence(sequence, &settings).unwrap_or_else(|e| panic!("bake failed: {e}")).0
}

/// Parses a blob baked by [`surging_blob`] (panics if it does not parse).
pub fn parse(bytes: &[u8]) -> Blob<&[u8]> {
    Blob::new_checked(bytes).unwrap_or_else(|e| panic!("blob does not parse: {e:?}"))
}

/// One core animation step as the benchmarks time it: `set_clock`, then every row into `field`.
pub fn core_frame<const N: usize, const M: usize, const K: usize>(
    animator: &mut Animator<'_, N, M, K>,
    tau: U16F16,
    field: &mut [[i16; N]],
) {
    animator.set_clock(tau);
    let mut row = [0i16; N];
    for (m, out) in field.iter_mut().enumerate().take(M) {
        // `m < M` by construction, so the row is always in range.
        if animator.row(m, &mut row).is_ok() {
            *out = row;
        }
    }
}

/// A core field converted to metres, row-major `m * N + n` like [`reference::ReferenceField`].
pub fn core_heights_m<const N: usize>(field: &[[i16; N]], rest_level: f64, quantum: f64) -> Vec<f64> {
    field.iter().flatten().map(|&q| rest_level + q as f64 * quantum).collect()
}

/// Every frame's column profiles `(Num, Den)` of SPEC §3, computed once (what the baker stores,
/// in float64), by [`reference::profiles`].
#[derive(Debug, Clone)]
pub struct BakedProfiles {
    /// `Num[s][n]`, m.
    pub num: Vec<Vec<f64>>,
    /// `Den[s][n]`, dimensionless.
    pub den: Vec<Vec<f64>>,
}

impl BakedProfiles {
    /// Profiles of every frame (they depend on N, σ and `window_x`, not on K or M).
    pub fn new(frames: &[SurfaceFrame], p: &ReferenceParams) -> Self {
        let (num, den) = frames.iter().map(|frame| reference::profiles(frame, p)).unzip();
        BakedProfiles { num, den }
    }
}

/// The z side of eq. (7) for one geometry: per mesh row, the slice lines in its window with
/// their weights `g_z = exp(−(Δz/Δz_cell)²/(2σ²))` (precomputed, as the core precomputes its
/// integer kernel).
#[derive(Debug, Clone)]
pub struct ZWindows {
    /// `rows[m]` = `(line, g_z)` in ascending line order, from [`reference::window_lines`].
    pub rows: Vec<Vec<(usize, f64)>>,
    /// Mesh columns N.
    pub columns: usize,
    /// Height of an empty window, m.
    pub rest_level: f64,
}

impl ZWindows {
    /// The windows of every mesh row of `p`.
    pub fn new(p: &ReferenceParams) -> Self {
        let two_sigma_squared = 2.0 * p.sigma * p.sigma;
        let rows = (0..p.rows)
            .map(|m| {
                reference::window_lines(p, m)
                    .into_iter()
                    .map(|(line, dz)| (line, (-(dz * dz) / two_sigma_squared).exp()))
                    .collect()
            })
            .collect();
        ZWindows { rows, columns: p.columns, rest_level: p.rest_level }
    }
}

/// The separable form of eq. (7) on baked profiles, in float64 with plain sums:
/// `h = Σ_j g_z Num_{s_j}[n] / Σ_j g_z Den_{s_j}[n]` (SPEC §3, §6). Row-major heights in m.
///
/// # Panics
/// If a line of a window has no entry in `line_frames` or its frame has no profile.
pub fn separable(profiles: &BakedProfiles, z: &ZWindows, line_frames: &[usize]) -> Vec<f64> {
    let n_cols = z.columns;
    let mut out = Vec::with_capacity(z.rows.len() * n_cols);
    let mut num = vec![0.0f64; n_cols];
    let mut den = vec![0.0f64; n_cols];
    for window in &z.rows {
        num.fill(0.0);
        den.fill(0.0);
        for &(line, weight) in window {
            let s = line_frames[line];
            for ((a, b), (pn, pd)) in
                num.iter_mut().zip(den.iter_mut()).zip(profiles.num[s].iter().zip(&profiles.den[s]))
            {
                *a += weight * pn;
                *b += weight * pd;
            }
        }
        out.extend(num.iter().zip(&den).map(|(&a, &b)| if b > 0.0 { a / b } else { z.rest_level }));
    }
    out
}

/// **Wrong on purpose** (SPEC §3): normalise each slice line's profile to a height first,
/// `h_j[n] = Num_{s_j}[n] / Den_{s_j}[n]`, then take the g_z-weighted mean of those heights over
/// the lines of the window (lines whose x window is empty are skipped). This drops the particle
/// counts from the z average, so it is not eq. (7).
///
/// # Panics
/// As [`separable`].
pub fn normalise_first_shortcut(profiles: &BakedProfiles, z: &ZWindows, line_frames: &[usize]) -> Vec<f64> {
    let n_cols = z.columns;
    let mut out = Vec::with_capacity(z.rows.len() * n_cols);
    let mut num = vec![0.0f64; n_cols];
    let mut den = vec![0.0f64; n_cols];
    for window in &z.rows {
        num.fill(0.0);
        den.fill(0.0);
        for &(line, weight) in window {
            let s = line_frames[line];
            for ((a, b), (pn, pd)) in
                num.iter_mut().zip(den.iter_mut()).zip(profiles.num[s].iter().zip(&profiles.den[s]))
            {
                if *pd > 0.0 {
                    *a += weight * (pn / pd);
                    *b += weight;
                }
            }
        }
        out.extend(num.iter().zip(&den).map(|(&a, &b)| if b > 0.0 { a / b } else { z.rest_level }));
    }
    out
}

/// **Wrong on purpose** (SPEC §5): every inserted line (odd doubled index `j`) shows no frame
/// of its own but the mean of its two real neighbours' profiles,
/// `(Num_{s_{j−1}} + Num_{s_{j+1}})/2` and likewise `Den`; real lines are as in eq. (7). A moving
/// front then appears twice at half height (ghosts). `z` must have inserted lines.
///
/// # Panics
/// As [`separable`].
pub fn ghost_inserted_shortcut(profiles: &BakedProfiles, z: &ZWindows, line_frames: &[usize]) -> Vec<f64> {
    let n_cols = z.columns;
    let mut out = Vec::with_capacity(z.rows.len() * n_cols);
    let mut num = vec![0.0f64; n_cols];
    let mut den = vec![0.0f64; n_cols];
    let add = |num: &mut [f64], den: &mut [f64], s: usize, weight: f64| {
        for ((a, b), (pn, pd)) in
            num.iter_mut().zip(den.iter_mut()).zip(profiles.num[s].iter().zip(&profiles.den[s]))
        {
            *a += weight * pn;
            *b += weight * pd;
        }
    };
    for window in &z.rows {
        num.fill(0.0);
        den.fill(0.0);
        for &(line, weight) in window {
            if line % 2 == 0 {
                add(&mut num, &mut den, line_frames[line], weight);
            } else {
                add(&mut num, &mut den, line_frames[line - 1], 0.5 * weight);
                add(&mut num, &mut den, line_frames[line + 1], 0.5 * weight);
            }
        }
        out.extend(num.iter().zip(&den).map(|(&a, &b)| if b > 0.0 { a / b } else { z.rest_level }));
    }
    out
}

/// The K = 128 lines' frames taken from the K = 256 lines at the same z.
///
/// Line `j` of K slices lies at `z = (j + 1)·Lz/(2K)`, so K = 128 line `j'` lies exactly on
/// K = 256 line `2j' + 1` (an inserted slice there). Giving it that line's frame lets the
/// K = 128 reconstruction be compared cell by cell with the K = 256 reference: the difference is
/// then the lost z resolution, not a different random draw of frames.
pub fn halved_line_frames(frames_k256: &[usize]) -> Vec<usize> {
    (0..frames_k256.len() / 2).map(|j| frames_k256[2 * j + 1]).collect()
}

/// Max |error| and RMS error of `got` against `expected` (same layout), in the units given.
pub fn error_stats(got: &[f64], expected: &[f64]) -> (f64, f64) {
    assert_eq!(got.len(), expected.len(), "fields of different sizes");
    let (max, sum_sq) = got
        .iter()
        .zip(expected)
        .fold((0.0f64, 0.0f64), |(max, sq), (a, b)| ((a - b).abs().max(max), sq + (a - b) * (a - b)));
    (max, (sum_sq / got.len() as f64).sqrt())
}

/// Clocks τ (noise rows) at which the chart measures accuracy: 8 clocks spread over the 16 rows.
pub fn accuracy_clocks() -> Vec<U16F16> {
    (0..8).map(|i| U16F16::from_num(0.37 + 1.93 * i as f64)).collect()
}

/// Clocks the benchmarks cycle through (Q16.16 bits), as `animation_step.rs` steps them.
pub fn bench_clock_step(clock: &mut u32) -> U16F16 {
    *clock = clock.wrapping_add(40_503) % (16 * Q16_ONE);
    U16F16::from_bits(*clock)
}
