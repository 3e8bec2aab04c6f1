//! Frames: one stored simulation instant, as the baker and the float64 reference see it.

/// One stored simulation instant (SPEC §3): surface particles `(x, y)` and splash particles
/// `(x, y, vx, vy)`, in metres and metres per second, in the 2D simulation plane
/// (x along the wave, y up).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SurfaceFrame {
    /// Surface particles `[x, y]` in m.
    pub surface: Vec<[f64; 2]>,
    /// Splash particles `[x, y, vx, vy]` in m and m/s.
    pub splash: Vec<[f64; 4]>,
}
