//! The renderer on extreme but valid inputs (issue 13: the camera panicked on huge lengths):
//! height fields with lengths from 1 mm to the core's 100 km, quanta from 1 µm to 1 m and rest
//! levels up to about 130 km render in perspective and top-down without a panic, or the
//! camera returns an error naming what it could not frame.

use proptest::prelude::*;
use waveslice_render::{
    Camera, HeightFieldView, PngTarget, RenderOptions, render_perspective, render_top_down,
};

/// A length from 1 mm to the core's 100 km, log-uniform.
fn length() -> impl Strategy<Value = f64> {
    (-3.0f64..=5.0).prop_map(|e| 10f64.powf(e))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn valid_fields_at_extreme_scales_render_or_refuse_the_camera(
        columns in 1usize..6,
        rows in 1usize..6,
        length_x in length(),
        length_z in length(),
        lift in length(),
        quantum_exp in -6.0f64..=0.0,
        offsets in proptest::collection::vec(-32767i32..=32767, 36),
    ) {
        let quantum = 10f64.powf(quantum_exp);
        // The rest level clears the floor (y = 0) by `lift` below the lowest possible height,
        // so every generated field is valid and reaches the renderer.
        let rest_level = 32767.0 * quantum + lift;
        let heights: Vec<f64> =
            offsets.iter().take(columns * rows).map(|&q| rest_level + q as f64 * quantum).collect();
        let view = HeightFieldView { columns, rows, length_x, length_z, heights: &heights, rest_level, floor: 0.0, foam: None};
        prop_assert!(view.validate().is_ok(), "{:?}", view.validate());
        let mut image = PngTarget::new(16, 9).unwrap();
        let options = RenderOptions::default();
        let Ok(()) = render_top_down(&mut image, &view, &[], &options);
        match Camera::overview(&view) {
            Ok(camera) => {
                let Ok(()) = render_perspective(&mut image, &view, &[], &camera, &options);
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
