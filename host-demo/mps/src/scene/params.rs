//! `[simulation]`: the numerics and physics of a run, with their defaults.

use serde::Deserialize;

/// Numerics and physics of a run (`[simulation]`). Every field: default, unit, range.
///
/// Every default is in one place, [`SimulationParams::default`]. `spacing`, `dt` and `steps`
/// have none: a scene file must give them ([`REQUIRED_KEYS`], checked by
/// [`Scene::from_toml_str`](super::Scene::from_toml_str)), and the zeros `default()` holds
/// for them are refused by [`Scene::validate`](super::Scene::validate).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationParams {
    /// Initial particle spacing `l0`. Required. m, (0, 1].
    pub spacing: f64,
    /// Time step Δt. Required. s, (0, 0.01]; also bounded by the Courant and diffusion guards.
    pub dt: f64,
    /// Number of time steps. Required. 1 ..= 10 000 000.
    pub steps: usize,
    /// A frame is stored every `stride` steps (and at step 0). Default 1. 1 ..= `steps`.
    pub stride: usize,
    /// Gravitational acceleration, pointing to −y. Default 9.81. m/s², [0, 100].
    pub gravity: f64,
    /// Water density ρ. Default 1000. kg/m³, (0, 100 000].
    pub density: f64,
    /// Kinematic viscosity ν (SPEC §2: the paper's 0.0011 read as μ = 1.1e-3 Pa·s).
    /// Default 1.1e-6. m²/s, [0, 1].
    pub kinematic_viscosity: f64,
    /// Radius of the PND and the gradient, in units of `l0`. Default 2.1. [1.5, 4].
    pub re_pnd: f64,
    /// Radius of the Laplacian, in units of `l0`. Default 3.1. [`re_pnd`, 5].
    pub re_laplacian: f64,
    /// Free-surface threshold β: Dirichlet `p = 0` where `n* < β n0`. Default 0.97. (0, 1).
    pub free_surface: f64,
    /// δ1 of eq. (4): splash where `n < δ1 n0`. Default 0.49. (0, δ2).
    pub splash_below: f64,
    /// δ2 of eq. (4): surface where `δ1 n0 ≤ n ≤ δ2 n0`, deep above. Default 0.96. (δ1, 1].
    pub surface_up_to: f64,
    /// Collision model distance, in units of `l0`; 0 disables it. Default 0.5. [0, 1).
    pub collision_distance: f64,
    /// Coefficient of restitution of the collision model. Default 0.2. [0, 1].
    pub collision_restitution: f64,
    /// Courant guard: `u_max Δt / l0` must stay at or below this. Default 0.2. (0, 10].
    /// Values above 0.2 exist only to show how the method fails (the stability chart).
    pub courant_limit: f64,
    /// The MPS variant ([`Model`]): `"stabilised"` (default: Khayyer & Gotoh's source and
    /// corrected gradient, particle shifting, the geometric free-surface test) or
    /// `"classic"` (Koshizuka & Oka 1996, for comparison).
    pub model: Model,
    /// Weight γ of the PND-deviation source `−γ (ρ/Δt²)(n* − n0)/n0`. Classic: the whole
    /// source, relaxed (Koshizuka & Oka: 1). Stabilised: a small term beside Khayyer &
    /// Gotoh's rate source, which alone restores no drifted PND. Default 1 (classic) or
    /// [`STABILISED_PND_WEIGHT`] (stabilised). (0, 1]. Read it through
    /// [`SimulationParams::pnd_source_weight`].
    pub pnd_source_relaxation: Option<f64>,
    /// Mixed source of Tanaka & Masunaga (2010), classic model only: add the velocity
    /// divergence `(ρ/Δt) ∇·u*` to the relaxed PND source (use with γ ≈ 0.01). Default false:
    /// in the dam break and the small piston and channel scenes it blew up where the PND
    /// source alone did not.
    pub mixed_source: bool,
    /// Particle-scale damping β of the stabilised model: each step every water velocity
    /// becomes `u − β S(S(u))` (a discrete hyperviscosity, `mps::damping`). Default
    /// [`STABILISED_DAMPING`]. [0, 0.25]; 0 disables it (the corrected gradient then grows
    /// a particle-scale instability within a second or two).
    pub particle_damping: f64,
    /// Particle shifting coefficient α of the stabilised model: each step water particles
    /// move by `δr = −α' l0² ∇C` (tangentially only near the free surface), with α scaled by
    /// the step's Courant number, `α' = α min(1, C / 0.1)`. Default
    /// [`STABILISED_SHIFTING`]. [0, 0.2]; 0 disables shifting.
    pub shifting_coefficient: f64,
    /// Threshold θ of the geometric free-surface test of the stabilised model: a particle
    /// can be free surface only where `|Σ w r̂| / Σ w > θ` (0 inside a lattice, 0.29–0.42 on
    /// its top row). Default 0.2. (0, 1).
    pub surface_vector_threshold: f64,
    /// Most sub-steps a step may be split into when the water is fast (1: never; then a
    /// Courant number past the limit is an error). Default 1. 1 ..= 64.
    pub max_substeps: usize,
    /// Relative residual the pressure solve must reach. Default 1e-4 (the small dam break
    /// and hydrostatic cases measure the same at 1e-4, 1e-5 and 1e-6). [1e-14, 0.1].
    pub ppe_tolerance: f64,
    /// Iteration cap of the pressure solve. Default 2000. 1 ..= 100 000.
    pub ppe_max_iterations: usize,
    /// Layers of wall particles (in the pressure solve). Default 2. ⌊re_pnd⌋ ..= 6.
    pub wall_layers: usize,
    /// Layers of dummy particles behind the wall particles. Default 2. 0 ..= 6, with
    /// `wall_layers + dummy_layers ≥ max(⌈re_laplacian⌉, wall_layers + ⌊re_pnd⌋)`.
    pub dummy_layers: usize,
    /// Steps between checkpoints when a checkpoint file is given. Default 500. ≥ 1.
    pub checkpoint_every: usize,
    /// The particle budget: a scene whose lattice could hold more particles (its bounding box,
    /// walls included, over `spacing²`) is refused before anything is allocated. Default
    /// 1 000 000 (about 1 GB of simulator state); raise it for a larger scene. ≥ 1.
    pub max_particles: usize,
}

/// The MPS variant of a run (`simulation.model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Model {
    /// Koshizuka & Oka (1996) as SPEC §2 first fixed it: PND source, gradient with the
    /// neighbourhood minimum, free surface by PND alone. Keeps particle-scale motion alive
    /// in still water (docs/mps.md); kept for comparison.
    Classic,
    /// SPEC §2's stabilised model: Khayyer & Gotoh's higher-order source with error
    /// compensation, the corrected pressure gradient, particle shifting and the geometric
    /// free-surface test.
    #[default]
    Stabilised,
}

impl Model {
    /// The names a scene file may give, in the order the error message lists them.
    pub const NAMES: [&'static str; 2] = ["stabilised", "classic"];

    /// The scene-file name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Model::Classic => "classic",
            Model::Stabilised => "stabilised",
        }
    }
}

impl<'de> Deserialize<'de> for Model {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let name = String::deserialize(deserializer)?;
        match name.as_str() {
            "stabilised" => Ok(Model::Stabilised),
            "classic" => Ok(Model::Classic),
            other => Err(serde::de::Error::custom(format!(
                "`simulation.model` = \"{other}\" is not a model: allowed \"stabilised\" or \"classic\""
            ))),
        }
    }
}

/// Default γ of the stabilised model's PND-deviation term (SPEC §2, amendment 3).
pub const STABILISED_PND_WEIGHT: f64 = 0.01;

/// Default shifting coefficient α of the stabilised model, SPEC §2's value. Each step uses
/// it scaled by the Courant number of the fastest water particle
/// (`mps::shifting::coefficient`): violent flow needs it whole (the small dam break blows up at
/// the Courant limit with α = 0.002), still water almost none (a constant 0.02 keeps the still
/// tank moving at 2–3 mm/s rms, docs/mps.md).
pub const STABILISED_SHIFTING: f64 = 0.02;

/// Default particle-scale damping β of the stabilised model: 0.02 let a slow mode grow in
/// still water after 3 s (3 mm/s rms at 6–8 s); 0.05 holds it at 0.03 mm/s (docs/mps.md).
pub const STABILISED_DAMPING: f64 = 0.05;

impl SimulationParams {
    /// γ of the PND-deviation source for this model (the scene's value or the model's default).
    ///
    /// Unlike the setups' derived lengths this default is not resolved at parse time: the
    /// validation cases override `model` on a parsed scene, and γ must follow the model.
    #[must_use]
    pub fn pnd_source_weight(&self) -> f64 {
        self.pnd_source_relaxation.unwrap_or(match self.model {
            Model::Classic => 1.0,
            Model::Stabilised => STABILISED_PND_WEIGHT,
        })
    }
}

/// The `[simulation]` keys without a default.
pub const REQUIRED_KEYS: [&str; 3] = ["spacing", "dt", "steps"];

impl Default for SimulationParams {
    fn default() -> SimulationParams {
        SimulationParams {
            spacing: 0.0,
            dt: 0.0,
            steps: 0,
            stride: 1,
            gravity: 9.81,
            density: 1000.0,
            kinematic_viscosity: 1.1e-6,
            re_pnd: 2.1,
            re_laplacian: 3.1,
            free_surface: 0.97,
            splash_below: 0.49,
            surface_up_to: 0.96,
            collision_distance: 0.5,
            collision_restitution: 0.2,
            courant_limit: 0.2,
            model: Model::default(),
            pnd_source_relaxation: None,
            mixed_source: false,
            particle_damping: STABILISED_DAMPING,
            shifting_coefficient: STABILISED_SHIFTING,
            surface_vector_threshold: 0.2,
            max_substeps: 1,
            ppe_tolerance: 1e-4,
            ppe_max_iterations: 2000,
            wall_layers: 2,
            dummy_layers: 2,
            checkpoint_every: 500,
            max_particles: 1_000_000,
        }
    }
}
