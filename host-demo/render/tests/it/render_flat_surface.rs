//! A flat surface is a mirror plus a window: what the renderer draws on it must be the
//! environment along the mirrored view ray, weighted by Fresnel, plus the refracted light, and
//! nothing else. The expectations are computed here from the camera ray alone (ray–plane
//! intersection, mirror, Snell, Beer–Lambert), not by the renderer's own march or shader.

use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use waveslice_render::{
    Camera, HeightFieldView, LinearRgb, PngTarget, RenderOptions, WaterOptics, fresnel_schlick,
    render_perspective,
};

const REST: f64 = 0.4;
const LENGTH_X: f64 = 2.0;
const LENGTH_Z: f64 = 1.0;
const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;

fn flat_heights() -> Vec<f64> {
    vec![REST; 32 * 16]
}

fn field(heights: &[f64]) -> HeightFieldView<'_> {
    HeightFieldView {
        columns: 32,
        rows: 16,
        length_x: LENGTH_X,
        length_z: LENGTH_Z,
        heights,
        rest_level: REST,
        floor: 0.0,
        foam: None,
    }
}

/// One sample per pixel, at its centre, so each pixel is exactly one camera ray.
fn one_sample(water: WaterOptics) -> RenderOptions {
    RenderOptions { antialias: 1, water, ..RenderOptions::default() }
}

/// Where the pixel's centre ray meets the plane y = REST inside the tank's footprint, with
/// a margin so that rays grazing the tank's rim are not judged.
fn hits_the_water(camera: &Camera, direction: [f64; 3]) -> Option<[f64; 3]> {
    let origin = camera.position();
    if direction[1] >= 0.0 {
        return None;
    }
    let t = (REST - origin[1]) / direction[1];
    let point = [origin[0] + t * direction[0], REST, origin[2] + t * direction[2]];
    let inside = |value: f64, length: f64| value > 1e-3 && value < length - 1e-3;
    (inside(point[0], LENGTH_X) && inside(point[2], LENGTH_Z)).then_some(point)
}

fn channel_difference(a: Rgb888, b: Rgb888) -> u8 {
    a.r().abs_diff(b.r()).max(a.g().abs_diff(b.g())).max(a.b().abs_diff(b.b()))
}

/// Compare every pixel whose centre ray lands on the water with `expected(direction)`,
/// allowing one level of rounding; returns how many pixels were compared.
fn compare_water_pixels(options: &RenderOptions, expected: impl Fn([f64; 3]) -> LinearRgb) -> usize {
    let heights = flat_heights();
    let field = field(&heights);
    let camera = Camera::overview(&field).expect("valid camera");
    let mut image = PngTarget::new(WIDTH, HEIGHT).unwrap();
    let Ok(()) = render_perspective(&mut image, &field, &[], &camera, options);
    let mut compared = 0;
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let direction = camera.ray_direction(f64::from(x) + 0.5, f64::from(y) + 0.5, WIDTH, HEIGHT);
            if hits_the_water(&camera, direction).is_none() {
                continue;
            }
            let want = expected(direction).to_rgb888();
            let got = image.pixel(x, y).unwrap();
            assert!(channel_difference(want, got) <= 1, "pixel ({x}, {y}): drew {got:?}, expected {want:?}");
            compared += 1;
        }
    }
    compared
}

fn mirrored(direction: [f64; 3]) -> [f64; 3] {
    [direction[0], -direction[1], direction[2]]
}

/// With a black floor, black water and no highlight, the refracted term is exactly 0: each
/// water pixel is `F(cos θ) · environment(mirrored ray)`, where cos θ = −d·n = −d_y.
#[test]
fn a_flat_surface_with_no_light_from_below_shows_the_fresnel_weighted_reflection() {
    let water = WaterOptics {
        floor_color: LinearRgb::BLACK,
        deep_color: LinearRgb::BLACK,
        sun_highlight_strength: 0.0,
        ..WaterOptics::default()
    };
    let options = one_sample(water);
    let environment = options.environment;
    let compared = compare_water_pixels(&options, |direction| {
        environment.radiance(mirrored(direction)) * fresnel_schlick(-direction[1], 1.33)
    });
    assert!(compared > 1000, "only {compared} water pixels: the camera misses the tank");
}

/// With light from below, each water pixel is
/// `F·environment(mirrored) + (1 − F)·(floor·T² + deep·(1 − T))`, with `T = exp(−σ·path)`
/// per channel, `σ = optical_depth_at_rest / (rest − floor)`, and `path = depth / cos θt`
/// along the ray refracted by Snell's law (sin θt = sin θ / 1.33), the floor seen at the end
/// of it. (T² because the light crosses the water down to the floor and back up.)
/// Floor tiles and the highlight are off, so that the term depends on the angle alone.
#[test]
fn a_flat_surface_adds_beer_lambert_refraction_weighted_by_one_minus_fresnel() {
    let water = WaterOptics { floor_tile_cells: 0.0, sun_highlight_strength: 0.0, ..WaterOptics::default() };
    let options = one_sample(water);
    let environment = options.environment;
    let depth = REST;
    let sigma = water.optical_depth_at_rest * (1.0 / depth);
    let compared = compare_water_pixels(&options, |direction| {
        let cos_view = -direction[1];
        let fresnel = fresnel_schlick(cos_view, 1.33);
        let sin_transmitted = (1.0 - cos_view * cos_view).sqrt() / 1.33;
        let path = depth / (1.0 - sin_transmitted * sin_transmitted).sqrt();
        let transmitted = |sigma: f64| (-sigma * path).exp();
        let t = LinearRgb::new(transmitted(sigma.red), transmitted(sigma.green), transmitted(sigma.blue));
        let from_below = LinearRgb::new(
            water.floor_color.red * t.red * t.red + water.deep_color.red * (1.0 - t.red),
            water.floor_color.green * t.green * t.green + water.deep_color.green * (1.0 - t.green),
            water.floor_color.blue * t.blue * t.blue + water.deep_color.blue * (1.0 - t.blue),
        );
        environment.radiance(mirrored(direction)) * fresnel + from_below * (1.0 - fresnel)
    });
    assert!(compared > 1000, "only {compared} water pixels: the camera misses the tank");
}

/// Whether the ray from `origin` along `direction` misses the box [0, Lx] × [0, REST] × [0, Lz]
/// by a margin (slab test).
fn misses_the_tank(origin: [f64; 3], direction: [f64; 3]) -> bool {
    let (mut enter, mut exit) = (0.0_f64, f64::INFINITY);
    for axis in 0..3 {
        let (low, high) = [(0.0, LENGTH_X), (0.0, REST), (0.0, LENGTH_Z)][axis];
        let (low, high) = (low - 1e-3, high + 1e-3);
        if direction[axis].abs() < 1e-12 {
            if origin[axis] < low || origin[axis] > high {
                return true;
            }
            continue;
        }
        let (a, b) = ((low - origin[axis]) / direction[axis], (high - origin[axis]) / direction[axis]);
        enter = enter.max(a.min(b));
        exit = exit.min(a.max(b));
    }
    enter > exit
}

/// Rays that miss the tank entirely see the environment itself, sky or ground.
#[test]
fn rays_past_the_tank_see_the_environment_unmirrored() {
    let heights = flat_heights();
    let field = field(&heights);
    let camera = Camera::overview(&field).expect("valid camera");
    let options = one_sample(WaterOptics::default());
    let mut image = PngTarget::new(WIDTH, HEIGHT).unwrap();
    let Ok(()) = render_perspective(&mut image, &field, &[], &camera, &options);
    let mut compared = 0;
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let direction = camera.ray_direction(f64::from(x) + 0.5, f64::from(y) + 0.5, WIDTH, HEIGHT);
            if !misses_the_tank(camera.position(), direction) {
                continue;
            }
            let want = options.environment.radiance(direction).to_rgb888();
            let got = image.pixel(x, y).unwrap();
            assert!(channel_difference(want, got) <= 1, "pixel ({x}, {y}): {got:?} vs {want:?}");
            compared += 1;
        }
    }
    assert!(compared > 5000, "only {compared} pixels miss the tank");
}
