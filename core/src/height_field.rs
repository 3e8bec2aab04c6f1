//! The one interface every scene's animator offers, clock in, rows of heights out, and the
//! vocabulary it speaks: [`Settings`], [`RowReport`], [`RowOutOfRange`].
//!
//! [`Surge`](crate::Surge), [`Ripple`](crate::ripple::Ripple) and
//! [`Whirlpool`](crate::whirlpool::Whirlpool) differ in their const generics and in what they
//! hold, not in how a caller drives them: set the clock, then ask for rows in any order.
//! Firmware written against this trait plays any scene it is built for.

use fixed::types::{U2F14, U16F16};

use crate::blob::{Blob, FramePolicy};
use crate::error::SettingsError;
use crate::invariant::held;
use crate::query::{QueryError, QueryPoint, SlopeScale, normals_from_rows};

/// The run-time animation settings (the blob holds the defaults).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Settings {
    /// Fluctuation F of eq. (5): 0..=1, and `F · max|N| <= 1` (constraint 6). Default from the
    /// blob; the paper's surging value is 0.3.
    pub fluctuation: U2F14,
    /// Speed A of eq. (5) in stored frames per noise row, > 0. Default from the blob.
    pub speed: U16F16,
    /// What happens past the first or last frame.
    pub policy: FramePolicy,
}

impl Settings {
    /// The defaults stored in `blob`.
    pub fn from_blob<T: AsRef<[u8]>>(blob: &Blob<T>) -> Settings {
        let f = blob.fields();
        Settings {
            fluctuation: U2F14::from_bits(f.fluctuation_q14),
            speed: U16F16::from_bits(f.speed_q16),
            policy: f.policy,
        }
    }
}

/// What a reconstructed row reports besides its heights.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RowReport {
    /// Cells whose window held no particle (set to the rest level).
    pub empty_cells: u32,
}

/// A row index past the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowOutOfRange {
    /// The row asked for.
    pub row: u32,
    /// Mesh rows M.
    pub rows: u32,
}

impl core::fmt::Display for RowOutOfRange {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "mesh row {} does not exist (the mesh has {} rows)", self.row, self.rows)
    }
}

impl core::error::Error for RowOutOfRange {}

/// An animated height field on an `N`-column mesh.
pub trait HeightField<const N: usize> {
    /// Mesh rows M.
    fn rows(&self) -> usize;
    /// Slice sampling (eq. 5, 6) at clock τ, in noise rows.
    fn set_clock(&mut self, tau: U16F16);
    /// Replaces F, A and the policy, checking their ranges against every noise table.
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError>;
    /// The current settings.
    fn settings(&self) -> Settings;
    /// Reconstructs mesh row `m` into `heights` (height quanta from the rest level).
    fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange>;
    /// Whether cell `n` of the row last computed had no particle in its window.
    fn last_row_empty(&self, n: usize) -> bool;

    /// The height at `(x_q16, z_q16)` in Q16.16 cells, bilinear between the four surrounding
    /// cell centres ([`crate::query`] gives the format and the rounding).
    ///
    /// This default reconstructs the (at most two) rows around the point with
    /// [`row`](Self::row), so it costs up to two rows and leaves
    /// [`last_row_empty`](Self::last_row_empty) describing one of them; the
    /// [`Surge`](crate::Surge) overrides it with one z window per corner
    /// ([`Surge::height_at`](crate::Surge::height_at)), which leaves the rows alone.
    fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        let p = QueryPoint::locate(x_q16, z_q16, N as u32, self.rows() as u32)?;
        let ([n0, n1], [m0, m1]) = (p.columns.map(usize::from), p.rows.map(usize::from));
        let mut row = [0i16; N];
        let mut corners = [[0i16; 2]; 2];
        for (pair, m) in corners.iter_mut().zip([m0, m1]) {
            // m0, m1 < rows and n0, n1 < N (from `locate`).
            let reconstructed = self.row(m, &mut row).is_ok();
            debug_assert!(reconstructed, "invariant broken: a located row is in the mesh");
            if reconstructed {
                let at = |n: usize| held(row.get(n).copied(), 0, "a located column is in the mesh");
                *pair = [at(n0), at(n1)];
            }
        }
        Ok(p.blend(corners))
    }

    /// The unit normals of mesh row `m` in Q1.14 `(x, y, z)`, y up, from differences of the
    /// heights of rows `m − 1`, `m` and `m + 1` scaled by `scale` (build it once, e.g. with
    /// [`Surge::slope_scale`](crate::Surge::slope_scale)); central inside, one-sided
    /// at the mesh's edges ([`crate::query`] gives the format, the edges and the rounding).
    ///
    /// Reconstructs up to three rows with [`row`](Self::row), row `m` last (so that
    /// [`last_row_empty`](Self::last_row_empty) then describes it), and returns its report.
    fn normals_row(
        &mut self,
        m: usize,
        scale: SlopeScale,
        normals: &mut [[i16; 3]; N],
    ) -> Result<RowReport, RowOutOfRange> {
        let rows = self.rows();
        if m >= rows {
            return Err(RowOutOfRange { row: m as u32, rows: rows as u32 });
        }
        let (mut below, mut centre, mut above) = ([0i16; N], [0i16; N], [0i16; N]);
        // m − 1 and m + 1 are mesh rows when they are tried: `row` cannot fail for them.
        let mut neighbour = |n: usize, out: &mut [i16; N]| {
            let ok = self.row(n, out).is_ok();
            debug_assert!(ok, "invariant broken: a neighbouring row is in the mesh");
            ok
        };
        let has_below = m > 0 && neighbour(m - 1, &mut below);
        let has_above = m + 1 < rows && neighbour(m + 1, &mut above);
        let report = self.row(m, &mut centre)?;
        let below = if has_below { &below } else { &centre };
        let above = if has_above { &above } else { &centre };
        normals_from_rows([below, &centre, above], m, rows, scale, normals);
        Ok(report)
    }
}
