//! The determinism goldens: one copy, compiled in by every check that compares against them.
//!
//! The host tests (`tests/tests/it/determinism.rs`, through `waveslice_tests`), the viewer's unit
//! tests (`host-demo/viewer/src/exports.rs`) and the Cortex-M4 firmware (`tests/firmware`) all
//! take these constants from this crate, and the shell scripts read them from its `goldens`
//! binary (`cargo run -p waveslice-goldens`), so no copy can drift and nothing parses Rust.
//!
//! A digest is [`fnv1a64`] from [`FNV_OFFSET`] over i16 little-endian heights (row-major) at
//! every [`DIGEST_CLOCKS`] clock; what each one hashes is documented beside it. To re-derive
//! one after an intended change of the core, run the host test that pins it (its failure
//! prints the new value) and the firmware (`tests/firmware/run.sh`), which must agree.
//!
//! [`support`] holds what those tests share besides: a small surge blob's header of any size
//! and the README's digit grouping of measured figures.
#![no_std]

mod disturb;

pub use disturb::*;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{FoamSettings, SplashSettings};

pub mod support;

/// Size in bytes of `tests/fixtures/tiny.wsb`.
pub const GOLDEN_BLOB_LEN: usize = 3560;
/// SHA-256 of `tests/fixtures/tiny.wsb`, lower-case hex.
pub const GOLDEN_BLOB_SHA256: &str = "e36b7d8ef43d33d1810bc3662cb2508d3dd9d7fff2f6cc79519418fe04cc339f";
/// The tiny fixture's heights (`Surge<16, 16, 32>`, `fill`) at every `DIGEST_CLOCKS` clock.
pub const GOLDEN_HEIGHTS: u64 = 0xe452_1d62_0873_a05c;
/// The tiny fixture's point queries: `height_at` on the `QUERY_GRID` grid at every clock.
pub const GOLDEN_HEIGHT_AT: u64 = 0xe911_b959_5c13_ff98;
/// The tiny fixture's artificial splashes (`DIGEST_SPLASHES`): live and dropped counts and
/// every particle's slice and position at every clock.
pub const GOLDEN_SPLASHES: u64 = 0x3a7d_c2e5_f767_02bb;
/// The tiny ripple fixture's rows (`Ripple<16, 16, 32, 2, TINY_RIPPLE_RING>`).
pub const GOLDEN_RIPPLE: u64 = 0x5979_a875_20f5_6a06;
/// The tiny whirlpool fixture's rows (`Whirlpool<16, 16, 32>`).
pub const GOLDEN_WHIRLPOOL: u64 = 0xb07c_d26e_4ccd_7e5e;
/// The paper-sized surge's rows (`Surge<128, 128, 256>`).
pub const GOLDEN_PAPER_SURGE: u64 = 0xecc0_ac1f_9385_7a04;
/// The paper-sized ripple's rows (D = 2 at ±15°, `Ripple<128, 128, 256, 2, PAPER_RIPPLE_RING>`).
pub const GOLDEN_PAPER_RIPPLE: u64 = 0xd66d_45b0_7bb0_c890;
/// The paper-sized whirlpool's rows (K = 128, `Whirlpool<128, 128, 128>`).
pub const GOLDEN_PAPER_WHIRLPOOL: u64 = 0xb054_489f_7baa_2ba9;

/// The paper-sized surge at [`PAPER_SURGE_FAST_SPEED_Q16`] frames per noise row, wrapping
/// (`Surge<128, 128, 256>`): neighbouring lines rarely share a frame, so most rows hold more
/// merged lines than one pass (the budget's worst case; this pins that path's bits too).
pub const GOLDEN_PAPER_SURGE_FAST: u64 = 0x56f6_dcc4_cc73_bea3;
/// The tiny fixture's normals: `normals_row` of every row at every clock (`Surge<16, 16, 32>`,
/// the surge's own `slope_scale`), each normal's x, y, z as i16 LE.
pub const GOLDEN_NORMALS: u64 = 0xc854_9cb0_9e2f_26f0;
/// The paper-sized surge's point queries: `height_at` on the `PAPER_QUERY_GRID` grid at every
/// clock.
pub const GOLDEN_PAPER_HEIGHT_AT: u64 = 0x5959_9de3_39fe_3c2b;

/// The scripted disturbance sequence on the tiny fixture ([`disturbance_digest`]: the
/// disturbed rows every tick, motion queries every 8 ticks, every input's report).
pub const GOLDEN_DISTURBANCE: u64 = 0x783f_ce48_e9a5_210f;

/// Speed (Q16.16 frames per noise row) of [`GOLDEN_PAPER_SURGE_FAST`]: 256, with the wrap
/// policy.
pub const PAPER_SURGE_FAST_SPEED_Q16: u32 = 256 << 16;
/// Points per axis of the paper-sized `height_at` digest's query grid on the 128 × 128 surge.
pub const PAPER_QUERY_GRID: usize = 12;
/// Its spacing, Q16.16 cells: from the corner to within 0.1 cell of the far edge, rarely at a
/// cell centre.
pub const PAPER_QUERY_GRID_STEP_Q16: i32 = 756_000;

/// Clocks (Q16.16 noise rows) at which every digest samples its fixture.
pub const DIGEST_CLOCKS: [u32; 6] = [0, 40_000, 131_072, 500_000, 777_777, 1_048_575];

/// Ring rows of the tiny ripple (its ±15° band is 6 local rows).
pub const TINY_RIPPLE_RING: usize = 8;
/// Ring rows of the paper-sized ripple: the ±15° band of a 128 × 128 ripple whose ring slots
/// hold two column blocks (`Ripple::block_band_rows`; whole rows need 29, `Ripple::band_rows`),
/// so that the animator fits 16 KiB.
pub const PAPER_RIPPLE_RING: usize = 19;

/// Points per axis of the `height_at` digest's query grid on the 16 × 16 fixture.
pub const QUERY_GRID: usize = 12;
/// The grid's spacing, Q16.16 cells: points `(i · step, j · step)` for `i, j < QUERY_GRID`,
/// from the mesh's corner to within 1/65 536 cell of the far edge, rarely at a cell centre.
pub const QUERY_GRID_STEP_Q16: i32 = 95_325;

/// Settings of the artificial splashes the splash digest replays on the tiny fixture (integers
/// in its height quanta): two per real particle per tick, lifetimes of 1/8 to 1/4 s.
pub const DIGEST_SPLASHES: SplashSettings = SplashSettings {
    per_spawn: 2,
    radius: 200,
    velocity_jitter: 5_000,
    lifetime: U16F16::from_bits(1 << 14),
    gravity: 98_100,
    seed: 7,
};
/// Seconds (Q16.16) the splash digest advances between its `DIGEST_CLOCKS` ticks: 1/8 s, so
/// some particles expire at every tick and the rest fly on.
pub const DIGEST_SPLASH_STEP_Q16: u32 = 1 << 13;
/// Capacity of the splash digest's store: smaller than three ticks of spawns (2 × 64 each),
/// so the digest also pins what a full store drops.
pub const DIGEST_SPLASH_CAPACITY: usize = 256;

/// The tiny fixture's foam (`DIGEST_FOAM` on a `Foam<8, 8>`): at every `DIGEST_CLOCKS` clock
/// one `step` of the surge's rows and its splashes, then `foam_row` of every mesh row (u8).
pub const GOLDEN_FOAM: u64 = 0xa648_8ec2_6454_1191;

/// Settings of the foam the foam digest steps on the tiny fixture: thresholds low enough for
/// its gentle waves to foam (slopes 0.02 to 0.08, any bend, any height), a slow decay (200/256
/// per step) and splashes that foam the 3 × 3 coarse cells around them.
pub const DIGEST_FOAM: FoamSettings = FoamSettings {
    steep_from_q16: 1_311,
    steep_full_q16: 5_243,
    crest_bend_q16: 0,
    crest_above: i16::MIN,
    decay: 200,
    splash: 180,
    splash_radius: 1,
};

/// The FNV-1a 64 offset basis: the state every digest starts from.
pub const FNV_OFFSET: u64 = 0xCBF2_9CE4_8422_2325;

/// FNV-1a 64 over bytes, continuing from `state`: a tiny digest both the host and the
/// firmware can compute.
#[must_use]
pub fn fnv1a64(state: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(state, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3))
}
