//! The lines of a row's z window at the current clock, merged and cut into batches.
//!
//! Row m's window holds the slice lines `t = j + 1` with `|t·M − (2m + 1)·K| <= half_span`
//! (inserted lines only if the blob has them). Neighbouring lines that show the same frame are
//! one `(frame, w_z)` pair with their summed weight (the same integer sum, and one profile
//! read instead of two), within a batch of at most [`LINE_BATCH`] pairs.
//!
//! The row path ([`Surge::row`](super::Surge::row)) and the single-cell path
//! ([`LineWindow::batches`]) walk the window with the same [`LineWindow::bounds`],
//! [`LineWindow::line`] and [`LineBatch::push`] and cut the same batches, so a cell equals its
//! row's entry bit for bit (`tests/tests/it/core_query.rs` checks every cell of the fixture at
//! every `DIGEST_CLOCKS` clock, and the firmware's `height_at` digest pins it on the M4). The
//! row path keeps its own loop (it flushes a full batch into the row accumulators and finishes
//! the last one), because routing it through [`batches`](LineWindow::batches)' closure costs
//! the Cortex-M4 more instructions (`docs/decisions.md`, "Point queries").

use crate::invariant::held;

use super::kernel::ZKernel;

/// Merged lines gathered per batch of a row's window (the largest window at the defaults
/// holds 9 lines).
pub(super) const LINE_BATCH: usize = 16;

/// What the z window of a row needs: the lines' frames at the current clock and the z kernel
/// (borrowed from a [`Surge`](super::Surge)).
pub(super) struct LineWindow<'b, const K: usize> {
    /// Frame of each line: `[k][0]` real slice k, `[k][1]` inserted slice k + ½.
    pub(super) lines: &'b [[u16; 2]; K],
    pub(super) kernel: &'b ZKernel,
}

impl<'b, const K: usize> LineWindow<'b, K> {
    /// Row `m`'s window on a mesh of `M` rows: its centre `(2m + 1)·K` and its first and last
    /// line `t = j + 1` (`1 <= t <= 2K − 1`; `first > last` for an empty window).
    #[inline(always)]
    pub(super) fn bounds<const M: usize>(&self, m: u32) -> (i32, i32, i32) {
        // i32 throughout (no 64-bit division on the Cortex-M4): with M <= 4096, K <= 8192 and
        // a window of at most 64 cells, every value here is below 2^27 in magnitude.
        let (mm, k) = (M as i32, K as i32);
        let centre = (2 * m as i32 + 1) * k;
        let span = self.kernel.half_span as i32;
        // t = j + 1 with |t·M − centre| <= span, 1 <= t <= 2K − 1
        let first = (centre - span + mm - 1).div_euclid(mm).max(1);
        let last = (centre + span).div_euclid(mm).min(2 * k - 1);
        (centre, first, last)
    }

    /// The lines of row `m`'s window (mesh rows `M`) in line order, each as its frame and z
    /// weight; the odd (inserted) lines only if the blob has them. The weights are stepped
    /// through the kernel table: from one line to the next `d` grows by M, its entry by
    /// `M / gcd(M, K)` (one division per row, none per line).
    #[inline(always)]
    pub(super) fn lines<const M: usize>(&self, m: u32) -> WindowLines<'b> {
        let (centre, first, last) = self.bounds::<M>(m);
        // Line index j = t − 1; without inserted slices only the even ones.
        let stride = if self.kernel.inserted { 1 } else { 2 };
        let mut first = first;
        if stride == 2 && (first - 1) % 2 == 1 {
            first += 1;
        }
        let (entry, entry_step) = self.kernel.entry_of(first * M as i32 - centre, M as u32);
        WindowLines {
            frames: self.lines.as_flattened(),
            weights: self.kernel.weights(),
            j: (first - 1).max(0) as usize,
            end: last as usize,
            stride,
            entry,
            entry_step: entry_step * stride,
        }
    }

    /// Calls `emit` with each batch of at most [`LINE_BATCH`] `(frame, w_z)` pairs of row
    /// `m`'s window (mesh rows `M`), in line order: the batches the row path cuts (both with
    /// [`gather`]).
    #[inline(always)]
    pub(super) fn batches<const M: usize>(&self, m: u32, mut emit: impl FnMut(&[(u16, i32)])) {
        let mut lines = self.lines::<M>(m);
        let mut batch = [(0u16, 0i32); LINE_BATCH];
        loop {
            let count = gather(&mut lines, &mut batch, |frame| frame);
            emit(batch.get(..count).unwrap_or(&[]));
            if lines.is_done() {
                break;
            }
        }
    }
}

/// Moves the next merged lines of `lines` into `batch` (each with payload `payload(frame)`
/// and its summed z weight) and returns how many: neighbouring lines that show the same
/// frame are one pair while their summed weight stays below 2^15 (so that it still multiplies
/// in signed 16-bit lanes). Stops when the batch is full; the next batch starts with the next
/// line, so a line never merges across batches. Every path cuts the same batches with it
/// (merging changes the floors of eq. 7's sums, and so the bits).
///
/// Not inlined: the row path's column loops around it keep their registers, and this loop
/// keeps its own (inlined into them, its state was spilled at every line).
#[inline(never)]
pub(super) fn gather<P: Copy>(
    lines: &mut WindowLines<'_>,
    batch: &mut [(P, i32); LINE_BATCH],
    payload: impl Fn(u16) -> P,
) -> usize {
    // The walk's position in registers, written back once.
    let WindowLines { frames, weights, mut j, end, stride, mut entry, entry_step } = *lines;
    let mut count = 0usize;
    // The last pair's frame (none yet: no frame is u32::MAX) and summed weight.
    let (mut last, mut weight) = (u32::MAX, 0i32);
    while j < end {
        let frame = held(frames.get(j).copied(), 0, "a window's lines are slice lines");
        let w = held(weights.get(entry).copied(), 0, "a line of a row's window has a kernel entry") as i32;
        j += stride;
        entry = entry.wrapping_add(entry_step);
        if frame as u32 == last && weight + w <= i16::MAX as i32 {
            weight += w;
            if let Some(pair) = batch.get_mut(count.wrapping_sub(1)) {
                pair.1 = weight;
            }
            continue;
        }
        (last, weight) = (frame as u32, w);
        if let Some(pair) = batch.get_mut(count) {
            *pair = (payload(frame), weight);
        }
        count += 1;
        if count == LINE_BATCH {
            break;
        }
    }
    (lines.j, lines.entry) = (j, entry);
    count
}

/// The lines of one row's window, from [`LineWindow::lines`]: each `(frame, w_z)`.
#[derive(Clone, Copy)]
pub(super) struct WindowLines<'b> {
    /// Frame of line j at `frames[j]` (real slice j/2 if j is even, else the inserted one).
    frames: &'b [u16],
    weights: &'b [u16],
    /// The next line index, the last one (inclusive, as `t = j + 1 <= end`), and the step.
    j: usize,
    end: usize,
    stride: usize,
    /// The kernel entry of line j, and its step per line taken.
    entry: usize,
    entry_step: usize,
}

impl WindowLines<'_> {
    /// Whether every line was taken.
    #[inline(always)]
    pub(super) fn is_done(&self) -> bool {
        self.j >= self.end
    }
}
