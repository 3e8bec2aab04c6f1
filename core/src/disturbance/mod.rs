//! The disturbance layer: a damped 2D wave equation in integers on a coarse grid, added on
//! top of any scene's baked field ([`Disturbed`]), so that objects leave ripples and wakes.
//!
//! # Grid
//!
//! `Disturbance<N, GX, GZ>` holds two `GX × GZ` grids of `i32` values in units of `2^-12`
//! height quanta ([`UNIT_BITS`]; the current field and the one a tick before) and the current
//! one rounded to `i16` quanta (`10 · GX · GZ` bytes, 10 KiB at 32 × 32) over the scene's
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
//! p     = kx · (2h − h_left − h_right) + kz · (2h − h_below − h_above)     (kx = (c·Δt/Δx)²)
//! h_new = h_prev + trunc((1 − damping) · (2 · (h − h_prev) − p))            (toward zero)
//! ```
//!
//! in integers `acc = 2·keep·(h − h_prev) − Ax·(2h − l − r) − Az·(2h − d − u)` and
//! `h_new = h_prev + trunc(acc / 2^16)`, with `keep = 2^16 − damping` and
//! `Ax = round(kx · keep)`, `Az = round(kz · keep)` (three 32 × 32 → 64-bit multiplies per cell)
//!
//! with `Δx = length_x / GX`, `Δz = length_z / GZ`, and cells past the grid's edge held at 0
//! (the water beyond the layer is at rest: waves reflect, inverted, and the layer drains to
//! exactly 0). It is the classic two-buffer integer ripple (`new = (Σ neighbours) / 2 − prev`
//! is `kx = kz = ½` without damping) with the wave speed of the scene.
//!
//! **Stability by construction.** With `v = h − h_prev` and `K h = p`, the quantity
//! `E = |v|² + hᵀ K h − vᵀ K h` is exactly conserved by the undamped, unrounded scheme, and it
//! changes by `Σ e · (v + v_new)` when the new velocity is off by `e`. Here `v + v_new` is
//! `h_new − h_prev`, which the scheme sets to `2v − p` shrunk toward zero (damping) and
//! truncated toward zero, so every `e` has the opposite sign of `v + v_new`: **E cannot grow
//! between sources**, in integers, for every state (tested over a million random steps;
//! [`Disturbance::energy`] is `keep · E` with `K = (Ax Lx + Az Lz) / keep`, an integer). E is
//! a positive definite norm when `Ax + Az ≤ keep`, the Courant number
//! `C = c·Δt·√(1/Δx² + 1/Δz²) ≤ 1`, checked at construction ([`LayerError::Courant`]). Amplitudes saturate at the `i16` range
//! of quanta (reported, [`StepReport::saturated`]).
//!
//! **Why 12 fractional bits.** Truncation has a dead zone: a state at rest (`v = 0`) whose
//! force `p` is below one unit everywhere never moves again. In whole quanta that freezes
//! mounds of tens of quanta when `k` is small (a broad mound of a 32-cell grid at `k = 0.005`
//! has `p ≈ k · 0.02 · h`); in units of `2^-12` quanta the frozen rest is below 0.2 quantum
//! for such grids (and `±2^27` units still hold the `i16` range of quanta, so that a
//! Laplacian fits 32 bits). A step that leaves every value of both grids below half a quantum (so that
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
pub use disturbed::{
    Disturbed, DisturbedError, MotionError, disturbed_height_at, disturbed_row, footprint_height, velocity_at,
};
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
/// Fractional bits of the grid's values: a unit is `2^-12` height quanta.
pub const UNIT_BITS: u32 = 12;
/// The grid's range, units: `-2^27 ..= 2^27 − 1`, the `i16` range of quanta (one `ssat`
/// on a Cortex-M4).
pub const UNIT_MIN: i32 = -(1 << 27);
/// See [`UNIT_MIN`].
pub const UNIT_MAX: i32 = (1 << 27) - 1;

/// A grid value in quanta: `floor((units + 2^11) / 2^12)`, half up, at most `i16::MAX`.
#[inline(always)]
pub const fn to_quanta(units: i32) -> i16 {
    let q = units.saturating_add(1 << (UNIT_BITS - 1)) >> UNIT_BITS;
    if q > i16::MAX as i32 {
        i16::MAX
    } else if q < i16::MIN as i32 {
        i16::MIN
    } else {
        q as i16
    }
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

/// The leapfrog update of every cell of `now` into `next` (which holds the field a tick
/// before), with 32-bit coefficients so that each product is one 32 × 32 → 64-bit multiply;
/// `ISO` (square cells) uses `ax` for both axes.
#[inline(always)]
fn leapfrog_rows<const GX: usize, const GZ: usize, const ISO: bool>(
    now: &[[i32; GX]; GZ],
    next: &mut [[i32; GX]; GZ],
    a0: i32,
    ax: i32,
    az: i32,
) {
    // One cell: h with its neighbours, and its slot (the field a tick before, overwritten).
    let cell = |h: i32, left: i32, right: i32, d: i32, u: i32, slot: &mut i32| {
        let prev = *slot;
        // Values within ±2^27: each Laplacian, and their sum, within ±2^30 (i32), and
        // acc = (a0 − 2ax − 2az) h − a0 prev + ax (l + r) + az (d + u) within
        // ±3 · a0 · 2^27 <= 3 · 2^44, so acc / 2^16 and h_new fit i32.
        let acc = if ISO {
            (h - prev) as i64 * a0 as i64 + (4 * h - left - right - d - u) as i64 * ax as i64
        } else {
            (h - prev) as i64 * a0 as i64
                + (2 * h - left - right) as i64 * ax as i64
                + (2 * h - d - u) as i64 * az as i64
        };
        // Toward zero: floor, plus one when negative (for a negative multiple of 2^16 that is
        // one closer to zero than truncation, which shrinks it too). A shrink toward zero is
        // what keeps the energy from growing.
        let floor = (acc >> 16) as i32;
        let shrunk = floor + (acc < 0) as i32;
        *slot = (prev + shrunk).clamp(UNIT_MIN, UNIT_MAX);
    };
    let zero = [0i32; GX];
    for (j, (row, out)) in now.iter().zip(next.iter_mut()).enumerate() {
        let below = j.checked_sub(1).and_then(|j| now.get(j)).unwrap_or(&zero);
        let above = now.get(j + 1).unwrap_or(&zero);
        // Every cell but the last has its right neighbour in the row; the last has 0.
        let mut left = 0i32;
        for ((pair, (slot, &d)), &u) in row.windows(2).zip(out.iter_mut().zip(below)).zip(above) {
            let &[h, right] = pair else { continue };
            cell(h, left, right, d, u, slot);
            left = h;
        }
        if let (Some(&h), Some(slot), Some(&d), Some(&u)) =
            (row.last(), out.last_mut(), below.last(), above.last())
        {
            cell(h, if GX > 1 { left } else { 0 }, 0, d, u, slot);
        }
    }
}

/// One tick's step of the layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepReport {
    /// Grid cells at the limits of the range after the step (saturated; a cell that lands on
    /// a limit exactly counts too).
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
    /// `round(kx · keep)` and `round(kz · keep)`, `ax + az <= keep`.
    ax: u32,
    az: u32,
    /// `2^16 − damping`.
    keep: u32,
    /// The current grid in quanta ([`to_quanta`]), which the rows and points blend.
    quanta: [[i16; GX]; GZ],
    /// Whether each row of `quanta` holds a nonzero value (a mesh row between two quiet grid
    /// rows gets nothing).
    row_active: [bool; GZ],
    /// Whether the last step left every new value below half a quantum and no source came
    /// since: when the next one does too, both grids are quiet and are cleared.
    quiet_streak: bool,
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
        // k = c² Δt² / Δ² = g · depth · Δt² / Δ², times keep, rounded half up (basic f64
        // operations only: the same bits on every target).
        let keep = 65536 - damping_q16;
        let c2dt2 = GRAVITY * scales.depth * scales.seconds_per_tick * scales.seconds_per_tick;
        let dx = scales.length_x / GX as f64;
        let dz = scales.length_z / GZ as f64;
        let scaled = |delta: f64| -> f64 { libm::floor(c2dt2 / (delta * delta) * keep as f64 + 0.5) };
        let (kx, kz) = (scaled(dx), scaled(dz));
        let wave_speed = scales.wave_speed();
        // An infinite or NaN sum (an overflowed f64) fails too.
        if !(kx + kz).is_finite() || kx + kz > keep as f64 {
            return Err(LayerError::Courant {
                courant: libm::sqrt((kx + kz) / keep as f64),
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
            // 1 <= k <= keep <= 65536: exact casts.
            ax: kx as u32,
            az: kz as u32,
            keep,
            quanta: [[0; GX]; GZ],
            row_active: [false; GZ],
            quiet_streak: false,
            rows,
            z_shift: ratio.trailing_zeros(),
            movers: [None; MOVERS],
            active: false,
        })
    }

    /// `(Ax, Az, keep)`: the step's integer coefficients, `kx = Ax / keep = (c·Δt/Δx)²`.
    pub const fn coefficients(&self) -> (u32, u32, u32) {
        (self.ax, self.az, self.keep)
    }

    /// The Courant number `√((Ax + Az) / keep)`, at most 1.
    pub fn courant(&self) -> f64 {
        libm::sqrt((self.ax + self.az) as f64 / self.keep as f64)
    }

    /// The speed of long waves along x, grid cells per tick (`√(Ax / keep)`).
    pub fn cells_per_tick_x(&self) -> f64 {
        libm::sqrt(self.ax as f64 / self.keep as f64)
    }

    /// Damping, Q0.16 per tick.
    pub const fn damping_q16(&self) -> u32 {
        65536 - self.keep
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

    /// The grid now, `[j][i]` (row j along z, column i along x), in units of `2^-12` quanta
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
        self.quiet_streak = false;
        self.refresh_quanta();
    }

    /// Recomputes the quanta of the current grid.
    pub(super) fn refresh_quanta(&mut self) {
        let [a, b] = &self.grids;
        let now = if self.current == 0 { a } else { b };
        for ((q, row), active) in self.quanta.iter_mut().zip(now).zip(self.row_active.iter_mut()) {
            for (q, &v) in q.iter_mut().zip(row) {
                *q = to_quanta(v);
            }
            *active = q.iter().any(|&q| q != 0);
        }
    }

    /// Clears both grids and every moving source.
    pub fn clear(&mut self) {
        self.grids = [[[0; GX]; GZ]; 2];
        self.quanta = [[0; GX]; GZ];
        self.row_active = [false; GZ];
        self.movers = [None; MOVERS];
        self.active = false;
    }

    /// One tick: the leapfrog step of the module docs over the whole grid (skipped while the
    /// layer is all zero), then every moving source adds its bump and moves on.
    pub fn step(&mut self) -> StepReport {
        let mut report = StepReport { idle: !self.active, ..StepReport::default() };
        if self.active {
            let (saturated, quiet) = self.leapfrog();
            report.saturated = saturated;
            self.current ^= 1;
            if quiet && self.quiet_streak {
                // Both grids below half a quantum: every output is 0 already.
                self.grids = [[[0; GX]; GZ]; 2];
                self.quanta = [[0; GX]; GZ];
                self.row_active = [false; GZ];
                self.active = false;
            }
            self.quiet_streak = quiet;
        }
        report.movers_left = self.apply_movers();
        report
    }

    /// The leapfrog update, writing the new field over the old one and its quanta; returns
    /// the saturated cells and whether every new value is below half a quantum.
    fn leapfrog(&mut self) -> (u32, bool) {
        let [a, b] = &mut self.grids;
        let (now, next) = if self.current == 0 { (&*a, b) } else { (&*b, a) };
        // Square grid cells (Ax = Az) take one multiply less per cell.
        if self.ax == self.az {
            leapfrog_rows::<GX, GZ, true>(now, next, 2 * self.keep as i32, -(self.ax as i32), 0);
        } else {
            leapfrog_rows::<GX, GZ, false>(
                now,
                next,
                2 * self.keep as i32,
                -(self.ax as i32),
                -(self.az as i32),
            );
        }
        // A second, lighter pass (it keeps the first one's registers free): the quanta, the
        // cells at the range's limits, whether any is half a quantum or more, and which grid
        // rows hold a nonzero quantum.
        let (mut saturated, mut loud) = (0u32, 0u32);
        for ((out, quanta), active) in next.iter().zip(self.quanta.iter_mut()).zip(self.row_active.iter_mut())
        {
            let mut row_loud = 0u32;
            for (&v, q) in out.iter().zip(quanta.iter_mut()) {
                // v + 2^11 cannot overflow: |v| <= 2^27.
                let biased = v + (1 << (UNIT_BITS - 1));
                *q = (biased >> UNIT_BITS).clamp(i16::MIN as i32, i16::MAX as i32) as i16;
                // At a limit: v − (UNIT_MIN + 1) wraps past UNIT_MAX − UNIT_MIN − 2.
                saturated += (v.wrapping_sub(UNIT_MIN + 1) as u32 > (UNIT_MAX - UNIT_MIN - 2) as u32) as u32;
                // A zero quantum: (v + 2^11) as u32 < 2^12, and so is the OR of such values.
                row_loud |= biased as u32;
            }
            *active = row_loud >= 1 << UNIT_BITS;
            loud |= row_loud;
        }
        (saturated, loud < 1 << UNIT_BITS)
    }

    /// The discrete energy `keep · Σ v² + Σ h · (A h) − Σ v · (A h)` of the state now
    /// (`v = h − h_prev`, `(A h) = Ax · (2h − l − r) + Az · (2h − d − u)`, cells past the
    /// edge 0): `keep` times the module docs' E, conserved by the undamped unrounded scheme,
    /// never increased by a step, positive for any nonzero state when the Courant number is at
    /// most 1.
    pub fn energy(&self) -> i128 {
        let (kx, kz, keep) = (self.ax as i128, self.az as i128, self.keep as i128);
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
                e += keep * v * v + h * kh - v * kh;
                left = h;
            }
        }
        e
    }
}

#[cfg(test)]
mod tests;
