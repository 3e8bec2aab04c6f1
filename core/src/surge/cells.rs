//! Single cells of a row, reconstructed exactly as the row path reconstructs them: the point
//! queries' path ([`Surge::height_at`](super::Surge::height_at)), and the whirlpool's
//! parameter plane, which evaluates only the plane cells its output cells sample.

use super::Surge;
use super::sums::{RowOut, RowSums, line_records, line_terms};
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
        sums.map(|s| if s.den == 0 { 0 } else { mean_from_row_sums(s.num, s.den) })
    }

    /// Row `m`'s window at the current clock as its merged lines (each line's column records
    /// and z weight), written to the start of `out`, if they are one batch and fit `out`: the
    /// lines the row path sums (the same walk and [`gather`]). Their count, or `None` (then use
    /// [`cells_or_empty_in_row`](Self::cells_or_empty_in_row)).
    pub(crate) fn window_records(&self, m: usize, out: &mut [(&'a [ColumnRecord; N], i32)]) -> Option<usize> {
        let m = m.min(M - 1) as u32;
        let profiles = self.profiles;
        let records = |frame| line_records::<N>(profiles, frame).unwrap_or(RowOut::<N>::NO_COLUMNS);
        let mut lines = self.window().lines::<M>(m);
        let mut batch = [(RowOut::<N>::NO_COLUMNS, 0i32); LINE_BATCH];
        let count = gather(&mut lines, &mut batch, records);
        if !lines.is_done() || count > out.len() {
            return None;
        }
        for (slot, pair) in out.iter_mut().zip(batch.iter().take(count)) {
            *slot = *pair;
        }
        Some(count)
    }

    /// Cells `columns` (each below N) of a row whose window is `lines` (from
    /// [`window_records`](Self::window_records)), exactly as [`row`](Self::row) computes them:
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

    /// [`cells_in_row`](Self::cells_in_row) with `None` where a cell's window is empty.
    pub(crate) fn cells_or_empty_in_row<const C: usize>(
        &self,
        m: usize,
        columns: [usize; C],
    ) -> [Option<i16>; C] {
        let m = m.min(M - 1) as u32;
        let columns = columns.map(|n| n.min(N - 1));
        let profiles = self.profiles;
        let mut sums = [RowSums::ZERO; C];
        self.window().batches::<M>(m, |batch| {
            for &(frame, w) in batch {
                let Some(records) = line_records::<N>(profiles, frame) else { continue };
                for (sum, &n) in sums.iter_mut().zip(&columns) {
                    if let Some(record) = records.get(n) {
                        let (a, term) = line_terms(w, record.word());
                        sum.add(a, term);
                    }
                }
            }
        });
        sums.map(|s| if s.den == 0 { None } else { Some(mean_from_row_sums(s.num, s.den)) })
    }
}
