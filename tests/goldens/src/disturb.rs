//! The scripted disturbance sequence on the tiny fixture, and its replay: one copy of both,
//! compiled by the host test that pins [`GOLDEN_DISTURBANCE`](crate::GOLDEN_DISTURBANCE), by
//! the netcode example's peers and by the Cortex-M4 firmware, so each target computes the
//! digest with its own code generation from the same inputs.

use waveslice_core::disturbance::{Disturbance, Disturbed, LayerScales, Mover, TickClock};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, HeightField, Settings, Surge};

use crate::{FNV_OFFSET, fnv1a64};

/// Noise rows per tick of the scripted sequence (Q16.16): ½, i.e. 0.014 375 s of the tiny
/// fixture (A = 1.4375 frames per noise row, 0.02 s per frame), about 70 ticks per second.
pub const DISTURB_TAU_PER_TICK_Q16: u32 = 1 << 15;
/// Damping of the scripted sequence's layer, Q0.16 per tick.
pub const DISTURB_DAMPING_Q16: u32 = 256;
/// Ticks the sequence runs (0 ..= this).
pub const DISTURB_TICKS: u64 = 160;
/// The tiny fixture's layer: an 8 × 8 grid over its 16 × 16 mesh (2 × 2 mesh cells per grid cell).
pub type TinyLayer = Disturbance<16, 8, 8>;
/// The tiny fixture disturbed.
pub type TinyDisturbed<'a> = Disturbed<Surge<'a, 16, 16, 32>, 16, 8, 8>;

/// One input of the script.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DisturbInput {
    /// `Disturbance::impulse(x, z, radius, strength)`.
    Impulse {
        /// Q16.16 mesh cells.
        x_q16: i32,
        /// Q16.16 mesh cells.
        z_q16: i32,
        /// Q16.16 mesh cells.
        radius_q16: i32,
        /// Quanta.
        strength: i32,
    },
    /// `Disturbance::set_mover(slot, mover)`.
    Mover {
        /// Slot.
        slot: usize,
        /// The mover, or `None` to stop it.
        mover: Option<Mover>,
    },
}

const fn cells(c: f64) -> i32 {
    (c * 65536.0) as i32
}

const fn impulse(x: f64, z: f64, r: f64, strength: i32) -> DisturbInput {
    DisturbInput::Impulse { x_q16: cells(x), z_q16: cells(z), radius_q16: cells(r), strength }
}

const fn mover(slot: usize, x: f64, z: f64, vx: f64, vz: f64, r: f64, strength: i32) -> DisturbInput {
    let m = Mover {
        x_q16: cells(x),
        z_q16: cells(z),
        vx_q16: cells(vx),
        vz_q16: cells(vz),
        radius_q16: cells(r),
        strength,
    };
    DisturbInput::Mover { slot, mover: Some(m) }
}

/// The script: `(tick, input)` in the order they are applied (after that tick's step). It
/// pins impulses of both signs, two movers (one leaving the mesh, one stopped), saturation,
/// and refused inputs (outside the mesh, radius and strength out of range), which must leave
/// the layer alone.
pub const DISTURB_SCRIPT: &[(u64, DisturbInput)] = &[
    (0, impulse(5.5, 6.0, 3.0, -3000)),
    (3, impulse(11.25, 4.75, 2.0, 2500)),
    (10, mover(0, 1.0, 12.0, 0.25, 0.0, 2.5, -200)),
    (24, impulse(8.0, 8.0, 4.0, 16384)),
    (24, impulse(8.0, 8.0, 4.0, 16384)),
    (30, impulse(16.5, 3.0, 2.0, 100)),
    (30, impulse(3.0, 3.0, 1.0, 100)),
    (30, impulse(3.0, 3.0, 2.0, 16385)),
    (45, mover(1, 15.0, 2.0, -0.5, 0.25, 2.0, 150)),
    (70, DisturbInput::Mover { slot: 0, mover: None }),
    (100, impulse(0.0, 16.0, 8.0, -8000)),
];

/// Half-sizes (Q16.16 mesh cells) of the replay's `footprint_height`: 1.5 × 0.75 cells.
pub const DISTURB_FOOTPRINT_Q16: (i32, i32) = (cells(1.5), cells(0.75));

/// Points (Q16.16 mesh cells) where the replay hashes `velocity_at` and `footprint_height`
/// ([`DISTURB_FOOTPRINT_Q16`]) every 8 ticks.
pub const DISTURB_PROBES: [(i32, i32); 4] =
    [(cells(5.5), cells(6.0)), (cells(8.0), cells(8.0)), (cells(12.3), cells(3.1)), (0, cells(16.0))];

/// The tiny fixture disturbed at tick 0 (Settings from the blob, the script's clock and damping).
pub fn tiny_disturbed(bytes: &[u8]) -> Result<TinyDisturbed<'_>, &'static str> {
    let blob = Blob::new_checked(bytes).map_err(|_| "Blob::new_checked")?;
    let settings = Settings::from_blob(&blob);
    let clock = TickClock::new(U16F16::from_bits(DISTURB_TAU_PER_TICK_Q16));
    let surge = Surge::<16, 16, 32>::new(blob, settings).map_err(|_| "Surge::new")?;
    let scales = LayerScales::of(blob.fields(), 16, &settings, clock);
    let layer = TinyLayer::new(scales, DISTURB_DAMPING_Q16).map_err(|_| "Disturbance::new")?;
    Disturbed::new(surge, layer, clock).map_err(|_| "Disturbed::new")
}

/// Applies `input`, returning the words the digest hashes for it: the report's cells and
/// saturated cells, or `u32::MAX` and 0 for a refused input.
pub fn apply(field: &mut TinyDisturbed<'_>, input: DisturbInput) -> [u32; 2] {
    let layer = field.layer_mut();
    match input {
        DisturbInput::Impulse { x_q16, z_q16, radius_q16, strength } => {
            match layer.impulse(x_q16, z_q16, radius_q16, strength) {
                Ok(r) => [r.cells, r.saturated],
                Err(_) => [u32::MAX, 0],
            }
        }
        DisturbInput::Mover { slot, mover } => match layer.set_mover(slot, mover) {
            Ok(()) => [0, 0],
            Err(_) => [u32::MAX, 0],
        },
    }
}

/// Hashes one tick of the replay into `h`: every row of the disturbed field (i16 LE) and,
/// every 8 ticks, `velocity_at` (i32 LE; `i32::MIN` for an error) and `footprint_height` (i16
/// LE; `i16::MIN`) at [`DISTURB_PROBES`].
pub fn hash_tick(field: &mut TinyDisturbed<'_>, mut h: u64) -> u64 {
    let mut row = [0i16; 16];
    for m in 0..16 {
        if field.row(m, &mut row).is_err() {
            row = [i16::MIN; 16];
        }
        for v in row {
            h = fnv1a64(h, &v.to_le_bytes());
        }
    }
    if field.tick() % 8 == 0 {
        for (x, z) in DISTURB_PROBES {
            let v = field.velocity_at(x, z).unwrap_or(i32::MIN);
            let (rx, rz) = DISTURB_FOOTPRINT_Q16;
            let f = field.footprint_height(x, z, rx, rz).unwrap_or(i16::MIN);
            h = fnv1a64(h, &v.to_le_bytes());
            h = fnv1a64(h, &f.to_le_bytes());
        }
    }
    h
}

/// The digest of the scripted sequence on `bytes` (the tiny fixture): for each tick 0 ..=
/// [`DISTURB_TICKS`], the step's report (from tick 1: saturated cells and movers that left,
/// u32 LE), each of the tick's inputs' words ([`apply`]), then [`hash_tick`].
pub fn disturbance_digest(bytes: &[u8]) -> Result<u64, &'static str> {
    let mut field = tiny_disturbed(bytes)?;
    let mut h = FNV_OFFSET;
    for tick in 0..=DISTURB_TICKS {
        if tick > 0 {
            let r = field.step().map_err(|_| "Disturbed::step")?;
            h = fnv1a64(h, &r.saturated.to_le_bytes());
            h = fnv1a64(h, &r.movers_left.to_le_bytes());
        }
        for &(_, input) in DISTURB_SCRIPT.iter().filter(|(t, _)| *t == tick) {
            for word in apply(&mut field, input) {
                h = fnv1a64(h, &word.to_le_bytes());
            }
        }
        h = hash_tick(&mut field, h);
    }
    Ok(h)
}
