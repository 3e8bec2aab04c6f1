//! # waveslice-capi
//!
//! The core ([`waveslice_core`]) behind a C API, for firmware and engines written in C or
//! C++: a static library (`libwaveslice_capi.a`, also a shared one on hosts) and its header,
//! `include/waveslice.h`, generated from this crate by cbindgen and committed (the test
//! `header::`, feature `header-check`, run by `ci-step.sh`, fails when it is stale).
//!
//! ## Handles over caller-owned storage
//!
//! Nothing allocates. The caller declares a handle's storage, a struct of fixed size
//! (`WavesliceSurge`, `WavesliceRipple`, `WavesliceWhirlpool`, `WavesliceSplashes`), and opens
//! it on a blob in its own buffer (flash or RAM, any alignment); the sizes a library supports
//! are fixed when it is built ([`sizes`], which says how to pick others). Then, per frame: set
//! the clock, ask for rows, the whole field, heights at points, normals, splashes.
//!
//! ## Errors, never a crash
//!
//! Every function returns a [`WavesliceStatus`] (0 is success). NULL pointers, misaligned
//! ones, short buffers, overlapping buffers, storage of the wrong size, storage never opened,
//! a blob of another scene or other sizes than the handle's: each is a code, and the handle
//! records the failure whole, so that `waveslice_*_last_error_message` writes the core's own
//! message with the values it found; [`waveslice_error_message`] gives a fixed text per code.
//!
//! Nothing unwinds across the boundary: the core never panics (its lints deny every panicking
//! construct outside tests), nor does this crate (the same lints, below). Were one to happen
//! anyway, the firmware build aborts (`panic = "abort"`, and the `#[panic_handler]` below
//! parks the core in a `udf` trap), and on hosts Rust aborts the process rather than unwind out of
//! an `extern "C"` function.
//!
//! ## Layers
//!
//! | module | what |
//! |---|---|
//! | [`sizes`] | the sizes the library is built for, the storage formulas |
//! | `status` | status codes, the failure a handle records, message texts |
//! | `handle` | the storage structs, the slot an open call writes, every pointer check: all the unsafe code |
//! | `scene` | the settings and info structs, each scene operation once, generic over the core's `HeightField` |
//! | `surge`, `ripple`, `whirlpool`, `splashes` | the exported functions of each handle |
//! | `disturbance` | the disturbance layer's handle, and the disturbed surge's rows, heights, velocities and footprints |
//!
//! `no_std` on every target; on hosted targets the crate links `std` only for its panic
//! runtime, so that a host static or shared library links without a panic handler of its own.
#![no_std]
#![deny(clippy::undocumented_unsafe_blocks, clippy::multiple_unsafe_ops_per_block)]
// The panic-free claim above, enforced: tests may unwrap and index.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::indexing_slicing)
)]

#[cfg(not(target_os = "none"))]
extern crate std;

// In the order of the header, which cbindgen writes in the order of these declarations.
pub mod sizes;
mod status;

mod handle;
mod scene;

mod surge;

mod ripple;

mod whirlpool;

mod splashes;

mod disturbance;

pub use disturbance::*;
pub use handle::{
    WavesliceDisturbance, WavesliceRipple, WavesliceSplashes, WavesliceSurge, WavesliceWhirlpool,
};
pub use ripple::*;
pub use scene::{WAVESLICE_POLICY_CLAMP, WAVESLICE_POLICY_WRAP, WavesliceInfo, WavesliceSettings};
pub use sizes::*;
pub use splashes::*;
pub use status::{WavesliceStatus, waveslice_error_message};
pub use surge::*;
pub use whirlpool::*;

/// Bare-metal targets: a panic (which the lints above rule out) stops at a permanent
/// undefined-instruction trap rather than returning into C.
#[cfg(all(target_os = "none", not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        #[cfg(target_arch = "arm")]
        // SAFETY: `udf` raises a fault and touches no memory.
        unsafe {
            core::arch::asm!("udf #0", options(nomem, nostack))
        };
    }
}
