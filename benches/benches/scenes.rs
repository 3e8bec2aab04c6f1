//! One animation step of each scene at the paper's sizes (Table 5): surging 128 × 128 with
//! K = 256, ripple 128 × 128 with K = 256 and two directions at ±15°, whirlpool 128 × 128
//! with K = 128, on the synthetic scene with each scene's Table 4 noise; and the small-RAM
//! forms the Cortex-M4 budget uses: the ripple with a ring of two column blocks per slot (19
//! rows) and the whirlpool with its plane in tiles (`LeanWhirlpool`).
//!
//! `cargo bench -p waveslice-benches --bench scenes`

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use waveslice_bake::animation::AnimationSettings;
use waveslice_bake::baker::bake_sequence;
use waveslice_bake::presets::{ripple_settings, surging_settings, whirlpool_settings};
use waveslice_benches::scene;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, HeightField, LeanWhirlpool, Ripple, Settings, Surge, Whirlpool};
use waveslice_player::ripple_ring_rows;

const N: usize = 128;
/// The host's ring for 128 columns: the ±15° band of 29 local rows plus a margin.
const RING: usize = ripple_ring_rows(N);
/// The firmware's ring for the ±15° band in two column blocks (`Ripple::block_band_rows`).
const BLOCK_RING: usize = 19;

fn bake(settings: fn(u32, u32, usize) -> AnimationSettings, k: u32) -> Vec<u8> {
    let (_, sequence) = scene();
    bake_sequence(&sequence, &settings(N as u32, k, sequence.frames.len())).expect("bake").0
}

/// `set_clock` then every row, as a caller plays a frame.
fn frame<const W: usize>(c: &mut Criterion, name: &str, animator: &mut impl HeightField<W>) {
    let mut clock = 0u32;
    let mut row = [0i16; W];
    c.bench_function(name, |b| {
        b.iter(|| {
            clock = clock.wrapping_add(40_503) % (16 << 16);
            animator.set_clock(U16F16::from_bits(clock));
            for m in 0..animator.rows() {
                let _ = animator.row(m, &mut row);
                black_box(&row);
            }
        })
    });
}

fn scenes(c: &mut Criterion) {
    let surge = bake(surging_settings, 256);
    let blob = Blob::new_checked(&surge[..]).expect("surge blob");
    let mut animator = Box::new(Surge::<N, N, 256>::new(blob, Settings::from_blob(&blob)).expect("surge"));
    frame(c, "scene surge 128x128 K=256", &mut *animator);

    let ripple = bake(ripple_settings, 256);
    let blob = Blob::new_checked(&ripple[..]).expect("ripple blob");
    let mut animator =
        Box::new(Ripple::<N, N, 256, 2, RING>::new(blob, Settings::from_blob(&blob)).expect("ripple"));
    frame(c, "scene ripple 128x128 K=256 D=2 (+-15 deg)", &mut *animator);
    let mut animator =
        Box::new(Ripple::<N, N, 256, 2, BLOCK_RING>::new(blob, Settings::from_blob(&blob)).expect("ripple"));
    assert_eq!(animator.ring_blocks(), 2);
    frame(c, "scene ripple 128x128 K=256 D=2 (+-15 deg), ring of 19 two-block rows", &mut *animator);

    let whirlpool = bake(whirlpool_settings, 128);
    let blob = Blob::new_checked(&whirlpool[..]).expect("whirlpool blob");
    let mut animator =
        Box::new(Whirlpool::<N, N, 128>::new(blob, Settings::from_blob(&blob)).expect("whirlpool"));
    frame(c, "scene whirlpool 128x128 K=128", &mut *animator);
    let mut animator =
        Box::new(LeanWhirlpool::<N, N, 128>::new(blob, Settings::from_blob(&blob)).expect("whirlpool"));
    frame(c, "scene whirlpool 128x128 K=128, plane in tiles (LeanWhirlpool)", &mut *animator);
}

criterion_group!(benches, scenes);
criterion_main!(benches);
