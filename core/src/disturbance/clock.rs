//! The clock as integer ticks: tick → τ exactly, for netcode and headless servers.

use core::fmt;

use fixed::types::U16F16;

use crate::blob::HeaderFields;
use crate::height_field::Settings;

/// A fixed clock step: tick `t` is τ = `t · tau_per_tick` noise rows, exactly (Q16.16
/// integers, no rounding), so every peer that agrees on the step and the tick samples the
/// baked field at the same τ, and any future tick can be sampled directly.
///
/// ```
/// use waveslice_core::disturbance::TickClock;
/// use waveslice_core::fixed::types::U16F16;
/// let clock = TickClock::new(U16F16::from_bits(1 << 12)); // 1/16 noise row per tick
/// assert_eq!(clock.tau(48).unwrap(), U16F16::from_num(3));
/// assert!(clock.tau(clock.last_tick() + 1).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TickClock {
    tau_per_tick_q16: u32,
}

/// A tick whose τ would pass the clock's range (65 535.99998 noise rows, `u32::MAX` in Q16.16).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TickError {
    /// The tick asked for.
    pub tick: u64,
    /// The last tick the clock reaches.
    pub last: u64,
}

impl fmt::Display for TickError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "tick {} is past the clock's range (allowed: 0..={})", self.tick, self.last)
    }
}

impl core::error::Error for TickError {}

impl TickClock {
    /// A clock that advances `tau_per_tick` noise rows per tick (0 freezes the baked field).
    pub const fn new(tau_per_tick: U16F16) -> TickClock {
        TickClock { tau_per_tick_q16: tau_per_tick.to_bits() }
    }

    /// The clock whose tick lasts `1 / ticks_per_second` s of the scene at `settings`:
    /// `round(2^16 / (ticks_per_second · A · frame_dt))` noise rows (Q16.16) per tick, where
    /// `A · frame_dt` is seconds per noise row. The rounding happens here, once; every tick
    /// is then exact. Saturates to the Q16.16 range; a rate that is not positive and finite
    /// gives the frozen clock.
    pub fn per_second(ticks_per_second: f64, settings: &Settings, fields: &HeaderFields) -> TickClock {
        let seconds_per_row = settings.speed.to_num::<f64>() * fields.frame_dt;
        let rows_per_tick = 1.0 / (ticks_per_second * seconds_per_row);
        let q16 = libm::floor(rows_per_tick * 65536.0 + 0.5);
        let bits = if q16.is_finite() && q16 > 0.0 { q16.min(u32::MAX as f64) as u32 } else { 0 };
        TickClock { tau_per_tick_q16: bits }
    }

    /// Noise rows per tick.
    pub const fn tau_per_tick(&self) -> U16F16 {
        U16F16::from_bits(self.tau_per_tick_q16)
    }

    /// τ at `tick`: `tick · tau_per_tick`, exact, or [`TickError`] past [`last_tick`](Self::last_tick).
    pub const fn tau(&self, tick: u64) -> Result<U16F16, TickError> {
        let step = self.tau_per_tick_q16 as u64;
        match tick.checked_mul(step) {
            Some(raw) if raw <= u32::MAX as u64 => Ok(U16F16::from_bits(raw as u32)),
            _ => Err(TickError { tick, last: self.last_tick() }),
        }
    }

    /// The last tick whose τ is in range (`u64::MAX` for the frozen clock).
    pub const fn last_tick(&self) -> u64 {
        match self.tau_per_tick_q16 {
            0 => u64::MAX,
            step => u32::MAX as u64 / step as u64,
        }
    }

    /// Seconds of the scene per tick: `tau_per_tick · A · frame_dt` (A from `settings`,
    /// frames per noise row; `frame_dt` from the blob, s per frame). The disturbance layer's
    /// time step.
    pub fn seconds_per_tick(&self, settings: &Settings, fields: &HeaderFields) -> f64 {
        self.tau_per_tick_q16 as f64 / 65536.0 * settings.speed.to_num::<f64>() * fields.frame_dt
    }
}
