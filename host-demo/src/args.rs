//! The command line's definitions (clap): the subcommands, their arguments and help texts.

use std::path::PathBuf;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{ArgGroup, Parser, Subcommand};
use waveslice::cli_values::Given;
use waveslice_bake::fbm::NoiseFilter;

#[derive(Parser, Debug)]
#[command(
    name = "waveslice",
    version,
    about = "Stochastic extension of 2D water simulations into animated 3D height fields"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    /// Bake a scene (`bake SCENE.toml -o OUT.wsb`: MPS simulation, then the blob) or external
    /// frames (`bake --frames DIR --animation FILE -o OUT.wsb`).
    // The two forms as one required group: clap refuses neither or both, and the options of
    // the other form, with its usage line (exit code 2).
    #[command(group(ArgGroup::new("source").required(true).args(["scene", "frames"])))]
    Bake {
        /// Scene file (TOML), simulated with the 2D MPS solver.
        scene: Option<PathBuf>,
        /// Continue an interrupted scene bake from its checkpoint (OUT.wsb.checkpoint).
        #[arg(long, conflicts_with = "frames")]
        resume: bool,
        /// Also write the extracted frames in the external-frames format.
        #[arg(long, conflicts_with = "frames")]
        frames_out: Option<PathBuf>,
        /// Directory of external frames (frames.toml + 00000.csv, …).
        #[arg(long)]
        frames: Option<PathBuf>,
        /// Animation settings file (TOML); every key has the paper's default.
        #[arg(long, conflicts_with = "scene")]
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
        tau: Given,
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
        /// Draw no foam (by default steep crests and splashes foam the water).
        #[arg(long)]
        no_foam: bool,
        /// Draw no artificial splashes around the simulation's splash particles.
        #[arg(long)]
        no_artificial_splashes: bool,
    },
    /// Reproduce the paper's Figures 8, 9, 12, 13 and 14 as labelled contact sheets.
    Figures {
        /// Output directory.
        #[arg(short, long, default_value = "out/figures")]
        output: PathBuf,
        /// Clock (noise rows) at which every tile is shown [default: the middle of the clocks
        /// at which every slice's frame is stored].
        #[arg(long, allow_negative_numbers = true)]
        tau: Option<Given>,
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
    /// Play blobs in the browser: write the viewer page, its WebAssembly module and the blobs
    /// into a directory and serve those files on 127.0.0.1 (until Ctrl-C).
    View {
        /// The blobs (the printed address opens the first; the page's ?blob=NAME any of them).
        #[arg(required = true)]
        blobs: Vec<PathBuf>,
        /// TCP port on 127.0.0.1 (0: a free port the system picks).
        #[arg(long, default_value_t = 8000)]
        port: u16,
        /// Directory for the page, the module and the blobs: new, empty, or one `view` wrote
        /// before (it holds its .waveslice-view list). Only the files written are served, as
        /// they were written.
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
