//! The row sums of eq. (7): each line's terms added per cell, then one division per cell.
//!
//! A pass takes a batch of merged lines (their column records and z weights) over the cells of
//! a row, keeping each cell's two sums `S_den`, `S_num` (see the [surge's docs](super)) in
//! registers across the lines; the last pass of a row divides them straight into the heights
//! ([`mean_from_row_sums`]), earlier ones (a row with more merged lines than one pass holds)
//! leave them in an accumulator on the stack of that row. SIMD hosts block
//! [`CHUNK`] columns per pass and vectorise [`lane_terms`]; the Cortex-M4 streams up to
//! `PASS_LINES` lines per pass with [`line_terms`]. Integer sums are exact, so both orders
//! give the same bits.

use crate::blob::ColumnRecord;
use crate::fixed_point::mean_from_row_sums;
#[cfg(not(target_arch = "arm"))]
use crate::fixed_point::mean_from_row_sums_f64;

/// Columns whose sums stay in (SIMD) registers while the lines of a batch are added.
#[cfg(not(target_arch = "arm"))]
const CHUNK: usize = 8;
/// Lines per streamed pass over the columns on the Cortex-M4: their record pointers, the
/// weights and a cell's two sums fill its registers.
#[cfg(target_arch = "arm")]
const PASS_LINES: usize = 7;

/// Whether a row whose window is one batch of `lines` merged lines is summed in one pass per
/// column (no partial sums): any batch on SIMD hosts, up to `PASS_LINES` on the Cortex-M4.
#[inline(always)]
pub(super) const fn one_pass(lines: usize) -> bool {
    #[cfg(target_arch = "arm")]
    let fits = lines <= PASS_LINES;
    #[cfg(not(target_arch = "arm"))]
    let fits = lines <= super::window::LINE_BATCH;
    fits
}

/// `span` within `0..N`, widened to the whole [`CHUNK`]s the register-blocked sums work on
/// (so that every partial sum a later pass of the row reads was written by its first pass).
pub(super) fn whole_chunks<const N: usize>(span: core::ops::Range<usize>) -> core::ops::Range<usize> {
    #[cfg(not(target_arch = "arm"))]
    let span = {
        let blocked = (N / CHUNK) * CHUNK;
        let end = if span.end > blocked { span.end } else { span.end.div_ceil(CHUNK) * CHUNK };
        (span.start / CHUNK) * CHUNK..end
    };
    span.start.min(N)..span.end.min(N).max(span.start.min(N))
}

/// A column's two row sums `S_den` (below 2^29) and `S_num` (`-S_den / 2 - L <= S_num <=
/// S_den / 2`), side by side so that the Cortex-M4 reads and writes both with one `ldrd` /
/// `strd`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C)]
pub(super) struct RowSums {
    pub(super) den: u32,
    pub(super) num: i32,
}

impl RowSums {
    pub(super) const ZERO: RowSums = RowSums { den: 0, num: 0 };

    /// Adds one line's terms. Wrapping: the bounds in the [surge's docs](super) keep both sums in
    /// range for every valid blob, and nothing can panic for any other.
    #[inline(always)]
    pub(super) fn add(&mut self, a: i32, term: i32) {
        self.den = self.den.wrapping_add(a as u32);
        self.num = self.num.wrapping_add(term);
    }
}

/// What the passes over one row's lines write: the partial sums between passes (none for a
/// row summed in one pass), and the count of empty windows the last pass found (the heights go
/// to the caller's row).
pub(super) struct RowOut<'s, const N: usize> {
    pub(super) acc: Option<&'s mut [RowSums; N]>,
    pub(super) empty_cells: u32,
}

impl<const N: usize> RowOut<'_, N> {
    /// Empty column records, the filler of a batch's unused slots.
    pub(super) const NO_COLUMNS: &'static [ColumnRecord; N] = &[ColumnRecord::new(0, 0); N];

    /// Column `n`'s partial sums (only a row summed in several passes loads them).
    #[inline(always)]
    fn partial(&self, n: usize) -> RowSums {
        let sums = self.acc.as_ref().and_then(|acc| acc.get(n)).copied();
        debug_assert!(sums.is_some(), "invariant broken: a row summed in passes has its accumulator");
        sums.unwrap_or(RowSums::ZERO)
    }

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
    /// means take one `f64` division each ([`mean_from_row_sums_f64`]: the same heights as
    /// [`mean_from_row_sums`], proven and tested). The Cortex-M4 replay checks the digest.
    ///
    /// Every index is in range: `c < N / CHUNK` and `i < CHUNK` give `n0 + i < N`, and the
    /// tail loop runs `n < N`, over `[_; N]` records and accumulators. With `N` a constant the
    /// compiler sees this too and emits no checks; `get` would obscure the vectorised loop.
    #[cfg(not(target_arch = "arm"))]
    #[allow(clippy::indexing_slicing)]
    pub(super) fn sum_columns<const PARTIAL: bool, const FINISH: bool>(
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
                    let sums = self.partial(n0 + i);
                    (den[i], num[i]) = (sums.den as i32, sums.num);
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
                // `mean_from_row_sums` lane by lane, with f64 divisions (the same heights; SIMD
                // divides two or more lanes at a time).
                let mut mean = [0i16; CHUNK];
                for i in 0..CHUNK {
                    mean[i] = mean_from_row_sums_f64(num[i], den[i] as u32);
                }
                for i in 0..CHUNK {
                    self.finish(Some(&mut heights[n0 + i]), den[i] as u32, || mean[i]);
                }
            } else {
                for i in 0..CHUNK {
                    self.store(n0 + i, RowSums { den: den[i] as u32, num: num[i] }, false, heights);
                }
            }
        }
        // The last columns when N is not a multiple of CHUNK.
        for n in ((N / CHUNK) * CHUNK).max(span.start)..span.end.min(N) {
            let mut sums = if PARTIAL { self.partial(n) } else { RowSums::ZERO };
            for &(p, w) in lines {
                let (a, term) = line_terms(w, p[n].word());
                sums.add(a, term);
            }
            self.store(n, sums, FINISH, heights);
        }
    }

    /// Adds `w · profile` for each `(profile, w)` of `lines` to the sums of the cells `span`,
    /// which start from `acc` if `partial` and from 0 otherwise; then either divides them into
    /// `heights` (if `finish`, counting the empty windows in `empty_cells`) or stores them in
    /// `acc` for the row's next batch (`heights` untouched).
    #[inline(always)]
    pub(super) fn add_lines(
        &mut self,
        lines: &[(&[ColumnRecord; N], i32)],
        span: core::ops::Range<usize>,
        partial: bool,
        finish: bool,
        heights: &mut [i16; N],
    ) {
        match (partial, finish) {
            (false, false) => self.sum_columns::<false, false>(lines, span, heights),
            (true, false) => self.sum_columns::<true, false>(lines, span, heights),
            (false, true) => self.sum_columns::<false, true>(lines, span, heights),
            (true, true) => self.sum_columns::<true, true>(lines, span, heights),
        }
    }

    /// The lines' sums and heights of the cells `span` (one pass: [`one_pass`] of the lines'
    /// count), written to `heights[span]` only, counting empty windows: the whirlpool's tiles
    /// of a plane row, which share a row buffer with other tiles. The register-blocked SIMD
    /// pass writes whole [`CHUNK`]s, so a span not cut at them takes the scalar form (the
    /// same integers).
    #[cfg(not(target_arch = "arm"))]
    #[inline(always)]
    pub(super) fn finish_span(
        &mut self,
        lines: &[(&[ColumnRecord; N], i32)],
        span: core::ops::Range<usize>,
        heights: &mut [i16; N],
    ) {
        if !span.start.is_multiple_of(CHUNK) || (!span.end.is_multiple_of(CHUNK) && span.end < N) {
            for n in span.start.min(N)..span.end.min(N) {
                let mut sums = RowSums::ZERO;
                for &(p, w) in lines {
                    if let Some(record) = p.get(n) {
                        let (a, term) = line_terms(w, record.word());
                        sums.add(a, term);
                    }
                }
                self.store(n, sums, true, heights);
            }
            return;
        }
        self.add_lines(lines, span, false, true, heights);
    }

    /// The lines' sums and heights of the cells `span` (see the SIMD hosts' form): on the
    /// Cortex-M4 one streamed pass of `lines.len()` lines, without the row path's grouping.
    #[cfg(target_arch = "arm")]
    #[inline(always)]
    pub(super) fn finish_span(
        &mut self,
        lines: &[(&[ColumnRecord; N], i32)],
        span: core::ops::Range<usize>,
        heights: &mut [i16; N],
    ) {
        macro_rules! pass {
            ($($r:literal),*) => {
                match lines.len() {
                    $($r => self.stream::<$r, false, true>(lines, span, heights),)*
                    _ => self.add_lines(lines, span, false, true, heights),
                }
            };
        }
        pass!(1, 2, 3, 4, 5, 6, 7)
    }

    /// The last step for one cell: divide (`finish`) or keep the partial sums.
    #[inline(always)]
    fn store(&mut self, n: usize, sums: RowSums, finish: bool, heights: &mut [i16; N]) {
        if finish {
            self.finish(heights.get_mut(n), sums.den, || mean_from_row_sums(sums.num, sums.den));
        } else {
            let acc = self.acc.as_mut().and_then(|acc| acc.get_mut(n));
            debug_assert!(acc.is_some(), "invariant broken: a row summed in passes has its accumulator");
            if let Some(acc) = acc {
                *acc = sums;
            }
        }
    }

    /// [`sum_columns`](Self::sum_columns) for the Cortex-M4 (no SIMD, 13 general registers):
    /// the lines go through the columns in groups of up to [`PASS_LINES`], each cell's two sums
    /// in registers, so a cell costs, per line, a word load and three DSP instructions
    /// (`smultb` for `a = w · Den`, an add, `smlawb` adding `floor(a · h / 2^16)`), and the
    /// last group divides: a row whose merged lines fit one group (every row of the paper-sized
    /// fixture) never stores a partial sum ([`one_pass`]). Why seven lines and one fused pass:
    /// `docs/decisions.md`, "Loop order per target, and fused passes".
    #[cfg(target_arch = "arm")]
    pub(super) fn sum_columns<const PARTIAL: bool, const FINISH: bool>(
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
            let mut sums = if LOAD { self.partial(n) } else { RowSums::ZERO };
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
pub(super) const fn line_terms(w: i32, word: u32) -> (i32, i32) {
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

/// The column records of `frame`, the frame a line shows, from the blob's records (`profiles`,
/// frame f at index f): they exist, because the sampler clamps or wraps into the blob's frames
/// and `N` is the blob's columns (checked when the surge was built).
#[inline(always)]
pub(super) fn line_records<const N: usize>(
    profiles: &[[ColumnRecord; N]],
    frame: u16,
) -> Option<&[ColumnRecord; N]> {
    let records = profiles.get(frame as usize);
    debug_assert!(records.is_some(), "invariant broken: line frame {frame} has no column records");
    records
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
