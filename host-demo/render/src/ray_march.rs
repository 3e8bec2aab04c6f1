//! Where a view ray first meets the water: clipped to the tank, walked block by block over
//! per-block height ceilings (skipping blocks it passes above), marched in cell-sized steps
//! where it may meet the water, refined by regula falsi.

mod blocks;

use super::height_field::{HeightFieldView, SurfaceSampler};
use super::vector::Vec3;
use blocks::{BlockCeilings, BlockWalk};

/// Metres by which the march's vertical bounds clear the surface's height range, far above the
/// rounding error of a ray position (about 1e-16 of the scene size) and far below a pixel.
const ROUNDING_MARGIN: f64 = 1e-7;

/// Cells per side of a ceiling block: small enough that a ceiling hugs the waves, large enough
/// that passing over a block saves several steps.
const BLOCK_CELLS: usize = 4;

/// What a ray meets in the tank.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum RayHit {
    /// The ray passes the tank without touching water.
    Miss,
    /// The ray meets the water surface from above at `distance` metres along it.
    Surface { distance: f64, point: Vec3 },
    /// The ray enters the tank below the surface, through a side wall (the water's cross-section).
    CrossSection {
        distance: f64,
        point: Vec3,
        /// Surface height above the entry point.
        surface: f64,
    },
}

/// A surface with what the march needs to skip empty space, built once per frame.
#[derive(Clone, Debug)]
pub(crate) struct RayMarcher<'s, 'a> {
    pub surface: &'s SurfaceSampler<'a>,
    lowest: f64,
    highest: f64,
    /// An upper bound on the bilinear surface's slope `|∇h|` anywhere (a Lipschitz constant).
    steepest: f64,
    /// The highest surface over each `BLOCK_CELLS`-square block.
    ceilings: BlockCeilings,
}

/// Marching parameters fixed for one frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MarchSteps {
    /// Fixed step, in cells measured horizontally.
    pub step_cells: f64,
    /// Growth of the step with distance (radians per sample): no finer than a sample's
    /// footprint on the water far away.
    pub cone_slope: f64,
}

impl<'s, 'a> RayMarcher<'s, 'a> {
    pub fn new(surface: &'s SurfaceSampler<'a>) -> Self {
        let heights = surface.field.heights;
        Self {
            surface,
            lowest: heights.iter().copied().fold(f64::INFINITY, f64::min),
            highest: heights.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            steepest: steepest_slope(&surface.field),
            ceilings: BlockCeilings::new(&surface.field, BLOCK_CELLS),
        }
    }

    /// The box the march clips rays to: the tank footprint from the floor up to just above
    /// the highest crest, as (low, high) corners in metres.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let field = &self.surface.field;
        (
            Vec3::new(0.0, field.floor, 0.0),
            Vec3::new(field.length_x, self.highest + ROUNDING_MARGIN, field.length_z),
        )
    }

    /// Intersect the ray `origin + t·direction` (unit `direction`) with the water.
    ///
    /// The ray is clipped to the tank's box `[0, Lx] × [floor, highest] × [0, Lz]` and walks
    /// the grid of blocks. Over a block whose ceiling (highest surface) it is above, it goes on
    /// to where it leaves the block or comes down to the ceiling, without looking at heights.
    /// Otherwise it steps by the larger of: the distance the surface provably cannot close (the
    /// gap above it over the fastest the gap can shrink, given the steepest slope), and a fixed
    /// `steps.step_cells` cells horizontally, growing far away to a sample's footprint on the
    /// water (`steps.cone_slope · t`, stretched by the grazing angle). A sign change of
    /// `y − h(x, z)` is then refined by four Illinois (regula falsi) steps. Only the fixed step
    /// can skip a feature: crests thinner than it, at grazing angles.
    pub fn intersect(&self, origin: Vec3, direction: Vec3, steps: MarchSteps) -> RayHit {
        let surface = self.surface;
        let field = &surface.field;
        let ray = Ray::new(origin, direction);
        // The lid sits a hair above the highest crest, so that a ray coming down through it
        // is not judged to enter below the surface by a rounding error.
        let (low, high) = self.bounds();
        let Some((enter, exit)) = clip_to_box(&ray, low, high) else {
            return RayHit::Miss;
        };
        let entry = origin + direction * enter;
        // Entering through the lid, the ray starts above every crest; through a side wall it
        // may start under the surface, looking at the water's cross-section.
        let entry_gap = if entry.y >= self.highest {
            None
        } else {
            let surface_at_entry = surface.height(entry.x, entry.z);
            if entry.y < surface_at_entry {
                return RayHit::CrossSection { distance: enter, point: entry, surface: surface_at_entry };
            }
            Some(entry.y - surface_at_entry)
        };
        // A hair below the lowest trough the ray must already have crossed the surface (on a
        // flat surface the crossing is exactly at the lowest height: the margin keeps it inside).
        let mut end = exit;
        if direction.y < 0.0 {
            end = end.min((self.lowest - ROUNDING_MARGIN - origin.y) * ray.inverse.y);
        }
        // Not `hypot`: a library call per ray, and the components are well scaled.
        let horizontal_speed = (direction.x * direction.x + direction.z * direction.z).sqrt();
        // The gap y − h shrinks at most this fast per metre of ray.
        let closing_rate = self.steepest * horizontal_speed - direction.y;
        if closing_rate <= 0.0 {
            // The ray climbs faster than any slope: above the surface now, above it for good.
            return RayHit::Miss;
        }
        let base_step = steps.step_cells * field.cell_x().min(field.cell_z());
        // A sample's footprint is `cone_slope · t` across the ray; laid on the water at a
        // grazing angle it stretches by 1/|d_y| along the ray's horizontal direction (capped at
        // 8×, about 7°). Detail shorter than that footprint is below the sampling rate anyway.
        let stretch = 1.0 / direction.y.abs().max(0.125);
        // A vertical ray moves no cells: then one step spans the whole height range.
        let (fixed_step, step_per_distance) = if horizontal_speed > 1e-9 {
            (base_step / horizontal_speed, steps.cone_slope * stretch / horizontal_speed)
        } else {
            (f64::INFINITY, 0.0)
        };
        let march = March { marcher: self, ray, end, closing_rate, fixed_step, step_per_distance };
        march.run(enter, entry_gap)
    }
}

/// One ray's march from where it enters the tank above the water, with the step sizes
/// [`RayMarcher::intersect`] chose for it.
struct March<'m, 's, 'a> {
    marcher: &'m RayMarcher<'s, 'a>,
    ray: Ray,
    /// Ray distance at which the march stops: where it leaves the tank, or a hair below the
    /// lowest trough.
    end: f64,
    /// The fastest the gap `y − h` can shrink per metre of ray.
    closing_rate: f64,
    /// The fixed step, metres of ray.
    fixed_step: f64,
    /// The step's growth with distance, metres of step per metre of ray.
    step_per_distance: f64,
}

impl March<'_, '_, '_> {
    /// `y − h(x, z)` at ray distance `t`: positive above the water.
    fn gap(&self, t: f64) -> f64 {
        let point = self.ray.origin + self.ray.direction * t;
        point.y - self.marcher.surface.height(point.x, point.z)
    }

    fn hit_at(&self, distance: f64) -> RayHit {
        RayHit::Surface { distance, point: self.ray.origin + self.ray.direction * distance }
    }

    /// The crossing bracketed by `above` (known above the water, gap not yet computed) and
    /// `below` with its (negative) gap.
    fn refine_from(&self, above: f64, below: (f64, f64)) -> RayHit {
        let gap = |t: f64| self.gap(t);
        self.hit_at(refine_crossing(&gap, (above, gap(above)), below))
    }

    /// Walks the blocks from `enter` (with its gap, if computed) to the first crossing.
    fn run(&self, enter: f64, entry_gap: Option<f64>) -> RayHit {
        let (ray, end) = (&self.ray, self.end);
        let ceilings = &self.marcher.ceilings;
        let gap = |t: f64| self.gap(t);
        // The march keeps the last point known to be above the surface. Its gap is computed
        // lazily: after passing over blocks it is not needed unless a fixed step follows.
        let mut t_above = enter;
        let mut gap_above = entry_gap;
        // Where the current run of passes over blocks started (above the surface, gap unknown).
        let mut pass_start = enter;
        let mut walk = BlockWalk::start(ceilings, ray, t_above);
        'march: while t_above < end {
            let ceiling = ceilings.ceiling(walk.block);
            if ray.origin.y + ray.direction.y * t_above > ceiling {
                // Nothing in this block reaches the ray until it comes down to the ceiling.
                let down_to_ceiling = if ray.direction.y < 0.0 {
                    (ceiling - ray.origin.y) * ray.inverse.y
                } else {
                    f64::INFINITY
                };
                if gap_above.is_some() {
                    pass_start = t_above;
                }
                gap_above = None;
                let leave = walk.exit();
                if down_to_ceiling >= leave {
                    // Above the whole block: on to the next. On the boundary the surface is
                    // still under this block's ceiling, which covers a one-cell border.
                    t_above = leave.min(end);
                    if !walk.advance() {
                        break;
                    }
                    continue;
                }
                t_above = down_to_ceiling.min(end);
            }
            let gap_here = match gap_above {
                Some(known) => known,
                None => {
                    let landed = gap(t_above);
                    if landed < 0.0 {
                        // Only rounding at a ceiling can land below the surface.
                        return self.refine_from(pass_start, (t_above, landed));
                    }
                    landed
                }
            };
            let step =
                self.fixed_step.max(self.step_per_distance * t_above).max(gap_here / self.closing_rate);
            let t_next = (t_above + step).min(end);
            let gap_next = gap(t_next);
            if gap_next < 0.0 {
                return self.hit_at(refine_crossing(&gap, (t_above, gap_here), (t_next, gap_next)));
            }
            t_above = t_next;
            gap_above = Some(gap_next);
            while walk.exit() <= t_above {
                if !walk.advance() {
                    break 'march;
                }
            }
        }
        if gap_above.is_none() {
            // The last pass over a block ended at the end of the march, below the lowest trough if the ray
            // is still over the tank there.
            let landed = gap(end);
            if landed < 0.0 {
                return self.refine_from(pass_start, (end, landed));
            }
        }
        RayHit::Miss
    }
}

/// A ray with its per-component inverse direction, so slab tests multiply instead of divide.
#[derive(Clone, Copy, Debug)]
struct Ray {
    origin: Vec3,
    direction: Vec3,
    /// `1 / direction` per component (infinite for a zero component; callers test the
    /// direction's sign first).
    inverse: Vec3,
}

impl Ray {
    fn new(origin: Vec3, direction: Vec3) -> Self {
        Self {
            origin,
            direction,
            inverse: Vec3::new(1.0 / direction.x, 1.0 / direction.y, 1.0 / direction.z),
        }
    }
}

/// The steepest slope of the bilinear surface: within a cell `∂h/∂x` blends two neighbour
/// differences along x, so it never exceeds the largest of them over Δx; likewise along z.
/// Outside the outer cell centres the surface is flat.
fn steepest_slope(field: &HeightFieldView) -> f64 {
    let columns = field.columns;
    let height = |column: usize, row: usize| field.heights[row * columns + column];
    let mut largest_step_x = 0.0_f64;
    let mut largest_step_z = 0.0_f64;
    for row in 0..field.rows {
        for column in 0..columns {
            if column + 1 < columns {
                largest_step_x = largest_step_x.max((height(column + 1, row) - height(column, row)).abs());
            }
            if row + 1 < field.rows {
                largest_step_z = largest_step_z.max((height(column, row + 1) - height(column, row)).abs());
            }
        }
    }
    (largest_step_x / field.cell_x()).hypot(largest_step_z / field.cell_z())
}

/// Refine a bracketed sign change of `gap` (positive at `above`, negative at `below`) by the
/// Illinois variant of regula falsi: within one step the gap is nearly linear, and the
/// Illinois halving keeps a kink (the bilinear surface bends at cell centres) from stalling one
/// end of the bracket. Four iterations bring a one-cell bracket to about 1e-5 of a cell on
/// smooth water (three are worse than two: the halving overshoots once).
fn refine_crossing(gap: &impl Fn(f64) -> f64, above: (f64, f64), below: (f64, f64)) -> f64 {
    let (mut t_above, mut gap_above) = above;
    let (mut t_below, mut gap_below) = below;
    let secant = |t_a: f64, g_a: f64, t_b: f64, g_b: f64| t_a + (t_b - t_a) * g_a / (g_a - g_b);
    // +1 when the last iteration moved the upper end, −1 the lower, 0 at the start.
    let mut last_moved = 0;
    for _ in 0..4 {
        let t = secant(t_above, gap_above, t_below, gap_below);
        let value = gap(t);
        if value >= 0.0 {
            (t_above, gap_above) = (t, value);
            if last_moved == 1 {
                gap_below /= 2.0;
            }
            last_moved = 1;
        } else {
            (t_below, gap_below) = (t, value);
            if last_moved == -1 {
                gap_above /= 2.0;
            }
            last_moved = -1;
        }
    }
    secant(t_above, gap_above, t_below, gap_below)
}

/// Slab test: the parameter interval `[enter, exit]` (with `enter ≥ 0`) where the ray lies in the
/// axis-aligned box `[low, high]`, or `None` if it misses or the box is behind the origin.
///
/// The three axes are written out rather than looped over an array: the array iterator cost
/// more than the arithmetic, and this runs for every primary ray.
fn clip_to_box(ray: &Ray, low: Vec3, high: Vec3) -> Option<(f64, f64)> {
    let (origin, direction, inverse) = (ray.origin, ray.direction, ray.inverse);
    let (enter, exit) = (0.0_f64, f64::INFINITY);
    let (enter, exit) = slab(origin.x, direction.x, inverse.x, low.x, high.x, enter, exit)?;
    let (enter, exit) = slab(origin.y, direction.y, inverse.y, low.y, high.y, enter, exit)?;
    let (enter, exit) = slab(origin.z, direction.z, inverse.z, low.z, high.z, enter, exit)?;
    (enter <= exit).then_some((enter, exit))
}

/// Narrow `[enter, exit]` to where `start + t·step` lies in `[low, high]` (`per_step = 1/step`).
fn slab(
    start: f64,
    step: f64,
    per_step: f64,
    low: f64,
    high: f64,
    enter: f64,
    exit: f64,
) -> Option<(f64, f64)> {
    if step.abs() < 1e-15 {
        return (start >= low && start <= high).then_some((enter, exit));
    }
    let (a, b) = ((low - start) * per_step, (high - start) * per_step);
    let (near, far) = if a < b { (a, b) } else { (b, a) };
    Some((enter.max(near), exit.min(far)))
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::height_field::tests::view;

    fn intersect(field: &HeightFieldView, origin: Vec3, direction: Vec3, step_cells: f64) -> RayHit {
        let surface = SurfaceSampler::new(field);
        let steps = MarchSteps { step_cells, cone_slope: 0.0 };
        RayMarcher::new(&surface).intersect(origin, direction.normalized(), steps)
    }

    #[test]
    fn a_vertical_ray_hits_the_flat_surface_at_its_height() {
        let heights = [0.4; 16];
        let hit = intersect(&view(&heights, 4, 4), Vec3::new(0.3, 2.0, 0.6), Vec3::new(0.0, -1.0, 0.0), 0.75);
        let RayHit::Surface { distance, point } = hit else {
            panic!("expected a surface hit, got {hit:?}");
        };
        assert!((distance - 1.6).abs() < 1e-12 && (point.y - 0.4).abs() < 1e-12);
    }

    #[test]
    fn an_oblique_ray_finds_the_crest_not_the_trough_behind_it() {
        // A ridge along column 4 of 16, rising to 0.8 above a 0.3 plane.
        let heights: Vec<f64> = (0..16 * 4).map(|i| if i % 16 == 4 { 0.8 } else { 0.3 }).collect();
        // Level ray at y = 0.6 travelling +x from outside the tank.
        let hit = intersect(&view(&heights, 16, 4), Vec3::new(-1.0, 0.6, 0.5), Vec3::new(1.0, 0.0, 0.0), 0.5);
        let RayHit::Surface { point, .. } = hit else {
            panic!("expected a surface hit, got {hit:?}");
        };
        // The rising flank between centres 3.5/16 and 4.5/16 reaches 0.6 at 60 % of the way.
        let expected_x = (3.5 + 0.6) / 16.0;
        assert!((point.x - expected_x).abs() < 1e-6, "{point:?}");
    }

    #[test]
    fn a_ray_entering_below_the_surface_hits_the_cross_section() {
        let heights = [0.5; 4];
        let hit =
            intersect(&view(&heights, 2, 2), Vec3::new(0.5, 0.25, -1.0), Vec3::new(0.0, 0.0, 1.0), 0.75);
        assert!(matches!(hit, RayHit::CrossSection { distance, .. } if (distance - 1.0).abs() < 1e-12));
    }

    #[test]
    fn a_ray_above_the_water_misses() {
        let heights = [0.5; 4];
        let hit = intersect(&view(&heights, 2, 2), Vec3::new(-1.0, 0.7, 0.5), Vec3::new(1.0, 0.0, 0.0), 0.75);
        assert_eq!(hit, RayHit::Miss);
    }

    /// Block skipping and Lipschitz steps are shortcuts: on smooth waves (wavelength 16 cells)
    /// they must find the same first hit as a march in steps of 1/50 cell.
    #[test]
    fn skipping_finds_the_same_hits_as_a_fine_march() {
        let (columns, rows) = (64, 48);
        let heights: Vec<f64> = (0..columns * rows)
            .map(|i| {
                let (n, m) = ((i % columns) as f64, (i / columns) as f64);
                0.5 + 0.05 * (n * 0.39).sin() * (m * 0.21 + 0.3).cos() + 0.03 * (n * 0.2 + m * 0.1).sin()
            })
            .collect();
        let field = view(&heights, columns, rows);
        let mut hits = 0;
        for i in 0..200 {
            let t = f64::from(i);
            let origin =
                Vec3::new(-0.3 + 0.2 * (t * 0.7).sin(), 0.9 + 0.3 * (t * 0.3).cos(), -0.2 + 0.1 * t.sin());
            let target = Vec3::new((t * 0.618).fract(), 0.45, (t * 0.414).fract());
            let direction = target - origin;
            let quick = intersect(&field, origin, direction, 0.75);
            let fine = intersect(&field, origin, direction, 0.02);
            match (quick, fine) {
                (RayHit::Surface { distance: a, .. }, RayHit::Surface { distance: b, .. }) => {
                    // A hundredth of a cell (1/64 m).
                    assert!((a - b).abs() < 1.5e-4, "ray {i}: {a} vs {b}");
                    hits += 1;
                }
                (a, b) => assert_eq!(a, b, "ray {i}"),
            }
        }
        assert!(hits > 150, "only {hits} rays hit: the test would prove little");
    }
}
