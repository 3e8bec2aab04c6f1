//! Projection checked on embedded-graphics' strict `MockDisplay`, which panics if a pixel is
//! drawn twice or out of bounds; the patterns are small enough to read.
//!
//! Set-up shared by the perspective tests: a 1 m × 1 m tank of flat water at y = 0.5 over a
//! floor at 0, and a camera 1 m above the water, at (0.5, 1.5, 0.5), looking straight down with
//! a 90° field of view. On an 8 × 8 image a pixel then spans 0.25 m of water, x to the right
//! and z down the image, so the tank covers exactly the middle 4 × 4 pixels.

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::{BinaryColor, Rgb888};
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;
use waveslice_render::{
    Camera, Environment, HeightFieldView, LinearRgb, RenderOptions, Splash, render_perspective,
    render_top_down,
};

const WATER_LEVEL: f64 = 0.5;

fn flat_tank(heights: &[f64]) -> HeightFieldView<'_> {
    HeightFieldView {
        columns: 4,
        rows: 4,
        length_x: 1.0,
        length_z: 1.0,
        heights,
        rest_level: WATER_LEVEL,
        floor: 0.0,
        foam: None,
    }
}

fn camera_above() -> Camera {
    Camera::look_at([0.5, WATER_LEVEL + 1.0, 0.5], [0.5, 0.0, 0.5], 90.0).expect("valid camera")
}

/// One sample per pixel, and an environment that is black below the horizon, so that a pixel
/// is black exactly when its ray misses the water.
fn options() -> RenderOptions {
    RenderOptions {
        antialias: 1,
        environment: Environment {
            ground: LinearRgb::BLACK,
            horizon: LinearRgb::BLACK,
            ..Environment::default()
        },
        splash_opacity: 1.0,
        ..RenderOptions::default()
    }
}

/// Render into the top-left `size × size` corner of a fresh mock display.
fn render_perspective_mock(splashes: &[Splash], size: u32) -> MockDisplay<Rgb888> {
    let heights = [WATER_LEVEL; 16];
    let mut display = MockDisplay::new();
    let area = Rectangle::new(Point::zero(), Size::new(size, size));
    let mut view = display.cropped(&area);
    let Ok(()) = render_perspective(&mut view, &flat_tank(&heights), splashes, &camera_above(), &options());
    display
}

/// '#' where the two displays differ, '.' where they agree, over the top-left `size × size`.
fn changed_pixels(a: &MockDisplay<Rgb888>, b: &MockDisplay<Rgb888>, size: u32) -> MockDisplay<BinaryColor> {
    let mut changes = MockDisplay::new();
    for y in 0..size as i32 {
        for x in 0..size as i32 {
            let point = Point::new(x, y);
            let changed = a.get_pixel(point) != b.get_pixel(point);
            changes.set_pixel(point, Some(BinaryColor::from(changed)));
        }
    }
    changes
}

#[test]
fn the_tank_covers_the_pixels_its_projection_predicts() {
    let display = render_perspective_mock(&[], 8);
    let water = display.map(|color| BinaryColor::from(color != Rgb888::BLACK));
    water.assert_pattern(&[
        "........", //
        "........", //
        "..####..", //
        "..####..", //
        "..####..", //
        "..####..", //
        "........", //
        "........", //
    ]);
}

/// A splash 0.5 m below the camera, on the centre of pixel (6, 2): 2.5 pixels right of and
/// 1.5 pixels above the image centre (a pixel corner). At depth 0.5 m a pixel spans 0.125 m,
/// so it sits at x = 0.5 + 2.5·0.125 m and z = 0.5 − 1.5·0.125 m (z grows down the image).
/// Its radius, 0.45 cells · 0.25 m, is 0.9 pixels: only that pixel's centre lies inside it.
#[test]
fn a_splash_sprite_lands_on_the_pixel_its_position_predicts() {
    let splash = Splash { position: [0.5 + 2.5 * 0.125, WATER_LEVEL + 0.5, 0.5 - 1.5 * 0.125] };
    let with_splash = {
        let heights = [WATER_LEVEL; 16];
        let mut display = MockDisplay::new();
        let mut view = display.cropped(&Rectangle::new(Point::zero(), Size::new(8, 8)));
        let options = RenderOptions { splash_radius_cells: 0.45, ..options() };
        let Ok(()) =
            render_perspective(&mut view, &flat_tank(&heights), &[splash], &camera_above(), &options);
        display
    };
    let without = render_perspective_mock(&[], 8);
    changed_pixels(&with_splash, &without, 8).assert_pattern(&[
        "........", //
        "........", //
        "......#.", //
        "........", //
        "........", //
        "........", //
        "........", //
        "........", //
    ]);
}

#[test]
fn a_splash_under_the_water_is_hidden_by_the_depth_test() {
    let under = Splash { position: [0.5 + 0.0625, WATER_LEVEL - 0.1, 0.5 + 0.0625] };
    let above = Splash { position: [0.5 + 0.0625, WATER_LEVEL + 0.1, 0.5 + 0.0625] };
    let plain = render_perspective_mock(&[], 8);
    let blank = ["........"; 8];
    changed_pixels(&render_perspective_mock(&[under], 8), &plain, 8).assert_pattern(&blank);
    // The same splash above the water does show (so the test above can fail).
    let changes = changed_pixels(&render_perspective_mock(&[above], 8), &plain, 8);
    assert!((0..8).any(|y| (0..8).any(|x| changes.get_pixel(Point::new(x, y)) == Some(BinaryColor::On))));
}

/// Top-down: an 8 × 4 image of a 2 m × 1 m tank is 4 pixels per metre both ways; a splash at
/// pixel (5, 1)'s centre, (5.5/4, 1.5/4) m, with a radius of 0.9 cells · 0.25 m = 0.9 pixels,
/// marks that pixel alone.
#[test]
fn a_top_down_splash_lands_on_its_pixel() {
    let heights = [WATER_LEVEL; 8 * 4];
    let field = HeightFieldView {
        columns: 8,
        rows: 4,
        length_x: 2.0,
        length_z: 1.0,
        heights: &heights,
        rest_level: WATER_LEVEL,
        floor: 0.0,
        foam: None,
    };
    let options = RenderOptions { splash_radius_cells: 0.9, ..options() };
    let area = Rectangle::new(Point::zero(), Size::new(8, 4));
    let render = |splashes: &[Splash]| {
        let mut display = MockDisplay::new();
        let Ok(()) = render_top_down(&mut display.cropped(&area), &field, splashes, &options);
        display
    };
    let splash = Splash { position: [5.5 / 4.0, WATER_LEVEL + 0.2, 1.5 / 4.0] };
    let changes = changed_pixels(&render(&[splash]), &render(&[]), 8);
    changes.assert_pattern(&[
        "........", //
        ".....#..", //
        "........", //
        "........", //
        "........", //
        "........", //
        "........", //
        "........", //
    ]);
}

/// A target whose drawable area is not at the origin (a clipped region of a larger display)
/// gets exactly that area filled, each pixel once, and nothing around it.
#[test]
fn a_target_offset_from_the_origin_is_filled_exactly() {
    let heights = [WATER_LEVEL; 16];
    let mut display = MockDisplay::<Rgb888>::new();
    let area = Rectangle::new(Point::new(2, 1), Size::new(4, 3));
    let Ok(()) = render_top_down(&mut display.clipped(&area), &flat_tank(&heights), &[], &options());
    display.map(|_| BinaryColor::On).assert_pattern(&[
        "      ", //
        "  ####", //
        "  ####", //
        "  ####", //
    ]);
}
