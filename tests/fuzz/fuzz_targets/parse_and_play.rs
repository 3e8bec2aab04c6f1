//! Any bytes: `Blob::new_checked` must refuse them or accept them, never panic; an accepted
//! blob must play (every clock, every row, every slice's splashes) without panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Animator, Blob, Settings};

fuzz_target!(|data: &[u8]| {
    let Ok(blob) = Blob::new_checked(data) else { return };
    // The seed corpus is the 16 × 16, K = 32 fixture; other sizes are refused by the animator.
    let Ok(mut animator) = Animator::<16, 16, 32>::new(blob, Settings::from_blob(&blob)) else { return };
    let mut field = [[0i16; 16]; 16];
    for tau in [0u32, 1, 65_535, 1 << 20, u32::MAX] {
        animator.set_clock(U16F16::from_bits(tau));
        animator.fill(&mut field);
        for k in 0..32 {
            let _ = animator.slice_splashes(k).count();
        }
    }
});
