//! Instruction-count probe of the animation step, for `valgrind --tool=callgrind`, which counts
//! instructions deterministically even on a busy machine (criterion measures time).
//!
//! `cargo build --release -p waveslice-bake --example frame_cost &&
//!  valgrind --tool=callgrind --toggle-collect='*Surge*fill*' target/release/examples/frame_cost 50`
use waveslice_bake::baker::bake_sequence;
use waveslice_bake::presets::synthetic_settings;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings, Surge};
use waveslice_frames::{FrameSequence, synthetic::SyntheticWave};

fn main() {
    let frames: u32 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(50);
    let wave = SyntheticWave::default();
    let sequence = FrameSequence { scales: wave.scales(), frames: wave.frames() };
    let (bytes, _) = bake_sequence(&sequence, &synthetic_settings(sequence.frames.len())).expect("bake");
    let blob = Blob::new_checked(&bytes[..]).expect("blob");
    let mut animator =
        Box::new(Surge::<128, 128, 256>::new(blob, Settings::from_blob(&blob)).expect("animator"));
    let mut field = Box::new([[0i16; 128]; 128]);
    let mut checksum = 0i64;
    let mut fastest = std::time::Duration::MAX;
    for i in 0..frames {
        let start = std::time::Instant::now();
        animator.set_clock(U16F16::from_bits(i.wrapping_mul(20_011) % (16 << 16)));
        animator.fill(&mut field);
        fastest = fastest.min(start.elapsed());
        checksum += field[64][64] as i64;
    }
    // The fastest frame approximates an unloaded core (criterion gives the distribution).
    println!("{frames} frames, checksum {checksum}, fastest frame {fastest:?}");
}
