//! PNG charts of the validation: plotters draws into an RGB buffer, `png` writes it.
//!
//! The caption font is DejaVu Sans (Bitstream Vera license, free to embed), embedded so
//! that charts render the same on a machine without fontconfig or system fonts.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use waveslice_mps::validation::{
    DamBreakResult, Deviation, HydrostaticResult, SETTLE_TIME, StabilityPoint, series,
};

use super::ValidateError;
use waveslice_mps::scene::Scene;

/// DejaVu Sans 2.37.
const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

const WIDTH: u32 = 900;
const HEIGHT: u32 = 600;

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // A font that fails to parse only loses the captions; the embedded one parses.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn chart_error(path: &Path, e: impl std::fmt::Debug) -> ValidateError {
    ValidateError::Chart { path: path.to_path_buf(), message: format!("{e:?}") }
}

/// The legend every chart draws: the series labels on a white box at `position`.
fn draw_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    path: &Path,
) -> Result<(), ValidateError>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(|e| chart_error(path, e))
}

/// Writes an RGB8 buffer as PNG.
fn save_png(path: &Path, buffer: &[u8], width: u32, height: u32) -> Result<PathBuf, ValidateError> {
    waveslice_files::write_with(path, |file| {
        let mut encoder = png::Encoder::new(file, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
        writer.write_image_data(buffer).map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)
    })
    .map_err(|e| chart_error(path, e))?;
    Ok(path.to_path_buf())
}

const PALETTE: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// Surge front Z(T) of the simulation against Martin & Moyce and Koshizuka & Oka: the
/// simulation as run (compared with K&O's MPS curve) and drawn at `T + ΔT` with the fitted
/// shift (compared with Martin & Moyce), K&O's MPS curve as a line and the experiment points
/// shown by K&O as crosses.
///
/// # Errors
/// Drawing or writing failed.
pub fn surge_front(path: &Path, result: &DamBreakResult) -> Result<PathBuf, ValidateError> {
    register_font();
    let percent =
        |d: Option<Deviation>| d.map_or_else(|| "—".to_string(), |d| format!("{:.1} %", 100.0 * d.max));
    let mut buffer = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| chart_error(path, e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption("Dam-break surge front Z = z/a against T = t sqrt(2g/a)", ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0f64..3.5, 0.8f64..4.6)
            .map_err(|e| chart_error(path, e))?;
        chart.configure_mesh().x_desc("T").y_desc("Z").draw().map_err(|e| chart_error(path, e))?;
        chart
            .draw_series(LineSeries::new(series("ko1996_mps"), PALETTE[1].stroke_width(2)))
            .map_err(|e| chart_error(path, e))?
            .label("Koshizuka & Oka 1996, their MPS")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], PALETTE[1].stroke_width(2)));
        chart
            .draw_series(LineSeries::new(result.front.iter().copied(), PALETTE[0].stroke_width(2)))
            .map_err(|e| chart_error(path, e))?
            .label(format!(
                "this MPS (a = {} m{}): {} from K&O's MPS, no shift",
                result.a,
                match (&result.stopped, result.front.last()) {
                    (Some(_), Some(&(t, _))) => format!(", stopped at T = {t:.2}"),
                    _ => String::new(),
                },
                percent(result.vs_mps)
            ))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], PALETTE[0].stroke_width(2)));
        if let Some(fit) = result.vs_experiment {
            // Drawn at T + ΔT: the experiment at T is compared with the simulation at T − ΔT.
            let shifted = result.front.iter().map(move |&(t, z)| (t + fit.shift, z));
            let style = PALETTE[4].stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new(shifted, 8, 5, style))
                .map_err(|e| chart_error(path, e))?
                .label(format!(
                    "this MPS drawn at T + ΔT, ΔT = {:.3}: {} from Martin & Moyce",
                    fit.shift,
                    percent(Some(fit))
                ))
                .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 20, y)], 6, 3, style));
        }
        chart
            .draw_series(series("mm1952_a2.25in").into_iter().map(|p| Circle::new(p, 5, PALETTE[3].filled())))
            .map_err(|e| chart_error(path, e))?
            .label("Martin & Moyce 1952, a = 2.25 in")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, PALETTE[3].filled()));
        chart
            .draw_series(
                series("mm1952_a1.125in").into_iter().map(|p| TriangleMarker::new(p, 6, PALETTE[2].filled())),
            )
            .map_err(|e| chart_error(path, e))?
            .label("Martin & Moyce 1952, a = 1.125 in")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, PALETTE[2].filled()));
        chart
            .draw_series(series("ko1996_exp").into_iter().map(|p| Cross::new(p, 6, BLACK.stroke_width(2))))
            .map_err(|e| chart_error(path, e))?
            .label("experiment points shown by Koshizuka & Oka 1996")
            .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, path)?;
        root.present().map_err(|e| chart_error(path, e))?;
    }
    save_png(path, &buffer, WIDTH, HEIGHT)
}

/// Still-water speed target, mm/s: issue 9's bound after the first second, the threshold of
/// the paper-sized still-tank test (`paper_sized_still_water_stays_still`), drawn so that a
/// reader sees how far each model is.
const STILL_TARGET_MM_S: f64 = 5.0;

/// The rms water speed of the still tank against time, one curve per model, on a log axis
/// (the models differ by orders of magnitude, and exponential growth is a straight line there).
///
/// # Errors
/// Drawing or writing failed.
pub fn still_water_speed(path: &Path, results: &[HydrostaticResult]) -> Result<PathBuf, ValidateError> {
    register_font();
    // A log axis cannot show 0 (the start at rest): only positive samples are drawn.
    let positive = |r: &HydrostaticResult| -> Vec<(f64, f64)> {
        r.speed.iter().map(|&(t, v)| (t, 1e3 * v)).filter(|&(_, v)| v > 0.0 && v.is_finite()).collect()
    };
    let all: Vec<f64> = results.iter().flat_map(|r| positive(r).into_iter().map(|p| p.1)).collect();
    let (lo, hi) =
        all.iter().fold((STILL_TARGET_MM_S, STILL_TARGET_MM_S), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    // Whole decades, at least one (all samples on one power of ten would give an empty range).
    let (lo_decade, hi_decade) = (lo.log10().floor(), hi.log10().ceil());
    let y_range = 10f64.powf(lo_decade)..10f64.powf(hi_decade.max(lo_decade + 1.0));
    let duration = results.iter().map(|r| r.duration).fold(0.0f64, f64::max).max(SETTLE_TIME);
    let mut buffer = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| chart_error(path, e))?;
        let depth = results.first().map_or(f64::NAN, |r| r.depth);
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Still tank (H = {depth} m): rms water speed, which should be 0"),
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..duration, y_range.log_scale())
            .map_err(|e| chart_error(path, e))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("rms speed of the water particles (mm/s)")
            .y_label_formatter(&|v| format!("{v}"))
            .draw()
            .map_err(|e| chart_error(path, e))?;
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, STILL_TARGET_MM_S), (duration, STILL_TARGET_MM_S)],
                6,
                6,
                BLACK.stroke_width(1),
            ))
            .map_err(|e| chart_error(path, e))?
            .label(format!("{STILL_TARGET_MM_S} mm/s: target of the paper-sized still-tank test"))
            .legend(|(x, y)| DashedPathElement::new(vec![(x, y), (x + 20, y)], 4, 3, BLACK.stroke_width(1)));
        for (k, r) in results.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let after = r.max_rms_speed_after_1s.map_or_else(
                || format!("ended before {SETTLE_TIME} s"),
                |v| format!("max {:.2} mm/s after {SETTLE_TIME} s", 1e3 * v),
            );
            let stopped =
                if r.stopped.is_some() { format!(", stopped at {:.2} s", r.duration) } else { String::new() };
            chart
                .draw_series(LineSeries::new(positive(r), color.stroke_width(2)))
                .map_err(|e| chart_error(path, e))?
                .label(format!("{} model: {after}{stopped}", r.model.name()))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight, path)?;
        root.present().map_err(|e| chart_error(path, e))?;
    }
    save_png(path, &buffer, WIDTH, HEIGHT)
}

/// Time-averaged pressure against depth, with `ρ g d`.
///
/// # Errors
/// Drawing or writing failed.
pub fn hydrostatic_profile(
    path: &Path,
    result: &HydrostaticResult,
    scene: &Scene,
) -> Result<PathBuf, ValidateError> {
    register_font();
    let rho_g = scene.simulation.density * scene.simulation.gravity;
    let p_max = rho_g * result.depth * 1.1;
    let mut buffer = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| chart_error(path, e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Hydrostatic tank: time-averaged pressure, H = {} m", result.depth),
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..p_max, (result.depth * 1.05)..0.0)
            .map_err(|e| chart_error(path, e))?;
        chart
            .configure_mesh()
            .x_desc("pressure (Pa)")
            .y_desc("depth below the still surface (m)")
            .draw()
            .map_err(|e| chart_error(path, e))?;
        chart
            .draw_series(LineSeries::new(
                [(0.0, 0.0), (rho_g * result.depth, result.depth)],
                BLACK.stroke_width(2),
            ))
            .map_err(|e| chart_error(path, e))?
            .label("ρ g d")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        chart
            .draw_series(result.profile.iter().map(|&(d, p)| Circle::new((p, d), 4, PALETTE[0].filled())))
            .map_err(|e| chart_error(path, e))?
            .label(format!(
                "{} MPS, mean over t in [{:.1}, {:.1}] s per particle row",
                result.model.name(),
                result.duration / 2.0,
                result.duration
            ))
            .legend(|(x, y)| Circle::new((x + 10, y), 4, PALETTE[0].filled()));
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, path)?;
        root.present().map_err(|e| chart_error(path, e))?;
    }
    save_png(path, &buffer, WIDTH, HEIGHT)
}

/// Energy and surge front against the Courant number: the silent dissipation past the limit.
///
/// # Errors
/// Drawing or writing failed.
pub fn stability(path: &Path, points: &[StabilityPoint]) -> Result<PathBuf, ValidateError> {
    register_font();
    let (width, height) = (1400u32, 600u32);
    let mut buffer = vec![0u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| chart_error(path, e))?;
        let root = root
            .titled(
                "Small dam break against the nominal Courant number 2 sqrt(2ga) dt / l0 (guard limit 0.2)",
                ("sans-serif", 22),
            )
            .map_err(|e| chart_error(path, e))?;
        let (left, right) = root.split_horizontally(width / 2);
        let mut energy = ChartBuilder::on(&left)
            .caption("water energy E/E0 (kinetic + potential)", ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0f64..3.5, 0.8f64..1.1)
            .map_err(|e| chart_error(path, e))?;
        energy.configure_mesh().x_desc("T").y_desc("E/E0").draw().map_err(|e| chart_error(path, e))?;
        let mut front = ChartBuilder::on(&right)
            .caption("surge front Z", ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0f64..3.5, 0.8f64..4.6)
            .map_err(|e| chart_error(path, e))?;
        front.configure_mesh().x_desc("T").y_desc("Z").draw().map_err(|e| chart_error(path, e))?;
        for (k, point) in points.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let r = &point.result;
            let label = format!(
                "Courant {:.1}{}",
                r.nominal_courant,
                if r.stopped.is_some() { " (stopped)" } else { "" }
            );
            energy
                .draw_series(LineSeries::new(r.energy.iter().copied(), color.stroke_width(2)))
                .map_err(|e| chart_error(path, e))?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
            front
                .draw_series(LineSeries::new(r.front.iter().copied(), color.stroke_width(2)))
                .map_err(|e| chart_error(path, e))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        front
            .draw_series(series("mm1952_a2.25in").into_iter().map(|p| Circle::new(p, 5, BLACK.filled())))
            .map_err(|e| chart_error(path, e))?
            .label("Martin & Moyce 1952, a = 2.25 in (no time shift)")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
        energy
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| chart_error(path, e))?;
        front
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| chart_error(path, e))?;
        root.present().map_err(|e| chart_error(path, e))?;
    }
    save_png(path, &buffer, width, height)
}
