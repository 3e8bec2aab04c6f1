//! The ray march's coarse level: per-block height ceilings, and a ray's walk from block to
//! block over them.

use super::Ray;
use crate::height_field::HeightFieldView;

/// A ray's walk through the block grid (Amanatides and Woo, "A Fast Voxel Traversal Algorithm
/// for Ray Tracing", 1987): the block it is in, and the distances at which it crosses the next
/// block boundary along x and along z.
#[derive(Clone, Copy, Debug)]
pub(super) struct BlockWalk {
    pub(super) block: (usize, usize),
    /// Blocks in the grid along x and z.
    blocks: (usize, usize),
    /// +1, −1 or 0: which way the ray moves through columns and rows.
    step: (isize, isize),
    /// Ray distance at which it crosses the next column and row boundary (∞ if never).
    next_crossing: (f64, f64),
    /// Ray distance between successive column and row boundaries.
    crossing_interval: (f64, f64),
}

impl BlockWalk {
    /// Start the walk at ray distance `t` (the point is clamped into the grid).
    pub(super) fn start(ceilings: &BlockCeilings, ray: &Ray, t: f64) -> Self {
        let point = ray.origin + ray.direction * t;
        let block = ceilings.block_at(point.x, point.z);
        // Along one axis: direction of travel, distance to the first boundary ahead, and the
        // distance between boundaries.
        let axis = |start: f64, step: f64, per_step: f64, index: usize, size: f64| {
            if step > 0.0 {
                (1, ((index + 1) as f64 * size - start) * per_step, size * per_step)
            } else if step < 0.0 {
                (-1, (index as f64 * size - start) * per_step, -size * per_step)
            } else {
                (0, f64::INFINITY, f64::INFINITY)
            }
        };
        let (step_x, next_x, interval_x) =
            axis(ray.origin.x, ray.direction.x, ray.inverse.x, block.0, ceilings.block_x);
        let (step_z, next_z, interval_z) =
            axis(ray.origin.z, ray.direction.z, ray.inverse.z, block.1, ceilings.block_z);
        Self {
            block,
            blocks: (ceilings.blocks_x, ceilings.blocks_z),
            step: (step_x, step_z),
            next_crossing: (next_x, next_z),
            crossing_interval: (interval_x, interval_z),
        }
    }

    /// Ray distance at which the ray leaves the current block.
    pub(super) fn exit(&self) -> f64 {
        self.next_crossing.0.min(self.next_crossing.1)
    }

    /// Move into the next block along the ray; `false` when that leaves the grid.
    pub(super) fn advance(&mut self) -> bool {
        let (index, count, next, interval, step) = if self.next_crossing.0 < self.next_crossing.1 {
            (
                &mut self.block.0,
                self.blocks.0,
                &mut self.next_crossing.0,
                self.crossing_interval.0,
                self.step.0,
            )
        } else {
            (
                &mut self.block.1,
                self.blocks.1,
                &mut self.next_crossing.1,
                self.crossing_interval.1,
                self.step.1,
            )
        };
        *next += interval;
        match index.checked_add_signed(step) {
            Some(moved) if moved < count => {
                *index = moved;
                true
            }
            _ => false,
        }
    }
}

/// The highest surface height over each square block of cells: one level of a maximum mipmap.
#[derive(Clone, Debug)]
pub(super) struct BlockCeilings {
    blocks_x: usize,
    blocks_z: usize,
    /// Block side, metres, along x and z.
    block_x: f64,
    block_z: f64,
    /// Their inverses, 1/m: lookups multiply rather than divide.
    inverse_block_x: f64,
    inverse_block_z: f64,
    /// Row-major, `blocks_x` per row.
    ceilings: Vec<f64>,
}

impl BlockCeilings {
    /// The bilinear surface over a block blends cell centres up to one cell beyond it, so each
    /// ceiling is the maximum over the block and a one-cell border.
    pub(super) fn new(field: &HeightFieldView, block_cells: usize) -> Self {
        let blocks_x = field.columns.div_ceil(block_cells);
        let blocks_z = field.rows.div_ceil(block_cells);
        let mut ceilings = Vec::with_capacity(blocks_x * blocks_z);
        for block_row in 0..blocks_z {
            let rows = (block_row * block_cells).saturating_sub(1)
                ..((block_row + 1) * block_cells + 1).min(field.rows);
            for block_column in 0..blocks_x {
                let columns = (block_column * block_cells).saturating_sub(1)
                    ..((block_column + 1) * block_cells + 1).min(field.columns);
                let ceiling = rows
                    .clone()
                    .flat_map(|row| field.heights[row * field.columns..][columns.clone()].iter().copied())
                    .fold(f64::NEG_INFINITY, f64::max);
                ceilings.push(ceiling);
            }
        }
        Self {
            blocks_x,
            blocks_z,
            block_x: block_cells as f64 * field.cell_x(),
            block_z: block_cells as f64 * field.cell_z(),
            inverse_block_x: 1.0 / (block_cells as f64 * field.cell_x()),
            inverse_block_z: 1.0 / (block_cells as f64 * field.cell_z()),
            ceilings,
        }
    }

    /// The block holding (`x`, `z`), clamped to the grid.
    fn block_at(&self, x: f64, z: f64) -> (usize, usize) {
        // Negative positions cast to 0 (the casts saturate) and truncation floors the rest; the
        // `min` clamps the far side. Through i32, which holds any block count that fits in
        // memory, because the float-to-u64 cast costs several instructions more.
        let column = ((x * self.inverse_block_x) as i32).max(0) as usize;
        let row = ((z * self.inverse_block_z) as i32).max(0) as usize;
        (column.min(self.blocks_x - 1), row.min(self.blocks_z - 1))
    }

    pub(super) fn ceiling(&self, (column, row): (usize, usize)) -> f64 {
        self.ceilings[row * self.blocks_x + column]
    }
}
