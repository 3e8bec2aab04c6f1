//! What the tests around the goldens share beyond the digests: the header of a small surge
//! blob of any size, and the README's way of writing a measured figure.

use core::fmt;

use waveslice_core::blob::{FramePolicy, HeaderFields, NoiseFilter, Scene};

/// The header of a small surge blob of `columns × rows` cells and `slices` slices: one frame,
/// one noise row, no splashes, the paper's filter (σ = 2, a 3 × 2 window), clamped at A = 1
/// and F = 0; a unit square domain at rest level 0.5 m, heights in millimetres. For tests
/// that need a valid blob of a given size; override fields with `..tiny_surge_fields(…)`.
#[must_use]
pub const fn tiny_surge_fields(columns: u16, rows: u16, slices: u16) -> HeaderFields {
    HeaderFields {
        columns,
        rows,
        slices,
        noise_rows: 1,
        frames: 1,
        splash_total: 0,
        inserted: true,
        weight_bits_x: 12,
        length_x: 1.0,
        length_z: 1.0,
        rest_level: 0.5,
        height_quantum: 1e-3,
        frame_dt: 0.01,
        sigma_q16: 2 << 16,
        window_x_q16: 3 << 16,
        window_z_q16: 2 << 16,
        speed_q16: 1 << 16,
        fluctuation_q14: 0,
        policy: FramePolicy::Clamp,
        noise_filter: NoiseFilter::None,
        noise_seed: 0,
        noise_beta: 2.0,
        noise_gamma: 2.0,
        noise_cutoff: 128.0,
        scene: Scene::Surge,
    }
}

/// A count with its digits grouped in threes by spaces, as the README writes measured
/// figures: `Grouped(1_027_040)` prints `1 027 040`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grouped(pub u64);

impl fmt::Display for Grouped {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut digits = [0u8; 20];
        let mut n = self.0;
        let mut len = 0;
        loop {
            digits[len] = b'0' + (n % 10) as u8;
            len += 1;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        for i in (0..len).rev() {
            if i + 1 < len && (i + 1).is_multiple_of(3) {
                f.write_str(" ")?;
            }
            write!(f, "{}", digits[i] as char)?;
        }
        Ok(())
    }
}
