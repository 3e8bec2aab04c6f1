//! The scene a blob animates (SPEC §7) and its block in the format.
//!
//! The header's field at offset 94 holds the scene kind. A surging blob (kind 0) has no scene
//! block; a ripple or whirlpool blob has a fixed [`SCENE_BLOCK_LEN`]-byte block after the
//! header:
//!
//! | offset | type | field | meaning |
//! |---|---|---|---|
//! | 128 | `u16` | `directions` | ripple: D, 1..=[`MAX_DIRECTIONS`]; whirlpool: 1 |
//! | 130 | `u16` | reserved | 0 |
//! | 132 | `u32` | reserved | 0 |
//! | 136 | `f64` | `spiral_a` | whirlpool: a of `r = a e^{bt}`, unit-domain lengths; ripple: 0 |
//! | 144 | `f64` | `spiral_b` | whirlpool: b; ripple: 0 |
//! | 152 | `f64[8]` | `angles_deg` | ripple: θ_d in degrees, `[-90, 90]`; unused entries 0 |
//!
//! Then the noise section holds one `T × K` table per direction (a ripple's directions each
//! have their own seed), and a whirlpool blob holds its per-cell map after the noise: for
//! every output cell, row-major `M × N`, two `u32`: the parameter-plane column and slice
//! coordinates in Q16.16 (column centres and real slices at integers), or both `u32::MAX`
//! outside the spiral annulus. The map is computed at bake time (it needs `ln` and `atan2`),
//! so nothing on the device evaluates a transcendental function per frame.

use zerocopy::little_endian::{F64, U16, U32};
use zerocopy::{FromBytes, Immutable, IntoBytes, KnownLayout, Unaligned};

use crate::error::{BlobError, Found};
use crate::limits::{DIRECTIONS_RANGE, MAX_DIRECTIONS, MIN_RIPPLE_SCALE};

/// Bytes of the scene block a ripple or whirlpool blob carries after its header.
pub const SCENE_BLOCK_LEN: u16 = 88;

/// A map entry marking an output cell outside the whirlpool's annulus.
pub const OUTSIDE_ANNULUS: u32 = u32::MAX;

/// Which flow a blob animates, with the parameters its reconstruction needs (SPEC §7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scene {
    /// Straight slices along x at uniform z (Algorithm 2a).
    Surge,
    /// D surging reconstructions on rotated grids, averaged (Algorithm 2b, eq. 8).
    Ripple {
        /// Directions in use, 1..=[`MAX_DIRECTIONS`].
        directions: u8,
        /// θ_d in degrees, `[-90, 90]`; entries past `directions` are 0.
        angles_deg: [f64; MAX_DIRECTIONS],
    },
    /// Log-spiral slices `r = a e^{bt}`, `t ∈ [0, 2π]`, in unit-domain lengths.
    Whirlpool {
        /// a, the inner radius (unit domain).
        spiral_a: f64,
        /// b, the growth rate per radian.
        spiral_b: f64,
    },
}

impl Scene {
    /// The kind's code in the header (0 surge, 1 ripple, 2 whirlpool).
    pub const fn code(&self) -> u16 {
        match self {
            Scene::Surge => 0,
            Scene::Ripple { .. } => 1,
            Scene::Whirlpool { .. } => 2,
        }
    }

    /// The kind's name in scene files: `"surge"`, `"ripple"` or `"whirlpool"`.
    pub const fn name(&self) -> &'static str {
        match self {
            Scene::Surge => "surge",
            Scene::Ripple { .. } => "ripple",
            Scene::Whirlpool { .. } => "whirlpool",
        }
    }

    /// Noise tables the blob holds: one per ripple direction, otherwise one.
    pub const fn noise_tables(&self) -> u16 {
        match self {
            Scene::Ripple { directions, .. } => *directions as u16,
            _ => 1,
        }
    }

    /// The ripple's angles in use (empty for other scenes).
    pub fn angles_deg(&self) -> &[f64] {
        match self {
            Scene::Ripple { directions, angles_deg } => angles_deg.get(..*directions as usize).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// The whirlpool's outer radius `a e^{2πb}` (unit domain), or `None` for other scenes.
    pub fn outer_radius(&self) -> Option<f64> {
        match self {
            Scene::Whirlpool { spiral_a, spiral_b } => {
                Some(spiral_a * libm::exp(2.0 * core::f64::consts::PI * spiral_b))
            }
            _ => None,
        }
    }

    /// Checks the parameters against each other and the domain's lengths.
    pub fn validate(&self, length_x: f64, length_z: f64) -> Result<(), BlobError> {
        let bad = |field, found, allowed| Err(BlobError::OutOfRange { field, found, allowed });
        match *self {
            Scene::Surge => Ok(()),
            Scene::Ripple { directions, angles_deg } => {
                if directions == 0 || directions as usize > MAX_DIRECTIONS {
                    return bad("directions", Found::Int(directions as i64), DIRECTIONS_RANGE);
                }
                for (d, &a) in angles_deg.iter().enumerate() {
                    let used = d < directions as usize;
                    if used && !(-90.0..=90.0).contains(&a) {
                        return bad("angles_deg", Found::Float(a), "[-90, 90] degrees");
                    }
                    if !used && a != 0.0 {
                        return bad("angles_deg", Found::Float(a), "0 past the directions in use");
                    }
                }
                let scale = ripple_scale(self.angles_deg(), length_x, length_z);
                if scale.is_nan() {
                    return bad("angles_deg", Found::Float(scale), "angles in [-90, 90] degrees");
                }
                if scale < MIN_RIPPLE_SCALE {
                    // Any angle covers at least 1/√2 of a square domain, so a scale this small
                    // comes from the domain's shape: its shorter side names it (length_z =
                    // 1e-6 m under ±15° is no angle's fault).
                    let (field, length) =
                        if length_z <= length_x { ("length_z", length_z) } else { ("length_x", length_x) };
                    return bad(
                        field,
                        Found::Float(length),
                        "a length_x : length_z ratio nearer 1 (or smaller angles), at which the ripple's rotated \
                         grids cover an output domain of at least half their side",
                    );
                }
                Ok(())
            }
            Scene::Whirlpool { spiral_a, spiral_b } => {
                if !(spiral_a > 0.0 && spiral_a < 0.5) {
                    return bad("spiral_a", Found::Float(spiral_a), "(0, 0.5) of the domain");
                }
                if !(spiral_b > 0.0 && spiral_b <= 1.0) {
                    return bad("spiral_b", Found::Float(spiral_b), "(0, 1] per radian");
                }
                let outer = self.outer_radius().unwrap_or(f64::INFINITY);
                if outer.is_nan() || outer > 0.5 {
                    return bad(
                        "spiral_b",
                        Found::Float(outer),
                        "an annulus inside the domain: a e^(2 pi b) <= 0.5",
                    );
                }
                Ok(())
            }
        }
    }
}

/// The side of the output domain relative to each direction's local grid: the largest `s`
/// such that the output domain `s·Lx × s·Lz`, rotated by every θ_d, fits inside the local
/// grid `Lx × Lz` (SPEC §7: the local grid must cover the rotated domain). 1 for θ = 0 and
/// for θ = ±90° on a square domain; `1 / (cos 15° + sin 15°) = 0.8165` for the paper's ±15°.
///
/// Used by the baker (which writes `s` times the simulation's lengths as the blob's lengths)
/// and by the animator (which maps output cells into the local grids), so both agree.
pub fn ripple_scale(angles_deg: &[f64], length_x: f64, length_z: f64) -> f64 {
    let mut scale = 1.0f64;
    for &a in angles_deg {
        let (s, c) = libm::sincos(a.to_radians());
        let (s, c) = (libm::fabs(s), libm::fabs(c));
        // Rotated output extents along the local axes, in units of the output's scale.
        let along_x = c * length_x + s * length_z;
        let along_z = s * length_x + c * length_z;
        scale = scale.min(length_x / along_x).min(length_z / along_z);
    }
    scale
}

/// The scene block as stored (see the module docs).
#[derive(Debug, Clone, Copy, FromBytes, IntoBytes, KnownLayout, Immutable, Unaligned)]
#[repr(C)]
pub(crate) struct SceneBlock {
    directions: U16,
    reserved16: U16,
    reserved32: U32,
    spiral_a: F64,
    spiral_b: F64,
    angles_deg: [F64; MAX_DIRECTIONS],
}

const _: () = assert!(core::mem::size_of::<SceneBlock>() == SCENE_BLOCK_LEN as usize);

impl SceneBlock {
    pub(crate) fn encode(scene: &Scene) -> SceneBlock {
        let mut block = SceneBlock {
            directions: 1.into(),
            reserved16: 0.into(),
            reserved32: 0.into(),
            spiral_a: 0.0.into(),
            spiral_b: 0.0.into(),
            angles_deg: [F64::new(0.0); MAX_DIRECTIONS],
        };
        match scene {
            Scene::Surge => {}
            Scene::Ripple { directions, angles_deg } => {
                block.directions = (*directions as u16).into();
                for (slot, &a) in block.angles_deg.iter_mut().zip(angles_deg) {
                    *slot = a.into();
                }
            }
            Scene::Whirlpool { spiral_a, spiral_b } => {
                block.spiral_a = (*spiral_a).into();
                block.spiral_b = (*spiral_b).into();
            }
        }
        block
    }

    /// The scene of kind `code` this block describes (ranges are checked by [`Scene::validate`]).
    pub(crate) fn decode(&self, code: u16) -> Result<Scene, BlobError> {
        let bad = |field, found: u64, allowed| {
            Err(BlobError::OutOfRange { field, found: Found::Int(found as i64), allowed })
        };
        if code != 1 && code != 2 {
            return bad(
                "scene_kind",
                code as u64,
                "1 (ripple) or 2 (whirlpool) in a blob with a scene block",
            );
        }
        if self.reserved16.get() != 0 || self.reserved32.get() != 0 {
            let reserved = if self.reserved16.get() != 0 {
                self.reserved16.get() as u64
            } else {
                self.reserved32.get() as u64
            };
            return bad("reserved bytes", reserved, "0");
        }
        let directions = self.directions.get();
        match code {
            1 => {
                if directions == 0 || directions as usize > MAX_DIRECTIONS {
                    return bad("directions", directions as u64, DIRECTIONS_RANGE);
                }
                let mut angles_deg = [0.0; MAX_DIRECTIONS];
                for (a, stored) in angles_deg.iter_mut().zip(&self.angles_deg) {
                    *a = stored.get();
                }
                Ok(Scene::Ripple { directions: directions as u8, angles_deg })
            }
            2 => {
                if directions != 1 {
                    return bad("directions", directions as u64, "1 for a whirlpool");
                }
                Ok(Scene::Whirlpool { spiral_a: self.spiral_a.get(), spiral_b: self.spiral_b.get() })
            }
            other => bad("scene_kind", other as u64, "0 (surge), 1 (ripple) or 2 (whirlpool)"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ripple_scale_is_one_for_axis_angles_and_the_cover_factor_otherwise() {
        assert_eq!(ripple_scale(&[0.0], 2.0, 1.0), 1.0);
        assert_eq!(ripple_scale(&[90.0], 1.0, 1.0), 1.0);
        assert_eq!(ripple_scale(&[90.0], 2.0, 1.0), 0.5);
        let paper = ripple_scale(&[15.0, -15.0], 1.0, 1.0);
        assert!((paper - 1.0 / (15f64.to_radians().cos() + 15f64.to_radians().sin())).abs() < 1e-15);
    }

    #[test]
    fn scene_parameters_out_of_range_are_named() {
        let ripple = |d, a: [f64; MAX_DIRECTIONS]| Scene::Ripple { directions: d, angles_deg: a };
        let field = |s: Scene| match s.validate(1.0, 1.0) {
            Err(BlobError::OutOfRange { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(ripple(0, [0.0; 8])), "directions");
        assert_eq!(field(ripple(9, [0.0; 8])), "directions");
        assert_eq!(field(ripple(1, [91.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])), "angles_deg");
        assert_eq!(field(ripple(1, [f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])), "angles_deg");
        assert!(ripple(2, [15.0, -15.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).validate(1.0, 1.0).is_ok());
        // 90° on a 3:1 domain leaves a third of the grid: too small, named by the domain's
        // shorter side (every angle covers at least 1/√2 of a square domain).
        let tall = ripple(1, [90.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).validate(3.0, 1.0);
        assert!(matches!(tall, Err(BlobError::OutOfRange { field: "length_z", .. })), "{tall:?}");
        let thin = ripple(2, [15.0, -15.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).validate(4.0, 1e-6);
        match thin {
            Err(BlobError::OutOfRange { field: "length_z", found: Found::Float(v), .. }) => {
                assert_eq!(v, 1e-6)
            }
            other => panic!("{other:?}"),
        }
        let wide = ripple(1, [90.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).validate(1.0, 3.0);
        assert!(matches!(wide, Err(BlobError::OutOfRange { field: "length_x", .. })), "{wide:?}");
        assert_eq!(field(Scene::Whirlpool { spiral_a: 0.0, spiral_b: 0.2 }), "spiral_a");
        assert_eq!(field(Scene::Whirlpool { spiral_a: 0.2, spiral_b: 0.5 }), "spiral_b");
        assert!(
            Scene::Whirlpool { spiral_a: 15.0 / 128.0, spiral_b: 25.0 / 128.0 }.validate(1.0, 1.0).is_ok()
        );
    }

    #[test]
    fn the_block_round_trips_every_scene() {
        let scenes = [
            Scene::Ripple { directions: 2, angles_deg: [15.0, -15.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0] },
            Scene::Whirlpool { spiral_a: 0.1, spiral_b: 0.2 },
        ];
        for scene in scenes {
            assert_eq!(SceneBlock::encode(&scene).decode(scene.code()).unwrap(), scene);
        }
        assert!(SceneBlock::encode(&Scene::Surge).decode(7).is_err());
    }
}
