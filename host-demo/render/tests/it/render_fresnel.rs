//! Schlick's Fresnel term for water: monotone in the viewing angle, exact at the two ends.

use waveslice_render::{WATER_REFRACTIVE_INDEX, fresnel_schlick};

/// R0 = ((n − 1)/(n + 1))² for n = 1.33: (0.33/2.33)² = 0.0200593… .
const R0_WATER: f64 = 0.020_059_312_199_524_774;

#[test]
fn head_on_reflectance_is_r0_for_water() {
    assert_eq!(WATER_REFRACTIVE_INDEX, 1.33);
    let head_on = fresnel_schlick(0.0_f64.to_radians().cos(), WATER_REFRACTIVE_INDEX);
    assert!((head_on - R0_WATER).abs() < 1e-15, "{head_on}");
    assert!((head_on - 0.020_06).abs() < 1e-5);
}

#[test]
fn grazing_reflectance_is_total() {
    let grazing = fresnel_schlick(90.0_f64.to_radians().cos(), WATER_REFRACTIVE_INDEX);
    // cos 90° is 6e-17, not 0: Schlick gives 1 − 5·6e-17·(1 − R0), indistinguishable from 1.
    assert!((grazing - 1.0).abs() < 1e-15, "{grazing}");
    assert_eq!(fresnel_schlick(0.0, WATER_REFRACTIVE_INDEX), 1.0);
}

/// Never decreasing from 0° to 90° in steps of 0.1°, and strictly rising from 2° on: below
/// that `(1 − cos θ)^5` is under 1e-16 and vanishes next to R0 in double precision.
#[test]
fn reflectance_rises_with_the_viewing_angle() {
    let mut previous = fresnel_schlick(1.0, WATER_REFRACTIVE_INDEX);
    for tenth_degree in 1..=900 {
        let angle = f64::from(tenth_degree) / 10.0;
        let value = fresnel_schlick(angle.to_radians().cos(), WATER_REFRACTIVE_INDEX);
        assert!(value >= previous, "F({angle}°) = {value} fell below {previous}");
        if tenth_degree > 20 {
            assert!(value > previous, "F({angle}°) = {value} did not rise above {previous}");
        }
        previous = value;
    }
}

#[test]
fn matches_schlicks_formula_in_between() {
    for angle in [15.0_f64, 45.0, 60.0, 80.0] {
        let cos = angle.to_radians().cos();
        let expected = R0_WATER + (1.0 - R0_WATER) * (1.0 - cos).powi(5);
        assert!((fresnel_schlick(cos, 1.33) - expected).abs() < 1e-15, "{angle}°");
    }
}

/// At normal incidence Schlick's term is exact for any pair of media: R0 = ((n1 − n2)/(n1 + n2))²
/// with the relative index n = n2/n1 (air to water, air to glass, water to glass), and it
/// reaches 1 at grazing incidence for each.
#[test]
fn head_on_reflectance_is_the_dielectric_r0_for_any_pair_of_media() {
    for (n1, n2) in [(1.0_f64, 1.33_f64), (1.0, 1.5), (1.33, 1.5), (1.0, 2.4)] {
        let exact = ((n1 - n2) / (n1 + n2)).powi(2);
        let head_on = fresnel_schlick(1.0, n2 / n1);
        assert!((head_on - exact).abs() < 1e-15, "{n1} → {n2}: {head_on} against {exact}");
        assert!((fresnel_schlick(1e-9, n2 / n1) - 1.0).abs() < 1e-8, "{n1} → {n2} at grazing");
    }
}
