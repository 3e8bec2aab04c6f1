//! `bake`: a scene file through the MPS simulation, or external frames, into a blob.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use waveslice::pipeline::{PipelineOptions, scene_to_blob};
use waveslice_bake::animation::AnimationSettings;
use waveslice_bake::baker::{BakeError, bake_sequence, write_atomically};
use waveslice_core::ProfileError;
use waveslice_frames::{frame_file_name, read_frames_dir, splash_line};
use waveslice_mps::run::RunOptions;
use waveslice_mps::scene::Scene;

pub(crate) fn print_bake_report(output: &Path, report: &waveslice_bake::baker::BakeReport) {
    println!(
        "baked {} frames, {} splash particles into {} ({} bytes); height quantum {:.3e} m, \
         x-weight bits {}; F * max drop {} 1: frames {}",
        report.frames,
        report.splashes,
        output.display(),
        report.bytes,
        report.height_quantum,
        report.weight_bits_x,
        if report.monotonicity.monotone { "<=" } else { ">" },
        if report.monotonicity.monotone { "are monotone" } else { "can go backwards" },
    );
    if let Some(looped) = &report.looped {
        println!("{looped}");
    }
}

/// `bake SCENE.toml`: every setting is checked before the simulation starts; the simulation
/// checkpoints next to the output (`OUT.wsb.checkpoint`), Ctrl-C leaves a resumable state, and
/// the blob is written atomically.
pub(crate) fn bake_scene(path: &Path, resume: bool, frames_out: Option<&Path>, output: &Path) -> Result<()> {
    let scene = Scene::load(path)?;
    check_output_file(output)?;
    let checkpoint = PathBuf::from(format!("{}.checkpoint", output.display()));
    if resume && !checkpoint.exists() {
        bail!("--resume: no checkpoint {} to resume from", checkpoint.display());
    }
    // A checkpoint is removed when its bake finishes, so one that exists holds an interrupted
    // bake's finished steps: starting over would overwrite them (a long bake never loses
    // finished work without being told to).
    if !resume && checkpoint.exists() {
        // --resume is worth suggesting only when it would work.
        let c = checkpoint.display();
        match waveslice_mps::checkpoint::scene_digest(&checkpoint) {
            Ok(digest) if digest == scene.digest => bail!(
                "{c} holds an interrupted bake of {}: pass --resume to continue it, or delete {c} to start over",
                output.display()
            ),
            Ok(_) => bail!(
                "{c} holds an interrupted bake of a different scene text (the scene file changed since that \
                 bake was interrupted): delete {c} to bake {} from the start",
                path.display()
            ),
            Err(e) => bail!("{c} cannot be resumed: {e}; delete {c} to start the bake over"),
        }
    }
    let interrupt = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&interrupt);
    // Ctrl-C asks the run to checkpoint and stop; checkpoints are written atomically, so even
    // a second Ctrl-C during the write leaves the previous one intact.
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    let options = PipelineOptions {
        run: RunOptions {
            checkpoint: Some(checkpoint.clone()),
            resume,
            progress_bar: true,
            interrupt: Some(interrupt),
        },
        frames_out: frames_out.map(Path::to_path_buf),
    };
    let baked = scene_to_blob(&scene, &options, |_| {})?;
    write_atomically(output, &baked.blob).with_context(|| format!("cannot write {}", output.display()))?;
    // The blob now holds every finished step; the checkpoint is no longer needed.
    let _ = fs::remove_file(&checkpoint);
    print_bake_report(output, &baked.report);
    println!("{}", baked.summary);
    Ok(())
}

/// The blob is written at the end of a bake, possibly after hours of simulation: a path that
/// cannot take it is refused before the simulation starts.
pub(crate) fn check_output_file(output: &Path) -> Result<()> {
    if output.is_dir() {
        bail!("-o {}: is a directory; give the blob's file name", output.display());
    }
    let parent = output.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!("-o {}: the directory {} does not exist", output.display(), parent.display());
    }
    Ok(())
}

/// A profile error of external frames, named by the frame's file and, for a splash
/// particle, its line (the baker knows only the frame's index and the particle's).
fn in_frame_file(dir: &Path, error: BakeError) -> anyhow::Error {
    let BakeError::Profile { frame, source } = error else { return error.into() };
    let file = dir.join(frame_file_name(frame));
    let line = match source {
        ProfileError::SplashOutOfRange { particle, .. } => splash_line(&file, particle as usize),
        _ => None,
    };
    let at = line.map(|l| format!(":{l}")).unwrap_or_default();
    anyhow::anyhow!("{}{at}: {source}", file.display())
}

/// `bake --frames DIR [--animation FILE]`: external frames to a blob.
pub(crate) fn bake_frames(dir: &Path, animation: Option<&Path>, output: &Path) -> Result<()> {
    let settings = match animation {
        Some(path) => {
            let limit = waveslice_files::Limit {
                bytes: waveslice_bake::animation::MAX_ANIMATION_FILE_BYTES,
                what: "animation file",
            };
            let text = waveslice_files::read_regular_text(path, &limit)
                .with_context(|| format!("cannot read {}", path.display()))?;
            AnimationSettings::from_toml_str(&text, &path.display().to_string())?
        }
        None => AnimationSettings::default(),
    };
    let sequence = read_frames_dir(dir)?;
    let (bytes, report) = bake_sequence(&sequence, &settings).map_err(|e| in_frame_file(dir, e))?;
    write_atomically(output, &bytes).with_context(|| format!("cannot write {}", output.display()))?;
    print_bake_report(output, &report);
    Ok(())
}
