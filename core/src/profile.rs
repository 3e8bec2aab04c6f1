//! Bake time: a frame's particles into its integer column profile (SPEC §3).
//!
//! `Den[n] = Σ w_x(u_l)` and `Num[n] = Σ w_x(u_l) · y_l` over the surface particles with
//! `|u_l| <= window_x / 2`, `u_l = x_l / Δx − (n + ½)`, in exact integer sums of quantised
//! weights and heights, so the only rounding is where the weights and heights are quantised.
//! This runs on the host but lives in the core, beside the format it fills.

use crate::blob::{HeaderFields, SplashParticle};
use crate::error::ProfileError;
use crate::fixed_point::from_q16;
use crate::kernel::gaussian_weight;
use crate::limits::MAX_COLUMN_WEIGHT;

/// Largest height magnitude in quanta (heights and `Num` halves are 16-bit).
pub use crate::limits::MAX_HEIGHT_QUANTA;

/// Turns particle frames into profiles and splash records for one blob's parameters.
#[derive(Debug, Clone, Copy)]
pub struct ProfileBuilder {
    columns: usize,
    cell: f64,
    length_x: f64,
    sigma: f64,
    half_window: f64,
    rest_level: f64,
    quantum: f64,
    bits: u32,
}

/// The mesh columns whose x window holds a particle at `x`, with its offset `u` in cells:
/// every `n` with `|u| <= half_window`, `u = x / cell − (n + ½)`, clipped to `0..columns`.
/// The profiler and the baker's weight-bit bound both use it, so they agree on the window.
pub fn columns_in_window(
    x: f64,
    cell: f64,
    half_window: f64,
    columns: usize,
) -> impl Iterator<Item = (usize, f64)> {
    let centre = x / cell - 0.5;
    // `as usize` saturates: a negative start clips to column 0.
    let first = libm::ceil(centre - half_window).max(0.0) as usize;
    let last = (libm::floor(centre + half_window) as usize).min(columns.saturating_sub(1));
    (first..=last).filter_map(move |n| {
        let u = x / cell - (n as f64 + 0.5);
        (u.abs() <= half_window && n < columns).then_some((n, u))
    })
}

fn quantise(v: f64, quantum: f64) -> Option<i32> {
    let q = libm::floor(v / quantum + 0.5);
    (q.is_finite() && q.abs() <= i32::MAX as f64).then_some(q as i32)
}

impl ProfileBuilder {
    /// A builder for the blob described by `fields` (validated first).
    pub fn new(fields: &HeaderFields) -> Result<Self, ProfileError> {
        fields
            .validate()
            .map_err(|_| ProfileError::BadParameters { field: "header", allowed: "a valid blob header" })?;
        Ok(ProfileBuilder {
            columns: fields.columns as usize,
            cell: fields.length_x / fields.columns as f64,
            length_x: fields.length_x,
            sigma: from_q16(fields.sigma_q16),
            half_window: from_q16(fields.window_x_q16) / 2.0,
            rest_level: fields.rest_level,
            quantum: fields.height_quantum,
            bits: fields.weight_bits_x as u32,
        })
    }

    /// A surface particle's height in quanta from the rest level.
    pub fn height_quanta(&self, particle: u32, y: f64) -> Result<i32, ProfileError> {
        if !y.is_finite() {
            return Err(ProfileError::NonFinite { particle });
        }
        match quantise(y - self.rest_level, self.quantum) {
            Some(q) if q.abs() <= MAX_HEIGHT_QUANTA => Ok(q),
            _ => Err(ProfileError::HeightOutOfRange { particle, y }),
        }
    }

    /// Fills `den` and `num` (N entries each) with the profile of the surface particles.
    pub fn build(&self, surface: &[[f64; 2]], den: &mut [u16], num: &mut [i32]) -> Result<(), ProfileError> {
        if den.len() != self.columns || num.len() != self.columns {
            return Err(ProfileError::BadParameters {
                field: "profile buffers",
                allowed: "exactly N entries each",
            });
        }
        den.fill(0);
        num.fill(0);
        for (index, &[x, y]) in surface.iter().enumerate() {
            let particle = index as u32;
            if !x.is_finite() {
                return Err(ProfileError::NonFinite { particle });
            }
            if !(0.0..=self.length_x).contains(&x) {
                return Err(ProfileError::OutsideDomain { particle, x });
            }
            let height = self.height_quanta(particle, y)?;
            for (n, u) in columns_in_window(x, self.cell, self.half_window, self.columns) {
                let w = gaussian_weight(u, self.sigma, self.bits);
                let (Some(d), Some(v)) = (den.get_mut(n), num.get_mut(n)) else { continue };
                *d = d
                    .checked_add(w as u16)
                    .filter(|&sum| w <= MAX_COLUMN_WEIGHT && sum as u32 <= MAX_COLUMN_WEIGHT)
                    .ok_or(ProfileError::DenominatorOverflow { column: n as u32, weight_bits: self.bits })?;
                // |Num| <= Den · 32767 < 2^31, so this cannot overflow once Den fits.
                *v += w as i32 * height;
            }
        }
        Ok(())
    }

    /// A splash particle `[x, y, vx, vy]` (m, m/s) as a stored record.
    pub fn splash(&self, particle: u32, [x, y, vx, vy]: [f64; 4]) -> Result<SplashParticle, ProfileError> {
        if !(x.is_finite() && y.is_finite() && vx.is_finite() && vy.is_finite()) {
            return Err(ProfileError::NonFinite { particle });
        }
        if !(0.0..=self.length_x).contains(&x) {
            return Err(ProfileError::OutsideDomain { particle, x });
        }
        // Each value names itself when it does not fit (a vx of 1e6 m/s is no height error).
        let limit = i32::MAX as f64 * self.quantum;
        let q = |field, v: f64, value| {
            quantise(v, self.quantum).ok_or(ProfileError::SplashOutOfRange { particle, field, value, limit })
        };
        Ok(SplashParticle {
            x: q("x", x, x)?,
            y: q("y", y - self.rest_level, y)?,
            vx: q("vx", vx, vx)?,
            vy: q("vy", vy, vy)?,
        })
    }
}
