//! Moving boundaries: the piston of the surging tank and of the regular wavemaker, and the
//! inflow/outflow channel of the ripple scene.
//!
//! Fixed walls need no code here: they are wall and dummy particles that never move
//! (see [`super::particles::WallLayers`]).

use waveslice_core::rng::SplitMix64;

use super::particles::{Kind, Particles, lattice_centre};
use super::scene::INFLOW_BUFFER_COLUMNS;

/// The piston's stroke `S(t)` (displacement of the face from rest): the seeded smooth random
/// stroke of the surging tank ([`PistonStroke::new`]) or the regular sinusoidal stroke of a
/// wavemaker ([`PistonStroke::regular`]). Both move the same piston through
/// [`PistonStroke::advance`].
#[derive(Debug, Clone, PartialEq)]
pub struct PistonStroke {
    profile: Profile,
}

#[derive(Debug, Clone, PartialEq)]
enum Profile {
    /// Knots `(t_k, S_k)` joined by smoothsteps.
    Random { times: Vec<f64>, displacements: Vec<f64> },
    /// `X(t) = amplitude · r(t) · sin(ω t)`, `r` the ramp.
    Regular { amplitude: f64, omega: f64, ramp: f64 },
}

impl PistonStroke {
    /// The seeded smooth random stroke for `duration` seconds (knots generated to cover it).
    ///
    /// Knots `(t_k, S_k)`: `t_0 = 0, S_0 = 0`; intervals uniform in `[0.75, 1.25] · period`;
    /// displacements uniform in `[−amplitude, amplitude]`. Between knots
    /// `S = S_k + (S_{k+1} − S_k)(3s² − 2s³)`, `s = (t − t_k)/(t_{k+1} − t_k)`: continuous
    /// position and velocity, and the piston rests at every knot, so it moves "back and forth
    /// in a random manner" (the paper, §3.3) without jerks that would spray the water.
    #[must_use]
    pub fn new(amplitude: f64, period: f64, seed: u64, duration: f64) -> Self {
        let mut rng = SplitMix64::new(seed);
        let (mut times, mut displacements) = (vec![0.0], vec![0.0]);
        while *times.last().unwrap_or(&0.0) <= duration + period {
            let dt = period * (0.75 + 0.5 * rng.next_uniform());
            let s = amplitude * (2.0 * rng.next_uniform() - 1.0);
            times.push(times.last().unwrap_or(&0.0) + dt);
            displacements.push(s);
        }
        Self { profile: Profile::Random { times, displacements } }
    }

    /// The regular stroke of a piston wavemaker: `X(t) = (S/2) r(t) sin(ω t)`, `ω = 2π/period`,
    /// with `S` = `stroke` the full (peak-to-peak) stroke of Biesel's transfer function and
    /// the ramp `r(t) = 3s² − 2s³`, `s = t / (ramp_periods · period)` clamped to [0, 1]
    /// (`r = 1` throughout when `ramp_periods` is 0). Position and velocity start at 0 and
    /// are continuous, so the start does not shock the water.
    #[must_use]
    pub fn regular(stroke: f64, period: f64, ramp_periods: f64) -> Self {
        Self {
            profile: Profile::Regular {
                amplitude: 0.5 * stroke,
                omega: std::f64::consts::TAU / period,
                ramp: ramp_periods * period,
            },
        }
    }

    fn segment(times: &[f64], t: f64) -> (usize, f64, f64) {
        let k = times.partition_point(|&tk| tk <= t).saturating_sub(1);
        let k = k.min(times.len() - 2);
        let span = times[k + 1] - times[k];
        let s = ((t - times[k]) / span).clamp(0.0, 1.0);
        (k, s, span)
    }

    /// The ramp `r(t)` of a regular stroke and its time derivative.
    fn ramp(ramp: f64, t: f64) -> (f64, f64) {
        if ramp > 0.0 {
            let s = (t / ramp).clamp(0.0, 1.0);
            (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s) / ramp)
        } else {
            (1.0, 0.0)
        }
    }

    /// Displacement `S(t)`, m.
    #[must_use]
    pub fn displacement(&self, t: f64) -> f64 {
        match &self.profile {
            Profile::Random { times, displacements } => {
                let (k, s, _) = Self::segment(times, t);
                let (a, b) = (displacements[k], displacements[k + 1]);
                a + (b - a) * s * s * (3.0 - 2.0 * s)
            }
            Profile::Regular { amplitude, omega, ramp } => {
                amplitude * Self::ramp(*ramp, t).0 * (omega * t).sin()
            }
        }
    }

    /// Velocity `S'(t)`, m/s.
    #[must_use]
    pub fn velocity(&self, t: f64) -> f64 {
        match &self.profile {
            Profile::Random { times, displacements } => {
                let (k, s, span) = Self::segment(times, t);
                let (a, b) = (displacements[k], displacements[k + 1]);
                (b - a) * 6.0 * s * (1.0 - s) / span
            }
            Profile::Regular { amplitude, omega, ramp } => {
                let (r, dr) = Self::ramp(*ramp, t);
                amplitude * (dr * (omega * t).sin() + r * omega * (omega * t).cos())
            }
        }
    }

    /// Largest `|S|` over the whole stroke, m (half the full stroke of a regular one).
    #[must_use]
    pub fn max_excursion(&self) -> f64 {
        match &self.profile {
            Profile::Random { displacements, .. } => displacements.iter().fold(0.0, |m, d| m.max(d.abs())),
            Profile::Regular { amplitude, .. } => *amplitude,
        }
    }

    /// Moves the piston particles from time `t` to `t + dt`.
    pub fn advance(&self, particles: &mut Particles, t: f64, dt: f64) {
        let shift = self.displacement(t + dt) - self.displacement(t);
        let v = self.velocity(t + dt);
        for i in 0..particles.len() {
            if particles.kind[i].is_piston() {
                particles.position[i][0] += shift;
                particles.velocity[i] = [v, 0.0];
            }
        }
    }
}

/// Inflow and outflow of the ripple channel, with particle recycling
/// (after Shakibaeinia & Jin 2010, reference 31 of the paper).
///
/// The inlet is a buffer of [`INFLOW_BUFFER_COLUMNS`] lattice columns of [`Kind::Inflow`]
/// particles moving at the inflow speed; a buffer particle that passes the buffer's end
/// becomes water, and whenever the buffer has moved a full spacing a new column enters at
/// its back (skipping lattice cells still occupied). The outlet is a buffer of the same width
/// at the channel's end: water entering it becomes [`Kind::Outflow`] and moves at the same
/// speed, so outflow matches inflow where the levels match and the level regulates itself
/// (a free overfall would drain the channel). Particles passing the outlet, and water pushed
/// back into the inflow buffer, are removed; removed particles are the ones a new column
/// reuses (recycling), so the particle count only changes when inflow and outflow differ.
#[derive(Debug, Clone, PartialEq)]
pub struct InflowChannel {
    /// Inflow velocity, m/s.
    pub speed: f64,
    /// Spacing `l0`, m.
    pub spacing: f64,
    /// Rows of particles in an inflow column.
    pub rows: usize,
    /// Outlet position: fluid beyond it is removed, m.
    pub outlet_x: f64,
}

/// Where the inflow stands, saved in checkpoints.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InflowState {
    /// x of the rearmost buffer column, m.
    pub rear_x: f64,
    /// Removed particles waiting to be reused.
    pub reservoir: u64,
    /// Particles removed at the outlet so far.
    pub removed: u64,
    /// Particles added at the inlet so far.
    pub added: u64,
}

impl InflowChannel {
    /// The state at the start of a run (the buffer's rear column at `½ l0`).
    #[must_use]
    pub fn initial_state(&self) -> InflowState {
        InflowState { rear_x: 0.5 * self.spacing, ..InflowState::default() }
    }

    /// End of the inflow buffer, m.
    #[must_use]
    pub fn buffer_end(&self) -> f64 {
        INFLOW_BUFFER_COLUMNS as f64 * self.spacing
    }

    /// Moves the buffer one step, turns buffer particles past its end into water, removes
    /// water beyond the outlet and feeds new columns at the back of the buffer.
    pub fn advance(&self, particles: &mut Particles, state: &mut InflowState, dt: f64) {
        let shift = self.speed * dt;
        let end = self.buffer_end();
        let outlet_start = self.outlet_x - end;
        for i in 0..particles.len() {
            let kind = particles.kind[i];
            if matches!(kind, Kind::Inflow | Kind::Outflow) {
                particles.position[i][0] += shift;
                particles.velocity[i] = [self.speed, 0.0];
            }
            let x = particles.position[i][0];
            if kind == Kind::Inflow && x >= end {
                particles.kind[i] = Kind::Water;
            } else if kind == Kind::Water && x >= outlet_start {
                particles.kind[i] = Kind::Outflow;
                particles.velocity[i] = [self.speed, 0.0];
            }
        }
        // Remove from the back so the remaining indices stay valid and the result is fixed.
        for i in (0..particles.len()).rev() {
            let (kind, x) = (particles.kind[i], particles.position[i][0]);
            let through_outlet = kind.is_fluid() && x > self.outlet_x;
            let pushed_back = kind == Kind::Water && x < end - self.spacing;
            if through_outlet || pushed_back {
                particles.swap_remove(i);
                state.reservoir += 1;
                state.removed += 1;
            }
        }
        state.rear_x += shift;
        while state.rear_x >= 1.5 * self.spacing {
            state.rear_x -= self.spacing;
            let near = |p: [f64; 2], q: [f64; 2]| {
                (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) < 0.25 * self.spacing * self.spacing
            };
            for j in 0..self.rows {
                let cell = [state.rear_x, lattice_centre(j as i64, self.spacing)];
                let occupied = (0..particles.len())
                    .any(|i| particles.kind[i].is_fluid() && near(particles.position[i], cell));
                if occupied {
                    continue;
                }
                particles.push(Kind::Inflow, cell, [self.speed, 0.0]);
                if state.reservoir > 0 {
                    state.reservoir -= 1;
                } else {
                    state.added += 1;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stroke_is_smooth_bounded_and_seeded() {
        let a = PistonStroke::new(0.05, 1.0, 7, 20.0);
        let b = PistonStroke::new(0.05, 1.0, 7, 20.0);
        assert_eq!(a, b);
        assert_ne!(a, PistonStroke::new(0.05, 1.0, 8, 20.0));
        assert_eq!(a.displacement(0.0), 0.0);
        assert!(a.max_excursion() <= 0.05);
        // Velocity is the derivative of displacement (central difference).
        for k in 1..2000 {
            let t = f64::from(k) * 0.01;
            let h = 1e-6;
            let fd = (a.displacement(t + h) - a.displacement(t - h)) / (2.0 * h);
            assert!((fd - a.velocity(t)).abs() < 1e-6, "t = {t}");
            assert!(a.velocity(t).abs() <= 1.5 * 0.1 / 0.75 + 1e-12);
        }
    }

    #[test]
    fn regular_stroke_ramps_up_to_the_sine() {
        // S = 4 cm, T = 1 s, ramp over 2 periods.
        let p = PistonStroke::regular(0.04, 1.0, 2.0);
        assert_eq!(p.displacement(0.0), 0.0);
        assert_eq!(p.velocity(0.0), 0.0);
        assert_eq!(p.max_excursion(), 0.02);
        for k in 0..6000 {
            let t = f64::from(k) * 0.001;
            let h = 1e-6;
            let fd = (p.displacement(t + h) - p.displacement(t - h)) / (2.0 * h);
            assert!((fd - p.velocity(t)).abs() < 1e-7, "t = {t}");
            assert!(p.displacement(t).abs() <= 0.02);
            if t >= 2.0 {
                // Past the ramp: exactly (S/2) sin(ωt), peak speed π S / T.
                let tau = std::f64::consts::TAU;
                assert!((p.displacement(t) - 0.02 * (tau * t).sin()).abs() < 1e-15);
                assert!(p.velocity(t).abs() <= std::f64::consts::PI * 0.04 + 1e-12);
            }
        }
        // Without a ramp the sine starts at once.
        let sudden = PistonStroke::regular(0.04, 1.0, 0.0);
        assert!((sudden.displacement(0.25) - 0.02).abs() < 1e-15);
    }
}
