//! SPEC §9 sampling oracles on the fixed-point core with real fBm tables: the offset bound
//! and monotone frames in both directions (`F · max drop <= 1` iff no slice goes backwards).

use waveslice_bake::baker::{NoiseGrid, bake};
use waveslice_bake::fbm::{NoiseFilter, NoiseParams, synthesize};
use waveslice_core::fixed::types::{U2F14, U16F16};
use waveslice_core::noise::NoiseLookup;
use waveslice_core::{Blob, FramePolicy, Settings, Surge};
use waveslice_frames::{FrameScales, SurfaceFrame};

const K: usize = 32;

/// A blob with many (flat) frames, so frame indices are fine-grained, and the given table.
fn blob_with_noise(beta: f64, filter: NoiseFilter, seed: u64) -> Vec<u8> {
    let table =
        synthesize(&NoiseParams { rows: 8, slices: K, beta, gamma: None, cutoff: 16.0, filter, seed })
            .unwrap();
    let frames = vec![SurfaceFrame { surface: vec![[0.5, 0.5]], splash: vec![] }; 60000];
    let mut settings = waveslice_bake::animation::AnimationSettings::default();
    settings.mesh.columns = 4;
    settings.mesh.rows = 4;
    settings.slices.count = K as u32;
    settings.noise.rows = 8;
    settings.sampling.speed = Some(6000.0);
    settings.sampling.fluctuation = 0.0;
    let scales = FrameScales { length_x: 1.0, dt: 0.01, rest_level: 0.5 };
    bake(&frames, &scales, &settings, &[NoiseGrid { rows: 8, slices: K, values: &table.values }]).unwrap().0
}

fn animator(bytes: &[u8], f_q14: u16) -> Surge<'_, 4, 4, K> {
    let blob = Blob::new_checked(bytes).unwrap();
    let settings = Settings {
        fluctuation: U2F14::from_bits(f_q14),
        speed: U16F16::from_num(6000),
        policy: FramePolicy::Clamp,
    };
    Surge::new(blob, settings).unwrap()
}

/// Sweeps τ over 8 rows in steps of 1/4096 row and reports whether any line's frame dropped.
fn any_frame_decreases(a: &mut Surge<'_, 4, 4, K>) -> bool {
    let mut last = [0u16; 2 * K - 1];
    for step in 0..(7 * 4096) {
        a.set_clock(U16F16::from_bits(step << 4));
        for (j, l) in last.iter_mut().enumerate() {
            let f = a.line_frame(j).unwrap();
            if step > 0 && f < *l {
                return true;
            }
            *l = f;
        }
    }
    false
}

#[test]
fn frames_are_monotone_exactly_when_f_times_max_drop_is_at_most_one() {
    let (mut checked_monotone, mut checked_backwards) = (0, 0);
    for (beta, filter, seed) in
        [(0.0, NoiseFilter::None, 1), (2.0, NoiseFilter::LowPass, 2), (1.0, NoiseFilter::HighPass, 3)]
    {
        let bytes = blob_with_noise(beta, filter, seed);
        let blob = Blob::new_checked(&bytes[..]).unwrap();
        let f = blob.fields();
        let lookup = NoiseLookup::new(blob.noise_values(), f.noise_rows, f.slices).unwrap();
        let drop_q15 = lookup.monotonicity(0).max_drop_q15 as u64;
        // Largest F (Q14) with F·drop <= 1 (Q29), and the next one up.
        let limit = ((1u64 << 29) / drop_q15) as u16;
        let at_limit = lookup.monotonicity(limit);
        assert!(at_limit.monotone && !lookup.monotonicity(limit + 1).monotone);
        if limit as u64 * lookup.max_abs_q14() as u64 <= 1 << 28 {
            assert!(
                !any_frame_decreases(&mut animator(&bytes, limit)),
                "beta {beta}: F at the limit went backwards"
            );
            checked_monotone += 1;
        }
        // Clearly past the limit (and within constraint 6), a decrease must show up.
        let past = ((1u64 << 28) / lookup.max_abs_q14() as u64).min(16384) as u16;
        if !lookup.monotonicity(past).monotone && past as u64 * drop_q15 > (1 << 29) + (1 << 25) {
            assert!(
                any_frame_decreases(&mut animator(&bytes, past)),
                "beta {beta}: F past the limit never went backwards"
            );
            checked_backwards += 1;
        }
    }
    // Both directions were exercised (white and high-pass noise drop by more than 1 per row).
    assert!(checked_monotone >= 2 && checked_backwards >= 1, "{checked_monotone} / {checked_backwards}");
}

#[test]
fn offsets_obey_the_exact_bound_on_a_real_table() {
    let bytes = blob_with_noise(2.0, NoiseFilter::LowPass, 9);
    let mut a = animator(&bytes, 4915);
    let max_abs = a.noise().max_abs_q14() as f64 / 16384.0;
    let (f, speed) = (4915.0 / 16384.0, 6000.0);
    for step in 0..2000u32 {
        let tau = U16F16::from_bits((1 << 16) + step * 173);
        a.set_clock(tau);
        for j in 0..2 * K - 1 {
            let s = a.line_frame(j).unwrap() as f64;
            let centre = tau.to_num::<f64>() * speed;
            assert!((s - centre).abs() <= f * speed * max_abs + 0.5, "line {j}: {s} vs {centre}");
        }
    }
}
