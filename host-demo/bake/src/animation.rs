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
//! max_weight_bits_x = 14  # cap on the x-weight bits q_x the baker picks, 1..=14 (a study knob)
//! [scene]
//! kind = "ripple"    # "surge" | "ripple" | "whirlpool" (SPEC §7), default "surge"
//! directions = 2     # ripple: D, 1..=8
//! angles_deg = [15.0, -15.0]  # ripple: θ_d, degrees in [-90, 90], one per direction
//! # spiral_a = 0.1171875  # whirlpool: a of r = a e^{bt}, unit-domain length (15/128)
//! # spiral_b = 0.1953125  # whirlpool: b per radian (25/128); a e^{2πb} <= 0.5
//! [loop]             # present: bake a seamless loop (needs sampling.policy = "wrap")
//! overlap_s = 0.5    # cross-fade, s of simulation, > 0 (default 0.5), at most a third of the frames
//! # overlap_frames = 50  # or the cross-fade in stored frames, >= 1 (not with overlap_s)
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
pub use waveslice_core::FramePolicy;
pub use waveslice_core::blob::NoiseFilter;
use waveslice_core::blob::Scene;
use waveslice_core::fixed_point::{Q16_ONE, checked_to_q16};
use waveslice_core::limits::{
    CLOCK_AND_SPEED_LIMIT, COLUMNS_RANGE, DIRECTIONS_RANGE, MAX_COLUMNS, MAX_DIRECTIONS, MAX_FRAMES,
    MAX_NOISE_ROWS, MAX_ROWS, MAX_SLICES, MAX_WEIGHT_BITS, MAX_WINDOW_CELLS, NOISE_ROWS_RANGE, ROWS_RANGE,
    SLICES_RANGE, WEIGHT_BITS_RANGE, WINDOW_CELLS_RANGE,
};
use waveslice_core::{BlobError, Found};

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

/// The cross-fade length of the `[loop]` table when neither key is given, seconds.
pub const DEFAULT_OVERLAP_S: f64 = 0.5;

/// The loop table (`[loop]`): present means "bake a seamless loop" (issue 14).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct LoopSettings {
    /// The cross-fade in seconds of simulation, > 0, at most a third of the frames' span
    /// (checked at bake time, when the frames give `dt`); rounded to whole frames. Default
    /// [`DEFAULT_OVERLAP_S`] when `overlap_frames` is not given either.
    pub overlap_s: Option<f64>,
    /// The cross-fade in stored frames, >= 1, at most a third of the frames; instead of
    /// `overlap_s` (giving both is refused). Signed so that a negative value is refused by
    /// name rather than by the TOML parser.
    pub overlap_frames: Option<i64>,
}

/// The cross-fade length as the file gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Overlap {
    /// Seconds (`loop.overlap_s`, or the default).
    Seconds(f64),
    /// Stored frames (`loop.overlap_frames`).
    Frames(u32),
}

impl Overlap {
    /// The key the value came from (the default counts as `loop.overlap_s`).
    pub const fn key(self) -> &'static str {
        match self {
            Overlap::Seconds(_) => "loop.overlap_s",
            Overlap::Frames(_) => "loop.overlap_frames",
        }
    }

    /// The value as given, in its key's unit.
    pub fn value(self) -> f64 {
        match self {
            Overlap::Seconds(s) => s,
            Overlap::Frames(f) => f64::from(f),
        }
    }
}

impl LoopSettings {
    /// The overlap: `overlap_frames`, else `overlap_s`, else [`DEFAULT_OVERLAP_S`]. Only
    /// meaningful after [`AnimationSettings::validate`] (which refuses both, and values <= 0).
    pub fn overlap(&self) -> Overlap {
        match (self.overlap_frames, self.overlap_s) {
            (Some(frames), _) => Overlap::Frames(u32::try_from(frames).unwrap_or(0)),
            (None, Some(seconds)) => Overlap::Seconds(seconds),
            (None, None) => Overlap::Seconds(DEFAULT_OVERLAP_S),
        }
    }

    fn validate(&self, policy: FramePolicy) -> Result<(), AnimationError> {
        if self.overlap_s.is_some() && self.overlap_frames.is_some() {
            return Err(AnimationError::Exclusive { key: "loop.overlap_s", other: "loop.overlap_frames" });
        }
        if let Some(s) = self.overlap_s {
            check("loop.overlap_s", s, s > 0.0, "> 0 s, at most a third of the frames' span")?;
        }
        if let Some(f) = self.overlap_frames
            && !(1..=i64::from(MAX_FRAMES / 3)).contains(&f)
        {
            let allowed = format!("1..={} frames, at most a third of the frames", MAX_FRAMES / 3);
            return Err(AnimationError::IntegerOutOfRange { key: "loop.overlap_frames", value: f, allowed });
        }
        if policy != FramePolicy::Wrap {
            return Err(AnimationError::LoopNeedsWrap { policy: policy.name() });
        }
        Ok(())
    }
}

/// Which flow the blob animates (SPEC §7), named as the core's [`Scene::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SceneKind {
    /// Straight slices along x (Algorithm 2a), the default.
    #[default]
    Surge,
    /// D rotated surging reconstructions, averaged (Algorithm 2b).
    Ripple,
    /// Log-spiral slices.
    Whirlpool,
}

impl SceneKind {
    /// Every kind.
    pub const ALL: [SceneKind; 3] = [SceneKind::Surge, SceneKind::Ripple, SceneKind::Whirlpool];

    /// The kind's name in animation files (`"surge"`, `"ripple"`, `"whirlpool"`).
    pub const fn name(self) -> &'static str {
        match self {
            SceneKind::Surge => "surge",
            SceneKind::Ripple => "ripple",
            SceneKind::Whirlpool => "whirlpool",
        }
    }
}

/// The ripple's angles as given: up to [`MAX_DIRECTIONS`] values kept, and how many the
/// file listed (a longer list is refused by [`AnimationSettings::validate`], which needs
/// its length). A fixed array, so that the settings stay `Copy`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleList {
    values: [f64; MAX_DIRECTIONS],
    given: usize,
}

impl AngleList {
    /// A list of `angles` (at most [`MAX_DIRECTIONS`] are kept; [`Self::len`] counts all).
    pub fn new(angles: &[f64]) -> AngleList {
        let mut values = [0.0; MAX_DIRECTIONS];
        for (slot, &a) in values.iter_mut().zip(angles) {
            *slot = a;
        }
        AngleList { values, given: angles.len() }
    }

    /// How many angles the file listed.
    pub fn len(&self) -> usize {
        self.given
    }

    /// Whether the file listed none.
    pub fn is_empty(&self) -> bool {
        self.given == 0
    }

    /// The angles kept (the first [`MAX_DIRECTIONS`] listed).
    pub fn as_slice(&self) -> &[f64] {
        self.values.get(..self.given.min(MAX_DIRECTIONS)).unwrap_or(&[])
    }
}

impl<'de> Deserialize<'de> for AngleList {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = AngleList;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an array of angles in degrees")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<AngleList, A::Error> {
                let mut list = AngleList::new(&[]);
                while let Some(a) = seq.next_element::<f64>()? {
                    if let Some(slot) = list.values.get_mut(list.given) {
                        *slot = a;
                    }
                    list.given += 1;
                }
                Ok(list)
            }
        }
        deserializer.deserialize_seq(Visitor)
    }
}

/// The ripple's default directions (the paper's Table 4 ripple column: two directions about
/// 30° apart).
pub const DEFAULT_DIRECTIONS: u32 = 2;
/// The ripple's default angles, degrees.
pub const DEFAULT_ANGLES_DEG: [f64; 2] = [15.0, -15.0];
/// The whirlpool's default a, unit-domain length: the paper's 15 Δx on a 128-cell unit domain.
pub const DEFAULT_SPIRAL_A: f64 = 15.0 / 128.0;
/// The whirlpool's default b per radian: the paper's 25 Δz on a 128-cell unit domain.
pub const DEFAULT_SPIRAL_B: f64 = 25.0 / 128.0;

/// The scene table (SPEC §7). Keys of the other kinds are refused by
/// [`AnimationSettings::validate`], so a value given is a value used.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SceneSettings {
    /// `"surge"` (default), `"ripple"` or `"whirlpool"`.
    pub kind: SceneKind,
    /// Ripple: D, 1..=[`MAX_DIRECTIONS`]; default [`DEFAULT_DIRECTIONS`].
    pub directions: Option<u32>,
    /// Ripple: θ_d in degrees, `[-90, 90]`, one per direction; default
    /// [`DEFAULT_ANGLES_DEG`]. Positive θ turns the local x axis from +x towards +z.
    pub angles_deg: Option<AngleList>,
    /// Whirlpool: a of `r = a e^{bt}`, unit-domain length in `(0, 0.5)`; default
    /// [`DEFAULT_SPIRAL_A`].
    pub spiral_a: Option<f64>,
    /// Whirlpool: b per radian, `(0, 1]` with `a e^{2πb} <= 0.5`; default [`DEFAULT_SPIRAL_B`].
    pub spiral_b: Option<f64>,
}

impl SceneSettings {
    /// D for a ripple (the value given or the default), 1 otherwise.
    pub fn directions(&self) -> u32 {
        match self.kind {
            SceneKind::Ripple => self.directions.unwrap_or(DEFAULT_DIRECTIONS),
            _ => 1,
        }
    }

    /// The ripple's angles (given or default); empty for other kinds.
    pub fn angles_deg(&self) -> AngleList {
        match self.kind {
            SceneKind::Ripple => self.angles_deg.unwrap_or(AngleList::new(&DEFAULT_ANGLES_DEG)),
            _ => AngleList::new(&[]),
        }
    }

    /// The whirlpool's a (given or default).
    pub fn spiral_a(&self) -> f64 {
        self.spiral_a.unwrap_or(DEFAULT_SPIRAL_A)
    }

    /// The whirlpool's b (given or default).
    pub fn spiral_b(&self) -> f64 {
        self.spiral_b.unwrap_or(DEFAULT_SPIRAL_B)
    }

    /// The core's scene for these settings (ranges are checked by
    /// [`AnimationSettings::validate`]; a direction count past [`MAX_DIRECTIONS`] is clamped
    /// here and refused there).
    pub fn scene(&self) -> Scene {
        match self.kind {
            SceneKind::Surge => Scene::Surge,
            SceneKind::Ripple => {
                let mut angles_deg = [0.0; MAX_DIRECTIONS];
                for (slot, &a) in angles_deg.iter_mut().zip(self.angles_deg().as_slice()) {
                    *slot = a;
                }
                let directions = self.directions().min(MAX_DIRECTIONS as u32) as u8;
                Scene::Ripple { directions, angles_deg }
            }
            SceneKind::Whirlpool => Scene::Whirlpool { spiral_a: self.spiral_a(), spiral_b: self.spiral_b() },
        }
    }

    /// Noise tables the blob holds: D for a ripple, otherwise 1.
    pub fn noise_tables(&self) -> u32 {
        self.directions()
    }

    /// Checks the keys against the kind and their ranges; `length_ratio` is `Lz / Lx` when
    /// known (then the ripple's cover condition is checked too).
    fn validate(&self, length_ratio: Option<f64>) -> Result<(), AnimationError> {
        let kind = self.kind;
        let foreign = |key: &'static str, owner: SceneKind| {
            Err(AnimationError::NotForKind { key, owner: owner.name(), kind: kind.name() })
        };
        if kind != SceneKind::Ripple {
            if self.directions.is_some() {
                return foreign("scene.directions", SceneKind::Ripple);
            }
            if self.angles_deg.is_some() {
                return foreign("scene.angles_deg", SceneKind::Ripple);
            }
        }
        if kind != SceneKind::Whirlpool {
            if self.spiral_a.is_some() {
                return foreign("scene.spiral_a", SceneKind::Whirlpool);
            }
            if self.spiral_b.is_some() {
                return foreign("scene.spiral_b", SceneKind::Whirlpool);
            }
        }
        match kind {
            SceneKind::Surge => Ok(()),
            SceneKind::Ripple => {
                let d = self.directions();
                check_count("scene.directions", d, MAX_DIRECTIONS as u16, DIRECTIONS_RANGE)?;
                let angles = self.angles_deg();
                if angles.len() != d as usize {
                    return Err(AnimationError::OutOfRange {
                        key: "scene.angles_deg",
                        value: angles.len() as f64,
                        allowed: format!("one angle per direction: {d} (scene.directions) angles"),
                    });
                }
                for &a in angles.as_slice() {
                    check("scene.angles_deg", a, (-90.0..=90.0).contains(&a), "[-90, 90] degrees")?;
                }
                match length_ratio {
                    Some(ratio) => self.scene().validate(1.0, ratio).map_err(scene_error),
                    None => Ok(()),
                }
            }
            // The unit domain does not depend on the lengths: the core's check applies now.
            SceneKind::Whirlpool => self.scene().validate(1.0, 1.0).map_err(scene_error),
        }
    }
}

/// The core's refusal of a scene, as an animation setting out of range (`scene.<field>`).
fn scene_error(error: BlobError) -> AnimationError {
    match error {
        BlobError::OutOfRange { field, found, allowed } => {
            let key = match field {
                "directions" => "scene.directions",
                "angles_deg" => "scene.angles_deg",
                "spiral_a" => "scene.spiral_a",
                "spiral_b" => "scene.spiral_b",
                "length_z" => "mesh.length_z",
                _ => "scene",
            };
            let value = match found {
                Found::Int(v) => v as f64,
                Found::Float(v) => v,
            };
            AnimationError::OutOfRange { key, value, allowed: allowed.to_string() }
        }
        other => AnimationError::OutOfRange { key: "scene", value: f64::NAN, allowed: other.to_string() },
    }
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
    /// An integer value outside its range, kept exact (an `f64` would print
    /// 9223372036854775807 as 9223372036854775808).
    IntegerOutOfRange {
        /// `table.key`.
        key: &'static str,
        /// The value as given.
        value: i64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// Two keys that say the same thing in different units; give one.
    Exclusive {
        /// `table.key`.
        key: &'static str,
        /// The other `table.key`.
        other: &'static str,
    },
    /// `[loop]` with a frame policy other than wrap.
    LoopNeedsWrap {
        /// The policy's name in the file (`"clamp"`).
        policy: &'static str,
    },
    /// A `[scene]` key of another kind (say `spiral_a` with `kind = "ripple"`).
    NotForKind {
        /// `scene.key`.
        key: &'static str,
        /// The kind the key belongs to.
        owner: &'static str,
        /// The kind the file names.
        kind: &'static str,
    },
}

impl fmt::Display for AnimationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnimationError::Parse { origin, message } => write!(f, "{origin}: {message}"),
            // `Found` prints 1e300 as written, not as 301 digits.
            AnimationError::OutOfRange { key, value, allowed } => {
                let value = Found::Float(*value);
                write!(f, "animation setting {key} = {value} is out of range (allowed: {allowed})")
            }
            AnimationError::IntegerOutOfRange { key, value, allowed } => {
                write!(f, "animation setting {key} = {value} is out of range (allowed: {allowed})")
            }
            AnimationError::Exclusive { key, other } => {
                write!(f, "animation settings {key} and {other} are both given (allowed: one of them)")
            }
            AnimationError::LoopNeedsWrap { policy } => write!(
                f,
                "animation table [loop] with sampling.policy = \"{policy}\" (allowed: only with policy = \"wrap\"; \
                 a clamped animation stops at its last frame and never shows the loop's seam)"
            ),
            AnimationError::NotForKind { key, owner, kind } => write!(
                f,
                "animation setting {key} is a {owner} setting but scene.kind = \"{kind}\" (allowed: only with kind = \"{owner}\")"
            ),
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
                Err(AnimationError::OutOfRange { key: k, .. }) => assert_eq!(k, key, "{text}"),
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
                Err(AnimationError::OutOfRange { key: k, allowed, .. }) => {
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
