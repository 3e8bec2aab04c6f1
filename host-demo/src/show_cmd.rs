//! The commands that show water: `render`, `figures`, `gallery`, `view` and `demo`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use waveslice::blob_render::{ShowOptions, render_blob};
use waveslice::pipeline::{PipelineOptions, scene_to_blob};
use waveslice_core::Settings;
use waveslice_mps::run::RunOptions;
use waveslice_player::player;

use crate::blob_file::{parse_blob, read_blob};
use crate::view;
use waveslice::cli_values::{Given, clock_q16};

/// `WIDTHxHEIGHT`, each 1..=8192.
pub(crate) fn parse_size(size: &str) -> Result<(u32, u32)> {
    let parsed =
        size.split_once('x').and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
    match parsed {
        Some((w, h)) if (1..=8192).contains(&w) && (1..=8192).contains(&h) => Ok((w, h)),
        _ => bail!("--size {size} must be WIDTHxHEIGHT with each side in 1..=8192"),
    }
}

/// `render BLOB -o DIR`.
pub(crate) fn render(blob: &Path, output: &Path, options: &ShowOptions) -> Result<()> {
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
pub(crate) fn figures(output: &Path, tau: Option<&Given>, size: &str, paper: bool) -> Result<()> {
    use waveslice::figures::{figures_scene, paper_figures, ripple_figures, ripple_figures_scene};
    let size = parse_size(size)?;
    // Checked as the player's clock, then shown as that clock.
    let tau = tau.map(clock_q16).transpose()?.map(|clock| clock.to_num::<f64>());
    waveslice::blob_render::check_output_dir(output)?;
    figure_set(&figures_scene(paper)?, &paper_figures(), tau, size, output)?;
    figure_set(&ripple_figures_scene(paper)?, &ripple_figures(), tau, size, output)
}

/// Simulates `scene` once and writes `figures` from its frames.
pub(crate) fn figure_set(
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
pub(crate) fn gallery(output: &Path, small: bool, frames: usize) -> Result<()> {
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

/// `view BLOB... [--port P] [--out DIR]`: every blob checked, the port bound, then the
/// page and the blobs written into `DIR` (see [`view::claim_dir`]) and served until Ctrl-C.
pub(crate) fn serve_view(blobs: &[PathBuf], port: u16, out: &Path) -> Result<()> {
    let mut served: Vec<(String, Vec<u8>)> = Vec::with_capacity(blobs.len());
    for (i, blob) in blobs.iter().enumerate() {
        let bytes = read_blob(blob)?;
        let parsed = parse_blob(blob, &bytes)?;
        player(parsed, Settings::from_blob(&parsed))
            .with_context(|| format!("{} cannot be played", blob.display()))?;
        let name = view::served_blob_name(blob);
        if let Some(j) = served.iter().position(|(other, _)| *other == name) {
            bail!(
                "{} and {} would both be served as {name}: rename one (a blob keeps its file name \
                 when it is plain: letters, digits, '.', '_', '-'; otherwise it is served as blob.wsb)",
                blobs[j].display(),
                blobs[i].display()
            );
        }
        served.push((name, bytes));
    }
    let wasm = view::locate_or_build_wasm()?;
    warn_if_stale(&wasm);
    // Bound before anything is written, so that a port in use leaves no files behind, and
    // before the address is printed, so that a client that reads it can connect at once.
    let listener = view::bind(port)?;
    let first = served.first().map(|(name, _)| name.clone()).unwrap_or_default();
    let files = view::viewer_files("index.html", &wasm, served);
    waveslice::blob_render::check_output_dir(out)?;
    view::claim_dir(out, &files.iter().map(|(name, _)| name.as_str()).collect::<Vec<_>>())?;
    let written = view::write_files(out, &files)?;
    println!("{}", view::describe_files(out, &written));
    let address = listener.local_addr().context("cannot read the listening address")?;
    println!("serving {} at http://{address}/?blob={first}  (Ctrl-C stops)", out.display());
    view::server::serve(&listener, view::server::Site::new(files, "index.html"))
}

pub(crate) fn warn_if_stale(wasm: &view::Wasm) {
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
pub(crate) fn demo(out: &Path, frames: usize) -> Result<()> {
    let started = std::time::Instant::now();
    let wasm = view::locate_or_build_wasm();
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
