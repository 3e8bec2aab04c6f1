//! One frame of every method on the speed-against-accuracy chart (see `src/lib.rs` for the
//! list), on the synthetic scene at 128 × 128 with the paper's surging parameters, and every
//! core variant of `CORE_VARIANTS` but the paper's, which is `animation_step.rs`'s
//! `frame 128x128 K=256 (…)`.
//!
//! The float64 reference functions parallelise rows with rayon; they are timed inside a
//! one-thread pool so that every figure here is single-threaded, like the core.
//!
//! `cargo bench -p waveslice-benches --bench methods`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use waveslice_bake::blob_info::reference_params;
use waveslice_bake::reference;
use waveslice_benches::{
    BakedProfiles, CORE_VARIANTS, CoreVariant, SIDE, ZWindows, bench_clock_step, core_frame,
    ghost_inserted_shortcut, ids, normalise_first_shortcut, parse, scene, separable, surging_blob,
};
use waveslice_core::{Settings, Surge};

const N: usize = SIDE;

/// Line frames of the K = 256 core at 16 clocks, so the float64 benches cycle through frames too.
fn line_frame_sets(bytes: &[u8]) -> Vec<Vec<usize>> {
    let blob = parse(bytes);
    let mut animator = Box::new(Surge::<N, N, 256>::new(blob, Settings::from_blob(&blob)).unwrap());
    let mut clock = 0u32;
    (0..16)
        .map(|_| {
            animator.set_clock(bench_clock_step(&mut clock));
            (0..2 * 256 - 1).map(|j| animator.line_frame(j).unwrap() as usize).collect()
        })
        .collect()
}

fn bench_core<const K: usize>(c: &mut Criterion, id: &str, bytes: &[u8]) {
    let blob = parse(bytes);
    let mut animator = Box::new(Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap());
    let mut field = vec![[0i16; N]; N];
    let mut clock = 0u32;
    c.bench_function(id, |b| {
        b.iter(|| {
            core_frame(&mut animator, bench_clock_step(&mut clock), &mut field);
            black_box(&field);
        })
    });
}

fn methods(c: &mut Criterion) {
    let (_, sequence) = scene();
    let frames = &sequence.frames;
    let full = surging_blob(&sequence, 256, true);
    let params = reference_params(parse(&full).fields());
    let sets = line_frame_sets(&full);
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("rayon pool");

    {
        let mut group = c.benchmark_group(ids::REFERENCE_GROUP);
        // About 0.1 s per call: flat sampling keeps it to a few seconds.
        group.sampling_mode(SamplingMode::Flat).sample_size(10).measurement_time(Duration::from_secs(4));
        let mut i = 0usize;
        group.bench_function(ids::REFERENCE_LITERAL_FN, |b| {
            b.iter(|| {
                i = (i + 1) % sets.len();
                one_thread.install(|| black_box(reference::heights_for_frames(frames, &sets[i], &params)))
            })
        });
        group.bench_function(ids::REFERENCE_SEPARABLE_FN, |b| {
            b.iter(|| {
                i = (i + 1) % sets.len();
                one_thread.install(|| black_box(reference::heights_separable(frames, &sets[i], &params)))
            })
        });
        group.finish();
    }

    let profiles = BakedProfiles::new(frames, &params);
    let z = ZWindows::new(&params);
    let mut i = 0usize;
    c.bench_function(ids::SEPARABLE_BAKED, |b| {
        b.iter(|| {
            i = (i + 1) % sets.len();
            black_box(separable(&profiles, &z, &sets[i]))
        })
    });
    c.bench_function(ids::NORMALISE_FIRST, |b| {
        b.iter(|| {
            i = (i + 1) % sets.len();
            black_box(normalise_first_shortcut(&profiles, &z, &sets[i]))
        })
    });
    c.bench_function(ids::GHOST_INSERTED, |b| {
        b.iter(|| {
            i = (i + 1) % sets.len();
            black_box(ghost_inserted_shortcut(&profiles, &z, &sets[i]))
        })
    });

    for variant in CORE_VARIANTS.iter().filter(|v| **v != CoreVariant::PAPER) {
        let bytes = variant.blob(&sequence);
        match variant.slices {
            256 => bench_core::<256>(c, variant.id, &bytes),
            128 => bench_core::<128>(c, variant.id, &bytes),
            k => panic!("{}: K = {k} has no Surge instance here (add one)", variant.label),
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    targets = methods
}
criterion_main!(benches);
