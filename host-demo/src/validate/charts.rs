//! PNG charts of the validation: plotters draws into an RGB buffer, `png` writes it.
//!
//! The caption font is DejaVu Sans (Bitstream Vera license, free to embed), embedded so
//! that charts render the same on a machine without fontconfig or system fonts.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;

use super::{DamBreakResult, HydrostaticResult, StabilityPoint, ValidateError, series};
use crate::mps::scene::Scene;

/// DejaVu Sans 2.37.
const FONT: &[u8] = include_bytes!("DejaVuSans.ttf");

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

/// Writes an RGB8 buffer as PNG.
fn save_png(path: &Path, buffer: &[u8], width: u32, height: u32) -> Result<PathBuf, ValidateError> {
    let file = std::fs::File::create(path).map_err(|e| chart_error(path, e))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| chart_error(path, e))?;
    writer.write_image_data(buffer).map_err(|e| chart_error(path, e))?;
    writer.finish().map_err(|e| chart_error(path, e))?;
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

/// Surge front Z(T) of the simulation against Martin & Moyce and Koshizuka & Oka.
///
/// # Errors
/// Drawing or writing failed.
pub fn surge_front(path: &Path, result: &DamBreakResult) -> Result<PathBuf, ValidateError> {
    register_font();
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
            .draw_series(LineSeries::new(result.front.iter().copied(), PALETTE[0].stroke_width(2)))
            .map_err(|e| chart_error(path, e))?
            .label(format!("this MPS (a = {} m)", result.a))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], PALETTE[0].stroke_width(2)));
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
            .draw_series(
                series("ko1996_mps").into_iter().map(|p| Cross::new(p, 6, PALETTE[1].stroke_width(2))),
            )
            .map_err(|e| chart_error(path, e))?
            .label("Koshizuka & Oka 1996 (MPS)")
            .legend(|(x, y)| Cross::new((x + 10, y), 6, PALETTE[1].stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(|e| chart_error(path, e))?;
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
                "MPS, mean over t in [{:.1}, {:.1}] s per particle row",
                result.duration / 2.0,
                result.duration
            ))
            .legend(|(x, y)| Circle::new((x + 10, y), 4, PALETTE[0].filled()));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(|e| chart_error(path, e))?;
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
            .label("Martin & Moyce 1952")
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
