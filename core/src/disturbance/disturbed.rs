//! [`Disturbed`]: any scene with the disturbance layer on top, on an integer tick clock, and
//! the motion queries (`velocity_at`, `footprint_height`).

use core::fmt;

use fixed::types::U16F16;

use crate::error::SettingsError;
use crate::fixed_point::div_round_half_up;
use crate::height_field::{HeightField, RowOutOfRange, RowReport, Settings};
use crate::query::{QueryError, QueryPoint, SlopeScale, normals_from_rows};

use super::{Disturbance, StepReport, TickClock, TickError};

/// Building a [`Disturbed`] failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DisturbedError {
    /// The layer was built for another number of mesh rows than the scene has.
    Rows {
        /// The scene's rows.
        scene: u32,
        /// The layer's rows.
        layer: u32,
    },
    /// Tick 0's τ is out of range (cannot happen: τ(0) = 0; kept for the clock's contract).
    Tick(TickError),
}

impl fmt::Display for DisturbedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            DisturbedError::Rows { scene, layer } => {
                write!(f, "the disturbance layer was built for {layer} mesh rows but the scene has {scene}")
            }
            DisturbedError::Tick(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for DisturbedError {}

/// A motion query failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionError {
    /// The point is outside the mesh.
    Query(QueryError),
    /// `velocity_at` at tick 0: there is no tick before it to difference against.
    FirstTick,
    /// The tick's τ is past the clock's range.
    Tick(TickError),
    /// A footprint half-size outside `0..=` the mesh's extent along its axis.
    Footprint {
        /// `"rx"` or `"rz"`.
        what: &'static str,
        /// The half-size given, Q16.16 mesh cells.
        value_q16: i32,
        /// The largest, Q16.16 mesh cells (the mesh's columns or rows).
        max_q16: i32,
    },
}

impl From<QueryError> for MotionError {
    fn from(e: QueryError) -> Self {
        MotionError::Query(e)
    }
}

impl fmt::Display for MotionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            MotionError::Query(e) => e.fmt(f),
            MotionError::Tick(e) => e.fmt(f),
            MotionError::FirstTick => {
                write!(
                    f,
                    "velocity_at at tick 0: the velocity is the difference to the tick before (allowed: tick >= 1)"
                )
            }
            MotionError::Footprint { what, value_q16, max_q16 } => write!(
                f,
                "footprint half-size {what} = {} cells (Q16.16 {value_q16}), allowed: 0..={} cells",
                value_q16 as f64 / 65536.0,
                max_q16 as f64 / 65536.0
            ),
        }
    }
}

impl core::error::Error for MotionError {}

/// A scene `F` with a [`Disturbance`] added to its `row`, `height_at` and `normals_row`
/// (saturating in `i16` quanta), driven by an integer tick clock.
///
/// [`step`](Self::step) advances one tick: the layer steps and the scene's clock moves to
/// `τ(tick)`. The [`HeightField`] methods read the scene at its clock plus the layer now;
/// `set_clock` moves the baked field alone (any τ, any future tick: [`TickClock::tau`]).
/// While the layer is idle (all zero) every method is the scene's own plus one test, and a
/// scene that is not wrapped pays nothing at all.
///
/// `height_at` is the scene's `height_at` plus the layer's [`value_at`](Disturbance::value_at)
/// (each bilinear, then summed): at a cell centre it is that cell of [`row`](HeightField::row).
#[derive(Debug, Clone)]
pub struct Disturbed<F, const N: usize, const GX: usize, const GZ: usize> {
    field: F,
    layer: Disturbance<N, GX, GZ>,
    clock: TickClock,
    tick: u64,
}

impl<F: HeightField<N>, const N: usize, const GX: usize, const GZ: usize> Disturbed<F, N, GX, GZ> {
    /// `field` with `layer` on top at tick 0 (the field's clock is set to τ(0) = 0).
    pub fn new(
        mut field: F,
        layer: Disturbance<N, GX, GZ>,
        clock: TickClock,
    ) -> Result<Self, DisturbedError> {
        let scene = field.rows().min(u32::MAX as usize) as u32;
        if scene != layer.rows() {
            return Err(DisturbedError::Rows { scene, layer: layer.rows() });
        }
        field.set_clock(clock.tau(0).map_err(DisturbedError::Tick)?);
        Ok(Disturbed { field, layer, clock, tick: 0 })
    }

    /// The tick now.
    pub const fn tick(&self) -> u64 {
        self.tick
    }

    /// The clock.
    pub const fn clock(&self) -> TickClock {
        self.clock
    }

    /// The scene.
    pub fn field(&self) -> &F {
        &self.field
    }

    /// The scene, to change its settings or sample the baked field at another τ.
    pub fn field_mut(&mut self) -> &mut F {
        &mut self.field
    }

    /// The layer.
    pub fn layer(&self) -> &Disturbance<N, GX, GZ> {
        &self.layer
    }

    /// The layer, for its sources (impulses, movers).
    pub fn layer_mut(&mut self) -> &mut Disturbance<N, GX, GZ> {
        &mut self.layer
    }

    /// The scene and the layer, apart.
    pub fn into_parts(self) -> (F, Disturbance<N, GX, GZ>) {
        (self.field, self.layer)
    }

    /// One tick: the layer steps ([`Disturbance::step`]) and the scene's clock moves to
    /// τ(tick + 1). Past the clock's last tick, nothing changes and the error says so.
    pub fn step(&mut self) -> Result<StepReport, TickError> {
        let next = self.tick.saturating_add(1);
        let tau = self.clock.tau(next)?;
        let report = self.layer.step();
        self.tick = next;
        self.field.set_clock(tau);
        Ok(report)
    }

    /// The vertical velocity at `(x_q16, z_q16)`, height quanta per tick: the height there
    /// now minus the height there a tick before, both exactly as [`height_at`](HeightField::height_at)
    /// gives them (the baked field at τ(tick) and τ(tick − 1), the layer now and a tick
    /// before), so it equals that finite difference bit for bit.
    ///
    /// Leaves the scene's clock at τ(tick). Cost: two `set_clock` and two `height_at` of the
    /// scene, and two blends of the layer. Errors: a point outside the mesh; tick 0.
    pub fn velocity_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i32, MotionError> {
        velocity_at(&mut self.field, &self.layer, self.clock, self.tick, x_q16, z_q16)
    }

    /// The mean height over the rectangle `[x − rx, x + rx] × [z − rz, z + rz]` (Q16.16 mesh
    /// cells): the mean of the mesh cells whose centres lie inside it (clipped to the mesh),
    /// as [`row`](HeightField::row) gives them, rounded half up; where no centre lies inside,
    /// [`height_at`](HeightField::height_at) at `(x, z)`. For a hull's buoyancy.
    ///
    /// Allocation-free (one `[i16; N]` row on the stack); costs one `row` per mesh row the
    /// rectangle covers. Errors: a centre outside the mesh, `rx` or `rz` negative or past the
    /// mesh's extent.
    pub fn footprint_height(
        &mut self,
        x_q16: i32,
        z_q16: i32,
        rx_q16: i32,
        rz_q16: i32,
    ) -> Result<i16, MotionError> {
        footprint_height(&mut self.field, &self.layer, x_q16, z_q16, rx_q16, rz_q16)
    }
}

/// [`HeightField::row`] of `field` with `layer` on top: what [`Disturbed`] gives, for a scene
/// and a layer held apart (the C API's handles).
pub fn disturbed_row<F: HeightField<N>, const N: usize, const GX: usize, const GZ: usize>(
    field: &mut F,
    layer: &Disturbance<N, GX, GZ>,
    m: usize,
    heights: &mut [i16; N],
) -> Result<RowReport, RowOutOfRange> {
    let report = field.row(m, heights)?;
    layer.add_to_row(m, heights);
    Ok(report)
}

/// [`HeightField::height_at`] of `field` with `layer` on top (see [`disturbed_row`]).
pub fn disturbed_height_at<F: HeightField<N>, const N: usize, const GX: usize, const GZ: usize>(
    field: &mut F,
    layer: &Disturbance<N, GX, GZ>,
    x_q16: i32,
    z_q16: i32,
) -> Result<i16, QueryError> {
    let base = field.height_at(x_q16, z_q16)?;
    if !layer.is_active() {
        return Ok(base);
    }
    Ok(saturate(base as i32 + layer.value_at(x_q16, z_q16)? as i32))
}

/// [`Disturbed::velocity_at`] for a scene and a layer held apart, at `tick` of `clock` (the
/// field's clock is left at τ(tick)).
pub fn velocity_at<F: HeightField<N>, const N: usize, const GX: usize, const GZ: usize>(
    field: &mut F,
    layer: &Disturbance<N, GX, GZ>,
    clock: TickClock,
    tick: u64,
    x_q16: i32,
    z_q16: i32,
) -> Result<i32, MotionError> {
    QueryPoint::locate(x_q16, z_q16, N as u32, layer.rows())?;
    let Some(before) = tick.checked_sub(1) else { return Err(MotionError::FirstTick) };
    let (tau_before, tau_now) = match (clock.tau(before), clock.tau(tick)) {
        (Ok(a), Ok(b)) => (a, b),
        (_, Err(e)) | (Err(e), _) => return Err(MotionError::Tick(e)),
    };
    field.set_clock(tau_before);
    let base_before = field.height_at(x_q16, z_q16)?;
    let then = saturate(base_before as i32 + layer.previous_value_at(x_q16, z_q16)? as i32);
    field.set_clock(tau_now);
    let now = disturbed_height_at(field, layer, x_q16, z_q16)?;
    Ok(now as i32 - then as i32)
}

/// [`Disturbed::footprint_height`] for a scene and a layer held apart.
pub fn footprint_height<F: HeightField<N>, const N: usize, const GX: usize, const GZ: usize>(
    field: &mut F,
    layer: &Disturbance<N, GX, GZ>,
    x_q16: i32,
    z_q16: i32,
    rx_q16: i32,
    rz_q16: i32,
) -> Result<i16, MotionError> {
    let rows = layer.rows();
    QueryPoint::locate(x_q16, z_q16, N as u32, rows)?;
    let extent = |cells: u32| ((cells as i64) << 16).min(i32::MAX as i64) as i32;
    for (what, value_q16, max_q16) in [("rx", rx_q16, extent(N as u32)), ("rz", rz_q16, extent(rows))] {
        if !(0..=max_q16).contains(&value_q16) {
            return Err(MotionError::Footprint { what, value_q16, max_q16 });
        }
    }
    // Cells n with centre (n + ½) · 2^16 in [v − r, v + r], clipped to 0..cells.
    let span = |v: i32, r: i32, cells: u32| -> (i64, i64) {
        let lo = (v as i64 - r as i64 - (1 << 15) + 0xffff).div_euclid(1 << 16).max(0);
        let hi = (v as i64 + r as i64 - (1 << 15)).div_euclid(1 << 16).min(cells as i64 - 1);
        (lo, hi)
    };
    let (n0, n1) = span(x_q16, rx_q16, N as u32);
    let (m0, m1) = span(z_q16, rz_q16, rows);
    if n0 > n1 || m0 > m1 {
        return Ok(disturbed_height_at(field, layer, x_q16, z_q16)?);
    }
    let (mut sum, mut count) = (0i64, 0u32);
    let mut heights = [0i16; N];
    for m in m0..=m1 {
        // 0 <= m < rows: `row` accepts it.
        if disturbed_row(field, layer, m as usize, &mut heights).is_err() {
            continue;
        }
        for h in heights.iter().take(n1 as usize + 1).skip(n0 as usize) {
            sum += *h as i64;
            count += 1;
        }
    }
    // A mean of i16 values: within i16.
    Ok(saturate(div_round_half_up(sum, count) as i32))
}

/// `v` saturated to `i16`.
fn saturate(v: i32) -> i16 {
    v.clamp(i16::MIN as i32, i16::MAX as i32) as i16
}

impl<F: HeightField<N>, const N: usize, const GX: usize, const GZ: usize> HeightField<N>
    for Disturbed<F, N, GX, GZ>
{
    fn rows(&self) -> usize {
        self.field.rows()
    }
    /// Moves the baked field's clock alone; the layer stays as it is ([`Disturbed::step`]
    /// advances both).
    fn set_clock(&mut self, tau: U16F16) {
        self.field.set_clock(tau);
    }
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        self.field.set_settings(settings)
    }
    fn settings(&self) -> Settings {
        self.field.settings()
    }
    fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange> {
        disturbed_row(&mut self.field, &self.layer, m, heights)
    }
    fn last_row_empty(&self, n: usize) -> bool {
        self.field.last_row_empty(n)
    }
    fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        disturbed_height_at(&mut self.field, &self.layer, x_q16, z_q16)
    }
    /// The scene's own normals while the layer is idle; else those of the disturbed rows
    /// (the trait's default method, over [`row`](HeightField::row) above).
    fn normals_row(
        &mut self,
        m: usize,
        scale: SlopeScale,
        normals: &mut [[i16; 3]; N],
    ) -> Result<RowReport, RowOutOfRange> {
        if !self.layer.is_active() {
            return self.field.normals_row(m, scale, normals);
        }
        let rows = self.rows();
        if m >= rows {
            return Err(RowOutOfRange { row: m as u32, rows: rows as u32 });
        }
        let (mut below, mut centre, mut above) = ([0i16; N], [0i16; N], [0i16; N]);
        let has_below = m > 0 && self.row(m - 1, &mut below).is_ok();
        let has_above = m + 1 < rows && self.row(m + 1, &mut above).is_ok();
        let report = self.row(m, &mut centre)?;
        let below = if has_below { &below } else { &centre };
        let above = if has_above { &above } else { &centre };
        normals_from_rows([below, &centre, above], m, rows, scale, normals);
        Ok(report)
    }
}
