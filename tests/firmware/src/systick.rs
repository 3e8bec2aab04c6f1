//! The SysTick instruction counter both firmware checks use (`tests/firmware` and
//! `tests/firmware-variants` include this file with `#[path]`): under
//! `qemu -icount shift=0` SysTick advances one tick per fixed number of instructions, which
//! `counted_loop` calibrates. The including crate provides `fail`.
use core::arch::asm;
use core::hint::black_box;
use core::sync::atomic::{Ordering, compiler_fence};

use cortex_m::peripheral::SYST;

/// SysTick reload: the full 24-bit range.
pub const RELOAD: u32 = 0x00FF_FFFF;
/// Iterations of the calibration loop (two instructions each: `subs`, `bne`).
pub const CALIBRATION_ITERATIONS: u32 = 1_000_000;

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
pub fn counted_loop(n: u32) {
    // SAFETY: a register-only countdown loop; touches neither memory nor the stack.
    unsafe {
        asm!("2:", "subs {n}, #1", "bne 2b", n = inout(reg) n => _, options(nomem, nostack));
    }
}
