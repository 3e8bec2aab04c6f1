//! Awkward but valid input must render without panicking, drawing every pixel exactly once
//! (the strict `MockDisplay` panics on a second draw or an out-of-bounds one).

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;
use waveslice_render::{Camera, HeightFieldView, RenderOptions, Splash, render_perspective, render_top_down};

fn field(heights: &[f64], columns: usize, rows: usize) -> HeightFieldView<'_> {
    HeightFieldView { columns, rows, length_x: 1.5, length_z: 0.5, heights, rest_level: 0.3, floor: 0.0 }
}

/// Render both views of `field` into a `size × size` corner of fresh mock displays and check
/// every pixel of that corner was drawn.
fn render_both(field: &HeightFieldView, camera: &Camera, splashes: &[Splash], size: u32) {
    let area = Rectangle::new(Point::zero(), Size::new(size, size));
    for antialias in [1, 2, 3] {
        let options = RenderOptions { antialias, ..RenderOptions::default() };
        let mut perspective = MockDisplay::<Rgb888>::new();
        let Ok(()) = render_perspective(&mut perspective.cropped(&area), field, splashes, camera, &options);
        let mut top_down = MockDisplay::<Rgb888>::new();
        let Ok(()) = render_top_down(&mut top_down.cropped(&area), field, splashes, &options);
        for display in [&perspective, &top_down] {
            assert_eq!(display.affected_area(), area, "antialias {antialias}");
        }
    }
}

#[test]
fn single_cell_and_single_row_fields_render() {
    for (columns, rows) in [(1, 1), (1, 7), (7, 1), (2, 2)] {
        let heights = vec![0.3; columns * rows];
        let field = field(&heights, columns, rows);
        render_both(&field, &Camera::overview(&field), &[], 12);
    }
}

#[test]
fn cameras_inside_the_water_below_the_floor_and_looking_up_render() {
    let heights: Vec<f64> = (0..16 * 8).map(|i| 0.3 + 0.05 * f64::from(i % 5)).collect();
    let field = field(&heights, 16, 8);
    for camera in [
        Camera::look_at([0.7, 0.1, 0.25], [1.2, 0.2, 0.3], 60.0),
        Camera::look_at([0.7, -1.0, 0.25], [0.7, 0.3, 0.3], 60.0),
        Camera::look_at([0.7, 0.6, 0.25], [0.7, 3.0, 0.26], 90.0),
        Camera::look_at([-5.0, 0.32, 0.25], [5.0, 0.32, 0.25], 10.0),
    ] {
        render_both(&field, &camera, &[], 10);
    }
}

#[test]
fn spiky_fields_and_wild_splashes_render() {
    // Alternating cells a metre apart: the steepest surface a grid can hold.
    let heights: Vec<f64> = (0..9 * 9).map(|i| if i % 2 == 0 { 0.05 } else { 1.05 }).collect();
    let field = field(&heights, 9, 9);
    let splashes = [
        Splash { position: [f64::NAN, 0.5, 0.2] },
        Splash { position: [0.5, f64::INFINITY, 0.2] },
        Splash { position: [0.7, 0.9, 0.25] },
        Splash { position: [1e9, 1e9, -1e9] },
        Splash { position: Camera::overview(&field).position() },
    ];
    render_both(&field, &Camera::overview(&field), &splashes, 16);
}

#[test]
fn a_one_pixel_target_renders() {
    let heights = vec![0.3; 4];
    let field = field(&heights, 2, 2);
    render_both(&field, &Camera::overview(&field), &[Splash { position: [0.75, 0.35, 0.25] }], 1);
}
