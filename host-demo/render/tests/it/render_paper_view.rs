//! The default look (issue 20, "pictures that let a viewer see water"): seen by the default
//! camera, a gentle swell must change the picture measurably against still water, splashes
//! must stand out bright against the water, and the camera must not move with the waves.

use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use waveslice_render::{Camera, HeightFieldView, PngTarget, RenderOptions, Splash, render_perspective};

const COLUMNS: usize = 140;
const ROWS: usize = 40;
const LENGTH_X: f64 = 3.5;
const LENGTH_Z: f64 = 1.0;
const REST: f64 = 0.3;
const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;

/// The rest level plus a swell travelling along x: `amplitude` metres, two wavelengths along
/// the tank.
fn swell(amplitude: f64) -> Vec<f64> {
    let wavenumber = std::f64::consts::TAU * 2.0 / LENGTH_X;
    (0..ROWS)
        .flat_map(|_| {
            (0..COLUMNS).map(move |column| {
                let x = (column as f64 + 0.5) * LENGTH_X / COLUMNS as f64;
                REST + amplitude * (wavenumber * x).sin()
            })
        })
        .collect()
}

fn field(heights: &[f64]) -> HeightFieldView<'_> {
    HeightFieldView {
        columns: COLUMNS,
        rows: ROWS,
        length_x: LENGTH_X,
        length_z: LENGTH_Z,
        heights,
        rest_level: REST,
        floor: 0.0,
        foam: None,
    }
}

fn render(heights: &[f64], splashes: &[Splash]) -> PngTarget {
    render_with(heights, splashes, &RenderOptions { antialias: 1, ..RenderOptions::default() })
}

/// The look before issue 20: a smooth sky gradient, a plain ground and a plain floor.
fn smooth_look() -> RenderOptions {
    let mut options = RenderOptions { antialias: 1, ..RenderOptions::default() };
    options.environment.cloud_cover = 0.0;
    options.environment.hills_height = 0.0;
    options.environment.treeline_height = 0.0;
    options.environment.ground_tile = 0.0;
    options.water.floor_tile_cells = 0.0;
    options
}

fn render_with(heights: &[f64], splashes: &[Splash], options: &RenderOptions) -> PngTarget {
    let field = field(heights);
    let camera = Camera::paper_view(&field).expect("valid camera");
    let mut image = PngTarget::new(WIDTH, HEIGHT).expect("valid size");
    let Ok(()) = render_perspective(&mut image, &field, splashes, &camera, options);
    image
}

fn largest_channel_difference(a: Rgb888, b: Rgb888) -> u8 {
    a.r().abs_diff(b.r()).max(a.g().abs_diff(b.g())).max(a.b().abs_diff(b.b()))
}

/// The fraction of pixels whose colour differs by more than `levels` in some channel.
fn changed_fraction(a: &PngTarget, b: &PngTarget, levels: u8) -> f64 {
    let mut changed = 0;
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let (p, q) = (a.pixel(x, y).expect("in the image"), b.pixel(x, y).expect("in the image"));
            if largest_channel_difference(p, q) > levels {
                changed += 1;
            }
        }
    }
    f64::from(changed) / f64::from(WIDTH * HEIGHT)
}

/// The camera depends on the tank's geometry only, so an animation's frames share it.
#[test]
fn the_default_camera_does_not_move_with_the_waves() {
    let (flat, wavy) = (swell(0.0), swell(0.05));
    assert_eq!(Camera::paper_view(&field(&flat)).unwrap(), Camera::paper_view(&field(&wavy)).unwrap());
}

/// The complaint that started this: a swell of a few centimetres over 3.5 m read as a flat
/// slab. A 3 cm swell (slopes up to 0.11) must change a sixth of the frame by more than 8 of
/// 255 levels, and a quarter more of it than the smooth look of before does (measured when
/// written: 0.204 of the frame against 0.147; the water covers about 0.6 of it). Rendering
/// still water twice must change nothing.
#[test]
fn a_gentle_swell_changes_the_picture_measurably() {
    let (flat, gentle) = (swell(0.0), swell(0.03));
    let changed = changed_fraction(&render(&flat, &[]), &render(&gentle, &[]), 8);
    let smooth = smooth_look();
    let changed_before =
        changed_fraction(&render_with(&flat, &[], &smooth), &render_with(&gentle, &[], &smooth), 8);
    assert!(changed > 1.0 / 6.0, "a 3 cm swell changed only {changed} of the frame");
    assert!(changed > 1.25 * changed_before, "structured {changed} against smooth {changed_before}");
    assert_eq!(changed_fraction(&render(&flat, &[]), &render(&flat, &[]), 0), 0.0);
}

/// Splashes are drawn bright and warm white over the water in the default view, not lost in
/// the reflections: the pixel at a splash's centre is near the splash colour.
#[test]
fn splashes_stand_out_over_the_water() {
    let heights = swell(0.03);
    let field = field(&heights);
    let camera = Camera::paper_view(&field).expect("valid camera");
    // A droplet 6 cm above the still surface, on the ray through the centre of pixel (80, 40),
    // so that the sprite's centre, where it is most opaque, is that pixel's centre.
    let [x, y, z] = camera.position();
    let (column, row) = (80, 40);
    let ray = camera.ray_direction(f64::from(column) + 0.5, f64::from(row) + 0.5, WIDTH, HEIGHT);
    let t = (REST + 0.06 - y) / ray[1];
    assert!(t > 0.0, "the eye is below the droplet");
    let at = [x + t * ray[0], y + t * ray[1], z + t * ray[2]];
    assert!((0.0..LENGTH_X).contains(&at[0]) && (0.0..LENGTH_Z).contains(&at[2]), "{at:?} is off the tank");
    let splash = Splash { position: at };
    let with = render(&heights, &[splash]);
    let without = render(&heights, &[]);
    let drawn = with.pixel(column, row).expect("in the image");
    let water = without.pixel(column, row).expect("in the image");
    assert!(drawn.r() >= 225 && drawn.g() >= 220 && drawn.b() >= 190, "the splash pixel is {drawn:?}");
    assert!(u16::from(drawn.r()) + u16::from(drawn.g()) > u16::from(water.r()) + u16::from(water.g()) + 60);
}

/// A droplet that passes just in front of the low camera stays a droplet: its sprite covers
/// no more than the capped radius (1.5 pixels at this size), not a disc that fills the sky.
#[test]
fn a_droplet_next_to_the_eye_stays_small() {
    let heights = swell(0.03);
    let camera = Camera::paper_view(&field(&heights)).expect("valid camera");
    let [x, y, z] = camera.position();
    let ray = camera.ray_direction(80.5, 30.5, WIDTH, HEIGHT);
    // 5 cm from the eye: uncapped, 0.8 cells of 2.5 cm would be tens of pixels wide.
    let at = [x + 0.05 * ray[0], y + 0.05 * ray[1], z + 0.05 * ray[2]];
    let with = render(&heights, &[Splash { position: at }]);
    let without = render(&heights, &[]);
    let changed = changed_fraction(&with, &without, 0) * f64::from(WIDTH * HEIGHT);
    assert!((1.0..=12.0).contains(&changed), "the sprite changed {changed} pixels");
}
