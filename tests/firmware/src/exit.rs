//! How a firmware binary stops: a failed check or a panic prints `FAIL: …` over semihosting
//! and exits QEMU with a failure status, which `run.sh` reports.

use core::panic::PanicInfo;

use cortex_m_semihosting::{debug, hprintln};

/// Prints `FAIL: args` and exits QEMU with a failure status.
pub fn fail(args: core::fmt::Arguments) -> ! {
    hprintln!("FAIL: {}", args);
    stop()
}

#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    hprintln!("FAIL: panic: {}", info);
    stop()
}

fn stop() -> ! {
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::bkpt();
    }
}
