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
        let grid = self.grid_of(which);
        let at = |j: u16, i: u16| {
            let cell = grid.get(j as usize).and_then(|row| row.get(i as usize)).copied();
            to_quanta(held(cell, 0, "a located grid cell is in the grid"))
        };
        let corners = [[at(j0, i0), at(j0, i1)], [at(j1, i0), at(j1, i1)]];
        Ok(QueryPoint { columns: [i0, i1], rows: [j0, j1], fx_q16, fz_q16 }.blend(corners))
    }

    /// Adds the layer to mesh row `m` of `heights`, saturating in `i16` quanta; each cell gets
    /// what [`value_at`](Self::value_at) gives at its centre. Returns whether it added
    /// anything (false for an idle layer, an all-zero stretch of the grid, or `m` past the mesh).
    ///
    /// Cost: `GX` blends along z, then per mesh cell one add, one shift and the saturating
    /// add (spans between two zero grid cells are skipped).
    pub fn add_to_row(&self, m: usize, heights: &mut [i16; N]) -> bool {
        if !self.active || m >= self.rows as usize {
            return false;
        }
        // The row's centre, exact in Q16.16 (m < rows <= 2^15).
        let (j0, j1, fz_q16) = grid_axis(((m as i32) << 16) | (1 << 15), self.z_shift, GZ);
        let dz_bits = self.z_shift + 1;
        let (dz, wz) = (1i32 << dz_bits, (fz_q16 >> (16 - dz_bits)) as i32);
        let grid = self.grid();
        let zero = [0i32; GX];
        let lower = grid.get(j0 as usize).unwrap_or(&zero);
        let upper = grid.get(j1 as usize).unwrap_or(&zero);
        // The z blends of the grid's quanta, in units of 1 / (2 S_z): |zs| <= 2^15 · 2^7.
        let mut zs = [0i32; GX];
        let mut any = 0;
        for ((z, &a), &b) in zs.iter_mut().zip(lower).zip(upper) {
            *z = to_quanta(a) as i32 * (dz - wz) + to_quanta(b) as i32 * wz;
            any |= *z;
        }
        if any == 0 {
            return false;
        }
        let s = 1usize << Self::X_SHIFT;
        let half = s >> 1;
        let dx_bits = Self::X_SHIFT + 1;
        let dx = 1i32 << dx_bits;
        let shift = dx_bits + dz_bits;
        let round = 1i32 << (shift - 1);
        // The first cell of a span sits at 1 / (2S) past its grid centre (0 when S = 1).
        let wx0 = 1 + 2 * half as i32 - s as i32;
        let constant = |z: i32, cells: &mut [i16]| {
            let v = (z * dx + round) >> shift;
            if v != 0 {
                cells.iter_mut().for_each(|h| add_saturating(h, v));
            }
        };
        let Some((lead, rest)) = heights.split_at_mut_checked(half) else { return false };
        let Some((mid, trail)) = rest.split_at_mut_checked((GX - 1) * s) else { return false };
        constant(zs.first().copied().unwrap_or(0), lead);
        for (span, pair) in mid.chunks_exact_mut(s).zip(zs.windows(2)) {
            let &[a, b] = pair else { continue };
            if a == 0 && b == 0 {
                continue;
            }
            let delta = b - a;
            let mut acc = a * dx + delta * wx0 + round;
            for h in span {
                add_saturating(h, acc >> shift);
                acc += 2 * delta;
            }
        }
        constant(zs.last().copied().unwrap_or(0), trail);
        true
    }

    /// The layer alone on mesh row `m` (what [`add_to_row`](Self::add_to_row) adds), zeros
    /// for an idle layer or `m` past the mesh.
    pub fn row_into(&self, m: usize, out: &mut [i16; N]) {
        *out = [0; N];
        self.add_to_row(m, out);
    }
}
