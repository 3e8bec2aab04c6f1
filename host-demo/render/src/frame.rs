//! The renderer's working image: linear colour and first-surface distance per pixel, drawn
//! into the caller's `DrawTarget` once, at the end.

use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;

use super::color::LinearRgb;

/// A `width × height` linear-light image with a distance buffer, row-major.
#[derive(Clone, Debug)]
pub(crate) struct LinearFrame {
    pub width: usize,
    pub height: usize,
    pub colors: Vec<LinearRgb>,
    /// Distance from the eye to the nearest water seen in each pixel, metres (∞: none).
    pub distances: Vec<f64>,
}

impl LinearFrame {
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            colors: vec![LinearRgb::BLACK; width * height],
            distances: vec![f64::INFINITY; width * height],
        }
    }

    /// Draw every pixel exactly once into `area` of `target` (`area` has this frame's size).
    pub fn present<D>(&self, target: &mut D, area: &Rectangle) -> Result<(), D::Error>
    where
        D: DrawTarget<Color = Rgb888>,
    {
        target.fill_contiguous(area, self.colors.iter().map(|color| color.to_rgb888()))
    }
}
