//! The host's cost of the motion queries at the paper's size: `velocity_at`,
//! `footprint_height` and the disturbed `height_at` on `Surge<128, 128, 256>` with a
//! `Disturbance<128, 32, 32>` on top (every grid cell active), and one tick's step and rows of
//! the layer alone. Wall-clock figures of this machine at its load (no assertion: the
//! Cortex-M4 instruction counts of `tests/firmware/run.sh` are the stable ones).
//!
//! ```sh
//! cargo run --release -p waveslice-tests --example motion_cost            # 20 000 queries
//! cargo run --release -p waveslice-tests --example motion_cost -- 100000
//! ```

use std::hint::black_box;
use std::time::Instant;

use waveslice_bake::animation::SceneKind;
use waveslice_bake::baker::bake_sequence;
use waveslice_bake::presets::paper_fixture;
use waveslice_core::disturbance::{
    DEFAULT_DAMPING_Q16, Disturbance, Disturbed, LayerScales, TickClock, UNIT_BITS,
};
use waveslice_core::rng::SplitMix64;
use waveslice_core::{Blob, HeightField, Settings, Surge};

fn main() -> Result<(), String> {
    let queries: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(20_000).max(1);
    let (sequence, settings) = paper_fixture(SceneKind::Surge);
    let (bytes, _) = bake_sequence(&sequence, &settings).map_err(|e| e.to_string())?;
    let blob = Blob::new_checked(&bytes[..]).map_err(|e| e.to_string())?;
    let settings = Settings::from_blob(&blob);
    let clock = TickClock::per_second(60.0, &settings, blob.fields());
    let scales = LayerScales::of(blob.fields(), 128, &settings, clock);
    let mut layer =
        Disturbance::<128, 32, 32>::new(scales, DEFAULT_DAMPING_Q16).map_err(|e| e.to_string())?;
    let mut rng = SplitMix64::new(25);
    let mut grids = [[[0i32; 32]; 32]; 2];
    for v in grids.iter_mut().flatten().flatten() {
        *v = (((rng.next_u64() % 4000) as i32 - 2000) | 1) << UNIT_BITS;
    }
    layer.set_state(&grids[0], &grids[1]);
    let surge = Surge::<128, 128, 256>::new(blob, settings).map_err(|e| e.to_string())?;
    let mut field = Disturbed::new(surge, layer, clock).map_err(|e| e.to_string())?;
    for _ in 0..3 {
        field.step().map_err(|e| e.to_string())?;
    }
    let points: Vec<(i32, i32)> = (0..1024)
        .map(|_| ((rng.next_u64() % (128 << 16)) as i32, (rng.next_u64() % (128 << 16)) as i32))
        .collect();
    let time = |name: &str, per: usize, f: &mut dyn FnMut(usize) -> i64| {
        let start = Instant::now();
        let mut sum = 0i64;
        for i in 0..per {
            sum += f(i);
        }
        let ns = start.elapsed().as_nanos() as f64 / per as f64;
        black_box(sum);
        println!("{name}: {ns:.0} ns");
    };
    time("velocity_at per query", queries, &mut |i| {
        let (x, z) = points[i % points.len()];
        field.velocity_at(x, z).unwrap_or(0) as i64
    });
    time("footprint_height (3 x 7 cells) per query", queries, &mut |i| {
        let (x, z) = points[i % points.len()];
        field.footprint_height(x, z, 3 << 16, 1 << 16).unwrap_or(0) as i64
    });
    time("disturbed height_at per query", queries, &mut |i| {
        let (x, z) = points[i % points.len()];
        field.height_at(x, z).unwrap_or(0) as i64
    });
    let ticks = (queries / 20).max(1);
    let (_, mut layer) = field.into_parts();
    layer.set_state(&grids[0], &grids[1]);
    let mut row = [0i16; 128];
    time("layer step, 32 x 32, every cell active", ticks, &mut |_| layer.step().saturated as i64);
    layer.set_state(&grids[0], &grids[1]);
    time("layer added to the 128 rows", ticks, &mut |_| {
        (0..128).map(|m| layer.add_to_row(m, black_box(&mut row)) as i64).sum()
    });
    Ok(())
}
