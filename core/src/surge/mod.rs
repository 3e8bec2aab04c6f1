//! The per-frame animation step: slice sampling, then reconstruction by eq. (7) (SPEC §5–6).
//!
//! All state lives in [`Surge`], sized by its const generics; nothing allocates and the
//! per-frame path ([`Surge::set_clock`], [`Surge::row`], [`Surge::fill`]) uses
//! integers only.
//!
//! # Reconstruction in integers
//!
//! Slice line `j` (doubled index; even: real slice `j/2`, odd: inserted) lies at
//! `z_j = (j + 1) · Lz / (2K)`; mesh row `m` has its centre at `(2m + 1) · Lz / (2M)`. A line
//! is in row m's window iff `|d| <= window_z · K` with `d = (j + 1)·M − (2m + 1)·K`, an
//! integer test, and its distance in cells is `d / (2K)`. `d` is always a multiple of
//! `g = gcd(M, K)`, so the z kernel is a table over `d / g` built once at construction
//! (`kernel`).
//!
//! Per row, over the lines of its window (at most `L` of them), from each line's column record
//! (`Den` and the mean height `h`, [`ColumnRecord`]) and `a = w_z · Den`:
//! `S_den[n] = Σ a` and `S_num[n] = Σ floor(a · h / 2^16)`. The z weights have `q_z` bits with
//! `L · 2^q_z <= 16383` ([`MAX_WEIGHT_SUM`](crate::limits::MAX_WEIGHT_SUM); 10 bits at the paper's window of 9 lines) and
//! `Den <= 32767`, so `a < 2^29`, `S_den < 2^29` and `-S_den / 2 - L <= S_num < S_den / 2`
//! (every `h <= 32767`): no overflow for any validated blob. Neighbouring lines that show the
//! same frame are one line with their summed weight (exact). Then the exact rounded mean per
//! cell, `h = round(S_num · 2^16 / S_den)` ([`mean_from_row_sums`](crate::fixed_point::mean_from_row_sums): two 32-bit divisions, so
//! that the Cortex-M4 needs no 64-bit arithmetic; 64-bit hosts compute the same integer with
//! one 64-bit division).
//!
//! That is eq. (7) with the integer weights `w_x · w_z` but for two roundings before the final
//! one, each bounded: `h` per column (half a quantum, at bake) and the floor in `S_num`
//! (below `L · 2^16 / S_den` quanta, largest for a window whose only particles sit at its
//! edges). An empty window (`S_den = 0`) gives the rest level (0) and is counted in the
//! [`RowReport`].
//!
//! # Stages
//!
//! | module | what |
//! |---|---|
//! | `kernel` | the z weights, built once by their own constructor |
//! | `window` | a row's lines at the current clock, merged and cut into batches |
//! | `sums` | the passes over the columns: row sums per cell, then one division per cell |
//!
//! The sampling itself is [`SliceSampler`]'s ([`crate::sampler`]).

use fixed::types::{U2F14, U16F16};

use crate::blob::{Blob, ColumnRecord, FramePolicy, Scene, SplashParticle};
use crate::error::{Found, SettingsError};
use crate::fixed_point::Q14_ONE;
use crate::height_field::{HeightField, RowOutOfRange, RowReport, Settings};
use crate::limits::{MAX_COLUMNS, MAX_ROWS, MAX_SLICES};
use crate::noise::NoiseLookup;
use crate::query::{QueryError, QueryPoint, SlopeScale};
use crate::sampler::SliceSampler;

mod cells;
mod kernel;
mod sums;
mod window;

use crate::invariant::held;
pub use kernel::KERNEL_CAPACITY;
use kernel::ZKernel;
use sums::{RowOut, RowSums, line_records, one_pass, whole_chunks};
use window::{LINE_BATCH, LineWindow, WindowLines, gather};

/// `Surge::last_row` before any row at the current clock (no mesh has this many rows).
const NO_ROW: u16 = u16::MAX;
const _: () = assert!(MAX_ROWS < NO_ROW, "NO_ROW must not be a row index");

/// What [`Surge::new`] checked of the noise table it plays.
const NOISE_CHECKED: &str = "the noise table is a T x K table (checked at construction)";

/// Noise table `table` of `blob` as a lookup, if it is a whole `T × K` table.
#[inline(always)]
fn noise_of<'b>(blob: &'b Blob<&[u8]>, table: u16) -> Option<NoiseLookup<'b>> {
    let f = blob.fields();
    blob.noise_table(table).and_then(|values| NoiseLookup::new(values, f.noise_rows, f.slices))
}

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
/// RAM: `size_of::<Surge<N, M, K>>()`, about `8 N + 4 K + 0.5 KiB` bytes (2.6 KiB for
/// 128 × 128 × 256); the blob stays in flash.
///
/// ```
/// # use waveslice_core::blob::*;
/// # use waveslice_core::{Surge, Settings};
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
/// let mut surge = Surge::<4, 2, 2>::new(blob, Settings::from_blob(&blob))?;
/// surge.set_clock(U16F16::from_num(0));
/// let mut row = [0i16; 4];
/// surge.row(0, &mut row)?;
/// assert_eq!(row, [7; 4]); // a flat frame 7 quanta above the rest level
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Surge<'a, const N: usize, const M: usize, const K: usize> {
    blob: Blob<&'a [u8]>,
    /// The blob's column records, frame f at index f (its columns are N: checked at
    /// construction).
    profiles: &'a [[ColumnRecord; N]],
    /// Which of the blob's noise tables drives the sampling (a ripple direction; else 0),
    /// checked at construction.
    noise_table: u16,
    sampler: SliceSampler,
    /// The z weights of a row's window, and which lines take part.
    kernel: ZKernel,
    /// Frame of each line: `[k][0]` real slice k, `[k][1]` inserted slice k + ½.
    lines: [[u16; 2]; K],
    /// The row last reconstructed at the current clock ([`NO_ROW`] after `set_clock`), which
    /// [`last_row_empty`](Self::last_row_empty) re-examines: emptiness is rare, so it is
    /// recomputed on demand rather than recorded per cell on the per-frame path.
    last_row: u16,
}

/// The surge's former name (`Animator`, beside [`Ripple`](crate::Ripple) and
/// [`Whirlpool`](crate::Whirlpool)); kept for one release.
#[deprecated(since = "0.1.0", note = "renamed to `Surge`")]
pub type Animator<'a, const N: usize, const M: usize, const K: usize> = Surge<'a, N, M, K>;

impl<'a, const N: usize, const M: usize, const K: usize> Surge<'a, N, M, K> {
    const SIZES_OK: () = assert!(
        N >= 1
            && N <= MAX_COLUMNS as usize
            && M >= 1
            && M <= MAX_ROWS as usize
            && K >= 1
            && K <= MAX_SLICES as usize,
        "Surge sizes: 1 <= N <= MAX_COLUMNS, 1 <= M <= MAX_ROWS, 1 <= K <= MAX_SLICES (waveslice_core::limits)"
    );

    /// Builds the surge for a surging blob: checks the scene and the sizes against the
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
        if noise_of(&blob, table).is_none() {
            return Err(SettingsError::OutOfRange {
                field: "noise",
                found: Found::Int(0),
                allowed: "a T x K table",
            });
        }
        let mut surge = Surge {
            blob,
            profiles: blob.all_frame_records::<N>(),
            noise_table: table,
            sampler: SliceSampler {
                fluctuation_q14: 0,
                speed_q16: 1,
                policy: FramePolicy::Clamp,
                frames: fields.frames,
            },
            kernel: ZKernel::new(&fields, M as u32, K as u32)?,
            lines: [[0; 2]; K],
            last_row: NO_ROW,
        };
        surge.set_settings(settings)?;
        Ok(surge)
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
        self.kernel.bits()
    }

    /// The z weight of a line at `d = (j + 1)·M − (2m + 1)·K` (see the module docs), or
    /// `None` outside the window.
    pub fn z_weight(&self, d: i64) -> Option<u16> {
        self.kernel.weight(d)
    }

    /// The blob this surge plays.
    pub fn blob(&self) -> &Blob<&'a [u8]> {
        &self.blob
    }

    /// The noise table view (always present: checked at construction).
    pub fn noise(&self) -> NoiseLookup<'_> {
        held(noise_of(&self.blob, self.noise_table), NoiseLookup::ZERO, NOISE_CHECKED)
    }

    /// Slice sampling (eq. 5, 6) at clock τ (in noise rows): picks every line's frame.
    pub fn set_clock(&mut self, tau: U16F16) {
        let tau = tau.to_bits();
        let noise = noise_of(&self.blob, self.noise_table);
        debug_assert!(noise.is_some(), "invariant broken: {NOISE_CHECKED}");
        let Some(noise) = noise else { return };
        self.last_row = NO_ROW;
        // The inserted slice after the last real one is never used (lines end at 2K − 2).
        self.sampler.frames_into(&noise, tau, &mut self.lines);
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
    // Inlined so that `row`'s constant `0..N` specialises the slicing away.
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
        let profiles = self.profiles;
        let mut weighed = false;
        self.window().batches::<M>(self.last_row as u32, |batch| {
            // The first line that weighs column n settles it.
            weighed = weighed
                || batch.iter().any(|&(frame, w)| {
                    let record = line_records::<N>(profiles, frame).and_then(|records| records.get(n));
                    w != 0 && record.is_some_and(|record| record.den() != 0)
                });
        });
        !weighed
    }

    /// Reconstructs the whole field, row by row.
    pub fn fill(&mut self, field: &mut [[i16; N]; M]) -> RowReport {
        let mut total = RowReport::default();
        for (m, row) in field.iter_mut().enumerate() {
            // m < M: `row` cannot fail.
            let report = self.row(m, row);
            debug_assert!(report.is_ok(), "invariant broken: the field has M rows");
            if let Ok(r) = report {
                total.empty_cells += r.empty_cells;
            }
        }
        total
    }

    /// Reconstructs cells `columns` of row `m` into `heights`, returning how many had an empty
    /// window: the weighted sums over the lines of its window, then one division per cell.
    ///
    /// Lines are taken in batches of [`LINE_BATCH`] (the largest window at the defaults holds
    /// 9, which merge to 1–7, 2–4 on average), each line's column records resolved as it joins
    /// the batch; a batch's lines go through the columns with each column's two sums in
    /// registers, and the last pass divides them straight into `heights`, so a row that fits
    /// one batch costs one record load and three or four instructions per merged line and
    /// cell, and one division per cell, with no accumulator traffic (`sum_columns`). It cuts
    /// the same batches as the single-cell path, [`LineWindow::batches`], with the same
    /// [`gather`] over the same [`LineWindow::lines`] (`window`).
    fn reconstruct(&mut self, m: u32, columns: core::ops::Range<usize>, heights: &mut [i16; N]) -> u32 {
        let profiles = self.profiles;
        let window = LineWindow { lines: &self.lines, kernel: &self.kernel };
        let records = |frame| line_records::<N>(profiles, frame).unwrap_or(RowOut::<N>::NO_COLUMNS);
        let mut batch = [(RowOut::<N>::NO_COLUMNS, 0i32); LINE_BATCH];
        let mut lines = window.lines::<M>(m);
        let count = gather(&mut lines, &mut batch, records);
        if !(lines.is_done() && one_pass(count)) {
            return self.reconstruct_in_passes(lines, &mut batch, count, columns, heights);
        }
        // Every row of the paper-sized fixture: one pass, no partial sums.
        let mut out = RowOut { acc: None, empty_cells: 0 };
        out.add_lines(batch.get(..count).unwrap_or(&[]), columns, false, true, heights);
        out.empty_cells
    }

    /// [`reconstruct`](Self::reconstruct) for a row with more merged lines than one pass
    /// holds (none at the paper fixture's speed; most at 256 frames per noise row, when
    /// neighbouring lines rarely share a frame): batch by batch and, on the Cortex-M4, in groups
    /// of lines, the partial sums kept between passes in an accumulator of `8 N` bytes on this
    /// call's stack (not inlined, so a row summed in one pass never reserves it).
    #[inline(never)]
    fn reconstruct_in_passes(
        &self,
        mut lines: WindowLines<'_>,
        batch: &mut [(&'a [ColumnRecord; N], i32); LINE_BATCH],
        first: usize,
        columns: core::ops::Range<usize>,
        heights: &mut [i16; N],
    ) -> u32 {
        let profiles = self.profiles;
        let records = |frame| line_records::<N>(profiles, frame).unwrap_or(RowOut::<N>::NO_COLUMNS);
        let mut acc = [RowSums::ZERO; N];
        let mut out = RowOut { acc: Some(&mut acc), empty_cells: 0 };
        // The first batch was gathered already; `partial`: whether `acc` holds the sums of
        // earlier batches of this row.
        let (mut count, mut partial) = (first, false);
        loop {
            let last = lines.is_done();
            out.add_lines(batch.get(..count).unwrap_or(&[]), columns.clone(), partial, last, heights);
            if last {
                return out.empty_cells;
            }
            partial = true;
            count = gather(&mut lines, batch, records);
        }
    }

    /// The lines of row windows at the current clock (see [`LineWindow`]).
    fn window(&self) -> LineWindow<'_, K> {
        LineWindow { lines: &self.lines, kernel: &self.kernel }
    }

    /// Cell `(n, m)` (column n, mesh row m) at the clock last set, exactly as
    /// [`row`](Self::row) reconstructs it (the same window, merged lines, `line_terms` and
    /// [`mean_from_row_sums`](crate::fixed_point::mean_from_row_sums)), without touching the row accumulators; `None` past the mesh.
    /// Cost: one pass over row m's z window, integers only.
    pub fn cell(&self, n: usize, m: usize) -> Option<i16> {
        if n >= N || m >= M {
            return None;
        }
        let [h] = self.cells_in_row(m, [n]);
        Some(h)
    }

    /// The height at `(x_q16, z_q16)` (Q16.16 cells; see [`crate::query`]), in height
    /// quanta from the rest level, at the clock last set: bilinear between the four
    /// surrounding cell centres, each reconstructed exactly as [`row`](Self::row) would (so
    /// at a cell centre it equals that row's entry). Leaves the row accumulators as they were.
    ///
    /// ```
    /// # use waveslice_core::blob::*;
    /// # use waveslice_core::{Surge, Settings};
    /// # use waveslice_core::query::QueryError;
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
    /// let mut surge = Surge::<4, 2, 2>::new(blob, Settings::from_blob(&blob))?;
    /// surge.set_clock(U16F16::from_num(0));
    /// // The centre of cell (1, 0), and a point between four centres: a flat frame, 7 quanta.
    /// assert_eq!(surge.height_at(3 << 15, 1 << 15)?, 7);
    /// assert_eq!(surge.height_at(0x1_2345, 0x1_0000)?, 7);
    /// assert!(matches!(surge.height_at(-1, 0), Err(QueryError::OutsideMesh { .. })));
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    pub fn height_at(&self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        let p = QueryPoint::locate(x_q16, z_q16, N as u32, M as u32)?;
        let ([n0, n1], [m0, m1]) = (p.columns.map(usize::from), p.rows.map(usize::from));
        // A corner of weight 0 is not reconstructed; the two of a row share one window pass.
        let row = |m: usize| -> [i16; 2] {
            if p.fx_q16 == 0 {
                let [h] = self.cells_in_row(m, [n0]);
                [h, h]
            } else {
                self.cells_in_row(m, [n0, n1])
            }
        };
        let lower = row(m0);
        let upper = if p.fz_q16 == 0 { lower } else { row(m1) };
        Ok(p.blend([lower, upper]))
    }

    /// The [`SlopeScale`] of this surge's mesh (N columns over `length_x`, M rows over
    /// `length_z`), for [`normals_row`](crate::HeightField::normals_row). Floating point:
    /// call it once, at start-up.
    pub fn slope_scale(&self) -> SlopeScale {
        SlopeScale::new(self.blob().fields(), N as u32, M as u32)
    }
}

impl<const N: usize, const M: usize, const K: usize> HeightField<N> for Surge<'_, N, M, K> {
    fn rows(&self) -> usize {
        M
    }
    fn set_clock(&mut self, tau: U16F16) {
        Surge::set_clock(self, tau);
    }
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        Surge::set_settings(self, settings)
    }
    fn settings(&self) -> Settings {
        Surge::settings(self)
    }
    fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange> {
        Surge::row(self, m, heights)
    }
    fn last_row_empty(&self, n: usize) -> bool {
        Surge::last_row_empty(self, n)
    }
    fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        Surge::height_at(self, x_q16, z_q16)
    }
}
