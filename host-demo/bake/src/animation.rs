//! The animation settings file (TOML), shared by the external-frames bake and scene files.
//!
//! ```toml
//! [mesh]
//! columns = 128      # N, cells along x, 1..=4096
//! rows = 128         # M, cells along z, 1..=4096
//! length_z = 4.0     # m, transverse extent, > 0 (default: the frames' length_x)
//! [slices]
//! count = 256        # K real slices, 1..=8192
//! inserted = true    # an extra slice between neighbours (Fig. 7), with its own frame
//! [noise]
//! rows = 16          # T, noise rows (time), 1..=4096
//! beta = 2.0         # fBm exponent, 0..=6 (0 is white noise)
//! gamma = 2.0        # spectral exponent of the 2D power spectrum, 0..=6 (default: beta)
//! cutoff = 128.0     # c, with fc = c / K cycles per sample, > 0
//! filter = "lpf"     # "lpf" | "hpf" | "none"
//! seed = 1           # white-noise seed (SplitMix64)
//! [sampling]
//! fluctuation = 0.3  # F, 0..=1 and F·max|N| <= 1 (constraint 6)
//! speed = 400.0      # A, stored frames per noise row, > 0 (default: 4 s of simulation per row, 4 / dt)
//! policy = "clamp"   # "clamp" | "wrap" past the last frame
//! [filter]
//! sigma = 2.0        # Gaussian σ, cells, > 0
//! window_x = 3.0     # full window width along x, cells, 1..=64
//! window_z = 2.0     # full window width along z, cells, 1..=64
//! ```
//!
//! Every key is optional and has the paper's default (SPEC, Table 4 surging column). Unknown
//! keys are errors. Fixed-point settings are rounded to the blob's grids: F to 1/16384,
//! A, σ and the windows to 1/65536.
//!
//! The count and window ranges are the core's ([`waveslice_core::limits`]); the checks here
//! and their error texts use those constants, so a file this accepts the core accepts too.

use std::fmt;

use serde::Deserialize;
// The animation file names these by the core's names ("clamp", "lpf", …): one set of enums.
pub use waveslice_core::FramePolicy;
pub use waveslice_core::blob::NoiseFilter;
use waveslice_core::limits::{
    CLOCK_AND_SPEED_LIMIT, COLUMNS_RANGE, MAX_COLUMNS, MAX_NOISE_ROWS, MAX_ROWS, MAX_SLICES,
    MAX_WINDOW_CELLS, NOISE_ROWS_RANGE, ROWS_RANGE, SLICES_RANGE, WINDOW_CELLS_RANGE,
};

/// The mesh table.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshSettings {
    /// N, default 128.
    pub columns: u32,
    /// M, default 128.
    pub rows: u32,
    /// m; `None` means the frames' length_x (a square domain).
    pub length_z: Option<f64>,
}

/// The slices table.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SliceSettings {
    /// K, default 256.
    pub count: u32,
    /// Inserted slices, default true.
    pub inserted: bool,
}

/// The noise table.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseSettings {
    /// T, default 16.
    pub rows: u32,
    /// β, default 2.0.
    pub beta: f64,
    /// γ, default β.
    pub gamma: Option<f64>,
    /// c, default 128.
    pub cutoff: f64,
    /// Default low-pass.
    pub filter: NoiseFilter,
    /// Default 1.
    pub seed: u64,
}

/// The sampling table.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SamplingSettings {
    /// F, default 0.3.
    pub fluctuation: f64,
    /// A in frames per noise row; `None` means 4 s of simulation per row (`4 / dt`).
    pub speed: Option<f64>,
    /// Default clamp.
    pub policy: FramePolicy,
}

/// The filter table.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FilterSettings {
    /// σ in cells, default 2.0.
    pub sigma: f64,
    /// Full x window in cells, default 3.0.
    pub window_x: f64,
    /// Full z window in cells, default 2.0.
    pub window_z: f64,
}

/// The whole animation file.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct AnimationSettings {
    /// `[mesh]`.
    pub mesh: MeshSettings,
    /// `[slices]`.
    pub slices: SliceSettings,
    /// `[noise]`.
    pub noise: NoiseSettings,
    /// `[sampling]`.
    pub sampling: SamplingSettings,
    /// `[filter]`.
    pub filter: FilterSettings,
}

impl Default for MeshSettings {
    fn default() -> Self {
        MeshSettings { columns: 128, rows: 128, length_z: None }
    }
}
impl Default for SliceSettings {
    fn default() -> Self {
        SliceSettings { count: 256, inserted: true }
    }
}
impl Default for NoiseSettings {
    fn default() -> Self {
        NoiseSettings {
            rows: 16,
            beta: 2.0,
            gamma: None,
            cutoff: 128.0,
            filter: NoiseFilter::LowPass,
            seed: 1,
        }
    }
}
impl Default for SamplingSettings {
    fn default() -> Self {
        SamplingSettings { fluctuation: 0.3, speed: None, policy: FramePolicy::Clamp }
    }
}
impl Default for FilterSettings {
    fn default() -> Self {
        FilterSettings { sigma: 2.0, window_x: 3.0, window_z: 2.0 }
    }
}

/// An animation setting out of range, or a file that does not parse.
#[derive(Debug, Clone, PartialEq)]
pub enum AnimationError {
    /// TOML syntax, an unknown key or a wrongly typed value (the message names it and the line).
    Parse {
        /// Where the settings came from.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// A value outside its range.
    OutOfRange {
        /// `table.key`.
        key: &'static str,
        /// The value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
}

impl fmt::Display for AnimationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnimationError::Parse { origin, message } => write!(f, "{origin}: {message}"),
            AnimationError::OutOfRange { key, value, allowed } => {
                write!(f, "animation setting {key} = {value} is out of range (allowed: {allowed})")
            }
        }
    }
}

impl std::error::Error for AnimationError {}

fn check(key: &'static str, value: f64, ok: bool, allowed: &str) -> Result<(), AnimationError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(AnimationError::OutOfRange { key, value, allowed: allowed.to_string() })
    }
}

/// `1 <= value <= max`, for the counts the core bounds.
fn check_count(key: &'static str, value: u32, max: u16, allowed: &str) -> Result<(), AnimationError> {
    check(key, value as f64, (1..=max as u32).contains(&value), allowed)
}

impl AnimationSettings {
    /// Parses an animation file's text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, AnimationError> {
        let settings: AnimationSettings = toml::from_str(text)
            .map_err(|e| AnimationError::Parse { origin: origin.to_string(), message: e.to_string() })?;
        settings.validate()?;
        Ok(settings)
    }

    /// Parses the animation tables of a scene file (already split from its other tables).
    pub fn from_table(table: toml::Table, origin: &str) -> Result<Self, AnimationError> {
        let settings: AnimationSettings = table.try_into().map_err(|e: toml::de::Error| {
            AnimationError::Parse { origin: origin.to_string(), message: e.to_string() }
        })?;
        settings.validate()?;
        Ok(settings)
    }

    /// γ: the explicit value or β (SPEC §4).
    pub fn gamma(&self) -> f64 {
        self.noise.gamma.unwrap_or(self.noise.beta)
    }

    /// A in frames per noise row for frames `dt` seconds apart.
    pub fn speed(&self, dt: f64) -> f64 {
        self.sampling.speed.unwrap_or(4.0 / dt)
    }

    /// Checks every range that does not depend on the frames.
    pub fn validate(&self) -> Result<(), AnimationError> {
        let m = &self.mesh;
        check_count("mesh.columns", m.columns, MAX_COLUMNS, COLUMNS_RANGE)?;
        check_count("mesh.rows", m.rows, MAX_ROWS, ROWS_RANGE)?;
        if let Some(lz) = m.length_z {
            check("mesh.length_z", lz, lz > 0.0, "> 0 m")?;
        }
        let k = self.slices.count;
        check_count("slices.count", k, MAX_SLICES, SLICES_RANGE)?;
        let n = &self.noise;
        check_count("noise.rows", n.rows, MAX_NOISE_ROWS, NOISE_ROWS_RANGE)?;
        check("noise.beta", n.beta, (0.0..=6.0).contains(&n.beta), "0..=6")?;
        let gamma = self.gamma();
        check("noise.gamma", gamma, (0.0..=6.0).contains(&gamma), "0..=6")?;
        check("noise.cutoff", n.cutoff, n.cutoff > 0.0, "> 0 (fc = cutoff / K)")?;
        let s = &self.sampling;
        check("sampling.fluctuation", s.fluctuation, (0.0..=1.0).contains(&s.fluctuation), "0..=1")?;
        // A, σ and the clock are U16F16 in the blob.
        let q16_limit = CLOCK_AND_SPEED_LIMIT as f64;
        if let Some(a) = s.speed {
            let allowed = format!("> 0 and < {CLOCK_AND_SPEED_LIMIT} frames per noise row");
            check("sampling.speed", a, a > 0.0 && a < q16_limit, &allowed)?;
        }
        let f = &self.filter;
        check("filter.sigma", f.sigma, f.sigma > 0.0 && f.sigma < q16_limit, "> 0 cells")?;
        let windows = 1.0..=MAX_WINDOW_CELLS as f64;
        check("filter.window_x", f.window_x, windows.contains(&f.window_x), WINDOW_CELLS_RANGE)?;
        check("filter.window_z", f.window_z, windows.contains(&f.window_z), WINDOW_CELLS_RANGE)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_file_gives_the_paper_defaults() {
        let s = AnimationSettings::from_toml_str("", "test").unwrap();
        assert_eq!((s.mesh.columns, s.mesh.rows, s.slices.count), (128, 128, 256));
        assert_eq!((s.noise.rows, s.noise.beta, s.gamma(), s.noise.cutoff), (16, 2.0, 2.0, 128.0));
        assert_eq!(s.sampling.fluctuation, 0.3);
        assert_eq!(s.speed(0.001), 4000.0);
        assert_eq!((s.filter.sigma, s.filter.window_x, s.filter.window_z), (2.0, 3.0, 2.0));
    }

    #[test]
    fn each_out_of_range_setting_is_named() {
        let cases = [
            ("[sampling]\nfluctuation = -0.1", "sampling.fluctuation"),
            ("[sampling]\nfluctuation = 1.5", "sampling.fluctuation"),
            ("[slices]\ncount = 0", "slices.count"),
            ("[filter]\nsigma = 0.0", "filter.sigma"),
            ("[filter]\nsigma = -1.0", "filter.sigma"),
            ("[filter]\nwindow_x = 0.5", "filter.window_x"),
            ("[filter]\nwindow_z = 0.9", "filter.window_z"),
            ("[sampling]\nspeed = 0.0", "sampling.speed"),
            ("[noise]\nbeta = nan", "noise.beta"),
            ("[mesh]\ncolumns = 0", "mesh.columns"),
        ];
        for (text, key) in cases {
            match AnimationSettings::from_toml_str(text, "test") {
                Err(AnimationError::OutOfRange { key: k, .. }) => assert_eq!(k, key, "{text}"),
                other => panic!("{text}: expected an out-of-range error for {key}, got {other:?}"),
            }
        }
    }

    #[test]
    fn the_file_accepts_exactly_the_core_names() {
        for filter in NoiseFilter::ALL {
            let text = format!("[noise]\nfilter = \"{}\"", filter.name());
            assert_eq!(AnimationSettings::from_toml_str(&text, "test").unwrap().noise.filter, filter);
        }
        for policy in FramePolicy::ALL {
            let text = format!("[sampling]\npolicy = \"{}\"", policy.name());
            assert_eq!(AnimationSettings::from_toml_str(&text, "test").unwrap().sampling.policy, policy);
        }
        let err =
            AnimationSettings::from_toml_str("[sampling]\npolicy = \"Clamp\"", "anim.toml").unwrap_err();
        assert!(err.to_string().contains("expected `clamp` or `wrap`"), "{err}");
        let err = AnimationSettings::from_toml_str("[noise]\nfilter = \"band\"", "anim.toml").unwrap_err();
        assert!(err.to_string().contains("expected one of `lpf`, `hpf`, `none`"), "{err}");
    }

    #[test]
    fn unknown_keys_and_bad_enums_are_parse_errors_naming_the_key() {
        let err = AnimationSettings::from_toml_str("[sampling]\nfluctuaton = 0.3", "anim.toml").unwrap_err();
        assert!(err.to_string().contains("fluctuaton"), "{err}");
        let err =
            AnimationSettings::from_toml_str("[noise]\nfilter = \"bandpass\"", "anim.toml").unwrap_err();
        assert!(err.to_string().contains("bandpass") || err.to_string().contains("filter"), "{err}");
    }
}
