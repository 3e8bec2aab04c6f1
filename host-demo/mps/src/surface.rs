//! Which particles are free surface: the Dirichlet set of the pressure solve and the
//! candidates of eq. (4).
//!
//! - Classic model: PND alone, `n* < β n0` (Koshizuka & Oka 1996).
//! - Stabilised model (SPEC §2, amendment 4): `n* < β n0` *and* the geometric test
//!   `a_i > θ` ([`super::neighbourhood`]), or `n* <` [`PND_ALONE`]` · n0` whatever the
//!   neighbour vector says (a lone particle or a thin sheet has no meaningful one). An
//!   interior particle whose PND scatters below `β n0` is not surface: its neighbours still
//!   surround it (`a_i` ≈ 0.10 in calm water, 0.25 in the classic model's boiling water,
//!   0.29–0.42 on a flat top row).

use super::scene::{Model, SimulationParams};

/// PND fraction below which a particle is free surface without the geometric test.
pub const PND_ALONE: f64 = 0.85;

/// The free-surface test of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceTest {
    /// Which model's test.
    pub model: Model,
    /// `β n0`.
    pub pnd_below: f64,
    /// `PND_ALONE · n0`.
    pub pnd_alone_below: f64,
    /// θ of the geometric test.
    pub asymmetry_above: f64,
}

impl SurfaceTest {
    /// The test of `params` for the PND reference `n0`.
    #[must_use]
    pub fn new(params: &SimulationParams, n0: f64) -> Self {
        SurfaceTest {
            model: params.model,
            pnd_below: params.free_surface * n0,
            pnd_alone_below: PND_ALONE * n0,
            asymmetry_above: params.surface_vector_threshold,
        }
    }

    /// True when a particle with PND `n` and neighbour vector `a` is free surface.
    #[inline]
    #[must_use]
    pub fn is_free_surface(&self, n: f64, a: f64) -> bool {
        match self.model {
            Model::Classic => n < self.pnd_below,
            Model::Stabilised => (n < self.pnd_below && a > self.asymmetry_above) || n < self.pnd_alone_below,
        }
    }

    /// True when the geometric half of the test passes (always, in the classic model).
    #[inline]
    #[must_use]
    pub fn is_open(&self, n: f64, a: f64) -> bool {
        match self.model {
            Model::Classic => true,
            Model::Stabilised => a > self.asymmetry_above || n < self.pnd_alone_below,
        }
    }
}
