//! The sizes this library is built for, and the storage each handle takes.
//!
//! The core's animators are sized by const generics, so a C library is built for one set of
//! sizes, as a firmware is built for one scene. **To pick other sizes, edit the literals of
//! the `WAVESLICE_*_COLUMNS` … `WAVESLICE_SPLASH_CAPACITY` constants below, then regenerate the
//! header** (`WAVESLICE_BLESS=1 cargo test -p waveslice-capi --features header-check --test it header::`; without
//! `WAVESLICE_BLESS` that test fails while the committed header is stale). A blob opens only in
//! a handle of its own sizes (otherwise `WAVESLICE_STATUS_SIZE_MISMATCH`); `waveslice inspect
//! BLOB` prints a blob's columns, rows and slices.
//!
//! The defaults fit the committed fixtures `tests/fixtures/tiny.wsb`, `tiny-ripple.wsb` and
//! `tiny-whirlpool.wsb` (16 × 16 cells, 32 slices; the ripple has 2 directions and a band of 6
//! ring rows). The paper's sizes would be 128 × 128 × 256 (surge, ripple with 2 directions and
//! 29 ring rows) and 128 × 128 × 128 (whirlpool).
//!
//! # Storage
//!
//! `WAVESLICE_*_STORAGE_SIZE` is the size in bytes of each handle's storage type, a formula in
//! the sizes that bounds the animator, its header word and its last error on 32- and 64-bit
//! targets alike (checked at compile time on each target: a formula too small does not build;
//! the test `storage_formulas_are_tight` checks on the host that they waste at
//! most a few bytes). The animators' own shares are those of the core's docs
//! (`Surge`: `4 K` of line frames and its kernel and blob view; the ripple's ring `2 D R N`; the
//! whirlpool's plane `2 N K`; 36 bytes per artificial splash).

// `(x + 7) / 8` rather than `div_ceil` below: cbindgen writes arithmetic into the header, not calls.
#![allow(clippy::manual_div_ceil)]

/// Mesh columns N of a surge handle.
pub const WAVESLICE_SURGE_COLUMNS: usize = 16;
/// Mesh rows M of a surge handle.
pub const WAVESLICE_SURGE_ROWS: usize = 16;
/// Real slices K of a surge handle.
pub const WAVESLICE_SURGE_SLICES: usize = 32;

/// Mesh columns N of a ripple handle.
pub const WAVESLICE_RIPPLE_COLUMNS: usize = 16;
/// Mesh rows M of a ripple handle.
pub const WAVESLICE_RIPPLE_ROWS: usize = 16;
/// Real slices K of a ripple handle.
pub const WAVESLICE_RIPPLE_SLICES: usize = 32;
/// Ripple directions D a ripple handle holds at most.
pub const WAVESLICE_RIPPLE_DIRECTIONS: usize = 2;
/// Ring rows R per direction of a ripple handle: at least the band one output row needs
/// (`waveslice_ripple_open` reports `WAVESLICE_STATUS_CAPACITY_TOO_SMALL` with the band's rows).
pub const WAVESLICE_RIPPLE_RING_ROWS: usize = 8;

/// Output mesh columns N of a whirlpool handle.
pub const WAVESLICE_WHIRLPOOL_COLUMNS: usize = 16;
/// Output mesh rows M of a whirlpool handle.
pub const WAVESLICE_WHIRLPOOL_ROWS: usize = 16;
/// Spiral slices K of a whirlpool handle (its parameter plane has K rows).
pub const WAVESLICE_WHIRLPOOL_SLICES: usize = 32;

/// Artificial splash particles a splash store holds at most.
pub const WAVESLICE_SPLASH_CAPACITY: usize = 256;

/// Mesh columns N of a disturbance layer: the surge handle's, whose rows it is added to.
pub const WAVESLICE_DISTURBANCE_COLUMNS: usize = 16;
/// Grid columns GX of a disturbance layer (`N / GX` a power of two, 1..=64).
pub const WAVESLICE_DISTURBANCE_GRID_X: usize = 8;
/// Grid rows GZ of a disturbance layer (the scene's rows over GZ a power of two, 1..=64).
pub const WAVESLICE_DISTURBANCE_GRID_Z: usize = 8;

/// Bytes of a handle's storage beside its animator: its header word and its last error.
pub const WAVESLICE_HANDLE_OVERHEAD: usize = 80;

/// Size in bytes of `WavesliceSurge`.
pub const WAVESLICE_SURGE_STORAGE_SIZE: usize = WAVESLICE_HANDLE_OVERHEAD + 4 * WAVESLICE_SURGE_SLICES + 580;
/// Size in bytes of `WavesliceRipple`.
pub const WAVESLICE_RIPPLE_STORAGE_SIZE: usize = WAVESLICE_HANDLE_OVERHEAD
    + WAVESLICE_RIPPLE_DIRECTIONS
        * (4 * WAVESLICE_RIPPLE_SLICES
            + 612
            + 2 * WAVESLICE_RIPPLE_COLUMNS * WAVESLICE_RIPPLE_RING_ROWS
            + 6 * WAVESLICE_RIPPLE_RING_ROWS
            + 4 * WAVESLICE_RIPPLE_ROWS)
    + WAVESLICE_RIPPLE_COLUMNS
    + 24;
/// Size in bytes of `WavesliceWhirlpool`.
pub const WAVESLICE_WHIRLPOOL_STORAGE_SIZE: usize = WAVESLICE_HANDLE_OVERHEAD
    + 8 * WAVESLICE_WHIRLPOOL_SLICES
    + 596
    + 2 * WAVESLICE_WHIRLPOOL_COLUMNS * WAVESLICE_WHIRLPOOL_SLICES
    + WAVESLICE_WHIRLPOOL_SLICES
    + WAVESLICE_WHIRLPOOL_COLUMNS
    + 12;
/// Size in bytes of `WavesliceSplashes`.
pub const WAVESLICE_SPLASHES_STORAGE_SIZE: usize =
    WAVESLICE_HANDLE_OVERHEAD + 36 * WAVESLICE_SPLASH_CAPACITY + 56;

/// Size in bytes of `WavesliceDisturbance`: two `i32` grids, their quanta and row flags, the
/// moving sources, the clock and the tick.
pub const WAVESLICE_DISTURBANCE_STORAGE_SIZE: usize = WAVESLICE_HANDLE_OVERHEAD
    + 10 * WAVESLICE_DISTURBANCE_GRID_X * WAVESLICE_DISTURBANCE_GRID_Z
    + WAVESLICE_DISTURBANCE_GRID_Z
    + 160;

/// `uint64_t` words of `WavesliceSurge`.
pub const WAVESLICE_SURGE_STORAGE_WORDS: usize = (WAVESLICE_SURGE_STORAGE_SIZE + 7) / 8;
/// `uint64_t` words of `WavesliceRipple`.
pub const WAVESLICE_RIPPLE_STORAGE_WORDS: usize = (WAVESLICE_RIPPLE_STORAGE_SIZE + 7) / 8;
/// `uint64_t` words of `WavesliceWhirlpool`.
pub const WAVESLICE_WHIRLPOOL_STORAGE_WORDS: usize = (WAVESLICE_WHIRLPOOL_STORAGE_SIZE + 7) / 8;
/// `uint64_t` words of `WavesliceDisturbance`.
pub const WAVESLICE_DISTURBANCE_STORAGE_WORDS: usize = (WAVESLICE_DISTURBANCE_STORAGE_SIZE + 7) / 8;
/// `uint64_t` words of `WavesliceSplashes`.
pub const WAVESLICE_SPLASHES_STORAGE_WORDS: usize = (WAVESLICE_SPLASHES_STORAGE_SIZE + 7) / 8;

/// [`WAVESLICE_SURGE_STORAGE_SIZE`] for other sizes: the same formula, for the tests.
pub(crate) const fn surge_storage_size(_n: usize, k: usize) -> usize {
    WAVESLICE_HANDLE_OVERHEAD + 4 * k + 580
}

/// [`WAVESLICE_RIPPLE_STORAGE_SIZE`] for other sizes.
pub(crate) const fn ripple_storage_size(n: usize, m: usize, k: usize, d: usize, r: usize) -> usize {
    WAVESLICE_HANDLE_OVERHEAD + d * (4 * k + 612 + 2 * n * r + 6 * r + 4 * m) + n + 24
}

/// [`WAVESLICE_WHIRLPOOL_STORAGE_SIZE`] for other sizes.
pub(crate) const fn whirlpool_storage_size(n: usize, k: usize) -> usize {
    WAVESLICE_HANDLE_OVERHEAD + 8 * k + 596 + 2 * n * k + k + n + 12
}

/// [`WAVESLICE_DISTURBANCE_STORAGE_SIZE`] for other grids.
pub(crate) const fn disturbance_storage_size(gx: usize, gz: usize) -> usize {
    WAVESLICE_HANDLE_OVERHEAD + 10 * gx * gz + gz + 160
}

/// [`WAVESLICE_SPLASHES_STORAGE_SIZE`] for another capacity.
pub(crate) const fn splashes_storage_size(capacity: usize) -> usize {
    WAVESLICE_HANDLE_OVERHEAD + 36 * capacity + 56
}

const _: () = assert!(
    WAVESLICE_SURGE_STORAGE_SIZE == surge_storage_size(WAVESLICE_SURGE_COLUMNS, WAVESLICE_SURGE_SLICES)
        && WAVESLICE_RIPPLE_STORAGE_SIZE
            == ripple_storage_size(
                WAVESLICE_RIPPLE_COLUMNS,
                WAVESLICE_RIPPLE_ROWS,
                WAVESLICE_RIPPLE_SLICES,
                WAVESLICE_RIPPLE_DIRECTIONS,
                WAVESLICE_RIPPLE_RING_ROWS
            )
        && WAVESLICE_WHIRLPOOL_STORAGE_SIZE
            == whirlpool_storage_size(WAVESLICE_WHIRLPOOL_COLUMNS, WAVESLICE_WHIRLPOOL_SLICES)
        && WAVESLICE_SPLASHES_STORAGE_SIZE == splashes_storage_size(WAVESLICE_SPLASH_CAPACITY)
        && WAVESLICE_DISTURBANCE_STORAGE_SIZE
            == disturbance_storage_size(WAVESLICE_DISTURBANCE_GRID_X, WAVESLICE_DISTURBANCE_GRID_Z),
    "the storage constants and their formulas disagree"
);

#[cfg(test)]
mod tests {
    use core::mem::size_of;
    use std::format;

    use waveslice_core::{ArtificialSplashes, Ripple, Surge, Whirlpool};

    use super::*;
    use crate::handle::Slot;
    use crate::scene::Animated;

    /// The most bytes a formula may exceed its handle by on a 64-bit host: bounds, not guesses.
    const MAX_SLACK: usize = 24;

    fn check(what: &str, used: usize, formula: usize) {
        assert!(used <= formula, "{what}: the handle takes {used} bytes, the formula gives only {formula}");
        #[cfg(target_pointer_width = "64")]
        assert!(
            formula - used <= MAX_SLACK,
            "{what}: the formula {formula} wastes more than {MAX_SLACK} bytes over {used}"
        );
    }

    fn surge<const N: usize, const M: usize, const K: usize>() {
        let used = size_of::<Slot<Animated<Surge<'static, N, M, K>>>>();
        check(&format!("Surge<{N}, {M}, {K}>"), used, surge_storage_size(N, K));
    }

    fn ripple<const N: usize, const M: usize, const K: usize, const D: usize, const R: usize>() {
        let used = size_of::<Slot<Animated<Ripple<'static, N, M, K, D, R>>>>();
        check(&format!("Ripple<{N}, {M}, {K}, {D}, {R}>"), used, ripple_storage_size(N, M, K, D, R));
    }

    fn whirlpool<const N: usize, const M: usize, const K: usize>() {
        let used = size_of::<Slot<Animated<Whirlpool<'static, N, M, K>>>>();
        check(&format!("Whirlpool<{N}, {M}, {K}>"), used, whirlpool_storage_size(N, K));
    }

    fn splashes<const C: usize>() {
        check(
            &format!("ArtificialSplashes<{C}>"),
            size_of::<Slot<ArtificialSplashes<C>>>(),
            splashes_storage_size(C),
        );
    }

    fn disturbance<const N: usize, const GX: usize, const GZ: usize>() {
        let used = size_of::<Slot<crate::disturbance::TickingOf<N, GX, GZ>>>();
        check(&format!("Disturbance<{N}, {GX}, {GZ}>"), used, disturbance_storage_size(GX, GZ));
    }

    #[test]
    fn storage_formulas_are_tight() {
        disturbance::<16, 8, 8>();
        disturbance::<128, 32, 32>();
        disturbance::<17, 17, 3>();
        disturbance::<4, 1, 1>();
        // The defaults, the paper's sizes and odd ones (padding at every remainder).
        surge::<16, 16, 32>();
        surge::<128, 128, 256>();
        surge::<1, 1, 1>();
        surge::<17, 5, 33>();
        surge::<101, 7, 3>();
        ripple::<16, 16, 32, 2, 8>();
        ripple::<128, 128, 256, 2, 29>();
        ripple::<17, 5, 3, 1, 1>();
        ripple::<16, 16, 33, 4, 7>();
        ripple::<3, 9, 5, 3, 2>();
        whirlpool::<16, 16, 32>();
        whirlpool::<128, 128, 128>();
        whirlpool::<17, 15, 3>();
        whirlpool::<1, 2, 1>();
        splashes::<256>();
        splashes::<1>();
        splashes::<7>();
    }
}
