//! One animation step (slice sampling + reconstruction of the whole field) with the paper's
//! surging parameters (Table 4/5: LPF, c = K/2, β = 2, F = 0.3), on the synthetic scene.
//!
//! `cargo bench -p waveslice-benches --bench animation_step` (also `height_at`, one point query,
//! and the hosts' row mean: the 64-bit integer division against the exact `f64` one)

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

/// The row mean of 16 384 valid row sums (one 128 × 128 frame's divisions), by the 64-bit
/// integer division the hosts used before and by the exact `f64` division they use now: the
/// same heights (asserted), in the same run.
fn bench_row_means(c: &mut Criterion) {
    use waveslice_core::fixed_point::{mean_from_row_sums_f64, mean_from_row_sums_wide};
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    let sums: Vec<(i32, u32)> = (0..128 * 128)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            // S_den of a paper-sized window (2^20..2^28), S_num within its valid range.
            let den = ((x >> 36) as u32 | 1 << 20) & ((1 << 28) - 1);
            let num = ((x as u32 % den) as i64 - den as i64 / 2) as i32;
            (num, den)
        })
        .collect();
    let mut out = vec![0i16; sums.len()];
    for (&(num, den), o) in sums.iter().zip(out.iter_mut()) {
        *o = mean_from_row_sums_wide(num, den);
        assert_eq!(mean_from_row_sums_f64(num, den), *o, "{num} / {den}");
    }
    // Generic, so that each form is inlined into its loop as in the core's lanes.
    fn means(
        c: &mut Criterion,
        name: &str,
        sums: &[(i32, u32)],
        out: &mut [i16],
        mean: impl Fn(i32, u32) -> i16,
    ) {
        c.bench_function(name, |b| {
            b.iter(|| {
                for (&(num, den), o) in black_box(sums).iter().zip(out.iter_mut()) {
                    *o = mean(num, den);
                }
                black_box(&*out);
            })
        });
    }
    means(c, "row means 16384 (i64 division, before)", &sums, &mut out, mean_from_row_sums_wide);
    means(c, "row means 16384 (f64 division, now)", &sums, &mut out, mean_from_row_sums_f64);
}

fn animation_step(c: &mut Criterion) {
    bench_row_means(c);
    bench_height_at::<128, 256>(c);
    bench_size::<128, 256>(c);
    bench_size::<64, 128>(c);
}

criterion_group!(benches, animation_step);
criterion_main!(benches);
