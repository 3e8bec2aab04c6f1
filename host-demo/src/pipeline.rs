//! Scene file to blob, the one orchestration of the pipeline stages: the scene's animation
//! settings and noise tables, the MPS simulation, its frames and the bake. `waveslice bake`,
//! `waveslice demo` and `waveslice figures` all go through [`scene_to_blob`], so they cannot
//! drift apart (which settings are checked first, which noise tables a scene bakes with).

use std::fmt;
use std::path::PathBuf;

use waveslice_bake::animation::{AnimationError, AnimationSettings};
use waveslice_bake::baker::{BakeError, BakeReport, bake, noise_grids, noise_tables};
use waveslice_bake::fbm::NoiseError;
use waveslice_frames::{FrameSequence, FramesError, write_frames_dir};
use waveslice_mps::guards::SimError;
use waveslice_mps::run::{Progress, RunOptions, RunSummary, simulate};
use waveslice_mps::scene::Scene;

/// How to run a scene through the pipeline.
#[derive(Debug, Clone, Default)]
pub struct PipelineOptions {
    /// Checkpointing, resuming, progress bar and interrupt flag of the simulation.
    pub run: RunOptions,
    /// Also write the extracted frames here, in the external-frames format. They are written
    /// before the bake, so that a bake refused after a long simulation still leaves frames
    /// that can be re-baked with other settings (`waveslice bake --frames`).
    pub frames_out: Option<PathBuf>,
}

/// Everything a scene bake produced.
#[derive(Debug, Clone)]
pub struct SceneBake {
    /// The blob's bytes.
    pub blob: Vec<u8>,
    /// What the baker chose and found.
    pub report: BakeReport,
    /// The simulation's summary line.
    pub summary: RunSummary,
    /// The frames the blob was baked from, in frame coordinates.
    pub sequence: FrameSequence,
    /// The scene's animation settings.
    pub settings: AnimationSettings,
}

/// The pipeline stage that failed; the cause is the [`source`](std::error::Error::source).
#[derive(Debug)]
pub enum PipelineError {
    /// The scene's animation tables are not valid animation settings.
    Settings(AnimationError),
    /// The `[noise]` settings cannot make the noise tables.
    Noise(NoiseError),
    /// The simulation was refused or stopped (a guard fired, or it was interrupted).
    Simulation {
        /// The scene's origin.
        origin: String,
        /// Why.
        source: SimError,
    },
    /// The extracted frames could not be written.
    FramesOut(FramesError),
    /// The baker refused the frames.
    Bake {
        /// The scene's origin.
        origin: String,
        /// Why.
        source: BakeError,
    },
}

impl fmt::Display for PipelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PipelineError::Settings(_) => write!(f, "invalid animation settings"),
            PipelineError::Noise(_) => write!(f, "[noise] settings"),
            PipelineError::Simulation { origin, .. } => write!(f, "simulating {origin}"),
            PipelineError::FramesOut(_) => write!(f, "cannot write the extracted frames"),
            PipelineError::Bake { origin, .. } => write!(f, "baking the frames of {origin}"),
        }
    }
}

impl std::error::Error for PipelineError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            PipelineError::Settings(e) => Some(e),
            PipelineError::Noise(e) => Some(e),
            PipelineError::Simulation { source, .. } => Some(source),
            PipelineError::FramesOut(e) => Some(e),
            PipelineError::Bake { source, .. } => Some(source),
        }
    }
}

/// Simulates `scene` and bakes its frames with the scene's animation settings.
///
/// The animation settings and the noise tables (one per ripple direction) are made before the simulation starts, so a
/// bad `[noise]` or `[sampling]` value fails in milliseconds rather than after the run.
/// `progress` is called after every simulation step.
///
/// # Errors
/// [`PipelineError`] naming the stage; its source is the stage's own error.
pub fn scene_to_blob(
    scene: &Scene,
    options: &PipelineOptions,
    progress: impl FnMut(&Progress),
) -> Result<SceneBake, PipelineError> {
    let settings = AnimationSettings::from_table(scene.animation.clone(), &scene.origin)
        .map_err(PipelineError::Settings)?;
    let noise = noise_tables(&settings).map_err(PipelineError::Noise)?;
    let simulated = simulate(scene, &options.run, progress)
        .map_err(|source| PipelineError::Simulation { origin: scene.origin.clone(), source })?;
    let summary = simulated.summary.clone();
    let sequence = simulated.into_frame_sequence();
    if let Some(dir) = &options.frames_out {
        write_frames_dir(dir, &sequence).map_err(PipelineError::FramesOut)?;
    }
    bake_with(scene, sequence, summary, settings, &noise)
}

/// Bakes `scene`'s animation settings on frames simulated before (`sequence`, with the run's
/// `summary`): the whirlpool on the ripple's frames, as the paper reuses them (SPEC §7).
///
/// # Errors
/// [`PipelineError`] naming the stage.
pub fn bake_frames_of(
    scene: &Scene,
    sequence: FrameSequence,
    summary: RunSummary,
) -> Result<SceneBake, PipelineError> {
    let settings = AnimationSettings::from_table(scene.animation.clone(), &scene.origin)
        .map_err(PipelineError::Settings)?;
    let noise = noise_tables(&settings).map_err(PipelineError::Noise)?;
    bake_with(scene, sequence, summary, settings, &noise)
}

fn bake_with(
    scene: &Scene,
    sequence: FrameSequence,
    summary: RunSummary,
    settings: AnimationSettings,
    noise: &[waveslice_bake::fbm::NoiseTable],
) -> Result<SceneBake, PipelineError> {
    let (blob, report) = bake(&sequence.frames, &sequence.scales, &settings, &noise_grids(noise))
        .map_err(|source| PipelineError::Bake { origin: scene.origin.clone(), source })?;
    Ok(SceneBake { blob, report, summary, sequence, settings })
}
