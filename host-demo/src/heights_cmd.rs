//! `heights`: the played (or float64 reference) field at a clock as CSV, or one point.

use std::path::Path;

use anyhow::{Context, Result, bail};
use waveslice::cli_values::{Given, clock_q16, parse_point, point_q16};
use waveslice_bake::baker::write_atomically;
use waveslice_bake::blob_info::reference_heights;
use waveslice_core::Settings;
use waveslice_core::query::QueryPoint;
use waveslice_frames::read_frames_dir;
use waveslice_player::player;

use crate::blob_file::{parse_blob, read_blob};

pub(crate) fn write_csv_rows(path: &Path, columns: usize, values: &[f64]) -> Result<()> {
    let mut out = String::with_capacity(values.len() * 20);
    for row in values.chunks(columns) {
        let line: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    write_atomically(path, out.as_bytes()).with_context(|| format!("cannot write {}", path.display()))
}

/// `heights BLOB --tau T`: the played field at `tau`, or with `use_reference` the float64
/// reference over the particles of `frames` (which `--reference` requires).
pub(crate) fn heights(
    blob: &Path,
    tau: &Given,
    use_reference: bool,
    frames: Option<&Path>,
    output: &Path,
) -> Result<()> {
    let bytes = read_blob(blob)?;
    let view = parse_blob(blob, &bytes)?;
    let fields = *view.fields();
    let clock = clock_q16(tau)?;
    let metres = if use_reference {
        let Some(dir) = frames else {
            bail!("--reference needs --frames DIR: the blob holds profiles, not particles")
        };
        let sequence = read_frames_dir(dir)?;
        if sequence.frames.len() != fields.frames as usize {
            bail!("{} holds {} frames but the blob {}", dir.display(), sequence.frames.len(), fields.frames);
        }
        reference_heights(&view, &sequence.frames, clock.to_num::<f64>()).heights
    } else {
        let mut animator = player(view, Settings::from_blob(&view))?;
        animator.set_clock(clock);
        animator.field().metres(fields.rest_level, fields.height_quantum)
    };
    write_csv_rows(output, fields.columns as usize, &metres)
}

/// `heights BLOB --tau T --at X,Z`: the played height at one point, in metres, with the cell
/// centres and fractions the core blended.
pub(crate) fn height_at(blob: &Path, tau: &Given, at: &str) -> Result<()> {
    let (x, z) = parse_point(at)?;
    let bytes = read_blob(blob)?;
    let view = parse_blob(blob, &bytes)?;
    let fields = *view.fields();
    let clock = clock_q16(tau)?;
    let (x_q16, z_q16) = point_q16(at, (&x, &z), fields.columns, fields.rows)?;
    let mut animator = player(view, Settings::from_blob(&view))?;
    animator.set_clock(clock);
    let h = match animator.height_at(x_q16, z_q16) {
        Ok(h) => h,
        Err(e) => bail!("--at {at}: {e}"),
    };
    let p = QueryPoint::locate(x_q16, z_q16, u32::from(fields.columns), u32::from(fields.rows))
        .map_err(|e| anyhow::anyhow!("--at {at}: {e}"))?;
    let metres = fields.rest_level + f64::from(h) * fields.height_quantum;
    println!(
        "height {metres:.6} m ({h} quanta from the rest level {} m) at tau {} and x, z = {}, {} cells \
         (Q16.16 {x_q16}, {z_q16}; {:.4} m, {:.4} m): bilinear between the centres of columns {}..={} and rows {}..={} \
         at fractions {:.5}, {:.5}",
        fields.rest_level,
        clock.to_num::<f64>(),
        f64::from(x_q16) / 65_536.0,
        f64::from(z_q16) / 65_536.0,
        f64::from(x_q16) / 65_536.0 * fields.length_x / f64::from(fields.columns),
        f64::from(z_q16) / 65_536.0 * fields.length_z / f64::from(fields.rows),
        p.columns[0],
        p.columns[1],
        p.rows[0],
        p.rows[1],
        f64::from(p.fx_q16) / 65_536.0,
        f64::from(p.fz_q16) / 65_536.0,
    );
    Ok(())
}
