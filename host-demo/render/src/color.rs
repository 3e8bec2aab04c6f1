//! Linear-light colour, and its one conversion to the 8-bit colour a `DrawTarget` takes.
//!
//! All shading adds and scales radiance in linear light; only [`LinearRgb::to_rgb888`] encodes.
//! The encoding is gamma 2 (a square root): close to sRGB's curve, exact to reproduce in a
//! test, and a `sqrt` is several times cheaper than `powf(1/2.2)` at a few million samples per
//! frame.

use core::ops::{Add, Mul};

use embedded_graphics::pixelcolor::Rgb888;

/// A colour in linear light, each channel nominally in `[0, 1]` (brighter values, such as the
/// sun disc, are allowed and clip to white when encoded).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct LinearRgb {
    /// Red radiance, linear, nominally 0..=1.
    pub red: f64,
    /// Green radiance, linear, nominally 0..=1.
    pub green: f64,
    /// Blue radiance, linear, nominally 0..=1.
    pub blue: f64,
}

impl LinearRgb {
    /// Black: no light.
    pub const BLACK: Self = Self::new(0.0, 0.0, 0.0);

    /// A colour from its three linear channels.
    pub const fn new(red: f64, green: f64, blue: f64) -> Self {
        Self { red, green, blue }
    }

    /// The same value in every channel (a grey, or a colourless weight).
    pub const fn splat(value: f64) -> Self {
        Self::new(value, value, value)
    }

    /// Channel-wise product: a colour filtered by another (transmittance, albedo).
    pub fn filtered_by(self, filter: Self) -> Self {
        Self::new(self.red * filter.red, self.green * filter.green, self.blue * filter.blue)
    }

    /// `self + (other − self)·t`: equal to `self` exactly when `other == self`, whatever `t`.
    pub fn lerp(self, other: Self, t: f64) -> Self {
        Self::new(
            self.red + (other.red - self.red) * t,
            self.green + (other.green - self.green) * t,
            self.blue + (other.blue - self.blue) * t,
        )
    }

    /// Encode for display: clamp each channel to `[0, 1]`, apply gamma 2 (square root), and round
    /// to the nearest of 0..=255. A non-finite channel encodes as 0, so a numeric slip shows as
    /// black rather than aborting a long render.
    pub fn to_rgb888(self) -> Rgb888 {
        Rgb888::new(encode_channel(self.red), encode_channel(self.green), encode_channel(self.blue))
    }
}

/// Gamma-2 encoding of one linear channel to 8 bits, rounding half up.
fn encode_channel(linear: f64) -> u8 {
    // `f64::clamp` keeps NaN, which the cast would turn into 0 anyway; say so explicitly.
    let clamped = if linear.is_nan() { 0.0 } else { linear.clamp(0.0, 1.0) };
    // In [0.5, 255.5], so the truncating cast is the rounding we want and cannot overflow.
    (clamped.sqrt() * 255.0 + 0.5) as u8
}

impl Add for LinearRgb {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Self::new(self.red + other.red, self.green + other.green, self.blue + other.blue)
    }
}

impl Mul<f64> for LinearRgb {
    type Output = Self;
    fn mul(self, factor: f64) -> Self {
        Self::new(self.red * factor, self.green * factor, self.blue * factor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encoding_clamps_and_rounds() {
        assert_eq!(LinearRgb::splat(0.0).to_rgb888(), Rgb888::new(0, 0, 0));
        assert_eq!(LinearRgb::splat(1.0).to_rgb888(), Rgb888::new(255, 255, 255));
        assert_eq!(LinearRgb::splat(7.0).to_rgb888(), Rgb888::new(255, 255, 255));
        assert_eq!(LinearRgb::splat(-1.0).to_rgb888(), Rgb888::new(0, 0, 0));
        assert_eq!(LinearRgb::splat(f64::NAN).to_rgb888(), Rgb888::new(0, 0, 0));
        // 0.25 linear is 0.5 encoded: 127.5 + 0.5 rounds to 128.
        assert_eq!(LinearRgb::new(0.25, 0.0, 1.0).to_rgb888(), Rgb888::new(128, 0, 255));
    }

    #[test]
    fn lerp_between_equal_colours_is_exact() {
        let colour = LinearRgb::new(0.1, 0.7, 0.3);
        for t in [0.0, 0.123, 0.5, 0.999] {
            assert_eq!(colour.lerp(colour, t), colour);
        }
    }
}
