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
//! | module | owns |
//! |---|---|
//! | [`blob`] | the binary format: checked zero-copy parse and in-place emit |
//! | [`profile`] | bake time: particles → integer column profiles (SPEC §3) |
//! | [`noise`] | the Q1.14 fBm table: bilinear periodic lookup, monotonicity check |
//! | [`sampler`] | eq. (5)/(6): the frame each slice shows at clock τ |
//! | [`kernel`] | the integer Gaussian weights |
//! | [`limits`] | every size and range limit, with the range texts errors quote |
//! | [`animator`] | eq. (7): per-row reconstruction in fixed point, splashes per slice (the surging wave) |
//! | [`ripple`] | Algorithm 2b: D rotated surging fields, streamed through a ring of rows, averaged |
//! | [`whirlpool`] | log-spiral slices: the parameter plane, sampled through the baked per-cell map |
//! | [`height_field`] | the one interface of the three scenes' animators |
//! | [`query`] | point queries: the height at any `(x, z)`, integer normals of a row |
//! | [`splashes`] | artificial splashes around the real ones: seeded spawn, ballistic flight, lifetime |
//! | [`fixed_point`] | the documented integer helpers and formats |
//! | [`rng`] | SplitMix64, the one seeded generator (SPEC §4) |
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

pub mod animator;
pub mod blob;
pub mod error;
pub mod fixed_point;
pub mod height_field;
pub mod kernel;
pub mod limits;
pub mod noise;
pub mod profile;
pub mod query;
pub mod ripple;
pub mod rng;
pub mod sampler;
pub mod splashes;
pub mod whirlpool;

pub use animator::{Animator, KERNEL_CAPACITY, PlacedSplash, RowOutOfRange, RowReport, Settings};
pub use blob::{Blob, FramePolicy};
pub use error::{BlobError, EmitError, Found, ProfileError, SettingsError, SplashError, UnknownName};
pub use fixed;
pub use height_field::HeightField;
pub use query::{QueryError, QueryPoint, SlopeScale};
pub use ripple::Ripple;
pub use splashes::{ArtificialSplash, ArtificialSplashes, SpawnReport, SplashSettings};
pub use whirlpool::Whirlpool;
