//! Awkward but valid input must render without panicking, drawing every pixel exactly once
//! (the strict `MockDisplay` panics on a second draw or an out-of-bounds one).

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;
use waveslice_render::{Camera, HeightFieldView, RenderOptions, Splash, render_perspective, render_top_down};

fn field(heights: &[f64], columns: usize, rows: usize) -> HeightFieldView<'_> {
    HeightFieldView {
        columns,
        rows,
        length_x: 1.5,
        length_z: 0.5,
        heights,
        rest_level: 0.3,
        floor: 0.0,
        foam: None,
    }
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
        render_both(&field, &Camera::overview(&field).expect("valid camera"), &[], 12);
    }
}

#[test]
fn cameras_inside_the_water_below_the_floor_and_looking_up_render() {
    let heights: Vec<f64> = (0..16 * 8).map(|i| 0.3 + 0.05 * f64::from(i % 5)).collect();
    let field = field(&heights, 16, 8);
    for camera in [
        Camera::look_at([0.7, 0.1, 0.25], [1.2, 0.2, 0.3], 60.0).expect("valid camera"),
        Camera::look_at([0.7, -1.0, 0.25], [0.7, 0.3, 0.3], 60.0).expect("valid camera"),
        Camera::look_at([0.7, 0.6, 0.25], [0.7, 3.0, 0.26], 90.0).expect("valid camera"),
        Camera::look_at([-5.0, 0.32, 0.25], [5.0, 0.32, 0.25], 10.0).expect("valid camera"),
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
        Splash { position: Camera::overview(&field).expect("valid camera").position() },
    ];
    render_both(&field, &Camera::overview(&field).expect("valid camera"), &splashes, 16);
}

#[test]
fn a_one_pixel_target_renders() {
    let heights = vec![0.3; 4];
    let field = field(&heights, 2, 2);
    render_both(
        &field,
        &Camera::overview(&field).expect("valid camera"),
        &[Splash { position: [0.75, 0.35, 0.25] }],
        1,
    );
}

/// Input that cannot be drawn is an error naming what is wrong, never a panic (issue 13: a
/// blob with `length_x` = 5.36e159 m reached the camera and panicked there).
#[test]
fn implausible_fields_and_degenerate_cameras_are_errors() {
    use waveslice_render::{MAX_EXTENT_M, RenderError};
    let heights = vec![0.3; 4];
    let base = field(&heights, 2, 2);
    let too_long = HeightFieldView { length_x: 5.36e159, ..base };
    let too_high = HeightFieldView { rest_level: 2.0 * MAX_EXTENT_M, ..base };
    for (view, named) in [(too_long, "length_x"), (too_high, "rest_level")] {
        match Camera::overview(&view) {
            Err(RenderError::InvalidHeightField { reason }) => assert!(reason.contains(named), "{reason}"),
            other => panic!("{named}: expected InvalidHeightField, got {other:?}"),
        }
    }
    // The cell below the floor is named by column and row.
    let mut low = heights.clone();
    low[3] = -0.1;
    match field(&low, 2, 2).validate() {
        Err(RenderError::InvalidHeightField { reason }) => {
            assert!(reason.contains("column 1, row 1") && reason.contains("floor"), "{reason}");
        }
        other => panic!("expected InvalidHeightField, got {other:?}"),
    }
    for (camera, named) in [
        (Camera::look_at([1.0, 1.0, 1.0], [1.0, 1.0, 1.0], 60.0), "coincide"),
        (Camera::look_at([0.0, 0.0, 0.0], [f64::MAX, 0.0, -f64::MAX], 60.0), "too far apart"),
        (Camera::look_at([0.0, f64::NAN, 0.0], [1.0, 0.0, 0.0], 60.0), "finite"),
        (Camera::look_at([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], 180.0), "field of view"),
        (Camera::look_at_with_up([0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 2.0, 0.0], 60.0), "parallel"),
    ] {
        match camera {
            Err(RenderError::InvalidCamera { reason }) => assert!(reason.contains(named), "{reason}"),
            other => panic!("{named}: expected InvalidCamera, got {other:?}"),
        }
    }
}
