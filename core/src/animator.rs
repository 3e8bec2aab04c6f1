//! The per-frame animation step: slice sampling, then reconstruction by eq. (7) (SPEC §5–6).
//!
//! All state lives in [`Animator`], sized by its const generics; nothing allocates and the
//! per-frame path ([`Animator::set_clock`], [`Animator::row`], [`Animator::fill`]) uses
//! integers only.
//!
//! # Reconstruction in integers
//!
//! Slice line `j` (doubled index; even: real slice `j/2`, odd: inserted) lies at
//! `z_j = (j + 1) · Lz / (2K)`; mesh row `m` has its centre at `(2m + 1) · Lz / (2M)`. A line
//! is in row m's window iff `|d| <= window_z · K` with `d = (j + 1)·M − (2m + 1)·K`, an
//! integer test, and its distance in cells is `d / (2K)`. `d` is always a multiple of
//! `g = gcd(M, K)`, so the z kernel is a table over `d / g` built once at construction.
//!
//! Per row, over the lines of its window (at most `L` of them), from each line's column record
//! (`Den` and the mean height `h`, [`ColumnRecord`]) and `a = w_z · Den`:
//! `S_den[n] = Σ a` and `S_num[n] = Σ floor(a · h / 2^16)`. The z weights have `q_z` bits with
//! `L · 2^q_z <= 16383` ([`MAX_WEIGHT_SUM`]; 10 bits at the paper's window of 9 lines) and
//! `Den <= 32767`, so `a < 2^29`, `S_den < 2^29` and `-S_den / 2 - L <= S_num < S_den / 2`
//! (every `h <= 32767`): no overflow for any validated blob. Neighbouring lines that show the
//! same frame are one line with their summed weight (exact). Then the exact rounded mean per
//! cell, `h = round(S_num · 2^16 / S_den)` ([`mean_from_row_sums`]: two 32-bit divisions, so
//! that the Cortex-M4 needs no 64-bit arithmetic; 64-bit hosts compute the same integer with
//! one 64-bit division).
//!
//! That is eq. (7) with the integer weights `w_x · w_z` but for two roundings before the final
//! one, each bounded: `h` per column (half a quantum, at bake) and the floor in `S_num`
//! (below `L · 2^16 / S_den` quanta, largest for a window whose only particles sit at its
//! edges). An empty window (`S_den = 0`) gives the rest level (0) and is counted in the
//! [`RowReport`].

use fixed::types::{U2F14, U16F16};

use crate::blob::{Blob, ColumnRecord, FramePolicy, Scene, SplashParticle};
use crate::error::{Found, SettingsError};
#[cfg(not(target_arch = "arm"))]
use crate::fixed_point::mean_from_row_sums_wide;
use crate::fixed_point::{Q14_ONE, from_q16, gcd, mean_from_row_sums};
use crate::kernel::gaussian_weight;
use crate::limits::{MAX_COLUMNS, MAX_ROWS, MAX_SLICES, MAX_WEIGHT_BITS, MAX_WEIGHT_SUM};
use crate::noise::NoiseLookup;
use crate::sampler::SliceSampler;

/// Columns whose sums stay in (SIMD) registers while the lines of a batch are added.
#[cfg(not(target_arch = "arm"))]
const CHUNK: usize = 8;
/// Merged lines gathered per batch of a row's window (the largest window at the defaults
/// holds 9 lines).
const LINE_BATCH: usize = 16;
/// Lines per streamed pass over the columns on the Cortex-M4: their record pointers, the
/// weights and a cell's two sums fill its registers.
#[cfg(target_arch = "arm")]
const PASS_LINES: usize = 7;

/// `span` within `0..N`, widened to the whole [`CHUNK`]s the register-blocked sums work on
/// (so that every partial sum a later pass of the row reads was written by its first pass).
fn whole_chunks<const N: usize>(span: core::ops::Range<usize>) -> core::ops::Range<usize> {
    #[cfg(not(target_arch = "arm"))]
    let span = {
        let blocked = (N / CHUNK) * CHUNK;
        let end = if span.end > blocked { span.end } else { span.end.div_ceil(CHUNK) * CHUNK };
        (span.start / CHUNK) * CHUNK..end
    };
    span.start.min(N)..span.end.min(N).max(span.start.min(N))
}

/// What a z window may hold: with at least one weight bit, `lines · 2 <= MAX_WEIGHT_SUM`.
const MAX_SLICE_LINES_RANGE: &str = "a window holding at most 8191 slice lines";
const _: () = assert!(MAX_WEIGHT_SUM >> 1 == 8191, "MAX_SLICE_LINES_RANGE quotes MAX_WEIGHT_SUM / 2");

/// `Animator::last_row` before any row at the current clock (no mesh has this many rows).
const NO_ROW: u16 = u16::MAX;
const _: () = assert!(MAX_ROWS < NO_ROW, "NO_ROW must not be a row index");

/// Entries of the z kernel table an [`Animator`] holds (258 bytes).
pub const KERNEL_CAPACITY: usize = 129;

/// The run-time animation settings (the blob holds the defaults).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Settings {
    /// Fluctuation F of eq. (5): 0..=1, and `F · max|N| <= 1` (constraint 6). Default from the
    /// blob; the paper's surging value is 0.3.
    pub fluctuation: U2F14,
    /// Speed A of eq. (5) in stored frames per noise row, > 0. Default from the blob.
    pub speed: U16F16,
    /// What happens past the first or last frame.
    pub policy: FramePolicy,
}

impl Settings {
    /// The defaults stored in `blob`.
    pub fn from_blob<T: AsRef<[u8]>>(blob: &Blob<T>) -> Settings {
        let f = blob.fields();
        Settings {
            fluctuation: U2F14::from_bits(f.fluctuation_q14),
            speed: U16F16::from_bits(f.speed_q16),
            policy: f.policy,
        }
    }
}

/// What a reconstructed row reports besides its heights.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RowReport {
    /// Cells whose window held no particle (set to the rest level).
    pub empty_cells: u32,
}

/// A row index past the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowOutOfRange {
    /// The row asked for.
    pub row: u32,
    /// Mesh rows M.
    pub rows: u32,
}

impl core::fmt::Display for RowOutOfRange {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "mesh row {} does not exist (the mesh has {} rows)", self.row, self.rows)
    }
}

impl core::error::Error for RowOutOfRange {}

/// A splash particle of the frame a real slice shows, placed at that slice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlacedSplash {
    /// The stored particle (x, y, vx, vy in height quanta).
    pub particle: SplashParticle,
    /// The real slice k; its z is `(k + ½) · Lz / K`.
    pub slice: u16,
}

/// The animation step for an `N × M` mesh and `K` real slices (plus `K − 1` inserted ones).
///
/// RAM: `size_of::<Animator<N, M, K>>()`, about `8 N + 4 K + 0.5 KiB` bytes (2.6 KiB for
/// 128 × 128 × 256); the blob stays in flash.
///
/// ```
/// # use waveslice_core::blob::*;
/// # use waveslice_core::{Animator, Settings};
/// # use fixed::types::U16F16;
/// # let fields = HeaderFields { columns: 4, rows: 2, slices: 2, noise_rows: 1, frames: 1,
/// #     splash_total: 0, inserted: true, weight_bits_x: 12, length_x: 1.0, length_z: 1.0,
/// #     rest_level: 0.5, height_quantum: 1e-3, frame_dt: 0.01, sigma_q16: 2 << 16,
/// #     window_x_q16: 3 << 16, window_z_q16: 2 << 16, speed_q16: 1 << 16, fluctuation_q14: 0,
/// #     policy: FramePolicy::Clamp, noise_filter: NoiseFilter::None, noise_seed: 0,
/// #     noise_beta: 2.0, noise_gamma: 2.0, noise_cutoff: 128.0, scene: Scene::Surge };
/// # let mut bytes = vec![0u8; blob_len(&fields).unwrap()];
/// # let mut w = BlobWriter::new(&mut bytes, &fields).unwrap();
/// # w.set_noise(&[0, 0]).unwrap();
/// # w.push_frame(&[4096; 4], &[4096 * 7; 4], &[]).unwrap();
/// # w.finish().unwrap();
/// let blob = Blob::new_checked(&bytes[..])?;
/// let mut animator = Animator::<4, 2, 2>::new(blob, Settings::from_blob(&blob))?;
/// animator.set_clock(U16F16::from_num(0));
/// let mut row = [0i16; 4];
/// animator.row(0, &mut row)?;
/// assert_eq!(row, [7; 4]); // a flat frame 7 quanta above the rest level
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Animator<'a, const N: usize, const M: usize, const K: usize> {
    blob: Blob<&'a [u8]>,
    /// Which of the blob's noise tables drives the sampling (a ripple direction; else 0).
    noise_table: u16,
    sampler: SliceSampler,
    inserted: bool,
    /// Largest `|d|` in the z window: `floor(window_z · K)`.
    half_span: u32,
    /// `gcd(M, K)`: `d` is a multiple of it.
    step: u32,
    /// z weights for `d = (e − E) · step`, `e = 0..2E`.
    kernel: [u16; KERNEL_CAPACITY],
    kernel_half: u32,
    /// Fractional bits of the z weights.
    z_bits: u8,
    /// Frame of each line: `[k][0]` real slice k, `[k][1]` inserted slice k + ½.
    lines: [[u16; 2]; K],
    /// Partial row sums of each column between passes over a row's lines: `S_den = Σ w_z ·
    /// Den` (below 2^29) and `S_num = Σ floor(w_z · Den · h / 2^16)` (`-S_den / 2 - L <=
    /// S_num <= S_den / 2`), side by side so that the Cortex-M4 reads and writes both with one
    /// `ldrd` / `strd`. A row whose merged lines fit one pass never touches them.
    acc: [RowSums; N],
    /// The row last reconstructed at the current clock ([`NO_ROW`] after `set_clock`), which
    /// [`last_row_empty`](Self::last_row_empty) re-examines: emptiness is rare, so it is
    /// recomputed on demand rather than recorded per cell on the per-frame path.
    last_row: u16,
}

impl<'a, const N: usize, const M: usize, const K: usize> Animator<'a, N, M, K> {
    const SIZES_OK: () = assert!(
        N >= 1
            && N <= MAX_COLUMNS as usize
            && M >= 1
            && M <= MAX_ROWS as usize
            && K >= 1
            && K <= MAX_SLICES as usize,
        "Animator sizes: 1 <= N <= MAX_COLUMNS, 1 <= M <= MAX_ROWS, 1 <= K <= MAX_SLICES (waveslice_core::limits)"
    );

    /// Empty column records, the filler of a batch's unused slots.
    const NO_COLUMNS: &'static [ColumnRecord; N] = &[ColumnRecord::new(0, 0); N];

    /// Builds the animator for a surging blob: checks the scene and the sizes against the
    /// blob and the settings' ranges, and precomputes the z kernel (the only floating-point
    /// step, via `libm`). Ripple and whirlpool blobs are played by
    /// [`Ripple`](crate::ripple::Ripple) and [`Whirlpool`](crate::whirlpool::Whirlpool).
    pub fn new(blob: Blob<&'a [u8]>, settings: Settings) -> Result<Self, SettingsError> {
        let scene = blob.scene();
        if *scene != Scene::Surge {
            return Err(SettingsError::SceneMismatch { blob: scene.name(), animator: Scene::Surge.name() });
        }
        Self::with_noise_table(blob, settings, 0)
    }

    /// The surging reconstruction of `blob` with noise table `table` (a ripple direction),
    /// whatever the blob's scene: the building block of the other scenes' animators.
    pub(crate) fn with_noise_table(
        blob: Blob<&'a [u8]>,
        settings: Settings,
        table: u16,
    ) -> Result<Self, SettingsError> {
        let () = Self::SIZES_OK;
        let fields = *blob.fields();
        for (what, in_blob, here) in
            [("columns", fields.columns as u32, N as u32), ("slices", fields.slices as u32, K as u32)]
        {
            if in_blob != here {
                return Err(SettingsError::SizeMismatch { what, blob: in_blob, animator: here });
            }
        }
        let noise = blob.noise_table(table).unwrap_or(&[]);
        if NoiseLookup::new(noise, fields.noise_rows, fields.slices).is_none() {
            return Err(SettingsError::OutOfRange {
                field: "noise",
                found: Found::Int(0),
                allowed: "a T x K table",
            });
        }
        let (m, k) = (M as u32, K as u32);
        let half_span = ((fields.window_z_q16 as u64 * k as u64) >> 16) as u32;
        let step = gcd(m, k);
        let kernel_half = half_span / step;
        let needed = 2 * kernel_half + 1;
        if needed as usize > KERNEL_CAPACITY {
            return Err(SettingsError::KernelTooLarge { needed, capacity: KERNEL_CAPACITY as u32 });
        }
        // Lines per window: t = j + 1 runs over an interval of length 2·half_span / M.
        let max_lines = 2 * half_span / m + 1;
        let mut bits = MAX_WEIGHT_BITS;
        while bits > 0 && (max_lines as u64) << bits > MAX_WEIGHT_SUM as u64 {
            bits -= 1;
        }
        if bits == 0 {
            return Err(SettingsError::OutOfRange {
                field: "window_z",
                found: Found::Float(from_q16(fields.window_z_q16)),
                allowed: MAX_SLICE_LINES_RANGE,
            });
        }
        let sigma = from_q16(fields.sigma_q16);
        let mut kernel = [0u16; KERNEL_CAPACITY];
        for (e, w) in kernel.iter_mut().enumerate().take(needed as usize) {
            let d = (e as i64 - kernel_half as i64) * step as i64;
            *w = gaussian_weight(d as f64 / (2.0 * k as f64), sigma, bits) as u16;
        }
        let mut animator = Animator {
            blob,
            noise_table: table,
            sampler: SliceSampler {
                fluctuation_q14: 0,
                speed_q16: 1,
                policy: FramePolicy::Clamp,
                frames: fields.frames,
            },
            inserted: fields.inserted,
            half_span,
            step,
            kernel,
            kernel_half,
            z_bits: bits as u8,
            lines: [[0; 2]; K],
            acc: [RowSums::ZERO; N],
            last_row: NO_ROW,
        };
        animator.set_settings(settings)?;
        Ok(animator)
    }

    /// Replaces F, A and the policy, checking their ranges and constraint (6) against the table.
    pub fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        let f = settings.fluctuation.to_bits();
        if f as i32 > Q14_ONE {
            return Err(SettingsError::OutOfRange {
                field: "fluctuation",
                found: Found::Float(settings.fluctuation.to_num::<f64>()),
                allowed: "0..=1",
            });
        }
        if settings.speed.to_bits() == 0 {
            return Err(SettingsError::OutOfRange {
                field: "speed",
                found: Found::Int(0),
                allowed: "> 0 frames per noise row",
            });
        }
        let f_times_max = f as u64 * self.noise().max_abs_q14() as u64;
        // Both factors are Q14, so 1.0 is Q14_ONE² (Q28).
        if f_times_max > (Q14_ONE as u64) << 14 {
            return Err(SettingsError::FluctuationTooLarge { f_times_max_q28: f_times_max });
        }
        self.sampler.fluctuation_q14 = f;
        self.sampler.speed_q16 = settings.speed.to_bits();
        self.sampler.policy = settings.policy;
        Ok(())
    }

    /// The current settings.
    pub fn settings(&self) -> Settings {
        Settings {
            fluctuation: U2F14::from_bits(self.sampler.fluctuation_q14),
            speed: U16F16::from_bits(self.sampler.speed_q16),
            policy: self.sampler.policy,
        }
    }

    /// Fractional bits `q_z` of the z weights (chosen so that no row sum can overflow).
    pub fn z_weight_bits(&self) -> u32 {
        self.z_bits as u32
    }

    /// The z weight of a line at `d = (j + 1)·M − (2m + 1)·K` (see the module docs), or
    /// `None` outside the window.
    pub fn z_weight(&self, d: i64) -> Option<u16> {
        if d.unsigned_abs() > self.half_span as u64 || d % self.step as i64 != 0 {
            return None;
        }
        self.kernel.get((d / self.step as i64 + self.kernel_half as i64) as usize).copied()
    }

    /// The blob this animator plays.
    pub fn blob(&self) -> &Blob<&'a [u8]> {
        &self.blob
    }

    /// The noise table view (always present: checked at construction).
    pub fn noise(&self) -> NoiseLookup<'_> {
        let f = self.blob.fields();
        let values = self.blob.noise_table(self.noise_table).unwrap_or(&[]);
        // `new` returned an error if this were None; the empty fallback cannot be reached.
        NoiseLookup::new(values, f.noise_rows, f.slices).unwrap_or(NoiseLookup::EMPTY)
    }

    /// Slice sampling (eq. 5, 6) at clock τ (in noise rows): picks every line's frame.
    pub fn set_clock(&mut self, tau: U16F16) {
        let tau = tau.to_bits();
        let f = self.blob.fields();
        let values = self.blob.noise_table(self.noise_table).unwrap_or(&[]);
        let Some(noise) = NoiseLookup::new(values, f.noise_rows, f.slices) else { return };
        self.last_row = NO_ROW;
        for (k, pair) in self.lines.iter_mut().enumerate() {
            let kappa2 = 2 * k as u32;
            pair[0] = self.sampler.frame(&noise, tau, kappa2) as u16;
            // The inserted slice after the last real one is never used (lines end at 2K − 2).
            pair[1] = if k + 1 < K { self.sampler.frame(&noise, tau, kappa2 + 1) as u16 } else { pair[0] };
        }
    }

    /// The frame line `j` (doubled index, `0..=2K−2`) shows, or `None` past the last line.
    pub fn line_frame(&self, line: usize) -> Option<u16> {
        if line + 1 >= 2 * K {
            return None;
        }
        self.lines.get(line / 2).and_then(|pair| pair.get(line % 2)).copied()
    }

    /// The splash particles of the frame real slice `k` shows, placed at that slice.
    pub fn slice_splashes(&self, k: u16) -> impl Iterator<Item = PlacedSplash> + '_ {
        let frame = self.lines.get(k as usize).map_or(u32::MAX, |pair| pair[0] as u32);
        self.blob.splashes(frame).map(move |particle| PlacedSplash { particle, slice: k })
    }

    /// Reconstructs mesh row `m` into `heights` (height quanta from the rest level).
    pub fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange> {
        self.row_span(m, 0..N, heights)
    }

    /// [`row`](Self::row) for the columns `span` only (the ripple's local rows, whose ends
    /// no output cell samples); the other entries of `heights` are left as they were
    /// ([`last_row_empty`](Self::last_row_empty) still describes every column of the row).
    // Inlined so that `row`'s constant `0..N` specialises the slicing away (the firmware's
    // surging frame is 4 % cheaper for it).
    #[inline(always)]
    pub(crate) fn row_span(
        &mut self,
        m: usize,
        span: core::ops::Range<usize>,
        heights: &mut [i16; N],
    ) -> Result<RowReport, RowOutOfRange> {
        if m >= M {
            return Err(RowOutOfRange { row: m as u32, rows: M as u32 });
        }
        // m < M <= MAX_ROWS < NO_ROW.
        self.last_row = m as u16;
        let span = whole_chunks::<N>(span);
        let empty_cells = self.reconstruct(m as u32, span, heights);
        Ok(RowReport { empty_cells })
    }

    /// Whether cell `n` of the row last computed (at the current clock) had an empty window:
    /// no line of the window has a particle weight in column `n`. `false` past the mesh and
    /// before any row since [`set_clock`](Self::set_clock). Cost: one pass over the window's
    /// lines (the scenes ask only when a row's [`RowReport`] counted empty cells).
    pub fn last_row_empty(&self, n: usize) -> bool {
        if n >= N || self.last_row == NO_ROW {
            return false;
        }
        let blob = self.blob;
        let mut weighed = false;
        self.window().batches::<M>(self.last_row as u32, |batch| {
            for &(frame, w) in batch {
                let den = blob.frame_columns::<N>(frame as u32).and_then(|records| records.get(n));
                weighed |= w != 0 && den.is_some_and(|record| record.den() != 0);
            }
        });
        !weighed
    }

    /// Reconstructs the whole field, row by row.
    pub fn fill(&mut self, field: &mut [[i16; N]; M]) -> RowReport {
        let mut total = RowReport::default();
        for (m, row) in field.iter_mut().enumerate() {
            if let Ok(r) = self.row(m, row) {
                total.empty_cells += r.empty_cells;
            }
        }
        total
    }

    /// Reconstructs cells `columns` of row `m` into `heights`, returning how many had an empty
    /// window: the weighted sums over the lines of its window, then one division per cell.
    ///
    /// Lines are taken in batches of [`LINE_BATCH`] (the largest window at the defaults holds
    /// 9, which merge to 1–7, 2–4 on average); a batch's lines go through the columns with
    /// each column's two sums in registers, and the last pass divides them straight into
    /// `heights`, so a row that fits one batch costs one record load and three or four
    /// instructions per merged line and cell, and one division per cell, with no accumulator
    /// traffic (`sum_columns`). Its batching loop has a twin for single cells,
    /// [`LineWindow::batches`]: a change to one must go to both.
    fn reconstruct(&mut self, m: u32, columns: core::ops::Range<usize>, heights: &mut [i16; N]) -> u32 {
        // i32 throughout (no 64-bit division on the Cortex-M4): with M <= 4096, K <= 8192 and
        // a window of at most 64 cells, every value here is below 2^27 in magnitude.
        let (mm, k) = (M as i32, K as i32);
        let centre = (2 * m as i32 + 1) * k;
        let span = self.half_span as i32;
        // t = j + 1 with |t·M − centre| <= span, 1 <= t <= 2K − 1
        let first = (centre - span + mm - 1).div_euclid(mm).max(1);
        let last = (centre + span).div_euclid(mm).min(2 * k - 1);
        let mut batch = [(0u16, 0u16); LINE_BATCH];
        let mut len: usize = 0;
        // Whether `acc` holds the sums of earlier batches of this row.
        let mut partial = false;
        for t in first..=last {
            let j = (t - 1) as usize;
            if !self.inserted && j % 2 == 1 {
                continue;
            }
            let d = t * mm - centre;
            let e = (d / self.step as i32 + self.kernel_half as i32) as usize;
            let w = self.kernel.get(e).copied().unwrap_or(0);
            let frame = self.lines.get(j / 2).and_then(|pair| pair.get(j % 2)).copied().unwrap_or(0);
            // Neighbouring lines often show the same frame: one profile with the summed weight
            // is the same integer sum. The sum stays below 2^15 so that it still multiplies in
            // signed 16-bit lanes (`sum_columns`).
            match len.checked_sub(1).and_then(|i| batch.get_mut(i)) {
                Some(previous) if previous.0 == frame && previous.1 as u32 + w as u32 <= i16::MAX as u32 => {
                    previous.1 += w
                }
                _ => {
                    if let Some(slot) = batch.get_mut(len) {
                        *slot = (frame, w);
                        len += 1;
                    }
                }
            }
            // A full batch goes into the accumulators; `LineWindow::batches` cuts the same
            // batches (at `LINE_BATCH` lines, and at the window's end).
            if len == LINE_BATCH && t != last {
                self.add_lines(batch.get(..len).unwrap_or(&[]), columns.clone(), partial, false, heights);
                partial = true;
                len = 0;
            }
        }
        self.add_lines(batch.get(..len).unwrap_or(&[]), columns, partial, true, heights)
    }

    /// Adds `w · profile(frame)` for each `(frame, w)` of `lines` to the sums of the cells
    /// `span`, which start from `acc` if `partial` and from 0 otherwise; then either divides
    /// them into `heights` (if `finish`; returning the count of empty windows) or stores them
    /// in `acc` for the row's next batch (returning 0, `heights` untouched).
    fn add_lines(
        &mut self,
        lines: &[(u16, u16)],
        span: core::ops::Range<usize>,
        partial: bool,
        finish: bool,
        heights: &mut [i16; N],
    ) -> u32 {
        // Resolve each line's column records once, as a fixed-size array: with N a constant
        // the column indices below need no bounds checks, and a line is one pointer.
        // A copy of the (Copy) view, so the records borrow it rather than `self`.
        let blob = self.blob;
        let mut batch: [(&[ColumnRecord; N], i32); LINE_BATCH] = [(Self::NO_COLUMNS, 0); LINE_BATCH];
        let mut count = 0;
        for &(frame, w) in lines {
            // Every frame a line shows exists (the sampler clamps or wraps into the blob's
            // frames), so no line is dropped here in practice.
            if let (Some(columns), Some(slot)) = (blob.frame_columns::<N>(frame as u32), batch.get_mut(count))
            {
                *slot = (columns, w as i32);
                count += 1;
            }
        }
        let lines = batch.get(..count).unwrap_or(&[]);
        let mut out = RowOut { acc: &mut self.acc, empty_cells: 0 };
        match (partial, finish) {
            (false, false) => out.sum_columns::<false, false>(lines, span, heights),
            (true, false) => out.sum_columns::<true, false>(lines, span, heights),
            (false, true) => out.sum_columns::<false, true>(lines, span, heights),
            (true, true) => out.sum_columns::<true, true>(lines, span, heights),
        }
        out.empty_cells
    }

    /// The lines of row windows at the current clock (see [`LineWindow`]).
    fn window(&self) -> LineWindow<'_, K> {
        LineWindow {
            lines: &self.lines,
            kernel: &self.kernel,
            inserted: self.inserted,
            half_span: self.half_span,
            step: self.step,
            kernel_half: self.kernel_half,
        }
    }

    /// Cells `columns` of mesh row `m` (clamped to the last row and column), reconstructed
    /// exactly as [`row`](Self::row) reconstructs them: the same window, the same batches of
    /// merged lines, the same [`line_terms`] and [`mean_from_row_sums`]; so the result equals
    /// `row(m)[n]` for every cell, bit for bit (tested at every cell of the fixtures).
    ///
    /// Reads the lines [`set_clock`](Self::set_clock) chose and leaves the row accumulators
    /// (and so [`last_row_empty`](Self::last_row_empty)) as they were. Cost: one pass over
    /// row m's window, one record load and [`line_terms`] per merged line and column, and one
    /// [`mean_from_row_sums`] per column; no allocation, no floats.
    pub(crate) fn cells_in_row<const C: usize>(&self, m: usize, columns: [usize; C]) -> [i16; C] {
        let m = m.min(M - 1) as u32;
        let columns = columns.map(|n| n.min(N - 1));
        let blob = self.blob;
        let mut sums = [RowSums::ZERO; C];
        self.window().batches::<M>(m, |batch| {
            for &(frame, w) in batch {
                // The same lines `add_lines` keeps: every frame a line shows exists.
                let Some(records) = blob.frame_columns::<N>(frame as u32) else { continue };
                for (sum, &n) in sums.iter_mut().zip(&columns) {
                    if let Some(record) = records.get(n) {
                        let (a, term) = line_terms(w as i32, record.word());
                        sum.add(a, term);
                    }
                }
            }
        });
        sums.map(|s| if s.den == 0 { 0 } else { mean_from_row_sums(s.num, s.den) })
    }

    /// Cell `(n, m)` (column n, mesh row m) at the clock last set, exactly as
    /// [`row`](Self::row) reconstructs it (the same window, merged lines, `line_terms` and
    /// [`mean_from_row_sums`]), without touching the row accumulators; `None` past the mesh.
    /// Cost: one pass over row m's z window, integers only.
    pub fn cell(&self, n: usize, m: usize) -> Option<i16> {
        if n >= N || m >= M {
            return None;
        }
        let [h] = self.cells_in_row(m, [n]);
        Some(h)
    }
}

/// What the z window of a row needs: the lines' frames at the current clock and the z kernel
/// (borrowed from an [`Animator`], so that its row sums can be written meanwhile).
struct LineWindow<'b, const K: usize> {
    lines: &'b [[u16; 2]; K],
    kernel: &'b [u16; KERNEL_CAPACITY],
    inserted: bool,
    half_span: u32,
    step: u32,
    kernel_half: u32,
}

impl<const K: usize> LineWindow<'_, K> {
    /// Calls `emit` with each batch of at most [`LINE_BATCH`] `(frame, w_z)` pairs of row
    /// `m`'s window (mesh rows `M`), in line order. Neighbouring lines that show the same
    /// frame are one pair with their summed weight (kept below 2^15, so that it still
    /// multiplies in signed 16-bit lanes), within a batch only.
    ///
    /// This is the batching of `Animator::accumulate`, written out a second time for single
    /// cells: routing `accumulate` through this closure cost the Cortex-M4 5–12 % more
    /// instructions per frame (measured), so the row path keeps its own loop. The two must
    /// give the same pairs: `tests/tests/core_query.rs` checks every cell of the fixture at
    /// every `DIGEST_CLOCKS` clock, and the firmware's `height_at` digest pins it on the M4.
    #[inline(always)]
    fn batches<const M: usize>(&self, m: u32, mut emit: impl FnMut(&[(u16, u16)])) {
        // i32 throughout (no 64-bit division on the Cortex-M4): with M <= 4096, K <= 8192 and
        // a window of at most 64 cells, every value here is below 2^27 in magnitude.
        let (mm, k) = (M as i32, K as i32);
        let centre = (2 * m as i32 + 1) * k;
        let span = self.half_span as i32;
        // t = j + 1 with |t·M − centre| <= span, 1 <= t <= 2K − 1
        let first = (centre - span + mm - 1).div_euclid(mm).max(1);
        let last = (centre + span).div_euclid(mm).min(2 * k - 1);
        let mut batch = [(0u16, 0u16); LINE_BATCH];
        let mut len: usize = 0;
        for t in first..=last {
            let j = (t - 1) as usize;
            if !self.inserted && j % 2 == 1 {
                continue;
            }
            let d = t * mm - centre;
            let e = (d / self.step as i32 + self.kernel_half as i32) as usize;
            let w = self.kernel.get(e).copied().unwrap_or(0);
            let frame = self.lines.get(j / 2).and_then(|pair| pair.get(j % 2)).copied().unwrap_or(0);
            // Neighbouring lines often show the same frame: one profile with the summed weight
            // is the same integer sum.
            match len.checked_sub(1).and_then(|i| batch.get_mut(i)) {
                Some(previous) if previous.0 == frame && previous.1 as u32 + w as u32 <= i16::MAX as u32 => {
                    previous.1 += w
                }
                _ => {
                    if let Some(slot) = batch.get_mut(len) {
                        *slot = (frame, w);
                        len += 1;
                    }
                }
            }
            if len == LINE_BATCH || t == last {
                emit(batch.get(..len).unwrap_or(&[]));
                len = 0;
            }
        }
        if len > 0 {
            emit(batch.get(..len).unwrap_or(&[]));
        }
    }
}

/// A column's two row sums (see [`Animator`]'s `acc`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C)]
struct RowSums {
    den: u32,
    num: i32,
}

impl RowSums {
    const ZERO: RowSums = RowSums { den: 0, num: 0 };

    /// Adds one line's terms. Wrapping: the bounds in [`Animator`]'s docs keep both sums in
    /// range for every valid blob, and nothing can panic for any other.
    #[inline(always)]
    fn add(&mut self, a: i32, term: i32) {
        self.den = self.den.wrapping_add(a as u32);
        self.num = self.num.wrapping_add(term);
    }
}

/// What the passes over one row's lines write: the partial row sums between batches, and the
/// count of empty windows the last pass found (the heights go to the caller's row).
struct RowOut<'s, const N: usize> {
    acc: &'s mut [RowSums; N],
    empty_cells: u32,
}

impl<const N: usize> RowOut<'_, N> {
    /// Stores a cell's height, `mean()` ([`mean_from_row_sums`] of its sums), or for an empty
    /// window (`den = 0`) the rest level, counting it.
    #[inline(always)]
    fn finish(&mut self, height: Option<&mut i16>, den: u32, mean: impl FnOnce() -> i16) {
        let Some(h) = height else { return };
        if den == 0 {
            *h = 0;
            self.empty_cells += 1;
        } else {
            *h = mean();
        }
    }

    /// Adds the lines' terms to the sums of the cells `span` (starting from `acc` if
    /// `PARTIAL`, else from 0), then divides them into `heights` (if `FINISH`) or stores them
    /// in `acc`.
    ///
    /// For SIMD targets, register-blocked: a chunk of [`CHUNK`] columns keeps its sums in
    /// registers across all lines, so each record costs one load. The terms are
    /// [`lane_terms`]: the same integers as the Cortex-M4's [`line_terms`], from 16 × 16-bit
    /// multiplies only, which vectorise on any SIMD width (SSE2 has no 32-bit multiply); the
    /// means take one 64-bit division each ([`mean_from_row_sums_wide`]: the same heights as
    /// [`mean_from_row_sums`]). The Cortex-M4 replay checks the digest.
    ///
    /// Every index is in range: `c < N / CHUNK` and `i < CHUNK` give `n0 + i < N`, and the
    /// tail loop runs `n < N`, over `[_; N]` records and accumulators. With `N` a constant the
    /// compiler sees this too and emits no checks; `get` would obscure the vectorised loop.
    #[cfg(not(target_arch = "arm"))]
    #[allow(clippy::indexing_slicing)]
    fn sum_columns<const PARTIAL: bool, const FINISH: bool>(
        &mut self,
        lines: &[(&[ColumnRecord; N], i32)],
        span: core::ops::Range<usize>,
        heights: &mut [i16; N],
    ) {
        // The chunks that overlap `span` (whole chunks: the extra columns are harmless).
        let chunks = span.start / CHUNK..span.end.div_ceil(CHUNK).min(N / CHUNK);
        for c in chunks {
            let n0 = c * CHUNK;
            let mut den = [0i32; CHUNK];
            let mut num = [0i32; CHUNK];
            if PARTIAL {
                for i in 0..CHUNK {
                    (den[i], num[i]) = (self.acc[n0 + i].den as i32, self.acc[n0 + i].num);
                }
            }
            for &(p, w) in lines {
                for i in 0..CHUNK {
                    let (a, term) = lane_terms(w, p[n0 + i].word());
                    den[i] = den[i].wrapping_add(a);
                    num[i] = num[i].wrapping_add(term);
                }
            }
            if FINISH {
                // `mean_from_row_sums` lane by lane, with 64-bit divisions (the same heights).
                let mut mean = [0i16; CHUNK];
                for i in 0..CHUNK {
                    mean[i] = mean_from_row_sums_wide(num[i], den[i] as u32);
                }
                for i in 0..CHUNK {
                    self.finish(Some(&mut heights[n0 + i]), den[i] as u32, || mean[i]);
                }
            } else {
                for i in 0..CHUNK {
                    self.acc[n0 + i] = RowSums { den: den[i] as u32, num: num[i] };
                }
            }
        }
        // The last columns when N is not a multiple of CHUNK.
        for n in ((N / CHUNK) * CHUNK).max(span.start)..span.end.min(N) {
            let mut sums = if PARTIAL { self.acc[n] } else { RowSums::ZERO };
            for &(p, w) in lines {
                let (a, term) = line_terms(w, p[n].word());
                sums.add(a, term);
            }
            self.store(n, sums, FINISH, heights);
        }
    }

    /// The last step for one cell: divide (`finish`) or keep the partial sums.
    #[inline(always)]
    fn store(&mut self, n: usize, sums: RowSums, finish: bool, heights: &mut [i16; N]) {
        if finish {
            self.finish(heights.get_mut(n), sums.den, || mean_from_row_sums(sums.num, sums.den));
        } else if let Some(acc) = self.acc.get_mut(n) {
            *acc = sums;
        }
    }

    /// [`sum_columns`](Self::sum_columns) for the Cortex-M4 (no SIMD, 13 general registers):
    /// the lines go through the columns in groups of up to [`PASS_LINES`], each cell's two sums
    /// in registers, so a cell costs, per line, a word load and three DSP instructions
    /// (`smultb` for `a = w · Den`, an add, `smlawb` adding `floor(a · h / 2^16)`), and the
    /// last group divides: a row whose merged lines fit one group (every row of the paper-sized
    /// fixture) never stores a partial sum. (Measured on the paper-sized frame: groups of four
    /// cost 3 % more instructions than seven, and with groups of four a separate division loop
    /// after the sums cost 8 % more than this fused one.)
    #[cfg(target_arch = "arm")]
    fn sum_columns<const PARTIAL: bool, const FINISH: bool>(
        &mut self,
        lines: &[(&[ColumnRecord; N], i32)],
        span: core::ops::Range<usize>,
        heights: &mut [i16; N],
    ) {
        let groups = lines.len().div_ceil(PASS_LINES).max(1);
        for g in 0..groups {
            let group = lines.get(g * PASS_LINES..).unwrap_or(&[]);
            let group = group.get(..PASS_LINES.min(group.len())).unwrap_or(&[]);
            let (load, last) = (PARTIAL || g > 0, g + 1 == groups);
            // Each arm is one specialisation: the group's size, where its sums start and end.
            macro_rules! pass {
                ($($r:literal),*) => {
                    match (group.len(), load, FINISH && last) {
                        $(
                            ($r, false, false) => self.stream::<$r, false, false>(group, span.clone(), heights),
                            ($r, true, false) => self.stream::<$r, true, false>(group, span.clone(), heights),
                            ($r, false, true) => self.stream::<$r, false, true>(group, span.clone(), heights),
                            ($r, true, true) => self.stream::<$r, true, true>(group, span.clone(), heights),
                        )*
                        _ => {}
                    }
                };
            }
            pass!(0, 1, 2, 3, 4, 5, 6, 7);
        }
    }

    /// One group of `R` lines over the cells `span` (see the Arm `sum_columns`): the sums
    /// start from `acc` if `LOAD`, and are divided into `heights` if `FINISH`, else stored.
    #[cfg(target_arch = "arm")]
    #[inline(always)]
    #[allow(clippy::indexing_slicing, clippy::needless_range_loop)]
    fn stream<const R: usize, const LOAD: bool, const FINISH: bool>(
        &mut self,
        group: &[(&[ColumnRecord; N], i32)],
        span: core::ops::Range<usize>,
        heights: &mut [i16; N],
    ) {
        let Ok(group) = <&[(&[ColumnRecord; N], i32); R]>::try_from(group) else { return };
        let records = group.map(|(p, _)| p);
        let weights = group.map(|(_, w)| w);
        // n < span.end <= N, so every index below is in range (and the compiler sees it).
        for n in span.start.min(N)..span.end.min(N) {
            let mut sums = if LOAD { self.acc[n] } else { RowSums::ZERO };
            for r in 0..R {
                let (a, term) = line_terms(weights[r], records[r][n].word());
                sums.add(a, term);
            }
            self.store(n, sums, FINISH, heights);
        }
    }
}

/// One line's contribution to a cell, from its weight `w` (< 2^15) and the column record
/// `word` (`Den · 2^16 + h`): `a = w · Den` (< 2^29 in a valid window) to `S_den` and
/// `floor(a · h / 2^16)` to `S_num`. The shapes are the Cortex-M4's `smultb` and `smlawb` (both
/// exact here).
#[inline(always)]
const fn line_terms(w: i32, word: u32) -> (i32, i32) {
    let a = (w as i16 as i32) * ((word as i32) >> 16);
    (a, ((a as i64 * (word as u16 as i16 as i64)) >> 16) as i32)
}

/// [`line_terms`] from 16 × 16-bit multiplies: `a = w · Den`, and with `p = Den · h` (below
/// 2^30 in magnitude), `floor(w · p / 2^16) = w · (p >> 16) + floor(w · (p & 0xffff) / 2^16)`
/// (the first product is whole; `p >> 16` fits 15 bits and `w`, `p & 0xffff` are unsigned
/// 16-bit). The same integers for every input (tested), in shapes SIMD hosts vectorise.
#[cfg_attr(target_arch = "arm", allow(dead_code))]
#[inline(always)]
const fn lane_terms(w: i32, word: u32) -> (i32, i32) {
    let w16 = w as i16 as i32;
    let (den, h) = ((word >> 16) as i16 as i32, word as u16 as i16 as i32);
    let p = den * h;
    let high = w16 * ((p >> 16) as i16 as i32);
    let low = ((w16 as u16 as u32 * (p as u16 as u32)) >> 16) as i32;
    (w16 * den, high + low)
}

impl<const N: usize, const M: usize, const K: usize> crate::height_field::HeightField<N>
    for Animator<'_, N, M, K>
{
    fn rows(&self) -> usize {
        M
    }
    fn set_clock(&mut self, tau: U16F16) {
        Animator::set_clock(self, tau);
    }
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        Animator::set_settings(self, settings)
    }
    fn settings(&self) -> Settings {
        Animator::settings(self)
    }
    fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange> {
        Animator::row(self, m, heights)
    }
    fn last_row_empty(&self, n: usize) -> bool {
        Animator::last_row_empty(self, n)
    }
    fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, crate::query::QueryError> {
        Animator::height_at(self, x_q16, z_q16)
    }
}

#[cfg(test)]
mod tests {
    use super::{lane_terms, line_terms};

    #[test]
    fn the_lane_form_of_a_line_term_equals_the_cortex_m4_form() {
        // `sum_columns` on SIMD targets uses `lane_terms`; the Cortex-M4 uses `line_terms`.
        // Both must be floor(w · Den · h / 2^16) for every weight, the column weights' edges
        // and heights of every sign, or the targets' digests would part.
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for i in 0..200_000u32 {
            let w = (next() % 32_768) as i32;
            let den = if i % 7 == 0 { 32_767 } else { (next() % 32_768) as u32 };
            let h = (next() % 65_535) as i32 - 32_767;
            let word = (den << 16) | h as u16 as u32;
            let (a, term) = line_terms(w, word);
            assert_eq!(a, w * den as i32);
            assert_eq!(term, ((w as i64 * den as i64 * h as i64) >> 16) as i32, "w {w}, Den {den}, h {h}");
            assert_eq!(lane_terms(w, word), (a, term), "w {w}, Den {den}, h {h}");
        }
    }
}
