//! The setup tables: what a scene simulates. Every length a table may leave out is
//! resolved when the scene is parsed (the dam break's `2a`, `4a` and column height + `a`,
//! the hydrostatic tank's `1.25 H`), so the geometry, the validation, the frames' extent and
//! the validation cases all read the same resolved fields and never derive them again.

use serde::Deserialize;

/// `[dam_break]`: Martin & Moyce's collapsing column as computed by Koshizuka & Oka (1996).
/// `x = 0` is the face of the wall behind the column, `y = 0` the floor.
///
/// The keys a scene file may leave out take the proportions of [`DamBreakSetup::with_column`].
/// [`Default`] is the paper's column, `a = 0.146 m` (`scenes/dam-break.toml`).
#[derive(Debug, Clone, PartialEq)]
pub struct DamBreakSetup {
    /// Column width `a`. Required. m, ≥ 4 `l0`.
    pub a: f64,
    /// Column height. Default `2a`. m, ≥ 4 `l0`.
    pub height: f64,
    /// Inner tank length from the back wall. Default `4a`. m, > `a`.
    pub tank_length: f64,
    /// Height of the tank walls. Default column height + `a`. m, ≥ column height.
    pub wall_height: f64,
}

impl DamBreakSetup {
    /// Koshizuka & Oka's proportions for a column `a` wide: `2a` high, in a tank `4a` long
    /// whose walls rise `a` above the column.
    #[must_use]
    pub fn with_column(a: f64) -> Self {
        DamBreakTable { a, height: None, tank_length: None, wall_height: None }.resolve()
    }
}

impl Default for DamBreakSetup {
    fn default() -> Self {
        DamBreakSetup::with_column(0.146)
    }
}

/// `[dam_break]` as written: the keys left out are None.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DamBreakTable {
    a: f64,
    height: Option<f64>,
    tank_length: Option<f64>,
    wall_height: Option<f64>,
}

impl DamBreakTable {
    /// The one place the dam break's defaults are worked out.
    pub(super) fn resolve(self) -> DamBreakSetup {
        let a = self.a;
        let height = self.height.unwrap_or(2.0 * a);
        DamBreakSetup {
            a,
            height,
            tank_length: self.tank_length.unwrap_or(4.0 * a),
            wall_height: self.wall_height.unwrap_or(height + a),
        }
    }
}

/// `[hydrostatic]`: still water in a closed tank.
///
/// [`Default`] is the paper-sized tank of `scenes/hydrostatic.toml`, 3.49 m × 0.24 m.
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticSetup {
    /// Inner tank width (filled with water). Required. m, ≥ 4 `l0`.
    pub width: f64,
    /// Water depth `H`. Required. m, ≥ 4 `l0`.
    pub depth: f64,
    /// Height of the tank walls. Default `1.25 H`. m, ≥ `H`.
    pub wall_height: f64,
}

impl HydrostaticSetup {
    /// Water `width` wide and `depth` deep, in a tank with walls `1.25 depth` high.
    #[must_use]
    pub fn with_water(width: f64, depth: f64) -> Self {
        HydrostaticTable { width, depth, wall_height: None }.resolve()
    }
}

impl Default for HydrostaticSetup {
    fn default() -> Self {
        HydrostaticSetup::with_water(3.49, 0.24)
    }
}

/// `[hydrostatic]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct HydrostaticTable {
    width: f64,
    depth: f64,
    wall_height: Option<f64>,
}

impl HydrostaticTable {
    /// The one place the hydrostatic tank's default wall height is worked out.
    pub(super) fn resolve(self) -> HydrostaticSetup {
        HydrostaticSetup {
            width: self.width,
            depth: self.depth,
            wall_height: self.wall_height.unwrap_or(1.25 * self.depth),
        }
    }
}

fn default_seed() -> u64 {
    1
}

fn default_ramp_periods() -> f64 {
    2.0
}

/// `[surging]`: a piston wavemaker at `x = 0` pushing a tank of still water.
///
/// The stroke is a seeded smooth random walk: knot displacements drawn uniformly in
/// `[−stroke, stroke]` (the first is 0), knot intervals uniformly in
/// `[0.75, 1.25] · stroke_period`, joined by smoothsteps `3s² − 2s³` so that position and
/// velocity are continuous and the piston comes to rest at every knot.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurgingSetup {
    /// Inner tank length from the piston's rest face to the far wall. Required. m, ≥ 4 `l0`.
    pub tank_length: f64,
    /// Still-water depth. Required. m, ≥ 4 `l0`.
    pub depth: f64,
    /// Height of the tank walls and piston. Required. m, ≥ depth.
    pub wall_height: f64,
    /// Largest piston excursion from its rest face. Required. m, [0, tank_length / 4], and
    /// small enough that the waves stay in the tank: `depth + 2 U h / √(g h) ≤ wall_height`,
    /// `U = 2 stroke / (0.75 stroke_period)` the piston's mean speed over its shortest swing.
    pub stroke: f64,
    /// Mean time between stroke knots. Required. s, > 10 Δt.
    pub stroke_period: f64,
    /// Seed of the stroke. Default 1. Any u64.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

/// `[wavemaker]`: a regular piston wavemaker at `x = 0` making a train of linear waves in a
/// tank of still water, to be compared with Biesel's transfer function
/// ([`crate::validation::wavemaker`]).
///
/// The piston displacement is `X(t) = (S/2) r(t) sin(2π t / period)`, `S` = `stroke` the full
/// stroke, `r` a smoothstep ramp from 0 to 1 over `ramp_periods` periods
/// ([`crate::boundaries::PistonStroke::regular`]). The tank is built like the surging tank.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavemakerSetup {
    /// Inner tank length from the piston's rest face to the far wall. Required. m, ≥ 4 `l0`.
    pub tank_length: f64,
    /// Still-water depth `h`. Required. m, ≥ 4 `l0`.
    pub depth: f64,
    /// Height of the tank walls and piston. Required. m, ≥ depth.
    pub wall_height: f64,
    /// Full (peak-to-peak) stroke `S` of Biesel's transfer function. Required. m,
    /// (0, tank_length / 4], and small enough that Biesel's wave height `H` keeps the
    /// steepness `H/L ≤ 0.1`.
    pub stroke: f64,
    /// Period of the stroke. Required. s, > 20 Δt, giving `k h` in [0.1, 10].
    pub period: f64,
    /// Periods over which the stroke amplitude ramps up from 0. Default 2. [0, 20].
    #[serde(default = "default_ramp_periods")]
    pub ramp_periods: f64,
}

/// Largest wave steepness `H/L` a `[wavemaker]` may ask for (steeper waves break; linear
/// theory needs far less).
pub const WAVEMAKER_MAX_STEEPNESS: f64 = 0.1;

/// Range of `k h` a `[wavemaker]` period must give.
pub const WAVEMAKER_KH_RANGE: (f64, f64) = (0.1, 10.0);

/// `[ripple]`: an open channel with inflow at `x = 0`, a submerged obstacle, and outflow
/// over the free end at `x = channel_length`; particles leaving the outlet are recycled
/// into the inflow buffer.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RippleSetup {
    /// Channel length. Required. m, ≥ 16 `l0`.
    pub channel_length: f64,
    /// Water depth at the inlet. Required. m, ≥ 4 `l0`.
    pub depth: f64,
    /// Inflow velocity. Required. m/s, (0, 10].
    pub inflow_speed: f64,
    /// Centre of the obstacle on the floor. Required. m, inside the channel.
    pub obstacle_x: f64,
    /// Obstacle width. Required. m, ≥ 2 `l0` (0 for no obstacle).
    pub obstacle_width: f64,
    /// Obstacle height. Required. m, [0, depth).
    pub obstacle_height: f64,
}

/// The one setup a scene describes.
#[derive(Debug, Clone, PartialEq)]
pub enum Setup {
    /// Collapsing water column.
    DamBreak(DamBreakSetup),
    /// Still water.
    Hydrostatic(HydrostaticSetup),
    /// Piston wavemaker with a seeded random stroke.
    Surging(SurgingSetup),
    /// Regular (sinusoidal) piston wavemaker.
    Wavemaker(WavemakerSetup),
    /// Inflow/outflow channel with recycling.
    Ripple(RippleSetup),
}

#[cfg(test)]
mod tests {
    use super::super::Scene;
    use super::*;

    fn setup(text: &str) -> Setup {
        Scene::from_toml_str(text, "test").expect("valid").setup
    }

    #[test]
    fn the_paper_sized_scenes_are_the_defaults() {
        let dam_break = setup(include_str!("../../../../scenes/dam-break.toml"));
        assert_eq!(dam_break, Setup::DamBreak(DamBreakSetup::default()));
        let hydrostatic = setup(include_str!("../../../../scenes/hydrostatic.toml"));
        assert_eq!(hydrostatic, Setup::Hydrostatic(HydrostaticSetup::default()));
    }

    #[test]
    fn derived_defaults_follow_the_given_values() {
        let simulation = "[simulation]\nspacing = 0.01\ndt = 0.0002\nsteps = 1\n";
        let Setup::DamBreak(d) = setup(&format!("{simulation}[dam_break]\na = 0.1\nheight = 0.15\n")) else {
            panic!("not a dam break")
        };
        // The wall follows the given height; the tank follows the column.
        assert_eq!((d.height, d.tank_length, d.wall_height), (0.15, 4.0 * 0.1, 0.15 + 0.1));
        let Setup::Hydrostatic(h) =
            setup(&format!("{simulation}[hydrostatic]\nwidth = 0.2\ndepth = 0.1\nwall_height = 0.3\n"))
        else {
            panic!("not a hydrostatic tank")
        };
        assert_eq!(h, HydrostaticSetup { width: 0.2, depth: 0.1, wall_height: 0.3 });
        assert_eq!(HydrostaticSetup::with_water(0.2, 0.1).wall_height, 1.25 * 0.1);
    }
}
