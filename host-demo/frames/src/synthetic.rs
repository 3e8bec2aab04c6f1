//! A built-in synthetic scene: an analytic travelling wave sampled as surface particles.
//!
//! It stands in for a simulation wherever one is not needed (the first demo, tests, benches):
//! a surging-like surface `y(x, t) = rest + a₁ sin(k₁x − ω₁t) + a₂ sin(k₂x − ω₂t + φ)`
//! with deep-water dispersion `ω² = g k`, plus a few splash particles thrown from the crests.
//! Particles are jittered along x (deterministically) so they never line up with the mesh.

use crate::{FrameScales, SurfaceFrame};

/// Parameters of the synthetic wave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyntheticWave {
    /// Domain length along x, m.
    pub length_x: f64,
    /// Still-water height, m.
    pub rest_level: f64,
    /// Amplitudes of the two components, m.
    pub amplitudes: [f64; 2],
    /// Wavelengths of the two components, m.
    pub wavelengths: [f64; 2],
    /// Particle spacing along the surface, m.
    pub spacing: f64,
    /// Time between frames, s.
    pub dt: f64,
    /// Number of frames.
    pub frames: usize,
    /// Splash particles per frame (0 for none).
    pub splashes_per_frame: usize,
}

impl Default for SyntheticWave {
    /// 4 m tank, 0.5 m deep, waves of 0.1 m height: 256 frames at 50 frames per second.
    fn default() -> Self {
        SyntheticWave {
            length_x: 4.0,
            rest_level: 0.5,
            amplitudes: [0.04, 0.015],
            wavelengths: [1.6, 0.7],
            spacing: 0.01,
            dt: 0.02,
            frames: 256,
            splashes_per_frame: 6,
        }
    }
}

/// Deterministic jitter in [-½, ½) from an index (a 64-bit integer hash; no RNG state).
fn jitter(i: u64) -> f64 {
    let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

impl SyntheticWave {
    /// The analytic surface height at `x` and time `t`.
    pub fn height(&self, x: f64, t: f64) -> f64 {
        let g = 9.81;
        let mut y = self.rest_level;
        for (c, (&a, &lambda)) in self.amplitudes.iter().zip(&self.wavelengths).enumerate() {
            let k = 2.0 * std::f64::consts::PI / lambda;
            let omega = (g * k).sqrt();
            // libm, not std: the same bits on every host, so the committed fixture reproduces.
            y += a * libm::sin(k * x - omega * t + 1.3 * c as f64);
        }
        y
    }

    /// The frames' scales.
    pub fn scales(&self) -> FrameScales {
        FrameScales { length_x: self.length_x, dt: self.dt, rest_level: self.rest_level }
    }

    /// Samples every frame.
    pub fn frames(&self) -> Vec<SurfaceFrame> {
        let count = (self.length_x / self.spacing).floor() as usize;
        (0..self.frames)
            .map(|s| {
                let t = s as f64 * self.dt;
                let surface = (0..count)
                    .map(|i| {
                        let x = ((i as f64 + 0.5 + 0.8 * jitter((s * count + i) as u64)) * self.spacing)
                            .clamp(0.0, self.length_x);
                        [x, self.height(x, t)]
                    })
                    .collect();
                let splash = (0..self.splashes_per_frame)
                    .map(|i| {
                        let x = (i as f64 + 0.5) / self.splashes_per_frame as f64 * self.length_x;
                        let lift = 0.03 * (1.0 + jitter((s * 7919 + i) as u64));
                        [x, self.height(x, t) + lift, 0.5 * jitter(i as u64 + 11), 0.8]
                    })
                    .collect();
                SurfaceFrame { surface, splash }
            })
            .collect()
    }

    /// Crest-to-trough height bound of the wave, m (`2 Σ a`).
    pub fn wave_height(&self) -> f64 {
        2.0 * self.amplitudes.iter().sum::<f64>()
    }
}
