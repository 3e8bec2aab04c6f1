//! Single cells of a row, reconstructed exactly as the row path reconstructs them: the point
//! queries' path ([`Surge::height_at`](super::Surge::height_at)), and the whirlpool's
//! parameter plane, which evaluates only the plane cells its output cells sample.

use super::Surge;
use super::sums::{RowOut, RowSums, line_records, line_terms, one_pass};
use super::window::{LINE_BATCH, gather};
use crate::blob::ColumnRecord;
use crate::fixed_point::mean_from_row_sums;

impl<'a, const N: usize, const M: usize, const K: usize> Surge<'a, N, M, K> {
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
        self.row_cell_sums(m, columns).map(|s| if s.den == 0 { 0 } else { mean_from_row_sums(s.num, s.den) })
    }

    /// The row sums of `columns` (clamped into the mesh) over row m's window: what
    /// [`cells_in_row`](Self::cells_in_row) and
    /// [`cells_or_empty_in_row`](Self::cells_or_empty_in_row) divide. Inlined into both, as the
    /// loop was written in each.
    #[inline(always)]
    fn row_cell_sums<const C: usize>(&self, m: usize, columns: [usize; C]) -> [RowSums; C] {
        let m = m.min(M - 1) as u32;
        let columns = columns.map(|n| n.min(N - 1));
        let profiles = self.profiles;
        let mut sums = [RowSums::ZERO; C];
        self.window().batches::<M>(m, |batch| {
            for &(frame, w) in batch {
                // The same lines the row path keeps.
                let Some(records) = line_records::<N>(profiles, frame) else { continue };
                for (sum, &n) in sums.iter_mut().zip(&columns) {
                    // n <= N − 1 (clamped above).
                    if let Some(record) = records.get(n) {
                        let (a, term) = line_terms(w, record.word());
                        sum.add(a, term);
                    }
                }
            }
        });
        sums
    }

    /// Cells `columns` (each below N) of a row whose window is `lines` (their column records
    /// and z weights), exactly as [`row`](Self::row) computes them:
    /// each its height, or `None` where its window is empty.
    #[inline(always)]
    pub(crate) fn cells_of_lines<const C: usize>(
        lines: &[(&[ColumnRecord; N], i32)],
        columns: [usize; C],
    ) -> [Option<i16>; C] {
        // Within the records (the caller's columns are), and visibly so to the compiler: no
        // check per line.
        let columns = columns.map(|n| n.min(N - 1));
        let mut sums = [RowSums::ZERO; C];
        for &(records, w) in lines {
            for (sum, &n) in sums.iter_mut().zip(&columns) {
                if let Some(record) = records.get(n) {
                    let (a, term) = line_terms(w, record.word());
                    sum.add(a, term);
                }
            }
        }
        sums.map(|s| if s.den == 0 { None } else { Some(mean_from_row_sums(s.num, s.den)) })
    }

    /// Row `m`'s window at the current clock as its merged lines, each its frame and z weight
    /// (4 bytes a line), written to the start of `out`, if they are one batch and fit `out`: the same
    /// walk and [`gather`] as the row path. Their count, or `None`.
    pub(crate) fn window_frames(&self, m: usize, out: &mut [(u16, u16)]) -> Option<usize> {
        let m = m.min(M - 1) as u32;
        let mut lines = self.window().lines::<M>(m);
        let mut batch = [(0u16, 0i32); LINE_BATCH];
        let count = gather(&mut lines, &mut batch, |frame| frame);
        if !lines.is_done() || count > out.len() {
            return None;
        }
        // Merged weights stay below 2^15 (`gather`), so they fit u16.
        for (slot, &(frame, w)) in out.iter_mut().zip(batch.iter().take(count)) {
            *slot = (frame, w as u16);
        }
        Some(count)
    }

    /// The column records and weights of `L` or fewer merged lines from
    /// [`window_frames`](Self::window_frames), and how many.
    #[inline(always)]
    fn records_of_frames<const L: usize>(
        &self,
        lines: &[(u16, u16)],
    ) -> ([(&'a [ColumnRecord; N], i32); L], usize) {
        let profiles = self.profiles;
        let mut out = [(RowOut::<N>::NO_COLUMNS, 0i32); L];
        let mut count = 0;
        for (slot, &(frame, w)) in out.iter_mut().zip(lines) {
            *slot = (line_records::<N>(profiles, frame).unwrap_or(RowOut::<N>::NO_COLUMNS), w as i32);
            count += 1;
        }
        (out, count)
    }

    /// Cells `span` of a row whose window is `lines` (at most `L`, from
    /// [`window_frames`](Self::window_frames)) into `heights[span]`, exactly as
    /// [`row`](Self::row) computes them (the same sums and division; 0 for an empty window);
    /// the other entries of `heights` are left as they were. Returns the count of empty
    /// windows. `L` must fit one pass ([`one_pass`]), else nothing is written and `None` is
    /// returned.
    #[inline(always)]
    pub(crate) fn span_of_frames<const L: usize>(
        &self,
        lines: &[(u16, u16)],
        span: core::ops::Range<usize>,
        heights: &mut [i16; N],
    ) -> Option<u32> {
        if !one_pass(L) {
            return None;
        }
        let (records, count) = self.records_of_frames::<L>(lines);
        let mut out = RowOut { acc: None, empty_cells: 0 };
        out.finish_span(records.get(..count).unwrap_or(&[]), span, heights);
        Some(out.empty_cells)
    }

    /// [`cells_of_lines`](Self::cells_of_lines) for lines from
    /// [`window_frames`](Self::window_frames) (at most `L`).
    pub(crate) fn cells_of_frames<const L: usize, const C: usize>(
        &self,
        lines: &[(u16, u16)],
        columns: [usize; C],
    ) -> [Option<i16>; C] {
        let (records, count) = self.records_of_frames::<L>(lines);
        Self::cells_of_lines(records.get(..count).unwrap_or(&[]), columns)
    }

    /// [`cells_in_row`](Self::cells_in_row) with `None` where a cell's window is empty.
    pub(crate) fn cells_or_empty_in_row<const C: usize>(
        &self,
        m: usize,
        columns: [usize; C],
    ) -> [Option<i16>; C] {
        self.row_cell_sums(m, columns)
            .map(|s| if s.den == 0 { None } else { Some(mean_from_row_sums(s.num, s.den)) })
    }
}
