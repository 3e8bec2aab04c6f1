//! Sources: an impulse at a point, and moving sources that push every tick (wakes).

use super::{Disturbance, MAX_STRENGTH, MOVERS, SourceError, UNIT_BITS, UNIT_MAX, UNIT_MIN, to_quanta};

/// A moving source: it adds its bump every tick after the step, then moves by its velocity.
/// Positions and radii in Q16.16 mesh cells (as the point queries), the velocity in Q16.16
/// mesh cells per tick (at most one grid cell per tick along each axis), the strength in
/// height quanta per tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mover {
    /// Centre x, Q16.16 mesh cells.
    pub x_q16: i32,
    /// Centre z, Q16.16 mesh cells.
    pub z_q16: i32,
    /// Velocity along x, Q16.16 mesh cells per tick.
    pub vx_q16: i32,
    /// Velocity along z, Q16.16 mesh cells per tick.
    pub vz_q16: i32,
    /// Radius, Q16.16 mesh cells (one grid cell ..= half the mesh's shorter side).
    pub radius_q16: i32,
    /// Peak of the bump added per tick, height quanta (negative: a trough, as a hull pushes).
    pub strength: i32,
}

/// What a source did to the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SourceReport {
    /// Grid cells the bump changed.
    pub cells: u32,
    /// Of those, cells that saturated at the `i16` range (the bump was cut there).
    pub saturated: u32,
}

impl<const N: usize, const GX: usize, const GZ: usize> Disturbance<N, GX, GZ> {
    /// The smallest and largest radius of a source, Q16.16 mesh cells: one grid cell, and half
    /// the mesh's shorter side (never less than one grid cell).
    pub fn radius_range_q16(&self) -> (i32, i32) {
        let (sx, sz) = self.ratio();
        let min = (sx.max(sz) as i64) << 16;
        let max = ((N as i64).min(self.rows as i64) << 15).max(min);
        (min.min(i32::MAX as i64) as i32, max.min(i32::MAX as i64) as i32)
    }

    /// Checks a source's centre, radius and strength.
    fn check(&self, x_q16: i32, z_q16: i32, radius_q16: i32, strength: i32) -> Result<(), SourceError> {
        let (columns, rows) = (N as u32, self.rows);
        let inside = |v: i32, cells: u32| v >= 0 && v as i64 <= (cells as i64) << 16;
        if !inside(x_q16, columns) || !inside(z_q16, rows) {
            return Err(SourceError::OutsideMesh { x_q16, z_q16, columns, rows });
        }
        let (min_q16, max_q16) = self.radius_range_q16();
        if radius_q16 < min_q16 || radius_q16 > max_q16 {
            return Err(SourceError::Radius { radius_q16, min_q16, max_q16 });
        }
        if !(-MAX_STRENGTH..=MAX_STRENGTH).contains(&strength) {
            return Err(SourceError::Strength { strength, max: MAX_STRENGTH });
        }
        Ok(())
    }

    /// Adds the bump `strength · (1 − d²/r²)²` around `(x_q16, z_q16)` to the current field
    /// (d, r in mesh cells; see the module docs), saturating at the `i16` range. The field a
    /// tick before is left alone, so the bump is also this tick's velocity.
    ///
    /// Errors (the layer is then unchanged): a centre outside the mesh, a radius outside
    /// [`radius_range_q16`](Self::radius_range_q16), a strength outside `±MAX_STRENGTH`.
    pub fn impulse(
        &mut self,
        x_q16: i32,
        z_q16: i32,
        radius_q16: i32,
        strength: i32,
    ) -> Result<SourceReport, SourceError> {
        self.check(x_q16, z_q16, radius_q16, strength)?;
        Ok(self.add_bump(x_q16, z_q16, radius_q16, strength))
    }

    /// Puts `mover` into slot `slot` (`0..MOVERS`), replacing what was there, or empties it
    /// (`None`). The mover first pushes at the end of the next [`step`](Self::step).
    pub fn set_mover(&mut self, slot: usize, mover: Option<Mover>) -> Result<(), SourceError> {
        let slots = MOVERS as u32;
        if slot >= MOVERS {
            return Err(SourceError::Slot { slot: slot.min(u32::MAX as usize) as u32, slots });
        }
        if let Some(m) = mover {
            self.check(m.x_q16, m.z_q16, m.radius_q16, m.strength)?;
            let (sx, sz) = self.ratio();
            let max_q16 = (sx.min(sz) as i32) << 16;
            if m.vx_q16.unsigned_abs() > max_q16 as u32 || m.vz_q16.unsigned_abs() > max_q16 as u32 {
                return Err(SourceError::Velocity { vx_q16: m.vx_q16, vz_q16: m.vz_q16, max_q16 });
            }
        }
        if let Some(s) = self.movers.get_mut(slot) {
            *s = mover;
        }
        Ok(())
    }

    /// The mover in slot `slot`, if any.
    pub fn mover(&self, slot: usize) -> Option<Mover> {
        self.movers.get(slot).copied().flatten()
    }

    /// Every mover pushes, then moves on; those whose centre leaves the mesh are removed.
    /// Returns how many left.
    pub(super) fn apply_movers(&mut self) -> u32 {
        let mut left = 0;
        for slot in 0..MOVERS {
            let Some(m) = self.mover(slot) else { continue };
            self.add_bump(m.x_q16, m.z_q16, m.radius_q16, m.strength);
            let moved = Mover {
                x_q16: m.x_q16.saturating_add(m.vx_q16),
                z_q16: m.z_q16.saturating_add(m.vz_q16),
                ..m
            };
            let still_inside = self.check(moved.x_q16, moved.z_q16, moved.radius_q16, moved.strength).is_ok();
            left += (!still_inside) as u32;
            if let Some(s) = self.movers.get_mut(slot) {
                *s = still_inside.then_some(moved);
            }
        }
        left
    }

    /// The bump of a checked source added to the current grid.
    ///
    /// In Q8.8 mesh cells: `d² < r² <= 2^38`, so `q = d² · 2^16 / r²` fits `u64`; `q` in
    /// `[0, 2^16)`, `w = (2^16 − q)² / 2^16` in Q16, and the cell gets
    /// `floor((strength · w + 2^3) / 2^4)` units of `2^-12` quanta (half up).
    fn add_bump(&mut self, x_q16: i32, z_q16: i32, radius_q16: i32, strength: i32) -> SourceReport {
        let mut report = SourceReport::default();
        let (x8, z8, r8) = ((x_q16 >> 8) as i64, (z_q16 >> 8) as i64, (radius_q16 >> 8) as i64);
        let r2 = (r8 * r8) as u64;
        if r2 == 0 || strength == 0 {
            return report;
        }
        let (sx, sz) = (1i64 << Self::X_SHIFT, 1i64 << self.z_shift);
        // Grid cell (i, j) has its centre at ((2i + 1) · S_x · 128, …) in Q8.8 mesh cells; the
        // cells within r of the centre lie in these ranges (one cell of margin each side).
        let span = |c: i64, s: i64, cells: usize| -> (usize, usize) {
            let lo = ((c - r8).div_euclid(s * 256) - 1).max(0);
            let hi = ((c + r8).div_euclid(s * 256) + 1).min(cells as i64 - 1);
            (lo as usize, (hi + 1).max(lo) as usize)
        };
        let (i_lo, i_hi) = span(x8, sx, GX);
        let (j_lo, j_hi) = span(z8, sz, GZ);
        let current = self.current;
        let [a, b] = &mut self.grids;
        let grid = if current == 0 { a } else { b };
        for (j, (row, quanta)) in
            grid.iter_mut().zip(self.quanta.iter_mut()).enumerate().take(j_hi).skip(j_lo)
        {
            let dz = (2 * j as i64 + 1) * sz * 128 - z8;
            for (i, (cell, quantum)) in
                row.iter_mut().zip(quanta.iter_mut()).enumerate().take(i_hi).skip(i_lo)
            {
                let dx = (2 * i as i64 + 1) * sx * 128 - x8;
                let d2 = (dx * dx + dz * dz) as u64;
                if d2 >= r2 {
                    continue;
                }
                let q = (d2 << 16) / r2;
                let w = ((65536 - q) * (65536 - q)) >> 16;
                let add = (strength as i64 * w as i64 + (1 << (15 - UNIT_BITS))) >> (16 - UNIT_BITS);
                if add == 0 {
                    continue;
                }
                let new = *cell as i64 + add;
                let clamped = new.clamp(UNIT_MIN as i64, UNIT_MAX as i64);
                report.cells += 1;
                report.saturated += (clamped != new) as u32;
                *cell = clamped as i32;
                *quantum = to_quanta(*cell);
            }
            if let Some(active) = self.row_active.get_mut(j) {
                *active = quanta.iter().any(|&q| q != 0);
            }
        }
        if report.cells > 0 {
            self.active = true;
            self.quiet_streak = false;
        }
        report
    }
}
