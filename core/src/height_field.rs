//! The one interface every scene's animator offers: clock in, rows of heights out.
//!
//! [`Animator`](crate::Animator) (surge), [`Ripple`](crate::ripple::Ripple) and
//! [`Whirlpool`](crate::whirlpool::Whirlpool) differ in their const generics and in what they
//! hold, not in how a caller drives them: set the clock, then ask for rows in any order.
//! Firmware written against this trait plays any scene it is built for.

use fixed::types::U16F16;

use crate::animator::{RowOutOfRange, RowReport, Settings};
use crate::error::SettingsError;

/// An animated height field on an `N`-column mesh.
pub trait HeightField<const N: usize> {
    /// Mesh rows M.
    fn rows(&self) -> usize;
    /// Slice sampling (eq. 5, 6) at clock τ, in noise rows.
    fn set_clock(&mut self, tau: U16F16);
    /// Replaces F, A and the policy, checking their ranges against every noise table.
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError>;
    /// The current settings.
    fn settings(&self) -> Settings;
    /// Reconstructs mesh row `m` into `heights` (height quanta from the rest level).
    fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange>;
    /// Whether cell `n` of the row last computed had no particle in its window.
    fn last_row_empty(&self, n: usize) -> bool;
}
