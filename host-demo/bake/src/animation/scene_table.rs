//! `[scene]`: which flow the blob animates (SPEC §7) and each kind's own keys.

use super::*;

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
    pub(super) fn validate(&self, length_ratio: Option<f64>) -> Result<(), AnimationError> {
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
                    let allowed = format!("one angle per direction: {d} (scene.directions) angles");
                    return Err(RangeError::new("scene.angles_deg", angles.len(), allowed).into());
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
            RangeError::new(key, found, allowed).into()
        }
        other => RangeError::new("scene", f64::NAN, other.to_string()).into(),
    }
}
