//! The oracle for plain duplication (F = 0): every slice shows the same frame, so the height
//! field is uniform along z and an orthographic top-down render must have identical pixel
//! rows. With rows that differ (F > 0), it must not.

use waveslice_render::{HeightFieldView, PngTarget, RenderOptions, Splash, render_top_down};

const COLUMNS: usize = 48;
const ROWS: usize = 20;

/// A steep, asymmetric wave profile along x (a surge front), the same in every row.
fn profile(column: usize) -> f64 {
    let x = (column as f64 + 0.5) / COLUMNS as f64;
    0.3 + 0.04 * (x * 17.0).sin() + 0.06 / (1.0 + ((x - 0.6) * 25.0).powi(2))
}

fn render(heights: &[f64], options: &RenderOptions, splashes: &[Splash]) -> PngTarget {
    let field = HeightFieldView {
        columns: COLUMNS,
        rows: ROWS,
        length_x: 2.4,
        length_z: 1.0,
        heights,
        rest_level: 0.3,
        floor: 0.0,
        foam: None,
    };
    field.validate().unwrap();
    let mut image = PngTarget::new(96, 40).unwrap();
    let Ok(()) = render_top_down(&mut image, &field, splashes, options);
    image
}

fn rows_of(image: &PngTarget) -> Vec<&[u8]> {
    image.as_rgb_bytes().chunks(3 * image.width() as usize).collect()
}

fn duplicated_field() -> Vec<f64> {
    (0..ROWS).flat_map(|_| (0..COLUMNS).map(profile)).collect()
}

#[test]
fn plain_duplication_renders_identical_rows_at_every_antialiasing_level() {
    let heights = duplicated_field();
    for antialias in [1, 2, 3] {
        let options = RenderOptions { antialias, ..RenderOptions::default() };
        let image = render(&heights, &options, &[]);
        let rows = rows_of(&image);
        for (index, row) in rows.iter().enumerate() {
            assert_eq!(row, &rows[0], "antialias {antialias}: row {index} differs from row 0");
        }
        // Not trivially uniform: the wave shows along x.
        let first_row = rows[0];
        assert!(
            first_row.chunks(3).any(|pixel| pixel != &first_row[..3]),
            "antialias {antialias}: the image is flat along x too"
        );
    }
}

#[test]
fn rows_that_differ_render_differing_rows() {
    // The same profile, shifted by a different noise offset in each row, as F > 0 does.
    let heights: Vec<f64> = (0..ROWS)
        .flat_map(|row| {
            let shift = 0.004 * ((row as f64) * 1.7).sin();
            (0..COLUMNS).map(move |column| profile(column) + shift * (column as f64 * 0.5).cos())
        })
        .collect();
    let image = render(&heights, &RenderOptions::default(), &[]);
    let rows = rows_of(&image);
    let distinct = rows.iter().filter(|row| **row != rows[0]).count();
    assert!(distinct > rows.len() / 2, "only {distinct} of {} rows differ from row 0", rows.len());
}

#[test]
fn a_single_splash_breaks_the_uniformity() {
    // Guards the test above against an image that ignores z entirely.
    let heights = duplicated_field();
    let splash = Splash { position: [1.2, 0.6, 0.5] };
    let image = render(&heights, &RenderOptions::default(), &[splash]);
    let rows = rows_of(&image);
    assert!(rows.iter().any(|row| *row != rows[0]));
}
