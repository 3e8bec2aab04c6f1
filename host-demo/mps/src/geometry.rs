//! The scene geometry on the lattice: the particles of a scene at step 0, the boxes the run
//! is checked against, and the moving boundaries the setup needs.

use super::boundaries::{InflowChannel, PistonStroke};
use super::particles::{Kind, Particles, Rect, WallLayers, fill_water};
use super::scene::{DamBreakSetup, HydrostaticSetup, INFLOW_BUFFER_COLUMNS, RippleSetup, Scene, Setup};

/// Stands in for "unbounded" in the boxes below, m.
const FAR: f64 = 1e9;

/// The particles of a scene at step 0, and the boxes the run is checked against.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// All particles (water, walls, dummies, piston, inflow).
    pub particles: Particles,
    /// The box of the neighbour grid; a particle outside it is an error.
    pub domain: Rect,
    /// The box water must stay in (half a spacing past the wall faces); a water particle
    /// outside it has escaped through a wall.
    pub water_bounds: Rect,
    /// The piston stroke of a surging or wavemaker scene.
    pub stroke: Option<PistonStroke>,
    /// The inflow/outflow channel of a ripple scene.
    pub channel: Option<InflowChannel>,
}

impl Geometry {
    /// Places the particles of `scene` on the lattice.
    #[must_use]
    pub fn build(scene: &Scene) -> Geometry {
        let sim = &scene.simulation;
        let layers = WallLayers { spacing: sim.spacing, wall: sim.wall_layers, dummy: sim.dummy_layers };
        match &scene.setup {
            Setup::DamBreak(d) => dam_break(&layers, d),
            Setup::Hydrostatic(h) => hydrostatic(&layers, h),
            Setup::Surging(w) => {
                let duration = sim.steps as f64 * sim.dt;
                let stroke = PistonStroke::new(w.stroke, w.stroke_period, w.seed, duration);
                piston_tank(&layers, w.tank_length, w.depth, w.wall_height, stroke)
            }
            Setup::Wavemaker(w) => {
                let stroke = PistonStroke::regular(w.stroke, w.period, w.ramp_periods);
                piston_tank(&layers, w.tank_length, w.depth, w.wall_height, stroke)
            }
            Setup::Ripple(r) => ripple(&layers, r),
        }
    }
}

/// Floor and side walls of a tank open at the top, its inner faces at `x = 0`,
/// `x = length` and `y = 0`, its walls `wall_height` high.
fn closed_tank(layers: &WallLayers, particles: &mut Particles, length: f64, wall_height: f64) {
    let t = layers.thickness();
    layers.fill_around(
        particles,
        Rect { x0: -t, y0: -t, x1: length + t, y1: wall_height },
        Rect { x0: 0.0, y0: 0.0, x1: length, y1: FAR },
        Kind::Wall,
        Kind::Dummy,
    );
}

fn dam_break(layers: &WallLayers, d: &DamBreakSetup) -> Geometry {
    let (l0, t) = (layers.spacing, layers.thickness());
    let half = 0.5 * l0;
    let (height, length, wall) = (d.height, d.tank_length, d.wall_height);
    let mut particles = Particles::default();
    closed_tank(layers, &mut particles, length, wall);
    fill_water(&mut particles, Rect { x0: 0.0, y0: 0.0, x1: d.a, y1: height }, l0, |_| false);
    Geometry {
        particles,
        domain: Rect { x0: -t - l0, y0: -t - l0, x1: length + t + l0, y1: 2.0 * wall + height },
        water_bounds: Rect { x0: -half, y0: -half, x1: length + half, y1: FAR },
        stroke: None,
        channel: None,
    }
}

fn hydrostatic(layers: &WallLayers, h: &HydrostaticSetup) -> Geometry {
    let (l0, t) = (layers.spacing, layers.thickness());
    let half = 0.5 * l0;
    let wall = h.wall_height;
    let mut particles = Particles::default();
    closed_tank(layers, &mut particles, h.width, wall);
    fill_water(&mut particles, Rect { x0: 0.0, y0: 0.0, x1: h.width, y1: h.depth }, l0, |_| false);
    Geometry {
        particles,
        domain: Rect { x0: -t - l0, y0: -t - l0, x1: h.width + t + l0, y1: 2.0 * wall },
        water_bounds: Rect { x0: -half, y0: -half, x1: h.width + half, y1: FAR },
        stroke: None,
        channel: None,
    }
}

/// A tank whose wall at `x = 0` is the piston (its face at `x = 0` at rest), moved by
/// `stroke`: the floor runs under the whole piston travel.
fn piston_tank(
    layers: &WallLayers,
    length: f64,
    depth: f64,
    wall_height: f64,
    stroke: PistonStroke,
) -> Geometry {
    let (l0, t) = (layers.spacing, layers.thickness());
    let half = 0.5 * l0;
    let back = stroke.max_excursion();
    let mut particles = Particles::default();
    // Floor under the whole piston travel, and the far wall.
    layers.fill_around(
        &mut particles,
        Rect { x0: -back - t - l0, y0: -t, x1: length + t, y1: wall_height },
        Rect { x0: -FAR, y0: 0.0, x1: length, y1: FAR },
        Kind::Wall,
        Kind::Dummy,
    );
    // The piston, its face at x = 0 at rest.
    layers.fill_around(
        &mut particles,
        Rect { x0: -t, y0: 0.0, x1: 0.0, y1: wall_height },
        Rect { x0: 0.0, y0: -FAR, x1: FAR, y1: FAR },
        Kind::PistonWall,
        Kind::PistonDummy,
    );
    fill_water(&mut particles, Rect { x0: 0.0, y0: 0.0, x1: length, y1: depth }, l0, |_| false);
    Geometry {
        particles,
        domain: Rect {
            x0: -back - 2.0 * t - 2.0 * l0,
            y0: -t - l0,
            x1: length + t + l0,
            y1: 2.0 * wall_height,
        },
        water_bounds: Rect { x0: -back - half, y0: -half, x1: length + half, y1: FAR },
        stroke: Some(stroke),
        channel: None,
    }
}

/// The open channel: a floor, the obstacle, and water whose first and last
/// [`INFLOW_BUFFER_COLUMNS`] columns are the inflow and outflow buffers.
fn ripple(layers: &WallLayers, r: &RippleSetup) -> Geometry {
    let (l0, t) = (layers.spacing, layers.thickness());
    let half = 0.5 * l0;
    let length = r.channel_length;
    let mut particles = Particles::default();
    layers.fill_around(
        &mut particles,
        Rect { x0: 0.0, y0: -t, x1: length, y1: 0.0 },
        Rect { x0: -FAR, y0: 0.0, x1: FAR, y1: FAR },
        Kind::Wall,
        Kind::Dummy,
    );
    let block = Rect {
        x0: r.obstacle_x - 0.5 * r.obstacle_width,
        y0: 0.0,
        x1: r.obstacle_x + 0.5 * r.obstacle_width,
        y1: r.obstacle_height,
    };
    let has_block = r.obstacle_width > 0.0 && r.obstacle_height > 0.0;
    if has_block {
        layers.fill_block(&mut particles, block);
    }
    let buffer_end = INFLOW_BUFFER_COLUMNS as f64 * l0;
    let first = particles.len();
    fill_water(&mut particles, Rect { x0: 0.0, y0: 0.0, x1: length, y1: r.depth }, l0, |p| {
        has_block && block.contains(p)
    });
    for i in first..particles.len() {
        particles.velocity[i] = [r.inflow_speed, 0.0];
        if particles.position[i][0] < buffer_end {
            particles.kind[i] = Kind::Inflow;
        } else if particles.position[i][0] >= length - buffer_end {
            particles.kind[i] = Kind::Outflow;
        }
    }
    let channel = InflowChannel {
        speed: r.inflow_speed,
        spacing: l0,
        rows: (r.depth / l0).round() as usize,
        outlet_x: length,
    };
    Geometry {
        particles,
        domain: Rect { x0: -t - l0, y0: -t - l0, x1: length + t + l0, y1: 4.0 * r.depth },
        water_bounds: Rect { x0: -half, y0: -half, x1: length + l0, y1: FAR },
        stroke: None,
        channel: Some(channel),
    }
}
