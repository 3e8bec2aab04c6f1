//! Host side of waveslice (std, float64).
//!
//! Layers, from the simulation to the pixels:
//!
//! - [`mps`]: the 2D Moving Particle Semi-implicit simulator that produces frames.
//! - [`frames`]: one stored simulation instant (surface and splash particles), and the
//!   external-frames directory format (`frames.toml` plus one CSV per frame).
//! - [`fbm`]: the float64 fBm noise table of SPEC §4 (Fourier filtering, pinned white noise).
//! - [`reference`]: an independent float64 literal implementation of eq. (5)–(7), for tests and
//!   the speed/accuracy chart.
//! - [`render`]: the embedded-graphics renderer and the PNG target.
pub mod fbm;
pub mod frames;
pub mod mps;
pub mod reference;
pub mod render;
pub mod validate;
