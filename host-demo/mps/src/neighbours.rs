//! Cell-list neighbour search.
//!
//! The domain is cut into square cells of the largest interaction radius; a particle's
//! neighbours lie in its own and the eight surrounding cells. Particles are bucketed with a
//! stable counting sort; each list is in ascending particle index, so every sum over
//! neighbours is the same on every run and every thread count.

use rayon::prelude::*;

use super::particles::{Kind, Rect};

/// Particles per parallel work item: big enough to amortise scheduling, small enough to balance.
pub const CHUNK: usize = 512;

/// Per-particle chunked parallel map in index order.
pub fn map_particles<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    (0..n).into_par_iter().with_min_len(CHUNK).map(f).collect()
}

/// `b − a` and its squared length: radius tests on `r²` skip the square root for the
/// neighbours outside the smaller radii.
#[inline]
#[must_use]
pub fn offset(a: [f64; 2], b: [f64; 2]) -> ([f64; 2], f64) {
    let d = [b[0] - a[0], b[1] - a[1]];
    (d, d[0] * d[0] + d[1] * d[1])
}

/// `w(r)` from `r²`, with the square root only inside the support.
#[inline]
#[must_use]
pub fn weight_squared(r2: f64, re: f64) -> f64 {
    if r2 < re * re && r2 > 0.0 { re / r2.sqrt() - 1.0 } else { 0.0 }
}

/// The neighbours `j` of particle `i` that lie within `re` and satisfy `wanted`, in list
/// order, with `r_j − r_i`, `r²` and `w(r)`: the loop every MPS operator shares.
#[inline]
pub fn neighbours_within<'a>(
    list: &'a NeighbourList,
    pos: &'a [[f64; 2]],
    kind: &'a [Kind],
    i: usize,
    re: f64,
    wanted: fn(Kind) -> bool,
) -> impl Iterator<Item = (usize, [f64; 2], f64, f64)> + 'a {
    list.of(i).iter().map(|&j| j as usize).filter(move |&j| wanted(kind[j])).filter_map(move |j| {
        let (d, r2) = offset(pos[i], pos[j]);
        let w = weight_squared(r2, re);
        (w != 0.0).then_some((j, d, r2, w))
    })
}

/// The pressure-solve neighbours (water, inflow, outflow and wall particles, no dummies)
/// of particle `i` within `re`: the viscosity, divergence and gradient models' loop.
#[inline]
pub fn pressure_neighbours<'a>(
    list: &'a NeighbourList,
    pos: &'a [[f64; 2]],
    kind: &'a [Kind],
    i: usize,
    re: f64,
) -> impl Iterator<Item = (usize, [f64; 2], f64, f64)> + 'a {
    neighbours_within(list, pos, kind, i, re, Kind::in_pressure_solve)
}

/// Every neighbour kind (for the PND and the sums that must see dummy particles too).
#[inline]
#[must_use]
pub fn any_kind(_: Kind) -> bool {
    true
}

/// A uniform grid of square cells over a fixed domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellGrid {
    origin: [f64; 2],
    cell: f64,
    columns: usize,
    rows: usize,
}

impl CellGrid {
    /// A grid covering `domain` with cells of side `cell` (m).
    #[must_use]
    pub fn new(domain: Rect, cell: f64) -> Self {
        let columns = ((domain.x1 - domain.x0) / cell).ceil().max(1.0) as usize + 1;
        let rows = ((domain.y1 - domain.y0) / cell).ceil().max(1.0) as usize + 1;
        Self { origin: [domain.x0, domain.y0], cell, columns, rows }
    }

    /// Number of cells.
    #[must_use]
    pub fn cells(&self) -> usize {
        self.columns * self.rows
    }

    /// `(column, row)` of the cell holding `p`; positions outside the domain are clamped
    /// (the domain guard rejects them before they matter).
    #[inline]
    #[must_use]
    pub fn coordinates(&self, p: [f64; 2]) -> (usize, usize) {
        let cx = ((p[0] - self.origin[0]) / self.cell).floor();
        let cy = ((p[1] - self.origin[1]) / self.cell).floor();
        let clamp = |v: f64, n: usize| {
            if v.is_nan() || v < 0.0 { 0 } else { (v as usize).min(n - 1) }
        };
        (clamp(cx, self.columns), clamp(cy, self.rows))
    }

    /// Linear cell index of `p` (row-major).
    #[inline]
    #[must_use]
    pub fn index(&self, p: [f64; 2]) -> usize {
        let (cx, cy) = self.coordinates(p);
        cy * self.columns + cx
    }
}

/// Particles bucketed by cell: `members[start[c]..start[c + 1]]` are the particles of cell `c`.
#[derive(Debug, Clone, Default)]
pub struct CellBuckets {
    start: Vec<u32>,
    members: Vec<u32>,
}

impl CellBuckets {
    /// Buckets `positions` into `grid` (stable: ascending particle index inside a cell).
    #[must_use]
    pub fn new(grid: &CellGrid, positions: &[[f64; 2]]) -> Self {
        let cells: Vec<u32> = positions.iter().map(|&p| grid.index(p) as u32).collect();
        let mut start = vec![0u32; grid.cells() + 1];
        for &c in &cells {
            start[c as usize + 1] += 1;
        }
        for c in 0..grid.cells() {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut members = vec![0u32; positions.len()];
        for (i, &c) in cells.iter().enumerate() {
            members[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        Self { start, members }
    }

    /// Particle indices in cell order: applying this order to the particles makes particles
    /// that are close in space close in memory.
    #[must_use]
    pub fn order(&self) -> &[u32] {
        &self.members
    }

    fn cell(&self, c: usize) -> &[u32] {
        &self.members[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

/// Neighbours of every particle in compressed sparse row form.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    offsets: Vec<u32>,
    indices: Vec<u32>,
}

/// Neighbour lists of the particles in the pressure solve and the positions they were
/// built at, to be kept while the particles stay close to those positions.
#[derive(Debug, Clone)]
pub struct CachedNeighbours {
    /// The lists.
    pub list: NeighbourList,
    built_at: Vec<[f64; 2]>,
}

impl CachedNeighbours {
    /// The lists of every particle in the pressure solve within `radius`
    /// ([`NeighbourList::build`]) at `positions`.
    #[must_use]
    pub fn build(grid: &CellGrid, positions: &[[f64; 2]], kinds: &[Kind], radius: f64) -> Self {
        let list = NeighbourList::build(grid, positions, kinds, radius, Kind::in_pressure_solve);
        CachedNeighbours { list, built_at: positions.to_vec() }
    }

    /// True while the particles are the same ones and none has moved more than `limit`
    /// since the build.
    #[must_use]
    pub fn still_valid(&self, positions: &[[f64; 2]], limit: f64) -> bool {
        self.built_at.len() == positions.len()
            && self.built_at.iter().zip(positions).all(|(a, b)| {
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                dx * dx + dy * dy <= limit * limit
            })
    }
}

impl NeighbourList {
    /// Builds the list of all `j ≠ i` with `|r_j − r_i| < radius`, in ascending `j`, for the
    /// particles whose kind satisfies `wanted` (others get an empty list). `radius` must not
    /// exceed the grid's cell size.
    #[must_use]
    pub fn build(
        grid: &CellGrid,
        positions: &[[f64; 2]],
        kinds: &[Kind],
        radius: f64,
        wanted: fn(Kind) -> bool,
    ) -> Self {
        let buckets = CellBuckets::new(grid, positions);
        let r2 = radius * radius;
        let chunks: Vec<(Vec<u32>, Vec<u32>)> = positions
            .par_chunks(CHUNK)
            .enumerate()
            .map(|(c, chunk)| {
                let mut indices = Vec::with_capacity(chunk.len() * 32);
                let mut counts = Vec::with_capacity(chunk.len());
                for (k, &p) in chunk.iter().enumerate() {
                    let i = c * CHUNK + k;
                    let before = indices.len();
                    if wanted(kinds[i]) {
                        let (cx, cy) = grid.coordinates(p);
                        for ny in cy.saturating_sub(1)..=(cy + 1).min(grid.rows - 1) {
                            for nx in cx.saturating_sub(1)..=(cx + 1).min(grid.columns - 1) {
                                for &j in buckets.cell(ny * grid.columns + nx) {
                                    if j as usize == i {
                                        continue;
                                    }
                                    let q = positions[j as usize];
                                    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                                    if dx * dx + dy * dy < r2 {
                                        indices.push(j);
                                    }
                                }
                            }
                        }
                    }
                    // Ascending index: the order (hence every sum) then depends only on
                    // which particles are neighbours, not on the cells they sat in.
                    indices[before..].sort_unstable();
                    counts.push((indices.len() - before) as u32);
                }
                (indices, counts)
            })
            .collect();
        Self::from_chunks(chunks, positions.len())
    }

    /// The list of `rows` particles from per-chunk `(indices, counts)` in chunk order.
    fn from_chunks(chunks: Vec<(Vec<u32>, Vec<u32>)>, rows: usize) -> Self {
        let mut offsets = Vec::with_capacity(rows + 1);
        let mut indices = Vec::with_capacity(chunks.iter().map(|(ix, _)| ix.len()).sum());
        offsets.push(0u32);
        for (ix, counts) in chunks {
            for n in counts {
                let last = *offsets.last().unwrap_or(&0);
                offsets.push(last + n);
            }
            indices.extend_from_slice(&ix);
        }
        Self { offsets, indices }
    }

    /// The sub-list of the pairs closer than `radius` at `positions` (for the loops with a
    /// radius well below the list's): same order, so every sum over it equals the sum over
    /// the full list when the loop tests a radius up to `radius`.
    #[must_use]
    pub fn restricted(&self, positions: &[[f64; 2]], radius: f64) -> Self {
        let r2 = radius * radius;
        let n = self.offsets.len().saturating_sub(1);
        let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..n)
            .collect::<Vec<_>>()
            .par_chunks(CHUNK)
            .map(|rows| {
                let mut indices = Vec::with_capacity(rows.len() * 16);
                let mut counts = Vec::with_capacity(rows.len());
                for &i in rows {
                    let before = indices.len();
                    indices.extend(
                        self.of(i)
                            .iter()
                            .copied()
                            .filter(|&j| offset(positions[i], positions[j as usize]).1 < r2),
                    );
                    counts.push((indices.len() - before) as u32);
                }
                (indices, counts)
            })
            .collect();
        Self::from_chunks(chunks, n)
    }

    /// Neighbours of particle `i`.
    #[inline]
    #[must_use]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Total number of stored neighbour entries.
    #[must_use]
    pub fn entries(&self) -> usize {
        self.indices.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_exactly_the_pairs_within_radius() {
        let mut positions = Vec::new();
        for i in 0..13 {
            for j in 0..7 {
                positions.push([f64::from(i) * 0.37 + 0.01 * f64::from(j), f64::from(j) * 0.41]);
            }
        }
        let kinds = vec![Kind::Water; positions.len()];
        let domain = Rect { x0: -1.0, y0: -1.0, x1: 6.0, y1: 4.0 };
        let grid = CellGrid::new(domain, 1.0);
        let list = NeighbourList::build(&grid, &positions, &kinds, 1.0, Kind::is_fluid);
        for (i, p) in positions.iter().enumerate() {
            let mut brute: Vec<u32> = (0..positions.len())
                .filter(|&j| {
                    let q = positions[j];
                    j != i && (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) < 1.0
                })
                .map(|j| j as u32)
                .collect();
            let mut found = list.of(i).to_vec();
            brute.sort_unstable();
            found.sort_unstable();
            assert_eq!(found, brute, "particle {i}");
        }
    }
}
