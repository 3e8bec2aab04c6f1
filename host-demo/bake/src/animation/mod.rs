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
//! speed = 400.0      # A, stored frames per noise row, > 0 and < 65536 (Q16.16; default: 4 s of simulation per row, 4 / dt)
//! policy = "clamp"   # "clamp" | "wrap" past the last frame
//! [filter]
//! sigma = 2.0        # Gaussian σ, cells, > 0 and < 65536 (Q16.16)
//! window_x = 3.0     # full window width along x, cells, 1..=64
//! window_z = 2.0     # full window width along z, cells, 1..=64
//! max_weight_bits_x = 14  # cap on the x-weight bits q_x the baker picks, 1..=14 (a study knob)
//! [scene]
//! kind = "ripple"    # "surge" | "ripple" | "whirlpool" (SPEC §7), default "surge"
//! directions = 2     # ripple: D, 1..=8
//! angles_deg = [15.0, -15.0]  # ripple: θ_d, degrees in [-90, 90], one per direction
//! # spiral_a = 0.1171875  # whirlpool: a of r = a e^{bt}, unit-domain length (15/128)
//! # spiral_b = 0.1953125  # whirlpool: b per radian (25/128); a e^{2πb} <= 0.5
//! [loop]             # present: bake a seamless loop (needs sampling.policy = "wrap")
//! overlap_s = 0.5    # cross-fade, s of simulation, > 0 (default 0.5), at most a third of the frames
//! # overlap_frames = 50  # or the cross-fade in stored frames, >= 1 (default: none; not with overlap_s)
//! ```
//!
//! `[loop]` is off when the table is absent. With it the baker ([`crate::looping`]) chooses
//! the loop's end frame E among the last third of the frames, the one whose continuation
//! `E, E+1, …` is closest to the first frames `0, 1, …` over the overlap, stores E frames,
//! and cross-fades the first `overlap` of them from the continuation into the start, so that
//! with `policy = "wrap"` the last stored frame runs into the first without a jump. The
//! overlap is refused when it is 0 or negative (here), when it rounds to no frame or is longer
//! than a third of the frames, and for fewer than [`crate::looping::MIN_LOOP_FRAMES`] frames
//! (at bake time, [`crate::looping::LoopError`]); `[loop]` with `policy = "clamp"` is refused
//! here, since a clamped animation never reaches the seam (`docs/decisions.md`, "Seamless
//! loops").
//!
//! Every key is optional and has the paper's default (SPEC, Table 4 surging column). Unknown
//! keys are errors, and so are the ripple keys (`directions`, `angles_deg`) with another
//! kind, and the whirlpool keys (`spiral_a`, `spiral_b`) with another kind. A ripple's
//! angles must leave an output domain of at least half the local grid
//! ([`waveslice_core::blob::ripple_scale`] >= 0.5): checked here when `mesh.length_z` is
//! unset (a square domain), otherwise at bake time, when the frames give `length_x`. Fixed-point settings are rounded to the blob's grids: F to 1/16384,
//! A, σ and the windows to 1/65536.
//!
//! The count and window ranges are the core's ([`waveslice_core::limits`]); the checks here
//! and their error texts use those constants, so a file this accepts the core accepts too.

use std::fmt;

use serde::Deserialize;

/// The largest animation file, bytes (1 MiB; every key fits in a few hundred). A larger
/// file, or one that is not a regular file once links are followed, is refused before it is
/// read ([`waveslice_files::read_regular_text`]).
pub const MAX_ANIMATION_FILE_BYTES: u64 = 1 << 20;
// The animation file names these by the core's names ("clamp", "lpf", …): one set of enums.
use waveslice_core::BlobError;
pub use waveslice_core::FramePolicy;
pub use waveslice_core::blob::NoiseFilter;
use waveslice_core::blob::Scene;
use waveslice_core::fixed_point::{Q16_ONE, checked_to_q16};
use waveslice_core::limits::{
    CLOCK_AND_SPEED_LIMIT, COLUMNS_RANGE, DIRECTIONS_RANGE, MAX_COLUMNS, MAX_DIRECTIONS, MAX_FRAMES,
    MAX_NOISE_ROWS, MAX_ROWS, MAX_SLICES, MAX_WEIGHT_BITS, MAX_WINDOW_CELLS, NOISE_ROWS_RANGE, ROWS_RANGE,
    SLICES_RANGE, WEIGHT_BITS_RANGE, WINDOW_CELLS_RANGE,
};
use waveslice_range::RangeError;

mod error;
mod loop_table;
mod scene_table;

pub use error::AnimationError;
use error::{check, check_count};
pub use loop_table::{DEFAULT_OVERLAP_S, LoopSettings, Overlap};
pub use scene_table::{
    AngleList, DEFAULT_ANGLES_DEG, DEFAULT_DIRECTIONS, DEFAULT_SPIRAL_A, DEFAULT_SPIRAL_B, SceneKind,
    SceneSettings,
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
    /// Largest x-weight bits `q_x` the baker may pick, 1..=14, default 14 (the format's cap,
    /// [`MAX_WEIGHT_BITS`]): the baker takes the largest `q_x` up to this that no column's
    /// weight sum overflows. Lower it only to measure what precision costs (the benches' chart);
    /// the z-weight bits are the core's choice, not a bake setting.
    pub max_weight_bits_x: u32,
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
    /// `[scene]`.
    pub scene: SceneSettings,
    /// `[loop]`: `None` (no table) bakes the frames as they are.
    #[serde(rename = "loop")]
    pub looping: Option<LoopSettings>,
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
        FilterSettings { sigma: 2.0, window_x: 3.0, window_z: 2.0, max_weight_bits_x: MAX_WEIGHT_BITS }
    }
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
        // A, σ and the windows are U16F16 in the blob: checked as rounded there, so that a value
        // just below the limit cannot round up to a saturated one, nor a tiny one down to 0.
        let q16_positive = |v: f64| checked_to_q16(v).is_some_and(|q| q >= 1);
        if let Some(a) = s.speed {
            let allowed = format!(">= 1/65536 and < {CLOCK_AND_SPEED_LIMIT} frames per noise row (Q16.16)");
            check("sampling.speed", a, q16_positive(a), &allowed)?;
        }
        let f = &self.filter;
        let sigma_allowed = format!(">= 1/65536 and < {CLOCK_AND_SPEED_LIMIT} cells (Q16.16)");
        check("filter.sigma", f.sigma, q16_positive(f.sigma), &sigma_allowed)?;
        let windows = Q16_ONE..=MAX_WINDOW_CELLS * Q16_ONE;
        let window = |w: f64| checked_to_q16(w).is_some_and(|q| windows.contains(&q));
        check("filter.window_x", f.window_x, window(f.window_x), WINDOW_CELLS_RANGE)?;
        check("filter.window_z", f.window_z, window(f.window_z), WINDOW_CELLS_RANGE)?;
        let bits = f.max_weight_bits_x;
        check(
            "filter.max_weight_bits_x",
            bits as f64,
            (1..=MAX_WEIGHT_BITS).contains(&bits),
            WEIGHT_BITS_RANGE,
        )?;
        if let Some(looping) = &self.looping {
            looping.validate(s.policy)?;
        }
        // Lz / Lx is known without the frames only for a square domain (length_z unset).
        let ratio = if m.length_z.is_none() { Some(1.0) } else { None };
        self.scene.validate(ratio)
    }

    /// Checks the scene against the domain's lengths once the frames give `length_x`:
    /// the core's [`Scene::validate`] with the local grid's lengths (the core's error).
    pub fn validate_scene_lengths(&self, length_x: f64, length_z: f64) -> Result<(), BlobError> {
        self.scene.scene().validate(length_x, length_z)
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
        assert_eq!(s.filter.max_weight_bits_x, 14);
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
            ("[filter]\nmax_weight_bits_x = 0", "filter.max_weight_bits_x"),
            ("[filter]\nmax_weight_bits_x = 15", "filter.max_weight_bits_x"),
            ("[sampling]\nspeed = 0.0", "sampling.speed"),
            ("[noise]\nbeta = nan", "noise.beta"),
            ("[mesh]\ncolumns = 0", "mesh.columns"),
        ];
        for (text, key) in cases {
            match AnimationSettings::from_toml_str(text, "test") {
                Err(AnimationError::OutOfRange(RangeError { key: k, .. })) => assert_eq!(k, key, "{text}"),
                other => panic!("{text}: expected an out-of-range error for {key}, got {other:?}"),
            }
        }
    }

    #[test]
    fn scene_settings_out_of_range_are_named() {
        let cases = [
            ("kind = \"ripple\"\ndirections = 0\nangles_deg = []", "scene.directions"),
            (
                "kind = \"ripple\"\ndirections = 9\nangles_deg = [0, 0, 0, 0, 0, 0, 0, 0, 0]",
                "scene.directions",
            ),
            ("kind = \"ripple\"\ndirections = 3", "scene.angles_deg"),
            ("kind = \"ripple\"\nangles_deg = [15.0]", "scene.angles_deg"),
            ("kind = \"ripple\"\nangles_deg = [15.0, 90.5]", "scene.angles_deg"),
            ("kind = \"ripple\"\nangles_deg = [15.0, nan]", "scene.angles_deg"),
            ("kind = \"whirlpool\"\nspiral_a = 0.0", "scene.spiral_a"),
            ("kind = \"whirlpool\"\nspiral_a = 0.5", "scene.spiral_a"),
            ("kind = \"whirlpool\"\nspiral_b = 0.0", "scene.spiral_b"),
            // a e^(2πb) = 0.117 · e^(3.14) = 2.7 leaves the domain.
            ("kind = \"whirlpool\"\nspiral_b = 0.5", "scene.spiral_b"),
        ];
        for (text, key) in cases {
            let text = format!("[scene]\n{text}");
            match AnimationSettings::from_toml_str(&text, "test") {
                Err(AnimationError::OutOfRange(RangeError { key: k, allowed, .. })) => {
                    assert_eq!(k, key, "{text}");
                    assert!(!allowed.is_empty());
                }
                other => panic!("{text}: expected an out-of-range error for {key}, got {other:?}"),
            }
        }
    }

    #[test]
    fn the_cover_condition_waits_for_the_frames_when_length_z_is_set() {
        // On a square domain every angle leaves s >= 1/√2 (45°: 1 / (cos 45° + sin 45°)).
        let ok = "[scene]\nkind = \"ripple\"\ndirections = 1\nangles_deg = [45.0]";
        assert!(AnimationSettings::from_toml_str(ok, "test").is_ok());
        // 90° with Lz = Lx / 4 leaves s = 1/4: the ratio is unknown until the frames give Lx,
        // so this passes here and the baker refuses it.
        let later = "[mesh]\nlength_z = 1.0\n[scene]\nkind = \"ripple\"\ndirections = 1\nangles_deg = [90.0]";
        assert!(AnimationSettings::from_toml_str(later, "test").is_ok());
        assert!(
            AnimationSettings::from_toml_str(later, "test")
                .unwrap()
                .validate_scene_lengths(4.0, 1.0)
                .is_err()
        );
    }

    #[test]
    fn scene_keys_of_another_kind_are_refused() {
        let cases = [
            ("kind = \"whirlpool\"\ndirections = 2", "scene.directions"),
            ("kind = \"whirlpool\"\nangles_deg = [15.0, -15.0]", "scene.angles_deg"),
            ("kind = \"ripple\"\nspiral_a = 0.1", "scene.spiral_a"),
            ("spiral_b = 0.1", "scene.spiral_b"),
            ("directions = 1", "scene.directions"),
        ];
        for (text, key) in cases {
            let text = format!("[scene]\n{text}");
            match AnimationSettings::from_toml_str(&text, "test") {
                Err(e @ AnimationError::NotForKind { key: k, .. }) => {
                    assert_eq!(k, key, "{text}");
                    assert!(e.to_string().contains(key), "{e}");
                }
                other => panic!("{text}: expected {key} refused for its kind, got {other:?}"),
            }
        }
        let err = AnimationSettings::from_toml_str("[scene]\nkind = \"spiral\"", "anim.toml").unwrap_err();
        assert!(err.to_string().contains("`surge`, `ripple`, `whirlpool`"), "{err}");
        let err = AnimationSettings::from_toml_str("[scene]\nangle = 3", "anim.toml").unwrap_err();
        assert!(err.to_string().contains("angle"), "{err}");
    }

    #[test]
    fn scene_defaults_are_the_papers() {
        let s = AnimationSettings::from_toml_str("", "test").unwrap();
        assert_eq!(s.scene.scene(), Scene::Surge);
        let ripple = AnimationSettings::from_toml_str("[scene]\nkind = \"ripple\"", "test").unwrap();
        assert_eq!(ripple.scene.scene().angles_deg(), &DEFAULT_ANGLES_DEG);
        let whirlpool = AnimationSettings::from_toml_str("[scene]\nkind = \"whirlpool\"", "test").unwrap();
        assert_eq!(
            whirlpool.scene.scene(),
            Scene::Whirlpool { spiral_a: 15.0 / 128.0, spiral_b: 25.0 / 128.0 }
        );
        for kind in SceneKind::ALL {
            let text = format!("[scene]\nkind = \"{}\"", kind.name());
            let s = AnimationSettings::from_toml_str(&text, "test").unwrap();
            assert_eq!(s.scene.kind, kind);
            assert_eq!(s.scene.scene().name(), kind.name());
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
