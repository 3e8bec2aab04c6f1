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

impl<const K: usize> LineWindow<'_, K> {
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

    /// Line `t` (of [`bounds`](Self::bounds)) of the window around `centre`: its frame and z
    /// weight, or `None` for an inserted line of a blob without them.
    #[inline(always)]
    pub(super) fn line<const M: usize>(&self, t: i32, centre: i32) -> Option<(u16, u16)> {
        let j = (t - 1) as usize;
        if !self.kernel.inserted && j % 2 == 1 {
            return None;
        }
        let w = self.kernel.window_weight(t * M as i32 - centre);
        let frame = self.lines.get(j / 2).and_then(|pair| pair.get(j % 2)).copied();
        Some((held(frame, 0, "a window's lines are slice lines"), w))
    }

    /// Calls `emit` with each batch of at most [`LINE_BATCH`] `(frame, w_z)` pairs of row
    /// `m`'s window (mesh rows `M`), in line order: the batches the row path cuts.
    #[inline(always)]
    pub(super) fn batches<const M: usize>(&self, m: u32, mut emit: impl FnMut(&[(u16, u16)])) {
        let (centre, first, last) = self.bounds::<M>(m);
        let mut batch = LineBatch::new();
        for t in first..=last {
            let Some((frame, w)) = self.line::<M>(t, centre) else { continue };
            batch.push(frame, w);
            if batch.is_full() || t == last {
                emit(batch.pairs());
                batch.clear();
            }
        }
        if !batch.is_empty() {
            emit(batch.pairs());
        }
    }
}

/// One batch of a window's merged `(frame, w_z)` pairs.
pub(super) struct LineBatch {
    pairs: [(u16, u16); LINE_BATCH],
    len: usize,
}

impl LineBatch {
    /// No pairs.
    #[inline(always)]
    pub(super) const fn new() -> LineBatch {
        LineBatch { pairs: [(0, 0); LINE_BATCH], len: 0 }
    }

    /// Adds line `(frame, w)`: to the last pair if that shows the same frame and the summed
    /// weight stays below 2^15 (so that it still multiplies in signed 16-bit lanes), else as a
    /// new pair. The caller cuts a full batch before the next line.
    #[inline(always)]
    pub(super) fn push(&mut self, frame: u16, w: u16) {
        match self.len.checked_sub(1).and_then(|i| self.pairs.get_mut(i)) {
            Some(previous) if previous.0 == frame && previous.1 as u32 + w as u32 <= i16::MAX as u32 => {
                previous.1 += w
            }
            _ => {
                let slot = self.pairs.get_mut(self.len);
                debug_assert!(slot.is_some(), "invariant broken: a full batch is cut before the next line");
                if let Some(slot) = slot {
                    *slot = (frame, w);
                    self.len += 1;
                }
            }
        }
    }

    /// Whether the batch holds [`LINE_BATCH`] pairs.
    #[inline(always)]
    pub(super) fn is_full(&self) -> bool {
        self.len == LINE_BATCH
    }

    /// Whether the batch holds no pair.
    #[inline(always)]
    pub(super) fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The pairs, in line order.
    #[inline(always)]
    pub(super) fn pairs(&self) -> &[(u16, u16)] {
        self.pairs.get(..self.len).unwrap_or(&[])
    }

    /// Empties the batch.
    #[inline(always)]
    pub(super) fn clear(&mut self) {
        self.len = 0;
    }
}
