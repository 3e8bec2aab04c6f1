//! Cortex-M4 instructions per frame of every core variant of the benches' speed-against-accuracy
//! chart (QEMU `mps2-an386`, `-icount shift=0`).
//!
//! For each blob the build script baked (`waveslice_benches::CORE_VARIANTS`), plays one frame
//! (`set_clock` + `fill`, as the digests binary counts it) at each of the chart's 8 accuracy clocks
//! τ = 0.37 + 1.93 i noise rows and counts the instructions with SysTick, whose ratio to
//! instructions is measured at start-up on a loop of known length (40 with the 25 MHz clock).
//! Prints `variant=<criterion id>|instructions_per_frame=<slowest of the 8>` per variant and
//! `variants_done=<count>`; `tests/firmware/run.sh variants` turns that into
//! `benches/out/m4_variants.csv`. Not a correctness check: the digests binary (`src/main.rs`)
//! owns the digests. Built only with the `variants` feature, whose build script bakes the blobs.
#![no_std]
#![no_main]

use core::hint::black_box;

use cortex_m::peripheral::SYST;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings, Surge};

#[path = "../systick.rs"]
mod systick;
#[path = "../exit.rs"]
mod exit;
use exit::fail;
use systick::ticks;

include!(concat!(env!("OUT_DIR"), "/variants.rs"));

/// Mesh side of every variant (the chart's 128 × 128).
const N: usize = 128;
/// Accuracy clocks of the chart (`waveslice_benches::accuracy_clocks`).
const CLOCKS: usize = 8;

/// The chart's clock i in Q16.16: `U16F16::from_num(0.37 + 1.93 i)` (round to nearest, as
/// `fixed`'s `from_num` of an f64 does).
fn clock(i: usize) -> U16F16 {
    U16F16::from_num(0.37 + 1.93 * i as f64)
}

/// The slowest of the 8 frames of one variant, in ticks (the empty window subtracted).
fn slowest_frame<const K: usize>(syst: &mut SYST, empty: u32, id: &str, bytes: &'static [u8]) -> u32 {
    let blob = match Blob::new_checked(black_box(bytes)) {
        Ok(b) => b,
        Err(e) => fail(format_args!("{}: Blob::new_checked: {:?}", id, e)),
    };
    let mut animator = match Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)) {
        Ok(a) => a,
        Err(e) => fail(format_args!("{}: Surge::new: {:?}", id, e)),
    };
    let mut field = [[0i16; N]; N];
    let mut worst = 0;
    for i in 0..CLOCKS {
        let (t, _report) = ticks(syst, || {
            let a = black_box(&mut animator);
            a.set_clock(black_box(clock(i)));
            a.fill(black_box(&mut field))
        });
        worst = worst.max(t.saturating_sub(empty));
    }
    black_box(&field);
    worst
}

#[entry]
fn main() -> ! {
    // SAFETY: the only user of the core peripherals, before anything else runs.
    let mut p = unsafe { cortex_m::Peripherals::steal() };
    let syst = &mut p.SYST;
    let calibration = systick::start(syst);
    let (empty, per_tick) = (calibration.empty, calibration.per_tick);

    for &(id, k, bytes) in VARIANTS {
        let worst = match k {
            256 => slowest_frame::<256>(syst, empty, id, bytes),
            128 => slowest_frame::<128>(syst, empty, id, bytes),
            _ => fail(format_args!("{}: K = {} has no Surge instance here", id, k)),
        };
        hprintln!("variant={}|bytes={}|instructions_per_frame={}", id, bytes.len(), worst * per_tick);
    }
    hprintln!("variants_done={}", VARIANTS.len());
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::bkpt();
    }
}


