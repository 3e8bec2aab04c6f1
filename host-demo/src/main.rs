//! The `waveslice` command line: bake, inspect, play and show.

mod view;

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Parser, Subcommand};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use waveslice_bake::animation::AnimationSettings;

use waveslice::pipeline::{PipelineOptions, scene_to_blob};
use waveslice::showcase::{ShowOptions, render_blob};
use waveslice_bake::baker::{bake_sequence, write_atomically};
use waveslice_bake::blob_info::{describe, reference_heights};
use waveslice_bake::fbm::{self, NoiseFilter, NoiseParams};
use waveslice_bake::playback::player;
use waveslice_core::blob::{HEADER_READ_LEN, check_header};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::limits::CLOCK_AND_SPEED_LIMIT;
use waveslice_core::query::QueryPoint;
use waveslice_core::{Blob, Settings};
use waveslice_frames::read_frames_dir;
use waveslice_mps::guards::SimError;
use waveslice_mps::run::RunOptions;
use waveslice_mps::scene::Scene;

#[derive(Parser, Debug)]
#[command(
    name = "waveslice",
    version,
    about = "Stochastic extension of 2D water simulations into animated 3D height fields"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Bake a scene (`bake SCENE.toml -o OUT.wsb`: MPS simulation, then the blob) or external
    /// frames (`bake --frames DIR --animation FILE -o OUT.wsb`).
    Bake {
        /// Scene file (TOML), simulated with the 2D MPS solver.
        scene: Option<PathBuf>,
        /// Continue an interrupted scene bake from its checkpoint (OUT.wsb.checkpoint).
        #[arg(long)]
        resume: bool,
        /// Also write the extracted frames in the external-frames format.
        #[arg(long)]
        frames_out: Option<PathBuf>,
        /// Directory of external frames (frames.toml + 00000.csv, …).
        #[arg(long)]
        frames: Option<PathBuf>,
        /// Animation settings file (TOML); every key has the paper's default.
        #[arg(long)]
        animation: Option<PathBuf>,
        /// Output blob.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Write the height field at clock tau (noise rows) as CSV: M lines of N values in metres;
    /// or with --at X,Z print the height at one point.
    Heights {
        /// The blob.
        blob: PathBuf,
        /// Clock in noise rows (>= 0).
        // Negative values reach tau_q16's range message; without this clap reads `-1` as a
        // flag and suggests `-- -1`, which does not work here.
        #[arg(long, allow_negative_numbers = true)]
        tau: f64,
        /// Use the float64 literal reference over the particles (needs --frames).
        #[arg(long, conflicts_with = "at")]
        reference: bool,
        /// The frames the blob was baked from (for --reference).
        #[arg(long)]
        frames: Option<PathBuf>,
        /// Print the height at one point instead of writing the CSV: X,Z in mesh cells along x
        /// and z (decimal, 0..=N and 0..=M; cell centres at n + 0.5), bilinear between the four
        /// surrounding cell centres (the core's `height_at`).
        #[arg(long, value_name = "X,Z", allow_hyphen_values = true)]
        at: Option<String>,
        /// Output CSV.
        #[arg(short, long, required_unless_present = "at")]
        output: Option<PathBuf>,
    },
    /// Write a float64 fBm table as CSV: T lines of K values.
    Noise {
        #[arg(long)]
        seed: u64,
        #[arg(long)]
        rows: usize,
        #[arg(long)]
        slices: usize,
        #[arg(long)]
        beta: f64,
        #[arg(long)]
        gamma: Option<f64>,
        #[arg(long)]
        cutoff: f64,
        /// The pass filter of the table.
        #[arg(long, value_parser = PossibleValuesParser::new(NoiseFilter::NAMES).try_map(|name| name.parse::<NoiseFilter>()))]
        filter: NoiseFilter,
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Print a blob's header and memory budget.
    Inspect {
        /// The blob.
        blob: PathBuf,
    },
    /// Render a blob's animation: numbered PNG frames and an animated PNG.
    Render {
        /// The blob.
        blob: PathBuf,
        /// Output directory.
        #[arg(short, long)]
        output: PathBuf,
        /// Frames, spread over the clock range that shows new simulation frames.
        #[arg(long, default_value_t = 48)]
        frames: usize,
        /// Image size, WIDTHxHEIGHT.
        #[arg(long, default_value = "640x360")]
        size: String,
        /// Also write animation.png (APNG).
        #[arg(long)]
        animated: bool,
        /// Orthographic top-down view.
        #[arg(long)]
        top_down: bool,
    },
    /// Reproduce the paper's Figures 8, 9, 12, 13 and 14 as labelled contact sheets.
    Figures {
        /// Output directory.
        #[arg(short, long, default_value = "out/figures")]
        output: PathBuf,
        /// Clock (noise rows) at which every tile is shown [default: the middle of the clocks
        /// at which every slice's frame is stored].
        #[arg(long, allow_negative_numbers = true)]
        tau: Option<f64>,
        /// Tile size, WIDTHxHEIGHT.
        #[arg(long, default_value = "480x270")]
        size: String,
        /// Use the paper-sized scenes/surging.toml and scenes/ripple.toml (minutes of
        /// simulation) instead of scenes/surging-figures.toml and scenes/ripple-figures.toml
        /// (about half a minute together).
        #[arg(long)]
        paper: bool,
    },
    /// Bake, measure and picture every scene (surging, ripple, whirlpool, still tank): a still
    /// and a short animated PNG each, and DIR/gallery.md with their measured numbers.
    Gallery {
        /// Output directory: DIR/gallery.md and DIR/gallery/*.png (`-o docs` remakes docs/gallery.md).
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
        /// The small scenes (seconds) instead of the paper-sized ones (minutes each).
        #[arg(long)]
        small: bool,
        /// Frames of each animated PNG (1..=240).
        #[arg(long, default_value_t = 24)]
        frames: usize,
    },
    /// Run the MPS validation cases (hydrostatic tank, dam break, stability over Courant
    /// numbers): a table against the references and PNG charts.
    Validate {
        /// Output directory for the charts.
        #[arg(short, long, default_value = "out/validate")]
        output: PathBuf,
        /// Use the small scenes (seconds instead of minutes).
        #[arg(long)]
        small: bool,
    },
    /// Play a blob in the browser: write the viewer page, its WebAssembly module and the blob
    /// into a directory and serve it on 127.0.0.1 (until Ctrl-C).
    View {
        /// The blob.
        blob: PathBuf,
        /// TCP port on 127.0.0.1 (0: a free port the system picks).
        #[arg(long, default_value_t = 8000)]
        port: u16,
        /// Directory for the page, the module and the blob (served as it is on each request).
        #[arg(long, default_value = "out/view")]
        out: PathBuf,
    },
    /// Bake the built-in scene, animate it and write viewable output under out/.
    Demo {
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Frames to render.
        #[arg(long, default_value_t = 48)]
        frames: usize,
    },
}

fn print_bake_report(output: &Path, report: &waveslice_bake::baker::BakeReport) {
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
fn bake_scene(path: &Path, resume: bool, frames_out: Option<&Path>, output: &Path) -> Result<()> {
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
        bail!(
            "{} holds an interrupted bake of {}: pass --resume to continue it, or delete the file to start over",
            checkpoint.display(),
            output.display()
        );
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

/// Reads a blob file: its header first (the first [`HEADER_READ_LEN`] bytes: a ripple or
/// whirlpool blob's scene block follows the 128-byte header), checked against the file's length, and
/// only then the rest, so that a large file that is not a blob is refused without being read
/// whole.
fn read_blob(path: &Path) -> Result<Vec<u8>> {
    use std::io::Read;
    let context = || format!("cannot read blob {}", path.display());
    let mut file = fs::File::open(path).with_context(context)?;
    let length = file.metadata().with_context(context)?.len();
    let mut header = Vec::with_capacity(usize::from(HEADER_READ_LEN));
    file.by_ref().take(u64::from(HEADER_READ_LEN)).read_to_end(&mut header).with_context(context)?;
    check_header(&header, length).with_context(|| format!("{} is not a valid blob", path.display()))?;
    let mut bytes = header;
    bytes.try_reserve_exact(usize::try_from(length)?.saturating_sub(bytes.len())).with_context(context)?;
    file.read_to_end(&mut bytes).with_context(context)?;
    Ok(bytes)
}

/// The checked view of a blob read from `path` (parsed once; errors name the file).
fn parse_blob<'a>(path: &Path, bytes: &'a [u8]) -> Result<Blob<&'a [u8]>> {
    Blob::new_checked(bytes).with_context(|| format!("{} is not a valid blob", path.display()))
}

fn write_csv_rows(path: &Path, columns: usize, values: &[f64]) -> Result<()> {
    let mut out = String::with_capacity(values.len() * 20);
    for row in values.chunks(columns) {
        let line: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    write_atomically(path, out.as_bytes()).with_context(|| format!("cannot write {}", path.display()))
}

/// `WIDTHxHEIGHT`, each 1..=8192.
fn parse_size(size: &str) -> Result<(u32, u32)> {
    let parsed =
        size.split_once('x').and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
    match parsed {
        Some((w, h)) if (1..=8192).contains(&w) && (1..=8192).contains(&h) => Ok((w, h)),
        _ => bail!("--size {size} must be WIDTHxHEIGHT with each side in 1..=8192"),
    }
}

/// The clock in Q16.16, checked after rounding: a value just below the limit rounds up to it
/// and would wrap to 0 in the fixed-point type.
fn tau_q16(tau: f64) -> Result<U16F16> {
    let limit = f64::from(CLOCK_AND_SPEED_LIMIT);
    let rounded = (tau.is_finite() && (0.0..limit).contains(&tau)).then(|| U16F16::checked_from_num(tau));
    match rounded.flatten() {
        Some(clock) => Ok(clock),
        None => bail!(
            "--tau {tau} is out of range (allowed: 0 <= tau <= {} noise rows, the largest Q16.16 clock)",
            U16F16::MAX.to_num::<f64>()
        ),
    }
}

/// The blob is written at the end of a bake, possibly after hours of simulation: a path that
/// cannot take it is refused before the simulation starts.
fn check_output_file(output: &Path) -> Result<()> {
    if output.is_dir() {
        bail!("-o {}: is a directory; give the blob's file name", output.display());
    }
    let parent = output.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!("-o {}: the directory {} does not exist", output.display(), parent.display());
    }
    Ok(())
}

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
        Command::Bake { scene: Some(scene), resume, frames_out, frames, animation, output } => {
            if frames.is_some() || animation.is_some() {
                bail!(
                    "bake SCENE.toml takes its frames and animation from the scene; drop --frames/--animation"
                );
            }
            bake_scene(&scene, resume, frames_out.as_deref(), &output)?;
        }
        Command::Bake { scene: None, resume, frames_out, frames, animation, output } => {
            let Some(dir) = frames else { bail!("bake needs a SCENE.toml or --frames DIR") };
            if resume || frames_out.is_some() {
                bail!("--resume and --frames-out apply to scene bakes only");
            }
            bake_frames(&dir, animation.as_deref(), &output)?;
        }
        Command::Heights { blob, tau, at: Some(at), .. } => {
            height_at(&blob, tau, &at)?;
        }
        Command::Heights { blob, tau, reference: use_reference, frames, output, at: None } => {
            let Some(output) = output else { bail!("heights needs -o FILE.csv (or --at X,Z)") };
            heights(&blob, tau, use_reference, frames.as_deref(), &output)?;
        }
        Command::Noise { seed, rows, slices, beta, gamma, cutoff, filter, output } => {
            let table = fbm::synthesize(&NoiseParams { rows, slices, beta, gamma, cutoff, filter, seed })?;
            fbm::write_csv(&table, &output).with_context(|| format!("cannot write {}", output.display()))?;
        }
        Command::Inspect { blob } => {
            let bytes = read_blob(&blob)?;
            print!("{}", describe(&parse_blob(&blob, &bytes)?));
        }
        Command::Render { blob, output, frames, size, animated, top_down } => {
            let (width, height) = parse_size(&size)?;
            let options = ShowOptions { width, height, frames, animated, top_down, ..ShowOptions::default() };
            render(&blob, &output, &options)?;
        }
        Command::Figures { output, tau, size, paper } => figures(&output, tau, &size, paper)?,
        Command::Gallery { output, small, frames } => gallery(&output, small, frames)?,
        Command::Validate { output, small } => {
            let report = waveslice::validate::run(&output, small)?;
            for chart in &report.charts {
                println!("wrote {}", chart.display());
            }
        }
        Command::View { blob, port, out } => view(&blob, port, &out)?,
        Command::Demo { out, frames } => demo(&out, frames)?,
    }
    Ok(())
}

/// `bake --frames DIR [--animation FILE]`: external frames to a blob.
fn bake_frames(dir: &Path, animation: Option<&Path>, output: &Path) -> Result<()> {
    let settings = match animation {
        Some(path) => {
            let text = fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
            AnimationSettings::from_toml_str(&text, &path.display().to_string())?
        }
        None => AnimationSettings::default(),
    };
    let sequence = read_frames_dir(dir)?;
    let (bytes, report) = bake_sequence(&sequence, &settings)?;
    write_atomically(output, &bytes).with_context(|| format!("cannot write {}", output.display()))?;
    print_bake_report(output, &report);
    Ok(())
}

/// `heights BLOB --tau T`: the played field at `tau`, or with `use_reference` the float64
/// reference over the particles of `frames` (which `--reference` requires).
fn heights(blob: &Path, tau: f64, use_reference: bool, frames: Option<&Path>, output: &Path) -> Result<()> {
    let bytes = read_blob(blob)?;
    let view = parse_blob(blob, &bytes)?;
    let fields = *view.fields();
    let clock = tau_q16(tau)?;
    let metres = if use_reference {
        let Some(dir) = frames else {
            bail!("--reference needs --frames DIR: the blob holds profiles, not particles")
        };
        let sequence = read_frames_dir(dir)?;
        if sequence.frames.len() != fields.frames as usize {
            bail!("{} holds {} frames but the blob {}", dir.display(), sequence.frames.len(), fields.frames);
        }
        reference_heights(&view, &sequence.frames, clock.to_num::<f64>()).heights
    } else {
        let mut animator = player(view, Settings::from_blob(&view))?;
        animator.set_clock(clock);
        animator.field().metres(fields.rest_level, fields.height_quantum)
    };
    write_csv_rows(output, fields.columns as usize, &metres)
}

/// A decimal coordinate in cells as Q16.16, rounded to nearest; values past `i32` saturate
/// (they are outside every mesh, which the core then reports).
fn cells_q16(v: f64) -> i32 {
    (v * 65_536.0).round().clamp(i32::MIN as f64, i32::MAX as f64) as i32
}

/// `heights BLOB --tau T --at X,Z`: the played height at one point, in metres, with the cell
/// centres and fractions the core blended.
fn height_at(blob: &Path, tau: f64, at: &str) -> Result<()> {
    let parsed = at
        .split_once(',')
        .and_then(|(x, z)| Some((x.trim().parse::<f64>().ok()?, z.trim().parse::<f64>().ok()?)));
    let Some((x, z)) = parsed.filter(|(x, z)| x.is_finite() && z.is_finite()) else {
        bail!("--at {at}: expected X,Z, two numbers in mesh cells (for example --at 3.5,7.25)")
    };
    let bytes = read_blob(blob)?;
    let view = parse_blob(blob, &bytes)?;
    let fields = *view.fields();
    let clock = tau_q16(tau)?;
    let mut animator = player(view, Settings::from_blob(&view))?;
    animator.set_clock(clock);
    let (x_q16, z_q16) = (cells_q16(x), cells_q16(z));
    let h = match animator.height_at(x_q16, z_q16) {
        Ok(h) => h,
        Err(e) => bail!("--at {at}: {e}"),
    };
    let p = QueryPoint::locate(x_q16, z_q16, u32::from(fields.columns), u32::from(fields.rows))
        .map_err(|e| anyhow::anyhow!("--at {at}: {e}"))?;
    let metres = fields.rest_level + f64::from(h) * fields.height_quantum;
    println!(
        "height {metres:.6} m ({h} quanta from the rest level {} m) at tau {} and x, z = {}, {} cells \
         (Q16.16 {x_q16}, {z_q16}; {:.4} m, {:.4} m): bilinear between the centres of columns {}..={} and rows {}..={} \
         at fractions {:.5}, {:.5}",
        fields.rest_level,
        clock.to_num::<f64>(),
        f64::from(x_q16) / 65_536.0,
        f64::from(z_q16) / 65_536.0,
        f64::from(x_q16) / 65_536.0 * fields.length_x / f64::from(fields.columns),
        f64::from(z_q16) / 65_536.0 * fields.length_z / f64::from(fields.rows),
        p.columns[0],
        p.columns[1],
        p.rows[0],
        p.rows[1],
        f64::from(p.fx_q16) / 65_536.0,
        f64::from(p.fz_q16) / 65_536.0,
    );
    Ok(())
}

/// `render BLOB -o DIR`.
fn render(blob: &Path, output: &Path, options: &ShowOptions) -> Result<()> {
    let bytes = read_blob(blob)?;
    let result = render_blob(parse_blob(blob, &bytes)?, output, options)?;
    println!(
        "rendered {} frames into {}{}",
        result.frames.len(),
        output.display(),
        result.animation.map(|a| format!(", animation {}", a.display())).unwrap_or_default()
    );
    Ok(())
}

/// `figures [--paper]`: the paper's figures from the figures scene (or the paper-sized one).
fn figures(output: &Path, tau: Option<f64>, size: &str, paper: bool) -> Result<()> {
    use waveslice::figures::{figures_scene, paper_figures, ripple_figures, ripple_figures_scene};
    let size = parse_size(size)?;
    if let Some(tau) = tau {
        tau_q16(tau)?;
    }
    waveslice::showcase::check_output_dir(output)?;
    figure_set(&figures_scene(paper)?, &paper_figures(), tau, size, output)?;
    figure_set(&ripple_figures_scene(paper)?, &ripple_figures(), tau, size, output)
}

/// Simulates `scene` once and writes `figures` from its frames.
fn figure_set(
    scene: &waveslice_mps::scene::Scene,
    figures: &[waveslice::figures::Figure],
    tau: Option<f64>,
    size: (u32, u32),
    output: &Path,
) -> Result<()> {
    use waveslice::figures::{FigureInput, Tank, write_figures};
    let options = PipelineOptions {
        run: RunOptions { progress_bar: true, ..RunOptions::default() },
        ..PipelineOptions::default()
    };
    let baked = scene_to_blob(scene, &options, |_| {})?;
    let input = FigureInput {
        origin: &scene.origin,
        sequence: &baked.sequence,
        settings: &baked.settings,
        tank: Tank::of_scene(scene, &baked.sequence.scales),
    };
    for figure in write_figures(&input, figures, tau, size, output)? {
        println!("wrote {} and {}", figure.image.display(), figure.text.display());
        for line in &figure.lines {
            println!("  {line}");
        }
    }
    Ok(())
}

/// `gallery [--small]`: every scene baked, measured and pictured.
fn gallery(output: &Path, small: bool, frames: usize) -> Result<()> {
    if !(1..=240).contains(&frames) {
        bail!("--frames {frames} is out of range (allowed: 1..=240)");
    }
    let options = waveslice::gallery::GalleryOptions { small, frames, ..Default::default() };
    let shown = waveslice::gallery::run(output, &options, |s| {
        let f = &s.figures;
        println!(
            "{}: wave height {:.2} h, 4σ {:.2} h, spread {:.2} h, splash in {:.0} % of frames ({:.2} per frame), \
             {:.1} surface per frame, bake {:.1} s -> {}",
            s.origin,
            f.crest_to_trough,
            f.four_sigma,
            s.spread,
            100.0 * f.frames_with_splash,
            f.splash_per_frame,
            f.surface_per_frame,
            s.bake_s,
            output.join(&s.still).display()
        );
    })?;
    println!("wrote {} ({} scenes)", output.join("gallery.md").display(), shown.len());
    Ok(())
}

/// `view BLOB`: checks the blob (the host plays the same sizes as the viewer), writes the
/// viewer and the blob into `out`, then serves `out` on 127.0.0.1:`port`.
fn view(blob: &Path, port: u16, out: &Path) -> Result<()> {
    let bytes = read_blob(blob)?;
    let parsed = parse_blob(blob, &bytes)?;
    player(parsed, Settings::from_blob(&parsed))
        .with_context(|| format!("{} cannot be played", blob.display()))?;
    let wasm = view::locate_wasm()?;
    warn_if_stale(&wasm);
    waveslice::showcase::check_output_dir(out)?;
    let name = view::served_blob_name(blob);
    let files = view::write_viewer(out, "index.html", &wasm, Some((&name, &bytes)))?;
    println!("{}", view::describe_files(out, &files));
    // Bound before the address is printed: a client that reads it can connect at once.
    let listener = view::bind(port)?;
    let address = listener.local_addr().context("cannot read the listening address")?;
    println!("serving {} at http://{address}/?blob={name}  (Ctrl-C stops)", out.display());
    view::serve(&listener, out, "index.html")
}

fn warn_if_stale(wasm: &view::Wasm) {
    if let Some(source) = &wasm.stale {
        eprintln!(
            "warning: {} is older than {}: rerun {} for a module that matches the sources",
            wasm.path.display(),
            source.display(),
            view::BUILD_SCRIPT
        );
    }
}

/// `demo`: bake, render and index the built-in scene under `out`, with the browser viewer
/// when its WebAssembly module is built.
fn demo(out: &Path, frames: usize) -> Result<()> {
    let started = std::time::Instant::now();
    let wasm = view::locate_wasm();
    let write_viewer;
    let viewer: Option<waveslice::demo::WriteViewer<'_>> = match &wasm {
        Ok(module) => {
            warn_if_stale(module);
            write_viewer = move |dir: &Path| {
                view::write_viewer(dir, "viewer.html", module, None).map_err(std::io::Error::other)?;
                Ok(dir.join("viewer.html"))
            };
            Some(&write_viewer)
        }
        Err(_) => None,
    };
    let result = waveslice::demo::run(out, frames, viewer)?;
    println!("demo: {} baked into {} ({} bytes)", result.scene, result.blob.display(), result.bake.bytes);
    println!("  {} shaded frames in {}", result.frames.len(), out.join("frames").display());
    if let Some(a) = &result.animation {
        println!("  animation         {}", a.display());
    }
    println!("  {} height maps in {}", result.height_maps.len(), out.join("heights").display());
    match (&result.viewer, &wasm) {
        (Some(page), _) => println!(
            "  browser viewer    {}  (or serve it: waveslice view {})",
            page.display(),
            result.blob.display()
        ),
        (None, Err(e)) => println!("  browser viewer    not written: {e:#}"),
        (None, Ok(_)) => {}
    }
    println!("  open              {}  ({:.1} s)", result.index.display(), started.elapsed().as_secs_f64());
    Ok(())
}
