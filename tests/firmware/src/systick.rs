//! The SysTick instruction counter both firmware binaries use (`src/main.rs` declares it as a
//! module, `src/bin/variants.rs` includes it with `#[path]`): under
//! `qemu -icount shift=0` SysTick advances one tick per fixed number of instructions, which
//! [`start`] calibrates. The including crate provides `fail`.
use core::arch::asm;
use core::hint::black_box;
use core::sync::atomic::{Ordering, compiler_fence};

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_semihosting::hprintln;

/// SysTick reload: the full 24-bit range.
const RELOAD: u32 = 0x00FF_FFFF;
/// Iterations of the calibration loop (two instructions each: `subs`, `bne`).
const CALIBRATION_ITERATIONS: u32 = 1_000_000;

/// What [`start`] measured.
pub struct Calibration {
    /// Ticks of an empty window (subtracted from every measurement).
    pub empty: u32,
    /// Instructions per tick, the nearest integer ratio (40 expected with the 25 MHz clock
    /// and `-icount shift=0`).
    pub per_tick: u32,
}

/// Starts SysTick on the core clock over its full range and calibrates it: ticks of an
/// empty window, and of a loop of known instruction count; prints both and
/// `instructions_per_tick=` (which the run scripts check). Fails if SysTick does not advance.
pub fn start(syst: &mut SYST) -> Calibration {
    syst.disable_interrupt();
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(RELOAD);
    syst.clear_current();
    syst.enable_counter();
    let (empty, ()) = ticks(syst, || ());
    let (loop_ticks, ()) = ticks(syst, || counted_loop(black_box(CALIBRATION_ITERATIONS)));
    let net = loop_ticks.saturating_sub(empty);
    if net == 0 {
        super::fail(format_args!("SysTick does not advance (run QEMU with -icount shift=0)"));
    }
    let per_tick = (2 * CALIBRATION_ITERATIONS + net / 2) / net;
    hprintln!(
        "systick: empty window {} ticks; {} loop instructions = {} ticks",
        empty,
        2 * CALIBRATION_ITERATIONS,
        loop_ticks
    );
    hprintln!("instructions_per_tick={}", per_tick);
    Calibration { empty, per_tick }
}

/// Ticks SysTick counted down during `f`, with the counter restarted from `RELOAD` first.
/// Fails (rather than guessing) if the counter wrapped.
pub fn ticks<R>(syst: &mut SYST, f: impl FnOnce() -> R) -> (u32, R) {
    syst.clear_current();
    // Writing CVR reloads it on the next tick; wait for that, then clear COUNTFLAG.
    while SYST::get_current() == 0 {}
    let _ = syst.has_wrapped();
    compiler_fence(Ordering::SeqCst);
    let start = SYST::get_current();
    compiler_fence(Ordering::SeqCst);
    let r = black_box(f());
    compiler_fence(Ordering::SeqCst);
    let end = SYST::get_current();
    compiler_fence(Ordering::SeqCst);
    if syst.has_wrapped() {
        super::fail(format_args!("SysTick wrapped: the measured code ran longer than 2^24 ticks"));
    }
    (start - end, r)
}

/// Runs exactly `2 * n` instructions (plus the few that set the register up).
#[inline(never)]
fn counted_loop(n: u32) {
    // SAFETY: a register-only countdown loop; touches neither memory nor the stack.
    unsafe {
        asm!("2:", "subs {n}, #1", "bne 2b", n = inout(reg) n => _, options(nomem, nostack));
    }
}
