//! `waveslice figures` on its own scene: plain duplication shows one frame on every slice and
//! no transverse variation; sampling at the paper's F = 0.3 and A = 4/Δt varies clearly across
//! the slices; and a clock whose slices would look past the stored frames is refused.

use std::sync::OnceLock;
use waveslice::figures::{
    FigureInput, FiguresError, Tank, Tile, Variant, figure_clock, figures_scene, paper_figures,
    ripple_figures, ripple_figures_scene, sampled_field, transverse_variation_mm,
};

use waveslice::pipeline::{PipelineOptions, SceneBake, scene_to_blob};
use waveslice_bake::animation::{NoiseFilter, SceneKind};

/// The figures scene cut to its first 4 s (one noise row at A = 4/Δt), so that the tests
/// simulate in seconds, once for both; everything else (tank, spacing, mesh, noise) is the
/// figures' own.
fn short_figures_scene() -> &'static SceneBake {
    static BAKED: OnceLock<SceneBake> = OnceLock::new();
    BAKED.get_or_init(|| {
        let mut scene = figures_scene(false).unwrap();
        scene.simulation.steps = (4.0 / scene.simulation.dt).round() as usize;
        scene_to_blob(&scene, &PipelineOptions::default(), |_| {}).unwrap()
    })
}

/// The figure input of [`short_figures_scene`], with the small tank's walls.
fn short_input(baked: &SceneBake) -> FigureInput<'_> {
    FigureInput {
        origin: "short figures scene",
        sequence: &baked.sequence,
        settings: &baked.settings,
        tank: Tank { length_x: 1.6, rest_level: 0.16, wall_height: 0.32 },
    }
}

fn variant(fluctuation: f64) -> Variant {
    Variant {
        label: format!("LPF, F = {fluctuation}"),
        fluctuation,
        beta: 2.0,
        filter: NoiseFilter::LowPass,
        kind: SceneKind::Surge,
        slices_and_cutoff: None,
    }
}

/// The longitudinal variation: per mesh row, the standard deviation of the heights along x,
/// averaged over the rows (the wave itself, for scale).
fn longitudinal_variation_mm(heights: &[f64], columns: usize) -> f64 {
    let rows = heights.len() / columns;
    let transposed: Vec<f64> =
        (0..columns).flat_map(|n| (0..rows).map(move |m| heights[m * columns + n])).collect();
    transverse_variation_mm(&transposed, rows)
}

#[test]
fn duplication_has_no_transverse_variation_and_sampling_has_a_clear_one() {
    let baked = short_figures_scene();
    let input = short_input(baked);
    // The paper's speed: 4 s of frames per noise row.
    assert!((input.speed() * baked.sequence.scales.dt - 4.0).abs() < 1e-9);
    let figure13 = paper_figures().into_iter().find(|f| f.name == "figure13").unwrap();
    let tau = figure_clock(&input, std::slice::from_ref(&figure13), None).unwrap();

    let duplicated = sampled_field(&input, &variant(0.0), tau).unwrap();
    let first = duplicated.line_frames[0];
    assert!(duplicated.line_frames.iter().all(|&f| f == first), "F = 0: every slice shows one frame");
    assert!(
        duplicated
            .metres
            .chunks_exact(duplicated.fields.columns as usize)
            .all(|row| row == &duplicated.metres[..row.len()])
    );
    assert_eq!(duplicated.transverse_mm, 0.0);

    let sampled = sampled_field(&input, &variant(0.3), tau).unwrap();
    let (lowest, highest) =
        (*sampled.line_frames.iter().min().unwrap(), *sampled.line_frames.iter().max().unwrap());
    let last = baked.sequence.frames.len() as u16 - 1;
    assert!(lowest > 0 && highest < last, "no slice is clamped to an end frame: {lowest}..{highest}");
    // Slices up to 0.3 rows (1.2 s) apart show different phases of the wave: their spread
    // across z is a sizeable part of the wave's own spread along x.
    let wave = longitudinal_variation_mm(&duplicated.metres, duplicated.fields.columns as usize);
    assert!(
        sampled.transverse_mm > 0.1 * wave,
        "transverse {} mm against the wave's {wave} mm",
        sampled.transverse_mm
    );
}

#[test]
fn a_clock_that_would_clamp_some_slice_is_refused() {
    let baked = short_figures_scene();
    let input = short_input(baked);
    let sampling_only: Vec<_> = paper_figures()
        .into_iter()
        .filter(|f| f.tiles.iter().any(|t| matches!(t, Tile::Sampling(v) if v.fluctuation == 0.3)))
        .collect();
    // One row of frames: F = 0.3 needs the clock within [0.3, 0.7].
    let early = figure_clock(&input, &sampling_only, Some(0.1));
    assert!(matches!(early, Err(FiguresError::ClockNotCovered { covered: Some(_), .. })), "{early:?}");
    assert!(figure_clock(&input, &sampling_only, Some(0.5)).is_ok());
    // Figures 8 and 9 sample at F = 0.5 and beyond the row on both sides for any clock but 0.5.
    assert!(figure_clock(&input, &paper_figures(), Some(0.6)).is_err());
}

/// Figure 14 on the ripple channel's first 4 s: the ripple and the whirlpool tiles are baked
/// as their scenes (two noise tables, a per-cell map), their slices show frames spread over
/// the paper's F · A, and their surfaces vary across z (sampling, not duplication).
#[test]
fn figure_14_tiles_are_the_ripple_and_the_whirlpool_sampled_at_the_papers_speed() {
    let mut scene = ripple_figures_scene(false).unwrap();
    scene.simulation.steps = (4.0 / scene.simulation.dt).round() as usize;
    let baked = scene_to_blob(&scene, &PipelineOptions::default(), |_| {}).unwrap();
    let input = FigureInput {
        origin: "short ripple figures scene",
        sequence: &baked.sequence,
        settings: &baked.settings,
        tank: Tank { length_x: 1.6, rest_level: 0.12, wall_height: 0.24 },
    };
    let figure14 = ripple_figures().into_iter().find(|f| f.name == "figure14").unwrap();
    let tau = figure_clock(&input, std::slice::from_ref(&figure14), None).unwrap();
    let variants: Vec<&Variant> = figure14
        .tiles
        .iter()
        .filter_map(|t| match t {
            Tile::Sampling(v) => Some(v),
            _ => None,
        })
        .collect();
    assert_eq!(
        variants.iter().map(|v| v.kind).collect::<Vec<_>>(),
        [SceneKind::Ripple, SceneKind::Whirlpool]
    );
    for v in variants {
        let field = sampled_field(&input, v, tau).unwrap();
        assert_eq!(field.fields.scene.name(), v.kind.name(), "{}", v.label);
        let (first, last) =
            (field.line_frames.iter().min().unwrap(), field.line_frames.iter().max().unwrap());
        // F = 0.4 at A = 4/Δt: slices several frames apart (the paper's up to 1.6 s).
        assert!(last - first > 20, "{}: frames {first}..{last}", v.label);
        assert!(field.transverse_mm > 0.1, "{}: transverse sd {} mm", v.label, field.transverse_mm);
    }
}
