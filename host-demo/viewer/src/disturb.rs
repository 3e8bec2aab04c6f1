//! The disturbance layer over the loaded scene (the page's clicks), stepped on an integer
//! tick clock as `docs/netcode.md` defines it, and the replay of the scripted disturbance
//! sequence of `waveslice_goldens` (the browser's digest).
//!
//! The layer is the player's ([`waveslice_player::Player::disturbance`]: 32 × 32 grid cells
//! over the paper's 128 × 128 mesh), built for the blob's lengths, its `rest_level` as the
//! depth and the tick's duration, with the core's Courant check. [`Viewer::frame`] adds it to
//! the heights it fills, which is what the core's `Disturbed::row` does row by row.
//!
//! # Ticks
//!
//! The page's clock τ is continuous; the layer's is `TickClock::per_second(rate)`: tick `t`
//! at τ = `t · tau_per_tick`. [`Viewer::advance_disturbance`] steps the layer to the last tick
//! at or before the page's τ, one tick per `tau_per_tick` the clock moved: when the page plays
//! at one tick per displayed frame, one step per frame. A clock that goes back (the slider, a
//! loop) moves the tick back without stepping (the layer's state is not a function of τ: it
//! cannot be replayed backwards), and a jump forward steps at most [`MAX_CATCH_UP`] ticks.

use waveslice_core::blob::Scene;
use waveslice_core::disturbance::{
    DEFAULT_DAMPING_Q16, LayerScales, MAX_DAMPING_Q16, SourceReport, TickClock,
};
use waveslice_player::DisturbanceLayer;

use crate::{Status, Viewer};

/// Most ticks one [`Viewer::advance_disturbance`] steps: 10 s of the scene at 60 ticks per
/// second (a larger jump of the clock steps this many, then moves the tick on).
pub const MAX_CATCH_UP: u64 = 600;

/// The page's default tick rate, ticks per second of the scene.
pub const DEFAULT_TICKS_PER_SECOND: f64 = 60.0;

/// The layer over the loaded scene and its tick clock.
pub(crate) struct ViewerLayer {
    pub(crate) layer: Box<dyn DisturbanceLayer>,
    pub(crate) clock: TickClock,
    /// The tick the layer has been stepped to (`None`: not yet placed on the page's clock).
    pub(crate) tick: Option<u64>,
    /// Cells the last step or source saturated, summed since the layer was built.
    pub(crate) saturated: u64,
}

impl Viewer {
    /// Builds a quiet layer over the loaded scene for `ticks_per_second` ticks per second of the
    /// scene (at the settings in force) and `damping_q16` (Q0.16 per tick): the core checks the
    /// grid, the scales and the Courant number. On an error the message is the core's and the
    /// viewer has no layer (the water plays undisturbed).
    pub fn build_disturbance(&mut self, ticks_per_second: f64, damping_q16: u32) -> Status {
        self.disturbance = None;
        let Some(loaded) = self.loaded.as_ref() else {
            return self.fail(Status::NoBlob, "no blob loaded".into());
        };
        if !(ticks_per_second.is_finite() && ticks_per_second > 0.0) {
            return self.fail(
                Status::BadArgument,
                format!(
                    "disturbance layer: ticks per second = {ticks_per_second}, allowed: a finite number > 0"
                ),
            );
        }
        if damping_q16 > MAX_DAMPING_Q16 {
            return self.fail(
                Status::BadArgument,
                format!(
                    "disturbance layer: damping = {damping_q16} (Q0.16 per tick), allowed: 0..={MAX_DAMPING_Q16}"
                ),
            );
        }
        let clock = TickClock::per_second(ticks_per_second, &loaded.settings, &loaded.fields);
        if clock.tau_per_tick().to_bits() == 0 {
            return self.fail(
                Status::BadArgument,
                format!(
                    "disturbance layer: {ticks_per_second} ticks per second is shorter than the clock's \
                     resolution (2^-16 noise rows per tick)"
                ),
            );
        }
        let scales = LayerScales::of(&loaded.fields, loaded.field.rows(), &loaded.settings, clock);
        match loaded.field.disturbance(scales, damping_q16) {
            Ok(layer) => {
                self.disturbance = Some(ViewerLayer { layer, clock, tick: None, saturated: 0 });
                Status::Ok
            }
            Err(e) => self.fail(Status::Disturbance, e.to_string()),
        }
    }

    /// [`Self::build_disturbance`] at [`DEFAULT_TICKS_PER_SECOND`] and the core's default damping.
    pub fn build_default_disturbance(&mut self) -> Status {
        self.build_disturbance(DEFAULT_TICKS_PER_SECOND, DEFAULT_DAMPING_Q16)
    }

    /// Adds an impulse at `(x_q16, z_q16)` (Q16.16 mesh cells, as the point queries) of
    /// `radius_q16` (Q16.16 mesh cells) and `strength` height quanta: the core checks all
    /// four. The cells it changed, or an error with the core's message.
    pub fn disturb(
        &mut self,
        x_q16: i32,
        z_q16: i32,
        radius_q16: i32,
        strength: i32,
    ) -> Result<SourceReport, Status> {
        let Some(d) = self.disturbance.as_mut() else {
            return Err(self.fail(Status::NoLayer, NO_LAYER.into()));
        };
        match d.layer.impulse(x_q16, z_q16, radius_q16, strength) {
            Ok(report) => {
                d.saturated += u64::from(report.saturated);
                Ok(report)
            }
            Err(e) => Err(self.fail(Status::BadArgument, e.to_string())),
        }
    }

    /// Steps the layer `ticks` ticks (the tick follows); how many cells saturated.
    pub fn step_disturbance(&mut self, ticks: u32) -> Result<u32, Status> {
        let Some(d) = self.disturbance.as_mut() else {
            return Err(self.fail(Status::NoLayer, NO_LAYER.into()));
        };
        let mut saturated = 0u32;
        for _ in 0..ticks {
            saturated = saturated.saturating_add(d.layer.step().saturated);
        }
        d.tick = d.tick.map(|t| t.saturating_add(u64::from(ticks)));
        d.saturated += u64::from(saturated);
        Ok(saturated)
    }

    /// Steps the layer to the last tick at or before the page's clock `tau_q16` (see the
    /// module docs, "Ticks"); the ticks stepped.
    pub fn advance_disturbance(&mut self, tau_q16: u32) -> Result<u64, Status> {
        let Some(d) = self.disturbance.as_mut() else {
            return Err(self.fail(Status::NoLayer, NO_LAYER.into()));
        };
        let per_tick = u64::from(d.clock.tau_per_tick().to_bits()).max(1);
        let target = u64::from(tau_q16) / per_tick;
        let from = d.tick.unwrap_or(target);
        let ticks = target.saturating_sub(from).min(MAX_CATCH_UP);
        for _ in 0..ticks {
            d.saturated += u64::from(d.layer.step().saturated);
        }
        d.tick = Some(target);
        Ok(ticks)
    }

    /// Clears the layer (both grids and the moving sources).
    pub fn clear_disturbance(&mut self) -> Status {
        let Some(d) = self.disturbance.as_mut() else {
            return self.fail(Status::NoLayer, NO_LAYER.into());
        };
        d.layer.clear();
        Status::Ok
    }

    /// The layer, if one is built.
    pub fn disturbance_layer(&self) -> Option<&dyn DisturbanceLayer> {
        self.disturbance.as_ref().map(|d| &*d.layer)
    }

    /// The layer's tick clock, if one is built.
    pub fn disturbance_clock(&self) -> Option<TickClock> {
        self.disturbance.as_ref().map(|d| d.clock)
    }

    /// The tick the layer has been stepped to (`None` before the first advance).
    pub fn disturbance_tick(&self) -> Option<u64> {
        self.disturbance.as_ref().and_then(|d| d.tick)
    }

    /// Cells saturated by steps and sources since the layer was built.
    pub fn disturbance_saturated(&self) -> u64 {
        self.disturbance.as_ref().map_or(0, |d| d.saturated)
    }

    /// Replays the scripted disturbance sequence of `waveslice_goldens` (`DISTURB_SCRIPT`:
    /// 160 ticks of impulses, movers and refused inputs) on the loaded blob, which must be the
    /// tiny fixture's size (a 16 × 16, K = 32 surge), and returns its digest (FNV-1a 64): in
    /// the browser, the digest wasm computes, to compare with `GOLDEN_DISTURBANCE`. The
    /// viewer's own layer and frame are left alone.
    pub fn replay_disturbances(&mut self) -> Result<u64, Status> {
        let Some(loaded) = self.loaded.as_ref() else {
            return Err(self.fail(Status::NoBlob, "no blob loaded".into()));
        };
        let f = &loaded.fields;
        if (f.columns, f.rows, f.slices) != (16, 16, 32) || !matches!(f.scene, Scene::Surge) {
            let message = format!(
                "the scripted disturbance sequence replays on the tiny fixture (a 16 x 16, K = 32 surge); \
                 the loaded blob is a {} x {}, K = {} {}",
                f.columns,
                f.rows,
                f.slices,
                ["surge", "ripple", "whirlpool"].get(usize::from(f.scene.code())).unwrap_or(&"scene")
            );
            return Err(self.fail(Status::BadArgument, message));
        }
        match waveslice_goldens::disturbance_digest(loaded.bytes) {
            Ok(digest) => Ok(digest),
            Err(what) => {
                Err(self.fail(Status::Disturbance, format!("the disturbance replay failed at {what}")))
            }
        }
    }
}

const NO_LAYER: &str = "no disturbance layer: load a blob, then build one (ws_disturb_new)";

/// Adds the layer to a frame's heights (nothing while it is idle or absent).
pub(crate) fn add_layer(layer: Option<&ViewerLayer>, heights: &mut [i16]) {
    if let Some(d) = layer {
        d.layer.add_to_rows(heights);
    }
}

#[cfg(test)]
mod tests {
    use waveslice_core::disturbance::{Disturbance, Disturbed, LayerScales, TickClock};
    use waveslice_core::{Blob, HeightField, Settings, Surge};
    use waveslice_goldens::GOLDEN_DISTURBANCE;

    use crate::exports::*;
    use crate::{MAX_CATCH_UP, Status};

    const TINY: &[u8] = include_bytes!("../../../tests/fixtures/tiny.wsb");
    const TINY_RIPPLE: &[u8] = include_bytes!("../../../tests/fixtures/tiny-ripple.wsb");

    fn load(bytes: &[u8]) {
        assert!(!ws_blob_buffer(bytes.len() as u32).is_null());
        with_viewer(|v| {
            v.blob_buffer(bytes.len() as u32).unwrap().copy_from_slice(bytes);
            assert_eq!(v.load(), Status::Ok, "{}", v.error_message());
        });
    }

    fn message() -> String {
        with_viewer(|v| v.error_message().to_owned())
    }

    fn frame(tau_q16: u32) -> Vec<i16> {
        assert!(!ws_frame(tau_q16).is_null(), "{}", message());
        with_viewer(|v| v.heights().to_vec())
    }

    #[test]
    fn the_replay_through_the_exports_has_the_golden_digest() {
        load(TINY);
        assert_eq!(ws_disturb_replay(), 0, "{}", message());
        let got = ws_disturb_digest();
        assert_eq!(got, GOLDEN_DISTURBANCE, "got {got:#018x}, want {GOLDEN_DISTURBANCE:#018x}");
        // Another scene of the same size is refused, naming what the replay needs.
        load(TINY_RIPPLE);
        assert_eq!(ws_disturb_replay(), Status::BadArgument as i32);
        assert!(message().contains("16 x 16, K = 32 surge") && message().contains("ripple"), "{}", message());
    }

    /// The layer the viewer adds to its frames is the core's `Disturbed` on the same scene,
    /// clock and sources, cell for cell, tick after tick.
    #[test]
    fn disturbed_frames_are_the_cores_disturbed_rows() {
        load(TINY);
        let rate = 70.0;
        assert_eq!(ws_disturb_new(rate, 256), 0, "{}", message());
        assert_eq!((ws_disturb_grid_x(), ws_disturb_grid_z()), (8, 8));
        let blob = Blob::new_checked(TINY).unwrap();
        let settings = Settings::from_blob(&blob);
        let clock = TickClock::per_second(rate, &settings, blob.fields());
        assert_eq!(ws_disturb_tau_per_tick(), clock.tau_per_tick().to_bits());
        let surge = Surge::<16, 16, 32>::new(blob, settings).unwrap();
        let layer =
            Disturbance::<16, 8, 8>::new(LayerScales::of(blob.fields(), 16, &settings, clock), 256).unwrap();
        let mut core = Disturbed::new(surge, layer, clock).unwrap();
        let cells = |c: f64| (c * 65536.0) as i32;
        let undisturbed = frame(0);
        assert_eq!(ws_disturb_advance(0), 0);
        assert_eq!(ws_disturb_impulse(cells(5.5), cells(6.0), cells(3.0), -3000), 0, "{}", message());
        core.layer_mut().impulse(cells(5.5), cells(6.0), cells(3.0), -3000).unwrap();
        assert_eq!(ws_disturb_active(), 1);
        let mut changed = 0;
        for tick in 0..=60u64 {
            if tick > 0 {
                core.step().unwrap();
            }
            // The tick's inputs after its step (docs/netcode.md): the page advances first.
            let tau = clock.tau(tick).unwrap().to_bits();
            assert_eq!(ws_disturb_advance(tau), 0);
            assert_eq!(ws_disturb_tick(), tick as f64);
            if tick == 30 {
                assert_eq!(ws_disturb_impulse(cells(12.0), cells(3.0), cells(2.0), 2500), 0);
                core.layer_mut().impulse(cells(12.0), cells(3.0), cells(2.0), 2500).unwrap();
            }
            let got = frame(tau);
            let mut want = [0i16; 16];
            for m in 0..16 {
                core.row(m, &mut want).unwrap();
                assert_eq!(got[m * 16..m * 16 + 16], want, "tick {tick}, row {m}");
            }
            changed += (tick > 0 && got != frame_without_layer(tau)) as u32;
        }
        assert!(changed > 50, "the layer changed only {changed} of 60 frames");
        // The first frame: the impulse's bump, a trough round (5.5, 6).
        let first = {
            ws_disturb_new(rate, 256);
            ws_disturb_impulse(cells(5.5), cells(6.0), cells(3.0), -3000);
            frame(0)
        };
        assert!(
            first[6 * 16 + 5] < undisturbed[6 * 16 + 5] - 1000,
            "{} {}",
            first[6 * 16 + 5],
            undisturbed[6 * 16 + 5]
        );
        assert_eq!(first[15 * 16 + 15], undisturbed[15 * 16 + 15]);
    }

    /// The frame at `tau` without the layer: the host player's own fill.
    fn frame_without_layer(tau: u32) -> Vec<i16> {
        let blob = Blob::new_checked(TINY).unwrap();
        let mut host = waveslice_player::player(blob, Settings::from_blob(&blob)).unwrap();
        host.set_clock(waveslice_core::fixed::types::U16F16::from_bits(tau));
        host.field().quanta
    }

    /// Every scene gets the layer (the player builds it whatever the animator).
    #[test]
    fn the_ripple_and_the_whirlpool_are_disturbed_too() {
        const TINY_WHIRLPOOL: &[u8] = include_bytes!("../../../tests/fixtures/tiny-whirlpool.wsb");
        for bytes in [TINY_RIPPLE, TINY_WHIRLPOOL] {
            load(bytes);
            let calm = frame(50_000);
            assert_eq!(ws_disturb_new(60.0, 256), 0, "{}", message());
            assert_eq!(ws_disturb_impulse(8 << 16, 8 << 16, 3 << 16, 4000), 0, "{}", message());
            let poked = frame(50_000);
            assert!(
                poked[8 * 16 + 8] > calm[8 * 16 + 8] + 2000,
                "{} {}",
                poked[8 * 16 + 8],
                calm[8 * 16 + 8]
            );
            assert_eq!(poked[0], calm[0], "a corner far from the bump is untouched");
        }
    }

    #[test]
    fn the_clock_steps_the_layer_forward_only_and_at_most_the_catch_up() {
        load(TINY);
        assert_eq!(ws_disturb_new(60.0, 256), 0, "{}", message());
        let per_tick = ws_disturb_tau_per_tick();
        assert_eq!(ws_disturb_tick(), -1.0);
        assert_eq!(with_viewer(|v| v.advance_disturbance(10 * per_tick)), Ok(0), "placed, not stepped");
        assert_eq!(with_viewer(|v| v.advance_disturbance(13 * per_tick + per_tick / 2)), Ok(3));
        assert_eq!(ws_disturb_tick(), 13.0);
        assert_eq!(with_viewer(|v| v.advance_disturbance(2 * per_tick)), Ok(0), "back: no step");
        assert_eq!(ws_disturb_tick(), 2.0);
        let far = 2 + 5 * MAX_CATCH_UP as u32;
        assert_eq!(with_viewer(|v| v.advance_disturbance(far * per_tick)), Ok(MAX_CATCH_UP));
        assert_eq!(ws_disturb_tick(), far as f64);
    }

    #[test]
    fn bad_layers_and_sources_get_the_cores_message() {
        load(TINY);
        // No layer yet.
        assert_eq!(ws_disturb_impulse(0, 0, 1 << 17, 100), Status::NoLayer as i32);
        assert!(message().contains("no disturbance layer"), "{}", message());
        // One tick per second of the scene: c·Δt far above a grid cell.
        assert_eq!(ws_disturb_new(1.0, 256), Status::Disturbance as i32);
        assert!(
            message().contains("Courant number") && message().contains("exceeds its bound 1"),
            "{}",
            message()
        );
        assert_eq!(ws_disturb_grid_x(), 0);
        assert_eq!(ws_disturb_new(f64::NAN, 256), Status::BadArgument as i32);
        assert_eq!(ws_disturb_new(60.0, 5000), Status::BadArgument as i32);
        assert!(message().contains("damping = 5000") && message().contains("0..=4096"), "{}", message());
        assert_eq!(ws_disturb_new(60.0, 256), 0, "{}", message());
        let (min, max) = (ws_disturb_radius_min_q16(), ws_disturb_radius_max_q16());
        assert_eq!((min, max), (2 << 16, 8 << 16));
        assert_eq!(ws_disturb_impulse(17 << 16, 0, min, 100), Status::BadArgument as i32);
        assert!(message().contains("outside the mesh"), "{}", message());
        assert_eq!(ws_disturb_impulse(8 << 16, 8 << 16, max + 1, 100), Status::BadArgument as i32);
        assert!(message().contains("radius"), "{}", message());
        assert_eq!(
            ws_disturb_impulse(8 << 16, 8 << 16, min, ws_disturb_max_strength() + 1),
            Status::BadArgument as i32
        );
        assert!(message().contains("strength = 16385"), "{}", message());
        assert_eq!(ws_disturb_active(), 0, "refused sources leave the layer quiet");
        // A load drops the layer (its grid and clock belong to the old blob).
        assert_eq!(ws_disturb_impulse(8 << 16, 8 << 16, min, 100), 0);
        load(TINY);
        assert_eq!(ws_disturb_grid_x(), 0);
        assert_eq!(ws_disturb_clear(), Status::NoLayer as i32);
    }
}
