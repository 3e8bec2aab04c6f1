//! Seamless loops at bake time (`[loop]`, issue 14): choose where the loop ends, cross-fade the
//! profiles over the overlap, and measure the seam.
//!
//! A blob of S frames played with `policy = "wrap"` runs from frame S − 1 into frame 0; for
//! simulated frames that is a jump between two unrelated states. With `[loop]` the baker
//!
//! 1. turns the overlap into L frames (`overlap_frames`, or `overlap_s / dt` rounded) and
//!    refuses it when it is less than one frame or more than a third of the frames;
//! 2. searches the end frame E over the last third of the frames before the overlap tail,
//!    `max(2L, S − L − ⌊S/3⌋) <= E <= S − L`, for the smallest distance
//!    `√(mean over i < L and the columns of (h_{E+i} − h_i)²)`, `h` the float64 column height
//!    `Σ g y / Σ g` of SPEC §3 (the rest level where a window is empty, as the core shows it):
//!    the continuation of the loop's end that is closest to its start over the whole
//!    cross-fade (ties go to the longer loop);
//! 3. stores E frames: stored frame `i < L` is the blend `(1 − w_i)·P_{E+i} + w_i·P_i` of the
//!    integer profiles `P = (Num, Den)` with `w_i = i/L`, and stored frame `i >= L` is
//!    simulation frame i. Stored frame 0 is simulation frame E exactly (w = 0), so the seam,
//!    stored frame E − 1 into stored frame 0, is the simulation's own step from E − 1 to E;
//!    the cross-fade then carries the continuation into the start, and from frame L on the
//!    blob is the simulation again.
//!
//! A blend of `(Num, Den)` pairs is itself an eq. (7) profile (the union of two particle
//! sets with their weights scaled by `1 − w` and `w`), so the core's integer path reads it
//! like any other frame. Splash particles cannot be blended: a blended frame keeps the
//! outgoing frame's (`E + i`) while `w < ½` and the incoming frame's (`i`) from the midpoint
//! on. Simulation frames past `E + L − 1` are not stored; the height quantum and the x-weight
//! bits are chosen over the frames `0..E + L` that the blob is made of.

use std::fmt;

use waveslice_core::profile::{MAX_HEIGHT_QUANTA, columns_in_window};
use waveslice_core::{Blob, Found};
use waveslice_frames::{FrameScales, SurfaceFrame};

use crate::animation::{AnimationSettings, LoopSettings, Overlap};

/// Fewest frames a loop needs: a one-frame cross-fade is at most a third of them.
pub const MIN_LOOP_FRAMES: usize = 3;

/// Why the frames cannot hold the `[loop]` asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoopError {
    /// Fewer frames than [`MIN_LOOP_FRAMES`].
    SceneTooShort {
        /// Frames given.
        frames: usize,
        /// Frames a loop needs.
        needed: usize,
    },
    /// The overlap rounds to no frame at the frames' `dt`.
    OverlapUnderOneFrame {
        /// `loop.overlap_s`.
        key: &'static str,
        /// Its value, s.
        value: f64,
        /// Seconds between frames.
        dt: f64,
    },
    /// The overlap is longer than a third of the frames.
    OverlapTooLong {
        /// `loop.overlap_s` or `loop.overlap_frames` (the default counts as `loop.overlap_s`).
        key: &'static str,
        /// Its value, in the key's unit.
        value: f64,
        /// The overlap in frames (rounded; a float, since `1e300` seconds are more frames
        /// than any integer holds).
        overlap_frames: f64,
        /// Frames given.
        frames: usize,
        /// The longest overlap these frames allow, frames.
        max_frames: usize,
        /// Seconds between frames.
        dt: f64,
    },
}

impl fmt::Display for LoopError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            LoopError::SceneTooShort { frames, needed } => write!(
                f,
                "[loop]: the scene has {frames} frames, too short to hold a loop (allowed: at least {needed} frames)"
            ),
            // `Found` prints the value as written (1e300, not 301 digits).
            LoopError::OverlapUnderOneFrame { key, value, dt } => write!(
                f,
                "{key} = {} is out of range: it rounds to 0 frames at dt = {dt} s (allowed: at least one frame, >= {} s)",
                Found::Float(value),
                dt / 2.0
            ),
            LoopError::OverlapTooLong { key, value, overlap_frames, frames, max_frames, dt } => write!(
                f,
                "{key} = {} is out of range: {} frames, more than a third of the {frames} frames \
                 (allowed: at most {max_frames} frames = {} s)",
                Found::Float(value),
                Found::Float(overlap_frames),
                max_frames as f64 * dt
            ),
        }
    }
}

impl std::error::Error for LoopError {}

/// The loop the baker chose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPlan {
    /// E: the stored frames, 0..E; simulation frame E is stored frame 0's outgoing side.
    pub end_frame: usize,
    /// L, frames of the cross-fade.
    pub overlap_frames: usize,
    /// The end frames searched, `first..=last`.
    pub searched: (usize, usize),
    /// RMS height difference between the blended pairs (frame E + i against frame i, i < L), m.
    pub distance_m: f64,
}

impl LoopPlan {
    /// Simulation frames the blob is made of: `0..E + L`.
    pub fn used_frames(&self) -> usize {
        self.end_frame + self.overlap_frames
    }
}

/// One frame the blob stores, by simulation frame index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StoredFrame {
    /// A simulation frame as it is.
    Copy(usize),
    /// `(1 − w)·outgoing + w·incoming` of the integer profiles, `w = weight_q16 / 2^16 < 1`
    /// ([`blend_profiles`]).
    Blend {
        /// The frame faded out (`E + i`).
        outgoing: usize,
        /// The frame faded in (`i`).
        incoming: usize,
        /// w in Q16, `0..65536`.
        weight_q16: u32,
    },
}

impl StoredFrame {
    /// The simulation frame whose splash particles this frame stores: the outgoing one while
    /// `w < ½`, the incoming one from the midpoint on.
    pub fn splash_source(self) -> usize {
        match self {
            StoredFrame::Copy(i) => i,
            StoredFrame::Blend { outgoing, incoming, weight_q16 } => {
                if weight_q16 < 1 << 15 {
                    outgoing
                } else {
                    incoming
                }
            }
        }
    }
}

/// What the blob stores: every frame as it is, or with `plan` the E frames of the loop.
pub fn stored_frames(frames: usize, plan: Option<&LoopPlan>) -> Vec<StoredFrame> {
    let Some(plan) = plan else { return (0..frames).map(StoredFrame::Copy).collect() };
    let overlap = plan.overlap_frames.max(1) as u64;
    (0..plan.end_frame)
        .map(|i| {
            if i < plan.overlap_frames {
                // w = i / L rounded to Q16: 0 for i = 0, below 2^16 for every i < L.
                let weight_q16 = ((((i as u64) << 17) + overlap) / (2 * overlap)) as u32;
                StoredFrame::Blend { outgoing: plan.end_frame + i, incoming: i, weight_q16 }
            } else {
                StoredFrame::Copy(i)
            }
        })
        .collect()
}

/// `out = (1 − w)·a + w·b` for `w = weight_q16 / 2^16` (`weight_q16 <= 65536`), per column:
/// `Den = floor(((2^16 − W)·Den_a + W·Den_b + 2^15) / 2^16)` and the same for `Num` (floor of
/// a signed `i64`, i.e. rounded half up), then `Num` clamped to `±32767·Den`, so the pair is a
/// mean of valid heights as the core's parse requires (`|Num| <= 32767·Den`).
///
/// Exact in `u64`/`i64` (the products are below 2^48). Both results lie between the inputs'
/// values, so `Den` fits `u16` and every column sum bound of the inputs holds for the blend.
/// The clamp only acts where rounding a small `Den` down leaves `|Num|` just past the bound.
///
/// Returns `false` (and leaves `out` untouched) if the slices' lengths differ.
pub fn blend_profiles(
    (den_a, num_a): (&[u16], &[i32]),
    (den_b, num_b): (&[u16], &[i32]),
    weight_q16: u32,
    (den_out, num_out): (&mut [u16], &mut [i32]),
) -> bool {
    let n = den_a.len();
    if [num_a.len(), den_b.len(), num_b.len(), den_out.len(), num_out.len()].iter().any(|&l| l != n) {
        return false;
    }
    let w = u64::from(weight_q16.min(1 << 16));
    let keep = (1u64 << 16) - w;
    for n in 0..n {
        let den = (keep * u64::from(den_a[n]) + w * u64::from(den_b[n]) + (1 << 15)) >> 16;
        let den = den.min(u64::from(u16::MAX)) as u16;
        let num = (keep as i64 * i64::from(num_a[n]) + w as i64 * i64::from(num_b[n]) + (1 << 15)) >> 16;
        let bound = i64::from(MAX_HEIGHT_QUANTA) * i64::from(den);
        den_out[n] = den;
        num_out[n] = num.clamp(-bound, bound) as i32;
    }
    true
}

/// Float64 column heights of one frame from the rest level, m: `Σ g(u) y / Σ g(u)` over the
/// surface particles in each column's x window (SPEC §3), 0 where the window is empty.
fn column_heights(
    frame: &SurfaceFrame,
    columns: usize,
    cell: f64,
    sigma: f64,
    half_window: f64,
    rest_level: f64,
) -> Vec<f64> {
    let mut num = vec![0.0f64; columns];
    let mut den = vec![0.0f64; columns];
    for &[x, y] in &frame.surface {
        for (n, u) in columns_in_window(x, cell, half_window, columns) {
            let g = libm::exp(-(u * u) / (2.0 * sigma * sigma));
            num[n] += g * (y - rest_level);
            den[n] += g;
        }
    }
    num.iter().zip(&den).map(|(&nu, &de)| if de > 0.0 { nu / de } else { 0.0 }).collect()
}

/// Chooses the loop for `frames` (see the module docs). The frames' values were checked by
/// the baker's settings validation and their reader; non-finite heights only make a
/// candidate's distance NaN, which is never chosen over a finite one.
///
/// # Errors
/// [`LoopError`] naming the key and its value.
pub fn plan_loop(
    frames: &[SurfaceFrame],
    scales: &FrameScales,
    settings: &AnimationSettings,
    looping: &LoopSettings,
) -> Result<LoopPlan, LoopError> {
    let count = frames.len();
    if count < MIN_LOOP_FRAMES {
        return Err(LoopError::SceneTooShort { frames: count, needed: MIN_LOOP_FRAMES });
    }
    let given = looping.overlap();
    // In frames, as a float until it is known to be in range: an overlap of 1e300 s is
    // 1e302 frames, which no integer holds.
    let overlap_f = match given {
        Overlap::Frames(f) => f64::from(f),
        Overlap::Seconds(s) => libm::round(s / scales.dt),
    };
    if overlap_f.is_nan() || overlap_f < 1.0 {
        return Err(LoopError::OverlapUnderOneFrame {
            key: given.key(),
            value: given.value(),
            dt: scales.dt,
        });
    }
    let max_frames = count / 3;
    if overlap_f > max_frames as f64 {
        return Err(LoopError::OverlapTooLong {
            key: given.key(),
            value: given.value(),
            overlap_frames: overlap_f,
            frames: count,
            max_frames,
            dt: scales.dt,
        });
    }
    // 1 <= L <= S / 3: exact as an integer.
    let overlap = overlap_f as usize;
    // 3L <= S, so last >= 2L >= first's lower bound: at least one candidate.
    let last = count - overlap;
    let first = (2 * overlap).max(last.saturating_sub(count / 3));
    let columns = settings.mesh.columns as usize;
    let cell = scales.length_x / columns as f64;
    let (sigma, half_window) = (settings.filter.sigma, settings.filter.window_x / 2.0);
    let heights = |i: usize| column_heights(&frames[i], columns, cell, sigma, half_window, scales.rest_level);
    let start: Vec<Vec<f64>> = (0..overlap).map(heights).collect();
    let tail: Vec<Vec<f64>> = (first..count).map(heights).collect();
    let mut best = (f64::INFINITY, last);
    // From the longest loop down, so a tie keeps the longer one.
    for end in (first..=last).rev() {
        let mut sum = 0.0;
        for (i, start_row) in start.iter().enumerate() {
            let row = &tail[end + i - first];
            sum += row.iter().zip(start_row).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
        }
        let distance = (sum / (overlap * columns) as f64).sqrt();
        if distance < best.0 {
            best = (distance, end);
        }
    }
    let (distance_m, end_frame) = best;
    Ok(LoopPlan { end_frame, overlap_frames: overlap, searched: (first, last), distance_m })
}

/// The change from each stored frame to the next, cyclically: entry s is the RMS over the
/// columns of `h_{s+1} − h_s` in height quanta, `h` the stored profile's column height
/// (`round(Num/Den)`; 0, the rest level, where `Den = 0`), and the last entry is the seam, frame S − 1
/// into frame 0. Empty for a blob without frames.
pub fn frame_changes<T: AsRef<[u8]>>(blob: &Blob<T>) -> Vec<f64> {
    let frames = blob.fields().frames;
    let columns = usize::from(blob.fields().columns);
    let heights = |s: u32| -> Vec<f64> {
        let Some(p) = blob.profile(s) else { return vec![0.0; columns] };
        // The stored column record's mean height (0 where Den = 0).
        (0..columns).map(|n| p.height(n).map_or(0.0, f64::from)).collect()
    };
    let first = heights(0);
    let mut previous = first.clone();
    (0..frames)
        .map(|s| {
            let next = if s + 1 < frames { heights(s + 1) } else { first.clone() };
            let sum: f64 = next.iter().zip(&previous).map(|(a, b)| (a - b) * (a - b)).sum();
            previous = next;
            (sum / columns.max(1) as f64).sqrt()
        })
        .collect()
}

/// The `p`-quantile (`0 < p <= 1`) of `values` by nearest rank: the `⌈p·n⌉`-th smallest.
/// NaN for no values.
pub fn percentile(values: &[f64], p: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = libm::ceil(p * sorted.len() as f64).max(1.0) as usize;
    sorted.get(rank - 1).copied().unwrap_or(f64::NAN)
}

/// The seam of a blob played with wrap, against its other frame-to-frame changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeamStats {
    /// RMS change from the last stored frame into the first, quanta.
    pub seam: f64,
    /// The 99th percentile of the other S − 1 frame-to-frame changes, quanta.
    pub p99: f64,
}

impl SeamStats {
    /// The seam's change against the blob's frame-to-frame changes ([`frame_changes`]).
    pub fn of<T: AsRef<[u8]>>(blob: &Blob<T>) -> SeamStats {
        let changes = frame_changes(blob);
        match changes.split_last() {
            Some((&seam, rest)) => SeamStats { seam, p99: percentile(rest, 0.99) },
            None => SeamStats { seam: 0.0, p99: f64::NAN },
        }
    }

    /// `seam / p99`: at most 1 means the seam is no larger than the 99th percentile of the
    /// steps elsewhere.
    pub fn ratio(&self) -> f64 {
        self.seam / self.p99
    }
}

/// Noise rows after which the whole picture repeats when a blob of `frames` frames is played
/// with wrap: the smallest `P` that is a multiple of the noise's period `T` (`noise_rows`)
/// and at which the frames have advanced by whole loops, `P·A ≡ 0 (mod S)`, with A exactly
/// as the core uses it (`speed_q16 / 2^16`): `P = T·i`, `i = S·2^16 / gcd(T·speed_q16, S·2^16)`.
/// That is `lcm(T, S/A)` for the rational S/A (`docs/decisions.md`, "Seamless loops").
pub fn picture_period_rows(noise_rows: u16, speed_q16: u32, frames: u32) -> u64 {
    let a = u128::from(noise_rows) * u128::from(speed_q16);
    let m = u128::from(frames.max(1)) << 16;
    let i = m / gcd(a, m).max(1);
    // T <= 65535 and i <= S·2^16 < 2^32: the product fits u64.
    (u128::from(noise_rows) * i) as u64
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The loop of a bake, for the user (in [`crate::baker::BakeReport`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopReport {
    /// What the baker chose.
    pub plan: LoopPlan,
    /// The simulation frames given (the stored ones are `plan.end_frame`).
    pub frames_given: usize,
    /// Seconds between frames.
    pub dt: f64,
    /// The seam and the other frame-to-frame changes of the stored profiles, quanta.
    pub seam: SeamStats,
    /// Metres per quantum, for [`Self::seam`].
    pub height_quantum: f64,
    /// The frames' loop, S/A noise rows.
    pub frame_period_rows: f64,
    /// The noise table's period, T rows.
    pub noise_period_rows: u16,
    /// [`picture_period_rows`]: when frames and noise are both back where they started.
    pub picture_period_rows: u64,
}

impl fmt::Display for LoopReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.plan;
        let q = self.height_quantum * 1e3;
        write!(
            f,
            "loop: {} of {} frames (end frame {} chosen of {}..={}), {}-frame cross-fade ({:.3} s), \
             distance {:.2} mm RMS; seam {:.3} mm against p99 {:.3} mm of the other steps (ratio {:.2}); \
             the frames repeat every {:.3} noise rows, the noise every {}, the whole picture every {}",
            p.end_frame,
            self.frames_given,
            p.end_frame,
            p.searched.0,
            p.searched.1,
            p.overlap_frames,
            p.overlap_frames as f64 * self.dt,
            p.distance_m * 1e3,
            self.seam.seam * q,
            self.seam.p99 * q,
            self.seam.ratio(),
            self.frame_period_rows,
            self.noise_period_rows,
            self.picture_period_rows,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_picture_period_is_the_lcm_of_the_noise_and_frame_periods() {
        // S/A = 1100/75 = 44/3 rows, T = 16: lcm(16, 44/3) = lcm(48, 44)/3 = 176.
        assert_eq!(picture_period_rows(16, 75 << 16, 1100), 176);
        // S/A = T: the picture repeats with the noise.
        assert_eq!(picture_period_rows(16, 16 << 16, 256), 16);
        // S/A = 2T.
        assert_eq!(picture_period_rows(16, 8 << 16, 256), 32);
        // A = 255/16 + a Q16 rounding: exact in the Q16 grid, so the period is long.
        let a = (255.0f64 / 16.0 * 65536.0).round() as u32;
        assert_eq!(a, 1_044_480);
        assert_eq!(picture_period_rows(16, a, 255), 16);
        assert_eq!(picture_period_rows(16, a, 200), 16 * 200 / 5);
    }

    #[test]
    fn the_blend_weights_run_from_the_outgoing_frame_to_just_before_the_incoming_one() {
        let plan = LoopPlan { end_frame: 10, overlap_frames: 3, searched: (6, 10), distance_m: 0.0 };
        let stored = stored_frames(13, Some(&plan));
        assert_eq!(stored.len(), 10);
        assert_eq!(stored[0], StoredFrame::Blend { outgoing: 10, incoming: 0, weight_q16: 0 });
        assert_eq!(stored[1], StoredFrame::Blend { outgoing: 11, incoming: 1, weight_q16: 21845 });
        assert_eq!(stored[2], StoredFrame::Blend { outgoing: 12, incoming: 2, weight_q16: 43691 });
        assert_eq!(stored[3], StoredFrame::Copy(3));
        assert_eq!(stored[9], StoredFrame::Copy(9));
        let splash: Vec<usize> = stored.iter().map(|s| s.splash_source()).collect();
        assert_eq!(splash, [10, 11, 2, 3, 4, 5, 6, 7, 8, 9]);
        assert_eq!(stored_frames(4, None), (0..4).map(StoredFrame::Copy).collect::<Vec<_>>());
    }

    #[test]
    fn a_blend_is_exact_at_its_ends_and_always_a_valid_profile() {
        let a = ([1000u16, 0, 7, 65535], [1000 * 32000i32, 0, -7 * 32767, 65535 * -32767]);
        let b = ([3u16, 500, 0, 65535], [3 * -32767i32, 500 * 12, 0, 65535 * 32767]);
        let (mut den, mut num) = ([0u16; 4], [0i32; 4]);
        assert!(blend_profiles((&a.0, &a.1), (&b.0, &b.1), 0, (&mut den, &mut num)));
        assert_eq!((den, num), a);
        assert!(blend_profiles((&a.0, &a.1), (&b.0, &b.1), 1 << 16, (&mut den, &mut num)));
        assert_eq!((den, num), b);
        // Every weight of the small domain: |Num| <= 32767 Den, and within rounding of the
        // float blend where no clamp acts.
        for w in (0..=1u32 << 16).step_by(97) {
            assert!(blend_profiles((&a.0, &a.1), (&b.0, &b.1), w, (&mut den, &mut num)));
            for n in 0..4 {
                assert!(i64::from(num[n]).abs() <= 32767 * i64::from(den[n]), "w {w} column {n}");
                let t = f64::from(w) / 65536.0;
                let exact = (1.0 - t) * f64::from(a.0[n]) + t * f64::from(b.0[n]);
                assert!((f64::from(den[n]) - exact).abs() <= 0.5, "w {w} column {n}");
            }
        }
        assert!(!blend_profiles((&a.0, &a.1), (&b.0[..3], &b.1), 0, (&mut den, &mut num)));
    }

    #[test]
    fn percentile_is_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 0.99), 99.0);
        assert_eq!(percentile(&v, 1.0), 100.0);
        assert_eq!(percentile(&[5.0], 0.99), 5.0);
        assert!(percentile(&[], 0.99).is_nan());
    }
}
