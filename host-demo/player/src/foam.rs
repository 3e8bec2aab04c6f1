//! Foam for the CLI's renderer and the browser viewer: the core's [`Foam`] grid ([`waveslice_core::foam`]) stepped on a fixed
//! tick grid over a played blob, fed the steep crests of every tick's field and the splash
//! particles the animator places, and read back as a cover in 0..=1 per mesh cell.
//!
//! The core's decay commutes with its `max` of sources, so the grid at tick `T` depends only on
//! the ticks `T − steps_to_clear + 1 ..= T`: a [`FoamTracker`] replays those from an empty grid
//! when asked for a tick out of sequence, and steps on from its last tick otherwise. Both give
//! the same bits, so a rendered frame depends on its clock alone, not on which frames were
//! rendered before it.

use crate::Player;
use waveslice_core::blob::HeaderFields;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::fixed_point::from_q16;
use waveslice_core::{Foam, FoamError, FoamMesh, FoamSettings, PlacedSplash, SlopeScale};

/// Largest grid side the host uses: the paper's 128-cell mesh, cell for cell (16 KiB). A
/// device would take a coarser grid; on a host the mesh's own resolution keeps the foam on
/// the crest instead of smearing it over a coarse cell's width of the front.
const MAX_GRID: usize = 128;

/// How foam is made and kept, as a user states it (metres, seconds, slopes);
/// [`FoamOptions::core_settings`] converts it to the core's integers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoamOptions {
    /// Draw foam at all.
    pub enabled: bool,
    /// Surface slope (rise over run) above which a crest starts to foam.
    pub steep_from: f64,
    /// Slope at which it foams fully.
    pub steep_full: f64,
    /// Least fall of the slope across one mesh cell at which a steep cell counts as the
    /// crest side of its front (the core's `crest_bend_q16`).
    pub crest_bend: f64,
    /// Lowest elevation above the rest level, as a fraction of the still depth, at which a
    /// steep cell counts as a crest (`None`: any height; a sloshing tank tilts its surface).
    pub crest_above_of_depth: Option<f64>,
    /// Seconds over which foam halves once its source is gone.
    pub half_life: f64,
    /// Seconds between foam ticks.
    pub tick: f64,
    /// Cover a splash particle leaves, 0..=1.
    pub splash: f64,
    /// Radius around a splash particle that it foams, m.
    pub splash_radius: f64,
}

impl Default for FoamOptions {
    fn default() -> Self {
        FoamOptions {
            enabled: true,
            steep_from: 0.5,
            steep_full: 1.0,
            crest_bend: 0.02,
            crest_above_of_depth: None,
            half_life: 0.06,
            tick: 0.02,
            splash: 0.9,
            splash_radius: 0.03,
        }
    }
}

impl FoamOptions {
    /// The core's settings for a blob whose header is `fields`, on a grid of `grid` cells per
    /// side: slopes in Q16.16 (ordered and clamped into the core's range), the crest height in
    /// quanta, the decay per tick from the half-life, the splash cover and radius in coarse
    /// cells. Always valid for the core.
    pub fn core_settings(&self, fields: &HeaderFields, grid: usize) -> FoamSettings {
        let q16 = |slope: f64| (slope * 65_536.0).round().clamp(1.0, f64::from(1u32 << 24)) as u32;
        let full = q16(self.steep_full).max(2);
        let from = q16(self.steep_from).min(full - 1);
        let depth = fields.rest_level.max(0.0);
        let crest = self
            .crest_above_of_depth
            .map_or(f64::from(i16::MIN), |share| (share * depth / fields.height_quantum).round());
        let decay =
            if self.half_life > 0.0 { (256.0 * (-self.tick / self.half_life).exp2()).floor() } else { 0.0 };
        let coarse_cell = (fields.length_x / grid.max(1) as f64).min(fields.length_z / grid.max(1) as f64);
        FoamSettings {
            steep_from_q16: from,
            steep_full_q16: full,
            crest_bend_q16: (self.crest_bend * 65_536.0).round().clamp(0.0, f64::from(1u32 << 24)) as u32,
            crest_above: crest.clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16,
            decay: decay.clamp(0.0, 255.0) as u8,
            splash: (self.splash * 255.0).round().clamp(0.0, 255.0) as u8,
            splash_radius: (self.splash_radius / coarse_cell).round().clamp(0.0, 8.0) as u8,
        }
    }
}

/// The grid side for a `columns × rows` mesh: the largest power of two at most the smaller
/// side (at least 1) and at most `MAX_GRID` (128).
pub fn grid_side(columns: usize, rows: usize) -> usize {
    let side = columns.min(rows).clamp(1, MAX_GRID);
    1 << side.ilog2()
}

/// A [`Foam`] of any of the host's grid sizes.
trait Grid {
    fn clear(&mut self);
    fn decay(&mut self);
    fn mark_row(&mut self, m: usize, rows: [&[i16]; 3], empty: [&[bool]; 3]) -> Result<(), FoamError>;
    fn add_splash(&mut self, splash: &PlacedSplash);
    fn foam_row(&self, m: usize, out: &mut [u8]) -> Result<(), FoamError>;
    fn steps_to_clear(&self) -> u32;
}

impl<const X: usize, const Z: usize> Grid for Foam<X, Z> {
    fn clear(&mut self) {
        Foam::clear(self);
    }
    fn decay(&mut self) {
        Foam::decay(self);
    }
    fn mark_row(&mut self, m: usize, rows: [&[i16]; 3], empty: [&[bool]; 3]) -> Result<(), FoamError> {
        Foam::mark_row(self, m, rows, Some(empty))
    }
    fn add_splash(&mut self, splash: &PlacedSplash) {
        Foam::add_splash(self, splash);
    }
    fn foam_row(&self, m: usize, out: &mut [u8]) -> Result<(), FoamError> {
        Foam::foam_row(self, m, out)
    }
    fn steps_to_clear(&self) -> u32 {
        Foam::<X, Z>::steps_to_clear(self.settings().decay)
    }
}

fn boxed<const G: usize>(settings: FoamSettings, mesh: FoamMesh) -> Result<Box<dyn Grid>, FoamError> {
    Ok(Box::new(Foam::<G, G>::new(settings, mesh)?))
}

/// Foam over one played blob, stepped tick by tick (see the [module](self) docs).
pub struct FoamTracker {
    grid: Box<dyn Grid>,
    columns: usize,
    rows: usize,
    /// Noise rows per tick.
    tick_rows: f64,
    /// The last tick the grid holds, if any.
    last: Option<i64>,
}

impl std::fmt::Debug for FoamTracker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FoamTracker")
            .field("columns", &self.columns)
            .field("rows", &self.rows)
            .field("tick_rows", &self.tick_rows)
            .field("last", &self.last)
            .finish_non_exhaustive()
    }
}

impl FoamTracker {
    /// A tracker for a blob whose header is `fields`, played on a `columns × rows` mesh;
    /// `None` when `options` turn foam off or the tick is not a positive time.
    pub fn new(fields: &HeaderFields, columns: usize, rows: usize, options: &FoamOptions) -> Option<Self> {
        let seconds_per_row = from_q16(fields.speed_q16) * fields.frame_dt;
        let tick_rows = options.tick / seconds_per_row;
        if !(options.enabled && tick_rows.is_finite() && tick_rows > 0.0) {
            return None;
        }
        let side = grid_side(columns, rows);
        let settings = options.core_settings(fields, side);
        let mesh = FoamMesh {
            columns: u32::try_from(columns).ok()?,
            rows: u32::try_from(rows).ok()?,
            slices: fields.slices,
            scale: SlopeScale::new(fields, columns as u32, rows as u32),
        };
        let grid = match side {
            128 => boxed::<128>(settings, mesh),
            64 => boxed::<64>(settings, mesh),
            32 => boxed::<32>(settings, mesh),
            16 => boxed::<16>(settings, mesh),
            8 => boxed::<8>(settings, mesh),
            4 => boxed::<4>(settings, mesh),
            2 => boxed::<2>(settings, mesh),
            _ => boxed::<1>(settings, mesh),
        }
        .ok()?;
        Some(FoamTracker { grid, columns, rows, tick_rows, last: None })
    }

    /// Ticks the grid remembers: the replay window.
    pub fn window(&self) -> u32 {
        self.grid.steps_to_clear()
    }

    /// The foam cover at clock `tau` (noise rows), 0..=1 per mesh cell, row-major: the grid
    /// of the last tick at or before `tau`. Leaves `player` at `tau`.
    pub fn cover_at(&mut self, player: &mut dyn Player, tau: f64) -> Vec<f64> {
        self.advance_to(player, tau);
        player.set_clock(U16F16::saturating_from_num(tau));
        let mut cover = Vec::new();
        self.cover_bytes(&mut cover);
        cover.into_iter().map(|v| f64::from(v) / 255.0).collect()
    }

    /// Steps the grid to the last tick at or before `tau`: on from the last tick when that is
    /// in the window, else a replay of the window from an empty grid (the same bits).
    fn advance_to(&mut self, player: &mut dyn Player, tau: f64) {
        let target = (tau / self.tick_rows).floor().max(0.0) as i64;
        let window = i64::from(self.window());
        let first = (target - window + 1).max(0);
        let start = match self.last {
            Some(last) if last <= target && last + 1 >= first => last + 1,
            _ => {
                self.grid.clear();
                first
            }
        };
        for tick in start..=target {
            player.set_clock(U16F16::saturating_from_num(tick as f64 * self.tick_rows));
            let field = player.field();
            self.step_field(&field.quanta, &field.empty, &player.splashes());
        }
        self.last = Some(target);
    }

    /// The grid's cover per mesh cell (0..=255, row-major) into `out`.
    pub fn cover_bytes(&self, out: &mut Vec<u8>) {
        out.clear();
        out.resize(self.columns * self.rows, 0);
        for (m, row) in out.chunks_exact_mut(self.columns).enumerate() {
            // m < rows and the chunk has the mesh's columns: foam_row cannot fail.
            if self.grid.foam_row(m, row).is_err() {
                row.fill(0);
            }
        }
    }

    /// Forgets every tick: no foam, and the next [`cover_at`](Self::cover_at) replays.
    pub fn clear(&mut self) {
        self.grid.clear();
        self.last = None;
    }

    /// One tick from a field the caller has played already (`M · N` quanta and empty cells,
    /// row-major, and the splash particles at that clock): decay, then its crests and splashes.
    /// The viewer steps once per drawn frame this way; [`cover_at`](Self::cover_at) keeps to
    /// the fixed tick grid instead.
    pub fn step_field(&mut self, quanta: &[i16], empty_cells: &[bool], splashes: &[PlacedSplash]) {
        self.grid.decay();
        let columns = self.columns;
        let rows = self.rows.min(quanta.len() / columns.max(1));
        let span = |m: usize| m * columns..(m + 1) * columns;
        let row = |m: usize| quanta.get(span(m)).unwrap_or(&[]);
        let empty = |m: usize| empty_cells.get(span(m)).unwrap_or(&[]);
        for m in 0..rows {
            let (below, above) = (m.saturating_sub(1), if m + 1 < rows { m + 1 } else { m });
            // Rows of the played field have the mesh's columns; a mismatch marks nothing.
            let _ = self.grid.mark_row(
                m,
                [row(below), row(m), row(above)],
                [empty(below), empty(m), empty(above)],
            );
        }
        for splash in splashes {
            self.grid.add_splash(splash);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::player;
    use waveslice_core::{Blob, Settings};

    const TINY: &[u8] = include_bytes!("../../../tests/fixtures/tiny.wsb");

    #[test]
    fn grid_sides_are_powers_of_two_up_to_the_mesh() {
        assert_eq!(grid_side(128, 128), 128);
        assert_eq!(grid_side(256, 512), 128);
        assert_eq!(grid_side(16, 16), 16);
        assert_eq!(grid_side(100, 30), 16);
        assert_eq!(grid_side(1, 1), 1);
    }

    /// A clock reached in sequence and one reached afresh give the same cover, and the
    /// cover is a fraction everywhere.
    #[test]
    fn the_cover_depends_on_the_clock_alone() {
        let blob = Blob::new_checked(TINY).unwrap();
        let fields = *blob.fields();
        let mut animator = player(blob, Settings::from_blob(&blob)).unwrap();
        let (columns, rows) = (animator.columns(), animator.rows());
        let options =
            FoamOptions { steep_from: 0.02, steep_full: 0.1, crest_bend: 0.0, ..FoamOptions::default() };
        let mut sequential = FoamTracker::new(&fields, columns, rows, &options).unwrap();
        let clocks = [1.0, 1.3, 2.0, 2.1, 6.0, 9.5];
        let mut any = false;
        for tau in clocks {
            let stepped = sequential.cover_at(&mut *animator, tau);
            let mut fresh = FoamTracker::new(&fields, columns, rows, &options).unwrap();
            assert_eq!(stepped, fresh.cover_at(&mut *animator, tau), "tau {tau}");
            assert!(stepped.iter().all(|c| (0.0..=1.0).contains(c)));
            any |= stepped.iter().any(|&c| c > 0.0);
        }
        assert!(any, "the tiny fixture's waves never foamed at these thresholds");
        let off = FoamOptions { enabled: false, ..options };
        assert!(FoamTracker::new(&fields, columns, rows, &off).is_none());
    }
}
