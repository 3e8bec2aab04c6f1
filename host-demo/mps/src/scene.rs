//! Scene files: the TOML description of one simulation, validated before anything runs.
//!
//! A scene file has a `[simulation]` table (numerics and physics, [`SimulationParams`]),
//! exactly one setup table (`[dam_break]`, `[hydrostatic]`, `[surging]`, `[wavemaker]` or
//! `[ripple]`, see [`Setup`]) and optionally the animation tables `[mesh]`, `[slices]`, `[noise]`,
//! `[sampling]`, `[filter]`, which this module keeps unparsed in [`Scene::animation`].
//! Unknown keys and tables are errors. Every key, its default, unit and allowed range is
//! listed in `docs/mps.md`.
//!
//! ```
//! use waveslice_mps::scene::Scene;
//! let scene = Scene::from_toml_str(
//!     "[simulation]\nspacing = 0.01\ndt = 0.001\nsteps = 10\n\
//!      [hydrostatic]\nwidth = 0.2\ndepth = 0.1\n",
//!     "inline",
//! )
//! .unwrap();
//! assert_eq!(scene.simulation.steps, 10);
//! ```

use std::fmt;
use std::path::Path;

use serde::Deserialize;

/// Names of the animation tables a scene file may carry (parsed by the animation code).
pub const ANIMATION_TABLES: [&str; 5] = ["mesh", "slices", "noise", "sampling", "filter"];

/// Relative mismatch allowed between a length and a whole number of spacings.
pub const FILL_TOLERANCE: f64 = 0.02;

/// Fewest particles a water or wall dimension may have.
pub const MIN_PARTICLES_ACROSS: f64 = 4.0;

/// Columns of inflow particles at the ripple channel's inlet, and of outflow particles at
/// its outlet (≥ `re_laplacian`, so that the water next to a buffer sees a full
/// neighbourhood of prescribed-velocity particles). A scene constant because the obstacle
/// must stay clear of both buffers.
pub const INFLOW_BUFFER_COLUMNS: usize = 4;

/// The diffusion-number guard `ν Δt / l0² ≤ 0.1` of SPEC §2.
pub const DIFFUSION_LIMIT: f64 = 0.1;

/// Numerics and physics of a run (`[simulation]`). Every field: default, unit, range.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationParams {
    /// Initial particle spacing `l0`. Required. m, (0, 1].
    pub spacing: f64,
    /// Time step Δt. Required. s, (0, 0.01]; also bounded by the Courant and diffusion guards.
    pub dt: f64,
    /// Number of time steps. Required. 1 ..= 10 000 000.
    pub steps: usize,
    /// A frame is stored every `stride` steps (and at step 0). Default 1. 1 ..= `steps`.
    #[serde(default = "defaults::stride")]
    pub stride: usize,
    /// Gravitational acceleration, pointing to −y. Default 9.81. m/s², [0, 100].
    #[serde(default = "defaults::gravity")]
    pub gravity: f64,
    /// Water density ρ. Default 1000. kg/m³, (0, 100 000].
    #[serde(default = "defaults::density")]
    pub density: f64,
    /// Kinematic viscosity ν (SPEC §2: the paper's 0.0011 read as μ = 1.1e-3 Pa·s).
    /// Default 1.1e-6. m²/s, [0, 1].
    #[serde(default = "defaults::viscosity")]
    pub kinematic_viscosity: f64,
    /// Radius of the PND and the gradient, in units of `l0`. Default 2.1. [1.5, 4].
    #[serde(default = "defaults::re_pnd")]
    pub re_pnd: f64,
    /// Radius of the Laplacian, in units of `l0`. Default 3.1. [`re_pnd`, 5].
    #[serde(default = "defaults::re_laplacian")]
    pub re_laplacian: f64,
    /// Free-surface threshold β: Dirichlet `p = 0` where `n* < β n0`. Default 0.97. (0, 1).
    #[serde(default = "defaults::free_surface")]
    pub free_surface: f64,
    /// δ1 of eq. (4): splash where `n < δ1 n0`. Default 0.49. (0, δ2).
    #[serde(default = "defaults::splash_below")]
    pub splash_below: f64,
    /// δ2 of eq. (4): surface where `δ1 n0 ≤ n ≤ δ2 n0`, deep above. Default 0.96. (δ1, 1].
    #[serde(default = "defaults::surface_up_to")]
    pub surface_up_to: f64,
    /// Collision model distance, in units of `l0`; 0 disables it. Default 0.5. [0, 1).
    #[serde(default = "defaults::collision_distance")]
    pub collision_distance: f64,
    /// Coefficient of restitution of the collision model. Default 0.2. [0, 1].
    #[serde(default = "defaults::restitution")]
    pub collision_restitution: f64,
    /// Courant guard: `u_max Δt / l0` must stay at or below this. Default 0.2. (0, 10].
    /// Values above 0.2 exist only to show how the method fails (the stability chart).
    #[serde(default = "defaults::courant_limit")]
    pub courant_limit: f64,
    /// The MPS variant ([`Model`]): `"stabilised"` (default: Khayyer & Gotoh's source and
    /// corrected gradient, particle shifting, the geometric free-surface test) or
    /// `"classic"` (Koshizuka & Oka 1996, for comparison).
    #[serde(default)]
    pub model: Model,
    /// Weight γ of the PND-deviation source `−γ (ρ/Δt²)(n* − n0)/n0`. Classic: the whole
    /// source, relaxed (Koshizuka & Oka: 1). Stabilised: a small term beside Khayyer &
    /// Gotoh's rate source, which alone restores no drifted PND. Default 1 (classic) or
    /// [`STABILISED_PND_WEIGHT`] (stabilised). (0, 1]. Read it through
    /// [`SimulationParams::pnd_source_weight`].
    #[serde(default)]
    pub pnd_source_relaxation: Option<f64>,
    /// Mixed source of Tanaka & Masunaga (2010), classic model only: add the velocity
    /// divergence `(ρ/Δt) ∇·u*` to the relaxed PND source (use with γ ≈ 0.01). Default false:
    /// in the dam break and the small piston and channel scenes it blew up where the PND
    /// source alone did not.
    #[serde(default = "defaults::mixed_source")]
    pub mixed_source: bool,
    /// Particle-scale damping β of the stabilised model: each step every water velocity
    /// becomes `u − β S(S(u))` (a discrete hyperviscosity, `mps::damping`). Default
    /// [`STABILISED_DAMPING`]. [0, 0.25]; 0 disables it (the corrected gradient then grows
    /// a particle-scale instability within a second or two).
    #[serde(default = "defaults::particle_damping")]
    pub particle_damping: f64,
    /// Particle shifting coefficient α of the stabilised model: each step water particles
    /// move by `δr = −α' l0² ∇C` (tangentially only near the free surface), with α scaled by
    /// the step's Courant number, `α' = α min(1, C / 0.1)`. Default
    /// [`STABILISED_SHIFTING`]. [0, 0.2]; 0 disables shifting.
    #[serde(default = "defaults::shifting_coefficient")]
    pub shifting_coefficient: f64,
    /// Threshold θ of the geometric free-surface test of the stabilised model: a particle
    /// can be free surface only where `|Σ w r̂| / Σ w > θ` (0 inside a lattice, 0.29–0.42 on
    /// its top row). Default 0.2. (0, 1).
    #[serde(default = "defaults::surface_vector_threshold")]
    pub surface_vector_threshold: f64,
    /// Most sub-steps a step may be split into when the water is fast (1: never; then a
    /// Courant number past the limit is an error). Default 1. 1 ..= 64.
    #[serde(default = "defaults::max_substeps")]
    pub max_substeps: usize,
    /// Relative residual the pressure solve must reach. Default 1e-4 (the small dam break
    /// and hydrostatic cases measure the same at 1e-4, 1e-5 and 1e-6). [1e-14, 0.1].
    #[serde(default = "defaults::ppe_tolerance")]
    pub ppe_tolerance: f64,
    /// Iteration cap of the pressure solve. Default 2000. 1 ..= 100 000.
    #[serde(default = "defaults::ppe_max_iterations")]
    pub ppe_max_iterations: usize,
    /// Layers of wall particles (in the pressure solve). Default 2. ⌊re_pnd⌋ ..= 6.
    #[serde(default = "defaults::wall_layers")]
    pub wall_layers: usize,
    /// Layers of dummy particles behind the wall particles. Default 2. 0 ..= 6, with
    /// `wall_layers + dummy_layers ≥ max(⌈re_laplacian⌉, wall_layers + ⌊re_pnd⌋)`.
    #[serde(default = "defaults::dummy_layers")]
    pub dummy_layers: usize,
    /// Steps between checkpoints when a checkpoint file is given. Default 500. ≥ 1.
    #[serde(default = "defaults::checkpoint_every")]
    pub checkpoint_every: usize,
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
    #[must_use]
    pub fn pnd_source_weight(&self) -> f64 {
        self.pnd_source_relaxation.unwrap_or(match self.model {
            Model::Classic => 1.0,
            Model::Stabilised => STABILISED_PND_WEIGHT,
        })
    }
}

mod defaults {
    pub fn stride() -> usize {
        1
    }
    pub fn gravity() -> f64 {
        9.81
    }
    pub fn density() -> f64 {
        1000.0
    }
    pub fn viscosity() -> f64 {
        1.1e-6
    }
    pub fn re_pnd() -> f64 {
        2.1
    }
    pub fn re_laplacian() -> f64 {
        3.1
    }
    pub fn free_surface() -> f64 {
        0.97
    }
    pub fn splash_below() -> f64 {
        0.49
    }
    pub fn surface_up_to() -> f64 {
        0.96
    }
    pub fn collision_distance() -> f64 {
        0.5
    }
    pub fn restitution() -> f64 {
        0.2
    }
    pub fn courant_limit() -> f64 {
        0.2
    }
    pub fn particle_damping() -> f64 {
        super::STABILISED_DAMPING
    }
    pub fn shifting_coefficient() -> f64 {
        super::STABILISED_SHIFTING
    }
    pub fn surface_vector_threshold() -> f64 {
        0.2
    }
    pub fn mixed_source() -> bool {
        false
    }
    pub fn max_substeps() -> usize {
        1
    }
    pub fn ppe_tolerance() -> f64 {
        1e-4
    }
    pub fn ppe_max_iterations() -> usize {
        2000
    }
    pub fn wall_layers() -> usize {
        2
    }
    pub fn dummy_layers() -> usize {
        2
    }
    pub fn checkpoint_every() -> usize {
        500
    }
    pub fn seed() -> u64 {
        1
    }
    pub fn ramp_periods() -> f64 {
        2.0
    }
}

/// `[dam_break]`: Martin & Moyce's collapsing column as computed by Koshizuka & Oka (1996).
/// `x = 0` is the face of the wall behind the column, `y = 0` the floor.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamBreakSetup {
    /// Column width `a`. Required. m, ≥ 4 `l0`.
    pub a: f64,
    /// Column height. Default `2a`. m, ≥ 4 `l0`.
    pub height: Option<f64>,
    /// Inner tank length from the back wall. Default `4a`. m, > `a`.
    pub tank_length: Option<f64>,
    /// Height of the tank walls. Default column height + `a`. m, ≥ column height.
    pub wall_height: Option<f64>,
}

/// `[hydrostatic]`: still water in a closed tank.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydrostaticSetup {
    /// Inner tank width (filled with water). Required. m, ≥ 4 `l0`.
    pub width: f64,
    /// Water depth `H`. Required. m, ≥ 4 `l0`.
    pub depth: f64,
    /// Height of the tank walls. Default `1.25 H`. m, ≥ `H`.
    pub wall_height: Option<f64>,
}

/// `[surging]`: a piston wavemaker at `x = 0` pushing a tank of still water.
///
/// The stroke is a seeded smooth random walk: knot displacements drawn uniformly in
/// `[−stroke, stroke]` (the first is 0), knot intervals uniformly in
/// `[0.75, 1.25] · stroke_period`, joined by smoothsteps `3s² − 2s³` so that position and
/// velocity are continuous and the piston comes to rest at every knot.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurgingSetup {
    /// Inner tank length from the piston's rest face to the far wall. Required. m, ≥ 4 `l0`.
    pub tank_length: f64,
    /// Still-water depth. Required. m, ≥ 4 `l0`.
    pub depth: f64,
    /// Height of the tank walls and piston. Required. m, ≥ depth.
    pub wall_height: f64,
    /// Largest piston excursion from its rest face. Required. m, [0, tank_length / 4].
    pub stroke: f64,
    /// Mean time between stroke knots. Required. s, > 10 Δt.
    pub stroke_period: f64,
    /// Seed of the stroke. Default 1. Any u64.
    #[serde(default = "defaults::seed")]
    pub seed: u64,
}

/// `[wavemaker]`: a regular piston wavemaker at `x = 0` making a train of linear waves in a
/// tank of still water, to be compared with Biesel's transfer function
/// ([`crate::validation::wavemaker`]).
///
/// The piston displacement is `X(t) = (S/2) r(t) sin(2π t / period)`, `S` = `stroke` the full
/// stroke, `r` a smoothstep ramp from 0 to 1 over `ramp_periods` periods
/// ([`crate::boundaries::PistonStroke::regular`]). The tank is built like the surging tank.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavemakerSetup {
    /// Inner tank length from the piston's rest face to the far wall. Required. m, ≥ 4 `l0`.
    pub tank_length: f64,
    /// Still-water depth `h`. Required. m, ≥ 4 `l0`.
    pub depth: f64,
    /// Height of the tank walls and piston. Required. m, ≥ depth.
    pub wall_height: f64,
    /// Full (peak-to-peak) stroke `S` of Biesel's transfer function. Required. m,
    /// (0, tank_length / 4], and small enough that Biesel's wave height `H` keeps the
    /// steepness `H/L ≤ 0.1`.
    pub stroke: f64,
    /// Period of the stroke. Required. s, > 20 Δt, giving `k h` in [0.1, 10].
    pub period: f64,
    /// Periods over which the stroke amplitude ramps up from 0. Default 2. [0, 20].
    #[serde(default = "defaults::ramp_periods")]
    pub ramp_periods: f64,
}

/// Largest wave steepness `H/L` a `[wavemaker]` may ask for (steeper waves break; linear
/// theory needs far less).
pub const WAVEMAKER_MAX_STEEPNESS: f64 = 0.1;

/// Range of `k h` a `[wavemaker]` period must give.
pub const WAVEMAKER_KH_RANGE: (f64, f64) = (0.1, 10.0);

/// `[ripple]`: an open channel with inflow at `x = 0`, a submerged obstacle, and outflow
/// over the free end at `x = channel_length`; particles leaving the outlet are recycled
/// into the inflow buffer.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RippleSetup {
    /// Channel length. Required. m, ≥ 16 `l0`.
    pub channel_length: f64,
    /// Water depth at the inlet. Required. m, ≥ 4 `l0`.
    pub depth: f64,
    /// Inflow velocity. Required. m/s, (0, 10].
    pub inflow_speed: f64,
    /// Centre of the obstacle on the floor. Required. m, inside the channel.
    pub obstacle_x: f64,
    /// Obstacle width. Required. m, ≥ 2 `l0` (0 for no obstacle).
    pub obstacle_width: f64,
    /// Obstacle height. Required. m, [0, depth).
    pub obstacle_height: f64,
}

/// The one setup a scene describes.
#[derive(Debug, Clone, PartialEq)]
pub enum Setup {
    /// Collapsing water column.
    DamBreak(DamBreakSetup),
    /// Still water.
    Hydrostatic(HydrostaticSetup),
    /// Piston wavemaker with a seeded random stroke.
    Surging(SurgingSetup),
    /// Regular (sinusoidal) piston wavemaker.
    Wavemaker(WavemakerSetup),
    /// Inflow/outflow channel with recycling.
    Ripple(RippleSetup),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    #[serde(default)]
    description: Option<String>,
    simulation: SimulationParams,
    dam_break: Option<DamBreakSetup>,
    hydrostatic: Option<HydrostaticSetup>,
    surging: Option<SurgingSetup>,
    wavemaker: Option<WavemakerSetup>,
    ripple: Option<RippleSetup>,
    mesh: Option<toml::Table>,
    slices: Option<toml::Table>,
    noise: Option<toml::Table>,
    sampling: Option<toml::Table>,
    filter: Option<toml::Table>,
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Where it came from (file path or a caller-chosen name), for messages.
    pub origin: String,
    /// Free-text description (`description = "…"`), if any.
    pub description: Option<String>,
    /// `[simulation]`.
    pub simulation: SimulationParams,
    /// The setup table.
    pub setup: Setup,
    /// The animation tables, unparsed, keyed by table name.
    pub animation: toml::Table,
    /// SHA-256 of the scene text: checkpoints refuse to resume a different scene.
    pub digest: [u8; 32],
}

/// Why a scene file was rejected.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneError {
    /// The file could not be read.
    Io {
        /// Path.
        path: String,
        /// The OS error.
        message: String,
    },
    /// Not TOML, or a value of the wrong type.
    Syntax {
        /// File.
        origin: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A key or table this format does not have.
    UnknownKey {
        /// File.
        origin: String,
        /// The key.
        key: String,
        /// The parser's message (lists the allowed keys).
        message: String,
    },
    /// A required key is absent.
    MissingKey {
        /// File.
        origin: String,
        /// The key.
        key: String,
    },
    /// None or several of the setup tables.
    Setup {
        /// File.
        origin: String,
        /// How many setup tables there were.
        found: usize,
    },
    /// A value outside its range.
    OutOfRange {
        /// Dotted key, e.g. `simulation.dt`.
        key: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A length that the particle spacing cannot fill with whole particles.
    SpacingDoesNotFill {
        /// Dotted key of the length.
        key: &'static str,
        /// The length, m.
        length: f64,
        /// The spacing, m.
        spacing: f64,
    },
    /// Walls that leave the water open, or too thin to complete the PND.
    OpenWalls {
        /// Dotted key at fault.
        key: &'static str,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// Δt beyond a stability guard before the run starts.
    TimeStepBeyondGuard {
        /// `"Courant"` or `"diffusion"`.
        number: &'static str,
        /// The number this Δt gives.
        value: f64,
        /// The limit.
        limit: f64,
        /// The largest Δt that passes, s.
        max_dt: f64,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Io { path, message } => write!(f, "cannot read scene {path}: {message}"),
            SceneError::Syntax { origin, message } => write!(f, "{origin}: {message}"),
            SceneError::UnknownKey { origin, key, message } => {
                write!(f, "{origin}: unknown key `{key}`: {message}")
            }
            SceneError::MissingKey { origin, key } => {
                write!(f, "{origin}: missing required key `{key}` (see docs/mps.md)")
            }
            SceneError::Setup { origin, found } => write!(
                f,
                "{origin}: exactly one of [dam_break], [hydrostatic], [surging], [wavemaker], \
                 [ripple] is required, found {found}"
            ),
            SceneError::OutOfRange { key, value, allowed } => {
                write!(f, "`{key}` = {value} is out of range: allowed {allowed}")
            }
            SceneError::SpacingDoesNotFill { key, length, spacing } => write!(
                f,
                "`{key}` = {length} m is not a whole number of particles at \
                 `simulation.spacing` = {spacing} m ({:.3} spacings): make it a multiple of \
                 the spacing (within {:.0} %) and at least {MIN_PARTICLES_ACROSS} spacings",
                length / spacing,
                FILL_TOLERANCE * 100.0
            ),
            SceneError::OpenWalls { key, reason } => write!(f, "`{key}`: {reason}"),
            SceneError::TimeStepBeyondGuard { number, value, limit, max_dt } => write!(
                f,
                "`simulation.dt` gives a {number} number of {value:.4}, beyond the limit \
                 {limit}: use dt ≤ {max_dt:.3e} s (or a coarser spacing)"
            ),
        }
    }
}

impl std::error::Error for SceneError {}

fn backticked(message: &str) -> String {
    message.split('`').nth(1).unwrap_or("?").to_string()
}

impl Scene {
    /// Reads and validates a scene file.
    ///
    /// # Errors
    /// [`SceneError`] naming the key and the allowed range.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Scene::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates scene text; `origin` names it in messages.
    ///
    /// # Errors
    /// [`SceneError`] naming the key and the allowed range.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        let file: SceneFile = toml::from_str(text).map_err(|e| {
            let message = e.message().to_string();
            if message.starts_with("unknown field") {
                SceneError::UnknownKey { origin: origin.into(), key: backticked(&message), message }
            } else if message.starts_with("missing field") {
                SceneError::MissingKey { origin: origin.into(), key: backticked(&message) }
            } else {
                SceneError::Syntax { origin: origin.into(), message: e.to_string() }
            }
        })?;
        let mut setups = Vec::new();
        if let Some(s) = file.dam_break {
            setups.push(Setup::DamBreak(s));
        }
        if let Some(s) = file.hydrostatic {
            setups.push(Setup::Hydrostatic(s));
        }
        if let Some(s) = file.surging {
            setups.push(Setup::Surging(s));
        }
        if let Some(s) = file.wavemaker {
            setups.push(Setup::Wavemaker(s));
        }
        if let Some(s) = file.ripple {
            setups.push(Setup::Ripple(s));
        }
        if setups.len() != 1 {
            return Err(SceneError::Setup { origin: origin.into(), found: setups.len() });
        }
        let mut animation = toml::Table::new();
        for (name, table) in
            ANIMATION_TABLES.iter().zip([file.mesh, file.slices, file.noise, file.sampling, file.filter])
        {
            if let Some(t) = table {
                animation.insert((*name).to_string(), toml::Value::Table(t));
            }
        }
        let digest = {
            use sha2::Digest;
            let d = sha2::Sha256::digest(text.as_bytes());
            let mut out = [0u8; 32];
            out.copy_from_slice(&d);
            out
        };
        let scene = Scene {
            origin: origin.into(),
            description: file.description,
            simulation: file.simulation,
            setup: setups.remove(0),
            animation,
            digest,
        };
        scene.validate()?;
        Ok(scene)
    }

    /// Checks every range, the geometry against the spacing, the walls and the guards.
    ///
    /// # Errors
    /// The first problem found.
    pub fn validate(&self) -> Result<(), SceneError> {
        let s = &self.simulation;
        let l0 = s.spacing;
        range("simulation.spacing", l0, l0 > 0.0 && l0 <= 1.0, "(0, 1] m")?;
        range("simulation.dt", s.dt, s.dt > 0.0 && s.dt <= 0.01, "(0, 0.01] s")?;
        let steps = s.steps as f64;
        range("simulation.steps", steps, (1..=10_000_000).contains(&s.steps), "1 ..= 10000000")?;
        range(
            "simulation.stride",
            s.stride as f64,
            s.stride >= 1 && s.stride <= s.steps,
            "1 ..= simulation.steps",
        )?;
        range("simulation.gravity", s.gravity, (0.0..=100.0).contains(&s.gravity), "[0, 100] m/s²")?;
        range("simulation.density", s.density, s.density > 0.0 && s.density <= 1e5, "(0, 100000] kg/m³")?;
        range(
            "simulation.kinematic_viscosity",
            s.kinematic_viscosity,
            (0.0..=1.0).contains(&s.kinematic_viscosity),
            "[0, 1] m²/s",
        )?;
        range("simulation.re_pnd", s.re_pnd, (1.5..=4.0).contains(&s.re_pnd), "[1.5, 4] l0")?;
        range(
            "simulation.re_laplacian",
            s.re_laplacian,
            s.re_laplacian >= s.re_pnd && s.re_laplacian <= 5.0,
            "[re_pnd, 5] l0",
        )?;
        range(
            "simulation.free_surface",
            s.free_surface,
            s.free_surface > 0.0 && s.free_surface < 1.0,
            "(0, 1)",
        )?;
        range(
            "simulation.surface_up_to",
            s.surface_up_to,
            s.surface_up_to > 0.0 && s.surface_up_to <= 1.0,
            "(0, 1]",
        )?;
        range(
            "simulation.splash_below",
            s.splash_below,
            s.splash_below > 0.0 && s.splash_below < s.surface_up_to,
            "(0, surface_up_to)",
        )?;
        range(
            "simulation.collision_distance",
            s.collision_distance,
            (0.0..1.0).contains(&s.collision_distance),
            "[0, 1) l0",
        )?;
        range(
            "simulation.collision_restitution",
            s.collision_restitution,
            (0.0..=1.0).contains(&s.collision_restitution),
            "[0, 1]",
        )?;
        range(
            "simulation.courant_limit",
            s.courant_limit,
            s.courant_limit > 0.0 && s.courant_limit <= 10.0,
            "(0, 10] (0.2 for trustworthy results)",
        )?;
        let gamma = s.pnd_source_weight();
        range("simulation.pnd_source_relaxation", gamma, gamma > 0.0 && gamma <= 1.0, "(0, 1]")?;
        range(
            "simulation.particle_damping",
            s.particle_damping,
            (0.0..=0.25).contains(&s.particle_damping),
            "[0, 0.25] (0 disables the damping)",
        )?;
        range(
            "simulation.shifting_coefficient",
            s.shifting_coefficient,
            (0.0..=0.2).contains(&s.shifting_coefficient),
            "[0, 0.2] (0 disables shifting)",
        )?;
        range(
            "simulation.surface_vector_threshold",
            s.surface_vector_threshold,
            s.surface_vector_threshold > 0.0 && s.surface_vector_threshold < 1.0,
            "(0, 1)",
        )?;
        if s.mixed_source && s.model != Model::Classic {
            return Err(SceneError::OutOfRange {
                key: "simulation.mixed_source",
                value: 1.0,
                allowed: "false unless simulation.model = \"classic\" (the stabilised model has \
                          its own rate source)"
                    .into(),
            });
        }
        range(
            "simulation.max_substeps",
            s.max_substeps as f64,
            (1..=64).contains(&s.max_substeps),
            "1 ..= 64",
        )?;
        range(
            "simulation.ppe_tolerance",
            s.ppe_tolerance,
            (1e-14..=0.1).contains(&s.ppe_tolerance),
            "[1e-14, 0.1]",
        )?;
        range(
            "simulation.ppe_max_iterations",
            s.ppe_max_iterations as f64,
            (1..=100_000).contains(&s.ppe_max_iterations),
            "1 ..= 100000",
        )?;
        range("simulation.checkpoint_every", s.checkpoint_every as f64, s.checkpoint_every >= 1, "≥ 1 step")?;
        let min_wall = s.re_pnd.floor() as usize;
        if s.wall_layers < min_wall || s.wall_layers > 6 {
            return Err(SceneError::OpenWalls {
                key: "simulation.wall_layers",
                reason: format!(
                    "{} wall layers: the pressure gradient of water next to a wall reaches \
                     {} layers deep, allowed {min_wall} ..= 6",
                    s.wall_layers, min_wall
                ),
            });
        }
        let total_needed = (s.re_laplacian.ceil() as usize).max(s.wall_layers + min_wall);
        if s.wall_layers + s.dummy_layers < total_needed || s.dummy_layers > 6 {
            return Err(SceneError::OpenWalls {
                key: "simulation.dummy_layers",
                reason: format!(
                    "walls of {} + {} layers leave the PND of wall particles incomplete: \
                     wall_layers + dummy_layers must be ≥ {total_needed} (dummy_layers ≤ 6)",
                    s.wall_layers, s.dummy_layers
                ),
            });
        }
        let diffusion = s.kinematic_viscosity * s.dt / (l0 * l0);
        if diffusion > DIFFUSION_LIMIT {
            return Err(SceneError::TimeStepBeyondGuard {
                number: "diffusion",
                value: diffusion,
                limit: DIFFUSION_LIMIT,
                max_dt: DIFFUSION_LIMIT * l0 * l0 / s.kinematic_viscosity,
            });
        }
        let speed = self.validate_setup()?;
        let courant = speed * s.dt / l0;
        if courant > s.courant_limit {
            return Err(SceneError::TimeStepBeyondGuard {
                number: "Courant",
                value: courant,
                limit: s.courant_limit,
                max_dt: s.courant_limit * l0 / speed,
            });
        }
        Ok(())
    }

    /// Validates the setup table; returns the speed estimate of the up-front Courant check
    /// (a lower bound of the peak speed: the run-time guard checks the real one).
    fn validate_setup(&self) -> Result<f64, SceneError> {
        let s = &self.simulation;
        let l0 = s.spacing;
        let g = s.gravity;
        let fills = |key: &'static str, length: f64| fills(key, length, l0);
        match &self.setup {
            Setup::DamBreak(d) => {
                fills("dam_break.a", d.a)?;
                let height = d.height.unwrap_or(2.0 * d.a);
                fills("dam_break.height", height)?;
                let tank = d.tank_length.unwrap_or(4.0 * d.a);
                fills("dam_break.tank_length", tank)?;
                if tank <= d.a {
                    return Err(SceneError::OpenWalls {
                        key: "dam_break.tank_length",
                        reason: format!("{tank} m must be longer than the column a = {} m", d.a),
                    });
                }
                let wall = d.wall_height.unwrap_or(height + d.a);
                if wall < height {
                    return Err(SceneError::OpenWalls {
                        key: "dam_break.wall_height",
                        reason: format!("{wall} m is below the water column ({height} m)"),
                    });
                }
                // Ritter's dam-break front speed 2√(gH) bounds the flow.
                Ok(2.0 * (g * height).sqrt())
            }
            Setup::Hydrostatic(h) => {
                fills("hydrostatic.width", h.width)?;
                fills("hydrostatic.depth", h.depth)?;
                let wall = h.wall_height.unwrap_or(1.25 * h.depth);
                if wall < h.depth {
                    return Err(SceneError::OpenWalls {
                        key: "hydrostatic.wall_height",
                        reason: format!("{wall} m is below the water ({} m)", h.depth),
                    });
                }
                // Still water: the speed a particle gains falling one spacing.
                Ok((2.0 * g * l0).sqrt())
            }
            Setup::Surging(w) => {
                fills("surging.tank_length", w.tank_length)?;
                fills("surging.depth", w.depth)?;
                if w.wall_height < w.depth {
                    return Err(SceneError::OpenWalls {
                        key: "surging.wall_height",
                        reason: format!("{} m is below the water ({} m)", w.wall_height, w.depth),
                    });
                }
                range(
                    "surging.stroke",
                    w.stroke,
                    w.stroke >= 0.0 && w.stroke <= w.tank_length / 4.0,
                    "[0, tank_length / 4] m",
                )?;
                range(
                    "surging.stroke_period",
                    w.stroke_period,
                    w.stroke_period > 10.0 * s.dt && w.stroke_period.is_finite(),
                    "> 10 simulation.dt",
                )?;
                // Peak piston speed over the shortest knot interval (smoothstep slope 1.5).
                Ok(1.5 * 2.0 * w.stroke / (0.75 * w.stroke_period))
            }
            Setup::Wavemaker(w) => validate_wavemaker(w, s),
            Setup::Ripple(r) => {
                fills("ripple.depth", r.depth)?;
                range(
                    "ripple.channel_length",
                    r.channel_length,
                    r.channel_length >= 16.0 * l0 && r.channel_length.is_finite(),
                    "≥ 16 simulation.spacing",
                )?;
                fills("ripple.channel_length", r.channel_length)?;
                range(
                    "ripple.inflow_speed",
                    r.inflow_speed,
                    r.inflow_speed > 0.0 && r.inflow_speed <= 10.0,
                    "(0, 10] m/s",
                )?;
                range(
                    "ripple.obstacle_height",
                    r.obstacle_height,
                    r.obstacle_height >= 0.0 && r.obstacle_height < r.depth,
                    "[0, depth) m",
                )?;
                range(
                    "ripple.obstacle_width",
                    r.obstacle_width,
                    r.obstacle_width == 0.0 || r.obstacle_width >= 2.0 * l0,
                    "0 or ≥ 2 simulation.spacing",
                )?;
                let margin = INFLOW_BUFFER_COLUMNS as f64 * l0;
                range(
                    "ripple.obstacle_x",
                    r.obstacle_x,
                    r.obstacle_x - r.obstacle_width / 2.0 >= margin
                        && r.obstacle_x + r.obstacle_width / 2.0 <= r.channel_length - margin,
                    "inside the channel, clear of the inflow buffer and the outlet",
                )?;
                Ok(r.inflow_speed)
            }
        }
    }

    /// Still-water level of the scene, m (the rest level of an empty reconstruction cell).
    #[must_use]
    pub fn rest_level(&self) -> f64 {
        match &self.setup {
            Setup::DamBreak(_) => 0.0,
            Setup::Hydrostatic(h) => h.depth,
            Setup::Surging(w) => w.depth,
            Setup::Wavemaker(w) => w.depth,
            Setup::Ripple(r) => r.depth,
        }
    }

    /// Simulation x of the start of the frames' domain, m: the rearmost piston face
    /// (`−stroke` in a surging tank, `−stroke/2` behind a wavemaker, whose stroke is
    /// peak to peak), whose water follows the piston behind its rest position; 0 otherwise.
    #[must_use]
    pub fn frame_origin_x(&self) -> f64 {
        match &self.setup {
            Setup::Surging(w) => -w.stroke,
            Setup::Wavemaker(w) => -0.5 * w.stroke,
            _ => 0.0,
        }
    }

    /// Domain extent along x that the frames cover, m (from [`Scene::frame_origin_x`]).
    #[must_use]
    pub fn length_x(&self) -> f64 {
        match &self.setup {
            Setup::DamBreak(d) => d.tank_length.unwrap_or(4.0 * d.a),
            Setup::Hydrostatic(h) => h.width,
            Setup::Surging(w) => w.tank_length + w.stroke,
            Setup::Wavemaker(w) => w.tank_length + 0.5 * w.stroke,
            Setup::Ripple(r) => r.channel_length,
        }
    }
}

/// Validates a `[wavemaker]` table; returns the peak piston speed `π S / period` for the
/// up-front Courant check.
fn validate_wavemaker(w: &WavemakerSetup, s: &SimulationParams) -> Result<f64, SceneError> {
    use crate::validation::wavemaker::theory::{angular_frequency, biesel_height_ratio, wavenumber};
    let (l0, g) = (s.spacing, s.gravity);
    fills("wavemaker.tank_length", w.tank_length, l0)?;
    fills("wavemaker.depth", w.depth, l0)?;
    if w.wall_height < w.depth {
        return Err(SceneError::OpenWalls {
            key: "wavemaker.wall_height",
            reason: format!("{} m is below the water ({} m)", w.wall_height, w.depth),
        });
    }
    range(
        "wavemaker.stroke",
        w.stroke,
        w.stroke > 0.0 && w.stroke <= w.tank_length / 4.0,
        "(0, tank_length / 4] m, the full (peak-to-peak) stroke",
    )?;
    range(
        "wavemaker.period",
        w.period,
        w.period > 20.0 * s.dt && w.period.is_finite(),
        "> 20 simulation.dt",
    )?;
    range(
        "wavemaker.ramp_periods",
        w.ramp_periods,
        (0.0..=20.0).contains(&w.ramp_periods),
        "[0, 20] periods",
    )?;
    range("simulation.gravity", g, g > 0.0, "> 0 m/s² for a wavemaker (no gravity, no waves)")?;
    let h = w.depth;
    let omega = std::f64::consts::TAU / w.period;
    let kh = wavenumber(omega, h, g) * h;
    let (kh_min, kh_max) = WAVEMAKER_KH_RANGE;
    if !(kh_min..=kh_max).contains(&kh) {
        // The periods of the kh bounds at this depth (ω falls with the period).
        let period_at = |kh: f64| std::f64::consts::TAU / angular_frequency(kh / h, h, g);
        return Err(SceneError::OutOfRange {
            key: "wavemaker.period",
            value: w.period,
            allowed: format!(
                "[{:.4}, {:.4}] s: k·h = {kh:.4} must lie in [{kh_min}, {kh_max}] at depth {h} m \
                 (linear dispersion ω² = g k tanh(kh))",
                period_at(kh_max),
                period_at(kh_min)
            ),
        });
    }
    let wavelength = std::f64::consts::TAU * h / kh;
    let ratio = biesel_height_ratio(kh);
    let height = ratio * w.stroke;
    if height / wavelength > WAVEMAKER_MAX_STEEPNESS {
        let largest = WAVEMAKER_MAX_STEEPNESS * wavelength / ratio;
        return Err(SceneError::OutOfRange {
            key: "wavemaker.stroke",
            value: w.stroke,
            allowed: format!(
                "(0, {largest:.4}] m: Biesel's wave height H = {height:.4} m gives the steepness \
                 H/L = {:.3} with L = {wavelength:.4} m, beyond {WAVEMAKER_MAX_STEEPNESS} (the wave breaks)",
                height / wavelength
            ),
        });
    }
    // The peak piston speed (S/2) ω once the ramp is over: a lower bound, as for the other
    // setups (a ramp much shorter than a period adds its own term; the run-time guard checks
    // the real water speeds).
    Ok(std::f64::consts::PI * w.stroke / w.period)
}

fn range(key: &'static str, value: f64, ok: bool, allowed: &str) -> Result<(), SceneError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SceneError::OutOfRange { key, value, allowed: allowed.to_string() })
    }
}

fn fills(key: &'static str, length: f64, spacing: f64) -> Result<(), SceneError> {
    let n = length / spacing;
    if !n.is_finite() || n < MIN_PARTICLES_ACROSS - FILL_TOLERANCE || (n - n.round()).abs() > FILL_TOLERANCE {
        return Err(SceneError::SpacingDoesNotFill { key, length, spacing });
    }
    Ok(())
}
