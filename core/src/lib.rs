//! # waveslice-core
//!
//! The run-time half of the *stochastic extension method* of Tsedendorj & Chiba: a 2D water
//! simulation, baked into a [`blob`] on a PC, is extended into an animated 3D height field by
//! giving each of K transverse slices its own simulation frame, shifted in time by fBm noise
//! (eq. 5, 6), and reconstructing the surface with a Gaussian filter (eq. 7).
//!
//! `#![no_std]`, no `alloc`, no `unsafe`, no panics on any input. The per-frame path uses
//! integers only, so results are bit-exact on every target (x86-64 and a Cortex-M4 model are compared in CI).
//!
//! ## Layers
//!
//! | module | owns | uses |
//! |---|---|---|
//! | [`limits`] | every size and range limit, with the range texts errors quote | — |
//! | [`fixed_point`] | the documented integer helpers and formats | — |
//! | [`rng`] | SplitMix64, the one seeded generator (SPEC §4) | — |
//! | [`error`] | one small error type per operation | `fixed_point`, `limits` |
//! | [`blob`] | the binary format: checked zero-copy parse and in-place emit | `error`, `fixed_point`, `limits` |
//! | [`kernel`] | the integer Gaussian weights | `fixed_point`, `limits` |
//! | [`profile`] | bake time: particles → integer column profiles (SPEC §3) | `blob`, `error`, `fixed_point`, `kernel`, `limits` |
//! | [`noise`] | the Q1.14 fBm table: bilinear periodic lookup, monotonicity check | `fixed_point` |
//! | [`sampler`] | eq. (5)/(6): the frame each slice shows at clock τ | `blob`, `noise` |
//! | [`query`] | points (locate, bilinear blend), slope scales and integer normals | `blob`, `fixed_point` |
//! | [`height_field`] | the one interface of the three scenes and its vocabulary ([`Settings`], [`RowReport`], [`RowOutOfRange`]) | `blob`, `error`, `query` |
//! | [`surge`] | eq. (7): per-row reconstruction in fixed point (z kernel, line window, row sums), splashes per slice, point heights | `blob`, `error`, `fixed_point`, `height_field`, `kernel`, `limits`, `noise`, `query`, `sampler` |
//! | [`ripple`] | Algorithm 2b: D rotated surging fields, streamed through a ring of rows, averaged | `surge`, `height_field`, `blob`, `error`, `fixed_point` |
//! | [`whirlpool`] | log-spiral slices: the parameter plane, sampled through the baked per-cell map | `surge`, `height_field`, `blob`, `error`, `fixed_point` |
//! | [`splashes`] | artificial splashes around the real ones: seeded spawn, ballistic flight, lifetime | `surge`, `blob`, `error`, `limits`, `rng` |
//!
//! Each module uses only those above it, so the imports form no circle. The scenes build on
//! the [`Surge`]: a ripple direction and the whirlpool's parameter plane are each one.
//!
//! ## Determinism
//!
//! The core never reads a clock or an entropy source: the caller passes the time (τ, in noise
//! rows) and the blob carries the noise. No cargo feature changes a numeric result.
//!
//! ## Features
//!
//! - `serde` (off): `Serialize`/`Deserialize` for [`FramePolicy`] and
//!   [`NoiseFilter`](blob::NoiseFilter) by their names (`"clamp"`, `"lpf"`, …), without `std`,
//!   for the host's animation files. The firmware builds without it.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// The panic-free claim above, enforced: tests may unwrap and index.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::indexing_slicing)
)]

pub mod blob;
pub mod error;
pub mod fixed_point;
pub mod height_field;
mod invariant;
pub mod kernel;
pub mod limits;
pub mod noise;
pub mod profile;
pub mod query;
pub mod ripple;
pub mod rng;
pub mod sampler;
pub mod splashes;
pub mod surge;
pub mod whirlpool;

pub use blob::{Blob, FramePolicy};
pub use error::{BlobError, EmitError, Found, ProfileError, SettingsError, SplashError, UnknownName};
pub use fixed;
pub use height_field::{HeightField, RowOutOfRange, RowReport, Settings};
pub use query::{QueryError, QueryPoint, SlopeScale};
pub use ripple::Ripple;
pub use splashes::{ArtificialSplash, ArtificialSplashes, SpawnReport, SplashSettings};
#[allow(deprecated)]
pub use surge::Animator;
pub use surge::{KERNEL_CAPACITY, PlacedSplash, Surge};
pub use whirlpool::Whirlpool;
