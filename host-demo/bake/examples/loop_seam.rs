//! The seam of a looped bake (`[loop]`, issue 14) against the frame-to-frame changes, on any
//! frames directory, beside the same frames baked without the loop:
//!
//! ```sh
//! waveslice bake scenes/surging.toml -o /tmp/surging.wsb --frames-out /tmp/surging-frames
//! cargo run --release -p waveslice-bake --example loop_seam -- \
//!     /tmp/surging-frames scenes/surging.toml [OVERLAP_S] [OUT.wsb]
//! ```
//!
//! The second argument is an animation file or a scene file (only its animation tables are
//! read); the policy is set to wrap, and `OVERLAP_S` (seconds) replaces the file's `[loop]`
//! overlap, or gives the default one if the file has no `[loop]`. The looped blob is written
//! to `OUT.wsb` if given. Changes are the RMS over the columns of the stored profiles'
//! `Num / Den` from one frame to the next (`waveslice_bake::looping::frame_changes`).

use std::path::Path;

use waveslice_bake::animation::AnimationSettings;
use waveslice_bake::baker::{bake_sequence, write_atomically};
use waveslice_bake::looping::{frame_changes, percentile};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings};
use waveslice_frames::read_frames_dir;
use waveslice_player::player;

const ANIMATION_TABLES: [&str; 7] = ["mesh", "slices", "noise", "sampling", "filter", "scene", "loop"];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(frames_dir), Some(file)) = (args.first(), args.get(1)) else {
        return Err("usage: loop_seam FRAMES_DIR ANIMATION_OR_SCENE.toml [OVERLAP_S] [OUT.wsb]".into());
    };
    let overlap_s: Option<f64> = args.get(2).map(|a| a.parse()).transpose()?;
    let sequence = read_frames_dir(Path::new(frames_dir))?;
    let mut table: toml::Table = std::fs::read_to_string(file)?.parse()?;
    table.retain(|key, _| ANIMATION_TABLES.contains(&key));
    let sampling = table.entry("sampling").or_insert_with(|| toml::Table::new().into());
    if let Some(sampling) = sampling.as_table_mut() {
        sampling.insert("policy".into(), "wrap".into());
    }
    let looping = table.entry("loop").or_insert_with(|| toml::Table::new().into());
    if let (Some(looping), Some(seconds)) = (looping.as_table_mut(), overlap_s) {
        looping.remove("overlap_frames");
        looping.insert("overlap_s".into(), seconds.into());
    }
    let looped = AnimationSettings::from_table(table, file)?;
    let plain = AnimationSettings { looping: None, ..looped };

    let (bytes, report) = bake_sequence(&sequence, &looped)?;
    let (plain_bytes, plain_report) = bake_sequence(&sequence, &plain)?;
    let chosen = report.looped.ok_or("the looped bake has no loop report")?;
    println!("{chosen}");
    let (end, overlap) = (chosen.plan.end_frame, chosen.plan.overlap_frames);
    for (name, bytes, quantum) in
        [("looped", &bytes, report.height_quantum), ("unlooped", &plain_bytes, plain_report.height_quantum)]
    {
        let changes = frame_changes(&Blob::new_checked(&bytes[..])?);
        let (seam, steps) = changes.split_last().ok_or("no frames")?;
        let mm = |quanta: f64| quanta * quantum * 1e3;
        let p99 = percentile(steps, 0.99);
        println!(
            "{name}: {} frames; seam {:.3} mm, steps median {:.3} mm, p99 {:.3} mm, max {:.3} mm; seam / p99 = {:.3}",
            changes.len(),
            mm(*seam),
            mm(percentile(steps, 0.5)),
            mm(p99),
            mm(steps.iter().copied().fold(0.0, f64::max)),
            seam / p99,
        );
        if name == "unlooped" {
            // The simulation's own steps in the two stretches the cross-fade mixes.
            let max_of =
                |r: std::ops::Range<usize>| steps.get(r).unwrap_or(&[]).iter().copied().fold(0.0, f64::max);
            println!(
                "unlooped: the faded stretches' own steps: frames 0..{overlap} max {:.3} mm, frames {end}..{} max {:.3} mm",
                mm(max_of(0..overlap)),
                end + overlap,
                mm(max_of(end..end + overlap)),
            );
        }
        if name == "looped" {
            // Steps 0..L − 1 start inside the cross-fade; the rest are the simulation's own.
            let (fade, own) = steps.split_at(overlap.min(steps.len()));
            let fade_max = fade.iter().copied().fold(0.0, f64::max);
            let own_p99 = percentile(own, 0.99);
            println!(
                "looped: cross-fade steps max {:.3} mm against p99 {:.3} mm of the untouched steps ({:.3}); seam / that p99 = {:.3}",
                mm(fade_max),
                mm(own_p99),
                fade_max / own_p99,
                seam / own_p99,
            );
        }
    }
    for (name, bytes) in [("looped", &bytes), ("unlooped", &plain_bytes)] {
        let blob = Blob::new_checked(&bytes[..])?;
        let Played { wrap, fade, own } = played_changes(&blob, if name == "looped" { overlap } else { 0 })?;
        let mm = |quanta: f64| quanta * blob.fields().height_quantum * 1e3;
        let own_p99 = percentile(&own, 0.99);
        let wrap_max = wrap.iter().copied().fold(0.0, f64::max);
        let fade_max = fade.iter().copied().fold(0.0, f64::max);
        println!(
            "played {name}: {} clock steps where slices wrap, max {:.3} mm; {} steps showing the cross-fade, \
             max {:.3} mm; p99 of the {} others {:.3} mm (wrap / p99 = {:.3}, cross-fade / p99 = {:.3})",
            wrap.len(),
            mm(wrap_max),
            fade.len(),
            mm(fade_max),
            own.len(),
            mm(own_p99),
            wrap_max / own_p99,
            fade_max / own_p99,
        );
    }
    if let Some(out) = args.get(3) {
        write_atomically(Path::new(out), &bytes)?;
        println!("wrote {out} ({} bytes)", bytes.len());
    }
    Ok(())
}

/// The played field's RMS changes (quanta) from one clock step to the next, by kind of step.
struct Played {
    /// Steps where some slice wraps from the end of the frames into the start.
    wrap: Vec<f64>,
    /// Other steps where some slice shows a cross-fade frame (stored frames `0..=overlap`).
    fade: Vec<f64>,
    /// The rest.
    own: Vec<f64>,
}

/// The played field's change between clocks `j/A` and `(j + 1)/A` over two passes through the
/// frames, split as [`Played`] says (no cross-fade steps for `overlap = 0`).
fn played_changes(blob: &Blob<&[u8]>, overlap: usize) -> Result<Played, Box<dyn std::error::Error>> {
    let fields = *blob.fields();
    let speed = f64::from(fields.speed_q16) / 65536.0;
    let mut animator = player(*blob, Settings::from_blob(blob))?;
    let mut previous: Option<(Vec<i16>, Vec<u16>)> = None;
    let (mut wrap, mut fade, mut own) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..2 * fields.frames as usize + 8 {
        animator.set_clock(U16F16::from_num(j as f64 / speed));
        let (field, lines) = (animator.field().quanta, animator.line_frames());
        if let Some((before, lines_before)) = &previous {
            let sum: f64 =
                field.iter().zip(before).map(|(&a, &b)| (f64::from(a) - f64::from(b)).powi(2)).sum();
            let change = (sum / field.len() as f64).sqrt();
            if lines.iter().zip(lines_before).any(|(now, then)| now < then) {
                wrap.push(change);
            } else if overlap > 0 && lines.iter().chain(lines_before).any(|&s| usize::from(s) <= overlap) {
                fade.push(change);
            } else {
                own.push(change);
            }
        }
        previous = Some((field, lines));
    }
    Ok(Played { wrap, fade, own })
}
