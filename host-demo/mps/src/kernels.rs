//! The MPS weight function and its reference values on the initial lattice.
//!
//! Koshizuka & Oka (1996), "Moving-particle semi-implicit method for fragmentation of
//! incompressible fluid", Nucl. Sci. Eng. 123:421–434: every interaction between two
//! particles at distance `r` is weighted by `w(r) = re/r − 1` for `0 < r < re`, else 0.
//! The particle number density (PND) `n_i = Σ_j w(|r_j − r_i|)` stands in for the density;
//! `n0` is its value on the initial square lattice, and `λ = Σ w r² / Σ w` normalises the
//! Laplacian model so that it reproduces the analytical diffusion variance.

/// Number of space dimensions `d` in the MPS operator coefficients (`2d / (λ n0)`, `d / n0`).
pub const DIMENSIONS: f64 = 2.0;

/// The MPS weight `w(r) = re/r − 1` for `0 < r < re`, else 0 (dimensionless; `r` and `re` in
/// the same unit).
#[inline]
#[must_use]
pub fn weight(r: f64, re: f64) -> f64 {
    if r > 0.0 && r < re { re / r - 1.0 } else { 0.0 }
}

/// Largest lattice offset that can lie within `re_over_l0` (inclusive bound of the scan).
fn lattice_reach(re_over_l0: f64) -> i32 {
    re_over_l0.ceil() as i32
}

/// `n0`: the PND of a particle inside an infinite square lattice of unit spacing, for the
/// radius `re_over_l0` (in units of the spacing `l0`). Dimensionless.
///
/// SPEC §2: `n0(2.1) = 6.539697`, `n0(3.1) = 18.976417`.
#[must_use]
pub fn lattice_n0(re_over_l0: f64) -> f64 {
    let k = lattice_reach(re_over_l0);
    let mut sum = 0.0;
    for i in -k..=k {
        for j in -k..=k {
            let r = f64::from(i * i + j * j).sqrt();
            sum += weight(r, re_over_l0);
        }
    }
    sum
}

/// `λ = Σ w r² / Σ w` on the unit square lattice for the radius `re_over_l0`, in units of
/// `l0²`. SPEC §2: `λ(3.1) = 2.448472`.
#[must_use]
pub fn lattice_lambda(re_over_l0: f64) -> f64 {
    let k = lattice_reach(re_over_l0);
    let (mut num, mut den) = (0.0, 0.0);
    for i in -k..=k {
        for j in -k..=k {
            let r2 = f64::from(i * i + j * j);
            let w = weight(r2.sqrt(), re_over_l0);
            num += w * r2;
            den += w;
        }
    }
    num / den
}

/// The constants every MPS operator needs, fixed at the start of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kernels {
    /// Initial particle spacing `l0`, m.
    pub spacing: f64,
    /// Radius for the PND and the pressure gradient, m (`2.1 l0` by default).
    pub re_pnd: f64,
    /// Radius for the Laplacian (viscosity and the pressure Poisson equation), m.
    pub re_laplacian: f64,
    /// Lattice PND with `re_pnd` (dimensionless).
    pub n0_pnd: f64,
    /// Lattice PND with `re_laplacian` (dimensionless).
    pub n0_laplacian: f64,
    /// `λ` with `re_laplacian`, m².
    pub lambda: f64,
}

impl Kernels {
    /// Kernels for spacing `l0` (m) and radii given in units of `l0`.
    #[must_use]
    pub fn new(spacing: f64, re_pnd_over_l0: f64, re_laplacian_over_l0: f64) -> Self {
        Self {
            spacing,
            re_pnd: re_pnd_over_l0 * spacing,
            re_laplacian: re_laplacian_over_l0 * spacing,
            n0_pnd: lattice_n0(re_pnd_over_l0),
            n0_laplacian: lattice_n0(re_laplacian_over_l0),
            lambda: lattice_lambda(re_laplacian_over_l0) * spacing * spacing,
        }
    }

    /// Coefficient `2d / (λ n0)` of the Laplacian model
    /// `⟨∇²φ⟩_i = 2d/(λ n0) Σ_j (φ_j − φ_i) w(r_ij)`, in 1/m².
    #[must_use]
    pub fn laplacian_coefficient(&self) -> f64 {
        2.0 * DIMENSIONS / (self.lambda * self.n0_laplacian)
    }

    /// Coefficient `d / n0` of the gradient model
    /// `⟨∇φ⟩_i = d/n0 Σ_j (φ_j − φ̂_i) (r_j − r_i) w(r_ij) / r_ij²` (dimensionless).
    #[must_use]
    pub fn gradient_coefficient(&self) -> f64 {
        DIMENSIONS / self.n0_pnd
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_values_match_spec() {
        assert!((lattice_n0(2.1) - 6.539697).abs() < 1e-6, "{}", lattice_n0(2.1));
        assert!((lattice_n0(3.1) - 18.976417).abs() < 1e-6, "{}", lattice_n0(3.1));
        assert!((lattice_lambda(3.1) - 2.448472).abs() < 1e-6, "{}", lattice_lambda(3.1));
    }

    #[test]
    fn weight_vanishes_outside_support() {
        assert_eq!(weight(0.0, 2.1), 0.0);
        assert_eq!(weight(2.1, 2.1), 0.0);
        assert!((weight(1.0, 2.1) - 1.1).abs() < 1e-15);
    }
}
