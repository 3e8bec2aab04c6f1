//! Splashes for rendering: the core's per-slice splash particles placed in 3D, plus the
//! paper's artificial splashes (§5, SPEC §7) spawned around each real one.
//!
//! Every real splash particle of a slice spawns `per_real` artificial ones inside a sphere of
//! `radius` around it, with a velocity perturbed from the real one and a lifetime; each then
//! moves ballistically under gravity for its age. Everything is seeded: the generator of each
//! real particle is a PCG32 stream keyed by (seed, slice, index), so a frame never depends on
//! the others or on thread count.

use rand_core::Rng;
use rand_pcg::Pcg32;
use waveslice_core::PlacedSplash;
use waveslice_core::blob::HeaderFields;

use waveslice_render::Splash;

/// How artificial splashes are spawned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArtificialSplashes {
    /// Artificial particles per real one (0 disables them).
    pub per_real: usize,
    /// Radius of the spawning sphere, m.
    pub radius: f64,
    /// Largest velocity perturbation per axis, m/s.
    pub velocity_jitter: f64,
    /// Largest lifetime, s (ages are uniform in it).
    pub lifetime: f64,
    /// Seed of the generators.
    pub seed: u64,
}

impl Default for ArtificialSplashes {
    fn default() -> Self {
        ArtificialSplashes { per_real: 4, radius: 0.03, velocity_jitter: 0.4, lifetime: 0.25, seed: 7 }
    }
}

/// Uniform in [-1, 1).
fn symmetric(rng: &mut Pcg32) -> f64 {
    (rng.next_u32() as f64 / (1u64 << 31) as f64) - 1.0
}

/// The real splash particles in 3D (x, y, z in m), from the core's per-slice placement.
pub fn place(fields: &HeaderFields, placed: &[PlacedSplash]) -> Vec<[f64; 6]> {
    let q = fields.height_quantum;
    let dz = fields.length_z / fields.slices as f64;
    placed
        .iter()
        .map(|s| {
            let p = s.particle;
            let z = (s.slice as f64 + 0.5) * dz;
            [
                p.x as f64 * q,
                fields.rest_level + p.y as f64 * q,
                z,
                p.vx as f64 * q,
                p.vy as f64 * q,
                s.slice as f64,
            ]
        })
        .collect()
}

/// Real and artificial splashes as sprites.
pub fn sprites(
    fields: &HeaderFields,
    placed: &[PlacedSplash],
    artificial: &ArtificialSplashes,
) -> Vec<Splash> {
    const G: f64 = 9.81;
    let real = place(fields, placed);
    let mut out: Vec<Splash> = real.iter().map(|r| Splash { position: [r[0], r[1], r[2]] }).collect();
    for (index, r) in real.iter().enumerate() {
        let mut rng = Pcg32::new(artificial.seed ^ ((r[5] as u64) << 32), index as u64);
        for _ in 0..artificial.per_real {
            // A point inside the sphere by rejection (bounded: falls back to the centre).
            let mut offset = [0.0; 3];
            for _ in 0..8 {
                let c = [symmetric(&mut rng), symmetric(&mut rng), symmetric(&mut rng)];
                if c[0] * c[0] + c[1] * c[1] + c[2] * c[2] <= 1.0 {
                    offset = c;
                    break;
                }
            }
            let v = [
                r[3] + artificial.velocity_jitter * symmetric(&mut rng),
                r[4] + artificial.velocity_jitter * symmetric(&mut rng),
                artificial.velocity_jitter * symmetric(&mut rng),
            ];
            let age = artificial.lifetime * (symmetric(&mut rng) + 1.0) / 2.0;
            let x = r[0] + artificial.radius * offset[0] + v[0] * age;
            let y = r[1] + artificial.radius * offset[1] + v[1] * age - 0.5 * G * age * age;
            let z = r[2] + artificial.radius * offset[2] + v[2] * age;
            if (0.0..=fields.length_x).contains(&x) && (0.0..=fields.length_z).contains(&z) && y > 0.0 {
                out.push(Splash { position: [x, y, z] });
            }
        }
    }
    out
}
