//! The fixed-point ripple and whirlpool against the independent float64 reference
//! (`waveslice_bake::reference::{ripple_heights, whirlpool_heights}`), with the target
//! for every scene: p99.9 of the error at most H/2000 of the wave height.
//!
//! # The bound
//!
//! Each local (or parameter-plane) cell the core samples is the surging fixed-point height,
//! within `Δ + ε_w · spread` of eq. (7) (`core_vs_reference.rs` derives it; at most H/2000
//! there). A bilinear mean of such cells is within the same bound of the bilinear mean of the
//! exact cells, plus: the Q16 rounding of the map (a sample point moves by at most
//! `2^−17 (N + M)` cells, times the surface slope), and the final rounding (Δ/2). The test
//! asserts the figure, H/2000, at the 99.9th percentile, and H/500 for every cell
//! (a cell where a slice's frame is a float64 rounding tie may differ by one frame).

use waveslice_bake::blob_info::reference_params;
use waveslice_bake::fbm::NoiseTable;
use waveslice_bake::reference::{self, ReferenceField};
use waveslice_bake::whirlpool_map::WhirlpoolGeometry;
use waveslice_core::blob::{Blob, Scene, ripple_scale};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::fixed_point::from_q14;
use waveslice_core::{HeightField, Ripple, Settings, Whirlpool};
use waveslice_tests::{bake_or_panic, rescene, small_scene};

const N: usize = 32;
const K: usize = 64;

fn table(blob: &Blob<&[u8]>, d: u16) -> NoiseTable {
    let f = blob.fields();
    let values = blob.noise_table(d).unwrap().iter().map(|v| from_q14(v.get().into())).collect();
    NoiseTable { rows: f.noise_rows as usize, slices: f.slices as usize, values }
}

/// |core − reference| over the field in metres, sorted.
fn errors<const W: usize>(
    animator: &mut impl HeightField<W>,
    blob: &Blob<&[u8]>,
    tau: f64,
    expected: &ReferenceField,
) -> Vec<f64> {
    let f = blob.fields();
    animator.set_clock(U16F16::from_num(tau));
    let mut errors = Vec::new();
    for m in 0..animator.rows() {
        let mut row = [0i16; W];
        animator.row(m, &mut row).unwrap();
        for (n, &q) in row.iter().enumerate() {
            let got = f.rest_level + q as f64 * f.height_quantum;
            errors.push((got - expected.height(n, m)).abs());
        }
    }
    errors
}

fn check(name: &str, mut errors: Vec<f64>, wave_height: f64) {
    errors.sort_by(f64::total_cmp);
    let p999 = errors[(errors.len() as f64 * 0.999) as usize - 1];
    let worst = *errors.last().unwrap();
    println!(
        "{name}: p99.9 = H/{:.0}, worst = H/{:.0} over {} cells",
        wave_height / p999,
        wave_height / worst,
        errors.len()
    );
    assert!(p999 <= wave_height / 2000.0, "{name}: p99.9 error {p999} > H/2000 = {}", wave_height / 2000.0);
    assert!(worst <= wave_height / 500.0, "{name}: worst error {worst} > H/500");
    assert!(worst > 0.0, "{name}: the comparison is not vacuous");
}

const CLOCKS: [f64; 6] = [0.05, 0.42, 1.31, 2.9, 5.55, 9.7];

#[test]
fn ripple_at_plus_minus_fifteen_degrees_matches_the_float64_reference() {
    let (wave, sequence, settings) = small_scene(N as u32, K as u32, 96);
    let (surge, _) = bake_or_panic(&sequence, &settings);
    let surge_blob = Blob::new_checked(&surge[..]).unwrap();
    let own: Vec<i16> = surge_blob.noise_values().iter().map(|v| v.get()).collect();
    let shifted: Vec<i16> = own.iter().cycle().skip(K + 7).take(own.len()).copied().collect();
    let angles = [15.0, -15.0];
    let (lx, lz) = (surge_blob.fields().length_x, surge_blob.fields().length_z);
    let s = ripple_scale(&angles, lx, lz);
    let mut angles_deg = [0.0; 8];
    angles_deg[..2].copy_from_slice(&angles);
    let bytes = rescene(
        &surge,
        Scene::Ripple { directions: 2, angles_deg },
        &[own, shifted],
        None,
        Some((s * lx, s * lz)),
    );
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let mut ripple = Box::new(Ripple::<N, N, K, 2, 12>::new(blob, Settings::from_blob(&blob)).unwrap());
    let params = reference_params(blob.fields());
    let tables = [table(&blob, 0), table(&blob, 1)];
    let mut all = Vec::new();
    for tau in CLOCKS {
        let expected = reference::ripple_heights(&sequence.frames, &tables, &angles, tau, &params);
        all.extend(errors(&mut *ripple, &blob, tau, &expected));
    }
    check("ripple ±15°", all, wave.wave_height());
}

#[test]
fn whirlpool_matches_the_float64_reference() {
    let (wave, sequence, settings) = small_scene(N as u32, K as u32, 96);
    let (surge, _) = bake_or_panic(&sequence, &settings);
    let (a, b) = (15.0 / 128.0, 25.0 / 128.0);
    let geometry =
        WhirlpoolGeometry { columns: N as u16, rows: N as u16, slices: K as u16, spiral_a: a, spiral_b: b };
    let map = geometry.map();
    let bytes = rescene(&surge, Scene::Whirlpool { spiral_a: a, spiral_b: b }, &[], Some(&map), None);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let mut whirlpool = Box::new(Whirlpool::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap());
    let params = reference_params(blob.fields());
    let plane = reference::ReferenceParams { rows: K, ..params };
    let noise = table(&blob, 0);
    let mut all = Vec::new();
    for tau in CLOCKS {
        let expected = reference::whirlpool_heights(&sequence.frames, &noise, tau, &plane, a, b, N, N);
        all.extend(errors(&mut *whirlpool, &blob, tau, &expected));
    }
    check("whirlpool", all, wave.wave_height());
}
