//! # waveslice-viewer
//!
//! The `no_std` core, unchanged, built for `wasm32-unknown-unknown` and driven by a static
//! page (`page/index.html`, `page/viewer.js`): no wasm-bindgen, a few `extern "C"` functions
//! over one global [`Viewer`], numbers in and out, and byte buffers in the module's linear
//! memory that the page reads through pointers.
//!
//! ## Layers
//!
//! | module | owns |
//! |---|---|
//! | [`waveslice_player`] | the core's three animators at compiled sizes, picked at run time for a blob (the CLI plays blobs with the same crate) |
//! | [`Viewer`] (here) | the loaded blob, its settings, and the buffers a frame fills: heights, empty cells, splash points, foam |
//! | `disturb` (here) | the disturbance layer over the loaded scene on its tick clock (the page's clicks), and the replay of the scripted disturbance sequence of `waveslice_goldens` |
//! | [`exports`] | the `extern "C"` functions the page calls, each a thin wrapper over the global [`Viewer`] |
//!
//! ## The call sequence
//!
//! ```text
//! ptr = ws_blob_buffer(len)       the page copies the blob's bytes to ptr
//! ws_load()                       0, or an error code; ws_error_message / ws_error_len
//! ws_columns(), ws_rows(), …      the blob's sizes, scales and default settings
//! ws_set_settings(f, a, policy)   optional: F (Q2.14), A (Q16.16), 0 clamp / 1 wrap
//! heights = ws_frame(tau_q16)     N·M i16 row-major, height quanta from the rest level
//! ws_empty(), ws_splashes(), …    the frame's empty cells, splash points and foam (ws_foam)
//! ws_disturb_new(rate, damping)   optional: a disturbance layer over the scene (the core's
//!                                 Courant check); then ws_disturb_impulse(x, z, r, s) where
//!                                 clicked, ws_disturb_advance(tau_q16) before each ws_frame,
//!                                 whose heights then include the layer
//! ws_disturb_replay()             the scripted disturbance sequence on the tiny fixture:
//!                                 ws_disturb_digest() is its digest (GOLDEN_DISTURBANCE)
//! ```
//!
//! Every pointer stays valid until the next call that can reallocate its buffer
//! (`ws_blob_buffer`, `ws_load`, `ws_frame`); the page copies or draws from it at once.
//!
//! ## Memory
//!
//! The core's animators borrow the blob (`Blob<&'a [u8]>`), and a blob loaded by the page has
//! to outlive every call. [`Viewer::load`] therefore leaks the blob's bytes
//! ([`Box::leak`]): each load keeps its blob for the page's lifetime, and reloading the page
//! frees them all. The alternatives cost more than a few kilobytes per file a person opens:
//! freeing a self-borrowed buffer needs `unsafe`, and re-parsing the blob for every frame
//! repeats its CRC-32 and range checks over the whole blob.
//!
//! ## Determinism
//!
//! The heights are the core's, bit for bit: `test-in-browser.sh` hashes what the page reads
//! at the determinism test's clocks and compares the digests with the golden ones of
//! `waveslice_goldens` (`tests/goldens`) (and this crate's unit tests do the same on the host).

mod disturb;
pub mod exports;

pub use disturb::{DEFAULT_TICKS_PER_SECOND, MAX_CATCH_UP};

use waveslice_core::blob::HeaderFields;
use waveslice_core::fixed::types::{U2F14, U16F16};
use waveslice_core::{Blob, FramePolicy, Settings};
use waveslice_player::foam::{FoamOptions, FoamTracker};
use waveslice_player::{PlayError, Player};

/// Why a call failed, as the page sees it: a small integer (the exports' return value) and a
/// message ([`Viewer::error_message`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum Status {
    /// Done.
    Ok = 0,
    /// No blob has been loaded (or its bytes never arrived).
    NoBlob = 1,
    /// The bytes are not a blob: the core's parse error says why.
    NotABlob = 2,
    /// A valid blob whose N × M × K no compiled animator plays.
    UnsupportedSize = 3,
    /// The core refused the settings (F, A or their constraint against the noise).
    Settings = 4,
    /// The blob buffer could not be allocated.
    OutOfMemory = 5,
    /// An argument no setting takes (a policy code other than 0 or 1).
    BadArgument = 6,
    /// The core refused the disturbance layer (its Courant bound, its grid against the mesh,
    /// the scene's scales) or its replay failed.
    Disturbance = 7,
    /// No disturbance layer is built.
    NoLayer = 8,
}

/// Largest blob the page may hand over: 256 MiB, far above any blob the baker writes
/// (a paper-sized whirlpool is about 0.4 MB), well below wasm32's 4 GiB.
pub const MAX_BLOB_BYTES: u32 = 256 << 20;

/// A loaded blob: its header, its animator, the settings in force, its foam.
struct Loaded {
    fields: HeaderFields,
    field: Box<dyn Player>,
    settings: Settings,
    /// The foam grid (`None`: the mesh or the blob's clock cannot carry one).
    foam: Option<FoamTracker>,
    /// The clock of the last frame the foam was stepped at.
    foam_tau: Option<u32>,
    /// The blob's bytes (kept for the page's lifetime, see "Memory"), for the disturbance replay.
    bytes: &'static [u8],
}

/// The state behind the exports: the bytes received, the loaded blob and the last frame.
///
/// Usable on the host as a plain value (the unit tests drive one); the wasm module keeps one
/// in a global ([`exports`]).
#[derive(Default)]
pub struct Viewer {
    /// Bytes the page writes into (`ws_blob_buffer`), taken by [`Viewer::load`].
    incoming: Vec<u8>,
    loaded: Option<Loaded>,
    /// The last frame: `M · N` heights, row-major.
    heights: Vec<i16>,
    /// Where the last frame's cell had no particle in its window (shown at the rest level).
    empty: Vec<bool>,
    empty_cells: u32,
    /// The last frame's splash points, `[x, y, slice]` per point (x and y in height quanta).
    splashes: Vec<i32>,
    /// The last frame's foam cover per cell, 0..=255, like `heights`.
    foam: Vec<u8>,
    error: String,
    /// The disturbance layer over the loaded scene ([`Viewer::build_disturbance`]).
    disturbance: Option<disturb::ViewerLayer>,
}

impl core::fmt::Debug for Viewer {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Viewer")
            .field("incoming", &self.incoming.len())
            .field(
                "loaded",
                &self.loaded.as_ref().map(|l| (l.fields.columns, l.fields.rows, l.fields.slices)),
            )
            .field("error", &self.error)
            .finish_non_exhaustive()
    }
}

impl Viewer {
    /// An empty viewer (no blob).
    pub const fn new() -> Viewer {
        Viewer {
            incoming: Vec::new(),
            loaded: None,
            heights: Vec::new(),
            empty: Vec::new(),
            empty_cells: 0,
            splashes: Vec::new(),
            foam: Vec::new(),
            error: String::new(),
            disturbance: None,
        }
    }

    fn fail(&mut self, status: Status, message: String) -> Status {
        self.error = message;
        status
    }

    /// A zeroed buffer of `len` bytes for the next blob, or `None` (and
    /// [`Status::OutOfMemory`]'s message) if it cannot be had.
    pub fn blob_buffer(&mut self, len: u32) -> Option<&mut [u8]> {
        self.incoming.clear();
        if len > MAX_BLOB_BYTES {
            self.fail(
                Status::OutOfMemory,
                format!("a blob of {len} bytes is larger than the viewer takes ({MAX_BLOB_BYTES} bytes)"),
            );
            return None;
        }
        let len = len as usize;
        if self.incoming.try_reserve_exact(len).is_err() {
            self.fail(Status::OutOfMemory, format!("cannot allocate {len} bytes for the blob"));
            return None;
        }
        self.incoming.resize(len, 0);
        Some(&mut self.incoming)
    }

    /// The buffer [`Self::blob_buffer`] handed out, as it is now (the tests write through it).
    #[cfg(test)]
    pub(crate) fn blob_buffer_for_tests(&mut self) -> &mut [u8] {
        &mut self.incoming
    }

    /// Parses the received bytes and builds the animator for the blob's scene and size with
    /// the blob's default settings. On an error the previous blob, if any, stays loaded.
    pub fn load(&mut self) -> Status {
        if self.incoming.is_empty() {
            return self
                .fail(Status::NoBlob, "no bytes received: call ws_blob_buffer and fill it first".into());
        }
        let (n, m, k) = match Blob::new_checked(&self.incoming[..]) {
            Ok(blob) => (blob.fields().columns, blob.fields().rows, blob.fields().slices),
            Err(e) => return self.fail(Status::NotABlob, e.to_string()),
        };
        // Refused before the bytes are kept: only a blob that can play is leaked.
        if !waveslice_player::SUPPORTED.contains(&(n, m, k)) {
            let unsupported = PlayError::UnsupportedSize { size: (n, m, k) };
            return self.fail(Status::UnsupportedSize, unsupported.to_string());
        }
        // Kept for the page's lifetime (see the crate docs, "Memory").
        let bytes: &'static [u8] = Box::leak(core::mem::take(&mut self.incoming).into_boxed_slice());
        let blob = match Blob::new_checked(bytes) {
            Ok(blob) => blob,
            Err(e) => return self.fail(Status::NotABlob, e.to_string()),
        };
        let settings = Settings::from_blob(&blob);
        match waveslice_player::player(blob, settings) {
            Ok(field) => {
                let fields = *blob.fields();
                let foam = FoamTracker::new(&fields, field.columns(), field.rows(), &FoamOptions::default());
                self.loaded = Some(Loaded { fields, field, settings, foam, foam_tau: None, bytes });
                self.disturbance = None;
                self.foam.clear();
                self.heights.clear();
                self.empty.clear();
                self.splashes.clear();
                self.empty_cells = 0;
                self.error.clear();
                Status::Ok
            }
            Err(e @ PlayError::UnsupportedSize { .. }) => self.fail(Status::UnsupportedSize, e.to_string()),
            Err(PlayError::Settings(e)) => self.fail(Status::Settings, e.to_string()),
        }
    }

    /// The loaded blob's header.
    pub fn fields(&self) -> Option<&HeaderFields> {
        self.loaded.as_ref().map(|l| &l.fields)
    }

    /// The settings in force.
    pub fn settings(&self) -> Option<Settings> {
        self.loaded.as_ref().map(|l| l.settings)
    }

    /// Replaces F (Q2.14 bits), A (Q16.16 bits) and the policy (0 clamp, 1 wrap), as the core
    /// checks them; on an error the previous settings stay.
    pub fn set_settings(&mut self, fluctuation_q14: u32, speed_q16: u32, policy: u32) -> Status {
        let Some(policy) = u16::try_from(policy).ok().and_then(FramePolicy::from_code) else {
            return self.fail(
                Status::BadArgument,
                format!("frame policy code {policy} is not 0 (clamp) or 1 (wrap)"),
            );
        };
        let Ok(fluctuation) = u16::try_from(fluctuation_q14) else {
            return self.fail(
                Status::BadArgument,
                format!(
                    "fluctuation F = {fluctuation_q14} (Q2.14 bits) does not fit 16 bits (allowed: 0..=16384)"
                ),
            );
        };
        let settings = Settings {
            fluctuation: U2F14::from_bits(fluctuation),
            speed: U16F16::from_bits(speed_q16),
            policy,
        };
        let Some(loaded) = self.loaded.as_mut() else {
            return self.fail(Status::NoBlob, "no blob loaded".into());
        };
        match loaded.field.set_settings(settings) {
            Ok(()) => {
                loaded.settings = settings;
                Status::Ok
            }
            Err(e) => self.fail(Status::Settings, e.to_string()),
        }
    }

    /// Plays the loaded blob at clock `tau_q16` (noise rows, Q16.16): fills the heights, the
    /// empty cells, the splash points and the foam.
    ///
    /// The foam steps once per frame drawn (decay, then this frame's crests and splashes), so
    /// that playing costs no extra field: it starts afresh when the clock goes back or jumps
    /// by more than its memory (the CLI's renderer replays a fixed tick grid instead, which
    /// costs up to a window of fields per frame).
    pub fn frame(&mut self, tau_q16: u32) -> Status {
        let Some(loaded) = self.loaded.as_mut() else {
            self.error = "no blob loaded".into();
            return Status::NoBlob;
        };
        let cells = usize::from(loaded.fields.columns) * loaded.field.rows();
        self.heights.resize(cells, 0);
        self.empty.resize(cells, false);
        loaded.field.set_clock(U16F16::from_bits(tau_q16));
        self.empty_cells = loaded.field.fill(&mut self.heights, &mut self.empty);
        disturb::add_layer(self.disturbance.as_ref(), &mut self.heights);
        self.splashes.clear();
        let splashes = loaded.field.splashes();
        self.splashes.extend(splashes.iter().flat_map(|s| [s.particle.x, s.particle.y, i32::from(s.slice)]));
        if let Some(foam) = loaded.foam.as_mut() {
            // Memory: the window's ticks of the CLI's grid, in Q16.16 noise rows.
            let seconds_per_row = f64::from(loaded.settings.speed) * loaded.fields.frame_dt;
            let memory = f64::from(foam.window()) * FoamOptions::default().tick / seconds_per_row;
            let fresh = loaded
                .foam_tau
                .is_none_or(|last| tau_q16 < last || f64::from(tau_q16 - last) / 65_536.0 > memory);
            if fresh {
                foam.clear();
            }
            foam.step_field(&self.heights, &self.empty, &splashes);
            foam.cover_bytes(&mut self.foam);
            loaded.foam_tau = Some(tau_q16);
        } else {
            self.foam.clear();
            self.foam.resize(cells, 0);
        }
        Status::Ok
    }

    /// The last frame's heights (height quanta from the rest level), `M · N`, row-major.
    pub fn heights(&self) -> &[i16] {
        &self.heights
    }

    /// The last frame's empty cells (true where the window held no particle), like [`Self::heights`].
    pub fn empty(&self) -> &[bool] {
        &self.empty
    }

    /// How many cells of the last frame were empty.
    pub fn empty_cells(&self) -> u32 {
        self.empty_cells
    }

    /// The last frame's splash points, `[x, y, slice]` each (x, y in height quanta; the slice's
    /// z is `(slice + ½) · Lz / K`). Only surging blobs place splashes.
    pub fn splashes(&self) -> &[i32] {
        &self.splashes
    }

    /// The last frame's foam cover per cell (0 none, 255 white water), like [`Self::heights`].
    pub fn foam(&self) -> &[u8] {
        &self.foam
    }

    /// The message of the last failed call (empty after a successful load).
    pub fn error_message(&self) -> &str {
        &self.error
    }

    /// Mesh rows the animator fills (M).
    pub fn rows(&self) -> u32 {
        self.loaded.as_ref().map_or(0, |l| l.field.rows() as u32)
    }

    /// The loaded blob's scene code, as its header stores it ([`waveslice_core::blob::Scene::code`]).
    pub fn scene(&self) -> Option<u16> {
        self.fields().map(|f| f.scene.code())
    }
}
