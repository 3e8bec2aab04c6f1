//! Scene files: the TOML description of one simulation, validated before anything runs.
//!
//! A scene file has a `[simulation]` table (numerics and physics, [`SimulationParams`]),
//! exactly one setup table (`[dam_break]`, `[hydrostatic]`, `[surging]`, `[wavemaker]` or
//! `[ripple]`, see [`Setup`]) and optionally the animation tables `[mesh]`, `[slices]`, `[noise]`,
//! `[sampling]`, `[filter]`, `[scene]`, which this module keeps unparsed in [`Scene::animation`].
//! Unknown keys and tables are errors. Every key, its default, unit and allowed range is
//! listed in `docs/mps.md`.
//!
//! A parsed [`Scene`] is plain data with every default resolved (the setups' derived
//! lengths included), checked by [`Scene::validate`]; it depends on none of the simulator's
//! modules, which all read it.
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

use std::path::Path;

use serde::Deserialize;

mod error;
mod params;
mod setups;
mod validate;

pub use error::SceneError;
pub use params::{
    Model, REQUIRED_KEYS, STABILISED_DAMPING, STABILISED_PND_WEIGHT, STABILISED_SHIFTING, SimulationParams,
};
pub use setups::{
    DamBreakSetup, HydrostaticSetup, RippleSetup, Setup, SurgingSetup, WAVEMAKER_KH_RANGE,
    WAVEMAKER_MAX_STEEPNESS, WavemakerSetup,
};

use error::backticked;
use setups::{DamBreakTable, HydrostaticTable};

/// Names of the animation tables a scene file may carry (parsed by the animation code).
pub const ANIMATION_TABLES: [&str; 7] = ["mesh", "slices", "noise", "sampling", "filter", "scene", "loop"];

/// Relative mismatch allowed between a length and a whole number of spacings.
pub const FILL_TOLERANCE: f64 = 0.02;

/// The largest scene file, bytes (1 MiB; the bundled scenes are a few kB). A larger file, or
/// one that is not a regular file once links are followed (a device, a FIFO, a directory),
/// is refused before it is read.
pub const MAX_SCENE_FILE_BYTES: u64 = 1 << 20;

/// Fewest particles a water or wall dimension may have.
pub const MIN_PARTICLES_ACROSS: f64 = 4.0;

/// Columns of inflow particles at the ripple channel's inlet, and of outflow particles at
/// its outlet (≥ `re_laplacian`, so that the water next to a buffer sees a full
/// neighbourhood of prescribed-velocity particles). A scene constant because the obstacle
/// must stay clear of both buffers.
pub const INFLOW_BUFFER_COLUMNS: usize = 4;

/// The diffusion-number guard `ν Δt / l0² ≤ 0.1` of SPEC §2.
pub const DIFFUSION_LIMIT: f64 = 0.1;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    #[serde(default)]
    description: Option<String>,
    simulation: SimulationParams,
    dam_break: Option<DamBreakTable>,
    hydrostatic: Option<HydrostaticTable>,
    surging: Option<SurgingSetup>,
    wavemaker: Option<WavemakerSetup>,
    ripple: Option<RippleSetup>,
    mesh: Option<toml::Table>,
    slices: Option<toml::Table>,
    noise: Option<toml::Table>,
    sampling: Option<toml::Table>,
    filter: Option<toml::Table>,
    scene: Option<toml::Table>,
    #[serde(rename = "loop")]
    looping: Option<toml::Table>,
}

/// The keys without a default ([`params::REQUIRED_KEYS`]); every other key is ignored here.
#[derive(Deserialize)]
struct RequiredKeys {
    #[serde(rename = "simulation")]
    _simulation: RequiredSimulationKeys,
}

#[derive(Deserialize)]
struct RequiredSimulationKeys {
    #[serde(rename = "spacing")]
    _spacing: serde::de::IgnoredAny,
    #[serde(rename = "dt")]
    _dt: serde::de::IgnoredAny,
    #[serde(rename = "steps")]
    _steps: serde::de::IgnoredAny,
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

impl Scene {
    /// Reads and validates a scene file: a regular file of at most [`MAX_SCENE_FILE_BYTES`].
    ///
    /// # Errors
    /// [`SceneError`] naming the key and the allowed range.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let limit = waveslice_files::Limit { bytes: MAX_SCENE_FILE_BYTES, what: "scene file" };
        let text = waveslice_files::read_regular_text(path, &limit)
            .map_err(|e| SceneError::Io { path: path.display().to_string(), source: e.into() })?;
        Scene::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates scene text; `origin` names it in messages.
    ///
    /// # Errors
    /// [`SceneError`] naming the key and the allowed range.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        let refused = |e: toml::de::Error| {
            let message = e.message().to_string();
            if message.starts_with("unknown field") {
                SceneError::UnknownKey { origin: origin.into(), key: backticked(&message), message }
            } else if message.starts_with("missing field") {
                SceneError::MissingKey { origin: origin.into(), key: backticked(&message) }
            } else {
                SceneError::Syntax { origin: origin.into(), source: Box::new(e) }
            }
        };
        let file: SceneFile = toml::from_str(text).map_err(refused)?;
        // `[simulation]` takes its defaults from `SimulationParams::default()`, which has none
        // for these keys: a second, lenient pass over the text reports a missing one as the
        // parser's "missing field" (with its line), as the strict pass above would without a
        // struct-level default.
        toml::from_str::<RequiredKeys>(text).map_err(refused)?;
        let mut setups = file.setups();
        if setups.len() != 1 {
            return Err(SceneError::Setup { origin: origin.into(), found: setups.len() });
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
            description: file.description.clone(),
            simulation: file.simulation.clone(),
            setup: setups.remove(0),
            animation: file.animation(),
            digest,
        };
        scene.validate()?;
        Ok(scene)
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
            Setup::DamBreak(d) => d.tank_length,
            Setup::Hydrostatic(h) => h.width,
            Setup::Surging(w) => w.tank_length + w.stroke,
            Setup::Wavemaker(w) => w.tank_length + 0.5 * w.stroke,
            Setup::Ripple(r) => r.channel_length,
        }
    }
}

impl SceneFile {
    /// The setup tables present, resolved, in the order of [`SceneError::Setup`]'s message.
    fn setups(&self) -> Vec<Setup> {
        let setups = [
            self.dam_break.clone().map(|t| Setup::DamBreak(t.resolve())),
            self.hydrostatic.clone().map(|t| Setup::Hydrostatic(t.resolve())),
            self.surging.clone().map(Setup::Surging),
            self.wavemaker.clone().map(Setup::Wavemaker),
            self.ripple.clone().map(Setup::Ripple),
        ];
        setups.into_iter().flatten().collect()
    }

    /// The animation tables present, keyed by name.
    fn animation(&self) -> toml::Table {
        let tables =
            [&self.mesh, &self.slices, &self.noise, &self.sampling, &self.filter, &self.scene, &self.looping];
        let mut animation = toml::Table::new();
        for (name, table) in ANIMATION_TABLES.iter().zip(tables) {
            if let Some(t) = table {
                animation.insert((*name).to_string(), toml::Value::Table(t.clone()));
            }
        }
        animation
    }
}
