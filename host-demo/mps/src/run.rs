//! The driver: runs a scene, extracts frames, writes checkpoints, reports.
//!
//! Frames are taken at step 0 and after every `stride`-th step. With a checkpoint path the
//! driver saves the whole state *and* the frames so far every `checkpoint_every` steps, on
//! interrupt and at the end, each time atomically (a temporary file renamed over the old one),
//! so a run killed at any moment leaves the previous checkpoint or the new one and
//! `resume` loses no finished steps. A resumed run gives bit-identical frames to an
//! uninterrupted one.

use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use waveslice_frames::{FrameScales, FrameSequence, SurfaceFrame};

use super::checkpoint::{self, Record};
use super::guards::SimError;
use super::particles::Kind;
use super::scene::Scene;
use super::solver::Simulation;

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Checkpoint file; None runs without checkpoints.
    pub checkpoint: Option<PathBuf>,
    /// Continue from the checkpoint instead of starting over.
    pub resume: bool,
    /// Show a progress bar with ETA on stderr (indicatif hides it when not a terminal).
    pub progress_bar: bool,
    /// When this flag becomes true the run saves a checkpoint and stops with
    /// [`SimError::Interrupted`] (set it from a Ctrl-C handler).
    pub interrupt: Option<Arc<AtomicBool>>,
}

/// Where a run is, passed to the progress callback after every step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Steps done.
    pub step: u64,
    /// Steps in the scene.
    pub steps: u64,
    /// Simulated time, s.
    pub time: f64,
}

/// The summary line of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunSummary {
    /// Water particles at step 0 (including the inflow buffer).
    pub water: usize,
    /// Wall, piston and dummy particles.
    pub wall: usize,
    /// Steps simulated in total (including those before a resume).
    pub steps: u64,
    /// Steps simulated by this call.
    pub steps_this_run: u64,
    /// Wall-clock time of this call, s.
    pub wall_time_s: f64,
    /// (water + wall particles) × steps of this call / wall time.
    pub particle_steps_per_s: f64,
    /// Mean number of surface + splash particles per stored frame.
    pub mean_kept_particles: f64,
    /// Mean number of surface particles per stored frame.
    pub mean_surface_particles: f64,
    /// Mean number of splash particles per stored frame (0 in still water).
    pub mean_splash_particles: f64,
    /// Mean water particles / mean kept particles (the paper's Table 3 "reduction").
    pub particle_reduction: f64,
    /// Times the collision model fired.
    pub collisions: u64,
    /// Water particles found outside the walls, summed over steps (0 in a sound run).
    pub escapes: u64,
    /// Largest Courant number seen.
    pub max_courant: f64,
    /// Mean pressure-solve iterations per step.
    pub mean_ppe_iterations: f64,
    /// Particles removed at the outlet and recycled into the inlet (ripple).
    pub recycled: u64,
    /// Extra sub-steps taken because the water was fast.
    pub substeps: u64,
    /// Step the run resumed from, if it did.
    pub resumed_from: Option<u64>,
}

impl std::fmt::Display for RunSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} water + {} wall particles, ", self.water, self.wall)?;
        if let Some(step) = self.resumed_from {
            // The wall time and rate cover only the steps of this run.
            write!(
                f,
                "{} steps (resumed at step {step}: {} run now) in {:.1} s",
                self.steps, self.steps_this_run, self.wall_time_s
            )?;
        } else {
            write!(f, "{} steps in {:.1} s", self.steps, self.wall_time_s)?;
        }
        write!(
            f,
            ", {:.0} particle-steps/s, {:.1} kept per frame ({:.1} surface + {:.1} splash, \
             {:.1}x reduction), {} collisions, max Courant {:.3}",
            self.particle_steps_per_s,
            self.mean_kept_particles,
            self.mean_surface_particles,
            self.mean_splash_particles,
            self.particle_reduction,
            self.collisions,
            self.max_courant
        )
    }
}

/// What a finished run hands to the baker.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationOutput {
    /// Frames at steps 0, stride, 2·stride, …
    pub frames: Vec<SurfaceFrame>,
    /// Time between stored frames, s (`stride · dt`).
    pub frame_dt: f64,
    /// Simulation x where the frames' domain starts, m (the frames themselves are in
    /// simulation coordinates; [`SimulationOutput::into_frame_sequence`] shifts them).
    pub origin_x: f64,
    /// Domain extent along x from `origin_x`, m.
    pub length_x: f64,
    /// Still-water level, m.
    pub rest_level: f64,
    /// The summary.
    pub summary: RunSummary,
}

impl SimulationOutput {
    /// The frames with their scales, moved so that x = 0 is the start of the frames' domain
    /// (the rearmost piston face of a surging tank).
    #[must_use]
    pub fn into_frame_sequence(self) -> FrameSequence {
        let mut frames = self.frames;
        if self.origin_x != 0.0 {
            for frame in &mut frames {
                frame.surface.iter_mut().for_each(|p| p[0] -= self.origin_x);
                frame.splash.iter_mut().for_each(|p| p[0] -= self.origin_x);
            }
        }
        FrameSequence {
            scales: FrameScales { length_x: self.length_x, dt: self.frame_dt, rest_level: self.rest_level },
            frames,
        }
    }
}

/// Runs `scene` to its last step.
///
/// # Errors
/// A guard that fired, a checkpoint problem, or [`SimError::Interrupted`].
pub fn simulate(
    scene: &Scene,
    options: &RunOptions,
    mut on_progress: impl FnMut(&Progress),
) -> Result<SimulationOutput, SimError> {
    scene.validate()?;
    let p = &scene.simulation;
    let steps = p.steps as u64;
    let stride = p.stride as u64;
    let mut sim = Simulation::new(scene);
    let water = sim.particles().count(Kind::is_fluid);
    let wall = sim.particles().len() - water;
    let (mut record, resumed_from) = start_or_resume(scene, options, &mut sim)?;
    let bar = progress_bar(steps, options.progress_bar);
    bar.set_position(sim.steps_done);
    let start_step = sim.steps_done;
    let started = Instant::now();
    while sim.steps_done < steps {
        sim.step()?;
        if sim.steps_done.is_multiple_of(stride) {
            store_frame(&mut sim, &mut record);
        }
        bar.set_position(sim.steps_done);
        on_progress(&Progress { step: sim.steps_done, steps, time: sim.time() });
        let interrupted = options.interrupt.as_ref().is_some_and(|flag| flag.load(Ordering::SeqCst));
        let due = interrupted
            || sim.steps_done.is_multiple_of(p.checkpoint_every as u64)
            || sim.steps_done == steps;
        if let Some(path) = options.checkpoint.as_ref().filter(|_| due) {
            save_checkpoint(path, scene, &sim, &record)?;
        }
        if interrupted && sim.steps_done < steps {
            bar.abandon();
            return Err(SimError::Interrupted {
                step: sim.steps_done,
                checkpoint: options.checkpoint.clone(),
            });
        }
    }
    bar.finish_and_clear();
    let wall_time_s = started.elapsed().as_secs_f64();
    let mut summary = summarize(&sim, &record, water, wall, sim.steps_done - start_step, wall_time_s);
    summary.resumed_from = resumed_from;
    Ok(SimulationOutput {
        frames: record.frames,
        frame_dt: p.stride as f64 * p.dt,
        origin_x: scene.frame_origin_x(),
        length_x: scene.length_x(),
        rest_level: scene.rest_level(),
        summary,
    })
}

/// Restores the checkpoint when resuming, and stores the frame of step 0 when starting;
/// returns the frames so far and the step resumed from.
fn start_or_resume(
    scene: &Scene,
    options: &RunOptions,
    sim: &mut Simulation,
) -> Result<(Record, Option<u64>), SimError> {
    let mut record = Record::default();
    let mut resumed_from = None;
    match (&options.checkpoint, options.resume) {
        (Some(path), true) => {
            let state = checkpoint::read(path, &scene.digest)
                .map_err(|error| SimError::Checkpoint { path: path.clone(), error })?;
            sim.restore(state.particles.into_owned(), state.steps_done, state.counters, state.inflow);
            record = state.record.into_owned();
            resumed_from = Some(state.steps_done);
        }
        (None, true) => return Err(SimError::ResumeWithoutCheckpoint),
        _ => {}
    }
    if sim.steps_done == 0 && record.frames.is_empty() {
        store_frame(sim, &mut record);
    }
    Ok((record, resumed_from))
}

/// Appends the frame of the current state and its fluid particle count.
fn store_frame(sim: &mut Simulation, record: &mut Record) {
    let frame = sim.frame();
    record.frames.push(frame);
    record.fluid_counts.push(sim.particles().count(Kind::is_fluid) as u64);
}

/// Writes the state and the frames so far to the checkpoint at `path`.
fn save_checkpoint(path: &Path, scene: &Scene, sim: &Simulation, record: &Record) -> Result<(), SimError> {
    let state = checkpoint::State {
        steps_done: sim.steps_done,
        counters: sim.counters,
        inflow: sim.inflow,
        particles: Cow::Borrowed(sim.particles()),
        record: Cow::Borrowed(record),
    };
    checkpoint::write(path, &scene.digest, &state)
        .map_err(|error| SimError::Checkpoint { path: path.to_path_buf(), error })
}

/// A progress bar with ETA on stderr, or a hidden one.
fn progress_bar(steps: u64, shown: bool) -> indicatif::ProgressBar {
    if !shown {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(steps);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} {wide_bar} {pos}/{len} steps, {per_sec}, ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// The summary of a finished run (`resumed_from` left for the caller).
fn summarize(
    sim: &Simulation,
    record: &Record,
    water: usize,
    wall: usize,
    steps_this_run: u64,
    wall_time_s: f64,
) -> RunSummary {
    let surface: u64 = record.frames.iter().map(|f| f.surface.len() as u64).sum();
    let splash: u64 = record.frames.iter().map(|f| f.splash.len() as u64).sum();
    let frames = record.frames.len().max(1) as f64;
    let mean_kept = (surface + splash) as f64 / frames;
    let mean_fluid = record.fluid_counts.iter().sum::<u64>() as f64 / frames;
    let counters = sim.counters;
    RunSummary {
        water,
        wall,
        steps: sim.steps_done,
        steps_this_run,
        wall_time_s,
        particle_steps_per_s: if wall_time_s > 0.0 {
            (water + wall) as f64 * steps_this_run as f64 / wall_time_s
        } else {
            0.0
        },
        mean_kept_particles: mean_kept,
        mean_surface_particles: surface as f64 / frames,
        mean_splash_particles: splash as f64 / frames,
        particle_reduction: if mean_kept > 0.0 { mean_fluid / mean_kept } else { 0.0 },
        collisions: counters.collisions,
        escapes: counters.escapes,
        max_courant: counters.max_courant,
        mean_ppe_iterations: if sim.steps_done > 0 {
            counters.ppe_iterations as f64 / sim.steps_done as f64
        } else {
            0.0
        },
        recycled: sim.inflow.removed,
        substeps: counters.substeps,
        resumed_from: None,
    }
}

/// Result of [`measure_throughput`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Throughput {
    /// Water + wall + dummy particles.
    pub particles: usize,
    /// Steps timed.
    pub steps: u64,
    /// Wall-clock time of the timed steps, s.
    pub wall_time_s: f64,
    /// particles × steps / wall time.
    pub particle_steps_per_s: f64,
    /// Mean pressure-solve iterations per timed step.
    pub mean_ppe_iterations: f64,
}

/// Times `steps` steps of `scene` (after `warmup` untimed ones), the benchmark of issue 3.
/// Wire it into a criterion bench or an example; see `docs/mps.md`.
///
/// # Errors
/// A guard that fired.
pub fn measure_throughput(scene: &Scene, warmup: u64, steps: u64) -> Result<Throughput, SimError> {
    let mut sim = Simulation::new(scene);
    for _ in 0..warmup {
        sim.step()?;
    }
    let iterations_before = sim.counters.ppe_iterations;
    let started = Instant::now();
    for _ in 0..steps {
        sim.step()?;
    }
    let wall_time_s = started.elapsed().as_secs_f64();
    let particles = sim.particles().len();
    Ok(Throughput {
        particles,
        steps,
        wall_time_s,
        particle_steps_per_s: particles as f64 * steps as f64 / wall_time_s,
        mean_ppe_iterations: (sim.counters.ppe_iterations - iterations_before) as f64 / steps.max(1) as f64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use waveslice_frames::SurfaceFrame;

    /// Water that followed a piston behind its rest face (negative simulation x) lands
    /// inside the frames' domain, at its distance from the rearmost piston face.
    #[test]
    fn simulation_frames_move_to_the_domain_start() {
        let run = SimulationOutput {
            frames: vec![SurfaceFrame {
                surface: vec![[-0.02, 0.1], [3.0, 0.2]],
                splash: vec![[-0.01, 0.3, 1.0, 2.0]],
            }],
            frame_dt: 0.01,
            origin_x: -0.05,
            length_x: 3.54,
            rest_level: 0.24,
            summary: RunSummary::default(),
        };
        let sequence = run.into_frame_sequence();
        let frame = &sequence.frames[0];
        assert!((frame.surface[0][0] - 0.03).abs() < 1e-12);
        assert!((frame.surface[1][0] - 3.05).abs() < 1e-12);
        assert!((frame.splash[0][0] - 0.04).abs() < 1e-12);
        assert_eq!(frame.splash[0][1..], [0.3, 1.0, 2.0]);
        assert_eq!(sequence.scales.length_x, 3.54);
    }
}
