//! Splashes for rendering: the core's per-slice splash particles and its artificial splashes
//! ([`waveslice_core::splashes`], paper §5, SPEC §7), converted to sprites in metres.
//!
//! The core spawns artificial particles around the real ones at spawn ticks and flies them
//! ballistically until their lifetimes end. A rendered frame at clock τ replays the ticks whose
//! particles can still be alive at τ (the last `lifetime` seconds) from an empty store, so a
//! frame depends on no other rendered frame, and equals what a device stepping the same tick
//! grid would show.

use waveslice_core::blob::HeaderFields;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::fixed_point::from_q16;
use waveslice_core::limits::{MAX_SPLASH_JITTER, MAX_SPLASH_RADIUS};
use waveslice_core::{ArtificialSplashes, PlacedSplash, SplashSettings};

use waveslice_player::Player;
use waveslice_render::Splash;

/// Gravity, m/s².
const GRAVITY: f64 = 9.81;

/// Artificial particles the store holds at most; spawns beyond it are dropped (the core counts
/// them): 6 alive per real particle (the default) for 2 730 real ones at once, where the
/// paper-sized surge's largest burst is 2 027. About 590 KiB, on the heap, but built on the
/// stack of [`sprites`] first, so it must stay well inside a 2 MiB test or rayon thread.
const CAPACITY: usize = 16_384;

/// How artificial splashes are spawned, in metres and seconds: the core's [`SplashSettings`]
/// as a user states them ([`Self::core_settings`] converts them to the blob's units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArtificialSplashSettings {
    /// Artificial particles alive per real one, on average (0 disables them).
    pub per_real: usize,
    /// Radius of the spawning sphere, m.
    pub radius: f64,
    /// Largest velocity perturbation per axis, m/s.
    pub velocity_jitter: f64,
    /// Longest lifetime, s (each particle's is uniform in half of it to all of it).
    pub lifetime: f64,
    /// Seed of the generators.
    pub seed: u64,
}

impl Default for ArtificialSplashSettings {
    fn default() -> Self {
        ArtificialSplashSettings { per_real: 6, radius: 0.03, velocity_jitter: 0.4, lifetime: 0.4, seed: 7 }
    }
}

impl ArtificialSplashSettings {
    /// The core's settings in the blob's height quanta; radius and jitter are clamped to the
    /// core's limits and the lifetime to at least one Q16.16 step, so they are always valid.
    /// Each tick spawns one particle per real one.
    pub fn core_settings(&self, fields: &HeaderFields) -> SplashSettings {
        let quanta = |metres: f64| (metres / fields.height_quantum).round();
        SplashSettings {
            per_spawn: 1,
            radius: quanta(self.radius).clamp(0.0, f64::from(MAX_SPLASH_RADIUS)) as u32,
            velocity_jitter: quanta(self.velocity_jitter).clamp(0.0, f64::from(MAX_SPLASH_JITTER)) as u32,
            lifetime: U16F16::saturating_from_num(self.lifetime).max(U16F16::DELTA),
            gravity: quanta(GRAVITY).clamp(0.0, f64::from(u32::MAX)) as u32,
            seed: self.seed,
        }
    }

    /// Seconds between spawn ticks: with one spawn per real particle per tick and lifetimes
    /// averaging ¾ of the longest, `per_real` are alive per real particle on average.
    fn tick_period(&self) -> f64 {
        0.75 * self.lifetime / self.per_real as f64
    }
}

/// The real splash particles as sprites (x, y, z in m).
fn real_sprites(fields: &HeaderFields, placed: &[PlacedSplash]) -> impl Iterator<Item = Splash> {
    let q = fields.height_quantum;
    let dz = fields.length_z / f64::from(fields.slices);
    placed.iter().map(move |s| Splash {
        position: [
            f64::from(s.particle.x) * q,
            fields.rest_level + f64::from(s.particle.y) * q,
            (f64::from(s.slice) + 0.5) * dz,
        ],
    })
}

/// Real and artificial splashes at clock `tau` (noise rows) as sprites; leaves `player` at
/// `tau`. Artificial sprites outside the domain, or deeper under the water surface of their
/// cell than the spawn radius (droplets that fell back in, hidden anyway), are not drawn.
pub fn sprites(
    fields: &HeaderFields,
    player: &mut dyn Player,
    tau: f64,
    artificial: &ArtificialSplashSettings,
) -> Vec<Splash> {
    player.set_clock(U16F16::saturating_from_num(tau));
    let mut out: Vec<Splash> = real_sprites(fields, &player.splashes()).collect();
    if artificial.per_real == 0 || artificial.lifetime <= 0.0 {
        return out;
    }
    let settings = artificial.core_settings(fields);
    let mut store = Box::new(
        ArtificialSplashes::<CAPACITY>::new(settings)
            .expect("core_settings clamps into range and CAPACITY > 0"),
    );
    // Seconds per noise row: A frames per row, frame_dt seconds per frame.
    let seconds_per_row = from_q16(fields.speed_q16) * fields.frame_dt;
    let now = tau * seconds_per_row;
    let period = artificial.tick_period();
    let last_tick = (now / period).floor().max(0.0);
    let first_tick = ((now - artificial.lifetime) / period).floor().max(-1.0) + 1.0;
    // Ages advance by differences of rounded absolute times, so Q16.16 rounding cannot drift.
    let mut previous = None;
    let mut tick = first_tick;
    while tick <= last_tick {
        let spawn_time = tick * period;
        if let Some(previous) = previous {
            store.advance(U16F16::saturating_from_num(spawn_time) - U16F16::saturating_from_num(previous));
        }
        player.set_clock(U16F16::saturating_from_num(spawn_time / seconds_per_row));
        store.spawn(player.splashes(), tick as u32);
        previous = Some(spawn_time);
        tick += 1.0;
    }
    if let Some(previous) = previous {
        store.advance(U16F16::saturating_from_num(now) - U16F16::saturating_from_num(previous));
    }
    player.set_clock(U16F16::saturating_from_num(tau));
    let field = player.field();
    let q = fields.height_quantum;
    let dz = fields.length_z / f64::from(fields.slices);
    let surface = |x: f64, z: f64| {
        let cell = |v: f64, length: f64, cells: usize| ((v / length * cells as f64) as usize).min(cells - 1);
        let (n, m) = (cell(x, fields.length_x, field.columns), cell(z, fields.length_z, field.rows));
        field.quanta.get(m * field.columns + n).map_or(0.0, |&h| f64::from(h) * q)
    };
    for (slice, [x, y, z]) in store.positions() {
        let (x, y, z) =
            (f64::from(x) * q, f64::from(y) * q, (f64::from(slice) + 0.5) * dz + f64::from(z) * q);
        let inside = (0.0..=fields.length_x).contains(&x) && (0.0..=fields.length_z).contains(&z);
        if inside && y > surface(x, z) - artificial.radius && fields.rest_level + y > 0.0 {
            out.push(Splash { position: [x, fields.rest_level + y, z] });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use waveslice_core::{Blob, Settings};
    use waveslice_player::player;

    const TINY: &[u8] = include_bytes!("../../tests/fixtures/tiny.wsb");

    /// At each clock: the real sprites come first and the rest is about `per_real` artificial
    /// ones per real particle (the tick period's promise, less those that fell back into the
    /// water), all inside the domain and above the floor; the same clock gives the same sprites.
    #[test]
    fn artificial_sprites_are_comparable_to_the_settings_and_deterministic() {
        let blob = Blob::new_checked(TINY).unwrap();
        let fields = *blob.fields();
        let mut animator = player(blob, Settings::from_blob(&blob)).unwrap();
        let artificial = ArtificialSplashSettings::default();
        let (mut reals, mut extras) = (0, 0);
        for tau in [4.0, 6.0, 9.5, 12.0] {
            let drawn = sprites(&fields, &mut *animator, tau, &artificial);
            // sprites leaves the player at tau.
            let real = animator.splashes().len();
            assert_eq!(drawn, sprites(&fields, &mut *animator, tau, &artificial), "tau {tau}");
            assert!(drawn.len() > real, "tau {tau}: no artificial sprites");
            reals += real;
            extras += drawn.len() - real;
            for s in &drawn[real..] {
                let [x, y, z] = s.position;
                assert!(
                    (0.0..=fields.length_x).contains(&x) && (0.0..=fields.length_z).contains(&z) && y > 0.0
                );
            }
        }
        let per_real = extras as f64 / reals as f64;
        // Fewer than `per_real` alive once those that fell back under the water are culled.
        let wanted = artificial.per_real as f64;
        assert!(
            (0.4 * wanted..=1.5 * wanted).contains(&per_real),
            "{per_real} artificial sprites per real one"
        );
    }

    #[test]
    fn per_real_zero_draws_only_the_real_ones() {
        let blob = Blob::new_checked(TINY).unwrap();
        let fields = *blob.fields();
        let mut animator = player(blob, Settings::from_blob(&blob)).unwrap();
        let none = ArtificialSplashSettings { per_real: 0, ..ArtificialSplashSettings::default() };
        let drawn = sprites(&fields, &mut *animator, 6.0, &none);
        assert_eq!(drawn.len(), animator.splashes().len());
    }
}
