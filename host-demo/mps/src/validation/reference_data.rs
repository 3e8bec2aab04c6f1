//! The dam-break reference data (`data/dam_break_surge_front.csv`): Martin & Moyce (1952),
//! Koshizuka & Oka (1996) experiment and MPS curve, as `(T, Z)` series.

/// The reference data file, with its source lines.
pub const SURGE_FRONT_CSV: &str = include_str!("../../data/dam_break_surge_front.csv");

/// One series of the reference file.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Series name (`mm1952_a2.25in`, `ko1996_exp`, `ko1996_mps`, …).
    pub name: String,
    /// `(T, Z)` points in file order.
    pub points: Vec<(f64, f64)>,
}

/// Parses the reference CSV (`#` comment lines, header `series,T,Z`).
#[must_use]
pub fn reference_series() -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    for line in SURGE_FRONT_CSV.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("series") {
            continue;
        }
        let mut parts = line.split(',');
        let (Some(name), Some(t), Some(z)) = (parts.next(), parts.next(), parts.next()) else {
            continue;
        };
        let (Ok(t), Ok(z)) = (t.trim().parse::<f64>(), z.trim().parse::<f64>()) else {
            continue;
        };
        match out.iter_mut().find(|s| s.name == name) {
            Some(s) => s.points.push((t, z)),
            None => out.push(Series { name: name.to_string(), points: vec![(t, z)] }),
        }
    }
    out
}

/// The named reference series (empty if absent).
#[must_use]
pub fn series(name: &str) -> Vec<(f64, f64)> {
    reference_series().into_iter().find(|s| s.name == name).map(|s| s.points).unwrap_or_default()
}

/// Linear interpolation of `(x, y)` points sorted by x; None outside their range.
#[must_use]
pub fn interpolate(points: &[(f64, f64)], x: f64) -> Option<f64> {
    let k = points.windows(2).position(|w| w[0].0 <= x && x <= w[1].0)?;
    let ((x0, y0), (x1, y1)) = (points[k], points[k + 1]);
    Some(if x1 > x0 { y0 + (y1 - y0) * (x - x0) / (x1 - x0) } else { y0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validation::dam_break::{SPEED_WINDOW, front_speed};

    #[test]
    fn reference_file_separates_ko_experiment_and_mps() {
        let names: Vec<String> = reference_series().into_iter().map(|s| s.name).collect();
        assert_eq!(names, ["mm1952_a1.125in", "mm1952_a2.25in", "ko1996_exp", "ko1996_mps"]);
        let (exp, mps) = (series("ko1996_exp"), series("ko1996_mps"));
        assert_eq!((exp.len(), mps.len()), (9, 18));
        // The MPS curve leads the experiment points (the reason they must not be confused).
        let at = interpolate(&mps, 1.537).expect("covered");
        assert!(at > 2.0 && (exp[4].1 - 1.892).abs() < 1e-12, "{at}");
        // Martin & Moyce over the speed window: the secant of their points at 1.997 and 2.547.
        let speed = front_speed(&series("mm1952_a2.25in"), SPEED_WINDOW).expect("two points");
        assert!((speed - (2.995 - 2.292) / (2.547 - 1.997)).abs() < 1e-12, "{speed}");
    }
}
