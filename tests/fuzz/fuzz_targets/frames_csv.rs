//! Any bytes as one frame file of a frames directory: `parse_frame_csv` must return the
//! particles or an error naming the line, never panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use waveslice_frames::{FrameScales, parse_frame_csv};

fuzz_target!(|data: &[u8]| {
    let scales = FrameScales { length_x: 1.6, dt: 0.01, rest_level: 0.12 };
    if let Ok(frame) = parse_frame_csv(data, Path::new("fuzz.csv"), &scales) {
        // What the reader accepts is inside the stated extent.
        for p in &frame.surface {
            assert!((0.0..=1.6).contains(&p[0]) && (p[1] - 0.12).abs() <= 1.6, "{p:?}");
        }
    }
});
