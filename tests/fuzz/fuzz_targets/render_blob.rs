//! Any bytes that parse as a blob: the host plays it (any scene, any supported size) and the
//! renderer draws it in perspective and top-down into a small image, returning errors but
//! never panicking (issue 13: the renderer panicked on blobs that passed the CRC).
#![no_main]

#[path = "valid_crc.rs"]
mod valid_crc;

use libfuzzer_sys::fuzz_target;
use waveslice::blob_render::field_view;
use waveslice_player::player;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings};
use waveslice_render::{Camera, PngTarget, RenderOptions, render_perspective, render_top_down};

fuzz_target!(|data: &[u8]| {
    // Inputs that only fail the CRC teach nothing: the fuzzer's mutations get a valid CRC, so
    // they reach the header ranges, the counts, the scene block, the map and the players.
    let data = &valid_crc::with_valid_crc(data)[..];
    let Ok(blob) = Blob::new_checked(data) else { return };
    let fields = *blob.fields();
    let Ok(mut animator) = player(blob, Settings::from_blob(&blob)) else { return };
    for tau in [0u32, 70_000, u32::MAX] {
        animator.set_clock(U16F16::from_bits(tau));
        let metres = animator.field().metres_filled(fields.rest_level, fields.height_quantum);
        let view = field_view(&fields, &metres);
        if view.validate().is_err() {
            continue;
        }
        let Ok(mut image) = PngTarget::new(32, 18) else { return };
        let options = RenderOptions::default();
        if let Ok(camera) = Camera::overview(&view) {
            let Ok(()) = render_perspective(&mut image, &view, &[], &camera, &options);
        }
        let Ok(()) = render_top_down(&mut image, &view, &[], &options);
    }
});
