//! Artificial splashes (paper §5, SPEC §7): particles spawned in a ball around the real splash
//! particles of each slice, with a random position, velocity and lifetime, then moving
//! ballistically under gravity until their lifetime is over.
//!
//! # Units and formats
//!
//! Everything is in the blob's units, integers only:
//!
//! - positions in height quanta (`i32`): x from the domain start and y from the rest level,
//!   like [`SplashParticle`](crate::blob::SplashParticle); z from the centre of the parent's
//!   real slice k, whose z is `(k + ½) · Lz / K` (the store keeps k, so no float is needed);
//! - velocities in height quanta per second (`i32`), gravity in quanta per second² (`u32`);
//! - ages, lifetimes and time steps in seconds as [`U16F16`] (resolution 2^−16 s ≈ 15 µs,
//!   up to 65 535 s).
//!
//! # Motion and its bounds
//!
//! A particle stores where and how fast it was spawned; its position at age t is the closed
//! form `p = p0 + v t − g t²/2` (g on y only), evaluated in one `i128` expression at scale
//! 2^33 and rounded once to the nearest quantum (ties up), so it is within ½ quantum of the
//! exact value at that Q16.16 age, and never accumulates step errors. The terms are below
//! `2^31 · 2^32 · 2^17 = 2^80` and `2^32 · 2^64 = 2^96`, far inside `i128`; the result
//! saturates to `i32`. Spawn offsets (at most [`MAX_SPLASH_RADIUS`]) and velocity jitter (at
//! most [`MAX_SPLASH_JITTER`]) are added with saturation, ages grow with saturation: no input
//! can overflow or panic.
//!
//! # Determinism
//!
//! The draws for a real particle come from a [`SplitMix64`] keyed by (seed, spawn tick, slice,
//! index of the particle within its slice), through `rand_core`'s [`Rng`]: what a real
//! particle spawns depends on nothing else, not on the other particles, the other frames, the
//! store's capacity or how many threads a host uses.
//!
//! # When the store is full
//!
//! The particles live in a [`heapless::Vec`] of capacity `CAP`. A spawn that finds it full is
//! dropped and counted ([`ArtificialSplashes::dropped`]); the live ones are kept to the end of
//! their lifetimes. Dropping the newest rather than replacing the oldest keeps every particle's
//! path continuous from spawn to expiry (nothing vanishes mid-flight), and which particle is
//! dropped is still deterministic (the spawn order).

use fixed::types::U16F16;
use heapless::Vec;
use rand_core::Rng;

use crate::error::{Found, SplashError};
use crate::limits::{MAX_SPLASH_JITTER, MAX_SPLASH_RADIUS, SPLASH_JITTER_RANGE, SPLASH_RADIUS_RANGE};
use crate::rng::SplitMix64;
use crate::surge::{PlacedSplash, Surge};

/// Tries at drawing a point of the cube that lies in the ball before the spawn falls back to
/// the real particle's own position: a try fails with probability `1 − π/6 ≈ 0.48`, so eight
/// fail together with probability 0.003, and the loop is bounded.
const BALL_TRIES: u32 = 8;

/// How artificial splashes spawn, in the blob's units (see the [module](self) docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplashSettings {
    /// Artificial particles each real one spawns per [`ArtificialSplashes::spawn`] (0: none).
    pub per_spawn: u8,
    /// Radius of the spawning ball around the real particle, height quanta
    /// (0..=[`MAX_SPLASH_RADIUS`]).
    pub radius: u32,
    /// Largest velocity perturbation per axis, height quanta per second
    /// (0..=[`MAX_SPLASH_JITTER`]). x and y perturb the real velocity; z (the real particle
    /// has none) is the jitter alone.
    pub velocity_jitter: u32,
    /// Longest lifetime, s, more than 0; each particle draws its own uniformly in
    /// `[lifetime/2, lifetime]` (to the Q16.16 step).
    pub lifetime: U16F16,
    /// Downward acceleration, height quanta per second² (9.81 m/s² / height_quantum).
    pub gravity: u32,
    /// Seed of the generators.
    pub seed: u64,
}

impl SplashSettings {
    /// `Ok` if every setting is in range.
    pub fn validate(&self) -> Result<(), SplashError> {
        if self.radius > MAX_SPLASH_RADIUS {
            return Err(SplashError::OutOfRange {
                field: "radius",
                found: Found::Int(self.radius as i64),
                allowed: SPLASH_RADIUS_RANGE,
            });
        }
        if self.velocity_jitter > MAX_SPLASH_JITTER {
            return Err(SplashError::OutOfRange {
                field: "velocity_jitter",
                found: Found::Int(self.velocity_jitter as i64),
                allowed: SPLASH_JITTER_RANGE,
            });
        }
        if self.lifetime == U16F16::ZERO {
            return Err(SplashError::OutOfRange {
                field: "lifetime",
                found: Found::Int(0),
                allowed: "more than 0 s (Q16.16)",
            });
        }
        Ok(())
    }
}

/// One artificial splash particle: where, how fast and when it was spawned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArtificialSplash {
    /// The parent's real slice k (z origin `(k + ½) · Lz / K`).
    pub slice: u16,
    /// Spawn position, height quanta: x from the domain start, y from the rest level, z from
    /// the slice's centre.
    pub origin: [i32; 3],
    /// Velocity at spawn, height quanta per second.
    pub velocity: [i32; 3],
    /// Seconds since spawn.
    pub age: U16F16,
    /// Seconds it lives: it is removed once `age >= lifetime`.
    pub lifetime: U16F16,
}

// The README's memory table quotes this size: the store of capacity C takes 36 C bytes.
const _: () = assert!(core::mem::size_of::<ArtificialSplash>() == 36);

impl ArtificialSplash {
    /// Position now (x, y, z in height quanta, as [`origin`](Self::origin)) under `gravity`
    /// (quanta per second², along −y): the closed form within ½ quantum (module docs).
    #[must_use]
    pub fn position(&self, gravity: u32) -> [i32; 3] {
        let [x, y, z] = self.origin;
        let [vx, vy, vz] = self.velocity;
        let age = self.age.to_bits();
        [ballistic(x, vx, 0, age), ballistic(y, vy, gravity, age), ballistic(z, vz, 0, age)]
    }
}

/// `p0 + v t − g t²/2` at `t = age_q16 / 2^16` s, rounded to the nearest quantum (ties up) and
/// saturated to `i32`. At scale 2^33 the numerator is `v · t_q16 · 2^17 − g · t_q16²`.
fn ballistic(p0: i32, v: i32, g: u32, age_q16: u32) -> i32 {
    let t = age_q16 as i128;
    let numerator = v as i128 * t * (1 << 17) - g as i128 * t * t;
    let displacement = (numerator + (1 << 32)) >> 33;
    (p0 as i128 + displacement).clamp(i32::MIN as i128, i32::MAX as i128) as i32
}

/// What one [`ArtificialSplashes::spawn`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SpawnReport {
    /// Particles added.
    pub spawned: u32,
    /// Particles not added because the store was full.
    pub dropped: u32,
}

/// The live artificial splashes, at most `CAP` of them, and how they spawn.
#[derive(Debug, Clone)]
pub struct ArtificialSplashes<const CAP: usize> {
    settings: SplashSettings,
    live: Vec<ArtificialSplash, CAP>,
    dropped: u32,
}

impl<const CAP: usize> ArtificialSplashes<CAP> {
    /// An empty store; `CAP = 0` or settings out of range are errors.
    pub fn new(settings: SplashSettings) -> Result<Self, SplashError> {
        if CAP == 0 {
            return Err(SplashError::ZeroCapacity);
        }
        settings.validate()?;
        Ok(ArtificialSplashes { settings, live: Vec::new(), dropped: 0 })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &SplashSettings {
        &self.settings
    }

    /// The live particles, in spawn order.
    #[must_use]
    pub fn particles(&self) -> &[ArtificialSplash] {
        &self.live
    }

    /// Each live particle's slice and current position (height quanta, as
    /// [`ArtificialSplash::position`]).
    pub fn positions(&self) -> impl Iterator<Item = (u16, [i32; 3])> + '_ {
        let gravity = self.settings.gravity;
        self.live.iter().map(move |p| (p.slice, p.position(gravity)))
    }

    /// Spawns found the store full since it was built (saturating).
    #[must_use]
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Removes every live particle (the dropped count stays).
    pub fn clear(&mut self) {
        self.live.clear();
    }

    /// Ages every particle by `dt` and removes those whose lifetime is over; returns how many.
    pub fn advance(&mut self, dt: U16F16) -> u32 {
        let before = self.live.len();
        for p in self.live.iter_mut() {
            p.age = p.age.saturating_add(dt);
        }
        self.live.retain(|p| p.age < p.lifetime);
        (before - self.live.len()) as u32
    }

    /// Spawns [`per_spawn`](SplashSettings::per_spawn) particles, at age 0, around each real
    /// splash particle of `reals`, at spawn `tick` (a counter the caller advances between
    /// spawns, so that spawns of the same real particle at different times differ). A real
    /// particle's index is its place in the run of its slice, as
    /// [`Surge::slice_splashes`] yields them.
    pub fn spawn<I: IntoIterator<Item = PlacedSplash>>(&mut self, reals: I, tick: u32) -> SpawnReport {
        let mut report = SpawnReport::default();
        let mut previous_slice = None;
        let mut index = 0u32;
        for real in reals {
            index = if previous_slice == Some(real.slice) { index.saturating_add(1) } else { 0 };
            previous_slice = Some(real.slice);
            let mut rng = keyed_generator(self.settings.seed, tick, real.slice, index);
            for _ in 0..self.settings.per_spawn {
                let particle = self.draw(&mut rng, &real);
                if self.live.push(particle).is_ok() {
                    report.spawned += 1;
                } else {
                    report.dropped += 1;
                }
            }
        }
        self.dropped = self.dropped.saturating_add(report.dropped);
        report
    }

    /// [`spawn`](Self::spawn) around the real splashes of every slice of `animator`.
    pub fn spawn_from_animator<const N: usize, const M: usize, const K: usize>(
        &mut self,
        animator: &Surge<'_, N, M, K>,
        tick: u32,
    ) -> SpawnReport {
        // K <= MAX_SLICES (8192) for any animator that was built, so k fits u16.
        let slices = K.min(u16::MAX as usize) as u16;
        self.spawn((0..slices).flat_map(|k| animator.slice_splashes(k)), tick)
    }

    /// One particle around `real`: a point of the ball, a perturbed velocity, a lifetime.
    fn draw(&self, rng: &mut SplitMix64, real: &PlacedSplash) -> ArtificialSplash {
        let s = &self.settings;
        let offset = point_in_ball(rng, s.radius);
        let p = real.particle;
        let velocity = [
            p.vx.saturating_add(symmetric(rng, s.velocity_jitter)),
            p.vy.saturating_add(symmetric(rng, s.velocity_jitter)),
            symmetric(rng, s.velocity_jitter),
        ];
        let longest = s.lifetime.to_bits();
        let shortest = longest - longest / 2;
        let lifetime = shortest + uniform_below(rng, (longest - shortest) as u64 + 1) as u32;
        ArtificialSplash {
            slice: real.slice,
            origin: [p.x.saturating_add(offset[0]), p.y.saturating_add(offset[1]), offset[2]],
            velocity,
            age: U16F16::ZERO,
            lifetime: U16F16::from_bits(lifetime),
        }
    }
}

/// The generator of one real particle's spawn: each key part is folded in through a SplitMix64
/// step, so distinct keys give unrelated streams.
fn keyed_generator(seed: u64, tick: u32, slice: u16, index: u32) -> SplitMix64 {
    let mut state = seed;
    for part in [tick as u64, slice as u64, index as u64] {
        state = SplitMix64::new(state).next_u64() ^ part;
    }
    SplitMix64::new(state)
}

/// Uniform in `0..span` (`span >= 1`) by the multiply-high method (bias below `span / 2^64`).
fn uniform_below(rng: &mut SplitMix64, span: u64) -> u64 {
    ((Rng::next_u64(rng) as u128 * span as u128) >> 64) as u64
}

/// Uniform integer in `[−r, r]`, for `r <= MAX_SPLASH_JITTER` (so it fits `i32`).
fn symmetric(rng: &mut SplitMix64, r: u32) -> i32 {
    (uniform_below(rng, 2 * r as u64 + 1) as i64 - r as i64) as i32
}

/// A lattice point of the ball of radius `r` by rejection from the cube; the centre if
/// [`BALL_TRIES`] tries all miss.
fn point_in_ball(rng: &mut SplitMix64, r: u32) -> [i32; 3] {
    let r_squared = r as i64 * r as i64;
    for _ in 0..BALL_TRIES {
        let c = [symmetric(rng, r), symmetric(rng, r), symmetric(rng, r)];
        let d_squared: i64 = c.iter().map(|&v| v as i64 * v as i64).sum();
        if d_squared <= r_squared {
            return c;
        }
    }
    [0; 3]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blob::SplashParticle;

    fn settings() -> SplashSettings {
        SplashSettings {
            per_spawn: 4,
            radius: 300,
            velocity_jitter: 4000,
            lifetime: U16F16::from_num(0.25),
            gravity: 98_100,
            seed: 7,
        }
    }

    fn real(slice: u16, x: i32, y: i32, vx: i32, vy: i32) -> PlacedSplash {
        PlacedSplash { particle: SplashParticle { x, y, vx, vy }, slice }
    }

    fn reals() -> [PlacedSplash; 4] {
        [
            real(0, 1000, 200, 5000, 8000),
            real(0, 1300, 250, 4000, 9000),
            real(3, 50_000, -100, -2000, 12_000),
            real(7, 20_000, 0, 0, 0),
        ]
    }

    fn spawned<const CAP: usize>(settings: SplashSettings, tick: u32) -> ArtificialSplashes<CAP> {
        let mut store = ArtificialSplashes::<CAP>::new(settings).unwrap();
        store.spawn(reals(), tick);
        store
    }

    #[test]
    fn same_seed_same_particles_other_seed_or_tick_other_particles() {
        let a = spawned::<64>(settings(), 0);
        let b = spawned::<64>(settings(), 0);
        assert_eq!(a.particles().len(), 16);
        assert_eq!(a.particles(), b.particles());
        let other_seed = spawned::<64>(SplashSettings { seed: 8, ..settings() }, 0);
        let other_tick = spawned::<64>(settings(), 1);
        for other in [other_seed, other_tick] {
            assert_eq!(other.particles().len(), 16);
            assert!(a.particles().iter().zip(other.particles()).all(|(p, q)| p != q));
        }
    }

    /// A real particle's spawn depends only on its key: spawning the slices in separate
    /// stores (as separate threads or frames would) gives the same particles.
    #[test]
    fn a_real_particles_spawn_depends_on_nothing_else() {
        let together = spawned::<64>(settings(), 5);
        let mut apart: Vec<ArtificialSplash, 64> = Vec::new();
        for slice in [0, 3, 7] {
            let mut store = ArtificialSplashes::<64>::new(settings()).unwrap();
            store.spawn(reals().into_iter().filter(|r| r.slice == slice), 5);
            apart.extend_from_slice(store.particles()).unwrap();
        }
        assert_eq!(together.particles(), &apart[..]);
    }

    #[test]
    fn spawned_particles_lie_in_the_ball_and_fill_it() {
        let s = SplashSettings { per_spawn: 200, ..settings() };
        let store = spawned::<1024>(s, 0);
        assert_eq!(store.particles().len(), 800);
        let r2 = s.radius as i64 * s.radius as i64;
        let mut farthest = 0;
        for p in store.particles() {
            let parent = reals().into_iter().find(|r| r.slice == p.slice).unwrap().particle;
            // Slice 0 has two parents: measure from the nearer.
            let d2 = reals()
                .iter()
                .filter(|r| r.slice == p.slice)
                .map(|r| {
                    let d = [p.origin[0] - r.particle.x, p.origin[1] - r.particle.y, p.origin[2]];
                    d.iter().map(|&v| v as i64 * v as i64).sum::<i64>()
                })
                .min()
                .unwrap();
            assert!(d2 <= r2, "spawned {d2} squared quanta from {parent:?}, radius {}", s.radius);
            farthest = farthest.max(d2);
        }
        // Not all at the centre: the ball is used out to near its edge.
        assert!(farthest * 10 > r2 * 8, "farthest spawn {farthest} of {r2}");
    }

    #[test]
    fn velocity_and_lifetime_stay_in_their_ranges() {
        let s = SplashSettings { per_spawn: 100, ..settings() };
        let store = spawned::<512>(s, 0);
        let jitter = s.velocity_jitter as i32;
        let (shortest, longest) = (s.lifetime / 2, s.lifetime);
        for p in store.particles() {
            assert!(p.velocity[2].abs() <= jitter);
            assert!((shortest..=longest).contains(&p.lifetime), "{}", p.lifetime);
            let closest = reals()
                .iter()
                .filter(|r| r.slice == p.slice)
                .map(|r| (p.velocity[0] - r.particle.vx).abs().max((p.velocity[1] - r.particle.vy).abs()))
                .min()
                .unwrap();
            assert!(closest <= jitter);
        }
    }

    /// The positions match `p0 + v t − g t²/2` (in f64, at the particle's Q16.16 age) within
    /// the stated ½ quantum, over the whole lifetime.
    #[test]
    fn motion_is_ballistic_within_half_a_quantum() {
        let s = SplashSettings { lifetime: U16F16::from_num(2), ..settings() };
        let mut store = spawned::<64>(s, 0);
        let dt = U16F16::from_num(1.0 / 60.0);
        let mut checked = 0;
        while !store.particles().is_empty() {
            for p in store.particles() {
                let t = p.age.to_num::<f64>();
                let [x, y, z] = p.position(s.gravity);
                let g = s.gravity as f64;
                let exact = [
                    p.origin[0] as f64 + p.velocity[0] as f64 * t,
                    p.origin[1] as f64 + p.velocity[1] as f64 * t - g * t * t / 2.0,
                    p.origin[2] as f64 + p.velocity[2] as f64 * t,
                ];
                for (got, want) in [x, y, z].into_iter().zip(exact) {
                    assert!((got as f64 - want).abs() <= 0.5 + 1e-9, "age {t}: {got} vs {want}");
                }
                checked += 1;
            }
            store.advance(dt);
        }
        assert!(checked > 16 * 60, "{checked} positions checked");
        // And gravity acts: a particle thrown up comes down below its start.
        let p = ArtificialSplash {
            slice: 0,
            origin: [0, 0, 0],
            velocity: [0, 9810, 0],
            age: U16F16::from_num(3),
            lifetime: U16F16::from_num(4),
        };
        assert!(p.position(98_100)[1] < -9810);
    }

    #[test]
    fn expired_particles_are_gone() {
        let mut store = spawned::<64>(settings(), 0);
        let dt = U16F16::from_bits(1 << 10); // 1/64 s
        let mut expired_total = 0;
        for _ in 0..20 {
            let before: Vec<ArtificialSplash, 64> = Vec::from_slice(store.particles()).unwrap();
            let expired = store.advance(dt);
            expired_total += expired;
            let survivors = before.iter().filter(|p| p.age + dt < p.lifetime).count();
            assert_eq!(store.particles().len(), survivors);
            assert_eq!(expired as usize, before.len() - survivors);
            assert!(store.particles().iter().all(|p| p.age < p.lifetime));
        }
        // 20/64 s > 0.25 s, the longest lifetime: all gone.
        assert!(store.particles().is_empty());
        assert_eq!(expired_total, 16);
    }

    /// The boundary: alive one Q16.16 step before its lifetime, gone at exactly it.
    #[test]
    fn a_particle_leaves_at_exactly_its_lifetime() {
        let mut store = spawned::<64>(settings(), 0);
        let shortest = store.particles().iter().map(|p| p.lifetime).min().unwrap();
        let count = |store: &ArtificialSplashes<64>| {
            store.particles().iter().filter(|p| p.lifetime == shortest).count()
        };
        let with_shortest = count(&store);
        store.advance(shortest - U16F16::DELTA);
        assert_eq!(count(&store), with_shortest);
        assert_eq!(store.advance(U16F16::DELTA) as usize, with_shortest);
        assert_eq!(count(&store), 0);
    }

    /// A full store drops new spawns, counts them, and keeps the particles it has: the kept
    /// ones are the first of the spawn order.
    #[test]
    fn a_full_store_drops_and_counts_new_spawns() {
        let roomy = spawned::<64>(settings(), 0);
        let mut tight = ArtificialSplashes::<5>::new(settings()).unwrap();
        let report = tight.spawn(reals(), 0);
        assert_eq!(report, SpawnReport { spawned: 5, dropped: 11 });
        assert_eq!(tight.dropped(), 11);
        assert_eq!(tight.particles(), &roomy.particles()[..5]);
        let again = tight.spawn(reals(), 1);
        assert_eq!(again, SpawnReport { spawned: 0, dropped: 16 });
        assert_eq!(tight.dropped(), 27);
        assert_eq!(tight.particles(), &roomy.particles()[..5]);
        // Room comes back once the old ones expire.
        tight.advance(U16F16::from_num(1));
        assert!(tight.particles().is_empty());
        assert_eq!(tight.spawn(reals(), 2).spawned, 5);
    }

    #[test]
    fn capacity_zero_and_bad_settings_are_errors() {
        assert_eq!(ArtificialSplashes::<0>::new(settings()).unwrap_err(), SplashError::ZeroCapacity);
        let too_wide = SplashSettings { radius: MAX_SPLASH_RADIUS + 1, ..settings() };
        assert!(matches!(
            ArtificialSplashes::<4>::new(too_wide),
            Err(SplashError::OutOfRange { field: "radius", .. })
        ));
        let too_fast = SplashSettings { velocity_jitter: MAX_SPLASH_JITTER + 1, ..settings() };
        assert!(matches!(
            ArtificialSplashes::<4>::new(too_fast),
            Err(SplashError::OutOfRange { field: "velocity_jitter", .. })
        ));
        let instant = SplashSettings { lifetime: U16F16::ZERO, ..settings() };
        assert!(matches!(
            ArtificialSplashes::<4>::new(instant),
            Err(SplashError::OutOfRange { field: "lifetime", .. })
        ));
    }

    /// Extreme inputs saturate instead of overflowing (the test profile checks overflow).
    #[test]
    fn extreme_inputs_saturate() {
        let s = SplashSettings {
            per_spawn: u8::MAX,
            radius: MAX_SPLASH_RADIUS,
            velocity_jitter: MAX_SPLASH_JITTER,
            lifetime: U16F16::MAX,
            gravity: u32::MAX,
            seed: u64::MAX,
        };
        let mut store = ArtificialSplashes::<600>::new(s).unwrap();
        let edge = [
            real(u16::MAX, i32::MAX, i32::MAX, i32::MAX, i32::MAX),
            real(0, i32::MIN, i32::MIN, i32::MIN, i32::MIN),
        ];
        assert_eq!(store.spawn(edge, u32::MAX).spawned, 510);
        // Younger than the shortest lifetime (half of 65 536 s): every particle still flies.
        store.advance(U16F16::from_num(30_000));
        assert_eq!(store.positions().count(), 510);
        let flying = store.particles()[0];
        assert_eq!(ArtificialSplash { age: U16F16::MAX, ..flying }.position(u32::MAX)[1], i32::MIN);
        store.advance(U16F16::MAX);
        assert!(store.particles().is_empty());
    }
}
