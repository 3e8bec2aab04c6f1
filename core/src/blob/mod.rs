//! The blob: the baked frames, noise table and animation defaults, as bytes.
//!
//! The core owns this format in both directions (like a wire format): the host baker calls
//! [`BlobWriter`], the device calls [`Blob::new_checked`]. Both go through the same
//! [`Header`] struct and the same [`Layout`], so they cannot drift.
//!
//! # Contract
//!
//! [`Blob::new_checked`] validates every length, count, range, index and the CRC-32 once.
//! After it succeeds, no accessor can panic and every index an accessor accepts is checked
//! against the header's counts (out-of-range arguments return `None`). Parsing is zero-copy
//! and works on any alignment (fields are read as little-endian byte arrays), so
//! `include_bytes!` data can be used directly.
//!
//! # Format, version 3
//!
//! All fields little-endian, fixed width; no `usize` anywhere. Offsets in bytes.
//!
//! | offset | type | field | unit / meaning |
//! |---|---|---|---|
//! | 0 | `[u8; 4]` | `magic` | `"WSLB"` |
//! | 4 | `u16` | `version` | 3 (every scene; 1 and 2, with three profile planes, are refused: re-bake) |
//! | 6 | `u16` | `header_len` | 128 |
//! | 8 | `u32` | `total_len` | bytes of the whole blob, CRC included |
//! | 12 | `u16` | `columns` | mesh columns N (along x), 1..=4096 |
//! | 14 | `u16` | `rows` | default mesh rows M (along z), 1..=4096 |
//! | 16 | `u16` | `slices` | real slices K, 1..=8192 |
//! | 18 | `u16` | `noise_rows` | noise table rows T (time), 1..=4096 |
//! | 20 | `u32` | `frames` | stored frames S, 1..=65535 |
//! | 24 | `u32` | `splash_total` | splash particles over all frames |
//! | 28 | `u16` | `flags` | bit 0: inserted slices; other bits 0 |
//! | 30 | `u16` | `weight_bits_x` | fractional bits q_x of the x weights, 1..=14 |
//! | 32 | `f64` | `length_x` | domain length along x, m, > 0 |
//! | 40 | `f64` | `length_z` | domain length along z, m, > 0 |
//! | 48 | `f64` | `rest_level` | still-water height y, m |
//! | 56 | `f64` | `height_quantum` | m per height LSB, > 0 |
//! | 64 | `f64` | `frame_dt` | s between stored frames, > 0 |
//! | 72 | `u32` | `sigma` | Gaussian σ in cells, Q16.16, > 0 |
//! | 76 | `u32` | `window_x` | full x window in cells, Q16.16, >= 1 cell |
//! | 80 | `u32` | `window_z` | full z window in cells, Q16.16, >= 1 cell |
//! | 84 | `u32` | `speed` | default A, frames per noise row, Q16.16, > 0 |
//! | 88 | `u16` | `fluctuation` | default F, Q2.14, F·max\|N\| <= 1 |
//! | 90 | `u16` | `policy` | 0 clamp, 1 wrap |
//! | 92 | `u16` | `noise_filter` | 0 none, 1 low-pass, 2 high-pass (metadata) |
//! | 94 | `u16` | `scene_kind` | 0 surge (no scene block), 1 ripple, 2 whirlpool |
//! | 96 | `u64` | `noise_seed` | white-noise seed (metadata) |
//! | 104 | `f64` | `noise_beta` | β (metadata) |
//! | 112 | `f64` | `noise_gamma` | γ (metadata) |
//! | 120 | `f64` | `noise_cutoff` | c, with fc = c / K (metadata) |
//! | 128 | scene block | | ripple and whirlpool only: [`SCENE_BLOCK_LEN`] bytes ([`Scene`]) |
//! | … | `i16[T·K]` per table | noise | N(i, k) in Q1.14, row-major, \|N\| <= 1; one table per ripple direction |
//! | … | `u32[2·N·M]` | map | whirlpool only: the per-cell map ([`Scene`]) |
//! | … | `u32[N]` per frame, S frames | profiles | per frame, one [`ColumnRecord`] per column: `h` (`i16`, low half), `Den` (`u16`, high half) |
//! | … | `u32[S + 1]` | splash index | first splash of each frame; last = `splash_total` |
//! | … | `i32[4]` per splash | splashes | x (quanta from x = 0), y (quanta from the rest level), vx, vy (quanta/s) |
//! | total − 4 | `u32` | `crc` | CRC-32/ISO-HDLC of every byte before it |
//!
//! A profile (SPEC §3) holds, per mesh column n, `Den = Σ w_x(u_l)` and
//! `Num = Σ w_x(u_l) · y_l` over the frame's surface particles with `|u_l| <= window_x / 2`,
//! `u_l = x_l/Δx − (n + ½)`, `w_x = floor(2^q_x · exp(−u²/(2σ²)) + ½)` and `y_l` in height
//! quanta from the rest level (`|y_l| <= 32767`), with `Den <= 32767`
//! ([`MAX_COLUMN_WEIGHT`](crate::limits::MAX_COLUMN_WEIGHT); the baker picks `q_x` for it).
//! A column is stored as its weight `Den` and its mean height `h = round(Num / Den)` (ties up;
//! 0 where `Den = 0`): the run time forms `Σ w_z · Den · h` from them, which is eq. (7) but for
//! the rounding of `h` (at most half a quantum), with one 32-bit load and 16-bit multiplies
//! per line and column. Versions 1 and 2 stored `Num` whole, in two 16-bit planes beside `Den`
//! (6 bytes per column instead of 4), and are refused (`docs/decisions.md`, "Column records").

mod emit;
mod header;
mod parse;
mod scene;

pub use emit::{BlobWriter, blob_len};
pub use header::{FORMAT_VERSION, FramePolicy, HEADER_LEN, Header, HeaderFields, Layout, MAGIC, NoiseFilter};
pub use parse::{Blob, ColumnRecord, FrameProfile, HEADER_READ_LEN, SplashParticle, check_header, crc32};
pub use scene::{OUTSIDE_ANNULUS, SCENE_BLOCK_LEN, Scene, ripple_scale};
