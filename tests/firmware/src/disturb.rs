//! The disturbance layer on the Cortex-M4: the scripted sequence's digest on the tiny fixture
//! (`waveslice_goldens::disturbance_digest`, compiled for this target), and the layer's cost
//! at the paper's 128 × 128 mesh: instructions of one tick's step and of adding it to all 128
//! rows, with every grid cell nonzero (the worst case: no span is skipped), its RAM, and the
//! instructions of `velocity_at`, `footprint_height` and the disturbed `height_at` per query.
//!
//! Prints `disturbance_digest=0x…`, `disturbance_step_instructions=`,
//! `disturbance_rows_instructions=`, `disturbance_instructions_per_frame=` (their sum),
//! `disturbance_ram_bytes=`, `velocity_instructions_per_query=`,
//! `footprint_instructions_per_query=` and `disturbed_height_at_instructions_per_query=`.

use core::hint::black_box;

use cortex_m::peripheral::SYST;
use cortex_m_semihosting::hprintln;
use waveslice_core::disturbance::{
    DEFAULT_DAMPING_Q16, Disturbance, Disturbed, LayerScales, TickClock, UNIT_BITS,
};
use waveslice_core::rng::SplitMix64;
use waveslice_core::{Blob, Settings, Surge};
use waveslice_goldens::disturbance_digest;

use crate::exit::fail;
use crate::systick::ticks;

/// The paper-sized layer: a 32 × 32 grid over the 128 × 128 mesh (4 × 4 mesh cells per grid cell).
type PaperLayer = Disturbance<128, 32, 32>;

/// Replays the script on `tiny` and measures the layer on `paper` (a surge blob); returns the
/// script's digest.
pub fn run(syst: &mut SYST, empty: u32, per_tick: u32, tiny: &'static [u8], paper: &'static [u8]) -> u64 {
    let digest = match disturbance_digest(black_box(tiny)) {
        Ok(d) => d,
        Err(e) => fail(format_args!("disturbance_digest: {}", e)),
    };
    hprintln!("disturbance_digest={:#018x}", digest);

    let blob = match Blob::new_checked(black_box(paper)) {
        Ok(b) => b,
        Err(e) => fail(format_args!("paper surge: Blob::new_checked: {:?}", e)),
    };
    let settings = Settings::from_blob(&blob);
    let clock = TickClock::per_second(60.0, &settings, blob.fields());
    let scales = LayerScales::of(blob.fields(), 128, &settings, clock);
    let mut layer = match PaperLayer::new(scales, DEFAULT_DAMPING_Q16) {
        Ok(l) => l,
        Err(e) => fail(format_args!("paper layer: {:?}", e)),
    };
    // Every cell nonzero, within ±2000 quanta.
    let mut rng = SplitMix64::new(25);
    let mut grids = [[[0i32; 32]; 32]; 2];
    for v in grids.iter_mut().flatten().flatten() {
        *v = (((rng.next_u64() % 4000) as i32 - 2000) | 1) << UNIT_BITS;
    }
    layer.set_state(&grids[0], &grids[1]);
    let mut worst_step = 0;
    let mut worst_rows = 0;
    let mut row = [0i16; 128];
    for _ in 0..4 {
        let (t, _) = ticks(syst, || black_box(&mut layer).step());
        worst_step = worst_step.max(t.saturating_sub(empty));
        let (t, ()) = ticks(syst, || {
            let l = black_box(&layer);
            for m in 0..128 {
                l.add_to_row(m, black_box(&mut row));
            }
        });
        worst_rows = worst_rows.max(t.saturating_sub(empty));
    }
    let (ax, az, keep) = layer.coefficients();
    hprintln!(
        "disturbance: Disturbance<128, 32, 32> {} bytes, kx = {}/{}, kz = {}/{}, Courant {} per mille, every cell active",
        core::mem::size_of::<PaperLayer>(),
        ax,
        keep,
        az,
        keep,
        (layer.courant() * 1000.0) as u32
    );
    hprintln!("disturbance_step_instructions={}", worst_step * per_tick);
    hprintln!("disturbance_rows_instructions={}", worst_rows * per_tick);
    hprintln!("disturbance_instructions_per_frame={}", (worst_step + worst_rows) * per_tick);
    hprintln!("disturbance_ram_bytes={}", core::mem::size_of::<PaperLayer>());

    // The motion queries on the paper-sized surge with the active layer, at tick 3.
    let surge = match Surge::<128, 128, 256>::new(blob, settings) {
        Ok(s) => s,
        Err(e) => fail(format_args!("paper surge: {:?}", e)),
    };
    let mut field = match Disturbed::new(surge, layer, clock) {
        Ok(f) => f,
        Err(e) => fail(format_args!("paper disturbed: {:?}", e)),
    };
    for _ in 0..3 {
        if field.step().is_err() {
            fail(format_args!("paper disturbed: step"));
        }
    }
    const POINTS: i32 = 16;
    let point = |p: i32| (p * 520_000 + 70_000, (p * 7 % POINTS) * 510_000 + 90_000);
    let (t, sum) = ticks(syst, || {
        let f = black_box(&mut field);
        (0..POINTS).map(|p| f.velocity_at(point(p).0, point(p).1).unwrap_or(0)).sum::<i32>()
    });
    black_box(sum);
    hprintln!("velocity_instructions_per_query={}", t.saturating_sub(empty) * per_tick / POINTS as u32);
    let (t, sum) = ticks(syst, || {
        let f = black_box(&mut field);
        (0..POINTS)
            .map(|p| f.footprint_height(point(p).0, point(p).1, 3 << 16, 1 << 16).unwrap_or(0) as i32)
            .sum::<i32>()
    });
    black_box(sum);
    hprintln!("disturbance: footprint_height over 3 rows of 7 cells (half-sizes 3 x 1 cells)");
    hprintln!("footprint_instructions_per_query={}", t.saturating_sub(empty) * per_tick / POINTS as u32);
    let (t, sum) = ticks(syst, || {
        let f = black_box(&mut field);
        (0..POINTS)
            .map(|p| waveslice_core::HeightField::height_at(f, point(p).0, point(p).1).unwrap_or(0) as i32)
            .sum::<i32>()
    });
    black_box(sum);
    hprintln!(
        "disturbed_height_at_instructions_per_query={}",
        t.saturating_sub(empty) * per_tick / POINTS as u32
    );
    digest
}
