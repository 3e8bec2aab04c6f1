//! The disturbance layer: a damped 2D wave equation in integers on a coarse grid, added on
//! top of any scene's baked field ([`Disturbed`]), so that objects leave ripples and wakes.
//!
//! # Grid
//!
//! `Disturbance<N, GX, GZ>` holds two `GX × GZ` grids of `i32` values in units of `2^-13`
//! height quanta ([`UNIT_BITS`]; the current field and the one a tick before: `8 · GX · GZ`
//! bytes, 8 KiB at 32 × 32) over the scene's
//! `N`-column, M-row mesh. Each grid cell covers `S_x = N / GX` by `S_z = M / GZ` mesh cells
//! (powers of two, 1..=64, checked); mesh cells get the layer by bilinear interpolation between
//! grid cell centres ([`sample`](self#upsampling)). Nothing else grows with the mesh.
//!
//! # Scheme
//!
//! The wave equation `∂²h/∂t² = c² ∇²h` with `c = √(g · depth)` (shallow water; `depth` is the
//! blob's `rest_level`, the still-water height above the tank floor, and g = 9.81 m/s²), in
//! leapfrog form on the grid, one step per tick (Δt = [`TickClock::seconds_per_tick`]):
//!
//! ```text
//! p     = kx · (2h − h_left − h_right) + kz · (2h − h_below − h_above)     (Q16, kx = (c·Δt/Δx)²)
//! s     = 2 · (h − h_prev) · 2^16 − p                                       (Q16: twice the mean velocity)
//! h_new = h_prev + trunc(s · (2^16 − damping) / 2^32)                       (toward zero)
//! ```
//!
//! with `Δx = length_x / GX`, `Δz = length_z / GZ`, and cells past the grid's edge held at 0
//! (the water beyond the layer is at rest: waves reflect, inverted, and the layer drains to
//! exactly 0). It is the classic two-buffer integer ripple (`new = (Σ neighbours) / 2 − prev`
//! is `kx = kz = ½` without damping) with the wave speed of the scene.
//!
//! **Stability by construction.** With `v = h − h_prev` and `K h = p`, the quantity
//! `E = 2^16 · |v|² + hᵀ K h − vᵀ K h` ([`Disturbance::energy`]) is exactly conserved by the
//! unrounded scheme, and it changes by `Σ e · (v + v_new)` when the new velocity is off by `e`.
//! Rounding `v + v_new` (which is `s`) toward zero, and damping it toward zero, gives every `e`
//! the opposite sign of `v + v_new`: **E cannot grow between sources**, in integers, for every
//! state (tested over a million random steps). E is a positive definite norm when
//! `(kx + kz) ≤ 1` in Q16, which is the Courant number `C = c·Δt·√(1/Δx² + 1/Δz²) ≤ 1`,
//! checked at construction ([`LayerError::Courant`]). Amplitudes saturate at the `i16` range
//! of quanta (reported, [`StepReport::saturated`]).
//!
//! **Why 13 fractional bits.** Truncation has a dead zone: a state at rest (`v = 0`) whose
//! force `p` is below one unit everywhere never moves again. In whole quanta that freezes
//! mounds of tens of quanta when `k` is small (a broad mound of a 32-cell grid at `k = 0.005`
//! has `p ≈ k · 0.02 · h`); in units of `2^-13` quanta the frozen rest is below 0.1 quantum
//! for such grids. A step that leaves every value of both grids below half a quantum (so that
//! every output is 0 already) clears them, which lowers E to 0 and makes the layer idle.
//!
//! **Speed.** Long waves travel at `c` (`√kx` grid cells per tick along x); shorter ones slower
//! (the scheme's dispersion). A ring from a point impulse of radius ≥ 2 grid cells travels at
//! `c` within 5 % (tested).
//!
//! # Sources
//!
//! [`impulse`](Disturbance::impulse) adds the bump `strength · (1 − d²/r²)²` (d, r in mesh
//! cells) to the current field, which starts it moving (the field a tick before keeps its
//! value, as a finger poking the classic ripple does). A moving source
//! ([`set_mover`](Disturbance::set_mover), [`MOVERS`] slots) adds its bump every tick after the
//! step and moves on by its velocity: a wake. Both check their centre, radius and strength
//! ([`SourceError`]) and saturate at the `i16` range, counting the cells that did
//! ([`SourceReport`]).
//!
//! # Determinism
//!
//! After construction (whose only floating-point step, `kx` and `kz`, uses `+ − × ÷` of
//! IEEE f64, exact on every target), everything is integer. The state after tick t is a
//! function of the state after tick t − 1 and of tick t's inputs, in their order:
//! `docs/netcode.md` gives the contract.
//!
//! # Upsampling
//!
//! The layer at a point `(x, z)` (Q16.16 mesh cells, as [`crate::query`]) is the bilinear
//! blend of the four grid centres around it (`QueryPoint::blend`'s rounding), the grid centre
//! `(i, j)` sitting at mesh cells `((i + ½) · S_x, (j + ½) · S_z)`, constant past the outermost
//! centres. At a mesh cell centre every weight is an odd multiple of `1 / (2S)`, so a row
//! ([`add_to_row`](Disturbance::add_to_row)) is summed incrementally in `i32` with exactly
//! the point formula's result.

mod clock;
mod disturbed;
mod error;
mod sample;
mod source;

pub use clock::{TickClock, TickError};
pub use disturbed::{Disturbed, DisturbedError, MotionError};
pub use error::{LayerError, SourceError};
pub use source::{Mover, SourceReport};

use crate::blob::HeaderFields;
use crate::height_field::Settings;

/// Gravity, m/s² (the simulation's, SPEC §2).
pub const GRAVITY: f64 = 9.81;
/// Largest damping, Q0.16 per tick (1/16: half the amplitude in about 5 ticks).
pub const MAX_DAMPING_Q16: u32 = 1 << 12;
/// The default damping, Q0.16 per tick (1/256: velocities lose about 1/128 per tick).
pub const DEFAULT_DAMPING_Q16: u32 = 1 << 8;
/// Largest source strength, height quanta (the bump's peak).
pub const MAX_STRENGTH: i32 = 1 << 14;
/// Moving-source slots of a layer.
pub const MOVERS: usize = 4;
/// Largest grid-to-mesh ratio along an axis.
pub const MAX_RATIO: u32 = 64;
/// Fractional bits of the grid's values: a unit is `2^-13` height quanta.
pub const UNIT_BITS: u32 = 13;
/// The grid's range, units: the `i16` range of quanta.
pub const UNIT_MIN: i32 = (i16::MIN as i32) << UNIT_BITS;
/// See [`UNIT_MIN`].
pub const UNIT_MAX: i32 = (i16::MAX as i32) << UNIT_BITS;

/// Whether a grid value rounds to 0 quanta (below half a quantum, half up).
#[inline(always)]
const fn quiet(units: i32) -> bool {
    units >= -(1 << (UNIT_BITS - 1)) && units < (1 << (UNIT_BITS - 1))
}

/// A grid value in quanta: `floor((units + 2^12) / 2^13)`, half up (within `i16` for values
/// in `UNIT_MIN..=UNIT_MAX`).
#[inline(always)]
pub const fn to_quanta(units: i32) -> i16 {
    let q = units.saturating_add(1 << (UNIT_BITS - 1)) >> UNIT_BITS;
    if q > i16::MAX as i32 { i16::MAX } else { q as i16 }
}

/// What the layer needs to know about the scene: its lengths, depth, mesh rows and the
/// duration of a tick. [`LayerScales::of`] reads them from a blob.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerScales {
    /// Domain length along x, m (the blob's `length_x`).
    pub length_x: f64,
    /// Domain length along z, m (the blob's `length_z`).
    pub length_z: f64,
    /// Still-water depth, m (the blob's `rest_level`, above the tank floor at y = 0).
    pub depth: f64,
    /// Mesh rows M of the scene the layer is added to.
    pub rows: u32,
    /// Seconds per tick: the layer's time step ([`TickClock::seconds_per_tick`]).
    pub seconds_per_tick: f64,
}

impl LayerScales {
    /// The scales of a blob played on `rows` mesh rows at `settings` with `clock`.
    pub fn of(fields: &HeaderFields, rows: usize, settings: &Settings, clock: TickClock) -> LayerScales {
        LayerScales {
            length_x: fields.length_x,
            length_z: fields.length_z,
            depth: fields.rest_level,
            rows: rows.min(u32::MAX as usize) as u32,
            seconds_per_tick: clock.seconds_per_tick(settings, fields),
        }
    }

    /// The wave speed `√(g · depth)`, m/s.
    pub fn wave_speed(&self) -> f64 {
        libm::sqrt(GRAVITY * self.depth)
    }
}

/// One tick's step of the layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepReport {
    /// Grid cells whose new height saturated at the `i16` range.
    pub saturated: u32,
    /// Moving sources that left the mesh this tick (their slots are now empty).
    pub movers_left: u32,
    /// Whether the grid was all zero, so that the step was skipped.
    pub idle: bool,
}

/// The damped integer wave equation on a `GX × GZ` grid over an `N`-column mesh (see the
/// module docs).
#[derive(Debug, Clone)]
pub struct Disturbance<const N: usize, const GX: usize, const GZ: usize> {
    /// Two grids: `grids[current]` is the field now, the other the field a tick before, in
    /// units of `2^-UNIT_BITS` height quanta.
    grids: [[[i32; GX]; GZ]; 2],
    current: usize,
    /// `(c·Δt/Δx)²` and `(c·Δt/Δz)²`, Q16, `kx + kz <= 2^16`.
    kx_q16: u32,
    kz_q16: u32,
    /// `2^16 − damping`.
    keep_q16: u32,
    /// Mesh rows M, and `log2(M / GZ)`.
    rows: u32,
    z_shift: u32,
    movers: [Option<Mover>; MOVERS],
    /// False only when both grids are all zero (the step, the rows and the points skip).
    active: bool,
}

impl<const N: usize, const GX: usize, const GZ: usize> Disturbance<N, GX, GZ> {
    const SIZES_OK: () = assert!(
        GX >= 1
            && GZ >= 1
            && GX <= 4096
            && GZ <= 4096
            && N.is_multiple_of(GX)
            && (N / GX).is_power_of_two()
            && N / GX <= MAX_RATIO as usize,
        "Disturbance sizes: GX, GZ in 1..=4096 and N / GX a power of two in 1..=64"
    );
    /// `log2(N / GX)`.
    const X_SHIFT: u32 = (N / GX).trailing_zeros();

    /// A quiet layer for a scene of `scales` with `damping_q16` (Q0.16 per tick, `0..=`
    /// [`MAX_DAMPING_Q16`]; [`DEFAULT_DAMPING_Q16`] is a start): checks the grid against the
    /// mesh, the scales, and the Courant number against its bound.
    pub fn new(scales: LayerScales, damping_q16: u32) -> Result<Self, LayerError> {
        let () = Self::SIZES_OK;
        let rows = scales.rows;
        let ratio = rows / GZ as u32;
        if rows == 0 || !rows.is_multiple_of(GZ as u32) || !ratio.is_power_of_two() || ratio > MAX_RATIO {
            return Err(LayerError::GridRatio { axis: "z", mesh: rows, grid: GZ as u32 });
        }
        for (what, value) in [
            ("length_x", scales.length_x),
            ("length_z", scales.length_z),
            ("seconds_per_tick", scales.seconds_per_tick),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(LayerError::Scale { what, value });
            }
        }
        if !(scales.depth.is_finite() && scales.depth > 0.0) {
            return Err(LayerError::Depth { depth_m: scales.depth });
        }
        if damping_q16 > MAX_DAMPING_Q16 {
            return Err(LayerError::Damping { damping_q16, max_q16: MAX_DAMPING_Q16 });
        }
        // k = c² Δt² / Δ² = g · depth · Δt² / Δ², rounded half up to Q16 (basic f64 operations
        // only: the same bits on every target).
        let c2dt2 = GRAVITY * scales.depth * scales.seconds_per_tick * scales.seconds_per_tick;
        let dx = scales.length_x / GX as f64;
        let dz = scales.length_z / GZ as f64;
        let q16 = |delta: f64| -> f64 { libm::floor(c2dt2 / (delta * delta) * 65536.0 + 0.5) };
        let (kx, kz) = (q16(dx), q16(dz));
        let wave_speed = scales.wave_speed();
        // An infinite or NaN sum (an overflowed f64) fails too.
        if !(kx + kz).is_finite() || kx + kz > 65536.0 {
            return Err(LayerError::Courant {
                courant: libm::sqrt((kx + kz) / 65536.0),
                bound: 1.0,
                wave_speed,
                seconds_per_tick: scales.seconds_per_tick,
            });
        }
        for (axis, k, delta) in [("x", kx, dx), ("z", kz, dz)] {
            if k < 1.0 {
                return Err(LayerError::CourantRoundsToZero {
                    axis,
                    courant: wave_speed * scales.seconds_per_tick / delta,
                });
            }
        }
        Ok(Disturbance {
            grids: [[[0; GX]; GZ]; 2],
            current: 0,
            // 1 <= k <= 65536: exact casts.
            kx_q16: kx as u32,
            kz_q16: kz as u32,
            keep_q16: 65536 - damping_q16,
            rows,
            z_shift: ratio.trailing_zeros(),
            movers: [None; MOVERS],
            active: false,
        })
    }

    /// `(kx, kz)`: `(c·Δt/Δx)²` and `(c·Δt/Δz)²` in Q16, as the step uses them.
    pub const fn coefficients_q16(&self) -> (u32, u32) {
        (self.kx_q16, self.kz_q16)
    }

    /// The Courant number `√((kx + kz) / 2^16)`, at most 1.
    pub fn courant(&self) -> f64 {
        libm::sqrt((self.kx_q16 + self.kz_q16) as f64 / 65536.0)
    }

    /// The speed of long waves along x, grid cells per tick (`√kx`).
    pub fn cells_per_tick_x(&self) -> f64 {
        libm::sqrt(self.kx_q16 as f64 / 65536.0)
    }

    /// Damping, Q0.16 per tick.
    pub const fn damping_q16(&self) -> u32 {
        65536 - self.keep_q16
    }

    /// Mesh rows M.
    pub const fn rows(&self) -> u32 {
        self.rows
    }

    /// Mesh cells per grid cell along x and z.
    pub const fn ratio(&self) -> (u32, u32) {
        (1 << Self::X_SHIFT, 1 << self.z_shift)
    }

    /// Whether the layer holds anything (false: both grids are all zero, and it costs nothing).
    pub const fn is_active(&self) -> bool {
        self.active
    }

    /// The grid now, `[j][i]` (row j along z, column i along x), in units of `2^-13` quanta
    /// ([`UNIT_BITS`]; [`to_quanta`] rounds one).
    pub fn grid(&self) -> &[[i32; GX]; GZ] {
        self.grid_of(self.current)
    }

    /// The grid a tick before.
    pub fn previous_grid(&self) -> &[[i32; GX]; GZ] {
        self.grid_of(self.current ^ 1)
    }

    fn grid_of(&self, which: usize) -> &[[i32; GX]; GZ] {
        let [a, b] = &self.grids;
        if which & 1 == 0 { a } else { b }
    }

    /// Sets both grids to `now` and `before` (units, clamped to `UNIT_MIN..=UNIT_MAX`;
    /// restoring a saved state; the movers stay).
    pub fn set_state(&mut self, now: &[[i32; GX]; GZ], before: &[[i32; GX]; GZ]) {
        self.grids = [*now, *before];
        self.grids.iter_mut().flatten().flatten().for_each(|v| *v = (*v).clamp(UNIT_MIN, UNIT_MAX));
        self.current = 0;
        self.active = self.grids.iter().flatten().flatten().any(|&v| v != 0);
    }

    /// Clears both grids and every moving source.
    pub fn clear(&mut self) {
        self.grids = [[[0; GX]; GZ]; 2];
        self.movers = [None; MOVERS];
        self.active = false;
    }

    /// One tick: the leapfrog step of the module docs over the whole grid (skipped while the
    /// layer is all zero), then every moving source adds its bump and moves on.
    pub fn step(&mut self) -> StepReport {
        let mut report = StepReport { idle: !self.active, ..StepReport::default() };
        if self.active {
            let (saturated, big) = self.leapfrog();
            report.saturated = saturated;
            self.current ^= 1;
            if !big {
                self.grids = [[[0; GX]; GZ]; 2];
            }
            self.active = big;
        }
        report.movers_left = self.apply_movers();
        report
    }

    /// The leapfrog update, writing the new field over the old one; returns the saturated
    /// cells and whether any cell of either grid is half a quantum or more (else the caller
    /// clears both: their quanta are all 0 already).
    fn leapfrog(&mut self) -> (u32, bool) {
        let (kx, kz, keep) = (self.kx_q16 as i64, self.kz_q16 as i64, self.keep_q16 as i64);
        let [a, b] = &mut self.grids;
        let (now, next) = if self.current == 0 { (&*a, b) } else { (&*b, a) };
        let zero = [0i32; GX];
        let (mut saturated, mut big) = (0u32, false);
        for (j, (row, out)) in now.iter().zip(next.iter_mut()).enumerate() {
            let below = j.checked_sub(1).and_then(|j| now.get(j)).unwrap_or(&zero);
            let above = now.get(j + 1).unwrap_or(&zero);
            let rights = row.iter().skip(1).chain(core::iter::once(&0));
            let mut left = 0i32;
            for ((((&h, &right), &d), &u), slot) in
                row.iter().zip(rights).zip(below).zip(above).zip(out.iter_mut())
            {
                let prev = *slot;
                // Values within ±2^28: each Laplacian within ±2^30 (i32), p within ±2^46, and
                // s = (2^17 − 2kx − 2kz) h − 2^17 prev + kx (l + r) + kz (d + u) within
                // ±3 · 2^45, so s · keep stays below 2^63.
                let p = kx * (2 * h - left - right) as i64 + kz * (2 * h - d - u) as i64;
                let s = (((h - prev) as i64) << 17) - p;
                // Truncating division: toward zero, which is what keeps the energy from growing.
                let new = prev as i64 + (s * keep) / (1i64 << 32);
                let clamped = new.clamp(UNIT_MIN as i64, UNIT_MAX as i64);
                saturated += (clamped != new) as u32;
                let clamped = clamped as i32;
                *slot = clamped;
                big |= !quiet(clamped) | !quiet(h);
                left = h;
            }
        }
        (saturated, big)
    }

    /// The discrete energy `E = 2^16 · Σ v² + Σ h · (K h) − Σ v · (K h)` of the state now
    /// (`v = h − h_prev`, `(K h)` the `p` of the step, cells past the edge 0): conserved by
    /// the unrounded scheme, never increased by a step, positive for any nonzero state when
    /// the Courant number is at most 1.
    pub fn energy(&self) -> i128 {
        let (kx, kz) = (self.kx_q16 as i128, self.kz_q16 as i128);
        let (now, before) = (self.grid(), self.previous_grid());
        let zero = [0i32; GX];
        let mut e = 0i128;
        for (j, (row, prev)) in now.iter().zip(before).enumerate() {
            let below = j.checked_sub(1).and_then(|j| now.get(j)).unwrap_or(&zero);
            let above = now.get(j + 1).unwrap_or(&zero);
            let rights = row.iter().skip(1).chain(core::iter::once(&0));
            let mut left = 0i128;
            for ((((&h, &right), &d), &u), &hp) in row.iter().zip(rights).zip(below).zip(above).zip(prev) {
                let h = h as i128;
                let kh = kx * (2 * h - left - right as i128) + kz * (2 * h - d as i128 - u as i128);
                let v = h - hp as i128;
                e += ((v * v) << 16) + h * kh - v * kh;
                left = h;
            }
        }
        e
    }
}

#[cfg(test)]
mod tests;
