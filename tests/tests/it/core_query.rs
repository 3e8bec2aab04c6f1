//! Point queries of the core (`waveslice_core::query`): `height_at` against the row
//! reconstruction, bilinear in between, the typed error outside the mesh, and the normals of
//! a tilted plane.

use proptest::prelude::*;
use waveslice_core::blob::Blob;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::query::{QueryError, QueryPoint, SlopeScale};
use waveslice_core::{HeightField, Ripple, Settings, Surge};
use waveslice_frames::{FrameScales, FrameSequence, SurfaceFrame};
use waveslice_tests::{DIGEST_CLOCKS, TINY_RIPPLE_RING, bake_or_panic};

const FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny.wsb");
const RIPPLE_FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny-ripple.wsb");
type Tiny<'a> = Surge<'a, 16, 16, 32>;

fn tiny() -> Box<Tiny<'static>> {
    let blob = Blob::new_checked(FIXTURE).unwrap();
    Box::new(Tiny::new(blob, Settings::from_blob(&blob)).unwrap())
}

fn rows<const N: usize>(animator: &mut impl HeightField<N>) -> Vec<[i16; N]> {
    (0..animator.rows())
        .map(|m| {
            let mut row = [0i16; N];
            animator.row(m, &mut row).unwrap();
            row
        })
        .collect()
}

/// The centre of cell `n` in Q16.16 cells.
fn centre(n: usize) -> i32 {
    ((n as i32) << 16) + (1 << 15)
}

/// Deterministic points anywhere on (and just around) a 16 × 16 mesh.
fn points(count: usize) -> impl Iterator<Item = (i32, i32)> {
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    (0..count).map(move |_| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (((x >> 8) % (17 << 16)) as i32 - (1 << 15), ((x >> 40) % (17 << 16)) as i32 - (1 << 15))
    })
}

#[test]
fn height_at_every_cell_centre_equals_the_row_reconstruction_at_every_digest_clock() {
    let mut animator = tiny();
    for tau in DIGEST_CLOCKS {
        animator.set_clock(U16F16::from_bits(tau));
        let field = rows(&mut *animator);
        for (m, row) in field.iter().enumerate() {
            for (n, &h) in row.iter().enumerate() {
                assert_eq!(animator.height_at(centre(n), centre(m)), Ok(h), "cell ({n}, {m}) at tau {tau}");
                assert_eq!(animator.cell(n, m), Some(h), "cell ({n}, {m}) at tau {tau}");
                // Through the trait (the surge overrides the default with the same method).
                assert_eq!(HeightField::height_at(&mut *animator, centre(n), centre(m)), Ok(h));
            }
        }
        // The queries left the row accumulators alone: the last row's emptiness is unchanged.
        let empty: Vec<bool> = (0..16).map(|n| animator.last_row_empty(n)).collect();
        let _ = animator.height_at(centre(3), centre(4));
        assert_eq!(empty, (0..16).map(|n| animator.last_row_empty(n)).collect::<Vec<_>>());
        assert_eq!(animator.cell(16, 0), None);
        assert_eq!(animator.cell(0, 16), None);
    }
}

/// `round(Σ h · w / 2^32)` half up with exact rationals (i128), independent of the core.
fn bilinear_reference(p: &QueryPoint, h: [[i16; 2]; 2]) -> i16 {
    let (fx, fz) = (p.fx_q16 as i128, p.fz_q16 as i128);
    let one = 1i128 << 16;
    let sum = h[0][0] as i128 * (one - fx) * (one - fz)
        + h[0][1] as i128 * fx * (one - fz)
        + h[1][0] as i128 * (one - fx) * fz
        + h[1][1] as i128 * fx * fz;
    (sum + (1i128 << 31)).div_euclid(1i128 << 32) as i16
}

#[test]
fn between_centres_the_height_is_the_bilinear_blend_of_the_four_corners() {
    let mut animator = tiny();
    let mut between = 0;
    for tau in DIGEST_CLOCKS {
        animator.set_clock(U16F16::from_bits(tau));
        let field = rows(&mut *animator);
        for (x, z) in points(4000) {
            let got = animator.height_at(x, z);
            let Ok(p) = QueryPoint::locate(x, z, 16, 16) else {
                assert!(matches!(got, Err(QueryError::OutsideMesh { .. })), "({x}, {z})");
                continue;
            };
            let [n0, n1] = p.columns.map(usize::from);
            let [m0, m1] = p.rows.map(usize::from);
            let corners = [[field[m0][n0], field[m0][n1]], [field[m1][n0], field[m1][n1]]];
            let h = got.unwrap();
            let (lo, hi) = (corners.iter().flatten().min().unwrap(), corners.iter().flatten().max().unwrap());
            assert!(*lo <= h && h <= *hi, "({x}, {z}): {h} outside {corners:?}");
            assert_eq!(h, bilinear_reference(&p, corners), "({x}, {z}) at tau {tau}: {p:?}");
            between += (p.fx_q16 != 0 && p.fz_q16 != 0) as usize;
        }
    }
    assert!(between > 10_000, "only {between} points strictly between four centres");
}

#[test]
fn the_default_height_at_of_other_scenes_blends_their_rows() {
    let blob = Blob::new_checked(RIPPLE_FIXTURE).unwrap();
    let mut ripple =
        Box::new(Ripple::<16, 16, 32, 2, TINY_RIPPLE_RING>::new(blob, Settings::from_blob(&blob)).unwrap());
    ripple.set_clock(U16F16::from_bits(DIGEST_CLOCKS[3]));
    let field = rows(&mut *ripple);
    for (x, z) in points(300) {
        let Ok(p) = QueryPoint::locate(x, z, 16, 16) else { continue };
        let [n0, n1] = p.columns.map(usize::from);
        let [m0, m1] = p.rows.map(usize::from);
        let corners = [[field[m0][n0], field[m0][n1]], [field[m1][n0], field[m1][n1]]];
        assert_eq!(ripple.height_at(x, z), Ok(bilinear_reference(&p, corners)), "({x}, {z})");
    }
}

#[test]
fn outside_the_mesh_is_the_typed_error_naming_the_point_and_the_extent() {
    let mut animator = tiny();
    animator.set_clock(U16F16::from_bits(0));
    // The edges are inside (clamped to the outermost centres).
    assert_eq!(animator.height_at(0, 0), animator.height_at(centre(0), centre(0)));
    assert_eq!(animator.height_at(16 << 16, 16 << 16), animator.height_at(centre(15), centre(15)));
    for (x, z) in [(-1, 0), (0, -1), ((16 << 16) + 1, 3), (5, (16 << 16) + 1), (i32::MIN, i32::MAX)] {
        assert_eq!(
            animator.height_at(x, z),
            Err(QueryError::OutsideMesh { x_q16: x, z_q16: z, columns: 16, rows: 16 })
        );
    }
    let message = animator.height_at(17 << 16, 1 << 15).unwrap_err().to_string();
    assert_eq!(
        message,
        "point (x, z) = (17.00000, 0.50000) cells (Q16.16 1114112, 32768) is outside the mesh, \
         which spans x 0..=16 and z 0..=16 cells"
    );
}

proptest! {
    #[test]
    fn height_at_never_panics_and_is_ok_exactly_inside(x in any::<i32>(), z in any::<i32>(), tau in any::<u32>()) {
        let mut animator = tiny();
        animator.set_clock(U16F16::from_bits(tau));
        let inside = (0..=16 << 16).contains(&x) && (0..=16 << 16).contains(&z);
        prop_assert_eq!(animator.height_at(x, z).is_ok(), inside);
        prop_assert_eq!(HeightField::height_at(&mut *animator, x, z).is_ok(), inside);
    }

    #[test]
    fn height_at_from_u32_coordinates_never_panics(x in any::<u32>(), z in any::<u32>()) {
        // A caller holding unsigned coordinates reinterprets them: large ones are negative.
        let animator = tiny();
        let _ = animator.height_at(x as i32, z as i32);
    }
}

const PLANE_N: usize = 16;
const PLANE_K: usize = 32;

/// A blob whose every frame is the plane `y = 0.5 + slope · (x − 0.5)` (metres, Lx = 1 m).
fn plane_blob(slope: f64) -> Vec<u8> {
    let scales = FrameScales { length_x: 1.0, dt: 0.01, rest_level: 0.5 };
    let frame = SurfaceFrame {
        surface: (0..400)
            .map(|i| {
                let x = (i as f64 + 0.5) / 400.0;
                [x, 0.5 + slope * (x - 0.5)]
            })
            .collect(),
        splash: vec![],
    };
    let sequence = FrameSequence { scales, frames: vec![frame; 8] };
    let settings = waveslice_bake::presets::surging_settings(PLANE_N as u32, PLANE_K as u32, 8);
    bake_or_panic(&sequence, &settings).0
}

#[test]
fn the_normals_of_a_tilted_plane_are_its_normal() {
    for slope in [0.0, 0.03, -0.08] {
        let bytes = plane_blob(slope);
        let blob = Blob::new_checked(&bytes[..]).unwrap();
        let f = *blob.fields();
        let mut animator =
            Box::new(Surge::<PLANE_N, PLANE_N, PLANE_K>::new(blob, Settings::from_blob(&blob)).unwrap());
        let scale = animator.slope_scale();
        assert_eq!(scale, SlopeScale::new(&f, PLANE_N as u32, PLANE_N as u32));
        let len = (1.0 + slope * slope).sqrt();
        let plane = [-slope / len, 1.0 / len, 0.0];
        // Tolerance, derived: each height is within one quantum of the plane (half a quantum
        // at bake, half in the row's rounding), so a central difference over two cells is
        // off by at most 2 quanta / (2 dx) in slope; a unit normal moves by at most its slope
        // change; plus one Q1.14 unit for the normal's own rounding.
        let dx = f.length_x / PLANE_N as f64;
        let tolerance = f.height_quantum / dx + 1.0 / 16384.0;
        // The x window reaches the walls within `window_x` cells of them, where the baked
        // profile of a plane is not the plane: only columns whose window fits are compared.
        let margin = (f.window_x_q16 as usize).div_ceil(1 << 16) + 1;
        for tau in DIGEST_CLOCKS {
            animator.set_clock(U16F16::from_bits(tau));
            let field = rows(&mut *animator);
            for (m, row) in field.iter().enumerate() {
                let mut normals = [[0i16; 3]; PLANE_N];
                animator.normals_row(m, scale, &mut normals).unwrap();
                for (n, normal) in normals.iter().enumerate() {
                    // Every slice shows the same plane: no slope along z, exactly.
                    assert_eq!(normal[2], 0, "cell ({n}, {m}) slope {slope}");
                    // The integer normal of the field's own differences, within one unit.
                    let (dh, span) = match n {
                        0 => (row[1] - row[0], 1.0),
                        15 => (row[15] - row[14], 1.0),
                        _ => (row[n + 1] - row[n - 1], 2.0),
                    };
                    let g = dh as f64 * f.height_quantum / dx / span;
                    let own = [-g / (1.0 + g * g).sqrt(), 1.0 / (1.0 + g * g).sqrt()];
                    for (c, w) in normal.iter().zip(own) {
                        assert!((*c as f64 / 16384.0 - w).abs() <= 1.0 / 16384.0, "({n}, {m}): {normal:?}");
                    }
                    if n < margin || n + margin >= PLANE_N {
                        continue;
                    }
                    for (c, w) in normal.iter().zip(plane) {
                        let error = (*c as f64 / 16384.0 - w).abs();
                        assert!(
                            error <= tolerance,
                            "({n}, {m}) slope {slope}: {normal:?}, error {error} > {tolerance}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn normals_row_refuses_a_row_past_the_mesh() {
    let mut animator = tiny();
    let scale = animator.slope_scale();
    let mut normals = [[0i16; 3]; 16];
    let e = animator.normals_row(16, scale, &mut normals).unwrap_err();
    assert_eq!((e.row, e.rows), (16, 16));
    assert!(animator.normals_row(15, scale, &mut normals).is_ok());
    assert!(normals.iter().all(|n| n[1] > 0));
}
