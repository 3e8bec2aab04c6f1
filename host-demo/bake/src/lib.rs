//! From frames to a blob, and back to heights on the host (std, float64).
//!
//! - [`animation`]: the animation settings file (mesh, slices, noise, sampling, filter).
//! - [`fbm`]: the float64 fBm noise table of SPEC §4 (Fourier filtering, pinned white noise).
//! - [`baker`]: frames + settings + noise into a blob through the core's emit.
//! - [`presets`]: the paper's surging settings at any size, and the synthetic scene.
//! - [`mod@reference`]: an independent float64 literal implementation of eq. (5)–(7), for tests
//!   and the speed/accuracy chart, and of the ripple and the whirlpool (SPEC §7) on top of it.
//! - [`blob_info`]: a blob's header in words, its memory budget and its float64 view.
//! - [`whirlpool_map`]: the whirlpool's per-cell parameter-plane map, in float64.
//! - [`looping`]: seamless loops (`[loop]`): the loop point, the cross-fade, the seam.
pub mod animation;
pub mod baker;
pub mod blob_info;
pub mod fbm;
pub mod looping;
pub mod presets;
pub mod reference;
pub mod whirlpool_map;

// Every settings table's range error: one type, so callers need not depend on its crate.
pub use waveslice_range::{Given, RangeError};
