//! Point queries: the height at any `(x, z)` and integer surface normals of a mesh row.
//!
//! # Coordinates
//!
//! A query point is in **Q16.16 cells** (`i32`, 65 536 = one cell): `x_q16` along the mesh's
//! N columns, `z_q16` along its M rows. The mesh covers `0 ..= N · 2^16` by `0 ..= M · 2^16`
//! (both ends included); cell `(n, m)` has its centre at `((n + ½) · 2^16, (m + ½) · 2^16)`,
//! i.e. `x_q16 = n · 65536 + 32768`. In metres, `x = x_q16 / 2^16 · Lx / N` and
//! `z = z_q16 / 2^16 · Lz / M` (the blob's lengths). A point outside the mesh is
//! [`QueryError::OutsideMesh`], never a panic; a point between the mesh's edge and the
//! outermost cell centres is clamped to those centres (the field is constant out there).
//!
//! # Heights
//!
//! [`Surge::height_at`](crate::Surge::height_at) interpolates bilinearly between the
//! four cell centres around the point ([`QueryPoint::locate`], [`QueryPoint::blend`]): with
//! the fractions `fx, fz` in Q0.16, the exact sum `Σ h · w_x · w_z` (`i64`, weights summing to
//! 2^32) is rounded once, half up: `h = floor((Σ + 2^31) / 2^32)`. So the result always lies
//! between the smallest and the largest corner, and at a cell centre (`fx = fz = 0`) it *is*
//! that cell, which the surge reconstructs exactly as [`row`](crate::Surge::row) does.
//!
//! Cost: one z window per corner row and column: a corner is skipped when its weight is 0,
//! and the two corners of a row share one pass over its window, so a query costs one window
//! pass at a cell centre and two in general, about `2 · L` record loads for `L` lines in a
//! window. Integers only, no allocation.
//!
//! # Normals
//!
//! [`HeightField::normals_row`](crate::HeightField::normals_row) gives the unit normal of
//! every cell of a mesh row in **Q1.14** (`[i16; 3]`, 16 384 = 1.0), ordered `(x, y, z)` with
//! y up: `(−∂h/∂x, 1, −∂h/∂z) / |…|`. The slopes come from differences of heights in quanta:
//! central (`h[n+1] − h[n−1]` over two cells) inside, one-sided (`h[n+1] − h[n]` or
//! `h[n] − h[n−1]` over one cell) at the mesh's edges, and 0 along an axis of one cell. The
//! metres per quantum over the metres per cell are converted once, by [`SlopeScale::new`], to
//! Q32 integers; per cell, each slope is rounded to Q16.16 (half up), the length is
//! `floor(sqrt(gx² + gz² + 2^32))` ([`u64::isqrt`]) and each component is rounded half up.
//! Each component is within 2^−14 (one unit) of the exact unit normal of the same
//! differences; slopes steeper than 32 768 are clamped to it (the normal is then horizontal
//! to within 2^−15).

use crate::blob::HeaderFields;
use crate::fixed_point::div_round_half_up;

/// One cell in Q16.16: `1 << 16`.
const CELL_Q16: i64 = 1 << 16;
/// Slopes are clamped to `±SLOPE_LIMIT_Q16` (32 768 in Q16.16), so that `gx² + gz² + 2^32`
/// fits `u64`.
const SLOPE_LIMIT_Q16: i64 = 1 << 31;
/// [`SlopeScale`] values are capped at this (8 192 slope per quantum, Q32), so that a
/// difference (< 2^16) times the scale stays within `div_round_half_up`'s 2^61.
const SCALE_LIMIT_Q32: u64 = 1 << 45;

/// A point query that failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QueryError {
    /// The point lies outside `0 ..= columns` cells along x or `0 ..= rows` cells along z.
    OutsideMesh {
        /// The x asked for, Q16.16 cells.
        x_q16: i32,
        /// The z asked for, Q16.16 cells.
        z_q16: i32,
        /// Mesh columns N (the x extent in cells).
        columns: u32,
        /// Mesh rows M (the z extent in cells).
        rows: u32,
    },
}

impl core::fmt::Display for QueryError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            QueryError::OutsideMesh { x_q16, z_q16, columns, rows } => write!(
                f,
                "point (x, z) = ({}, {}) cells (Q16.16 {}, {}) is outside the mesh, which spans x 0..={} and z 0..={} cells",
                Q16Cells(x_q16),
                Q16Cells(z_q16),
                x_q16,
                z_q16,
                columns,
                rows
            ),
        }
    }
}

impl core::error::Error for QueryError {}

/// A Q16.16 number printed in decimal with five fractional digits (integers only).
struct Q16Cells(i32);

impl core::fmt::Display for Q16Cells {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let v = self.0 as i64;
        let sign = if v < 0 { "-" } else { "" };
        let a = v.unsigned_abs();
        // floor(frac · 10^5 / 2^16 + ½): the nearest five-digit fraction.
        let mut whole = a >> 16;
        let mut frac = ((a & 0xffff) * 100_000 + (1 << 15)) >> 16;
        if frac == 100_000 {
            whole += 1;
            frac = 0;
        }
        write!(f, "{sign}{whole}.{frac:05}")
    }
}

/// Where a query point falls: its four surrounding cell centres and its bilinear fractions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct QueryPoint {
    /// Columns `n0 <= n1` of the centres left and right of the point (`n1 = n0 + 1`, or
    /// `n1 = n0` at the last centre and beyond).
    pub columns: [u16; 2],
    /// Mesh rows `m0 <= m1` of the centres below and above the point (same rule).
    pub rows: [u16; 2],
    /// The point's fraction of the way from column n0's centre to n1's, Q0.16 (`0..65536`).
    pub fx_q16: u32,
    /// The point's fraction of the way from row m0's centre to m1's, Q0.16 (`0..65536`).
    pub fz_q16: u32,
}

/// The corners and fraction along one axis of `cells` cells (1..=4096), or `None` outside.
const fn locate_axis(v_q16: i32, cells: u32) -> Option<(u16, u16, u32)> {
    let v = v_q16 as i64;
    let cells = cells as i64;
    if cells < 1 || v < 0 || v > cells * CELL_Q16 {
        return None;
    }
    // Relative to the first centre, clamped to the outermost centres.
    let mut u = v - CELL_Q16 / 2;
    if u < 0 {
        u = 0;
    }
    let last = (cells - 1) * CELL_Q16;
    if u > last {
        u = last;
    }
    let n0 = u >> 16;
    let n1 = if n0 + 1 < cells { n0 + 1 } else { n0 };
    // 0 <= n0 <= n1 < cells <= 4096 and 0 <= u & 0xffff < 2^16: all casts are exact.
    Some((n0 as u16, n1 as u16, (u & 0xffff) as u32))
}

impl QueryPoint {
    /// Locates `(x_q16, z_q16)` (Q16.16 cells, see the module docs) on a `columns × rows`
    /// mesh, clamping between the edge and the outermost centres; a point past the mesh's
    /// extent is [`QueryError::OutsideMesh`].
    pub const fn locate(x_q16: i32, z_q16: i32, columns: u32, rows: u32) -> Result<QueryPoint, QueryError> {
        match (locate_axis(x_q16, columns), locate_axis(z_q16, rows)) {
            (Some((n0, n1, fx_q16)), Some((m0, m1, fz_q16))) => {
                Ok(QueryPoint { columns: [n0, n1], rows: [m0, m1], fx_q16, fz_q16 })
            }
            _ => Err(QueryError::OutsideMesh { x_q16, z_q16, columns, rows }),
        }
    }

    /// The bilinear blend of the corner heights `h[row][column]` (`h[0][0]` at `(n0, m0)`,
    /// `h[0][1]` at `(n1, m0)`, `h[1][0]` at `(n0, m1)`): `floor((Σ h · w_x · w_z + 2^31) /
    /// 2^32)` with `w_x = 2^16 − fx` or `fx`, `w_z` likewise. Exact in `i64` (each term is
    /// below 2^47 in magnitude); the result lies between the smallest and largest corner.
    pub const fn blend(&self, h: [[i16; 2]; 2]) -> i16 {
        let fx = self.fx_q16 as i64 & 0xffff;
        let fz = self.fz_q16 as i64 & 0xffff;
        let (wx0, wz0) = (CELL_Q16 - fx, CELL_Q16 - fz);
        let lower = h[0][0] as i64 * wx0 + h[0][1] as i64 * fx;
        let upper = h[1][0] as i64 * wx0 + h[1][1] as i64 * fx;
        let sum = lower * wz0 + upper * fz;
        // A convex combination of i16 values, rounded: within i16.
        ((sum + (1 << 31)) >> 32) as i16
    }
}

/// Metres per height quantum over metres per cell along x and z, in Q32, converted once from
/// the blob's lengths and height quantum (the only floating-point step of the normals).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SlopeScale {
    /// `round(quantum / (Lx / N) · 2^32)`, at most 2^45.
    pub x_q32: u64,
    /// `round(quantum / (Lz / M) · 2^32)`, at most 2^45.
    pub z_q32: u64,
}

impl SlopeScale {
    /// The scale for a `columns × rows` mesh of the blob whose header is `fields` (its
    /// `length_x`, `length_z` and `height_quantum`; `columns`, `rows` >= 1, else treated as 1).
    pub fn new(fields: &HeaderFields, columns: u32, rows: u32) -> SlopeScale {
        let q32 = |length: f64, cells: u32| -> u64 {
            let ratio = fields.height_quantum * cells.max(1) as f64 / length;
            let scaled = libm::floor(ratio * 4_294_967_296.0 + 0.5);
            if scaled.is_nan() || scaled <= 0.0 {
                0
            } else if scaled >= SCALE_LIMIT_Q32 as f64 {
                SCALE_LIMIT_Q32
            } else {
                scaled as u64
            }
        };
        SlopeScale { x_q32: q32(fields.length_x, columns), z_q32: q32(fields.length_z, rows) }
    }
}

/// A slope in Q16.16 from a height difference `dh` (quanta) over `span` cells (1 or 2) and a
/// scale (Q32): `round(dh · scale / (span · 2^16))`, half up, clamped to ±32 768.
pub(crate) const fn slope_q16(dh: i32, span: u32, scale_q32: u64) -> i64 {
    let scale = if scale_q32 > SCALE_LIMIT_Q32 { SCALE_LIMIT_Q32 } else { scale_q32 };
    // |dh| < 2^16 for i16 heights, scale <= 2^45: the product stays below 2^61.
    let g = div_round_half_up(dh as i64 * scale as i64, (if span == 0 { 1 } else { span }) << 16);
    if g > SLOPE_LIMIT_Q16 {
        SLOPE_LIMIT_Q16
    } else if g < -SLOPE_LIMIT_Q16 {
        -SLOPE_LIMIT_Q16
    } else {
        g
    }
}

/// The unit normal `(−gx, 1, −gz) / |…|` in Q1.14 of the surface whose slopes are the
/// differences `dh_x` over `span_x` cells and `dh_z` over `span_z` cells (see the module
/// docs for the rounding): `y` is in `1..=16384`, `x` and `z` in `−16384..=16384`.
pub const fn unit_normal(dh_x: i32, span_x: u32, dh_z: i32, span_z: u32, scale: SlopeScale) -> [i16; 3] {
    let gx = slope_q16(dh_x, span_x, scale.x_q32);
    let gz = slope_q16(dh_z, span_z, scale.z_q32);
    // gx², gz² <= 2^62: the sum with 2^32 fits u64, and its root (>= 2^16) fits u32.
    let len2 = (gx * gx) as u64 + (gz * gz) as u64 + (1u64 << 32);
    let len = len2.isqrt() as u32;
    // |g| << 14 <= 2^45 and len < 2^32: exact; |g| <= len, so each component fits i16.
    [
        div_round_half_up(-gx << 14, len) as i16,
        div_round_half_up(CELL_Q16 << 14, len) as i16,
        div_round_half_up(-gz << 14, len) as i16,
    ]
}

/// The difference and span of the slope at index `i` of a line of `len` values read by `at`
/// (central inside, one-sided at the ends, `(0, 1)` for one value).
fn difference(i: usize, len: usize, at: impl Fn(usize) -> i16) -> (i32, u32) {
    if len < 2 {
        (0, 1)
    } else if i == 0 {
        (at(1) as i32 - at(0) as i32, 1)
    } else if i + 1 >= len {
        (at(i) as i32 - at(i - 1) as i32, 1)
    } else {
        (at(i + 1) as i32 - at(i - 1) as i32, 2)
    }
}

/// The normals of row `m` from the heights of rows `m − 1, m, m + 1` (`below`, `centre`,
/// `above`; at the edges, `below` or `above` is the centre row itself and the difference is
/// one-sided). `rows` is M. Shared by every scene through
/// [`HeightField::normals_row`](crate::HeightField::normals_row).
pub(crate) fn normals_from_rows<const N: usize>(
    rows: [&[i16; N]; 3],
    m: usize,
    mesh_rows: usize,
    scale: SlopeScale,
    normals: &mut [[i16; 3]; N],
) {
    let [below, centre, above] = rows;
    let z_span = if mesh_rows < 2 {
        0
    } else if m == 0 || m + 1 >= mesh_rows {
        1
    } else {
        2
    };
    for (n, normal) in normals.iter_mut().enumerate() {
        let (dh_x, span_x) = difference(n, N, |i| centre.get(i).copied().unwrap_or(0));
        let (dh_z, span_z) = match (below.get(n), above.get(n)) {
            (Some(&b), Some(&a)) if z_span > 0 => (a as i32 - b as i32, z_span),
            _ => (0, 1),
        };
        *normal = unit_normal(dh_x, span_x, dh_z, span_z, scale);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIT: SlopeScale = SlopeScale { x_q32: 1 << 32, z_q32: 1 << 32 };

    #[test]
    fn locate_clamps_between_the_outermost_centres_and_refuses_points_outside() {
        let p = QueryPoint::locate(0, 16 << 16, 16, 16).unwrap();
        assert_eq!((p.columns, p.rows, p.fx_q16, p.fz_q16), ([0, 1], [15, 15], 0, 0));
        let p = QueryPoint::locate(3 << 16 | 1 << 15, (5 << 16) + (3 << 14), 16, 16).unwrap();
        assert_eq!((p.columns, p.rows, p.fx_q16, p.fz_q16), ([3, 4], [5, 6], 0, 1 << 14));
        for (x, z) in [(-1, 0), (0, -1), ((16 << 16) + 1, 0), (0, (16 << 16) + 1), (i32::MIN, i32::MAX)] {
            assert!(
                matches!(QueryPoint::locate(x, z, 16, 16), Err(QueryError::OutsideMesh { .. })),
                "{x} {z}"
            );
        }
        let one = QueryPoint::locate(1 << 16, 1 << 15, 1, 1).unwrap();
        assert_eq!((one.columns, one.rows, one.fx_q16), ([0, 0], [0, 0], 0));
    }

    #[test]
    fn blend_rounds_half_up_and_stays_between_the_corners() {
        let p = |fx, fz| QueryPoint { columns: [0, 1], rows: [0, 1], fx_q16: fx, fz_q16: fz };
        assert_eq!(p(1 << 15, 0).blend([[0, 1], [0, 1]]), 1); // ½ rounds up
        assert_eq!(p(1 << 15, 0).blend([[-1, 0], [0, 0]]), 0); // −½ rounds up
        assert_eq!(p(1 << 15, 1 << 15).blend([[10, 20], [30, 40]]), 25);
        let extremes = [[i16::MIN, i16::MAX], [i16::MAX, i16::MIN]];
        for fx in (0..65536).step_by(4099) {
            for fz in (0..65536).step_by(3001) {
                let _ = p(fx, fz).blend(extremes);
                assert_eq!(p(fx, fz).blend([[7, 7], [7, 7]]), 7);
            }
        }
    }

    #[test]
    fn unit_normals_match_the_float_normal_within_one_unit() {
        for (dh_x, span_x, dh_z, span_z) in [
            (0, 1, 0, 1),
            (1, 1, 0, 1),
            (-3, 2, 5, 2),
            (40, 2, -7, 1),
            (65_535, 1, -65_535, 1),
            (100, 2, 100, 2),
        ] {
            for scale in [UNIT, SlopeScale { x_q32: 12_345_678, z_q32: 987_654_321 }] {
                let got = unit_normal(dh_x, span_x, dh_z, span_z, scale);
                let gx = dh_x as f64 * scale.x_q32 as f64 / 2f64.powi(32) / span_x as f64;
                let gz = dh_z as f64 * scale.z_q32 as f64 / 2f64.powi(32) / span_z as f64;
                let len = (gx * gx + gz * gz + 1.0).sqrt();
                let want = [-gx / len, 1.0 / len, -gz / len];
                for (g, w) in got.iter().zip(want) {
                    assert!((*g as f64 / 16384.0 - w).abs() <= 1.0 / 16384.0, "{got:?} vs {want:?}");
                }
            }
        }
        assert_eq!(unit_normal(0, 1, 0, 1, UNIT), [0, 16384, 0]);
    }

    #[test]
    fn q16_cells_print_in_decimal() {
        extern crate std;
        use std::string::ToString;
        assert_eq!(Q16Cells(3 << 15).to_string(), "1.50000");
        assert_eq!(Q16Cells(-1).to_string(), "-0.00002");
        assert_eq!(Q16Cells(i32::MIN).to_string(), "-32768.00000");
        assert_eq!(Q16Cells(0xffff).to_string(), "0.99998");
    }
}
