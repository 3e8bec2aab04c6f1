//! A whole played field, as the CLI's `heights`, `show` and renderer take it.

/// A played height field in height quanta, row-major `rows × columns`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QuantaField {
    /// N.
    pub columns: usize,
    /// M.
    pub rows: usize,
    /// Heights in quanta from the rest level.
    pub quanta: Vec<i16>,
    /// Cells with an empty window.
    pub empty_cells: u32,
    /// Which cells had an empty window (row-major, like `quanta`).
    pub empty: Vec<bool>,
}

impl QuantaField {
    /// Heights in metres (absolute y); empty cells are at the rest level (SPEC §6).
    pub fn metres(&self, rest_level: f64, quantum: f64) -> Vec<f64> {
        self.quanta.iter().map(|&q| rest_level + q as f64 * quantum).collect()
    }

    /// Heights in metres for display: an empty cell takes the linear interpolation of the
    /// nearest non-empty cells of its row (or the nearer one at a row end; the rest level if
    /// the whole row is empty). The core's answer for an empty window is the rest level, which
    /// shows as a dimple when the surface is far from it; this fill is a rendering choice only
    /// (`docs/decisions.md`), never used for the numbers `heights` writes.
    pub fn metres_filled(&self, rest_level: f64, quantum: f64) -> Vec<f64> {
        let mut metres = self.metres(rest_level, quantum);
        for (row, mask) in metres.chunks_exact_mut(self.columns).zip(self.empty.chunks_exact(self.columns)) {
            let known: Vec<usize> = (0..row.len()).filter(|&n| !mask[n]).collect();
            if known.is_empty() || known.len() == row.len() {
                continue;
            }
            for n in (0..row.len()).filter(|&n| mask[n]) {
                let right = known.partition_point(|&k| k < n);
                row[n] = match (right.checked_sub(1).map(|i| known[i]), known.get(right)) {
                    (Some(l), Some(&r)) => row[l] + (row[r] - row[l]) * (n - l) as f64 / (r - l) as f64,
                    (Some(l), None) => row[l],
                    (None, Some(&r)) => row[r],
                    (None, None) => rest_level,
                };
            }
        }
        metres
    }
}

#[cfg(test)]
mod tests {
    use super::QuantaField;

    #[test]
    fn empty_cells_are_interpolated_along_their_row_for_display_only() {
        let field = QuantaField {
            columns: 5,
            rows: 2,
            quanta: vec![10, 0, 0, 40, 0, 0, 0, 0, 0, 0],
            empty_cells: 8,
            empty: vec![false, true, true, false, true, true, true, true, true, true],
        };
        let plain = field.metres(1.0, 0.1);
        assert_eq!(plain[1], 1.0, "the core's answer stays the rest level");
        let shown = field.metres_filled(1.0, 0.1);
        let expected = [2.0, 3.0, 4.0, 5.0, 5.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        for (s, e) in shown.iter().zip(expected) {
            assert!((s - e).abs() < 1e-12, "{shown:?}");
        }
    }
}
