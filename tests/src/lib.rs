//! Shared fixtures of the cross-crate integration tests in `tests/`.
//!
//! The tests compare the no_std fixed-point core against the independent float64 reference
//! of `waveslice_bake::reference` on scenes whose exact answer is known or bounded.

use waveslice_bake::animation::AnimationSettings;
use waveslice_bake::baker::{BakeReport, bake_sequence};
use waveslice_frames::FrameSequence;
use waveslice_frames::synthetic::SyntheticWave;

/// The digests, their clocks and settings and their hash: one copy, shared with the firmware
/// and the viewer's tests (see `waveslice_goldens`).
pub use waveslice_goldens::*;

/// A small synthetic scene: the default wave with `frames` frames, on an `n × n` mesh with
/// `k` slices and the paper's surging noise (LPF, c = K/2, β = 2, F = 0.3).
pub fn small_scene(n: u32, k: u32, frames: usize) -> (SyntheticWave, FrameSequence, AnimationSettings) {
    let wave = SyntheticWave { frames, ..SyntheticWave::default() };
    let sequence = FrameSequence { scales: wave.scales(), frames: wave.frames() };
    (wave, sequence, waveslice_bake::presets::surging_settings(n, k, frames))
}

/// Bakes a scene, panicking with the error's message on failure (tests only).
pub fn bake_or_panic(sequence: &FrameSequence, settings: &AnimationSettings) -> (Vec<u8>, BakeReport) {
    bake_sequence(sequence, settings).unwrap_or_else(|e| panic!("bake failed: {e}"))
}

/// The tiny fixture blob's scene: 16 × 16 mesh, K = 32, 24 frames of the synthetic wave.
/// `tests/fixtures/tiny.wsb` is this bake; the firmware test plays it on a Cortex-M4.
pub fn tiny_scene() -> (FrameSequence, AnimationSettings) {
    let (_, mut sequence, settings) = small_scene(16, 32, 24);
    sequence.frames.iter_mut().for_each(|f| f.splash.truncate(2));
    (sequence, settings)
}

/// The tiny fixture's frames baked as a ripple (two directions at ±15°, the paper's ripple
/// noise): `tests/fixtures/tiny-ripple.wsb`, which the firmware plays with
/// `Ripple<16, 16, 32, 2, TINY_RIPPLE_RING>`.
pub fn tiny_ripple_scene() -> (FrameSequence, AnimationSettings) {
    let (sequence, _) = tiny_scene();
    let settings = waveslice_bake::presets::ripple_settings(16, 32, sequence.frames.len());
    (sequence, settings)
}

/// The tiny fixture's frames baked as a whirlpool (K = 32 spirals, the paper's a and b):
/// `tests/fixtures/tiny-whirlpool.wsb`, played with `Whirlpool<16, 16, 32>`.
pub fn tiny_whirlpool_scene() -> (FrameSequence, AnimationSettings) {
    let (sequence, _) = tiny_scene();
    let settings = waveslice_bake::presets::whirlpool_settings(16, 32, sequence.frames.len());
    (sequence, settings)
}

/// FNV-1a 64 of every height of every row of `animator` at each `DIGEST_CLOCKS` clock (i16 LE,
/// row-major): the digest the firmware prints for each scene.
pub fn field_digest<const N: usize>(animator: &mut impl waveslice_core::HeightField<N>) -> u64 {
    let mut h = FNV_OFFSET;
    for tau in DIGEST_CLOCKS {
        animator.set_clock(waveslice_core::fixed::types::U16F16::from_bits(tau));
        for m in 0..animator.rows() {
            let mut row = [0i16; N];
            let _ = animator.row(m, &mut row);
            for v in row {
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
    }
    h
}

/// A ripple or whirlpool blob made from a baked surging blob: the same header, profiles and
/// splashes, with `scene`, one noise table per entry of `noise_tables` (table 0 of the surging
/// blob when empty), the whirlpool's `map` and, if given, other domain lengths. Lets the core's
/// scene animators be tested against the surging one on identical frames, independently of
/// how the baker builds scenes.
pub fn rescene(
    surge: &[u8],
    scene: waveslice_core::blob::Scene,
    noise_tables: &[Vec<i16>],
    map: Option<&[[u32; 2]]>,
    lengths: Option<(f64, f64)>,
) -> Vec<u8> {
    use waveslice_core::blob::{Blob, BlobWriter, blob_len};
    let blob = Blob::new_checked(surge).expect("a valid surging blob");
    let mut fields = *blob.fields();
    fields.scene = scene;
    if let Some((lx, lz)) = lengths {
        fields.length_x = lx;
        fields.length_z = lz;
    }
    let mut bytes = vec![0u8; blob_len(&fields).expect("valid fields")];
    let mut writer = BlobWriter::new(&mut bytes, &fields).expect("a writer");
    let own: Vec<i16> = blob.noise_values().iter().map(|v| v.get()).collect();
    let tables: Vec<&[i16]> =
        if noise_tables.is_empty() { vec![&own[..]] } else { noise_tables.iter().map(|t| &t[..]).collect() };
    for (d, table) in tables.iter().enumerate() {
        writer.set_noise_table(d as u16, table).expect("a noise table");
    }
    if let Some(map) = map {
        writer.set_whirlpool_map(map).expect("a map");
    }
    for frame in 0..fields.frames {
        let p = blob.profile(frame).expect("a frame");
        // `Num = h · Den` gives back the stored mean `h` exactly.
        let den: Vec<u16> = p.columns.iter().map(|c| c.den()).collect();
        let num: Vec<i32> = p.columns.iter().map(|c| c.height() as i32 * c.den() as i32).collect();
        let splashes: Vec<_> = blob.splashes(frame).collect();
        writer.push_frame(&den, &num, &splashes).expect("a frame");
    }
    writer.finish().expect("a valid blob");
    bytes
}
