//! Frames: one stored simulation instant, and the external-frames directory format.
//!
//! The paper allows any 2D simulator, so frames can come from outside:
//!
//! ```text
//! DIR/frames.toml     length_x = 4.0   # m, domain length along x
//!                     dt = 0.01        # s between frames
//!                     rest_level = 0.5 # m, still-water height
//! DIR/00000.csv       x,y,kind,vx,vy   # kind: surface | splash; vx,vy may be empty for surface
//! DIR/00001.csv       ...
//! ```
//!
//! Frame files are numbered from 00000 without gaps; any other `.csv` name is an error, as
//! are bad headers, unparsable or non-finite numbers, particles outside `0 <= x <= length_x`
//! and particles farther than `length_x` from the rest level (`|y − rest_level| <= length_x`:
//! no water in a tank rises or sinks by more than the tank's length; such a value is a unit or
//! export mistake, and one of them would set the blob's height quantum and flatten every
//! other height). Every error names the file and line.
//!
//! `frames.toml` and every frame file must be regular files once links are followed (a link
//! to `/dev/zero`, a FIFO or a directory named `00000.csv` is refused by name before it is
//! read), `frames.toml` at most [`MAX_SCALES_FILE_BYTES`], a frame file at most
//! [`MAX_FRAME_FILE_BYTES`] with lines of at most [`MAX_FRAME_LINE_BYTES`]; files are read
//! through a cap at those limits, so a file that grows while it is read is refused too.

pub mod synthetic;

pub use waveslice_range::{Given, RangeError};

use std::fmt;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use waveslice_files::{Limit, open_regular, read_regular_text, write_atomically};

/// The largest `frames.toml`, bytes (1 MiB; the file holds three numbers).
pub const MAX_SCALES_FILE_BYTES: u64 = 1 << 20;
/// The largest frame file, bytes (64 MiB: about two million particles at 32 bytes a row).
pub const MAX_FRAME_FILE_BYTES: u64 = 64 << 20;
/// The longest line of a frame file, bytes, its newline excluded (a row of five numbers in
/// full precision is about 100).
pub const MAX_FRAME_LINE_BYTES: usize = 1024;

const SCALES_FILE: Limit = Limit { bytes: MAX_SCALES_FILE_BYTES, what: "frames.toml" };
const FRAME_FILE: Limit = Limit { bytes: MAX_FRAME_FILE_BYTES, what: "frame file" };

/// One stored simulation instant (SPEC §3): surface particles `(x, y)` and splash particles
/// `(x, y, vx, vy)`, in metres and metres per second, in the 2D simulation plane
/// (x along the wave, y up).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SurfaceFrame {
    /// Surface particles `[x, y]` in m.
    pub surface: Vec<[f64; 2]>,
    /// Splash particles `[x, y, vx, vy]` in m and m/s.
    pub splash: Vec<[f64; 4]>,
}

/// `frames.toml`: the physical scales of a frame sequence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameScales {
    /// Domain length along x, m (> 0).
    pub length_x: f64,
    /// Time between consecutive frames, s (> 0).
    pub dt: f64,
    /// Still-water height y, m (finite).
    pub rest_level: f64,
}

/// A frame sequence with its scales.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameSequence {
    /// Scales from `frames.toml`.
    pub scales: FrameScales,
    /// Frames in time order.
    pub frames: Vec<SurfaceFrame>,
}

/// What was wrong with a frames directory.
#[derive(Debug)]
pub enum FramesError {
    /// A file or directory could not be read.
    Read {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
    /// A file or directory could not be created or written.
    Write {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
    /// `frames.toml` is not valid (unknown key, missing value, bad TOML).
    Scales {
        /// The file.
        path: PathBuf,
        /// The parser's message (it names the key and the line).
        message: String,
    },
    /// A value of `frames.toml` is out of range.
    ScaleOutOfRange(RangeError),
    /// A `.csv` file that does not continue the sequence 00000.csv, 00001.csv, …
    Misnumbered {
        /// The unexpected file.
        path: PathBuf,
        /// The name expected at this position.
        expected: String,
    },
    /// No frame files at all.
    NoFrames {
        /// The directory.
        dir: PathBuf,
    },
    /// A line of a frame file is wrong.
    Line {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// What was wrong.
        message: String,
    },
}

impl fmt::Display for FramesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // The OS error is the `source`: error reporters print it after this.
            FramesError::Read { path, .. } => write!(f, "cannot read {}", path.display()),
            FramesError::Write { path, .. } => write!(f, "cannot write {}", path.display()),
            FramesError::Scales { path, message } => write!(f, "{}: {message}", path.display()),
            FramesError::ScaleOutOfRange(e) => write!(f, "frames.toml: {e}"),
            FramesError::Misnumbered { path, expected } => write!(
                f,
                "{}: frame files must be numbered 00000.csv, 00001.csv, … without gaps; expected {expected} here",
                path.display()
            ),
            FramesError::NoFrames { dir } => write!(f, "{}: no frame files (00000.csv, …)", dir.display()),
            FramesError::Line { path, line, message } => write!(f, "{}:{line}: {message}", path.display()),
        }
    }
}

impl From<RangeError> for FramesError {
    fn from(e: RangeError) -> Self {
        FramesError::ScaleOutOfRange(e)
    }
}

impl std::error::Error for FramesError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            FramesError::Read { source, .. } | FramesError::Write { source, .. } => Some(source),
            _ => None,
        }
    }
}

fn read_error(path: &Path) -> impl FnOnce(io::Error) -> FramesError + '_ {
    move |source| FramesError::Read { path: path.to_path_buf(), source }
}

fn write_error(path: &Path) -> impl FnOnce(io::Error) -> FramesError + '_ {
    move |source| FramesError::Write { path: path.to_path_buf(), source }
}

/// The CSV header every frame file starts with.
pub const CSV_HEADER: &str = "x,y,kind,vx,vy";

/// The name of frame `index`: `00000.csv`, `00001.csv`, …
pub fn frame_file_name(index: usize) -> String {
    format!("{index:05}.csv")
}

impl FrameScales {
    /// Checks the ranges of every field.
    pub fn validate(&self) -> Result<(), FramesError> {
        let positive = |key, value: f64| RangeError::check(key, value, value > 0.0, "finite and > 0");
        positive("length_x", self.length_x)?;
        positive("dt", self.dt)?;
        RangeError::check("rest_level", self.rest_level, true, "finite")?;
        Ok(())
    }
}

/// Reads a frames directory (see the module docs).
pub fn read_frames_dir(dir: &Path) -> Result<FrameSequence, FramesError> {
    let toml_path = dir.join("frames.toml");
    let text = read_regular_text(&toml_path, &SCALES_FILE).map_err(read_error(&toml_path))?;
    let scales: FrameScales = toml::from_str(&text)
        .map_err(|e| FramesError::Scales { path: toml_path.clone(), message: e.to_string() })?;
    scales.validate()?;

    let mut names: Vec<PathBuf> = fs::read_dir(dir)
        .map_err(read_error(dir))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        // `.CSV` counts as a frame file too (and then must be named like one), rather than
        // being skipped without a word.
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")))
        .collect();
    names.sort();
    if names.is_empty() {
        return Err(FramesError::NoFrames { dir: dir.to_path_buf() });
    }
    let mut frames = Vec::with_capacity(names.len());
    for (index, path) in names.iter().enumerate() {
        let expected = frame_file_name(index);
        if path.file_name().and_then(|n| n.to_str()) != Some(expected.as_str()) {
            return Err(FramesError::Misnumbered { path: path.clone(), expected });
        }
        frames.push(read_frame_csv(path, &scales)?);
    }
    Ok(FrameSequence { scales, frames })
}

/// Reads one frame file; `scales` bound the particles' x (`[0, length_x]`) and y (within
/// `length_x` of the rest level).
pub fn read_frame_csv(path: &Path, scales: &FrameScales) -> Result<SurfaceFrame, FramesError> {
    let file = open_regular(path, &FRAME_FILE).map_err(read_error(path))?;
    parse_frame_csv(std::io::BufReader::new(file), path, scales)
}

/// A reader that fails on a line longer than [`MAX_FRAME_LINE_BYTES`], so that the CSV
/// parser never buffers more than one such line; it records the line's number.
struct LineLimited<R> {
    inner: R,
    /// Bytes since the last newline.
    run: usize,
    /// Newlines read.
    newlines: u64,
    /// The 1-based number of the line that was too long.
    overlong: Option<u64>,
}

impl<R: io::Read> io::Read for LineLimited<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in buf.get(..n).unwrap_or(&[]) {
            if b == b'\n' {
                self.run = 0;
                self.newlines += 1;
            } else {
                self.run += 1;
                if self.run > MAX_FRAME_LINE_BYTES {
                    self.overlong = Some(self.newlines + 1);
                    return Err(io::Error::new(io::ErrorKind::InvalidData, "line too long"));
                }
            }
        }
        Ok(n)
    }
}

/// A CSV reader's error as a frames error: a line over [`MAX_FRAME_LINE_BYTES`] by its
/// number, a read that failed (or passed the file's size limit) as the I/O error, the rest
/// with the parser's message.
fn csv_error<R: io::Read>(
    error: csv::Error,
    reader: &csv::Reader<LineLimited<R>>,
    path: &Path,
) -> FramesError {
    if let Some(line) = reader.get_ref().overlong {
        return FramesError::Line {
            path: path.to_path_buf(),
            line,
            message: format!(
                "line longer than {MAX_FRAME_LINE_BYTES} bytes (allowed: at most {MAX_FRAME_LINE_BYTES})"
            ),
        };
    }
    let line = error.position().map_or(0, |p| p.line());
    if !error.is_io_error() {
        return FramesError::Line { path: path.to_path_buf(), line, message: error.to_string() };
    }
    match error.into_kind() {
        csv::ErrorKind::Io(source) => FramesError::Read { path: path.to_path_buf(), source },
        _ => FramesError::Line { path: path.to_path_buf(), line, message: "read failed".to_string() },
    }
}

/// Parses one frame file's text from `input`; `path` names it in errors. What
/// [`read_frame_csv`] checks, for any reader (the fuzz target feeds it bytes).
pub fn parse_frame_csv(
    input: impl std::io::Read,
    path: &Path,
    scales: &FrameScales,
) -> Result<SurfaceFrame, FramesError> {
    let FrameScales { length_x, rest_level, .. } = *scales;
    let bad = |line: u64, message: String| FramesError::Line { path: path.to_path_buf(), line, message };
    let input = LineLimited { inner: input, run: 0, newlines: 0, overlong: None };
    let mut reader = csv::ReaderBuilder::new().has_headers(true).trim(csv::Trim::All).from_reader(input);
    let header = match reader.headers() {
        Ok(header) => header.clone(),
        Err(e) => return Err(csv_error(e, &reader, path)),
    };
    let header: Vec<&str> = header.iter().collect();
    if header != CSV_HEADER.split(',').collect::<Vec<_>>() {
        return Err(bad(1, format!("header must be `{CSV_HEADER}`, found `{}`", header.join(","))));
    }
    let mut frame = SurfaceFrame::default();
    let mut record = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(e, &reader, path)),
        }
        let line = record.position().map_or(0, |p| p.line());
        let number = |i: usize, name: &str| -> Result<Option<f64>, FramesError> {
            let field = record.get(i).unwrap_or("");
            if field.is_empty() {
                return Ok(None);
            }
            let v: f64 =
                field.parse().map_err(|_| bad(line, format!("{name} = `{field}` is not a number")))?;
            if !v.is_finite() {
                return Err(bad(line, format!("{name} = {field} is not finite")));
            }
            Ok(Some(v))
        };
        let required = |i: usize, name: &str| -> Result<f64, FramesError> {
            number(i, name)?.ok_or_else(|| bad(line, format!("{name} is missing")))
        };
        let x = required(0, "x")?;
        let y = required(1, "y")?;
        // The values as the file gives them (1e300, not 301 digits).
        let given = |i: usize| record.get(i).unwrap_or("");
        if !(0.0..=length_x).contains(&x) {
            return Err(bad(line, format!("x = {} m lies outside the domain [0, {length_x}] m", given(0))));
        }
        if (y - rest_level).abs() > length_x {
            let (low, high) = (rest_level - length_x, rest_level + length_x);
            return Err(bad(
                line,
                format!(
                    "y = {} m lies more than length_x = {length_x} m from the rest level {rest_level} m \
                     (allowed: [{low}, {high}] m)",
                    given(1)
                ),
            ));
        }
        match record.get(2).unwrap_or("") {
            "surface" => frame.surface.push([x, y]),
            "splash" => {
                let vx = required(3, "vx (required for splash particles)")?;
                let vy = required(4, "vy (required for splash particles)")?;
                frame.splash.push([x, y, vx, vy]);
            }
            other => return Err(bad(line, format!("kind = `{other}` must be `surface` or `splash`"))),
        }
    }
    Ok(frame)
}

/// The 1-based line of the `index`-th splash row (counting from 0) of frame file `path`, to
/// name a splash particle that a later stage refuses; `None` if the file cannot be read again
/// or has fewer splash rows.
pub fn splash_line(path: &Path, index: usize) -> Option<u64> {
    let file = open_regular(path, &FRAME_FILE).ok()?;
    let input = LineLimited { inner: std::io::BufReader::new(file), run: 0, newlines: 0, overlong: None };
    let mut reader = csv::ReaderBuilder::new().has_headers(true).trim(csv::Trim::All).from_reader(input);
    let mut record = csv::StringRecord::new();
    let mut seen = 0;
    while reader.read_record(&mut record).ok()? {
        if record.get(2) == Some("splash") {
            if seen == index {
                return record.position().map(|p| p.line());
            }
            seen += 1;
        }
    }
    None
}

/// Writes a frame sequence as a frames directory (creating `dir`).
pub fn write_frames_dir(dir: &Path, sequence: &FrameSequence) -> Result<(), FramesError> {
    fs::create_dir_all(dir).map_err(write_error(dir))?;
    let toml_path = dir.join("frames.toml");
    let text = toml::to_string(&sequence.scales)
        .map_err(|e| FramesError::Scales { path: toml_path.clone(), message: e.to_string() })?;
    write_atomically(&toml_path, text.as_bytes()).map_err(write_error(&toml_path))?;
    for (index, frame) in sequence.frames.iter().enumerate() {
        let path = dir.join(frame_file_name(index));
        let mut out = String::with_capacity(32 * (frame.surface.len() + frame.splash.len()) + 16);
        out.push_str(CSV_HEADER);
        out.push('\n');
        for [x, y] in &frame.surface {
            out.push_str(&format!("{x:?},{y:?},surface,,\n"));
        }
        for [x, y, vx, vy] in &frame.splash {
            out.push_str(&format!("{x:?},{y:?},splash,{vx:?},{vy:?}\n"));
        }
        write_atomically(&path, out.as_bytes()).map_err(write_error(&path))?;
    }
    Ok(())
}
