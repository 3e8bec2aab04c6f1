//! [`Scene::validate`]: every range, the geometry against the spacing, the walls and the
//! stability guards, checked before anything runs.
//!
//! The ranges of `[simulation]` are one table, [`SIMULATION_RANGES`], checked in order in
//! one loop; the setups' checks mix ranges with fill and wall checks and are written out.

use waveslice_core::limits::MAX_FRAMES;
use waveslice_range::RangeError;

use super::{
    DIFFUSION_LIMIT, DamBreakSetup, FILL_TOLERANCE, HydrostaticSetup, INFLOW_BUFFER_COLUMNS,
    MIN_PARTICLES_ACROSS, Model, RippleSetup, Scene, SceneError, Setup, SimulationParams, SurgingSetup,
    WAVEMAKER_KH_RANGE, WAVEMAKER_MAX_STEEPNESS, WavemakerSetup,
};

/// One end of an allowed range.
#[derive(Debug, Clone, Copy)]
enum Bound {
    Inclusive(f64),
    Exclusive(f64),
    Unbounded,
}

/// An allowed range of a value.
#[derive(Debug, Clone, Copy)]
struct Range {
    low: Bound,
    high: Bound,
}

impl Range {
    /// `[low, high]`.
    const fn closed(low: f64, high: f64) -> Range {
        Range { low: Bound::Inclusive(low), high: Bound::Inclusive(high) }
    }
    /// `(low, high)`.
    const fn open(low: f64, high: f64) -> Range {
        Range { low: Bound::Exclusive(low), high: Bound::Exclusive(high) }
    }
    /// `(low, high]`.
    const fn above_up_to(low: f64, high: f64) -> Range {
        Range { low: Bound::Exclusive(low), high: Bound::Inclusive(high) }
    }
    /// `[low, high)`.
    const fn from_below(low: f64, high: f64) -> Range {
        Range { low: Bound::Inclusive(low), high: Bound::Exclusive(high) }
    }
    /// `[low, ∞)`.
    const fn at_least(low: f64) -> Range {
        Range { low: Bound::Inclusive(low), high: Bound::Unbounded }
    }
    /// `(low, ∞)`.
    const fn above(low: f64) -> Range {
        Range { low: Bound::Exclusive(low), high: Bound::Unbounded }
    }

    /// True when `value` lies in the range and is finite.
    fn contains(self, value: f64) -> bool {
        let above_low = match self.low {
            Bound::Inclusive(low) => value >= low,
            Bound::Exclusive(low) => value > low,
            Bound::Unbounded => true,
        };
        let below_high = match self.high {
            Bound::Inclusive(high) => value <= high,
            Bound::Exclusive(high) => value < high,
            Bound::Unbounded => true,
        };
        above_low && below_high && value.is_finite()
    }
}

/// A range check of one `[simulation]` key.
struct RangeRule {
    /// Dotted key.
    key: &'static str,
    /// The value checked.
    value: fn(&SimulationParams) -> f64,
    /// Its allowed range (some ends are other keys' values).
    range: fn(&SimulationParams) -> Range,
    /// The range in words, for the message.
    allowed: &'static str,
}

/// The range checks of `[simulation]`, in the order they are reported.
const SIMULATION_RANGES: [RangeRule; 25] = [
    RangeRule {
        key: "simulation.spacing",
        value: |s| s.spacing,
        range: |_| Range::above_up_to(0.0, 1.0),
        allowed: "(0, 1] m",
    },
    RangeRule {
        key: "simulation.dt",
        value: |s| s.dt,
        range: |_| Range::above_up_to(0.0, 0.01),
        allowed: "(0, 0.01] s",
    },
    RangeRule {
        key: "simulation.steps",
        value: |s| s.steps as f64,
        range: |_| Range::closed(1.0, 10_000_000.0),
        allowed: "1 ..= 10000000",
    },
    RangeRule {
        key: "simulation.stride",
        value: |s| s.stride as f64,
        // A blob holds at most MAX_FRAMES frames: steps / stride + 1 of them are stored.
        range: |s| Range::closed((s.steps / MAX_FRAMES as usize + 1) as f64, s.steps as f64),
        allowed: "1 ..= simulation.steps, and at least steps / 65535 + 1 so that the \
                  steps / stride + 1 stored frames fit a blob (≤ 65535)",
    },
    RangeRule {
        key: "simulation.gravity",
        value: |s| s.gravity,
        range: |_| Range::closed(0.0, 100.0),
        allowed: "[0, 100] m/s²",
    },
    RangeRule {
        key: "simulation.density",
        value: |s| s.density,
        range: |_| Range::above_up_to(0.0, 1e5),
        allowed: "(0, 100000] kg/m³",
    },
    RangeRule {
        key: "simulation.kinematic_viscosity",
        value: |s| s.kinematic_viscosity,
        range: |_| Range::closed(0.0, 1.0),
        allowed: "[0, 1] m²/s",
    },
    RangeRule {
        key: "simulation.re_pnd",
        value: |s| s.re_pnd,
        range: |_| Range::closed(1.5, 4.0),
        allowed: "[1.5, 4] l0",
    },
    RangeRule {
        key: "simulation.re_laplacian",
        value: |s| s.re_laplacian,
        range: |s| Range::closed(s.re_pnd, 5.0),
        allowed: "[re_pnd, 5] l0",
    },
    RangeRule {
        key: "simulation.free_surface",
        value: |s| s.free_surface,
        range: |_| Range::open(0.0, 1.0),
        allowed: "(0, 1)",
    },
    RangeRule {
        key: "simulation.surface_up_to",
        value: |s| s.surface_up_to,
        range: |_| Range::above_up_to(0.0, 1.0),
        allowed: "(0, 1]",
    },
    RangeRule {
        key: "simulation.splash_below",
        value: |s| s.splash_below,
        range: |s| Range::open(0.0, s.surface_up_to),
        allowed: "(0, surface_up_to)",
    },
    RangeRule {
        key: "simulation.collision_distance",
        value: |s| s.collision_distance,
        range: |_| Range::from_below(0.0, 1.0),
        allowed: "[0, 1) l0",
    },
    RangeRule {
        key: "simulation.collision_restitution",
        value: |s| s.collision_restitution,
        range: |_| Range::closed(0.0, 1.0),
        allowed: "[0, 1]",
    },
    RangeRule {
        key: "simulation.courant_limit",
        value: |s| s.courant_limit,
        range: |_| Range::above_up_to(0.0, 10.0),
        allowed: "(0, 10] (0.2 for trustworthy results)",
    },
    RangeRule {
        key: "simulation.pnd_source_relaxation",
        value: SimulationParams::pnd_source_weight,
        range: |_| Range::above_up_to(0.0, 1.0),
        allowed: "(0, 1]",
    },
    RangeRule {
        key: "simulation.particle_damping",
        value: |s| s.particle_damping,
        range: |_| Range::closed(0.0, 0.25),
        allowed: "[0, 0.25] (0 disables the damping)",
    },
    RangeRule {
        key: "simulation.shifting_coefficient",
        value: |s| s.shifting_coefficient,
        range: |_| Range::closed(0.0, 0.2),
        allowed: "[0, 0.2] (0 disables shifting)",
    },
    RangeRule {
        key: "simulation.surface_vector_threshold",
        value: |s| s.surface_vector_threshold,
        range: |_| Range::open(0.0, 1.0),
        allowed: "(0, 1)",
    },
    // A flag as 0 or 1: only the classic model may turn it on.
    RangeRule {
        key: "simulation.mixed_source",
        value: |s| if s.mixed_source { 1.0 } else { 0.0 },
        range: |s| Range::closed(0.0, if s.model == Model::Classic { 1.0 } else { 0.0 }),
        allowed: "false unless simulation.model = \"classic\" (the stabilised model has its own \
                  rate source)",
    },
    RangeRule {
        key: "simulation.max_substeps",
        value: |s| s.max_substeps as f64,
        range: |_| Range::closed(1.0, 64.0),
        allowed: "1 ..= 64",
    },
    RangeRule {
        key: "simulation.ppe_tolerance",
        value: |s| s.ppe_tolerance,
        range: |_| Range::closed(1e-14, 0.1),
        allowed: "[1e-14, 0.1]",
    },
    RangeRule {
        key: "simulation.ppe_max_iterations",
        value: |s| s.ppe_max_iterations as f64,
        range: |_| Range::closed(1.0, 100_000.0),
        allowed: "1 ..= 100000",
    },
    RangeRule {
        key: "simulation.checkpoint_every",
        value: |s| s.checkpoint_every as f64,
        range: |_| Range::at_least(1.0),
        allowed: "≥ 1 step",
    },
    RangeRule {
        key: "simulation.max_particles",
        value: |s| s.max_particles as f64,
        range: |_| Range::at_least(1.0),
        allowed: "≥ 1",
    },
];

impl Scene {
    /// Checks every range, the geometry against the spacing, the walls and the guards.
    ///
    /// # Errors
    /// The first problem found.
    pub fn validate(&self) -> Result<(), SceneError> {
        let s = &self.simulation;
        for rule in &SIMULATION_RANGES {
            check(rule.key, (rule.value)(s), (rule.range)(s), rule.allowed)?;
        }
        validate_layers(s)?;
        self.check_particle_budget()?;
        let l0 = s.spacing;
        let diffusion = s.kinematic_viscosity * s.dt / (l0 * l0);
        if diffusion > DIFFUSION_LIMIT {
            return Err(SceneError::TimeStepBeyondGuard {
                number: "diffusion",
                value: diffusion,
                limit: DIFFUSION_LIMIT,
                max_dt: DIFFUSION_LIMIT * l0 * l0 / s.kinematic_viscosity,
            });
        }
        let speed = match &self.setup {
            Setup::DamBreak(d) => validate_dam_break(d, s)?,
            Setup::Hydrostatic(h) => validate_hydrostatic(h, s)?,
            Setup::Surging(w) => validate_surging(w, s)?,
            Setup::Wavemaker(w) => validate_wavemaker(w, s)?,
            Setup::Ripple(r) => validate_ripple(r, s)?,
        };
        // The setups return a lower bound of the peak speed: the run-time guard checks the
        // real one.
        let courant = speed * s.dt / l0;
        if courant > s.courant_limit {
            return Err(SceneError::TimeStepBeyondGuard {
                number: "Courant",
                value: courant,
                limit: s.courant_limit,
                max_dt: s.courant_limit * l0 / speed,
            });
        }
        Ok(())
    }
}

impl Scene {
    /// [`SceneError::TooManyParticles`] if the lattice of the scene's bounding box (walls and
    /// dummy layers included) holds more sites than `simulation.max_particles`: checked before
    /// the geometry is filled, so that a spacing far too fine is refused without allocating.
    fn check_particle_budget(&self) -> Result<(), SceneError> {
        let s = &self.simulation;
        let walls = (s.wall_layers + s.dummy_layers) as f64 * s.spacing;
        let height = match &self.setup {
            Setup::DamBreak(d) => d.wall_height,
            Setup::Hydrostatic(h) => h.wall_height,
            Setup::Surging(w) => w.wall_height,
            Setup::Wavemaker(w) => w.wall_height,
            Setup::Ripple(r) => r.depth.max(r.obstacle_height),
        };
        let estimate = (self.length_x() + 2.0 * walls) * (height + walls) / (s.spacing * s.spacing);
        // `is_finite` first: a NaN estimate compares false with everything.
        if !estimate.is_finite() || estimate > s.max_particles as f64 {
            return Err(SceneError::TooManyParticles { estimate, limit: s.max_particles });
        }
        Ok(())
    }
}

/// Wall layers deep enough for the pressure gradient, and walls thick enough to complete the
/// PND of the wall particles.
fn validate_layers(s: &SimulationParams) -> Result<(), SceneError> {
    let min_wall = s.re_pnd.floor() as usize;
    if s.wall_layers < min_wall || s.wall_layers > 6 {
        return Err(SceneError::OpenWalls {
            key: "simulation.wall_layers",
            reason: format!(
                "{} wall layers: the pressure gradient of water next to a wall reaches \
                 {} layers deep, allowed {min_wall} ..= 6",
                s.wall_layers, min_wall
            ),
        });
    }
    let total_needed = (s.re_laplacian.ceil() as usize).max(s.wall_layers + min_wall);
    if s.wall_layers + s.dummy_layers < total_needed || s.dummy_layers > 6 {
        return Err(SceneError::OpenWalls {
            key: "simulation.dummy_layers",
            reason: format!(
                "walls of {} + {} layers leave the PND of wall particles incomplete: \
                 wall_layers + dummy_layers must be ≥ {total_needed} (dummy_layers ≤ 6)",
                s.wall_layers, s.dummy_layers
            ),
        });
    }
    Ok(())
}

/// Walls at least `water` high; `key` names the wall height.
fn walls_hold(key: &'static str, wall_height: f64, water: f64, what: &str) -> Result<(), SceneError> {
    if wall_height < water {
        return Err(SceneError::OpenWalls {
            key,
            reason: format!("{wall_height} m is below the {what} ({water} m)"),
        });
    }
    Ok(())
}

/// Returns Ritter's dam-break front speed `2√(gH)`, which bounds the flow.
fn validate_dam_break(d: &DamBreakSetup, s: &SimulationParams) -> Result<f64, SceneError> {
    let l0 = s.spacing;
    fills("dam_break.a", d.a, l0)?;
    fills("dam_break.height", d.height, l0)?;
    fills("dam_break.tank_length", d.tank_length, l0)?;
    if d.tank_length <= d.a {
        return Err(SceneError::OpenWalls {
            key: "dam_break.tank_length",
            reason: format!("{} m must be longer than the column a = {} m", d.tank_length, d.a),
        });
    }
    walls_hold("dam_break.wall_height", d.wall_height, d.height, "water column")?;
    Ok(2.0 * (s.gravity * d.height).sqrt())
}

/// Still water: returns the speed a particle gains falling one spacing.
fn validate_hydrostatic(h: &HydrostaticSetup, s: &SimulationParams) -> Result<f64, SceneError> {
    let l0 = s.spacing;
    fills("hydrostatic.width", h.width, l0)?;
    fills("hydrostatic.depth", h.depth, l0)?;
    walls_hold("hydrostatic.wall_height", h.wall_height, h.depth, "water")?;
    Ok((2.0 * s.gravity * l0).sqrt())
}

/// Returns the peak piston speed over the shortest knot interval (smoothstep slope 1.5).
fn validate_surging(w: &SurgingSetup, s: &SimulationParams) -> Result<f64, SceneError> {
    let l0 = s.spacing;
    fills("surging.tank_length", w.tank_length, l0)?;
    fills("surging.depth", w.depth, l0)?;
    walls_hold("surging.wall_height", w.wall_height, w.depth, "water")?;
    let stroke = Range::closed(0.0, w.tank_length / 4.0);
    check("surging.stroke", w.stroke, stroke, "[0, tank_length / 4] m")?;
    check("surging.stroke_period", w.stroke_period, Range::above(10.0 * s.dt), "> 10 simulation.dt")?;
    keeps_water_in_tank(w, s.gravity)?;
    Ok(1.5 * 2.0 * w.stroke / (0.75 * w.stroke_period))
}

/// The surging piston's waves stay inside the tank: `wall_height ≥ depth + 2 η`, with `η` the
/// shallow-water wave `U h / √(g h)` of the piston's mean speed `U = 2 stroke / (0.75 period)`
/// over the shortest knot interval (a full swing from `−stroke` to `+stroke`), doubled where
/// it reflects from the far wall. An estimate, not a bound: the run-time guard still stops a
/// run whose water leaves the tank; this refuses, before any simulation, the scenes that
/// certainly would (measured: 0.30 m over 0.8 s in the paper-sized tank threw water over a
/// 0.5 m wall; SPEC §7).
fn keeps_water_in_tank(w: &SurgingSetup, gravity: f64) -> Result<(), SceneError> {
    if gravity <= 0.0 || w.stroke == 0.0 {
        return Ok(());
    }
    let celerity = (gravity * w.depth).sqrt();
    let crest_per_stroke = 2.0 / (0.75 * w.stroke_period) * w.depth / celerity;
    let runup = 2.0 * crest_per_stroke * w.stroke;
    if w.depth + runup > w.wall_height {
        let largest = (w.wall_height - w.depth) / (2.0 * crest_per_stroke);
        return Err(SceneError::OutOfRange(RangeError::new(
            "surging.stroke",
            w.stroke,
            format!(
                "[0, {largest:.4}] m for stroke_period = {} s and wall_height = {} m: the piston's \
                 waves would run up the far wall to about {:.3} m (depth + 2 U h / √(g h), U the mean \
                 piston speed) and leave the tank; raise surging.wall_height or surging.stroke_period",
                w.stroke_period,
                w.wall_height,
                w.depth + runup
            ),
        )));
    }
    Ok(())
}

/// Validates a `[wavemaker]` table; returns the peak piston speed `π S / period` for the
/// up-front Courant check.
fn validate_wavemaker(w: &WavemakerSetup, s: &SimulationParams) -> Result<f64, SceneError> {
    let (l0, g) = (s.spacing, s.gravity);
    fills("wavemaker.tank_length", w.tank_length, l0)?;
    fills("wavemaker.depth", w.depth, l0)?;
    walls_hold("wavemaker.wall_height", w.wall_height, w.depth, "water")?;
    check(
        "wavemaker.stroke",
        w.stroke,
        Range::above_up_to(0.0, w.tank_length / 4.0),
        "(0, tank_length / 4] m, the full (peak-to-peak) stroke",
    )?;
    check("wavemaker.period", w.period, Range::above(20.0 * s.dt), "> 20 simulation.dt")?;
    check("wavemaker.ramp_periods", w.ramp_periods, Range::closed(0.0, 20.0), "[0, 20] periods")?;
    check("simulation.gravity", g, Range::above(0.0), "> 0 m/s² for a wavemaker (no gravity, no waves)")?;
    validate_linear_wave(w, g)?;
    // The peak piston speed (S/2) ω once the ramp is over: a lower bound, as for the other
    // setups (a ramp much shorter than a period adds its own term; the run-time guard checks
    // the real water speeds).
    Ok(std::f64::consts::PI * w.stroke / w.period)
}

/// The wavemaker's period gives a `k h` of linear theory, and Biesel's wave height for its
/// stroke does not break.
fn validate_linear_wave(w: &WavemakerSetup, g: f64) -> Result<(), SceneError> {
    use crate::validation::wavemaker::theory::{angular_frequency, biesel_height_ratio, wavenumber};
    let h = w.depth;
    let omega = std::f64::consts::TAU / w.period;
    let kh = wavenumber(omega, h, g) * h;
    let (kh_min, kh_max) = WAVEMAKER_KH_RANGE;
    if !(kh_min..=kh_max).contains(&kh) {
        // The periods of the kh bounds at this depth (ω falls with the period).
        let period_at = |kh: f64| std::f64::consts::TAU / angular_frequency(kh / h, h, g);
        return Err(SceneError::OutOfRange(RangeError::new(
            "wavemaker.period",
            w.period,
            format!(
                "[{:.4}, {:.4}] s: k·h = {kh:.4} must lie in [{kh_min}, {kh_max}] at depth {h} m \
                 (linear dispersion ω² = g k tanh(kh))",
                period_at(kh_max),
                period_at(kh_min)
            ),
        )));
    }
    let wavelength = std::f64::consts::TAU * h / kh;
    let ratio = biesel_height_ratio(kh);
    let height = ratio * w.stroke;
    if height / wavelength > WAVEMAKER_MAX_STEEPNESS {
        let largest = WAVEMAKER_MAX_STEEPNESS * wavelength / ratio;
        return Err(SceneError::OutOfRange(RangeError::new(
            "wavemaker.stroke",
            w.stroke,
            format!(
                "(0, {largest:.4}] m: Biesel's wave height H = {height:.4} m gives the steepness \
                 H/L = {:.3} with L = {wavelength:.4} m, beyond {WAVEMAKER_MAX_STEEPNESS} (the wave breaks)",
                height / wavelength
            ),
        )));
    }
    Ok(())
}

/// Returns the inflow speed.
fn validate_ripple(r: &RippleSetup, s: &SimulationParams) -> Result<f64, SceneError> {
    let l0 = s.spacing;
    fills("ripple.depth", r.depth, l0)?;
    check("ripple.channel_length", r.channel_length, Range::at_least(16.0 * l0), "≥ 16 simulation.spacing")?;
    fills("ripple.channel_length", r.channel_length, l0)?;
    check("ripple.inflow_speed", r.inflow_speed, Range::above_up_to(0.0, 10.0), "(0, 10] m/s")?;
    check("ripple.obstacle_height", r.obstacle_height, Range::from_below(0.0, r.depth), "[0, depth) m")?;
    check_that(
        "ripple.obstacle_width",
        r.obstacle_width,
        r.obstacle_width == 0.0 || r.obstacle_width >= 2.0 * l0,
        "0 or ≥ 2 simulation.spacing",
    )?;
    let margin = INFLOW_BUFFER_COLUMNS as f64 * l0;
    check_that(
        "ripple.obstacle_x",
        r.obstacle_x,
        r.obstacle_x - r.obstacle_width / 2.0 >= margin
            && r.obstacle_x + r.obstacle_width / 2.0 <= r.channel_length - margin,
        "inside the channel, clear of the inflow buffer and the outlet",
    )?;
    Ok(r.inflow_speed)
}

/// [`SceneError::OutOfRange`] unless `value` lies in `range`.
fn check(key: &'static str, value: f64, range: Range, allowed: &str) -> Result<(), SceneError> {
    check_that(key, value, range.contains(value), allowed)
}

/// [`SceneError::OutOfRange`] unless `ok` holds and `value` is finite: for the conditions
/// that are not one range.
fn check_that(key: &'static str, value: f64, ok: bool, allowed: &str) -> Result<(), SceneError> {
    Ok(RangeError::check(key, value, ok, allowed)?)
}

/// [`SceneError::SpacingDoesNotFill`] unless `length` is a whole number of spacings, at
/// least [`MIN_PARTICLES_ACROSS`].
fn fills(key: &'static str, length: f64, spacing: f64) -> Result<(), SceneError> {
    let n = length / spacing;
    if !n.is_finite() || n < MIN_PARTICLES_ACROSS - FILL_TOLERANCE || (n - n.round()).abs() > FILL_TOLERANCE {
        return Err(SceneError::SpacingDoesNotFill { key, length, spacing });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_keep_their_ends() {
        assert!(Range::closed(0.0, 1.0).contains(0.0) && Range::closed(0.0, 1.0).contains(1.0));
        assert!(!Range::open(0.0, 1.0).contains(0.0) && !Range::open(0.0, 1.0).contains(1.0));
        assert!(!Range::above_up_to(0.0, 1.0).contains(0.0) && Range::above_up_to(0.0, 1.0).contains(1.0));
        assert!(Range::from_below(0.0, 1.0).contains(0.0) && !Range::from_below(0.0, 1.0).contains(1.0));
        assert!(Range::at_least(1.0).contains(1e300) && !Range::above(1.0).contains(1.0));
        assert!(!Range::at_least(0.0).contains(f64::INFINITY) && !Range::at_least(0.0).contains(f64::NAN));
    }

    #[test]
    fn every_simulation_key_has_one_rule() {
        let mut keys: Vec<_> = SIMULATION_RANGES.iter().map(|r| r.key).collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), SIMULATION_RANGES.len());
        assert!(keys.iter().all(|k| k.starts_with("simulation.")));
    }
}
