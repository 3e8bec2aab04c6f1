//! The MPS time step: Koshizuka & Oka (1996), semi-implicit projection, in the model the
//! scene chooses (`simulation.model`, SPEC §2).
//!
//! One step: (1) viscosity `ν∇²u` and gravity explicitly, predicted velocity and position;
//! the piston moves; (2) the collision model below `collision_distance · l0`; (3) the PND
//! `n*` and the free surface ([`super::surface`]); (4) the pressure Poisson equation with the
//! model's source ([`super::source`], [`super::pressure`]), negative pressure clamped to 0;
//! (5) the model's pressure gradient ([`super::gradient`]: the classic one with the
//! neighbourhood minimum, or the corrected one) and the velocity and position correction;
//! (6) in the stabilised model, the particle-scale damping ([`super::damping`]) and shifting
//! ([`super::shifting`]). Then the inflow channel advances, and the guards check the state.
//!
//! Every per-particle quantity is computed by the particle itself from its own neighbour
//! list in a fixed order, so results do not depend on how rayon splits the work.

use waveslice_frames::SurfaceFrame;

use super::boundaries::{InflowChannel, InflowState, PistonStroke};
use super::classify::{Classifier, extract_frame};
use super::collision::Collisions;
use super::counters::Counters;
use super::geometry::Geometry;
use super::gradient::CorrectedGradient;
use super::guards::{SimError, StateGuards, courant_number};
use super::kernels::Kernels;
use super::neighbourhood::Neighbourhood;
use super::neighbours::{CachedNeighbours, CellBuckets, CellGrid, NeighbourList};
use super::particles::{Kind, Particles};
use super::pressure::{PressureSystem, SolveStats};
use super::scene::{Model, Scene, SimulationParams};
use super::surface::SurfaceTest;
use super::viscosity::ExplicitForces;
use super::{damping, gradient, shifting, source};

/// Wall-clock time spent per phase, s (for profiling; never feeds back into the numerics).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PhaseTimes {
    /// Sorting and neighbour lists.
    pub neighbours: f64,
    /// Viscosity, collisions, PND and the correction.
    pub particle_loops: f64,
    /// PPE assembly.
    pub assembly: f64,
    /// PCG.
    pub solve: f64,
}

/// A running MPS simulation.
#[derive(Debug, Clone)]
pub struct Simulation {
    params: SimulationParams,
    kernels: Kernels,
    grid: CellGrid,
    guards: StateGuards,
    stroke: Option<PistonStroke>,
    channel: Option<InflowChannel>,
    /// Inflow state of a ripple scene (recycling counters).
    pub inflow: InflowState,
    particles: Particles,
    /// Steps finished (the method [`Simulation::step`] advances it by one).
    pub steps_done: u64,
    /// Running totals.
    pub counters: Counters,
    /// Statistics of the last pressure solve.
    pub last_solve: SolveStats,
    /// Neighbour lists with the search radius `re_laplacian + skin`, and the positions they
    /// were built at (None when particles were added, removed or restored since).
    neighbours: Option<CachedNeighbours>,
    /// Time per phase.
    pub times: PhaseTimes,
}

/// Wall-clock laps of a step's phases, for [`PhaseTimes`].
struct Stopwatch {
    clock: std::time::Instant,
}

impl Stopwatch {
    fn start() -> Self {
        Stopwatch { clock: std::time::Instant::now() }
    }

    /// Adds the time since the last lap to `slot` and starts the next lap.
    fn lap(&mut self, slot: &mut f64) {
        *slot += self.clock.elapsed().as_secs_f64();
        self.clock = std::time::Instant::now();
    }
}

/// Extra search radius of the neighbour lists, in spacings. A list stays a superset of the
/// true neighbours while no particle has moved more than half of it since the build, so the
/// list built after the prediction of one step also serves the viscosity of the next.
const SKIN: f64 = 0.2;

/// Search radius of the neighbour lists (and cell size of the grid), m.
fn search_radius(kernels: &Kernels) -> f64 {
    kernels.re_laplacian + SKIN * kernels.spacing
}

impl Simulation {
    /// The simulation of `scene` at step 0.
    #[must_use]
    pub fn new(scene: &Scene) -> Self {
        let geometry = Geometry::build(scene);
        let p = scene.simulation.clone();
        let kernels = Kernels::new(p.spacing, p.re_pnd, p.re_laplacian);
        let grid = CellGrid::new(geometry.domain, search_radius(&kernels));
        let inflow = geometry.channel.as_ref().map(InflowChannel::initial_state).unwrap_or_default();
        let guards = StateGuards {
            domain: geometry.domain,
            water_bounds: geometry.water_bounds,
            spacing: p.spacing,
            courant_limit: p.courant_limit,
            max_substeps: p.max_substeps,
        };
        Simulation {
            params: p,
            kernels,
            grid,
            guards,
            stroke: geometry.stroke,
            channel: geometry.channel,
            inflow,
            particles: geometry.particles,
            steps_done: 0,
            counters: Counters::default(),
            last_solve: SolveStats::default(),
            neighbours: None,
            times: PhaseTimes::default(),
        }
    }

    /// The particles (in the current, cell-sorted order).
    #[must_use]
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// Replaces the particle state (used when resuming from a checkpoint).
    pub fn restore(
        &mut self,
        particles: Particles,
        steps_done: u64,
        counters: Counters,
        inflow: InflowState,
    ) {
        self.particles = particles;
        self.steps_done = steps_done;
        self.counters = counters;
        self.inflow = inflow;
        self.neighbours = None;
    }

    /// The kernel constants.
    #[must_use]
    pub fn kernels(&self) -> &Kernels {
        &self.kernels
    }

    /// Simulated time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.steps_done as f64 * self.params.dt
    }

    /// Makes the neighbour lists valid for the current positions: keeps the lists while no
    /// particle has moved more than half the skin since they were built, and otherwise
    /// builds them again in the current particle order (no sort: every list is in ascending
    /// particle index and every loop tests the true radius, so the sums do not depend on
    /// where the lists were built, and a resumed run matches an uninterrupted one).
    fn ensure_neighbours(&mut self) {
        let limit = 0.5 * SKIN * self.params.spacing;
        let valid = self.neighbours.as_ref().is_some_and(|c| c.still_valid(&self.particles.position, limit));
        if !valid {
            let clock = std::time::Instant::now();
            self.neighbours = Some(self.build_neighbours());
            self.times.neighbours += clock.elapsed().as_secs_f64();
        }
    }

    /// Sorts the particles by cell (memory locality) and builds the lists for the current
    /// positions: once per step, after the prediction.
    fn sort_and_build_neighbours(&mut self) {
        let order = CellBuckets::new(&self.grid, &self.particles.position).order().to_vec();
        self.particles.permute(&order);
        self.neighbours = Some(self.build_neighbours());
    }

    fn build_neighbours(&self) -> CachedNeighbours {
        let (pos, kind) = (&self.particles.position, &self.particles.kind);
        CachedNeighbours::build(&self.grid, pos, kind, search_radius(&self.kernels))
    }

    /// Classifies the current state (eq. 4 with the model's geometric conditions) and
    /// returns its frame.
    pub fn frame(&mut self) -> SurfaceFrame {
        self.ensure_neighbours();
        let list = &self.neighbours.as_ref().unwrap_or_else(|| unreachable!()).list;
        let hood =
            Neighbourhood::measure(&self.kernels, list, &self.particles.position, &self.particles.kind);
        extract_frame(&self.particles, &hood, list, self.params.spacing, &self.classifier())
    }

    /// The classifier of this run's model and thresholds.
    #[must_use]
    pub fn classifier(&self) -> Classifier {
        Classifier::new(&self.params, self.kernels.n0_pnd)
    }

    /// Advances one step of `simulation.dt`, in sub-steps when the water is fast and the
    /// scene allows it (`max_substeps`): the step is split into `n` equal sub-steps with
    /// `n = ⌈C / (½ courant_limit)⌉` for the Courant number `C` of the current velocities
    /// at the full Δt, at most `max_substeps`. The decision depends on the state only, so it
    /// is deterministic.
    ///
    /// # Errors
    /// A guard that fired ([`SimError`]), naming the step, the quantity and the remedy.
    pub fn step(&mut self) -> Result<(), SimError> {
        // The whole step runs on a pool thread, so that its parallel loops (two per CG
        // iteration, about 150 a step) fork from inside the pool. Called from outside, each
        // loop would be injected into the pool and the caller put to sleep and woken again:
        // that cost the paper-sized surging run about a fifth of its time (217 s against
        // 177 s), most of it in the kernel.
        rayon::scope(|_| self.step_on_pool())
    }

    fn step_on_pool(&mut self) -> Result<(), SimError> {
        let dt = self.params.dt;
        let t = self.time();
        let step = self.steps_done + 1;
        let n = self.substeps(dt);
        let sub = dt / n as f64;
        for k in 0..n {
            self.advance(t + k as f64 * sub, sub, step)?;
        }
        self.counters.substeps += (n - 1) as u64;
        self.steps_done = step;
        Ok(())
    }

    fn substeps(&self, dt: f64) -> usize {
        if self.params.max_substeps <= 1 {
            return 1;
        }
        let ps = &self.particles;
        let speed2 = (0..ps.len())
            .filter(|&i| ps.kind[i].is_fluid())
            .map(|i| ps.velocity[i][0].powi(2) + ps.velocity[i][1].powi(2))
            .fold(0.0, f64::max);
        let courant = courant_number(speed2.sqrt(), dt, self.params.spacing);
        let n = (courant / (0.5 * self.params.courant_limit)).ceil().max(1.0);
        (n as usize).min(self.params.max_substeps)
    }

    /// One (sub-)step of length `dt` from time `t`, part of step number `step`.
    fn advance(&mut self, t: f64, dt: f64, step: u64) -> Result<(), SimError> {
        self.ensure_neighbours();
        let mut watch = Stopwatch::start();
        // (1) Viscosity and gravity, explicit; prediction; the piston moves.
        self.predict(t, dt);
        watch.lap(&mut self.times.particle_loops);
        self.sort_and_build_neighbours();
        let cached = self.neighbours.take().unwrap_or_else(|| unreachable!());
        let list = &cached.list;
        watch.lap(&mut self.times.neighbours);

        // (2) Collision model.
        if self.params.collision_distance > 0.0 {
            self.collide(list, dt);
        }

        // The loops with the PND radius run over a shorter list: a third of the entries of
        // the Laplacian-radius one. Its margin of SKIN covers the correction's moves while
        // no particle has moved more than half of it; the loops test the true radius, so
        // the sums are the same over either list.
        let margin = SKIN * self.params.spacing;
        let near = list.restricted(&self.particles.position, self.kernels.re_pnd + margin);

        // (3) PND and the free surface, (4) the pressure Poisson equation.
        let hood =
            Neighbourhood::measure(&self.kernels, &near, &self.particles.position, &self.particles.kind);
        let test = SurfaceTest::new(&self.params, self.kernels.n0_pnd);
        let surface: Vec<bool> =
            (0..self.particles.len()).map(|i| test.is_free_surface(hood.pnd[i], hood.asymmetry[i])).collect();
        let source = source::of_model(&self.kernels, &self.params, &near, &self.particles, &hood.pnd, dt);
        watch.lap(&mut self.times.particle_loops);
        self.solve_pressure(list, &surface, &source, step, &mut watch)?;

        // (5) Pressure gradient and correction; (6) damping and shifting (stabilised model).
        self.correct_and_stabilise(list, &near, &hood.moment, &surface, dt);
        watch.lap(&mut self.times.particle_loops);

        if let Some(channel) = &self.channel {
            channel.advance(&mut self.particles, &mut self.inflow, dt);
        }
        // The lists stay for the next step's viscosity unless the channel added or removed
        // particles.
        self.neighbours = if self.channel.is_some() { None } else { Some(cached) };
        self.guards.check(&self.particles, step, dt, &mut self.counters)
    }

    /// Viscosity and gravity, explicit, over the lists valid for the current positions;
    /// the predicted velocity and position of the water, and the piston's move.
    fn predict(&mut self, t: f64, dt: f64) {
        let list = self.neighbours.take().unwrap_or_else(|| unreachable!()).list;
        let forces = ExplicitForces {
            kinematic_viscosity: self.params.kinematic_viscosity,
            gravity: self.params.gravity,
        };
        let (pos, vel, kind) = (&self.particles.position, &self.particles.velocity, &self.particles.kind);
        let predicted = forces.predicted_velocities(&self.kernels, &list, pos, vel, kind, dt);
        for (i, u) in predicted.into_iter().enumerate() {
            if self.particles.kind[i] == Kind::Water {
                self.particles.velocity[i] = u;
                self.particles.position[i][0] += dt * u[0];
                self.particles.position[i][1] += dt * u[1];
            }
        }
        if let Some(stroke) = &self.stroke {
            stroke.advance(&mut self.particles, t, dt);
        }
    }

    /// Assembles and solves the pressure Poisson equation (the free-surface particles are
    /// its Dirichlet set, `p = 0`) warm-started from the last pressures, and stores the
    /// solution with negative pressure clamped to 0.
    fn solve_pressure(
        &mut self,
        list: &NeighbourList,
        surface: &[bool],
        source: &[f64],
        step: u64,
        watch: &mut Stopwatch,
    ) -> Result<(), SimError> {
        let (tolerance, max_iterations) = (self.params.ppe_tolerance, self.params.ppe_max_iterations);
        let is_unknown: Vec<bool> = surface.iter().map(|s| !s).collect();
        let system = PressureSystem::assemble(
            &self.kernels,
            list,
            &self.particles.position,
            &self.particles.kind,
            &is_unknown,
            source,
        );
        watch.lap(&mut self.times.assembly);
        let mut x: Vec<f64> = system.particle.iter().map(|&i| self.particles.pressure[i as usize]).collect();
        let stats =
            system.solve(&mut x, tolerance, max_iterations).map_err(|e| SimError::PressureNotConverged {
                step,
                iterations: e.iterations,
                residual: e.relative_residual,
                tolerance,
            })?;
        watch.lap(&mut self.times.solve);
        self.last_solve = stats;
        self.counters.ppe_iterations += stats.iterations as u64;
        self.particles.pressure.iter_mut().for_each(|v| *v = 0.0);
        for (k, &i) in system.particle.iter().enumerate() {
            self.particles.pressure[i as usize] = x[k].max(0.0);
        }
        Ok(())
    }

    /// The model's pressure gradient and correction, then in the stabilised model the
    /// damping and the shifting, each over the short list `near` while the moves so far
    /// stay within half its margin and over the full `list` after.
    fn correct_and_stabilise(
        &mut self,
        list: &NeighbourList,
        near: &NeighbourList,
        moment: &[[f64; 3]],
        surface: &[bool],
        dt: f64,
    ) {
        let margin = SKIN * self.params.spacing;
        let stabilised = self.params.model == Model::Stabilised;
        let mut moved = self.correct(near, dt, moment);
        if stabilised && self.params.particle_damping > 0.0 {
            let current = if 2.0 * moved <= margin { near } else { list };
            moved += self.damp(current, dt, self.params.particle_damping);
        }
        if stabilised && self.params.shifting_coefficient > 0.0 {
            let current = if 2.0 * moved <= margin { near } else { list };
            self.shift(current, list, surface, dt);
        }
    }

    /// The collision model ([`super::collision`]); counts the collisions.
    fn collide(&mut self, list: &NeighbourList, dt: f64) {
        let collisions = Collisions {
            reach: self.params.collision_distance * self.kernels.spacing,
            restitution: self.params.collision_restitution,
        };
        let (pos, vel, kind) = (&self.particles.position, &self.particles.velocity, &self.particles.kind);
        let changes = collisions.velocity_changes(list, pos, vel, kind);
        for (i, (du, fired)) in changes.into_iter().enumerate() {
            if fired > 0 {
                self.counters.collisions += fired;
                self.particles.velocity[i][0] += du[0];
                self.particles.velocity[i][1] += du[1];
                self.particles.position[i][0] += dt * du[0];
                self.particles.position[i][1] += dt * du[1];
            }
        }
    }

    /// Pressure gradient of the model ([`gradient`]) and the correction
    /// `u' = −Δt/ρ ∇p`, `r += Δt u'`, for water particles; `moment` are the moment
    /// matrices of the current positions.
    fn correct(&mut self, list: &NeighbourList, dt: f64, moment: &[[f64; 3]]) -> f64 {
        let (pos, kind, pressure) =
            (&self.particles.position, &self.particles.kind, &self.particles.pressure);
        let gradients = match self.params.model {
            Model::Classic => gradient::classic(&self.kernels, list, pos, kind, pressure),
            Model::Stabilised => {
                CorrectedGradient { density: self.params.density, gravity: self.params.gravity }.evaluate(
                    &self.kernels,
                    list,
                    pos,
                    kind,
                    pressure,
                    moment,
                )
            }
        };
        let scale = -dt / self.params.density;
        let changes = gradients.into_iter().map(|g| [scale * g[0], scale * g[1]]);
        self.apply_velocity_changes(changes, dt)
    }

    /// Adds the velocity changes `du` to the water particles and moves them by `Δt du`;
    /// returns the largest move, m.
    fn apply_velocity_changes(&mut self, changes: impl Iterator<Item = [f64; 2]>, dt: f64) -> f64 {
        let mut largest: f64 = 0.0;
        for (i, du) in changes.enumerate() {
            if self.particles.kind[i] == Kind::Water {
                self.particles.velocity[i][0] += du[0];
                self.particles.velocity[i][1] += du[1];
                self.particles.position[i][0] += dt * du[0];
                self.particles.position[i][1] += dt * du[1];
                largest = largest.max(dt * du[0].hypot(du[1]));
            }
        }
        largest
    }

    /// Particle-scale damping ([`damping`]) of the water velocities; returns the largest
    /// move, m.
    fn damp(&mut self, list: &NeighbourList, dt: f64, beta: f64) -> f64 {
        let changes = damping::velocity_changes(
            &self.kernels,
            list,
            &self.particles.position,
            &self.particles.velocity,
            &self.particles.kind,
            beta,
        );
        self.apply_velocity_changes(changes.into_iter(), dt)
    }

    /// Particle shifting ([`shifting`]) of the water particles, with the lists `near`
    /// (valid for the PND radius) and `wide` (the Laplacian radius, for the surface normal).
    fn shift(&mut self, near: &NeighbourList, wide: &NeighbourList, surface: &[bool], dt: f64) {
        let ps = &self.particles;
        let fastest = (0..ps.len())
            .filter(|&i| ps.kind[i] == Kind::Water)
            .map(|i| ps.velocity[i][0].hypot(ps.velocity[i][1]))
            .fold(0.0, f64::max);
        let courant = courant_number(fastest, dt, self.params.spacing);
        let alpha = shifting::coefficient(self.params.shifting_coefficient, courant);
        let shifts = shifting::shifts(&self.kernels, near, wide, &ps.position, &ps.kind, surface, alpha);
        for (i, d) in shifts.into_iter().enumerate() {
            self.particles.position[i][0] += d[0];
            self.particles.position[i][1] += d[1];
        }
    }

    /// Kinetic and potential energy of the water per metre of depth, J/m
    /// (mass per particle `ρ l0²`, potential from `y = 0`).
    #[must_use]
    pub fn energy(&self) -> (f64, f64) {
        let m = self.params.density * self.params.spacing * self.params.spacing;
        let (mut kinetic, mut potential) = (0.0, 0.0);
        for i in 0..self.particles.len() {
            if self.particles.kind[i].is_fluid() {
                let [vx, vy] = self.particles.velocity[i];
                kinetic += 0.5 * m * (vx * vx + vy * vy);
                potential += m * self.params.gravity * self.particles.position[i][1];
            }
        }
        (kinetic, potential)
    }
}
