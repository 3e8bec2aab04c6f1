//! Cortex-M4 determinism check of `waveslice-core` (QEMU `mps2-an386`).
//!
//! Plays the committed fixture `tests/fixtures/tiny.wsb` with `Surge::<16, 16, 32>` at the
//! `DIGEST_CLOCKS` of `waveslice_goldens`, hashes the heights exactly as `heights_digest` in
//! `tests/tests/it/determinism.rs` does (FNV-1a 64 over i16 LE, row-major), and compares with
//! the golden digest the host test pins (the same constant of `waveslice_goldens`). It then replays the core's artificial splashes on the
//! same clocks and hashes them as `splashes_digest` there does, against `GOLDEN_SPLASHES`.
//! It also counts the instructions of one frame
//! (`set_clock` + `fill`) with SysTick, which under `qemu -icount shift=0` advances one tick
//! per 40 executed instructions (25 MHz processor clock, 1 ns of virtual time per
//! instruction); the ratio is measured at start-up on a loop of known length, not assumed.
//!
//! It then queries `height_at` on a fixed grid at the same clocks, hashes the heights as
//! `height_at_digest` does, against `GOLDEN_HEIGHT_AT`, and counts instructions per query; the
//! same on the paper-sized surge (`GOLDEN_PAPER_HEIGHT_AT`); and hashes `normals_row` of every
//! row against `GOLDEN_NORMALS`. The lean whirlpool must give the whirlpool's digests. The
//! scripted disturbance sequence must give `GOLDEN_DISTURBANCE`, and the layer's cost at the
//! paper's size is printed (`disturb.rs`).
//!
//! Output (semihosting): `digest=0x…`, `height_at_digest=0x…`, `splash_digest=0x…`,
//! `instructions_per_frame=…`, `instructions_per_query=…` and details; exit status success only if every digest matches.
#![no_std]
#![no_main]

use core::hint::black_box;

use cortex_m::peripheral::SYST;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{
    ArtificialSplashes, Blob, FramePolicy, HeightField, LeanWhirlpool, Ripple, Settings, Surge, Whirlpool,
};
// The goldens and the clocks, settings and hash they are taken with: the host tests' copy.
use waveslice_goldens::{
    DIGEST_CLOCKS, DIGEST_SPLASH_CAPACITY, DIGEST_SPLASH_STEP_Q16, DIGEST_SPLASHES, FNV_OFFSET, GOLDEN_BLOB_LEN,
    GOLDEN_HEIGHT_AT, GOLDEN_HEIGHTS, GOLDEN_NORMALS, GOLDEN_PAPER_HEIGHT_AT, GOLDEN_PAPER_RIPPLE,
    GOLDEN_PAPER_SURGE, GOLDEN_PAPER_SURGE_FAST, GOLDEN_PAPER_WHIRLPOOL, GOLDEN_RIPPLE, GOLDEN_SPLASHES,
    GOLDEN_WHIRLPOOL, PAPER_QUERY_GRID, PAPER_QUERY_GRID_STEP_Q16, PAPER_RIPPLE_RING, PAPER_SURGE_FAST_SPEED_Q16,
    GOLDEN_DISTURBANCE, QUERY_GRID, QUERY_GRID_STEP_Q16, TINY_RIPPLE_RING, fnv1a64,
};

mod disturb;
mod systick;
mod exit;
use exit::fail;
use systick::ticks;

/// The fixture, at whatever alignment the linker gives it (the core parses any alignment).
static FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny.wsb");
static RIPPLE_FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny-ripple.wsb");
static WHIRLPOOL_FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny-whirlpool.wsb");

// The paper-sized fixtures, baked by build.rs (`waveslice_bake::presets::paper_fixture`).
static PAPER_SURGE: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/paper-surge.wsb"));
static PAPER_RIPPLE: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/paper-ripple.wsb"));
static PAPER_WHIRLPOOL: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/paper-whirlpool.wsb"));
// Every blob must fit the 4 MiB of code memory with the program: refused at compile time.
const _: () = assert!(
    PAPER_SURGE.len() + PAPER_RIPPLE.len() + PAPER_WHIRLPOOL.len() + 64 * 1024 <= 4 * 1024 * 1024,
    "the paper-sized fixtures do not fit the mps2-an386's 4 MiB of flash"
);

/// `height_at_digest` / `query_grid_digest` of `tests/tests/it/determinism.rs`: the heights at
/// the `grid × grid` points `(i · step, j · step)` at every `DIGEST_CLOCKS` clock. Also counts
/// the instructions of each clock's grid of queries (after its `set_clock`, which is not
/// counted) and prints the slowest clock's mean per query as `{name}=`.
fn query_digest<const N: usize, const M: usize, const K: usize>(
    syst: &mut SYST,
    empty: u32,
    per_tick: u32,
    name: &str,
    animator: &mut Surge<'_, N, M, K>,
    (grid, step): (usize, i32),
) -> u64 {
    let mut h = FNV_OFFSET;
    let mut worst = 0u32;
    let mut values = [0i16; 16 * 16];
    let points = grid * grid;
    if points > values.len() {
        fail(format_args!("{}: a query grid of {} points", name, points));
    }
    for &tau in DIGEST_CLOCKS.iter() {
        animator.set_clock(U16F16::from_bits(tau));
        let (t, ()) = ticks(syst, || {
            let a = black_box(&*animator);
            for (p, v) in values.iter_mut().take(points).enumerate() {
                let (x, z) = ((p % grid) as i32 * step, (p / grid) as i32 * step);
                *v = a.height_at(black_box(x), black_box(z)).unwrap_or(i16::MIN);
            }
        });
        worst = worst.max(t.saturating_sub(empty));
        for v in black_box(&values).iter().take(points) {
            h = fnv1a64(h, &v.to_le_bytes());
        }
    }
    hprintln!("{}: slowest clock's {} queries {} ticks", name, points, worst);
    hprintln!("{}={}", name, (worst * per_tick + points as u32 / 2) / points as u32);
    h
}

/// `normals_digest` of `tests/tests/it/determinism.rs`: `normals_row` of every row at every
/// `DIGEST_CLOCKS` clock, x, y, z of each normal; prints the slowest clock's instructions for
/// all rows' normals as `normals_instructions_per_frame=`.
fn normals_digest(syst: &mut SYST, empty: u32, per_tick: u32, animator: &mut Surge<'_, 16, 16, 32>) -> u64 {
    let scale = animator.slope_scale();
    let mut h = FNV_OFFSET;
    let mut worst = 0u32;
    let mut normals = [[[0i16; 3]; 16]; 16];
    for &tau in DIGEST_CLOCKS.iter() {
        animator.set_clock(U16F16::from_bits(tau));
        let (t, ()) = ticks(syst, || {
            let a = black_box(&mut *animator);
            for (m, row) in normals.iter_mut().enumerate() {
                let _ = a.normals_row(m, scale, row);
            }
        });
        worst = worst.max(t.saturating_sub(empty));
        for c in black_box(&normals).iter().flatten().flatten() {
            h = fnv1a64(h, &c.to_le_bytes());
        }
    }
    hprintln!("normals_instructions_per_frame={}", worst * per_tick);
    h
}

#[entry]
fn main() -> ! {
    // SAFETY: the only user of the core peripherals, before anything else runs.
    let mut p = unsafe { cortex_m::Peripherals::steal() };
    let syst = &mut p.SYST;
    let calibration = systick::start(syst);
    let (empty, per_tick) = (calibration.empty, calibration.per_tick);

    let bytes: &'static [u8] = black_box(FIXTURE);
    if bytes.len() != GOLDEN_BLOB_LEN {
        fail(format_args!("fixture is {} bytes, expected {}", bytes.len(), GOLDEN_BLOB_LEN));
    }
    let blob = match Blob::new_checked(bytes) {
        Ok(b) => b,
        Err(e) => fail(format_args!("Blob::new_checked: {:?}", e)),
    };
    let mut animator = match Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)) {
        Ok(a) => a,
        Err(e) => fail(format_args!("Surge::new: {:?}", e)),
    };
    hprintln!(
        "fixture: {} bytes at {:p}; Surge<16,16,32> is {} bytes",
        bytes.len(),
        bytes.as_ptr(),
        core::mem::size_of_val(&animator)
    );

    let mut h = FNV_OFFSET;
    let mut field = [[0i16; 16]; 16];
    let mut frame_ticks = [0u32; DIGEST_CLOCKS.len()];
    for (i, &tau) in DIGEST_CLOCKS.iter().enumerate() {
        let (t, _report) = ticks(syst, || {
            let a = black_box(&mut animator);
            a.set_clock(U16F16::from_bits(black_box(tau)));
            a.fill(black_box(&mut field))
        });
        frame_ticks[i] = t.saturating_sub(empty);
        for row in black_box(&field) {
            for v in row {
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
    }

    for (&tau, &t) in DIGEST_CLOCKS.iter().zip(&frame_ticks) {
        hprintln!("frame tau={}: {} ticks = {} instructions", tau, t, t * per_tick);
    }
    let max = frame_ticks.iter().copied().max().unwrap_or(0);
    let min = frame_ticks.iter().copied().min().unwrap_or(0);
    hprintln!("instructions_per_frame_min={}", min * per_tick);
    // The figure reported: the slowest of the six frames (resolution: one tick).
    hprintln!("instructions_per_frame={}", max * per_tick);
    hprintln!("digest={:#018x}", h);
    let height_at = query_digest(
        syst,
        empty,
        per_tick,
        "instructions_per_query",
        &mut animator,
        (QUERY_GRID, QUERY_GRID_STEP_Q16),
    );
    hprintln!("height_at_digest={:#018x}", height_at);
    let normals = normals_digest(syst, empty, per_tick, &mut animator);
    hprintln!("normals_digest={:#018x}", normals);
    let splash = splashes_digest(&mut animator);
    hprintln!("splash_digest={:#018x}", splash);
    let ripple = scene_digest::<16, _, _>(syst, empty, per_tick, "ripple", RIPPLE_FIXTURE, |blob| {
        Ripple::<16, 16, 32, 2, TINY_RIPPLE_RING>::new(blob, Settings::from_blob(&blob))
    });
    let whirlpool = scene_digest::<16, _, _>(syst, empty, per_tick, "whirlpool", WHIRLPOOL_FIXTURE, |blob| {
        Whirlpool::<16, 16, 32>::new(blob, Settings::from_blob(&blob))
    });
    let lean = scene_digest::<16, _, _>(syst, empty, per_tick, "lean_whirlpool", WHIRLPOOL_FIXTURE, |blob| {
        LeanWhirlpool::<16, 16, 32>::new(blob, Settings::from_blob(&blob))
    });
    let paper = [
        scene_digest::<128, _, _>(syst, empty, per_tick, "paper_surge", PAPER_SURGE, |blob| {
            Surge::<128, 128, 256>::new(blob, Settings::from_blob(&blob))
        }),
        scene_digest::<128, _, _>(syst, empty, per_tick, "paper_ripple", PAPER_RIPPLE, |blob| {
            Ripple::<128, 128, 256, 2, PAPER_RIPPLE_RING>::new(blob, Settings::from_blob(&blob))
        }),
        scene_digest::<128, _, _>(syst, empty, per_tick, "paper_whirlpool", PAPER_WHIRLPOOL, |blob| {
            Whirlpool::<128, 128, 128>::new(blob, Settings::from_blob(&blob))
        }),
    ];
    let paper_lean = scene_digest::<128, _, _>(syst, empty, per_tick, "paper_lean_whirlpool", PAPER_WHIRLPOOL, |blob| {
        LeanWhirlpool::<128, 128, 128>::new(blob, Settings::from_blob(&blob))
    });
    // The budget's worst case: at A = 256 frames per noise row (wrapping) neighbouring lines
    // rarely show the same frame, so the core's merging of shared frames saves next to nothing
    // and most rows take several passes.
    let paper_fast = scene_digest::<128, _, _>(syst, empty, per_tick, "paper_surge_fast", PAPER_SURGE, |blob| {
        let fast = Settings {
            speed: U16F16::from_bits(PAPER_SURGE_FAST_SPEED_Q16),
            policy: FramePolicy::Wrap,
            ..Settings::from_blob(&blob)
        };
        Surge::<128, 128, 256>::new(blob, fast)
    });
    // Point queries at the paper's size.
    let paper_height_at = {
        let blob = match Blob::new_checked(black_box(PAPER_SURGE)) {
            Ok(b) => b,
            Err(e) => fail(format_args!("paper surge: Blob::new_checked: {:?}", e)),
        };
        let mut animator = match Surge::<128, 128, 256>::new(blob, Settings::from_blob(&blob)) {
            Ok(a) => a,
            Err(e) => fail(format_args!("paper surge: {:?}", e)),
        };
        query_digest(
            syst,
            empty,
            per_tick,
            "paper_instructions_per_query",
            &mut animator,
            (PAPER_QUERY_GRID, PAPER_QUERY_GRID_STEP_Q16),
        )
    };
    hprintln!("paper_height_at_digest={:#018x}", paper_height_at);
    let disturbance = disturb::run(syst, empty, per_tick, FIXTURE, PAPER_SURGE);
    if disturbance != GOLDEN_DISTURBANCE {
        fail(format_args!(
            "scripted disturbance digest {:#018x} differs from the host's {:#018x}",
            disturbance, GOLDEN_DISTURBANCE
        ));
    }
    let extra = [paper_lean, paper_fast, paper_height_at, lean, normals];
    let want = [GOLDEN_PAPER_WHIRLPOOL, GOLDEN_PAPER_SURGE_FAST, GOLDEN_PAPER_HEIGHT_AT, GOLDEN_WHIRLPOOL, GOLDEN_NORMALS];
    if extra != want {
        fail(format_args!(
            "lean whirlpool (paper, tiny), no-shared-frames surge, paper height_at, normals digests {:#018x?} differ from the host's {:#018x?}",
            extra, want
        ));
    }
    if paper != [GOLDEN_PAPER_SURGE, GOLDEN_PAPER_RIPPLE, GOLDEN_PAPER_WHIRLPOOL] {
        fail(format_args!(
            "paper-sized digests {:#018x}, {:#018x}, {:#018x} differ from the host's {:#018x}, {:#018x}, {:#018x}",
            paper[0], paper[1], paper[2], GOLDEN_PAPER_SURGE, GOLDEN_PAPER_RIPPLE, GOLDEN_PAPER_WHIRLPOOL
        ));
    }
    if ripple != GOLDEN_RIPPLE || whirlpool != GOLDEN_WHIRLPOOL {
        fail(format_args!(
            "scene digests {:#018x} (ripple) and {:#018x} (whirlpool) differ from the host's {:#018x} and {:#018x}",
            ripple, whirlpool, GOLDEN_RIPPLE, GOLDEN_WHIRLPOOL
        ));
    }
    if height_at != GOLDEN_HEIGHT_AT {
        fail(format_args!(
            "height_at digest {:#018x} differs from the host's {:#018x}",
            height_at, GOLDEN_HEIGHT_AT
        ));
    }
    if h == GOLDEN_HEIGHTS && splash == GOLDEN_SPLASHES {
        hprintln!(
            "OK: digests match the host's golden {:#018x} and {:#018x}",
            GOLDEN_HEIGHTS,
            GOLDEN_SPLASHES
        );
        debug::exit(debug::EXIT_SUCCESS);
    } else {
        hprintln!(
            "FAIL: digests differ from the host's golden {:#018x} (heights) or {:#018x} (splashes)",
            GOLDEN_HEIGHTS,
            GOLDEN_SPLASHES
        );
        debug::exit(debug::EXIT_FAILURE);
    }
    loop {
        cortex_m::asm::bkpt();
    }
}

/// `field_digest` of `tests/src/lib.rs` for one scene fixture: every height of every row at
/// each clock, FNV-1a 64; prints `{name}_digest=`, the animator's size and the slowest frame's
/// instructions.
fn scene_digest<const N: usize, H: HeightField<N>, E: core::fmt::Debug>(
    syst: &mut SYST,
    empty: u32,
    per_tick: u32,
    name: &str,
    fixture: &'static [u8],
    build: impl FnOnce(Blob<&'static [u8]>) -> Result<H, E>,
) -> u64 {
    let blob = match Blob::new_checked(black_box(fixture)) {
        Ok(b) => b,
        Err(e) => fail(format_args!("{} fixture: Blob::new_checked: {:?}", name, e)),
    };
    let mut animator = match build(blob) {
        Ok(a) => a,
        Err(e) => fail(format_args!("{} animator: {:?}", name, e)),
    };
    let mut h = FNV_OFFSET;
    let mut slowest = 0;
    let mut row = [0i16; N];
    for &tau in DIGEST_CLOCKS.iter() {
        let (t, ()) = ticks(syst, || {
            let a = black_box(&mut animator);
            a.set_clock(U16F16::from_bits(black_box(tau)));
            for m in 0..a.rows() {
                let _ = a.row(m, black_box(&mut row));
            }
        });
        slowest = slowest.max(t.saturating_sub(empty));
        // The digest recomputes the rows outside the timed window (the timed loop overwrote them).
        animator.set_clock(U16F16::from_bits(tau));
        for m in 0..animator.rows() {
            let _ = animator.row(m, &mut row);
            for v in row {
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
    }
    hprintln!(
        "{}: {} bytes of blob, animator {} bytes; {}_instructions_per_frame={}",
        name,
        fixture.len(),
        core::mem::size_of::<H>(),
        name,
        slowest * per_tick
    );
    hprintln!("{}_digest={:#018x}", name, h);
    h
}

/// `splashes_digest` of `tests/tests/it/determinism.rs`: at each clock (tick i) advance, spawn
/// around every slice's real splashes, hash live and dropped counts and every position.
fn splashes_digest(animator: &mut Surge<'_, 16, 16, 32>) -> u64 {
    let mut splashes = match ArtificialSplashes::<DIGEST_SPLASH_CAPACITY>::new(DIGEST_SPLASHES) {
        Ok(s) => s,
        Err(e) => fail(format_args!("ArtificialSplashes::new: {:?}", e)),
    };
    let mut h = FNV_OFFSET;
    for (tick, &tau) in DIGEST_CLOCKS.iter().enumerate() {
        animator.set_clock(U16F16::from_bits(black_box(tau)));
        splashes.advance(U16F16::from_bits(DIGEST_SPLASH_STEP_Q16));
        splashes.spawn_from_animator(animator, tick as u32);
        h = fnv1a64(h, &(splashes.particles().len() as u32).to_le_bytes());
        h = fnv1a64(h, &splashes.dropped().to_le_bytes());
        for (slice, position) in splashes.positions() {
            h = fnv1a64(h, &slice.to_le_bytes());
            for c in position {
                h = fnv1a64(h, &c.to_le_bytes());
            }
        }
    }
    h
}

