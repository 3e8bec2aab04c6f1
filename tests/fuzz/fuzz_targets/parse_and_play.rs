//! Any bytes: `Blob::new_checked` must refuse them or accept them, never panic; an accepted
//! blob must play (every clock, every row, every slice's splashes) without panicking, in
//! whichever of the three scenes' animators it was baked for.
#![no_main]

#[path = "valid_crc.rs"]
mod valid_crc;

use libfuzzer_sys::fuzz_target;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, HeightField, Ripple, Settings, Surge, Whirlpool};

const CLOCKS: [u32; 5] = [0, 1, 65_535, 1 << 20, u32::MAX];

fn play<const N: usize>(animator: &mut impl HeightField<N>) {
    let mut row = [0i16; N];
    for tau in CLOCKS {
        animator.set_clock(U16F16::from_bits(tau));
        for m in 0..animator.rows() + 1 {
            let _ = animator.row(m, &mut row);
        }
    }
}

fuzz_target!(|data: &[u8]| {
    // Inputs that only fail the CRC teach nothing: the fuzzer's mutations get a valid CRC, so
    // they reach the header ranges, the counts, the scene block, the map and the players.
    let data = &valid_crc::with_valid_crc(data)[..];
    let Ok(blob) = Blob::new_checked(data) else { return };
    let settings = Settings::from_blob(&blob);
    // The seed corpus holds 16 × 16, K = 32 fixtures; other sizes are refused by the animators.
    if let Ok(mut animator) = Surge::<16, 16, 32>::new(blob, settings) {
        play(&mut animator);
        for k in 0..32 {
            let _ = animator.slice_splashes(k).count();
        }
    }
    if let Ok(mut ripple) = Ripple::<16, 16, 32, 2, 8>::new(blob, settings) {
        play(&mut ripple);
    }
    if let Ok(mut whirlpool) = Whirlpool::<16, 16, 32>::new(blob, settings) {
        play(&mut whirlpool);
    }
});
