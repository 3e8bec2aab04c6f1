//! The whirlpool's per-cell map (SPEC §7, `docs/decisions.md` "Whirlpool: coordinates"),
//! computed at bake time in float64 and stored in the blob, so that the device evaluates no
//! `ln` or `atan2` per frame.
//!
//! The output mesh is N × M over the unit square: cell (n, m) has
//! `X = (n + ½)/N − ½`, `Z = (m + ½)/M − ½`, `r = √(X² + Z²)`, `θ = atan2(Z, X)`. Inside the
//! annulus `a ≤ r ≤ a e^{2πb}` the log spiral `r = a e^{bt}` gives `t = ln(r/a)/b`, the
//! parameter column `c = N (1 − t/2π) − ½` clamped to `[0, N − 1]` (simulation x maps to
//! `t = 2π (1 − x/Lx)`: the flow enters at the outer end) and the slice coordinate
//! `κ = ((θ − t) mod 2π) · K/2π` in `[0, K)` (slice k is the spiral rotated by `2πk/K`).
//! Both are stored in Q16.16, `round(v · 65536)`, κ wrapped into `[0, K · 65536)`; outside
//! the annulus both entries are [`OUTSIDE_ANNULUS`].

use std::f64::consts::TAU;

use waveslice_core::blob::{OUTSIDE_ANNULUS, Scene};

/// Q16.16 scale of the stored coordinates.
const Q16: f64 = 65536.0;

/// The map's geometry: the output mesh, the slices and the spiral.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlpoolGeometry {
    /// N, output columns and parameter-plane columns.
    pub columns: u16,
    /// M, output rows.
    pub rows: u16,
    /// K, real slices (the parameter plane's rows).
    pub slices: u16,
    /// a, the spiral's inner radius, unit domain.
    pub spiral_a: f64,
    /// b, its growth rate per radian.
    pub spiral_b: f64,
}

impl WhirlpoolGeometry {
    /// The annulus' outer radius `a e^{2πb}`, computed as the core computes it
    /// ([`Scene::outer_radius`]) so that both agree on which cells are inside.
    pub fn outer_radius(&self) -> f64 {
        Scene::Whirlpool { spiral_a: self.spiral_a, spiral_b: self.spiral_b }
            .outer_radius()
            .unwrap_or(self.spiral_a)
    }

    /// Output cell (n, m)'s centre on the unit square, from the domain's centre.
    pub fn cell_centre(&self, n: usize, m: usize) -> (f64, f64) {
        let x = (n as f64 + 0.5) / f64::from(self.columns) - 0.5;
        let z = (m as f64 + 0.5) / f64::from(self.rows) - 0.5;
        (x, z)
    }

    /// The unrounded parameter-plane coordinates `(c, κ)` of output cell (n, m), or `None`
    /// outside the annulus.
    pub fn coordinates(&self, n: usize, m: usize) -> Option<(f64, f64)> {
        let (x, z) = self.cell_centre(n, m);
        let r = x.hypot(z);
        if !(r >= self.spiral_a && r <= self.outer_radius()) {
            return None;
        }
        let theta = z.atan2(x);
        let t = (r / self.spiral_a).ln() / self.spiral_b;
        let columns = f64::from(self.columns);
        let c = (columns * (1.0 - t / TAU) - 0.5).clamp(0.0, columns - 1.0);
        let kappa = (theta - t).rem_euclid(TAU) * f64::from(self.slices) / TAU;
        Some((c, kappa))
    }

    /// Output cell (n, m)'s stored entry: `[c, κ]` in Q16.16, or [`OUTSIDE_ANNULUS`] twice.
    pub fn entry(&self, n: usize, m: usize) -> [u32; 2] {
        match self.coordinates(n, m) {
            None => [OUTSIDE_ANNULUS, OUTSIDE_ANNULUS],
            Some((c, kappa)) => {
                // c ∈ [0, N − 1] with N <= 4096: c · 2^16 < 2^28, exact in u32.
                let c_q16 = (c * Q16).round() as u32;
                // κ ∈ [0, K) may round up to K · 2^16 (K <= 8192: < 2^30): that is κ = 0.
                let period = u32::from(self.slices) << 16;
                let kappa_q16 = ((kappa * Q16).round() as u32) % period;
                [c_q16, kappa_q16]
            }
        }
    }

    /// The whole map, row-major `M × N`, as [`BlobWriter::set_whirlpool_map`] takes it.
    ///
    /// [`BlobWriter::set_whirlpool_map`]: waveslice_core::blob::BlobWriter::set_whirlpool_map
    pub fn map(&self) -> Vec<[u32; 2]> {
        let (columns, rows) = (usize::from(self.columns), usize::from(self.rows));
        (0..rows).flat_map(|m| (0..columns).map(move |n| self.entry(n, m))).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: WhirlpoolGeometry = WhirlpoolGeometry {
        columns: 128,
        rows: 128,
        slices: 128,
        spiral_a: 15.0 / 128.0,
        spiral_b: 25.0 / 128.0,
    };

    #[test]
    fn the_paper_annulus_spans_15_to_51_cells() {
        assert!((PAPER.spiral_a * 128.0 - 15.0).abs() < 1e-12);
        assert!((PAPER.outer_radius() * 128.0 - 51.2).abs() < 0.05, "{}", PAPER.outer_radius() * 128.0);
    }

    #[test]
    fn a_cell_on_the_outer_end_maps_to_column_zero_and_on_the_inner_end_to_the_last() {
        // Along +x the centre row has Z = ½/M; at the inner end t = 0, c = N − ½ → N − 1.
        let inner = (64..128).find(|&n| PAPER.coordinates(n, 64).is_some()).unwrap();
        let outer = (64..128).rev().find(|&n| PAPER.coordinates(n, 64).is_some()).unwrap();
        let (c_outer, _) = PAPER.coordinates(outer, 64).unwrap();
        let (c_inner, _) = PAPER.coordinates(inner, 64).unwrap();
        assert!(c_outer < 2.0, "{c_outer}");
        assert!(c_inner > 120.0, "{c_inner}");
    }
}
