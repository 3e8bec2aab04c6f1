//! One animation step (slice sampling + reconstruction of the whole field) with the paper's
//! surging parameters (Table 4/5: LPF, c = K/2, β = 2, F = 0.3), on the synthetic scene.
//!
//! `cargo bench -p waveslice-benches --bench animation_step` (also `height_at`, one point query)

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use waveslice_bake::baker::bake_sequence;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings, Surge};
use waveslice_frames::FrameSequence;
use waveslice_frames::synthetic::SyntheticWave;

fn surging_blob(n: u32, k: u32) -> Vec<u8> {
    let wave = SyntheticWave::default();
    let sequence = FrameSequence { scales: wave.scales(), frames: wave.frames() };
    let settings = waveslice_bake::presets::surging_settings(n, k, sequence.frames.len());
    bake_sequence(&sequence, &settings).expect("bake").0
}

fn bench_size<const N: usize, const K: usize>(c: &mut Criterion) {
    let bytes = surging_blob(N as u32, K as u32);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let mut animator = Box::new(Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap());
    let mut field = vec![[0i16; N]; N];
    let mut clock = 0u32;
    c.bench_function(&format!("frame {N}x{N} K={K} (set_clock + all rows)"), |b| {
        b.iter(|| {
            clock = clock.wrapping_add(40_503) % (16 << 16);
            animator.set_clock(U16F16::from_bits(clock));
            let mut row = [0i16; N];
            for (m, out) in field.iter_mut().enumerate() {
                animator.row(m, &mut row).unwrap();
                *out = row;
            }
            black_box(&field);
        })
    });
    c.bench_function(&format!("set_clock {N}x{N} K={K} (slice sampling only)"), |b| {
        b.iter(|| {
            clock = clock.wrapping_add(40_503) % (16 << 16);
            animator.set_clock(black_box(U16F16::from_bits(clock)));
        })
    });
}

/// `height_at` at points spread over the mesh (rarely a cell centre: two window passes each),
/// at a fixed clock: the per-query cost game code pays.
fn bench_height_at<const N: usize, const K: usize>(c: &mut Criterion) {
    let bytes = surging_blob(N as u32, K as u32);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let mut animator = Box::new(Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap());
    animator.set_clock(U16F16::from_bits(5 << 16));
    let extent = (N as u32) << 16;
    let mut state = 0x9E37_79B9u32;
    c.bench_function(&format!("height_at {N}x{N} K={K} (one query)"), |b| {
        b.iter(|| {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let (x, z) = ((state >> 8) % extent, (state.rotate_left(13) >> 8) % extent);
            black_box(animator.height_at(black_box(x as i32), black_box(z as i32)))
        })
    });
}

fn animation_step(c: &mut Criterion) {
    bench_height_at::<128, 256>(c);
    bench_size::<128, 256>(c);
    bench_size::<64, 128>(c);
}

criterion_group!(benches, animation_step);
criterion_main!(benches);
