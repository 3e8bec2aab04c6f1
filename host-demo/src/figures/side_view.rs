//! The "2D simulation" tile: one frame's particles from the side, inside the tank they were
//! simulated in, on a light background so that a few dozen particles stay legible.

use embedded_graphics::mono_font::MonoTextStyle;
use embedded_graphics::mono_font::ascii::FONT_6X10;
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::{Circle, Line, PrimitiveStyle, Rectangle};
use embedded_graphics::text::Text;
use waveslice_frames::{FrameScales, SurfaceFrame};
use waveslice_mps::scene::{Scene, Setup};
use waveslice_render::{PngTarget, RenderError};

/// The tank a frame sequence was simulated in, in frame coordinates (x from the left wall).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tank {
    /// Floor length, m.
    pub length_x: f64,
    /// Still-water level, m.
    pub rest_level: f64,
    /// Wall height, m.
    pub wall_height: f64,
}

impl Tank {
    /// The tank of `scene`'s frames; a setup without walls (the ripple channel) is drawn with
    /// walls twice the rest level high, as high as the view would otherwise need.
    pub fn of_scene(scene: &Scene, scales: &FrameScales) -> Tank {
        let wall_height = match &scene.setup {
            Setup::DamBreak(d) => d.wall_height,
            Setup::Hydrostatic(h) => h.wall_height,
            Setup::Surging(s) => s.wall_height,
            Setup::Wavemaker(w) => w.wall_height,
            Setup::Ripple(_) => 2.0 * scales.rest_level,
        };
        Tank { length_x: scales.length_x, rest_level: scales.rest_level, wall_height }
    }
}

const BACKGROUND: Rgb888 = Rgb888::new(250, 250, 246);
const TANK: Rgb888 = Rgb888::new(40, 40, 40);
const REST_LEVEL: Rgb888 = Rgb888::new(120, 160, 200);
/// Surface particles: the water blue of the rendered tiles.
pub const SURFACE: Rgb888 = Rgb888::new(20, 90, 200);
/// Splash particles: a warm colour that cannot be mistaken for the surface.
pub const SPLASH: Rgb888 = Rgb888::new(220, 70, 20);

/// Space left around the tank, in pixels, so that walls and the legend stay inside the tile.
const MARGIN: i32 = 8;

/// Draws `frame` inside `tank`, x and y at one scale (the tank's true aspect), fitted to a
/// `width` × `height` tile: floor and walls dark, the rest level as a dashed line, surface
/// particles blue, splash particles red, and a legend with their counts.
///
/// # Errors
/// [`RenderError`] if the tile size is not a valid image size.
pub fn side_view(
    frame: &SurfaceFrame,
    tank: &Tank,
    width: u32,
    height: u32,
) -> Result<PngTarget, RenderError> {
    let mut image = PngTarget::new(width, height)?;
    let Ok(()) = Rectangle::new(Point::zero(), Size::new(width, height))
        .into_styled(PrimitiveStyle::with_fill(BACKGROUND))
        .draw(&mut image);
    // The view spans the tank and headroom above the walls for splashes; the legend takes the
    // top text line.
    let legend_height = 2 * FONT_6X10.character_size.height as i32;
    let view_x = (-0.02 * tank.length_x, 1.02 * tank.length_x);
    let view_y = (-0.04 * tank.wall_height, 1.15 * tank.wall_height);
    let usable_w = (width as i32 - 2 * MARGIN).max(1) as f64;
    let usable_h = (height as i32 - 2 * MARGIN - legend_height).max(1) as f64;
    let scale = (usable_w / (view_x.1 - view_x.0)).min(usable_h / (view_y.1 - view_y.0));
    // Centred in the space below the legend.
    let left = MARGIN as f64 + (usable_w - scale * (view_x.1 - view_x.0)) / 2.0;
    let bottom = (MARGIN + legend_height) as f64 + (usable_h + scale * (view_y.1 - view_y.0)) / 2.0;
    let to_pixel = |x: f64, y: f64| {
        Point::new(
            (left + (x - view_x.0) * scale).round() as i32,
            (bottom - (y - view_y.0) * scale).round() as i32,
        )
    };

    let wall = PrimitiveStyle::with_stroke(TANK, 2);
    let (floor_left, floor_right) = (to_pixel(0.0, 0.0), to_pixel(tank.length_x, 0.0));
    let (top_left, top_right) = (to_pixel(0.0, tank.wall_height), to_pixel(tank.length_x, tank.wall_height));
    for (a, b) in [(top_left, floor_left), (floor_left, floor_right), (floor_right, top_right)] {
        let Ok(()) = Line::new(a, b).into_styled(wall).draw(&mut image);
    }
    let rest = to_pixel(0.0, tank.rest_level).y;
    let dash = PrimitiveStyle::with_stroke(REST_LEVEL, 1);
    for x in (floor_left.x..floor_right.x).step_by(8) {
        let end = (x + 4).min(floor_right.x);
        let Ok(()) = Line::new(Point::new(x, rest), Point::new(end, rest)).into_styled(dash).draw(&mut image);
    }

    // Dots large enough to tell the colours apart at the default 480-pixel tile, growing with it.
    let diameter = ((width as f64 / 120.0).round() as u32).max(3);
    let dot = |(x, y): (f64, f64), colour| {
        let centre = to_pixel(x, y);
        Circle::with_center(centre, diameter).into_styled(PrimitiveStyle::with_fill(colour))
    };
    for p in &frame.surface {
        let Ok(()) = dot((p[0], p[1]), SURFACE).draw(&mut image);
    }
    for p in &frame.splash {
        let Ok(()) = dot((p[0], p[1]), SPLASH).draw(&mut image);
    }

    let legend = [
        (format!("surface particles: {}", frame.surface.len()), SURFACE),
        (format!("splash particles: {}   dashed: rest level", frame.splash.len()), SPLASH),
    ];
    for (line, (text, colour)) in legend.iter().enumerate() {
        let baseline = MARGIN + (line as i32 + 1) * FONT_6X10.character_size.height as i32;
        let Ok(_) = Text::new(text, Point::new(MARGIN, baseline), MonoTextStyle::new(&FONT_6X10, *colour))
            .draw(&mut image);
    }
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(image: &PngTarget, colour: Rgb888) -> usize {
        image.colors().filter(|&c| c == colour).count()
    }

    #[test]
    fn particles_are_drawn_by_kind_inside_the_tank_on_a_light_background() {
        let tank = Tank { length_x: 1.6, rest_level: 0.16, wall_height: 0.32 };
        let surface = SurfaceFrame { surface: vec![[0.8, 0.16]], splash: vec![] };
        let both = SurfaceFrame { surface: vec![[0.8, 0.16]], splash: vec![[0.4, 0.25, 0.0, 0.0]] };
        let (one, two) =
            (side_view(&surface, &tank, 480, 270).unwrap(), side_view(&both, &tank, 480, 270).unwrap());
        assert!(count(&one, BACKGROUND) > 480 * 270 / 2, "the background dominates");
        // The splash particle adds its own colour and leaves the surface particle's alone.
        assert_eq!(count(&one, SURFACE), count(&two, SURFACE));
        assert!(count(&two, SPLASH) > count(&one, SPLASH));
    }

    #[test]
    fn the_tank_keeps_its_aspect_ratio() {
        // A 5:1 tank in a 16:9 tile: the floor is the tank's width, and its walls a fifth of it.
        let tank = Tank { length_x: 1.6, rest_level: 0.16, wall_height: 0.32 };
        let image = side_view(&SurfaceFrame { surface: vec![], splash: vec![] }, &tank, 480, 270).unwrap();
        let dark_columns = |y: u32| (0..480).filter(|&x| image.pixel(x, y) == Some(TANK)).count();
        let dark_rows = |x: u32| (0..270).filter(|&y| image.pixel(x, y) == Some(TANK)).count();
        let floor_y = (0..270).max_by_key(|&y| dark_columns(y)).unwrap();
        let floor = dark_columns(floor_y);
        let wall_x = (0..480).max_by_key(|&x| dark_rows(x)).unwrap();
        let ratio = floor as f64 / dark_rows(wall_x) as f64;
        assert!((ratio - 5.0).abs() < 0.3, "floor {floor} px, wall {} px", dark_rows(wall_x));
    }
}
