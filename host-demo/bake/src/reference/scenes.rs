//! The ripple and the whirlpool (SPEC §7) in float64, on top of the surging reference
//! [`heights`]: the coordinates of `docs/decisions.md` ("Ripple and whirlpool"), computed
//! here from their formulas with unrounded coefficients. Nothing here calls the core's ripple
//! or whirlpool code or reads a blob's stored map: this is the yardstick they are measured
//! against.
//!
//! - [`ripple_cover_scale`]: the largest `s` such that the output domain `s·Lx × s·Lz`,
//!   rotated by every θ_d, lies inside the local grid `Lx × Lz`.
//! - [`ripple_heights`]: per direction the surging field on its local grid (lengths
//!   `output / s`), sampled bilinearly at each output cell centre rotated by −θ_d, then the
//!   mean over directions.
//! - [`spiral_inverse`] / [`spiral_forward`] / [`spiral_jacobian`]: the log-spiral map
//!   `(t, φ) ↦ a e^{bt} (cos(t + φ), sin(t + φ))` on the unit domain, Jacobian `b r²`.
//! - [`whirlpool_heights`]: the surging parameter plane (N columns, K rows, row r centred on
//!   real slice r) sampled bilinearly at `(c, κ)` per output cell, periodic in κ.
//!
//! Empty cells. The surging reference reports an empty window at the rest level and flags it.
//! Here an empty local (or plane) cell enters the bilinear sum at the rest level, and an
//! output cell is flagged empty iff every corner with a non-zero bilinear weight, in every
//! direction, is empty; its height is then exactly the rest level. Whirlpool cells outside
//! the annulus are at the rest level and **not** empty (they are outside the scene).
//!
//! ```
//! use waveslice_bake::reference::{spiral_forward, spiral_inverse, spiral_jacobian};
//! let (a, b) = (15.0 / 128.0, 25.0 / 128.0);
//! let (x, z) = spiral_forward(a, b, 1.0, 2.0);
//! let (t, phi) = spiral_inverse(a, b, x, z).unwrap();
//! assert!((t - 1.0).abs() < 1e-12 && (phi - 2.0).abs() < 1e-12);
//! assert!(spiral_jacobian(a, b, t) > 0.0);
//! ```

use std::f64::consts::TAU;

use super::{MAX_SIDE, ReferenceField, ReferenceParams, heights};
use crate::fbm::NoiseTable;
use waveslice_frames::SurfaceFrame;

/// The cover scale `s` of the ripple (SPEC §7's cover condition, `docs/decisions.md`): the
/// largest `s ≤ 1` such that the centred rectangle `s·Lx × s·Lz`, rotated by each angle,
/// fits inside the unrotated `Lx × Lz`. Rotated by θ, a rectangle of half-sides `(p, q)`
/// reaches `p|cos θ| + q|sin θ|` along x and `p|sin θ| + q|cos θ|` along z, so
/// `s = min_d min(Lx / (Lx|cos θ_d| + Lz|sin θ_d|), Lz / (Lx|sin θ_d| + Lz|cos θ_d|))`.
/// 1 for θ = 0 (and for ±90° on a square domain); `1 / (cos 15° + sin 15°)` for ±15°.
///
/// `angles_deg` in degrees; lengths in m (only their ratio matters).
///
/// # Panics
/// If an angle is not finite or a length is not positive and finite.
pub fn ripple_cover_scale(angles_deg: &[f64], length_x: f64, length_z: f64) -> f64 {
    assert!(
        length_x > 0.0 && length_x.is_finite() && length_z > 0.0 && length_z.is_finite(),
        "ripple_cover_scale: lengths {length_x} × {length_z} must be positive and finite"
    );
    angles_deg.iter().fold(1.0f64, |scale, &angle| {
        assert!(angle.is_finite(), "ripple_cover_scale: angle {angle}° is not finite");
        let radians = angle.to_radians();
        let (sin, cos) = (radians.sin().abs(), radians.cos().abs());
        let reach_x = length_x * cos + length_z * sin;
        let reach_z = length_x * sin + length_z * cos;
        scale.min(length_x / reach_x).min(length_z / reach_z)
    })
}

/// A grid coordinate split for linear interpolation: `(lower index, upper index, fraction)`,
/// the value being `(1 − fraction)·f[lower] + fraction·f[upper]`.
type Split = (usize, usize, f64);

/// Splits `coordinate` (cell centres at integers) over `count` cells, clamped to
/// `[0, count − 1]`: a point past the edge takes the edge cell.
fn split_clamped(coordinate: f64, count: usize) -> Split {
    let clamped = coordinate.clamp(0.0, (count - 1) as f64);
    let lower = clamped.floor();
    let index = (lower as usize).min(count - 1);
    (index, (index + 1).min(count - 1), clamped - lower)
}

/// Splits a periodic `coordinate` over `count` cells (cell `count` is cell 0).
fn split_periodic(coordinate: f64, count: usize) -> Split {
    let wrapped = coordinate.rem_euclid(count as f64);
    let lower = wrapped.floor();
    // rem_euclid of a tiny negative number can round up to `count` itself (fraction 0).
    let index = (lower as usize) % count;
    (index, (index + 1) % count, wrapped - lower)
}

/// Bilinear sample of `field` between columns `x` and rows `z`: the height (empty cells hold
/// the rest level already) and whether every corner with a non-zero weight is empty. Corners
/// of zero weight are skipped, so a sample on a cell centre returns that cell's height
/// exactly.
fn sample(field: &ReferenceField, x: Split, z: Split) -> (f64, bool) {
    let ((n0, n1, fx), (m0, m1, fz)) = (x, z);
    let corners = [
        (n0, m0, (1.0 - fx) * (1.0 - fz)),
        (n1, m0, fx * (1.0 - fz)),
        (n0, m1, (1.0 - fx) * fz),
        (n1, m1, fx * fz),
    ];
    let mut height = 0.0;
    let mut empty = true;
    for (n, m, weight) in corners {
        if weight != 0.0 {
            height += weight * field.height(n, m);
            empty &= field.empty_at(n, m);
        }
    }
    (height, empty)
}

fn validated(p: &ReferenceParams) {
    if let Err(error) = p.validate() {
        panic!("{error}");
    }
}

/// The ripple (SPEC §7, Algorithm 2b) at clock `tau`: the mean over the D directions of the
/// surging field of direction d (noise table `noise_tables[d]`, angle `angles_deg[d]`),
/// sampled bilinearly at each output cell.
///
/// `params` describes the output mesh: N × M cells over the **output** lengths
/// `length_x × length_z` (the blob's lengths), K slices, and every reconstruction setting.
/// Each direction's local grid has the same N, M, K and settings over the lengths
/// `length / s`, `s` = [`ripple_cover_scale`] (the frames must span the local `length_x`).
/// Output cell `(n, m)`, at `u = n + ½ − N/2`, `v = m + ½ − M/2` output cells from the
/// centre, samples local cell coordinates (cell centres at integers, `ρ = Δz/Δx`)
///
/// ```text
/// i = s · (cos θ · u + sin θ · ρ · v) + (N − 1)/2
/// j = s · (−sin θ · u / ρ + cos θ · v) + (M − 1)/2
/// ```
///
/// bilinearly, clamped at the grid's edges. The result is on the output mesh (its cells are
/// `Lx/N × Lz/M` of the output lengths). With D = 1 and θ = 0 it is [`heights`] bit for bit.
///
/// # Panics
/// If `angles_deg` is empty, its length differs from `noise_tables`'s, an angle is not
/// finite, a table's K differs from `params.slices`, `params` is invalid, or as [`heights`].
pub fn ripple_heights(
    frames: &[SurfaceFrame],
    noise_tables: &[NoiseTable],
    angles_deg: &[f64],
    tau: f64,
    params: &ReferenceParams,
) -> ReferenceField {
    validated(params);
    assert!(!angles_deg.is_empty(), "ripple_heights: no directions");
    assert_eq!(noise_tables.len(), angles_deg.len(), "ripple_heights: need one noise table per direction");
    let scale = ripple_cover_scale(angles_deg, params.length_x, params.length_z);
    let local =
        ReferenceParams { length_x: params.length_x / scale, length_z: params.length_z / scale, ..*params };
    let (columns, rows) = (params.columns, params.rows);
    let rho = params.cell_z() / params.cell_x();
    let mut sums = vec![0.0; columns * rows];
    let mut empty = vec![true; columns * rows];
    for (noise, &angle) in noise_tables.iter().zip(angles_deg) {
        let field = heights(frames, noise, tau, &local);
        let radians = angle.to_radians();
        let (sin, cos) = (radians.sin(), radians.cos());
        for m in 0..rows {
            let v = m as f64 + 0.5 - rows as f64 / 2.0;
            for n in 0..columns {
                let u = n as f64 + 0.5 - columns as f64 / 2.0;
                let i = scale * (cos * u + sin * rho * v) + (columns - 1) as f64 / 2.0;
                let j = scale * (-sin * u / rho + cos * v) + (rows - 1) as f64 / 2.0;
                let (height, corners_empty) =
                    sample(&field, split_clamped(i, columns), split_clamped(j, rows));
                sums[m * columns + n] += height;
                empty[m * columns + n] &= corners_empty;
            }
        }
    }
    let directions = angles_deg.len() as f64;
    let heights = sums
        .iter()
        .zip(&empty)
        .map(|(&sum, &empty)| if empty { params.rest_level } else { sum / directions })
        .collect();
    ReferenceField { columns, rows, heights, empty }
}

/// Outer radius `a e^{2πb}` of the whirlpool's annulus (unit domain).
pub fn spiral_outer_radius(a: f64, b: f64) -> f64 {
    a * (TAU * b).exp()
}

fn check_spiral(a: f64, b: f64) {
    assert!(
        a > 0.0 && a.is_finite() && b > 0.0 && b.is_finite(),
        "spiral: a = {a} and b = {b} must be positive and finite"
    );
}

/// The point of spiral parameter `t` on the spiral rotated by `phi` (radians):
/// `r = a e^{bt}`, `(X, Z) = r (cos(t + φ), sin(t + φ))`, on the unit domain centred at 0.
///
/// # Panics
/// If `a` or `b` is not positive and finite.
pub fn spiral_forward(a: f64, b: f64, t: f64, phi: f64) -> (f64, f64) {
    check_spiral(a, b);
    let r = a * (b * t).exp();
    let (sin, cos) = (t + phi).sin_cos();
    (r * cos, r * sin)
}

/// The inverse of [`spiral_forward`] on the annulus `a ≤ r ≤ a e^{2πb}`:
/// `t = ln(r/a)/b` (in `[0, 2π]`) and the slice angle `φ = (θ − t) mod 2π` (in `[0, 2π)`),
/// `θ = atan2(Z, X)`. `None` outside the annulus (or for a non-finite point).
///
/// # Panics
/// If `a` or `b` is not positive and finite.
pub fn spiral_inverse(a: f64, b: f64, x: f64, z: f64) -> Option<(f64, f64)> {
    check_spiral(a, b);
    let r = x.hypot(z);
    if !(r >= a && r <= spiral_outer_radius(a, b)) {
        return None;
    }
    let t = ((r / a).ln() / b).clamp(0.0, TAU);
    let phi = (z.atan2(x) - t).rem_euclid(TAU);
    // rem_euclid of a tiny negative angle can round up to 2π itself.
    Some((t, if phi < TAU { phi } else { 0.0 }))
}

/// The Jacobian determinant of [`spiral_forward`] with respect to `(t, φ)`:
/// `∂(X, Z)/∂(t, φ) = b r²` with `r = a e^{bt}`, positive everywhere (the map is a bijection
/// from `[0, 2π] × [0, 2π)` onto the annulus).
///
/// # Panics
/// If `a` or `b` is not positive and finite.
pub fn spiral_jacobian(a: f64, b: f64, t: f64) -> f64 {
    check_spiral(a, b);
    let r = a * (b * t).exp();
    b * r * r
}

/// The whirlpool's map from output cells to the parameter plane (`docs/decisions.md`).
#[derive(Debug, Clone, Copy)]
struct Spiral {
    a: f64,
    b: f64,
    plane_columns: usize,
    slices: usize,
    columns: usize,
    rows: usize,
}

impl Spiral {
    /// `(c, κ)` of output cell `(n, m)`, unclamped (`c ∈ [−½, N − ½]`, `κ ∈ [0, K)`), or
    /// `None` outside the annulus: the cell centre on the unit square
    /// `X = (n + ½)/N_out − ½`, `Z = (m + ½)/M_out − ½`, then [`spiral_inverse`],
    /// `c = N (1 − t/2π) − ½` and `κ = φ·K/2π`.
    fn plane_point(&self, n: usize, m: usize) -> Option<(f64, f64)> {
        let x = (n as f64 + 0.5) / self.columns as f64 - 0.5;
        let z = (m as f64 + 0.5) / self.rows as f64 - 0.5;
        let (t, phi) = spiral_inverse(self.a, self.b, x, z)?;
        Some((self.plane_columns as f64 * (1.0 - t / TAU) - 0.5, phi * self.slices as f64 / TAU))
    }
}

/// The whirlpool (SPEC §7) at clock `tau` on an output mesh of `columns × rows` cells.
///
/// The parameter plane is [`heights`] with `params_plane`: its N columns along the simulated
/// x and `rows == slices` = K rows, row r centred on real slice r. Output cell `(n, m)` is
/// read on the unit square, `X = (n + ½)/N_out − ½`, `Z = (m + ½)/M_out − ½`; inside the
/// annulus ([`spiral_inverse`] gives `t` and `φ`) it samples the plane bilinearly at column
/// `c = N (1 − t/2π) − ½` (clamped to `[0, N − 1]`) and row `κ = φ·K/2π` (periodic: row K is
/// row 0). Outside the annulus the height is `params_plane.rest_level` and the cell is not
/// empty.
///
/// # Panics
/// If `params_plane` is invalid, its `rows` differs from its `slices`, `columns` or `rows` is
/// outside `1 ..= 2^20`, the spiral is not positive and finite, or as [`heights`].
#[allow(clippy::too_many_arguments, reason = "the plane, the spiral and the output mesh are separate inputs")]
pub fn whirlpool_heights(
    frames: &[SurfaceFrame],
    noise: &NoiseTable,
    tau: f64,
    params_plane: &ReferenceParams,
    spiral_a: f64,
    spiral_b: f64,
    columns: usize,
    rows: usize,
) -> ReferenceField {
    validated(params_plane);
    assert_eq!(
        params_plane.rows, params_plane.slices,
        "whirlpool_heights: the parameter plane has one row per real slice (rows = K)"
    );
    assert!(
        (1..=MAX_SIDE).contains(&columns) && (1..=MAX_SIDE).contains(&rows),
        "whirlpool_heights: output mesh {columns} × {rows} outside 1 ..= 2^20"
    );
    check_spiral(spiral_a, spiral_b);
    let plane = heights(frames, noise, tau, params_plane);
    let (plane_columns, slices) = (params_plane.columns, params_plane.slices);
    let rest = params_plane.rest_level;
    let spiral = Spiral { a: spiral_a, b: spiral_b, plane_columns, slices, columns, rows };
    let cells = (0..rows).flat_map(|m| (0..columns).map(move |n| (n, m)));
    let (heights, empty) = cells
        .map(|(n, m)| {
            let Some((c, kappa)) = spiral.plane_point(n, m) else {
                return (rest, false);
            };
            let (height, empty) =
                sample(&plane, split_clamped(c, plane_columns), split_periodic(kappa, slices));
            if empty { (rest, true) } else { (height, false) }
        })
        .unzip();
    ReferenceField { columns, rows, heights, empty }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fbm::{NoiseParams, synthesize};
    use waveslice_frames::synthetic::SyntheticWave;

    const TAU_CLOCK: f64 = 7.3;
    const SPIRAL_A: f64 = 15.0 / 128.0;
    const SPIRAL_B: f64 = 25.0 / 128.0;

    fn noise(slices: usize, seed: u64) -> NoiseTable {
        synthesize(&NoiseParams {
            rows: 16,
            slices,
            cutoff: slices as f64 / 2.0,
            seed,
            ..NoiseParams::default()
        })
        .unwrap()
    }

    /// The synthetic wave (4 m tank), 32 frames.
    fn wave_frames() -> Vec<SurfaceFrame> {
        SyntheticWave { frames: 32, splashes_per_frame: 2, ..SyntheticWave::default() }.frames()
    }

    /// Every frame flat at `level` over `[0, length]`, 4 particles per cell of a 16-cell mesh.
    fn flat_frames(level: f64, length: f64) -> Vec<SurfaceFrame> {
        let count = 64;
        let frame = SurfaceFrame {
            surface: (0..count).map(|i| [(i as f64 + 0.5) / count as f64 * length, level]).collect(),
            splash: vec![[0.5 * length, level + 1.0, 0.0, 1.0]],
        };
        vec![frame; 8]
    }

    /// 16 × 16 cells over `length × length`, K = 32, noise rows spanning `frames` frames.
    fn small(length: f64, frames: usize) -> ReferenceParams {
        ReferenceParams {
            columns: 16,
            rows: 16,
            slices: 32,
            length_x: length,
            length_z: length,
            speed: (frames - 1) as f64 / 16.0,
            ..ReferenceParams::default()
        }
    }

    fn relative(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }

    /// The field must vary, or a wrong mapping could still match it.
    fn assert_not_trivial(field: &ReferenceField) {
        assert!(field.empty.iter().all(|&e| !e), "test field has empty cells");
        let (low, high) = field.heights.iter().fold((f64::MAX, f64::MIN), |(l, h), &y| (l.min(y), h.max(y)));
        assert!(high - low > 1e-3, "test field is flat ({low}..{high})");
    }

    #[test]
    fn cover_scale_matches_the_cover_condition_and_the_core() {
        assert_eq!(ripple_cover_scale(&[0.0], 4.0, 4.0), 1.0);
        assert_eq!(ripple_cover_scale(&[90.0], 4.0, 4.0), 1.0);
        let paper = 1.0 / (15f64.to_radians().cos() + 15f64.to_radians().sin());
        assert!(relative(ripple_cover_scale(&[15.0, -15.0], 1.0, 1.0), paper) <= 1e-15);
        assert!((paper - 0.8165).abs() < 1e-4);
        for (angles, lx, lz) in
            [(&[15.0, -15.0][..], 1.0, 1.0), (&[10.0, 35.0], 2.0, 0.7), (&[-60.0], 0.5, 3.0)]
        {
            let ours = ripple_cover_scale(angles, lx, lz);
            let core = waveslice_core::blob::ripple_scale(angles, lx, lz);
            assert!(relative(ours, core) <= 1e-15, "{angles:?} {lx}×{lz}: {ours} vs core {core}");
        }
    }

    #[test]
    fn ripple_one_direction_at_zero_equals_surging() {
        // SPEC §9: D = 1, θ = 0 equals the surging result (decisions.md: bit for bit).
        let frames = wave_frames();
        let p = small(4.0, frames.len());
        let table = noise(32, 3);
        let surging = heights(&frames, &table, TAU_CLOCK, &p);
        assert_not_trivial(&surging);
        let ripple = ripple_heights(&frames, std::slice::from_ref(&table), &[0.0], TAU_CLOCK, &p);
        assert_eq!((ripple.columns, ripple.rows), (16, 16));
        assert_eq!(ripple.empty, surging.empty);
        assert_eq!(ripple.heights, surging.heights);
        // Two identical directions average to the same field.
        let twice = ripple_heights(&frames, &[table.clone(), table], &[0.0, 0.0], TAU_CLOCK, &p);
        assert_eq!(twice.heights, surging.heights);
    }

    /// The local cell `(n, m, M − 1) ↦ (n_local, m_local)` an output cell must equal.
    type SourceCell = fn(usize, usize, usize) -> (usize, usize);

    #[test]
    fn ripple_quarter_turn_on_square_mesh_is_the_rotated_surging_field() {
        // SPEC §9: θ = 90° on a square mesh is the surging field rotated:
        // output (n, m) = local (m, M − 1 − n); and θ = −90°: output (n, m) = local (N − 1 − m, n).
        let frames = wave_frames();
        let p = small(4.0, frames.len());
        assert_eq!(ripple_cover_scale(&[90.0], p.length_x, p.length_z), 1.0);
        let table = noise(32, 5);
        let local = heights(&frames, &table, TAU_CLOCK, &p);
        assert_not_trivial(&local);
        let last = p.rows - 1;
        let cases: [(f64, SourceCell); 2] =
            [(90.0, |n, m, last| (m, last - n)), (-90.0, |n, m, last| (last - m, n))];
        for (angle, source) in cases {
            let turned = ripple_heights(&frames, std::slice::from_ref(&table), &[angle], TAU_CLOCK, &p);
            for m in 0..p.rows {
                for n in 0..p.columns {
                    let (ln, lm) = source(n, m, last);
                    let error = relative(turned.height(n, m), local.height(ln, lm));
                    assert!(error <= 1e-12, "θ = {angle}°, cell ({n}, {m}): relative error {error:e}");
                    assert_eq!(turned.empty_at(n, m), local.empty_at(ln, lm));
                }
            }
        }
    }

    #[test]
    fn ripple_samples_each_local_field_at_the_rotated_physical_position() {
        // The expected sample point is derived from physical positions, not from the cell
        // formula: the output cell centre (X, Z) in m from the domain centre, rotated into the
        // local frame, x' = cos θ·X + sin θ·Z, z' = −sin θ·X + cos θ·Z, then local cells
        // i = x'/Δx_local + (N − 1)/2, j = z'/Δz_local + (M − 1)/2. A non-square mesh over
        // a non-square domain, so that ρ ≠ 1 and s < 1 both matter.
        let frames = wave_frames();
        let angles = [15.0, -20.0];
        let (simulated_x, simulated_z) = (4.0, 2.0);
        let scale = ripple_cover_scale(&angles, simulated_x, simulated_z);
        assert!(scale < 0.9);
        let p = ReferenceParams {
            columns: 16,
            rows: 12,
            length_x: scale * simulated_x,
            length_z: scale * simulated_z,
            ..small(1.0, frames.len())
        };
        let tables = [noise(32, 0), noise(32, 1)];
        let field = ripple_heights(&frames, &tables, &angles, TAU_CLOCK, &p);
        let local = ReferenceParams { length_x: simulated_x, length_z: simulated_z, ..p };
        let locals: Vec<ReferenceField> =
            tables.iter().map(|table| heights(&frames, table, TAU_CLOCK, &local)).collect();
        for local_field in &locals {
            assert_not_trivial(local_field);
        }
        let bilinear = |f: &ReferenceField, i: f64, j: f64| {
            let (i, j) = (i.clamp(0.0, 15.0), j.clamp(0.0, 11.0));
            let (i0, j0) = (i.floor() as usize, j.floor() as usize);
            let (i1, j1) = ((i0 + 1).min(15), (j0 + 1).min(11));
            let (fi, fj) = (i - i0 as f64, j - j0 as f64);
            (f.height(i0, j0) * (1.0 - fi) + f.height(i1, j0) * fi) * (1.0 - fj)
                + (f.height(i0, j1) * (1.0 - fi) + f.height(i1, j1) * fi) * fj
        };
        for m in 0..p.rows {
            for n in 0..p.columns {
                let x = (n as f64 + 0.5) * p.cell_x() - p.length_x / 2.0;
                let z = (m as f64 + 0.5) * p.cell_z() - p.length_z / 2.0;
                let expected = angles
                    .iter()
                    .zip(&locals)
                    .map(|(&angle, local_field): (&f64, _)| {
                        let (sin, cos) = angle.to_radians().sin_cos();
                        let i = (cos * x + sin * z) / local.cell_x() + 7.5;
                        let j = (-sin * x + cos * z) / local.cell_z() + 5.5;
                        bilinear(local_field, i, j)
                    })
                    .sum::<f64>()
                    / 2.0;
                let error = relative(field.height(n, m), expected);
                assert!(error <= 1e-12, "cell ({n}, {m}): {} vs {expected}: {error:e}", field.height(n, m));
            }
        }
    }

    #[test]
    fn ripple_empty_cells_follow_the_non_zero_weight_corners() {
        // Particles only over the right half: the left half's windows are empty. With D = 1,
        // θ = 0 every sample is on a cell centre, so the flags are the surging ones; an empty
        // cell next to a non-empty one stays empty (its neighbour has zero weight).
        let frames: Vec<SurfaceFrame> = wave_frames()
            .into_iter()
            .map(|frame| SurfaceFrame {
                surface: frame.surface.into_iter().filter(|&[x, _]| x > 2.0).collect(),
                splash: vec![],
            })
            .collect();
        let p = small(4.0, frames.len());
        let table = noise(32, 7);
        let surging = heights(&frames, &table, TAU_CLOCK, &p);
        assert!(surging.empty_at(0, 0) && !surging.empty_at(15, 0), "test needs both kinds of cell");
        let ripple = ripple_heights(&frames, std::slice::from_ref(&table), &[0.0], TAU_CLOCK, &p);
        assert_eq!(ripple, surging);
        // Two directions, 0° and 180°: a cell is empty only if it is empty in both, and the
        // empty side enters the mean at the rest level.
        let both = ripple_heights(&frames, &[table.clone(), table.clone()], &[0.0, 180.0], TAU_CLOCK, &p);
        for m in 0..16 {
            for n in 0..16 {
                let (here, opposite) = ((n, m), (15 - n, 15 - m));
                assert_eq!(
                    both.empty_at(n, m),
                    surging.empty_at(here.0, here.1) && surging.empty_at(opposite.0, opposite.1)
                );
                let expected =
                    (surging.height(here.0, here.1) + surging.height(opposite.0, opposite.1)) / 2.0;
                assert!(relative(both.height(n, m), expected) <= 1e-12, "cell ({n}, {m})");
            }
        }
        assert!(both.empty.iter().any(|&e| !e) && surging.empty_at(0, 8) && !both.empty_at(0, 8));
        // Rotated, a sample between an empty and a filled cell is not empty.
        let turned = ripple_heights(&frames, std::slice::from_ref(&table), &[10.0], TAU_CLOCK, &p);
        let scale = ripple_cover_scale(&[10.0], 4.0, 4.0);
        let local = heights(
            &frames,
            &table,
            TAU_CLOCK,
            &ReferenceParams { length_x: 4.0 / scale, length_z: 4.0 / scale, ..p },
        );
        let empty_local = local.empty.iter().filter(|&&e| e).count();
        let empty_turned = turned.empty.iter().filter(|&&e| e).count();
        assert!(empty_turned > 0 && empty_turned < 256);
        for (&h, &e) in turned.heights.iter().zip(&turned.empty) {
            if e {
                assert_eq!(h, p.rest_level);
            }
        }
        assert!(empty_local > 0);
    }

    #[test]
    fn ripple_of_a_flat_surface_is_flat() {
        // SPEC §9 constant surface, through the ripple: two rotated directions, each with its
        // own noise, over a local grid of the simulated length 1 m.
        let level = 0.37;
        let frames = flat_frames(level, 1.0);
        let angles = [15.0, -15.0];
        let scale = ripple_cover_scale(&angles, 1.0, 1.0);
        let p = small(scale, frames.len());
        let tables = [noise(32, 0), noise(32, 1)];
        let field = ripple_heights(&frames, &tables, &angles, TAU_CLOCK, &p);
        for (index, (&h, &empty)) in field.heights.iter().zip(&field.empty).enumerate() {
            assert!(!empty, "cell {index} empty");
            assert!((h - level).abs() <= 1e-12 * level, "cell {index}: {h} ≠ {level}");
        }
    }

    #[test]
    fn whirlpool_of_a_flat_surface_is_flat_inside_the_annulus_and_rest_outside() {
        let level = 0.37;
        let frames = flat_frames(level, 1.0);
        let plane = ReferenceParams { rest_level: 0.05, ..small(1.0, frames.len()) };
        let plane = ReferenceParams { rows: plane.slices, ..plane };
        let table = noise(32, 2);
        let (columns, rows) = (16, 16);
        let field = whirlpool_heights(&frames, &table, TAU_CLOCK, &plane, SPIRAL_A, SPIRAL_B, columns, rows);
        assert_eq!((field.columns, field.rows), (columns, rows));
        let outer = SPIRAL_A * (TAU * SPIRAL_B).exp();
        let (mut inside, mut outside) = (0, 0);
        for m in 0..rows {
            for n in 0..columns {
                let (x, z) = ((n as f64 + 0.5) / 16.0 - 0.5, (m as f64 + 0.5) / 16.0 - 0.5);
                let r = (x * x + z * z).sqrt();
                let h = field.height(n, m);
                assert!(!field.empty_at(n, m), "cell ({n}, {m}) empty");
                if r >= SPIRAL_A && r <= outer {
                    inside += 1;
                    assert!((h - level).abs() <= 1e-12 * level, "cell ({n}, {m}) inside: {h}");
                } else {
                    outside += 1;
                    assert_eq!(h, plane.rest_level, "cell ({n}, {m}) outside");
                }
            }
        }
        assert!(inside > 100 && outside > 20, "annulus {inside} cells, outside {outside}");
    }

    #[test]
    fn whirlpool_samples_the_parameter_plane_along_the_spiral() {
        // A wave along x: the plane varies by column, so the output must follow c(t).
        let frames = wave_frames();
        let plane = ReferenceParams { rows: 32, ..small(4.0, frames.len()) };
        let table = noise(32, 4);
        let field = whirlpool_heights(&frames, &table, TAU_CLOCK, &plane, SPIRAL_A, SPIRAL_B, 16, 16);
        let surging = heights(&frames, &table, TAU_CLOCK, &plane);
        assert_not_trivial(&surging);
        let (low, high) =
            surging.heights.iter().fold((f64::MAX, f64::MIN), |(l, h), &y| (l.min(y), h.max(y)));
        let mut spread = (f64::MAX, f64::MIN);
        for m in 0..16 {
            for n in 0..16 {
                let (x, z) = ((n as f64 + 0.5) / 16.0 - 0.5, (m as f64 + 0.5) / 16.0 - 0.5);
                if spiral_inverse(SPIRAL_A, SPIRAL_B, x, z).is_some() {
                    let h = field.height(n, m);
                    assert!(h >= low - 1e-12 && h <= high + 1e-12, "({n}, {m}): {h} outside the plane");
                    spread = (spread.0.min(h), spread.1.max(h));
                }
            }
        }
        assert!(spread.1 - spread.0 > 1e-3, "whirlpool field inside the annulus is flat");
    }

    #[test]
    fn whirlpool_plane_point_lies_on_its_spiral() {
        // Back from (c, κ): t = 2π (1 − (c + ½)/N) (simulation x → t = 2π(1 − x/Lx)) and the
        // slice angle φ = 2πκ/K; the forward spiral map must land on the cell centre.
        let spiral =
            Spiral { a: SPIRAL_A, b: SPIRAL_B, plane_columns: 24, slices: 32, columns: 40, rows: 36 };
        let mut inside = 0;
        for m in 0..36 {
            for n in 0..40 {
                let Some((c, kappa)) = spiral.plane_point(n, m) else { continue };
                inside += 1;
                assert!(
                    (-0.5..=23.5).contains(&c) && (0.0..32.0).contains(&kappa),
                    "({n}, {m}): ({c}, {kappa})"
                );
                let t = TAU * (1.0 - (c + 0.5) / 24.0);
                let (x, z) = spiral_forward(SPIRAL_A, SPIRAL_B, t, TAU * kappa / 32.0);
                let (x0, z0) = ((n as f64 + 0.5) / 40.0 - 0.5, (m as f64 + 0.5) / 36.0 - 0.5);
                assert!((x - x0).abs() <= 1e-12 && (z - z0).abs() <= 1e-12, "({n}, {m}) → ({x}, {z})");
            }
        }
        assert!(inside > 500);
    }

    #[test]
    fn whirlpool_of_a_wave_along_x_follows_the_spiral_parameter() {
        // F = 0: the plane is one column profile in every row, so the whirlpool at a cell is
        // that profile at c = N (1 − t/2π) − ½, t = ln(r/a)/b from the cell's own radius.
        let frames = wave_frames();
        let plane = ReferenceParams { rows: 32, fluctuation: 0.0, ..small(4.0, frames.len()) };
        let table = noise(32, 6);
        let field = whirlpool_heights(&frames, &table, TAU_CLOCK, &plane, SPIRAL_A, SPIRAL_B, 20, 20);
        let profile = heights(&frames, &table, TAU_CLOCK, &plane);
        assert_not_trivial(&profile);
        let outer = spiral_outer_radius(SPIRAL_A, SPIRAL_B);
        for m in 0..20 {
            for n in 0..20 {
                let (x, z) = ((n as f64 + 0.5) / 20.0 - 0.5, (m as f64 + 0.5) / 20.0 - 0.5);
                let r = (x * x + z * z).sqrt();
                if r < SPIRAL_A || r > outer {
                    continue;
                }
                let t = (r / SPIRAL_A).ln() / SPIRAL_B;
                let c = (16.0 * (1.0 - t / TAU) - 0.5).clamp(0.0, 15.0);
                let (lower, fraction) = (c.floor() as usize, c - c.floor());
                let upper = (lower + 1).min(15);
                let expected =
                    profile.height(lower, 0) * (1.0 - fraction) + profile.height(upper, 0) * fraction;
                let error = relative(field.height(n, m), expected);
                assert!(error <= 1e-12, "cell ({n}, {m}): {} vs {expected}", field.height(n, m));
            }
        }
    }

    #[test]
    fn periodic_split_wraps_row_k_to_row_0() {
        assert_eq!(split_periodic(31.25, 32), (31, 0, 0.25));
        assert_eq!(split_periodic(32.0, 32), (0, 1, 0.0));
        assert_eq!(split_periodic(-0.5, 32), (31, 0, 0.5));
        assert_eq!(split_periodic(-1e-300, 32), (0, 1, 0.0));
        assert_eq!(split_clamped(-0.3, 16), (0, 1, 0.0));
        assert_eq!(split_clamped(15.7, 16), (15, 15, 0.0));
        assert_eq!(split_clamped(0.0, 1), (0, 0, 0.0));
    }

    fn annulus_grid() -> impl Iterator<Item = (f64, f64)> {
        (0..48).flat_map(|i| (0..64).map(move |k| ((i as f64 + 0.5) / 48.0 * TAU, k as f64 / 64.0 * TAU)))
    }

    fn angle_difference(a: f64, b: f64) -> f64 {
        let d = (a - b).rem_euclid(TAU);
        d.min(TAU - d)
    }

    #[test]
    fn spiral_inverse_after_forward_is_the_identity() {
        for (t, phi) in annulus_grid() {
            let (x, z) = spiral_forward(SPIRAL_A, SPIRAL_B, t, phi);
            let (t2, phi2) = spiral_inverse(SPIRAL_A, SPIRAL_B, x, z).expect("inside the annulus");
            assert!((t2 - t).abs() <= 1e-12, "t {t} → {t2}");
            assert!(angle_difference(phi2, phi) <= 1e-12, "φ {phi} → {phi2}");
            assert!((0.0..TAU).contains(&phi2));
        }
    }

    #[test]
    fn spiral_forward_after_inverse_is_the_identity() {
        let outer = spiral_outer_radius(SPIRAL_A, SPIRAL_B);
        let (mut inside, mut outside) = (0, 0);
        for m in 0..97 {
            for n in 0..97 {
                let (x, z) = ((n as f64 + 0.5) / 97.0 - 0.5, (m as f64 + 0.5) / 97.0 - 0.5);
                let r = x.hypot(z);
                match spiral_inverse(SPIRAL_A, SPIRAL_B, x, z) {
                    Some((t, phi)) => {
                        inside += 1;
                        assert!((0.0..=TAU).contains(&t));
                        let (x2, z2) = spiral_forward(SPIRAL_A, SPIRAL_B, t, phi);
                        assert!(
                            (x2 - x).abs() <= 1e-12 && (z2 - z).abs() <= 1e-12,
                            "({x}, {z}) → ({x2}, {z2})"
                        );
                    }
                    None => {
                        outside += 1;
                        assert!(r < SPIRAL_A || r > outer, "({x}, {z}) at r = {r} refused");
                    }
                }
            }
        }
        assert!(inside > 1000 && outside > 1000);
    }

    #[test]
    fn spiral_jacobian_is_b_r_squared_and_positive() {
        let step = 1e-5;
        for (t, phi) in annulus_grid() {
            let jacobian = spiral_jacobian(SPIRAL_A, SPIRAL_B, t);
            let (x, z) = spiral_forward(SPIRAL_A, SPIRAL_B, t, phi);
            let r = x.hypot(z);
            assert!(jacobian > 0.0);
            assert!(relative(jacobian, SPIRAL_B * r * r) <= 1e-12, "t = {t}: {jacobian} vs b r²");
            // Central differences of the forward map: error O(step²) + rounding/step.
            let at = |t, phi| spiral_forward(SPIRAL_A, SPIRAL_B, t, phi);
            let ((xp, zp), (xm, zm)) = (at(t + step, phi), at(t - step, phi));
            let (dx_dt, dz_dt) = ((xp - xm) / (2.0 * step), (zp - zm) / (2.0 * step));
            let ((xp, zp), (xm, zm)) = (at(t, phi + step), at(t, phi - step));
            let (dx_dphi, dz_dphi) = ((xp - xm) / (2.0 * step), (zp - zm) / (2.0 * step));
            let numeric = dx_dt * dz_dphi - dx_dphi * dz_dt;
            assert!(relative(numeric, jacobian) <= 1e-6, "t = {t}, φ = {phi}: {numeric} vs {jacobian}");
        }
    }
}
