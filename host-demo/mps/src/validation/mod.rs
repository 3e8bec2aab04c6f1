//! Validation of the MPS simulator against still water and the dam-break experiment.
//!
//! - **Hydrostatic tank**: the time-averaged pressure of the bottom row must approach
//!   `ρ g d` at its depth `d`, and the water height must not drift.
//!   The rms speed of the water is recorded against time for both models
//!   ([`STILL_WATER_MODELS`]): water at rest must stay at rest.
//! - **Dam break**: the surge front `Z = z/a` against `T = t √(2g/a)`
//!   (`data/dam_break_surge_front.csv`), compared as SPEC §2 "Dam-break comparison" says:
//!   with Koshizuka & Oka's (1996) own MPS curve without a time shift; with Martin & Moyce
//!   (1952, `n² = 2`, `a = 2.25 in`) after one fitted time shift ΔT, since their times have
//!   no true zero; and by the late front speed dZ/dT.
//! - **Stability**: the dam break past the Courant limit, showing the energy it silently loses.
//!
//! `waveslice validate` (the CLI's `validate` module) runs all three, prints a table and
//! writes PNG charts.

mod dam_break;
mod reference_data;
mod stability;
mod still_tank;
pub mod wavemaker;

pub use dam_break::*;
pub use reference_data::*;
pub use stability::*;
pub use still_tank::*;

/// Scene files of the validation cases, embedded so the binary validates from any directory.
pub mod scenes {
    /// `scenes/hydrostatic.toml`.
    pub const HYDROSTATIC: &str = include_str!("../../../../scenes/hydrostatic.toml");
    /// `scenes/hydrostatic-small.toml`.
    pub const HYDROSTATIC_SMALL: &str = include_str!("../../../../scenes/hydrostatic-small.toml");
    /// `scenes/dam-break.toml`.
    pub const DAM_BREAK: &str = include_str!("../../../../scenes/dam-break.toml");
    /// `scenes/dam-break-small.toml`.
    pub const DAM_BREAK_SMALL: &str = include_str!("../../../../scenes/dam-break-small.toml");
}
