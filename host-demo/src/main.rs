//! The `waveslice` command line: bake, inspect, play and show. `args` holds the clap
//! definitions; each command's work is in its module.

mod args;
mod bake_cmd;
mod blob_file;
mod heights_cmd;
mod show_cmd;
mod view;

use anyhow::{Context, Result, bail};
use clap::Parser;
use waveslice_bake::blob_info::describe;
use waveslice_bake::fbm::{self, NoiseParams};
use waveslice_mps::guards::SimError;

use args::{Cli, Command};
use bake_cmd::{bake_frames, bake_scene};
use blob_file::{parse_blob, read_blob};
use heights_cmd::{height_at, heights};
use show_cmd::{demo, figures, gallery, parse_size, render, serve_view};
use waveslice::blob_render::ShowOptions;

/// The exit code of a run stopped by Ctrl-C: 128 + SIGINT, as shells report it.
const INTERRUPTED_EXIT: u8 = 130;

fn main() -> std::process::ExitCode {
    // Print the error chain as one message (no backtrace even with RUST_BACKTRACE set):
    // every error here names what was wrong and the remedy.
    match run(Cli::parse().command) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            let interrupted = e
                .chain()
                .any(|cause| matches!(cause.downcast_ref::<SimError>(), Some(SimError::Interrupted { .. })));
            if interrupted {
                std::process::ExitCode::from(INTERRUPTED_EXIT)
            } else {
                std::process::ExitCode::FAILURE
            }
        }
    }
}

fn run(command: Command) -> Result<()> {
    match command {
        // The `source` group of `Command::Bake` gives exactly one of SCENE and --frames.
        Command::Bake { scene: Some(scene), resume, frames_out, output, .. } => {
            bake_scene(&scene, resume, frames_out.as_deref(), &output)?;
        }
        Command::Bake { frames: Some(dir), animation, output, .. } => {
            bake_frames(&dir, animation.as_deref(), &output)?;
        }
        Command::Bake { scene: None, frames: None, .. } => bail!("bake needs a SCENE.toml or --frames DIR"),
        Command::Heights { blob, tau, at: Some(at), .. } => {
            height_at(&blob, &tau, &at)?;
        }
        Command::Heights { blob, tau, reference: use_reference, frames, output, at: None } => {
            let Some(output) = output else { bail!("heights needs -o FILE.csv (or --at X,Z)") };
            heights(&blob, &tau, use_reference, frames.as_deref(), &output)?;
        }
        Command::Noise { seed, rows, slices, beta, gamma, cutoff, filter, output } => {
            let table = fbm::synthesize(&NoiseParams { rows, slices, beta, gamma, cutoff, filter, seed })?;
            fbm::write_csv(&table, &output).with_context(|| format!("cannot write {}", output.display()))?;
        }
        Command::Inspect { blob } => {
            let bytes = read_blob(&blob)?;
            print!("{}", describe(&parse_blob(&blob, &bytes)?));
        }
        Command::Render {
            blob,
            output,
            frames,
            size,
            animated,
            top_down,
            no_foam,
            no_artificial_splashes,
        } => {
            let (width, height) = parse_size(&size)?;
            let mut options =
                ShowOptions { width, height, frames, animated, top_down, ..ShowOptions::default() };
            options.foam.enabled = !no_foam;
            if no_artificial_splashes {
                options.splashes.per_real = 0;
            }
            render(&blob, &output, &options)?;
        }
        Command::Figures { output, tau, size, paper } => figures(&output, tau.as_ref(), &size, paper)?,
        Command::Gallery { output, small, frames } => gallery(&output, small, frames)?,
        Command::Validate { output, small } => {
            let report = waveslice::validate::run(&output, small)?;
            for chart in &report.charts {
                println!("wrote {}", chart.display());
            }
        }
        Command::View { blobs, port, out } => serve_view(&blobs, port, &out)?,
        Command::Demo { out, frames } => demo(&out, frames)?,
    }
    Ok(())
}
