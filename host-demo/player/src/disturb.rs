//! The core's disturbance layer ([`Disturbance`]) at a grid picked for the mesh, behind a
//! trait that hides its const sizes, so that a host adds it to a [`Player`](crate::Player)'s
//! rows whatever the blob's size. Each player builds its own
//! ([`Player::disturbance`](crate::Player::disturbance)): the grid comes from the one sizes
//! list, not from a second dispatch.
//!
//! Adding the layer to a field that [`Player::fill`](crate::Player::fill) wrote is what the
//! core's [`Disturbed`](waveslice_core::disturbance::Disturbed) does row by row (`row`, then
//! `Disturbance::add_to_row`), so the sums are the core's, bit for bit.

use waveslice_core::disturbance::{
    Disturbance, LayerError, LayerScales, Mover, SourceError, SourceReport, StepReport,
};

/// Grid cells of the layer along an axis of `mesh` cells: a quarter of the mesh (4 × 4 mesh
/// cells per grid cell: 32 × 32 over the paper's 128 × 128, as `docs/decisions.md` chooses),
/// but at least 8 (or the mesh itself, when it is smaller). The mesh sizes the player compiles
/// are powers of two, so the ratio is one too.
pub const fn layer_cells(mesh: usize) -> usize {
    if mesh / 4 >= 8 {
        mesh / 4
    } else if mesh >= 8 {
        8
    } else {
        mesh
    }
}

/// What a host asks of the disturbance layer, whatever its const sizes.
pub trait DisturbanceLayer {
    /// Grid cells `(GX, GZ)`.
    fn grid(&self) -> (usize, usize);
    /// Mesh cells per grid cell along x and z.
    fn ratio(&self) -> (u32, u32);
    /// The Courant number, at most 1 (checked when the layer was built).
    fn courant(&self) -> f64;
    /// Long waves' speed along x, grid cells per tick.
    fn cells_per_tick_x(&self) -> f64;
    /// The smallest and largest source radius, Q16.16 mesh cells.
    fn radius_range_q16(&self) -> (i32, i32);
    /// [`Disturbance::impulse`].
    fn impulse(
        &mut self,
        x_q16: i32,
        z_q16: i32,
        radius_q16: i32,
        strength: i32,
    ) -> Result<SourceReport, SourceError>;
    /// [`Disturbance::set_mover`].
    fn set_mover(&mut self, slot: usize, mover: Option<Mover>) -> Result<(), SourceError>;
    /// [`Disturbance::step`]: one tick.
    fn step(&mut self) -> StepReport;
    /// Adds the layer to `heights` (`M · N` quanta, row-major, as `Player::fill` writes them),
    /// saturating: every whole row of `N` cells, up to the layer's rows.
    fn add_to_rows(&self, heights: &mut [i16]);
    /// Whether the layer holds anything (false: it adds nothing and its step is skipped).
    fn is_active(&self) -> bool;
    /// Clears both grids and the moving sources.
    fn clear(&mut self);
}

impl<const N: usize, const GX: usize, const GZ: usize> DisturbanceLayer for Disturbance<N, GX, GZ> {
    fn grid(&self) -> (usize, usize) {
        (GX, GZ)
    }
    fn ratio(&self) -> (u32, u32) {
        Disturbance::ratio(self)
    }
    fn courant(&self) -> f64 {
        Disturbance::courant(self)
    }
    fn cells_per_tick_x(&self) -> f64 {
        Disturbance::cells_per_tick_x(self)
    }
    fn radius_range_q16(&self) -> (i32, i32) {
        Disturbance::radius_range_q16(self)
    }
    fn impulse(
        &mut self,
        x_q16: i32,
        z_q16: i32,
        radius_q16: i32,
        strength: i32,
    ) -> Result<SourceReport, SourceError> {
        Disturbance::impulse(self, x_q16, z_q16, radius_q16, strength)
    }
    fn set_mover(&mut self, slot: usize, mover: Option<Mover>) -> Result<(), SourceError> {
        Disturbance::set_mover(self, slot, mover)
    }
    fn step(&mut self) -> StepReport {
        Disturbance::step(self)
    }
    fn add_to_rows(&self, heights: &mut [i16]) {
        if !self.is_active() {
            return;
        }
        let rows = heights.chunks_exact_mut(N).take(self.rows() as usize);
        for (m, chunk) in rows.enumerate() {
            if let Ok(row) = <&mut [i16; N]>::try_from(chunk) {
                self.add_to_row(m, row);
            }
        }
    }
    fn is_active(&self) -> bool {
        Disturbance::is_active(self)
    }
    fn clear(&mut self) {
        Disturbance::clear(self)
    }
}

/// A boxed layer of `GX × GZ` cells over an `N`-column mesh of `scales.rows` rows.
pub(crate) fn boxed_layer<const N: usize, const GX: usize, const GZ: usize>(
    scales: LayerScales,
    damping_q16: u32,
) -> Result<Box<dyn DisturbanceLayer>, LayerError> {
    Ok(Box::new(Disturbance::<N, GX, GZ>::new(scales, damping_q16)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_are_a_quarter_of_the_mesh_but_at_least_eight_cells() {
        let cells: Vec<usize> = [4, 8, 16, 32, 64, 128, 256].map(layer_cells).to_vec();
        assert_eq!(cells, [4, 8, 8, 8, 16, 32, 64]);
        for (n, m, _) in crate::SUPPORTED {
            for mesh in [*n as usize, *m as usize] {
                let ratio = mesh / layer_cells(mesh);
                assert!(mesh % layer_cells(mesh) == 0 && ratio.is_power_of_two() && ratio <= 64, "{mesh}");
            }
        }
    }
}
