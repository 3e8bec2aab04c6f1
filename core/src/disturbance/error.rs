//! The disturbance layer's errors: one per operation, each naming the value and its range.

use core::fmt;

/// Building a [`Disturbance`](super::Disturbance) failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LayerError {
    /// The mesh is not a power-of-two multiple (1..=64) of the grid along an axis.
    GridRatio {
        /// `"x"` (columns over `GX`) or `"z"` (rows over `GZ`).
        axis: &'static str,
        /// Mesh cells along the axis.
        mesh: u32,
        /// Grid cells along the axis.
        grid: u32,
    },
    /// The still-water depth (the blob's `rest_level`, m above the tank floor) is not a
    /// positive finite number: no wave speed `√(g·depth)`.
    Depth {
        /// The depth found, m.
        depth_m: f64,
    },
    /// A length or the tick's duration is not a positive finite number.
    Scale {
        /// `"length_x"`, `"length_z"` or `"seconds_per_tick"`.
        what: &'static str,
        /// The value found.
        value: f64,
    },
    /// The Courant number `C = c·Δt·√(1/Δx² + 1/Δz²)` of the grid exceeds its bound 1
    /// (the stability limit of the leapfrog scheme): a shorter tick or a coarser grid.
    Courant {
        /// C, from the integer coefficients (`√((kx + kz) / 2^16)`).
        courant: f64,
        /// The bound, 1.
        bound: f64,
        /// c = √(g·depth), m/s.
        wave_speed: f64,
        /// Δt, s.
        seconds_per_tick: f64,
    },
    /// A Courant number so small along an axis that its square rounds to 0 in Q16: the wave
    /// would not move (a longer tick or a finer grid).
    CourantRoundsToZero {
        /// `"x"` or `"z"`.
        axis: &'static str,
        /// `c·Δt/Δ` along that axis.
        courant: f64,
    },
    /// Damping outside `0..=MAX_DAMPING_Q16`.
    Damping {
        /// The damping given, Q0.16 per tick.
        damping_q16: u32,
        /// [`MAX_DAMPING_Q16`](super::MAX_DAMPING_Q16).
        max_q16: u32,
    },
}

impl fmt::Display for LayerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            LayerError::GridRatio { axis, mesh, grid } => write!(
                f,
                "disturbance grid: the mesh's {mesh} cells along {axis} are not 1, 2, 4, … or 64 times the grid's {grid}"
            ),
            LayerError::Depth { depth_m } => write!(
                f,
                "disturbance layer: still-water depth (rest_level) = {depth_m} m, allowed: > 0 m (the wave speed is sqrt(g * depth))"
            ),
            LayerError::Scale { what, value } => {
                write!(f, "disturbance layer: {what} = {value}, allowed: a finite number > 0")
            }
            LayerError::Courant { courant, bound, wave_speed, seconds_per_tick } => write!(
                f,
                "disturbance layer: Courant number c*dt*sqrt(1/dx^2 + 1/dz^2) = {courant:.4} exceeds its bound {bound} \
                 (c = sqrt(g * depth) = {wave_speed:.4} m/s, dt = {seconds_per_tick} s per tick): use a shorter tick or a coarser grid"
            ),
            LayerError::CourantRoundsToZero { axis, courant } => write!(
                f,
                "disturbance layer: Courant number along {axis} = {courant:.3e} squares to 0 in Q16 (allowed: >= 2^-8.5): use a longer tick or a finer grid"
            ),
            LayerError::Damping { damping_q16, max_q16 } => write!(
                f,
                "disturbance layer: damping = {damping_q16} (Q0.16 per tick), allowed: 0..={max_q16}"
            ),
        }
    }
}

impl core::error::Error for LayerError {}

/// A source (an impulse or a moving source) was refused; the layer is unchanged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SourceError {
    /// The source's centre lies outside the mesh (`0..=columns` by `0..=rows` cells, Q16.16
    /// like the point queries).
    OutsideMesh {
        /// x, Q16.16 mesh cells.
        x_q16: i32,
        /// z, Q16.16 mesh cells.
        z_q16: i32,
        /// Mesh columns.
        columns: u32,
        /// Mesh rows.
        rows: u32,
    },
    /// The radius lies outside `min..=max` (Q16.16 mesh cells): at least one grid cell, at most
    /// half the mesh's shorter side.
    Radius {
        /// The radius given, Q16.16 mesh cells.
        radius_q16: i32,
        /// Smallest radius, Q16.16 mesh cells.
        min_q16: i32,
        /// Largest radius, Q16.16 mesh cells.
        max_q16: i32,
    },
    /// The strength lies outside `-MAX_STRENGTH..=MAX_STRENGTH` height quanta.
    Strength {
        /// The strength given, quanta.
        strength: i32,
        /// [`MAX_STRENGTH`](super::MAX_STRENGTH).
        max: i32,
    },
    /// A moving source's velocity exceeds one grid cell per tick along an axis.
    Velocity {
        /// The velocity given along x, Q16.16 mesh cells per tick.
        vx_q16: i32,
        /// Along z.
        vz_q16: i32,
        /// The largest magnitude along either axis, Q16.16 mesh cells per tick.
        max_q16: i32,
    },
    /// A moving-source slot past the layer's [`MOVERS`](super::MOVERS).
    Slot {
        /// The slot given.
        slot: u32,
        /// Slots the layer has.
        slots: u32,
    },
}

impl fmt::Display for SourceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let cells = |q: i32| q as f64 / 65536.0;
        match *self {
            SourceError::OutsideMesh { x_q16, z_q16, columns, rows } => write!(
                f,
                "disturbance source at (x, z) = ({}, {}) cells (Q16.16 {x_q16}, {z_q16}) is outside the mesh, which spans x 0..={columns} and z 0..={rows} cells",
                cells(x_q16),
                cells(z_q16)
            ),
            SourceError::Radius { radius_q16, min_q16, max_q16 } => write!(
                f,
                "disturbance source radius = {} cells (Q16.16 {radius_q16}), allowed: {}..={} cells (Q16.16 {min_q16}..={max_q16})",
                cells(radius_q16),
                cells(min_q16),
                cells(max_q16)
            ),
            SourceError::Strength { strength, max } => {
                write!(f, "disturbance source strength = {strength} height quanta, allowed: -{max}..={max}")
            }
            SourceError::Velocity { vx_q16, vz_q16, max_q16 } => write!(
                f,
                "moving source velocity (vx, vz) = ({}, {}) cells per tick (Q16.16 {vx_q16}, {vz_q16}), allowed: -{}..={} cells per tick along each axis (one grid cell)",
                cells(vx_q16),
                cells(vz_q16),
                cells(max_q16),
                cells(max_q16)
            ),
            SourceError::Slot { slot, slots } => {
                write!(f, "moving source slot = {slot}, allowed: 0..{slots}")
            }
        }
    }
}

impl core::error::Error for SourceError {}
