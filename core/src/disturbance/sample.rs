//! The layer on the mesh: at a point (bilinear between grid centres) and over a mesh row
//! (the same values, summed incrementally).

use crate::invariant::held;
use crate::query::{QueryError, QueryPoint};

use super::{Disturbance, to_quanta};

/// The grid centres around `v_q16` (Q16.16 mesh cells) along an axis of `cells` grid cells,
/// each `2^shift` mesh cells wide, and the fraction between them (Q0.16): the grid coordinate
/// `u = (v − 2^shift · 2^15) / 2^shift` (floor), clamped to the outermost centres. At a mesh
/// cell centre the division is exact.
const fn grid_axis(v_q16: i32, shift: u32, cells: usize) -> (u16, u16, u32) {
    let u = (v_q16 as i64 - (1i64 << (15 + shift))) >> shift;
    let last = (cells as i64 - 1) << 16;
    let u = if u < 0 {
        0
    } else if u > last {
        last
    } else {
        u
    };
    let i0 = u >> 16;
    let i1 = if i0 + 1 < cells as i64 { i0 + 1 } else { i0 };
    // 0 <= i0 <= i1 < cells <= 4096: exact casts.
    (i0 as u16, i1 as u16, (u & 0xffff) as u32)
}

/// Fractional bits of the z weights: `2 S_z <= 2 · MAX_RATIO = 2^7`.
const Z_BITS: u32 = 7;
const _: () = assert!(2 * super::MAX_RATIO == 1 << Z_BITS);

/// [`grid_axis`] at the centre of mesh row `m < 4096` (in 32 bits: every term is below 2^29),
/// the rows' per-call set-up.
#[inline(always)]
fn row_axis(m: usize, shift: u32, cells: usize) -> (u16, u16, u32) {
    let centre = ((m.min(4095) as i32) << 16) | (1 << 15);
    let u = (centre - (1 << (15 + shift))) >> shift;
    let last = (cells.min(4096) as i32 - 1) << 16;
    let u = u.clamp(0, last.max(0));
    let i0 = u >> 16;
    let i1 = if i0 + 1 < cells as i32 { i0 + 1 } else { i0 };
    (i0 as u16, i1 as u16, (u & 0xffff) as u32)
}

/// `h + d`, saturated to `i16`.
#[inline(always)]
fn add_saturating(h: &mut i16, d: i32) {
    *h = (*h as i32 + d).clamp(i16::MIN as i32, i16::MAX as i32) as i16;
}

impl<const N: usize, const GX: usize, const GZ: usize> Disturbance<N, GX, GZ> {
    /// The layer now at `(x_q16, z_q16)` (Q16.16 mesh cells), height quanta; a point outside
    /// the mesh is [`QueryError::OutsideMesh`].
    pub fn value_at(&self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        self.sample(self.current, x_q16, z_q16)
    }

    /// The layer a tick before at `(x_q16, z_q16)`.
    pub fn previous_value_at(&self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        self.sample(self.current ^ 1, x_q16, z_q16)
    }

    fn sample(&self, which: usize, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        QueryPoint::locate(x_q16, z_q16, N as u32, self.rows)?;
        if !self.active {
            return Ok(0);
        }
        let (i0, i1, fx_q16) = grid_axis(x_q16, Self::X_SHIFT, GX);
        let (j0, j1, fz_q16) = grid_axis(z_q16, self.z_shift, GZ);
        let (quanta, grid) = (&self.quanta, self.grid_of(which));
        let current = which == self.current;
        let at = |j: u16, i: u16| {
            let (j, i) = (j as usize, i as usize);
            let cell = if current {
                quanta.get(j).and_then(|row| row.get(i)).copied()
            } else {
                grid.get(j).and_then(|row| row.get(i)).map(|&v| to_quanta(v))
            };
            held(cell, 0, "a located grid cell is in the grid")
        };
        let corners = [[at(j0, i0), at(j0, i1)], [at(j1, i0), at(j1, i1)]];
        Ok(QueryPoint { columns: [i0, i1], rows: [j0, j1], fx_q16, fz_q16 }.blend(corners))
    }

    /// Adds the layer to mesh row `m` of `heights`, saturating in `i16` quanta; each cell gets
    /// what [`value_at`](Self::value_at) gives at its centre. Returns whether it added
    /// anything (false for an idle layer, an all-zero stretch of the grid, or `m` past the mesh).
    ///
    /// Cost: per grid column one blend along z, then per mesh cell one add, one shift and the
    /// saturating add (a row between two quiet grid rows is skipped).
    pub fn add_to_row(&self, m: usize, heights: &mut [i16; N]) -> bool {
        if !self.active || m >= self.rows as usize {
            return false;
        }
        let (j0, j1, fz_q16) = row_axis(m, self.z_shift, GZ);
        // The z weight in Q7 (exact: the fraction is a multiple of 1 / (2 S_z) and 2 S_z <= 2^7),
        // so that every shift below is a constant.
        let wz = (fz_q16 >> (16 - Z_BITS)) as i32;
        let (Some(lower), Some(upper)) = (self.quanta.get(j0 as usize), self.quanta.get(j1 as usize)) else {
            return false;
        };
        let active = |j: u16| self.row_active.get(j as usize).copied().unwrap_or(false);
        if !active(j0) && !active(j1) {
            return false;
        }
        let s = 1usize << Self::X_SHIFT;
        let half = s >> 1;
        let dx_bits = Self::X_SHIFT + 1;
        let shift = dx_bits + Z_BITS;
        let round = 1i32 << (shift - 1);
        // The first cell of a span sits at 1 / (2S) past its grid centre (0 when S = 1).
        let wx0 = 1 + 2 * half as i32 - s as i32;
        // The z blend of grid column i's quanta in Q7 (|z| <= 2^22); times 2 S_x (<= 2^7) the
        // sums below stay within ±2^30.
        let blend = |a: i16, b: i16| ((a as i32) << Z_BITS) + (b as i32 - a as i32) * wz;
        let constant = |z: i32, cells: &mut [i16]| {
            let v = ((z << dx_bits) + round) >> shift;
            if v != 0 {
                cells.iter_mut().for_each(|h| add_saturating(h, v));
            }
        };
        let Some((lead, rest)) = heights.split_at_mut_checked(half) else { return false };
        let Some((mid, trail)) = rest.split_at_mut_checked((GX - 1) * s) else { return false };
        let mut columns = lower.iter().zip(upper).map(|(&a, &b)| blend(a, b));
        let first = columns.next().unwrap_or(0);
        constant(first, lead);
        let mut a = first;
        for (span, b) in mid.chunks_exact_mut(s).zip(columns) {
            let delta = b - a;
            let mut acc = (a << dx_bits) + delta * wx0 + round;
            for h in span {
                add_saturating(h, acc >> shift);
                acc += 2 * delta;
            }
            a = b;
        }
        constant(a, trail);
        true
    }

    /// The layer alone on mesh row `m` (what [`add_to_row`](Self::add_to_row) adds), zeros
    /// for an idle layer or `m` past the mesh.
    pub fn row_into(&self, m: usize, out: &mut [i16; N]) {
        *out = [0; N];
        self.add_to_row(m, out);
    }
}
