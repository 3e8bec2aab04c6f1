//! Animation settings presets: the paper's surging, ripple and whirlpool parameters (Table 4)
//! at any size, and the built-in synthetic scene with them.

use waveslice_frames::FrameSequence;
use waveslice_frames::synthetic::SyntheticWave;

use crate::animation::{AngleList, AnimationSettings, SceneKind};

/// Animation settings of the built-in synthetic scene: the paper's surging parameters
/// (Table 4: LPF, c = 128, β = 2, F = 0.3; Table 5: 128 × 128, K = 256), with the speed set
/// so that the 16 noise rows span the baked frames.
pub fn synthetic_settings(frames: usize) -> AnimationSettings {
    surging_settings(128, 256, frames)
}

/// The paper's surging settings on an `n × n` mesh with `k` slices (LPF with c = K/2, β = 2,
/// F = 0.3), the speed set so that the noise rows span `frames` stored frames.
pub fn surging_settings(n: u32, k: u32, frames: usize) -> AnimationSettings {
    let mut settings = AnimationSettings::default();
    settings.mesh.columns = n;
    settings.mesh.rows = n;
    settings.slices.count = k;
    settings.noise.cutoff = k as f64 / 2.0;
    settings.sampling.speed = Some((frames as f64 - 1.0) / settings.noise.rows as f64);
    settings
}

/// The paper's ripple settings (Table 4: LPF, c = K/2, β = 2.5, F = 0.4; Sec. 4.4: two
/// directions 30° apart, ±15°) on an `n × n` mesh with `k` slices, the noise rows spanning
/// `frames` stored frames.
pub fn ripple_settings(n: u32, k: u32, frames: usize) -> AnimationSettings {
    let mut settings = surging_settings(n, k, frames);
    settings.noise.beta = 2.5;
    settings.sampling.fluctuation = 0.4;
    settings.scene.kind = SceneKind::Ripple;
    settings.scene.directions = Some(2);
    settings.scene.angles_deg = Some(AngleList::new(&[15.0, -15.0]));
    settings
}

/// The paper's whirlpool settings (Table 4: LPF, c = K/2 = 64 at K = 128, β = 2.5, F = 0.4;
/// SPEC §7's spiral a = 15/128, b = 25/128) on an `n × n` mesh with `k` slices.
pub fn whirlpool_settings(n: u32, k: u32, frames: usize) -> AnimationSettings {
    let mut settings = surging_settings(n, k, frames);
    settings.noise.beta = 2.5;
    settings.sampling.fluctuation = 0.4;
    settings.scene.kind = SceneKind::Whirlpool;
    settings
}

/// The synthetic scene (an analytic travelling wave) with the paper's surging settings.
pub fn synthetic_scene() -> (FrameSequence, AnimationSettings) {
    let wave = SyntheticWave::default();
    let sequence = FrameSequence { scales: wave.scales(), frames: wave.frames() };
    let settings = synthetic_settings(sequence.frames.len());
    (sequence, settings)
}

/// The paper-sized fixture of `kind` the firmware check bakes at build time and the host's
/// determinism test bakes again: the built-in synthetic scene (256 frames) at Table 5's sizes,
/// surge and ripple 128 × 128 with K = 256, whirlpool 128 × 128 with K = 128, each with its
/// Table 4 noise. No simulation is needed, so CI bakes them in seconds.
pub fn paper_fixture(kind: SceneKind) -> (FrameSequence, AnimationSettings) {
    let wave = SyntheticWave::default();
    let sequence = FrameSequence { scales: wave.scales(), frames: wave.frames() };
    let frames = sequence.frames.len();
    let settings = match kind {
        SceneKind::Surge => surging_settings(128, 256, frames),
        SceneKind::Ripple => ripple_settings(128, 256, frames),
        SceneKind::Whirlpool => whirlpool_settings(128, 128, frames),
    };
    (sequence, settings)
}
