//! What a rendered surge shows of its splashes and foam: on the tiny fixture's frame that holds
//! the most splash particles, the sprites are visible (pixels of their colour that the same
//! frame without them lacks), gathered round the real particles and near the water, not
//! scattered; the foam lies on crests and whitens the picture.

use waveslice::blob_render::field_view;
use waveslice::foam::{FoamOptions, FoamTracker};
use waveslice::splashes::{ArtificialSplashSettings, sprites};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings};
use waveslice_player::player;
use waveslice_render::{Camera, HeightFieldView, PngTarget, RenderOptions, render_perspective};

const TINY: &[u8] = include_bytes!("../../../tests/fixtures/tiny.wsb");

/// The clock of 4..12 noise rows (quarter steps) whose frame holds the most real splashes.
fn splashiest_clock(animator: &mut dyn waveslice_player::Player) -> (f64, usize) {
    (16..48)
        .map(|i| {
            let tau = f64::from(i) / 4.0;
            animator.set_clock(U16F16::from_num(tau));
            (tau, animator.splashes().len())
        })
        .max_by_key(|&(_, count)| count)
        .unwrap()
}

fn render(view: &HeightFieldView, splashes: &[waveslice_render::Splash]) -> Vec<u8> {
    let mut image = PngTarget::new(640, 360).unwrap();
    let camera = Camera::paper_view(view).unwrap();
    render_perspective(&mut image, view, splashes, &camera, &RenderOptions::default()).unwrap();
    image.as_rgb_bytes().to_vec()
}

#[test]
fn splashes_show_as_spray_over_the_crests() {
    let blob = Blob::new_checked(TINY).unwrap();
    let fields = *blob.fields();
    let mut animator = player(blob, Settings::from_blob(&blob)).unwrap();
    let (tau, real) = splashiest_clock(&mut *animator);
    assert!(real > 0, "the tiny fixture has no splash particles between 4 and 12 rows");
    let drawn = sprites(&fields, &mut *animator, tau, &ArtificialSplashSettings::default());
    animator.set_clock(U16F16::from_num(tau));
    let field = animator.field();
    let metres = field.metres_filled(fields.rest_level, fields.height_quantum);
    let view = field_view(&fields, &metres);

    // Visible: pixels that the sprites turned towards their colour (1.0, 0.96, 0.82 linear:
    // bright, warm white), many more than a few stray dots.
    let with = render(&view, &drawn);
    let without = render(&view, &[]);
    let spray = with
        .chunks_exact(3)
        .zip(without.chunks_exact(3))
        .filter(|(a, b)| {
            let brighter = a.iter().zip(b.iter()).all(|(x, y)| *x >= *y);
            let lift: i32 = a.iter().zip(b.iter()).map(|(x, y)| i32::from(*x) - i32::from(*y)).sum();
            brighter && lift >= 60 && a[0] >= 200
        })
        .count();
    assert!(spray >= 150, "{spray} spray pixels at tau {tau} ({} sprites, {real} real)", drawn.len());

    // Placed, not confetti: every spray pixel lies within a few sprite widths of a real splash
    // particle's image (the artificial ones fly from them), and every sprite flies near the
    // water under it: no deeper than the spawn radius (those fell back in), at most 0.25 m
    // over the surface.
    let camera = Camera::paper_view(&view).unwrap();
    animator.set_clock(U16F16::from_num(tau));
    let real: Vec<(f64, f64)> = drawn[..animator.splashes().len()]
        .iter()
        .filter_map(|s| camera.project(s.position, 640, 360))
        .map(|p| (p.x, p.y))
        .collect();
    assert!(!real.is_empty());
    let near_real = |x: f64, y: f64| real.iter().any(|(rx, ry)| (rx - x).hypot(ry - y) <= 40.0);
    let mut stray = 0;
    for (i, (a, b)) in with.chunks_exact(3).zip(without.chunks_exact(3)).enumerate() {
        if a != b && !near_real((i % 640) as f64 + 0.5, (i / 640) as f64 + 0.5) {
            stray += 1;
        }
    }
    assert!(stray * 20 <= spray, "{stray} changed pixels far from every real particle, {spray} spray pixels");
    let (columns, rows) = (field.columns, field.rows);
    let under = |x: f64, z: f64| {
        let n = ((x / fields.length_x * columns as f64) as usize).min(columns - 1);
        let m = ((z / fields.length_z * rows as f64) as usize).min(rows - 1);
        metres[m * columns + n]
    };
    for s in &drawn {
        let [x, y, z] = s.position;
        let surface = under(x, z);
        assert!(
            y > surface - ArtificialSplashSettings::default().radius - 1e-9 && y < surface + 0.25,
            "a sprite at {:?} is far from the surface at {surface} m",
            s.position
        );
    }
}

#[test]
fn foam_lies_on_crests_and_the_render_shows_it() {
    let blob = Blob::new_checked(TINY).unwrap();
    let fields = *blob.fields();
    let mut animator = player(blob, Settings::from_blob(&blob)).unwrap();
    let (columns, rows) = (animator.columns(), animator.rows());
    // The tiny fixture's waves are gentle: thresholds for its slopes, crests as the default.
    let options =
        FoamOptions { steep_from: 0.02, steep_full: 0.08, crest_bend: 0.002, ..FoamOptions::default() };
    let mut tracker = FoamTracker::new(&fields, columns, rows, &options).unwrap();
    let (mut foamed, mut lift) = (0usize, 0.0);
    for i in 16..48 {
        let tau = f64::from(i) / 4.0;
        let cover = tracker.cover_at(&mut *animator, tau);
        let field = animator.field();
        let heights: Vec<f64> = field.quanta.iter().map(|&q| f64::from(q)).collect();
        // Height above the mean of its row's five cells around it: positive on a crest.
        for m in 0..rows {
            for n in 0..columns {
                if cover[m * columns + n] < 0.2 {
                    continue;
                }
                let around: Vec<f64> =
                    (n.saturating_sub(2)..(n + 3).min(columns)).map(|k| heights[m * columns + k]).collect();
                lift += heights[m * columns + n] - around.iter().sum::<f64>() / around.len() as f64;
                foamed += 1;
            }
        }
    }
    assert!(foamed > 50, "only {foamed} foamed cells over 32 clocks");
    assert!(lift / foamed as f64 > 0.0, "foam sits {} quanta below its neighbourhood", lift / foamed as f64);

    // Drawn: the same frame renders whiter with its foam than without.
    let tau = 9.0;
    let cover = tracker.cover_at(&mut *animator, tau);
    let metres = animator.field().metres_filled(fields.rest_level, fields.height_quantum);
    let bare = field_view(&fields, &metres);
    let foamy = HeightFieldView { foam: Some(&cover), ..bare };
    let brightness = |pixels: &[u8]| pixels.iter().map(|&v| u64::from(v)).sum::<u64>();
    if cover.iter().any(|&c| c > 0.3) {
        assert!(brightness(&render(&foamy, &[])) > brightness(&render(&bare, &[])));
    }
}
