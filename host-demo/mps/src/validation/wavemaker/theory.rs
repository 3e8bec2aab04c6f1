//! Linear theory of the piston wavemaker: the dispersion relation and Biesel's transfer
//! function (SPEC §2, "Piston wavemaker theory"). Pure functions, no simulation.
//!
//! - Dispersion of linear gravity waves on depth `h`: `ω² = g k tanh(kh)`.
//! - Biesel's (1951) piston transfer function, `S` the full (peak-to-peak) stroke and `H`
//!   the height of the progressive wave far from the paddle (past the evanescent modes,
//!   2–3 depths): `H/S = 2(cosh 2kh − 1)/(sinh 2kh + 2kh)`, which tends to `kh` in shallow
//!   water and to 2 in deep water (Dean & Dalrymple, *Water Wave Mechanics*, §6.2).
//!
//! ```
//! use waveslice_mps::validation::wavemaker::theory::{biesel_height_ratio, wavenumber};
//! // A 1.126 s wave on 0.24 m of water: kh ≈ 1, H/S ≈ 0.98.
//! let k = wavenumber(std::f64::consts::TAU / 1.126, 0.24, 9.81);
//! assert!((k * 0.24 - 1.0).abs() < 1e-3);
//! assert!((biesel_height_ratio(k * 0.24) - 0.9818).abs() < 1e-3);
//! ```

/// Iteration cap of [`wavenumber`]'s Newton solve (it converges in under 10 from its start).
const NEWTON_ITERATIONS: usize = 50;

/// The wavenumber `k` (rad/m) of the linear gravity wave of angular frequency `omega` (rad/s)
/// on water of depth `depth` (m) under gravity `gravity` (m/s²): the root of
/// `ω² = g k tanh(kh)`.
///
/// Solved for `y = kh` from `y tanh y = σ`, `σ = ω² h / g`, by Newton's method started from
/// the deep-water root `y = σ` when `σ ≥ 1` and the shallow-water root `y = √σ` below. Both
/// starts lie at or left of the root (`tanh y < 1` and `tanh y < y`), and
/// `F(y) = y tanh y − σ` is increasing; it is convex below `y ≈ 1.2` and concave above, so
/// the iterates approach the root monotonically after at most one overshoot, for every `σ`.
/// Returns 0 for `omega = 0` and NaN unless `omega`, `depth` and `gravity` are positive and
/// finite (`omega` may be 0).
#[must_use]
pub fn wavenumber(omega: f64, depth: f64, gravity: f64) -> f64 {
    if !(omega >= 0.0 && depth > 0.0 && gravity > 0.0 && (omega * depth * gravity).is_finite()) {
        return f64::NAN;
    }
    let sigma = omega * omega * depth / gravity;
    if sigma == 0.0 {
        return 0.0;
    }
    let mut y = if sigma >= 1.0 { sigma } else { sigma.sqrt() };
    for _ in 0..NEWTON_ITERATIONS {
        let t = y.tanh();
        let f = y * t - sigma;
        // F'(y) = tanh y + y sech² y = tanh y + y (1 − tanh² y).
        let df = t + y * (1.0 - t * t);
        let next = y - f / df;
        let converged = (next - y).abs() <= 4.0 * f64::EPSILON * next;
        y = next;
        if converged {
            break;
        }
    }
    y / depth
}

/// Angular frequency `ω = √(g k tanh(kh))` of wavenumber `k` on depth `depth`, rad/s.
#[must_use]
pub fn angular_frequency(k: f64, depth: f64, gravity: f64) -> f64 {
    (gravity * k * (k * depth).tanh()).sqrt()
}

/// Biesel's piston transfer function `H/S = 2(cosh 2kh − 1)/(sinh 2kh + 2kh)` at `kh`.
///
/// Evaluated in the equivalent form `2 tanh(kh) / (1 + 2kh / sinh 2kh)` (from
/// `cosh 2y − 1 = 2 sinh² y` and `sinh 2y = 2 sinh y cosh y`), which neither overflows in deep
/// water nor divides 0 by 0 in shallow water; 0 at `kh = 0`.
#[must_use]
pub fn biesel_height_ratio(kh: f64) -> f64 {
    if kh == 0.0 {
        return 0.0;
    }
    let two_kh = 2.0 * kh;
    2.0 * kh.tanh() / (1.0 + two_kh / two_kh.sinh())
}

/// Group speed `c_g = (ω/k) · ½ (1 + 2kh / sinh 2kh)`, m/s: the speed of the wave train's front.
#[must_use]
pub fn group_speed(k: f64, depth: f64, gravity: f64) -> f64 {
    let kh = k * depth;
    let phase = angular_frequency(k, depth, gravity) / k;
    0.5 * phase * (1.0 + 2.0 * kh / (2.0 * kh).sinh())
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    #[test]
    fn dispersion_solves_its_equation_for_every_depth_ratio() {
        // σ = ω² h / g from 1e-8 (kh ≈ 1e-4) to 1e4 (kh = 1e4).
        for e in -80..=40 {
            let sigma = 10f64.powf(f64::from(e) / 10.0);
            let h = 0.24;
            let omega = (sigma * G / h).sqrt();
            let k = wavenumber(omega, h, G);
            let lhs = G * k * (k * h).tanh();
            assert!((lhs / (omega * omega) - 1.0).abs() < 1e-13, "σ = {sigma}: {lhs} vs {}", omega * omega);
        }
    }

    #[test]
    fn dispersion_limits_and_a_known_value() {
        let h = 1.0;
        // Shallow water: ω = k √(gh), k h → ω √(h/g).
        let omega = 1e-3;
        let k = wavenumber(omega, h, G);
        assert!((k / (omega / (G * h).sqrt()) - 1.0).abs() < 1e-6);
        // Deep water: ω² = g k.
        let omega = 30.0;
        let k = wavenumber(omega, h, G);
        assert!((k / (omega * omega / G) - 1.0).abs() < 1e-12);
        // Known value: σ = 1 (h = L0/2π) gives the root of kh tanh kh = 1, 1.199 678 640 257 734
        // (the textbook tables' h/L = 0.1909 at h/L0 = 0.1592).
        let omega = (G / h).sqrt();
        let kh = wavenumber(omega, h, G) * h;
        assert!((kh - 1.199_678_640_257_734).abs() < 1e-12, "{kh}");
        // The paper-resolution wavemaker: T = 1.126 s on 0.24 m.
        let kh = wavenumber(std::f64::consts::TAU / 1.126, 0.24, G) * 0.24;
        assert!((kh - 1.0).abs() < 2e-3, "{kh}");
        assert_eq!(wavenumber(0.0, h, G), 0.0);
        assert!(wavenumber(1.0, h, 0.0).is_nan());
    }

    #[test]
    fn biesel_limits() {
        // Shallow water: H/S → kh (the relative error is of order kh²).
        for kh in [1e-6, 1e-4, 1e-3] {
            assert!((biesel_height_ratio(kh) / kh - 1.0).abs() < kh, "kh = {kh}");
        }
        // Deep water: H/S → 2.
        assert!((biesel_height_ratio(10.0) - 2.0).abs() < 1e-6);
        assert_eq!(biesel_height_ratio(1000.0), 2.0);
        assert_eq!(biesel_height_ratio(0.0), 0.0);
    }

    #[test]
    fn biesel_equals_the_textbook_form() {
        for kh in [0.05, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0] {
            let y: f64 = 2.0 * kh;
            let textbook = 2.0 * (y.cosh() - 1.0) / (y.sinh() + y);
            // 1e-12: the textbook form loses digits to cosh 2kh − 1 at small kh (5e-14 at 0.05).
            assert!((biesel_height_ratio(kh) / textbook - 1.0).abs() < 1e-12, "kh = {kh}");
        }
        // kh = 1: 2 (cosh 2 − 1) / (sinh 2 + 2) = 0.981 789.
        assert!((biesel_height_ratio(1.0) - 0.981_789).abs() < 1e-6);
    }

    #[test]
    fn group_speed_limits() {
        // Shallow water: √(gh); deep water: half the phase speed g/ω.
        let h = 1.0;
        let k = 1e-4;
        assert!((group_speed(k, h, G) / (G * h).sqrt() - 1.0).abs() < 1e-7);
        let k = 50.0;
        assert!((group_speed(k, h, G) / (0.5 * (G / k).sqrt()) - 1.0).abs() < 1e-12);
    }
}
