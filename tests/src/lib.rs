//! Shared fixtures of the cross-crate integration tests in `tests/`.
//!
//! The tests compare the no_std fixed-point core against the independent float64 reference
//! of `waveslice::reference` on scenes whose exact answer is known or bounded.

use waveslice::animation::AnimationSettings;
use waveslice::bake::{BakeReport, bake_sequence};
use waveslice::frames::FrameSequence;
use waveslice::synthetic::SyntheticWave;

/// A small synthetic scene: the default wave with `frames` frames, on an `n × n` mesh with
/// `k` slices and the paper's surging noise (LPF, c = K/2, β = 2, F = 0.3).
pub fn small_scene(n: u32, k: u32, frames: usize) -> (SyntheticWave, FrameSequence, AnimationSettings) {
    let wave = SyntheticWave { frames, ..SyntheticWave::default() };
    let sequence = FrameSequence { scales: wave.scales(), frames: wave.frames() };
    let mut settings = AnimationSettings::default();
    settings.mesh.columns = n;
    settings.mesh.rows = n;
    settings.slices.count = k;
    settings.noise.cutoff = k as f64 / 2.0;
    settings.sampling.speed = Some((frames as f64 - 1.0) / settings.noise.rows as f64);
    (wave, sequence, settings)
}

/// Bakes a scene, panicking with the error's message on failure (tests only).
pub fn bake_or_panic(sequence: &FrameSequence, settings: &AnimationSettings) -> (Vec<u8>, BakeReport) {
    bake_sequence(sequence, settings).unwrap_or_else(|e| panic!("bake failed: {e}"))
}
