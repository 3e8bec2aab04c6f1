//! The chart's two speed-only reference lines (`src/speed_refs.rs`): the classic integer ripple
//! effect and a height-only FFT ocean, one frame each at 128 × 128, single-threaded. They solve
//! another problem than eq. (7), so the chart draws them as lines, not as points.
//!
//! `cargo bench -p waveslice-benches --bench speed_refs`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use waveslice_benches::speed_refs::{FftOcean, IntegerRipple};
use waveslice_benches::{SIDE, ids};

fn speed_refs(c: &mut Criterion) {
    let mut ripple = IntegerRipple::new(SIDE);
    for (i, (x, z)) in [(20, 30), (90, 70), (64, 64), (40, 100)].into_iter().enumerate() {
        ripple.drop_at(x, z, 2000 + 500 * i as i16);
    }
    let mut frame = 0u32;
    c.bench_function(ids::INTEGER_RIPPLE, |b| {
        b.iter(|| {
            frame = frame.wrapping_add(1);
            // A new drop every 64 frames keeps the tank from going still.
            if frame.is_multiple_of(64) {
                ripple.drop_at(
                    1 + (frame as usize * 37) % (SIDE - 2),
                    1 + (frame as usize * 53) % (SIDE - 2),
                    3000,
                );
            }
            ripple.step();
            black_box(ripple.heights());
        })
    });

    // A 100 m patch, 20 m/s wind: a typical Tessendorf setting.
    let mut ocean = FftOcean::new(SIDE, 100.0, 20.0, 1e-3, 1);
    let mut t = 0.0f32;
    c.bench_function(ids::FFT_OCEAN, |b| {
        b.iter(|| {
            t += 1.0 / 60.0;
            ocean.frame(black_box(t));
            black_box(ocean.heights());
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    targets = speed_refs
}
criterion_main!(benches);
