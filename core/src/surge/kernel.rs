//! The z kernel of eq. (7): the integer Gaussian weight of every slice line a row's window can
//! hold, built once per surge (the only floating-point step of the run time, via `libm`).
//!
//! A line at `d = (j + 1)·M − (2m + 1)·K` from row m's centre (see the [surge's docs](super))
//! is `d / (2K)` cells away and in the window iff `|d| <= window_z · K`. `d` is always a
//! multiple of `g = gcd(M, K)`, so the table runs over `d / g`: `2E + 1` entries with
//! `E = floor(window_z · K) / g`.

use crate::blob::HeaderFields;
use crate::error::{Found, SettingsError};
use crate::fixed_point::{from_q16, gcd};
use crate::kernel::gaussian_weight;
use crate::limits::{MAX_WEIGHT_BITS, MAX_WEIGHT_SUM};

/// Entries of the z kernel table a [`Surge`](super::Surge) holds (258 bytes).
pub const KERNEL_CAPACITY: usize = 129;

/// What a z window may hold: with at least one weight bit, `lines · 2 <= MAX_WEIGHT_SUM`.
const MAX_SLICE_LINES_RANGE: &str = "a window holding at most 8191 slice lines";
const _: () = assert!(MAX_WEIGHT_SUM >> 1 == 8191, "MAX_SLICE_LINES_RANGE quotes MAX_WEIGHT_SUM / 2");

/// The z weights of one mesh (M rows, K real slices) and window, with `q_z` fractional bits,
/// and which lines take part.
#[derive(Debug, Clone)]
pub(super) struct ZKernel {
    /// Largest `|d|` in the z window: `floor(window_z · K)`.
    pub(super) half_span: u32,
    /// `gcd(M, K)`: `d` is a multiple of it.
    step: u32,
    /// `E = half_span / step`: the entry of `d = 0`.
    half: u32,
    /// z weights for `d = (e − E) · step`, `e = 0..=2E` (0 beyond).
    weights: [u16; KERNEL_CAPACITY],
    /// Fractional bits `q_z` of the weights.
    bits: u8,
    /// Whether the blob has inserted slices, so that the odd lines take part (here rather
    /// than beside the kernel: it fills the table's padding).
    pub(super) inserted: bool,
}

impl ZKernel {
    /// The kernel of the window and σ in `fields` on `m` rows and `k` real slices (both >= 1):
    /// `q_z` is the largest number of bits (at most [`MAX_WEIGHT_BITS`]) with
    /// `L · 2^q_z <= MAX_WEIGHT_SUM` for the `L` lines a window can hold, so that no row sum can
    /// overflow. Fails if the table needs more than [`KERNEL_CAPACITY`] entries or the window
    /// holds too many lines for even one bit.
    pub(super) fn new(fields: &HeaderFields, m: u32, k: u32) -> Result<ZKernel, SettingsError> {
        let half_span = ((fields.window_z_q16 as u64 * k as u64) >> 16) as u32;
        let step = gcd(m, k);
        let half = half_span / step;
        let needed = 2 * half + 1;
        if needed as usize > KERNEL_CAPACITY {
            return Err(SettingsError::KernelTooLarge { needed, capacity: KERNEL_CAPACITY as u32 });
        }
        // Lines per window: t = j + 1 runs over an interval of length 2·half_span / M.
        let max_lines = 2 * half_span / m + 1;
        let mut bits = MAX_WEIGHT_BITS;
        while bits > 0 && (max_lines as u64) << bits > MAX_WEIGHT_SUM as u64 {
            bits -= 1;
        }
        if bits == 0 {
            return Err(SettingsError::OutOfRange {
                field: "window_z",
                found: Found::Float(from_q16(fields.window_z_q16)),
                allowed: MAX_SLICE_LINES_RANGE,
            });
        }
        let sigma = from_q16(fields.sigma_q16);
        let mut weights = [0u16; KERNEL_CAPACITY];
        for (e, w) in weights.iter_mut().enumerate().take(needed as usize) {
            let d = (e as i64 - half as i64) * step as i64;
            *w = gaussian_weight(d as f64 / (2.0 * k as f64), sigma, bits) as u16;
        }
        Ok(ZKernel { half_span, step, half, weights, bits: bits as u8, inserted: fields.inserted })
    }

    /// Fractional bits `q_z` of the weights.
    pub(super) fn bits(&self) -> u32 {
        self.bits as u32
    }

    /// The weight of a line at `d`, or `None` outside the window (or off the `gcd(M, K)` grid).
    pub(super) fn weight(&self, d: i64) -> Option<u16> {
        if d.unsigned_abs() > self.half_span as u64 || d % self.step as i64 != 0 {
            return None;
        }
        self.weights.get((d / self.step as i64 + self.half as i64) as usize).copied()
    }

    /// The table entry of a line at `d` (a multiple of `gcd(M, K)`; in the table if `|d| <=
    /// half_span`), and the entries between neighbouring lines on a mesh of `m` rows (their `d`
    /// differ by `m`), in `i32` (no 64-bit division on the Cortex-M4). An entry past the
    /// table is past `weights()`' end.
    #[inline(always)]
    pub(super) fn entry_of(&self, d: i32, m: u32) -> (usize, usize) {
        let e = d / self.step as i32 + self.half as i32;
        (if e < 0 { usize::MAX } else { e as usize }, (m / self.step) as usize)
    }

    /// The weights by table entry (see [`entry_of`](Self::entry_of)).
    #[inline(always)]
    pub(super) fn weights(&self) -> &[u16] {
        &self.weights
    }
}
