//! Foam: a per-cell intensity where crests are steep and where the simulation threw splash
//! particles, kept on a coarse `X × Z` grid of `u8`, decaying step by step, and read back per
//! mesh row, bilinearly upsampled ([`Foam::foam_row`]), beside the heights.
//!
//! # What marks foam
//!
//! - **Steep crests.** A cell of a row a scene produced foams when its surface slope
//!   `|∇h|` (the differences [`HeightField::normals_row`] uses: central inside, one-sided at
//!   the mesh's edges, scaled by the scene's [`SlopeScale`]) exceeds
//!   [`FoamSettings::steep_from_q16`] and the surface bends down there: the slope falls by at
//!   least [`FoamSettings::crest_bend_q16`] across the cell (the second differences along x
//!   and z, summed; negative on the crest side of a front, positive on its trough side). So
//!   the upper half of a steepening front foams, where a real crest spills, not the trough in
//!   front of it, whatever the water's mean level there (a sloshing tank tilts its whole
//!   surface). A cell must also stand at least [`FoamSettings::crest_above`] quanta above the
//!   rest level (`i16::MIN`: anywhere). The source grows linearly in `|∇h|²` from 0 at the
//!   threshold to 255 at [`FoamSettings::steep_full_q16`]. Any [`HeightField`] feeds it, so a
//!   layer that adds disturbances to a scene's rows (and is itself a `HeightField`) feeds its
//!   steep fronts too.
//! - **Splashes.** Each splash particle the bake stored (eq. 4's "splash-like" particles at
//!   crest tips, which the animator places per real slice) leaves [`FoamSettings::splash`] in
//!   the coarse cells within [`FoamSettings::splash_radius`] of it.
//!
//! # Time
//!
//! One [`step`](Foam::step) (or [`decay`](Foam::decay) followed by the sources) is one tick of
//! the caller's fixed tick grid. Decay first keeps `floor(v · decay / 256)`, then each source
//! raises a cell to at least its own value (`max`, never a sum). Because that decay is monotone
//! and commutes with `max`, the grid after tick `t` is exactly `max_k D^(t−k)(s_k)`, the
//! strongest decayed source, and every source is gone after [`Foam::steps_to_clear`] ticks (at
//! most 255). So replaying only the last `steps_to_clear` ticks from an empty grid gives the
//! same bits as running from the start: a host can render any clock on its own.
//!
//! # Cost and memory
//!
//! `X · Z` bytes plus a few words (1 KiB for 32 × 32 on a 128 × 128 mesh).
//! [`Foam::step`] reconstructs every row once through [`HeightField::row`] (three row buffers
//! of `N` heights on the stack); a caller that already has the rows feeds them to
//! [`Foam::mark_row`] instead and pays only the slopes. Integers only, no allocation, no panic:
//! out-of-range rows and splashes outside the mesh are reported or skipped, never indexed.

use core::fmt;

use crate::error::Found;
use crate::height_field::HeightField;
use crate::invariant::held;
use crate::limits::{FOAM_SLOPE_RANGE, MAX_FOAM_SLOPE_Q16, MAX_FOAM_SPLASH_RADIUS};
use crate::query::{SlopeScale, slope_q16};
use crate::surge::PlacedSplash;

/// How crests and splashes make foam and how fast it fades (see the [module](self) docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FoamSettings {
    /// Slope `|∇h|` (rise over run, Q16.16) above which a crest cell starts to foam,
    /// 1..[`steep_full_q16`](Self::steep_full_q16).
    pub steep_from_q16: u32,
    /// Slope at which a crest cell foams fully (255), up to [`MAX_FOAM_SLOPE_Q16`].
    pub steep_full_q16: u32,
    /// Least fall of the slope across one cell (the summed second differences along x and z,
    /// as a slope, Q16.16) at which a steep cell counts as the crest side of its front, up to
    /// [`MAX_FOAM_SLOPE_Q16`] (0: any cell that does not bend up).
    pub crest_bend_q16: u32,
    /// Lowest height, quanta from the rest level, at which a steep cell counts as a crest
    /// (`i16::MIN`: any height).
    pub crest_above: i16,
    /// Share of the foam kept per step, in 256ths (0: gone after one step, 255: the slowest).
    pub decay: u8,
    /// Foam a splash particle leaves, 0..=255 (0: splashes make none).
    pub splash: u8,
    /// Coarse cells around a splash's own that it foams too (Chebyshev distance),
    /// 0..=[`MAX_FOAM_SPLASH_RADIUS`].
    pub splash_radius: u8,
}

impl FoamSettings {
    /// `Ok` if every setting is in range.
    pub fn validate(&self) -> Result<(), FoamError> {
        let out = |field, found: u32, allowed| FoamError::OutOfRange {
            field,
            found: Found::Int(i64::from(found)),
            allowed,
        };
        if self.steep_full_q16 == 0 || self.steep_full_q16 > MAX_FOAM_SLOPE_Q16 {
            return Err(out("steep_full_q16", self.steep_full_q16, FOAM_SLOPE_RANGE));
        }
        if self.steep_from_q16 == 0 || self.steep_from_q16 >= self.steep_full_q16 {
            return Err(out("steep_from_q16", self.steep_from_q16, "1 to below steep_full_q16 (Q16.16)"));
        }
        if self.crest_bend_q16 > MAX_FOAM_SLOPE_Q16 {
            return Err(out("crest_bend_q16", self.crest_bend_q16, "0..=16777216 (Q16.16 slope)"));
        }
        if self.splash_radius > MAX_FOAM_SPLASH_RADIUS {
            return Err(out("splash_radius", u32::from(self.splash_radius), "0..=8 coarse cells"));
        }
        Ok(())
    }
}

/// The mesh a [`Foam`] grid covers and how to place splashes on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FoamMesh {
    /// Mesh columns N (at least the grid's `X`).
    pub columns: u32,
    /// Mesh rows M (at least the grid's `Z`).
    pub rows: u32,
    /// Real slices K, whose splash particles lie at `z = (k + ½) · M / K` cells (at least 1).
    pub slices: u16,
    /// Height quanta per cell, as the normals use them ([`SlopeScale::new`]).
    pub scale: SlopeScale,
}

/// Foam intensity on an `X × Z` grid over a mesh (see the [module](self) docs).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Foam<const X: usize, const Z: usize> {
    settings: FoamSettings,
    mesh: FoamMesh,
    /// `|∇h|²` thresholds, Q32, from the settings.
    from2: u64,
    full2: u64,
    /// Intensity 0..=255, row-major (`cells[cz][cx]`).
    cells: [[u8; X]; Z],
}

impl<const X: usize, const Z: usize> Foam<X, Z> {
    /// An empty grid (no foam) over `mesh`; the settings are checked, and the grid must be at
    /// least one cell and no finer than the mesh.
    pub fn new(settings: FoamSettings, mesh: FoamMesh) -> Result<Self, FoamError> {
        settings.validate()?;
        let fits = |cells: usize, mesh: u32| cells >= 1 && cells as u64 <= u64::from(mesh);
        if !fits(X, mesh.columns) || !fits(Z, mesh.rows) || mesh.slices == 0 {
            return Err(FoamError::GridDoesNotFit {
                grid: (X as u32, Z as u32),
                mesh: (mesh.columns, mesh.rows),
                slices: mesh.slices,
            });
        }
        let square = |slope: u32| u64::from(slope) * u64::from(slope);
        Ok(Foam {
            settings,
            mesh,
            from2: square(settings.steep_from_q16),
            full2: square(settings.steep_full_q16),
            cells: [[0; X]; Z],
        })
    }

    /// The settings.
    pub fn settings(&self) -> FoamSettings {
        self.settings
    }

    /// The mesh the grid covers.
    pub fn mesh(&self) -> FoamMesh {
        self.mesh
    }

    /// The coarse grid, `cells[cz][cx]`: coarse cell `(cx, cz)` covers mesh columns
    /// `cx · N / X ..` and rows `cz · M / Z ..` (integer division).
    pub fn cells(&self) -> &[[u8; X]; Z] {
        &self.cells
    }

    /// No foam anywhere.
    pub fn clear(&mut self) {
        self.cells = [[0; X]; Z];
    }

    /// Steps after which a cell at 255 has decayed to 0 under `decay`: any source older than
    /// this has no effect on the grid (at most 255, since each step takes at least 1 off).
    pub const fn steps_to_clear(decay: u8) -> u32 {
        let mut v: u32 = 255;
        let mut steps = 0;
        while v > 0 {
            v = (v * decay as u32) >> 8;
            steps += 1;
        }
        steps
    }

    /// One step of decay: every cell keeps `floor(v · decay / 256)`.
    pub fn decay(&mut self) {
        let keep = u32::from(self.settings.decay);
        for cell in self.cells.iter_mut().flatten() {
            *cell = ((u32::from(*cell) * keep) >> 8) as u8;
        }
    }

    /// One tick: decay, then the steep crests of every row of `field` (at its current clock,
    /// reconstructed once each through [`HeightField::row`]), then `splashes`.
    ///
    /// `field` must have the mesh's `N` columns and rows ([`FoamError::MeshMismatch`]).
    pub fn step<const N: usize, H: HeightField<N> + ?Sized>(
        &mut self,
        field: &mut H,
        splashes: impl IntoIterator<Item = PlacedSplash>,
    ) -> Result<(), FoamError> {
        let rows = field.rows();
        if N as u64 != u64::from(self.mesh.columns) || rows as u64 != u64::from(self.mesh.rows) {
            return Err(FoamError::MeshMismatch {
                found: (N as u32, rows as u32),
                expected: (self.mesh.columns, self.mesh.rows),
            });
        }
        self.decay();
        let (mut below, mut centre, mut above) = ([0i16; N], [0i16; N], [0i16; N]);
        let (mut below_empty, mut centre_empty, mut above_empty) = ([false; N], [false; N], [false; N]);
        let read = |field: &mut H, m: usize, heights: &mut [i16; N], empty: &mut [bool; N]| {
            let ok = field.row(m, heights).is_ok();
            for (n, e) in empty.iter_mut().enumerate() {
                *e = field.last_row_empty(n);
            }
            ok
        };
        // Rows below `rows` exist: `row` cannot fail for them.
        let ok = read(field, 0, &mut centre, &mut centre_empty);
        debug_assert!(ok, "invariant broken: row 0 of a checked mesh exists");
        for m in 0..rows {
            let has_above = m + 1 < rows && read(field, m + 1, &mut above, &mut above_empty);
            let (b, be): (&[i16], &[bool]) =
                if m > 0 { (&below, &below_empty) } else { (&centre, &centre_empty) };
            let (a, ae): (&[i16], &[bool]) =
                if has_above { (&above, &above_empty) } else { (&centre, &centre_empty) };
            self.mark_row(m, [b, &centre, a], Some([be, &centre_empty, ae]))?;
            core::mem::swap(&mut below, &mut centre);
            core::mem::swap(&mut centre, &mut above);
            core::mem::swap(&mut below_empty, &mut centre_empty);
            core::mem::swap(&mut centre_empty, &mut above_empty);
        }
        for splash in splashes {
            self.add_splash(&splash);
        }
        Ok(())
    }

    /// Marks the steep crests of mesh row `m` from the rows around it: `[m − 1, m, m + 1]`,
    /// each of N heights (quanta from the rest level); at the mesh's first and last row, pass
    /// row `m` itself for the missing neighbour (then its z slope is one-sided).
    ///
    /// `empty`, if given, marks the same rows' cells whose window held no particle (see
    /// [`HeightField::last_row_empty`]): the scene put them at the rest level, so the step to
    /// their neighbours is no front, and a cell that uses one of them is not marked.
    pub fn mark_row(
        &mut self,
        m: usize,
        rows: [&[i16]; 3],
        empty: Option<[&[bool]; 3]>,
    ) -> Result<(), FoamError> {
        let columns = self.mesh.columns as usize;
        let mesh_rows = self.mesh.rows as usize;
        if m >= mesh_rows {
            return Err(FoamError::RowOutOfRange { row: m as u32, rows: self.mesh.rows });
        }
        if let Some(bad) = rows.iter().find(|r| r.len() != columns) {
            return Err(FoamError::RowLength { found: bad.len() as u32, expected: self.mesh.columns });
        }
        if let Some(bad) = empty.iter().flatten().find(|r| r.len() != columns) {
            return Err(FoamError::RowLength { found: bad.len() as u32, expected: self.mesh.columns });
        }
        let [below, centre, above] = rows;
        let hole = |n: usize| {
            empty.is_some_and(|[b, c, a]| {
                let at = |row: &[bool], i: usize| row.get(i).copied().unwrap_or(false);
                at(c, n.saturating_sub(1)) || at(c, n) || at(c, n + 1) || at(b, n) || at(a, n)
            })
        };
        let z_span = if mesh_rows < 2 {
            0
        } else if m == 0 || m + 1 >= mesh_rows {
            1
        } else {
            2
        };
        let cz = m * Z / mesh_rows;
        let crest = self.settings.crest_above;
        let at = |row: &[i16], n: usize| i32::from(held(row.get(n).copied(), 0, "a column of a checked row"));
        for (n, &h) in centre.iter().enumerate() {
            if h < crest || hole(n) {
                continue;
            }
            let (dx, span_x) = if columns < 2 {
                (0, 1)
            } else if n == 0 {
                (at(centre, 1) - at(centre, 0), 1)
            } else if n + 1 >= columns {
                (at(centre, n) - at(centre, n - 1), 1)
            } else {
                (at(centre, n + 1) - at(centre, n - 1), 2)
            };
            let dz = if z_span > 0 { at(above, n) - at(below, n) } else { 0 };
            let gx = slope_q16(dx, span_x, self.mesh.scale.x_q32).unsigned_abs();
            let gz = slope_q16(dz, z_span.max(1), self.mesh.scale.z_q32).unsigned_abs();
            // |g| <= 2^31 (slope_q16's clamp): each square <= 2^62, their sum fits u64.
            let g2 = gx * gx + gz * gz;
            if g2 <= self.from2 {
                continue;
            }
            // Second differences (0 at an edge, where one neighbour is missing); each term is
            // within ±2^18 quanta, its slope within ±2^31, the sum fits i64.
            let second = |before: i32, after: i32| before + after - 2 * i32::from(h);
            let bend_x = match (n.checked_sub(1), n + 1 < columns) {
                (Some(left), true) => second(at(centre, left), at(centre, n + 1)),
                _ => 0,
            };
            let bend_z = if z_span == 2 { second(at(below, n), at(above, n)) } else { 0 };
            let bend =
                slope_q16(bend_x, 1, self.mesh.scale.x_q32) + slope_q16(bend_z, 1, self.mesh.scale.z_q32);
            if bend > -i64::from(self.settings.crest_bend_q16) {
                continue;
            }
            let source = if g2 >= self.full2 {
                255
            } else {
                // from2 < g2 < full2 <= 2^48: the product stays below 2^56.
                ((g2 - self.from2) * 255 / (self.full2 - self.from2)) as u8
            };
            self.raise(n * X / columns, cz, source);
        }
        Ok(())
    }

    /// Marks a splash particle the animator placed: x in quanta from the domain start, slice k
    /// at `z = (k + ½) · M / K` cells. A particle outside the mesh leaves nothing.
    pub fn add_splash(&mut self, splash: &PlacedSplash) {
        let x_q16 = (i128::from(splash.particle.x) * i128::from(self.mesh.scale.x_q32)) >> 16;
        let z_q16 = ((2 * i128::from(splash.slice) + 1) << 16) * i128::from(self.mesh.rows)
            / (2 * i128::from(self.mesh.slices));
        self.add_splash_at(x_q16, z_q16);
    }

    /// Marks a splash at `(x_q16, z_q16)` in Q16.16 cells (as [`crate::query`]'s points); one
    /// outside the mesh leaves nothing.
    pub fn add_splash_at(&mut self, x_q16: i128, z_q16: i128) {
        let (columns, rows) = (i128::from(self.mesh.columns), i128::from(self.mesh.rows));
        if !(0..columns << 16).contains(&x_q16) || !(0..rows << 16).contains(&z_q16) {
            return;
        }
        // In range: the casts are exact and the cells are inside the grid.
        let cx = ((x_q16 >> 16) * X as i128 / columns) as usize;
        let cz = ((z_q16 >> 16) * Z as i128 / rows) as usize;
        let r = usize::from(self.settings.splash_radius);
        let value = self.settings.splash;
        for z in cz.saturating_sub(r)..=(cz + r).min(Z.saturating_sub(1)) {
            for x in cx.saturating_sub(r)..=(cx + r).min(X.saturating_sub(1)) {
                self.raise(x, z, value);
            }
        }
    }

    fn raise(&mut self, cx: usize, cz: usize, value: u8) {
        if let Some(cell) = self.cells.get_mut(cz).and_then(|row| row.get_mut(cx)) {
            *cell = (*cell).max(value);
        }
    }

    /// The foam of mesh row `m` into `out` (N values, 0..=255), bilinear between the coarse
    /// cells' centres (clamped at the grid's edges), rounded half up; on a grid as fine as the
    /// mesh it is the grid itself.
    pub fn foam_row(&self, m: usize, out: &mut [u8]) -> Result<(), FoamError> {
        if m >= self.mesh.rows as usize {
            return Err(FoamError::RowOutOfRange { row: m as u32, rows: self.mesh.rows });
        }
        if out.len() != self.mesh.columns as usize {
            return Err(FoamError::RowLength { found: out.len() as u32, expected: self.mesh.columns });
        }
        let (z0, z1, fz) = coarse_position(m, self.mesh.rows as usize, Z);
        let zero = [0u8; X];
        let row = |z: usize| held(self.cells.get(z), &zero, "a coarse row inside the grid");
        let (near, far) = (row(z0), row(z1));
        let columns = out.len();
        for (n, value) in out.iter_mut().enumerate() {
            let (x0, x1, fx) = coarse_position(n, columns, X);
            let at = |r: &[u8; X], x: usize| u64::from(held(r.get(x).copied(), 0, "a coarse column"));
            // Weights in Q16 each: the sum of four products is at most 255 · 2^32.
            let lerp = |r: &[u8; X]| at(r, x0) * (65_536 - fx) + at(r, x1) * fx;
            let sum = lerp(near) * (65_536 - fz) + lerp(far) * fz;
            *value = ((sum + (1 << 31)) >> 32) as u8;
        }
        Ok(())
    }
}

/// Where mesh cell `i` of `cells` falls on a grid of `coarse` cells: the two coarse cells
/// around its centre and the fraction (Q0.16) towards the second, clamped at the edges.
fn coarse_position(i: usize, cells: usize, coarse: usize) -> (usize, usize, u64) {
    // (i + ½) · coarse / cells − ½, in Q16: exact integer arithmetic.
    let cells = cells.max(1) as u64;
    let scaled = ((2 * i as u64 + 1) * coarse as u64) << 16;
    let u = (scaled / (2 * cells)).saturating_sub(1 << 15);
    let last = coarse.saturating_sub(1);
    let i0 = ((u >> 16) as usize).min(last);
    let i1 = (i0 + 1).min(last);
    let f = if i1 == i0 { 0 } else { u & 0xFFFF };
    (i0, i1, f)
}

/// Why a [`Foam`] grid could not be built or fed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum FoamError {
    /// A foam setting outside its allowed range.
    OutOfRange {
        /// Setting name (as in [`FoamSettings`]).
        field: &'static str,
        /// The value found.
        found: Found,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The const-generic grid is empty or finer than the mesh, or the mesh has no slices.
    GridDoesNotFit {
        /// The grid's `(X, Z)`.
        grid: (u32, u32),
        /// The mesh's `(N, M)`.
        mesh: (u32, u32),
        /// The mesh's real slices K.
        slices: u16,
    },
    /// A height field whose size is not the mesh the grid was built for.
    MeshMismatch {
        /// The field's `(N, M)`.
        found: (u32, u32),
        /// The grid's mesh `(N, M)`.
        expected: (u32, u32),
    },
    /// A mesh row index past the mesh.
    RowOutOfRange {
        /// The row asked for.
        row: u32,
        /// Mesh rows M.
        rows: u32,
    },
    /// A row buffer that does not hold one value per mesh column.
    RowLength {
        /// Its length.
        found: u32,
        /// Mesh columns N.
        expected: u32,
    },
}

impl fmt::Display for FoamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            FoamError::OutOfRange { field, found, allowed } => {
                write!(f, "foam setting {field} = {found} is out of range (allowed: {allowed})")
            }
            FoamError::GridDoesNotFit { grid, mesh, slices } => write!(
                f,
                "a foam grid of {} x {} cells does not fit a mesh of {} x {} cells with {slices} slices \
                 (allowed: 1..=N by 1..=M cells, at least 1 slice)",
                grid.0, grid.1, mesh.0, mesh.1
            ),
            FoamError::MeshMismatch { found, expected } => write!(
                f,
                "a height field of {} x {} cells cannot feed a foam grid built for {} x {}",
                found.0, found.1, expected.0, expected.1
            ),
            FoamError::RowOutOfRange { row, rows } => {
                write!(f, "mesh row {row} does not exist (the mesh has {rows} rows)")
            }
            FoamError::RowLength { found, expected } => {
                write!(f, "a foam row of {found} values does not match the mesh's {expected} columns")
            }
        }
    }
}

impl core::error::Error for FoamError {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blob::{FramePolicy, SplashParticle};
    use crate::error::SettingsError;
    use crate::height_field::{RowOutOfRange, RowReport, Settings};
    use fixed::types::{U2F14, U16F16};

    /// A scene of fixed rows: `rows[m][n]` quanta.
    struct Fixed<const N: usize, const M: usize> {
        rows: [[i16; N]; M],
    }

    impl<const N: usize, const M: usize> HeightField<N> for Fixed<N, M> {
        fn rows(&self) -> usize {
            M
        }
        fn set_clock(&mut self, _tau: U16F16) {}
        fn set_settings(&mut self, _settings: Settings) -> Result<(), SettingsError> {
            Ok(())
        }
        fn settings(&self) -> Settings {
            Settings { fluctuation: U2F14::ZERO, speed: U16F16::ONE, policy: FramePolicy::Clamp }
        }
        fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange> {
            *heights = *self.rows.get(m).ok_or(RowOutOfRange { row: m as u32, rows: M as u32 })?;
            Ok(RowReport::default())
        }
        fn last_row_empty(&self, _n: usize) -> bool {
            false
        }
    }

    /// One quantum per cell is a slope of 1 along both axes (a quantum as long as a cell).
    const SCALE: SlopeScale = SlopeScale { x_q32: 1 << 32, z_q32: 1 << 32 };
    const SETTINGS: FoamSettings = FoamSettings {
        steep_from_q16: 1 << 16,
        steep_full_q16: 4 << 16,
        crest_bend_q16: 0,
        crest_above: 0,
        decay: 200,
        splash: 180,
        splash_radius: 0,
    };

    fn mesh(columns: u32, rows: u32) -> FoamMesh {
        FoamMesh { columns, rows, slices: 4, scale: SCALE }
    }

    #[test]
    fn flat_still_water_makes_no_foam() {
        let mut foam = Foam::<8, 8>::new(SETTINGS, mesh(16, 16)).unwrap();
        let mut still = Fixed::<16, 16> { rows: [[0; 16]; 16] };
        for _ in 0..10 {
            foam.step(&mut still, []).unwrap();
        }
        assert!(foam.cells().iter().flatten().all(|&v| v == 0));
        // A raised but flat surface has no slope either.
        let mut raised = Fixed::<16, 16> { rows: [[500; 16]; 16] };
        foam.step(&mut raised, []).unwrap();
        assert!(foam.cells().iter().flatten().all(|&v| v == 0));
    }

    /// A front rising 6 quanta per cell (slope 6 at this scale) between columns 6 and 9.
    fn front() -> Fixed<16, 16> {
        let mut row = [0i16; 16];
        for (n, h) in row.iter_mut().enumerate() {
            *h = match n {
                0..=5 => -10,
                6..=9 => -10 + 6 * (n as i16 - 5),
                _ => 14,
            };
        }
        Fixed { rows: [row; 16] }
    }

    #[test]
    fn foam_appears_where_a_crest_is_steep_and_only_there() {
        let mut foam = Foam::<16, 16>::new(SETTINGS, mesh(16, 16)).unwrap();
        foam.step(&mut front(), []).unwrap();
        for row in foam.cells() {
            for (n, &v) in row.iter().enumerate() {
                // Heights -10 (0..=5), -4, 2, 8, 14 (6..=9), then 14: columns 7..=9 are steep
                // (central slope 6, or 3 at column 9) and at or above the rest level; 6 is as
                // steep but below it (the trough side of the front), 10 has slope 0.
                let crest = (7..=9).contains(&n);
                assert_eq!(v > 0, crest, "column {n}: {v}");
            }
            assert_eq!((row[7], row[8]), (255, 255), "slope 6 is past steep_full");
            // Slope 3: (3² − 1²) / (4² − 1²) of the way to full.
            assert_eq!(row[9], (8 * 255 / 15) as u8);
        }
        // At any height, a bend threshold keeps the crest side only: column 9, where the slope
        // falls by 6 per cell; the trough side (5 bends up by 6) and the straight face (6..=8)
        // do not foam.
        let bent = FoamSettings { crest_bend_q16: 1 << 16, crest_above: i16::MIN, ..SETTINGS };
        let mut foam = Foam::<16, 16>::new(bent, mesh(16, 16)).unwrap();
        foam.step(&mut front(), []).unwrap();
        for row in foam.cells() {
            let foamed: heapless::Vec<usize, 16> = (0..16).filter(|&n| row[n] > 0).collect();
            assert_eq!(&foamed[..], &[9]);
        }
        // An empty cell (put at the rest level by the scene) and its neighbours never foam.
        let mut foam = Foam::<16, 16>::new(SETTINGS, mesh(16, 16)).unwrap();
        let f = front();
        let mut empty = [false; 16];
        empty[7] = true;
        for m in 0..16usize {
            let [b, a] = [m.saturating_sub(1), (m + 1).min(15)];
            foam.mark_row(m, [&f.rows[b], &f.rows[m], &f.rows[a]], Some([&empty; 3])).unwrap();
        }
        for row in foam.cells() {
            let foamed: heapless::Vec<usize, 16> = (0..16).filter(|&n| row[n] > 0).collect();
            assert_eq!(&foamed[..], &[9], "columns 6..=8 touch the empty column 7");
        }
        // Raising the crest threshold above the crest removes it.
        let high = FoamSettings { crest_above: 15, ..SETTINGS };
        let mut foam = Foam::<16, 16>::new(high, mesh(16, 16)).unwrap();
        foam.step(&mut front(), []).unwrap();
        assert!(foam.cells().iter().flatten().all(|&v| v == 0));
    }

    #[test]
    fn foam_decays_to_zero_without_sources_within_steps_to_clear() {
        let mut foam = Foam::<8, 8>::new(SETTINGS, mesh(16, 16)).unwrap();
        foam.step(&mut front(), []).unwrap();
        let mut still = Fixed::<16, 16> { rows: [[0; 16]; 16] };
        let clear = Foam::<8, 8>::steps_to_clear(SETTINGS.decay);
        assert!((1..=255).contains(&clear));
        let mut previous = foam.cells().iter().flatten().map(|&v| u32::from(v)).sum::<u32>();
        assert!(previous > 0);
        for step in 1..=clear {
            foam.step(&mut still, []).unwrap();
            let total = foam.cells().iter().flatten().map(|&v| u32::from(v)).sum::<u32>();
            assert!(total < previous || total == 0, "step {step}: {total} after {previous}");
            previous = total;
        }
        assert_eq!(previous, 0);
        assert_eq!(Foam::<1, 1>::steps_to_clear(0), 1);
        assert_eq!(Foam::<1, 1>::steps_to_clear(255), 255);
    }

    #[test]
    fn replaying_the_last_steps_to_clear_ticks_gives_the_same_bits() {
        let settings = FoamSettings { decay: 230, splash_radius: 1, ..SETTINGS };
        let clear = Foam::<8, 8>::steps_to_clear(settings.decay) as usize;
        // Sources that move and change: the front shifted by the tick, splashes now and then.
        let scene = |tick: usize| {
            let mut f = front();
            for row in f.rows.iter_mut() {
                row.rotate_right(tick % 16);
            }
            let splash = tick.is_multiple_of(3).then(|| PlacedSplash {
                particle: SplashParticle { x: (tick * 37 % 1600) as i32, y: 0, vx: 0, vy: 0 },
                slice: (tick % 4) as u16,
            });
            (f, splash)
        };
        let mut continuous = Foam::<8, 8>::new(settings, mesh(16, 16)).unwrap();
        for tick in 0..3 * clear {
            let (mut field, splash) = scene(tick);
            continuous.step(&mut field, splash).unwrap();
            if tick + 1 >= clear {
                let mut replay = Foam::<8, 8>::new(settings, mesh(16, 16)).unwrap();
                for t in tick + 1 - clear..=tick {
                    let (mut field, splash) = scene(t);
                    replay.step(&mut field, splash).unwrap();
                }
                assert_eq!(replay.cells(), continuous.cells(), "tick {tick}");
            }
        }
    }

    #[test]
    fn a_splash_foams_the_cell_it_falls_in() {
        let settings = FoamSettings { splash_radius: 1, ..SETTINGS };
        let mut foam = Foam::<8, 8>::new(settings, mesh(16, 16)).unwrap();
        // One quantum per cell: x = 9 is column 9, coarse column 4; slice 2 of 4 lies at
        // z = 2.5 · 16 / 4 = 10 cells, coarse row 5.
        let splash = PlacedSplash { particle: SplashParticle { x: 9, y: 3, vx: 0, vy: 0 }, slice: 2 };
        foam.add_splash(&splash);
        for (cz, row) in foam.cells().iter().enumerate() {
            for (cx, &v) in row.iter().enumerate() {
                let near = cx.abs_diff(4) <= 1 && cz.abs_diff(5) <= 1;
                assert_eq!(v, if near { 180 } else { 0 }, "({cx}, {cz})");
            }
        }
        // Outside the mesh: nothing, and no panic.
        let mut foam = Foam::<8, 8>::new(settings, mesh(16, 16)).unwrap();
        for x in [-1, 16, i32::MAX, i32::MIN] {
            foam.add_splash(&PlacedSplash { particle: SplashParticle { x, y: 0, vx: 0, vy: 0 }, slice: 0 });
        }
        foam.add_splash(&PlacedSplash { particle: SplashParticle { x: 3, y: 0, vx: 0, vy: 0 }, slice: 9 });
        assert!(foam.cells().iter().flatten().all(|&v| v == 0));
    }

    #[test]
    fn rows_upsample_the_grid_bilinearly() {
        // As fine as the mesh: the grid itself.
        let mut fine = Foam::<16, 16>::new(SETTINGS, mesh(16, 16)).unwrap();
        fine.step(&mut front(), []).unwrap();
        let mut out = [0u8; 16];
        for m in 0..16 {
            fine.foam_row(m, &mut out).unwrap();
            assert_eq!(&out, &fine.cells()[m]);
        }
        // A 2 × 1 grid over 8 columns: coarse centres at columns 1.5 and 5.5, flat outside.
        let mut coarse = Foam::<2, 1>::new(SETTINGS, mesh(8, 4)).unwrap();
        coarse.cells[0] = [0, 200];
        let mut out = [0u8; 8];
        coarse.foam_row(3, &mut out).unwrap();
        assert_eq!(out, [0, 0, 25, 75, 125, 175, 200, 200]);
        assert_eq!(coarse.foam_row(4, &mut out), Err(FoamError::RowOutOfRange { row: 4, rows: 4 }));
        assert_eq!(coarse.foam_row(0, &mut [0; 7]), Err(FoamError::RowLength { found: 7, expected: 8 }));
    }

    #[test]
    fn bad_settings_and_sizes_are_errors() {
        let bad = [
            FoamSettings { steep_full_q16: 0, ..SETTINGS },
            FoamSettings { steep_full_q16: MAX_FOAM_SLOPE_Q16 + 1, ..SETTINGS },
            FoamSettings { steep_from_q16: 0, ..SETTINGS },
            FoamSettings { steep_from_q16: SETTINGS.steep_full_q16, ..SETTINGS },
            FoamSettings { splash_radius: MAX_FOAM_SPLASH_RADIUS + 1, ..SETTINGS },
            FoamSettings { crest_bend_q16: MAX_FOAM_SLOPE_Q16 + 1, ..SETTINGS },
        ];
        for settings in bad {
            let error = Foam::<4, 4>::new(settings, mesh(16, 16)).unwrap_err();
            assert!(matches!(error, FoamError::OutOfRange { .. }), "{settings:?}: {error:?}");
            let text = alloc_free_text(&error);
            assert!(text.contains("foam setting") && text.contains("allowed"), "{text}");
        }
        assert!(matches!(
            Foam::<32, 4>::new(SETTINGS, mesh(16, 16)),
            Err(FoamError::GridDoesNotFit { grid: (32, 4), mesh: (16, 16), slices: 4 })
        ));
        assert!(matches!(Foam::<0, 4>::new(SETTINGS, mesh(16, 16)), Err(FoamError::GridDoesNotFit { .. })));
        let no_slices = FoamMesh { slices: 0, ..mesh(16, 16) };
        assert!(matches!(Foam::<4, 4>::new(SETTINGS, no_slices), Err(FoamError::GridDoesNotFit { .. })));
        let mut foam = Foam::<4, 4>::new(SETTINGS, mesh(16, 8)).unwrap();
        assert_eq!(
            foam.step(&mut front(), []),
            Err(FoamError::MeshMismatch { found: (16, 16), expected: (16, 8) })
        );
        let row = [0i16; 16];
        assert_eq!(
            foam.mark_row(8, [&row, &row, &row], None),
            Err(FoamError::RowOutOfRange { row: 8, rows: 8 })
        );
        assert_eq!(
            foam.mark_row(0, [&row, &row[..3], &row], None),
            Err(FoamError::RowLength { found: 3, expected: 16 })
        );
        let empty = [false; 16];
        assert_eq!(
            foam.mark_row(0, [&row; 3], Some([&empty, &empty, &empty[..2]])),
            Err(FoamError::RowLength { found: 2, expected: 16 })
        );
    }

    /// The README's memory figures: the grid's bytes plus a fixed 72 for settings, mesh and
    /// thresholds.
    #[test]
    fn a_grid_takes_its_cells_plus_a_few_words() {
        assert_eq!(core::mem::size_of::<Foam<32, 32>>(), 32 * 32 + 72);
        assert_eq!(core::mem::size_of::<Foam<128, 128>>(), 128 * 128 + 72);
    }

    /// The error's message, formatted into a fixed buffer (the core has no `alloc`).
    fn alloc_free_text(error: &FoamError) -> heapless::String<256> {
        use core::fmt::Write;
        let mut text = heapless::String::new();
        let _ = write!(text, "{error}");
        text
    }
}
