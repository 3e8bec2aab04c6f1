//! Images in memory and on disk: sizes are checked, PNG and APNG files decode (with the `png`
//! crate) to the size, frame count and pixels written, and contact sheets lay tiles out.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::{PrimitiveStyle, Rectangle};
use waveslice_render::{ApngWriter, PngTarget, RenderError, caption, contact_sheet, write_apng};

/// A `width × height` image whose pixel (x, y) is (x, y, seed), so any mix-up shows.
fn gradient(width: u32, height: u32, seed: u8) -> PngTarget {
    let mut image = PngTarget::new(width, height).unwrap();
    let pixels = (0..height).flat_map(|y| {
        (0..width).map(move |x| Pixel(Point::new(x as i32, y as i32), Rgb888::new(x as u8, y as u8, seed)))
    });
    let Ok(()) = image.draw_iter(pixels);
    image
}

/// Decode every frame of the PNG at `path`: (width, height, frame count from acTL or 1, frames).
fn decode(path: &Path) -> (u32, u32, u32, Vec<Vec<u8>>) {
    let decoder = png::Decoder::new(BufReader::new(File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let info = reader.info();
    let (width, height) = (info.width, info.height);
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let frame_count = info.animation_control().map_or(1, |control| control.num_frames);
    let mut frames = Vec::new();
    for _ in 0..frame_count {
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        let output = reader.next_frame(&mut buffer).unwrap();
        assert_eq!((output.width, output.height), (width, height));
        buffer.truncate(output.buffer_size());
        frames.push(buffer);
    }
    (width, height, frame_count, frames)
}

#[test]
fn sizes_outside_one_to_8192_are_refused_with_the_size_named() {
    for (width, height) in [(0, 10), (10, 0), (0, 0), (8193, 10), (10, 8193), (u32::MAX, u32::MAX)] {
        let error = PngTarget::new(width, height).unwrap_err();
        assert!(matches!(error, RenderError::InvalidSize { .. }), "{width}×{height}: {error:?}");
        let message = error.to_string();
        assert!(message.contains(&format!("{width}×{height}")), "{message}");
    }
    assert!(PngTarget::new(8192, 1).is_ok());
    assert!(PngTarget::new(1, 1).is_ok());
}

#[test]
fn drawing_outside_the_image_is_clipped() {
    let mut image = PngTarget::new(4, 3).unwrap();
    let Ok(()) = Rectangle::new(Point::new(-2, -2), Size::new(4, 4))
        .into_styled(PrimitiveStyle::with_fill(Rgb888::RED))
        .draw(&mut image);
    assert_eq!(image.pixel(1, 1), Some(Rgb888::RED));
    assert_eq!(image.pixel(2, 1), Some(Rgb888::BLACK));
    assert_eq!(image.pixel(1, 2), Some(Rgb888::BLACK));
    assert_eq!(image.pixel(4, 0), None);
}

#[test]
fn a_saved_png_decodes_to_the_same_pixels() {
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("gradient.png");
    let image = gradient(37, 11, 200);
    image.save(&path).unwrap();
    let (width, height, frames, data) = decode(&path);
    assert_eq!((width, height, frames), (37, 11, 1));
    assert_eq!(data[0], image.as_rgb_bytes());
}

#[test]
fn an_apng_decodes_to_its_frames_in_order() {
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("animation.png");
    let frames: Vec<PngTarget> = (0..3).map(|seed| gradient(20, 9, seed * 50)).collect();
    write_apng(&path, &frames, 40).unwrap();
    let (width, height, count, data) = decode(&path);
    assert_eq!((width, height, count), (20, 9, 3));
    for (decoded, frame) in data.iter().zip(&frames) {
        assert_eq!(decoded.as_slice(), frame.as_rgb_bytes());
    }
}

/// The streaming writer (one frame in memory at a time) writes what `write_apng` writes, and
/// refuses a frame of another size, a frame past the declared count and an early finish.
#[test]
fn a_streamed_apng_decodes_to_its_frames_and_counts_are_enforced() {
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("streamed.png");
    let frames: Vec<PngTarget> = (0..4).map(|seed| gradient(12, 7, seed * 40)).collect();
    let mut writer = ApngWriter::create(&path, (12, 7), 4, 40).unwrap();
    assert!(matches!(
        writer.push(&gradient(7, 12, 0)),
        Err(RenderError::FrameSizeMismatch { index: 0, expected: (12, 7), found: (7, 12) })
    ));
    for frame in &frames {
        writer.push(frame).unwrap();
    }
    assert!(matches!(writer.push(&frames[0]), Err(RenderError::TooManyFrames { declared: 4 })));
    writer.finish().unwrap();
    let (width, height, count, data) = decode(&path);
    assert_eq!((width, height, count), (12, 7, 4));
    for (decoded, frame) in data.iter().zip(&frames) {
        assert_eq!(decoded.as_slice(), frame.as_rgb_bytes());
    }
    let mut short = ApngWriter::create(&directory.path().join("short.png"), (12, 7), 3, 40).unwrap();
    short.push(&frames[0]).unwrap();
    assert!(matches!(short.finish(), Err(RenderError::MissingFrames { declared: 3, pushed: 1 })));
    assert!(matches!(
        ApngWriter::create(&path, (0, 7), 3, 40),
        Err(RenderError::InvalidSize { width: 0, height: 7 })
    ));
}

#[test]
fn apng_input_is_checked_before_a_file_is_created() {
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("bad.png");
    assert!(matches!(write_apng(&path, &[], 40), Err(RenderError::NoFrames)));
    let mixed = [gradient(4, 4, 0), gradient(4, 4, 1), gradient(5, 4, 2)];
    let error = write_apng(&path, &mixed, 40).unwrap_err();
    assert!(
        matches!(error, RenderError::FrameSizeMismatch { index: 2, expected: (4, 4), found: (5, 4) }),
        "{error:?}"
    );
    assert!(matches!(write_apng(&path, &mixed[..2], 0), Err(RenderError::ZeroFrameDelay)));
    assert!(!path.exists(), "a refused animation left a file behind");
}

#[test]
fn an_unwritable_path_is_named_in_the_error() {
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("missing-directory").join("frame.png");
    let error = gradient(2, 2, 0).save(&path).unwrap_err();
    assert!(matches!(error, RenderError::Io { .. }), "{error:?}");
    assert!(error.to_string().contains("missing-directory"), "{error}");
    let error = write_apng(&path, &[gradient(2, 2, 0)], 10).unwrap_err();
    assert!(error.to_string().contains("missing-directory"), "{error}");
}

#[test]
fn a_contact_sheet_lays_out_tiles_and_captions() {
    let tiles: Vec<(String, PngTarget)> =
        (0..5).map(|seed| (format!("tile {seed}: HPF F = 0.3"), gradient(30, 20, 40 * seed))).collect();
    // A title short enough for one line of the 10-pixel font over the 68-pixel-wide content.
    let sheet = contact_sheet(&tiles, 2, "Fig 8").unwrap();
    // Two columns of 30-pixel cells with 8-pixel margins; three rows.
    assert_eq!(sheet.width(), 8 + 2 * (30 + 8));
    // Each tile is copied intact into its cell: tile 3 is row 1, column 1.
    let tile_origin = |index: u32| {
        let (column, row) = (index % 2, index / 2);
        let row_height = (sheet.height() - 8 - title_height()) / 3;
        (8 + column * 38, 8 + title_height() + row * row_height)
    };
    let (x0, y0) = tile_origin(3);
    for (x, y) in [(0, 0), (29, 0), (0, 19), (29, 19), (13, 7)] {
        assert_eq!(sheet.pixel(x0 + x, y0 + y), tiles[3].1.pixel(x, y), "tile 3 at ({x}, {y})");
    }
    // The caption under tile 0 is inked (dark pixels between the tile and the next row).
    let (cx, cy) = tile_origin(0);
    let inked = (cy + 20..cy + 40)
        .flat_map(|y| (cx..cx + 30).map(move |x| (x, y)))
        .filter(|&(x, y)| sheet.pixel(x, y).is_some_and(|p| p.r() < 100))
        .count();
    assert!(inked > 10, "caption not drawn ({inked} dark pixels)");
}

/// One 20-pixel line of the 10 × 20 title font plus a pixel of leading.
fn title_height() -> u32 {
    21
}

#[test]
fn contact_sheet_errors() {
    assert!(matches!(contact_sheet(&[], 2, "empty"), Err(RenderError::NoTiles)));
    let tiles = vec![("a".to_string(), gradient(4, 4, 0))];
    assert!(matches!(contact_sheet(&tiles, 0, "none"), Err(RenderError::ZeroColumns)));
    let huge = vec![("big".to_string(), PngTarget::new(8000, 10).unwrap()); 2];
    assert!(matches!(contact_sheet(&huge, 2, "wide"), Err(RenderError::InvalidSize { .. })));
}

#[test]
fn captions_draw_with_embedded_graphics_text() {
    let mut image = PngTarget::new(40, 12).unwrap();
    let Ok(()) = caption(&mut image, "F = 0", Point::new(1, 1));
    let dark = image.colors().filter(|pixel| pixel.r() < 100 && pixel.r() > 0).count();
    assert!(dark > 10, "{dark} inked pixels");
    // Nothing is drawn below the 10-pixel line.
    assert!((0..40).all(|x| image.pixel(x, 11) == Some(Rgb888::BLACK)));
}
