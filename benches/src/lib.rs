//! Shared fixtures of the benchmarks and of the speed-against-accuracy chart
//! (`src/bin/speed_accuracy/`).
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
//! | fixed-point core, K = 256 with inserted slices | [`waveslice_core::Surge`] |
//! | fixed-point core, K = 256 without inserted slices | the same, blob baked with `inserted = false` |
//! | fixed-point core, K = 128 | the same, blob baked at K = 128 |
//! | fixed-point core variants: x-weight bits, window, stored-frame stride | [`CORE_VARIANTS`] |
//! | **wrong on purpose**: normalise each slice, then average in z (SPEC §3) | [`normalise_first_shortcut`] |
//! | **wrong on purpose**: inserted slice = mean of its neighbours' profiles (SPEC §5) | [`ghost_inserted_shortcut`] |
//!
//! The two shortcuts exist only to be measured: they are what a reader of the paper might
//! write, and SPEC §3 and §5 say why they are not eq. (7).
//!
//! Two speed-only reference lines solve another problem (no accuracy against eq. (7)):
//! [`speed_refs::IntegerRipple`] (the classic two-buffer integer ripple effect) and
//! [`speed_refs::FftOcean`] (a height-only Tessendorf FFT ocean).

pub mod speed_refs;

use waveslice_bake::animation::AnimationSettings;
use waveslice_bake::baker::bake_sequence;
use waveslice_bake::reference::{self, ReferenceParams};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::fixed_point::Q16_ONE;
use waveslice_core::{Blob, Surge};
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
    /// [`super::speed_refs::IntegerRipple::step`] (speed only).
    pub const INTEGER_RIPPLE: &str = "speed ref: integer ripple effect 128x128 i16";
    /// [`super::speed_refs::FftOcean::frame`] (speed only).
    pub const FFT_OCEAN: &str = "speed ref: FFT ocean 128x128 f32";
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

/// Every `stride`-th frame of `sequence` (frames 0, s, 2s, …), `dt` scaled by `stride`: what
/// storing a frame every `stride` steps (`[simulation] stride` of a scene file) would have
/// given. Stored frame `i` of the result is frame `i · stride` of `sequence`.
///
/// # Panics
/// If `stride` is 0.
pub fn subsample(sequence: &FrameSequence, stride: usize) -> FrameSequence {
    assert!(stride >= 1, "a stride of 0 keeps no frame");
    let mut scales = sequence.scales;
    scales.dt *= stride as f64;
    FrameSequence { scales, frames: sequence.frames.iter().step_by(stride).cloned().collect() }
}

/// One fixed-point core variant on the chart: the paper's surging bake of [`scene`] with one
/// setting changed. The default ([`CoreVariant::PAPER`]) is what every scene ships with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoreVariant {
    /// Row label of the chart and the table.
    pub label: &'static str,
    /// Criterion id (`full_id`) of its frame benchmark.
    pub id: &'static str,
    /// Real slices K: 256 or 128 (the chart instantiates `Surge` for these two).
    pub slices: u32,
    /// Inserted slices (Fig. 7).
    pub inserted: bool,
    /// `filter.max_weight_bits_x`: the cap on the baker's x-weight bits (14: no cap).
    pub max_weight_bits_x: u32,
    /// Full window `(window_x, window_z)` in cells.
    pub window: (f64, f64),
    /// Stored-frame stride: every `stride`-th frame is kept and A is divided by `stride`, so
    /// the animation plays at the same rate.
    pub stride: usize,
}

impl CoreVariant {
    /// The paper's settings (Table 4/5, SPEC §6): K = 256 with inserted slices, window
    /// 3Δx × 2Δz, the largest x-weight bits the frames allow, every frame kept.
    pub const PAPER: CoreVariant = CoreVariant {
        label: "core K=256",
        id: ids::CORE,
        slices: 256,
        inserted: true,
        max_weight_bits_x: 14,
        window: (3.0, 2.0),
        stride: 1,
    };

    /// The settings of this variant for the full `sequence` (before [`subsample`]).
    pub fn settings(&self, sequence: &FrameSequence) -> AnimationSettings {
        let mut settings = surging_settings(sequence, self.slices, self.inserted);
        settings.filter.max_weight_bits_x = self.max_weight_bits_x;
        (settings.filter.window_x, settings.filter.window_z) = self.window;
        // The same clock shows the same instant: A in stored frames per row shrinks by the stride.
        settings.sampling.speed = settings.sampling.speed.map(|a| a / self.stride as f64);
        settings
    }

    /// Bakes the variant from the full `sequence`; panics with the baker's message on failure.
    pub fn blob(&self, sequence: &FrameSequence) -> Vec<u8> {
        let settings = self.settings(sequence);
        let frames = subsample(sequence, self.stride);
        bake_sequence(&frames, &settings).unwrap_or_else(|e| panic!("bake of {} failed: {e}", self.label)).0
    }
}

/// The core variants of the chart, in table order; the first is [`CoreVariant::PAPER`].
pub const CORE_VARIANTS: &[CoreVariant] = &{
    const P: CoreVariant = CoreVariant::PAPER;
    [
        P,
        CoreVariant {
            label: "core K=256, no inserted slices",
            id: ids::CORE_NO_INSERTED,
            inserted: false,
            ..P
        },
        CoreVariant { label: "core K=128", id: ids::CORE_K128, slices: 128, ..P },
        CoreVariant {
            label: "core q_x=10",
            id: "core frame 128x128 K=256 q_x<=10",
            max_weight_bits_x: 10,
            ..P
        },
        CoreVariant { label: "core q_x=8", id: "core frame 128x128 K=256 q_x<=8", max_weight_bits_x: 8, ..P },
        CoreVariant { label: "core q_x=6", id: "core frame 128x128 K=256 q_x<=6", max_weight_bits_x: 6, ..P },
        CoreVariant {
            label: "core window 2x1.5",
            id: "core frame 128x128 K=256 window 2x1.5",
            window: (2.0, 1.5),
            ..P
        },
        CoreVariant {
            label: "core window 1.5x1",
            id: "core frame 128x128 K=256 window 1.5x1",
            window: (1.5, 1.0),
            ..P
        },
        CoreVariant { label: "core stride 2", id: "core frame 128x128 K=256 stride 2", stride: 2, ..P },
        CoreVariant { label: "core stride 4", id: "core frame 128x128 K=256 stride 4", stride: 4, ..P },
        CoreVariant { label: "core stride 8", id: "core frame 128x128 K=256 stride 8", stride: 8, ..P },
    ]
};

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
    animator: &mut Surge<'_, N, M, K>,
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

/// The `q`-quantile (0 ≤ q ≤ 1) of `values` by the nearest-rank rule: the smallest value with
/// at least `ceil(q · n)` values at or below it (`q = 0.999` gives p99.9). `values` is sorted in
/// place; NaN for an empty slice.
pub fn quantile(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let rank = ((q.clamp(0.0, 1.0) * values.len() as f64).ceil() as usize).max(1);
    values[rank - 1]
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantile_is_the_nearest_rank() {
        let mut v: Vec<f64> = (1..=1000).rev().map(f64::from).collect();
        assert_eq!(quantile(&mut v, 0.999), 999.0);
        assert_eq!(quantile(&mut v, 1.0), 1000.0);
        assert_eq!(quantile(&mut v, 0.0), 1.0);
        assert_eq!(quantile(&mut v[..1], 0.5), 1.0);
        assert!(quantile(&mut [], 0.5).is_nan());
    }

    #[test]
    fn a_strided_bake_shows_the_same_instant_as_the_full_one() {
        // Frame i of a stride-s blob is frame i·s of the full one, and A shrinks by s (exactly:
        // A = 255/16 and A/s are dyadic). With x = τ + F·N, the full blob shows
        // round(x·A) and the strided one round(x·A/s), so |strided·s − full| <= s/2 + 1/2,
        // i.e. <= s/2 in integers for even s, away from the clamp at the last kept frame
        // (the accuracy clocks reach x·A <= 227, below frame 248 = 31·8).
        let (_, sequence) = scene();
        let full_bytes = CoreVariant::PAPER.blob(&sequence);
        let full = parse(&full_bytes);
        let mut a = Box::new(
            Surge::<SIDE, SIDE, 256>::new(full, waveslice_core::Settings::from_blob(&full)).unwrap(),
        );
        for stride in [2usize, 4, 8] {
            let variant = CoreVariant { stride, ..CoreVariant::PAPER };
            let bytes = variant.blob(&sequence);
            let blob = parse(&bytes);
            assert_eq!(blob.fields().frames as usize, sequence.frames.len().div_ceil(stride));
            let mut b = Box::new(
                Surge::<SIDE, SIDE, 256>::new(blob, waveslice_core::Settings::from_blob(&blob)).unwrap(),
            );
            for tau in accuracy_clocks() {
                a.set_clock(tau);
                b.set_clock(tau);
                for j in 0..2 * 256 - 1 {
                    let (fa, fb) = (a.line_frame(j).unwrap() as i64, b.line_frame(j).unwrap() as i64);
                    let bound = stride as i64 / 2;
                    assert!(
                        (fb * stride as i64 - fa).abs() <= bound,
                        "stride {stride}, line {j}: {fb}·{stride} vs {fa}"
                    );
                }
            }
        }
    }

    #[test]
    fn variants_bake_what_they_say() {
        let (_, sequence) = scene();
        for v in CORE_VARIANTS {
            let bytes = v.blob(&sequence);
            let f = *parse(&bytes).fields();
            assert_eq!((f.slices as u32, f.inserted), (v.slices, v.inserted), "{}", v.label);
            assert!(f.weight_bits_x as u32 <= v.max_weight_bits_x, "{}", v.label);
            assert_eq!(f.window_x_q16, waveslice_core::fixed_point::to_q16(v.window.0), "{}", v.label);
            assert_eq!(f.window_z_q16, waveslice_core::fixed_point::to_q16(v.window.1), "{}", v.label);
        }
        let ids: std::collections::HashSet<_> = CORE_VARIANTS.iter().map(|v| v.id).collect();
        assert_eq!(ids.len(), CORE_VARIANTS.len(), "criterion ids are unique");
    }
}
