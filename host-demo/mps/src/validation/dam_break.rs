//! The dam break: the surge front against Koshizuka & Oka's MPS curve, against Martin & Moyce
//! after a fitted time shift, and the late front speed (SPEC §2 "Dam-break comparison").

use std::ops::RangeInclusive;

use crate::guards::SimError;
use crate::scene::{Scene, SceneError, Setup};
use crate::solver::Simulation;

use super::reference_data::{interpolate, series};

/// Window of `T` over which the front is compared with Koshizuka & Oka's MPS curve (SPEC §2).
pub const MPS_WINDOW: RangeInclusive<f64> = 0.4..=2.9;

/// Window of the experiment's `T` over which the front is compared with Martin & Moyce.
pub const EXPERIMENT_WINDOW: RangeInclusive<f64> = 0.8..=2.8;

/// Range of the time shift ΔT fitted against Martin & Moyce (SPEC §2): their records have
/// no true zero and their gate lags, so the experiment may run up to 0.3 behind.
pub const SHIFT_RANGE: RangeInclusive<f64> = 0.0..=0.3;

/// Grid step of the ΔT fit: finer than the front's own resolution (a frame of the small dam
/// break is 0.02 in `T`), so the grid does not limit the fit.
pub const SHIFT_STEP: f64 = 0.005;

/// Window of `T` of the late front speed: past the collapse, where the front runs at about
/// a constant speed, and before the far wall (T ≈ 3 in the K&O tank).
pub const SPEED_WINDOW: RangeInclusive<f64> = 1.5..=2.8;

/// How far a simulated curve lies from a reference one, from [`deviation`] or
/// [`fit_time_shift`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviation {
    /// The time shift ΔT: the reference at `T` was compared with the simulation at `T − ΔT`
    /// (the simulation drawn at `T + ΔT`).
    pub shift: f64,
    /// Largest `|Z_sim/Z_ref − 1|` over the compared points.
    pub max: f64,
    /// Mean signed `Z_sim/Z_ref − 1` (positive: the simulation leads).
    pub mean: f64,
    /// Reference points compared.
    pub points: usize,
    /// Reference points in the window; those the simulation does not cover at `T − ΔT` are
    /// not compared, so `points < window_points` says the comparison is partial.
    pub window_points: usize,
}

/// Relative deviation of `sim` from `reference` at the reference points with `T` in `window`,
/// the reference at `T` against the simulation at `T − shift` (linear interpolation). Points
/// where the simulation has no data are skipped, never extrapolated; None if none is left.
/// Comparing at the reference's own points means a reference is never extrapolated either:
/// only the part of the window where it has data counts.
#[must_use]
pub fn deviation(
    sim: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: RangeInclusive<f64>,
    shift: f64,
) -> Option<Deviation> {
    let (mut max, mut sum, mut points, mut window_points) = (0.0f64, 0.0, 0usize, 0usize);
    for &(t, z) in reference.iter().filter(|(t, _)| window.contains(t)) {
        window_points += 1;
        if let Some(zs) = interpolate(sim, t - shift) {
            let e = zs / z - 1.0;
            max = max.max(e.abs());
            sum += e;
            points += 1;
        }
    }
    (points > 0).then(|| Deviation { shift, max, mean: sum / points as f64, points, window_points })
}

/// Fits one time shift ΔT in `shifts` on a grid of `step`: the ΔT that minimises the largest
/// relative deviation [`deviation`] over `window` (the first such ΔT on ties). Only shifts at
/// which the simulation covers as many reference points as the best-covered shift take part,
/// so that no shift wins by moving a bad point out of the data. None if no shift compares
/// anything (or `step` is not positive).
#[must_use]
pub fn fit_time_shift(
    sim: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: RangeInclusive<f64>,
    shifts: RangeInclusive<f64>,
    step: f64,
) -> Option<Deviation> {
    if !step.is_finite() || step <= 0.0 || shifts.is_empty() {
        return None;
    }
    // Shifts from an integer index, so the grid has no accumulated rounding and ends on
    // the range's upper bound when the range is a whole number of steps.
    let n = ((shifts.end() - shifts.start()) / step + 1e-9).floor() as usize;
    let fits: Vec<Deviation> = (0..=n)
        .filter_map(|k| deviation(sim, reference, window.clone(), shifts.start() + k as f64 * step))
        .collect();
    let covered = fits.iter().map(|d| d.points).max()?;
    fits.into_iter().filter(|d| d.points == covered).reduce(|best, d| if d.max < best.max { d } else { best })
}

/// Late front speed dZ/dT: the least-squares slope of the points with `T` in `window` (only
/// those; nothing is extrapolated to the window's ends). None with fewer than two points or
/// all at one `T`.
#[must_use]
pub fn front_speed(points: &[(f64, f64)], window: RangeInclusive<f64>) -> Option<f64> {
    let inside: Vec<(f64, f64)> = points.iter().copied().filter(|(t, _)| window.contains(t)).collect();
    if inside.len() < 2 {
        return None;
    }
    let n = inside.len() as f64;
    let mean_t = inside.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_z = inside.iter().map(|p| p.1).sum::<f64>() / n;
    let stt: f64 = inside.iter().map(|p| (p.0 - mean_t).powi(2)).sum();
    let stz: f64 = inside.iter().map(|p| (p.0 - mean_t) * (p.1 - mean_z)).sum();
    (stt > 0.0).then(|| stz / stt)
}

/// Outcome of a dam-break run.
#[derive(Debug, Clone, PartialEq)]
pub struct DamBreakResult {
    /// Column width `a`, m.
    pub a: f64,
    /// Surge front `(T, Z)` at every stored frame.
    pub front: Vec<(f64, f64)>,
    /// `(T, E/E0)`: water energy (kinetic + potential) relative to the start.
    pub energy: Vec<(f64, f64)>,
    /// Against Koshizuka & Oka's own MPS curve (`ko1996_mps`), no time shift, over
    /// [`MPS_WINDOW`]; None if the run covers none of it.
    pub vs_mps: Option<Deviation>,
    /// Against Martin & Moyce (`mm1952_a2.25in`, a = 2.25 in) after the fitted time shift
    /// ([`fit_time_shift`] over [`EXPERIMENT_WINDOW`], ΔT in [`SHIFT_RANGE`] by
    /// [`SHIFT_STEP`]); `Deviation::shift` is ΔT.
    pub vs_experiment: Option<Deviation>,
    /// Against Martin & Moyce without a shift, over [`EXPERIMENT_WINDOW`]: the absolute-time
    /// lead, which earlier figures in `docs/mps.md` quote.
    pub vs_experiment_unshifted: Option<Deviation>,
    /// Simulated late front speed dZ/dT over [`SPEED_WINDOW`] ([`front_speed`]); None if the
    /// run did not get through the window.
    pub front_speed: Option<f64>,
    /// Martin & Moyce's front speed over [`SPEED_WINDOW`] of their `T`.
    pub experiment_front_speed: Option<f64>,
    /// `front_speed / experiment_front_speed − 1`.
    pub front_speed_error: Option<f64>,
    /// Nominal Courant number `2√(g·2a) Δt / l0`.
    pub nominal_courant: f64,
    /// Largest Courant number seen.
    pub max_courant: f64,
    /// Times the collision model fired.
    pub collisions: u64,
    /// Water particles found outside the walls (summed over steps).
    pub escapes: u64,
    /// The error that stopped the run early, if any (stability study).
    pub stopped: Option<String>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Surge front of one frame: the largest x of its surface particles (splash droplets ahead of
/// the front are not the front) plus half a spacing, since a particle stands for the square
/// around it (so the front starts at exactly `Z = 1`), m.
#[must_use]
pub fn front_position(frame: &waveslice_frames::SurfaceFrame, spacing: f64) -> f64 {
    frame.surface.iter().fold(0.0, |m: f64, p| m.max(p[0])) + 0.5 * spacing
}

/// Runs a dam-break scene and measures the front and the energy. With `keep_going` a guard
/// that fires ends the run early and is recorded in [`DamBreakResult::stopped`] instead of
/// being returned (for the stability study).
///
/// # Errors
/// A guard of the simulation (when `keep_going` is false).
pub fn dam_break(scene: &Scene, keep_going: bool) -> Result<DamBreakResult, SimError> {
    let Setup::DamBreak(setup) = &scene.setup else {
        return Err(SimError::Scene(SceneError::Setup { origin: scene.origin.clone(), found: 0 }));
    };
    let p = &scene.simulation;
    let a = setup.a;
    let height = setup.height;
    let t_scale = (2.0 * p.gravity / a).sqrt();
    let started = std::time::Instant::now();
    let mut sim = Simulation::new(scene);
    let e0 = {
        let (k, u) = sim.energy();
        k + u
    };
    let mut front = vec![(0.0, front_position(&sim.frame(), p.spacing) / a)];
    let mut energy = vec![(0.0, 1.0)];
    let mut stopped = None;
    for step in 1..=p.steps {
        if let Err(e) = sim.step() {
            if keep_going {
                stopped = Some(e.to_string());
                break;
            }
            return Err(e);
        }
        if step % p.stride == 0 {
            let t = sim.time() * t_scale;
            front.push((t, front_position(&sim.frame(), p.spacing) / a));
            let (k, u) = sim.energy();
            energy.push((t, (k + u) / e0));
        }
    }
    let experiment = series("mm1952_a2.25in");
    // A run that stopped inside the speed window would give the slope of its last few frames,
    // not the late front speed: only a run through the whole window has one.
    let through_window = front.last().is_some_and(|p| p.0 >= *SPEED_WINDOW.end());
    let front_speed_sim = front_speed(&front, SPEED_WINDOW).filter(|_| through_window);
    let experiment_front_speed = front_speed(&experiment, SPEED_WINDOW);
    Ok(DamBreakResult {
        a,
        vs_mps: deviation(&front, &series("ko1996_mps"), MPS_WINDOW, 0.0),
        vs_experiment: fit_time_shift(&front, &experiment, EXPERIMENT_WINDOW, SHIFT_RANGE, SHIFT_STEP),
        vs_experiment_unshifted: deviation(&front, &experiment, EXPERIMENT_WINDOW, 0.0),
        front_speed: front_speed_sim,
        experiment_front_speed,
        front_speed_error: front_speed_sim.zip(experiment_front_speed).map(|(s, e)| s / e - 1.0),
        front,
        energy,
        nominal_courant: 2.0 * (p.gravity * height).sqrt() * p.dt / p.spacing,
        max_courant: sim.counters.max_courant,
        collisions: sim.counters.collisions,
        escapes: sim.counters.escapes,
        stopped,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth, accelerating front like the dam break's, `Z(T)`.
    fn curve(t: f64) -> f64 {
        1.0 + 0.2 * t + 0.3 * t * t
    }

    /// `(T, curve(T + lead))` every 0.01 from 0 to `end`: a simulation that runs `lead` ahead.
    fn simulated(lead: f64, end: f64) -> Vec<(f64, f64)> {
        let n = (end / 0.01).round() as usize;
        (0..=n).map(|k| k as f64 * 0.01).map(|t| (t, curve(t + lead))).collect()
    }

    /// Reference points at `ts`.
    fn reference(ts: &[f64]) -> Vec<(f64, f64)> {
        ts.iter().map(|&t| (t, curve(t))).collect()
    }

    #[test]
    fn fit_time_shift_recovers_a_known_shift() {
        let r = reference(&[0.83, 1.22, 1.6, 2.0, 2.55]);
        for lead in [0.0, 0.137, 0.2, 0.3] {
            let sim = simulated(lead, 3.0);
            let fit = fit_time_shift(&sim, &r, 0.8..=2.8, 0.0..=0.3, 0.005).expect("fits");
            assert!((fit.shift - lead).abs() <= 0.005, "lead {lead}: fitted {}", fit.shift);
            assert_eq!((fit.points, fit.window_points), (5, 5));
            // Within the grid step, the deviation left is what half a step of time makes.
            assert!(fit.max < 0.005, "lead {lead}: {} left", fit.max);
        }
        // The unshifted comparison sees the lead: the fit is not trivially 0.
        let unshifted = deviation(&simulated(0.137, 3.0), &r, 0.8..=2.8, 0.0).expect("compares");
        assert!(unshifted.max > 0.03 && unshifted.mean > 0.0, "{unshifted:?}");
    }

    #[test]
    fn fit_time_shift_stays_in_its_range() {
        // A lead of 0.5 is outside [0, 0.3]: the fit stops at the bound, and says how far off
        // the curves remain.
        let r = reference(&[0.83, 1.22, 2.0, 2.55]);
        let fit = fit_time_shift(&simulated(0.5, 3.0), &r, 0.8..=2.8, 0.0..=0.3, 0.005).expect("fits");
        assert!((fit.shift - 0.3).abs() < 1e-12, "{fit:?}");
        assert!(fit.max > 0.03, "{fit:?}");
        assert_eq!(fit_time_shift(&simulated(0.0, 3.0), &r, 0.8..=2.8, 0.0..=0.3, 0.0), None);
    }

    #[test]
    fn deviation_skips_reference_points_the_simulation_does_not_cover() {
        // The simulation ends at T = 2; a reference point at 2.5 far off the curve must not
        // be compared against an extrapolated simulation.
        let sim = simulated(0.0, 2.0);
        let mut r = reference(&[0.5, 1.0, 1.5]);
        r.push((2.5, 100.0));
        let d = deviation(&sim, &r, 0.0..=10.0, 0.0).expect("compares");
        assert_eq!((d.points, d.window_points), (3, 4));
        assert!(d.max < 1e-3, "{d:?}");
        // Points outside the window do not count either, and nothing left is None.
        assert_eq!(deviation(&sim, &r, 0.6..=0.9, 0.0), None);
        assert_eq!(deviation(&sim, &r, 2.2..=3.0, 0.0), None);
    }

    #[test]
    fn fit_time_shift_does_not_win_by_dropping_a_point() {
        // The simulation starts at T = 1 and matches the reference unshifted, except that the
        // reference point at T = 1.05 is 20 % off. Shifts above 0.05 move that point out of the
        // simulation's data; such a fit would look better but compares less.
        let sim: Vec<(f64, f64)> = (100..=300).map(|k| k as f64 * 0.01).map(|t| (t, curve(t))).collect();
        let mut r = reference(&[1.05, 1.5, 2.0, 2.5]);
        r[0].1 *= 1.2;
        let fit = fit_time_shift(&sim, &r, 0.8..=2.8, 0.0..=0.3, 0.005).expect("fits");
        assert_eq!((fit.points, fit.window_points), (4, 4), "{fit:?}");
        assert!(fit.shift <= 0.05 + 1e-12, "{fit:?}");
    }

    #[test]
    fn front_speed_recovers_a_slope_inside_its_window_only() {
        // A line of slope 1.37 inside [1.5, 2.8], anything else outside it.
        let points: Vec<(f64, f64)> = (0..=300)
            .map(|k| k as f64 * 0.01)
            .map(|t| {
                let z = if (1.5..=2.8).contains(&t) { 0.2 + 1.37 * t } else { 50.0 - t * t };
                (t, z)
            })
            .collect();
        let slope = front_speed(&points, 1.5..=2.8).expect("enough points");
        assert!((slope - 1.37).abs() < 1e-9, "{slope}");
        // Two points give their secant; one point, or none, is no speed.
        assert!((front_speed(&[(2.0, 2.292), (2.5, 2.995)], 1.5..=2.8).expect("two") - 1.406).abs() < 1e-9);
        assert_eq!(front_speed(&[(2.0, 2.292), (3.0, 4.0)], 1.5..=2.8), None);
        assert_eq!(front_speed(&points, 3.5..=4.0), None);
        assert_eq!(front_speed(&[(2.0, 1.0), (2.0, 2.0)], 1.5..=2.8), None);
    }
}
