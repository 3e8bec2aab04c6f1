//! The two log–log charts: host time or Cortex-M4 instructions against the max error.

use super::*;

/// One chart: `axis` (host time or Cortex-M4 instructions) against the max error in units of H,
/// with the targets, and on the host chart the speed-only references.
pub(crate) fn chart(
    path: &Path,
    methods: &[Method],
    height: f64,
    axis: Axis,
) -> Result<(), Box<dyn std::error::Error>> {
    plotters::style::register_font(
        "sans-serif",
        FontStyle::Normal,
        include_bytes!("../../../../host-demo/assets/DejaVuSans.ttf"),
    )
    .map_err(|_| "the embedded DejaVu Sans does not parse")?;
    let points: Vec<(&Method, f64, f64)> = methods
        .iter()
        .filter(|m| m.kind != Kind::SpeedRef)
        .filter_map(|m| axis.value(m).map(|x| (m, x, (m.errors.max() / height).max(ZERO_FLOOR))))
        .collect();
    let speed_refs: Vec<(&Method, f64)> = methods
        .iter()
        .filter(|m| m.kind == Kind::SpeedRef && axis == Axis::HostMicros)
        .filter_map(|m| m.micros.map(|us| (m, us)))
        .collect();
    let (mut x_lo, mut x_hi) = (axis.target(), axis.target());
    for us in points.iter().map(|p| p.1).chain(speed_refs.iter().map(|r| r.1)) {
        x_lo = x_lo.min(us);
        x_hi = x_hi.max(us);
    }
    let (x_lo, x_hi) = match axis {
        Axis::HostMicros => (x_lo / 3.0, x_hi * 20.0),
        Axis::M4Instructions => (x_lo / 1.5, x_hi * 2.5),
    };
    // Only the host chart has the float64 forms, whose errors reach down to the floor.
    let (y_lo, y_hi) = match axis {
        Axis::HostMicros => (ZERO_FLOOR / 10.0, 1.0),
        Axis::M4Instructions => (1e-6, 1.0),
    };

    let (width_px, height_px) = (1400u32, 950u32);
    let mut pixels = vec![0u8; (width_px * height_px * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width_px, height_px)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                match axis {
                    Axis::HostMicros => "waveslice: speed against accuracy (128 × 128, surging, synthetic scene)",
                    Axis::M4Instructions => {
                        "waveslice: Cortex-M4 instructions against accuracy (128 × 128, surging, synthetic scene)"
                    }
                },
                ("sans-serif", 24),
            )
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((x_lo..x_hi).log_scale(), (y_lo..y_hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(match axis {
                Axis::HostMicros => "time per frame, µs (criterion mean, one thread)",
                Axis::M4Instructions => {
                    "instructions per frame on the Cortex-M4 model (QEMU -icount, SysTick)"
                }
            })
            .y_desc("max |error| / H against the f64 literal eq. (7)")
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style(("sans-serif", 15))
            .draw()?;

        let red = RGBColor(200, 40, 40);
        let green = RGBColor(30, 140, 60);
        chart
            .draw_series(LineSeries::new([(x_lo, TARGET_ERROR), (x_hi, TARGET_ERROR)], red.stroke_width(2)))?
            .label("accuracy target H/2000")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], red.stroke_width(2)));
        chart
            .draw_series(LineSeries::new(
                [(axis.target(), y_lo), (axis.target(), y_hi)],
                green.stroke_width(2),
            ))?
            .label(match axis {
                Axis::HostMicros => "speed target 30 µs per frame",
                Axis::M4Instructions => "budget 600 000 instructions per frame",
            })
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], green.stroke_width(2)));
        if axis == Axis::HostMicros {
            chart
                .draw_series(LineSeries::new([(x_lo, ZERO_FLOOR), (x_hi, ZERO_FLOOR)], BLACK.mix(0.25)))?
                .label("floor: errors of exactly 0 drawn at 1e-17")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.mix(0.25)));
        }
        for (i, &(m, us)) in speed_refs.iter().enumerate() {
            let colour = [RGBColor(140, 60, 160), RGBColor(200, 120, 20)][i % 2];
            let dashes = (0..60).map(|k| {
                let (a, b) = (k as f64 / 60.0, (k as f64 + 0.5) / 60.0);
                let y = |t: f64| y_lo * (y_hi / y_lo).powf(t);
                PathElement::new([(us, y(a)), (us, y(b))], colour.stroke_width(2))
            });
            chart
                .draw_series(dashes)?
                .label(format!("speed only: {} ({us:.0} µs)", m.label.trim_end_matches(" (speed only)")))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2)));
        }

        // Points, then their labels: each label starts right of its point and is nudged down past
        // labels already placed (a thin leader line then joins it to its point).
        let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
        let mut labels = Vec::new();
        let mut order: Vec<_> =
            points.iter().map(|&(m, us, err)| (m, us, err, chart.backend_coord(&(us, err)))).collect();
        order.sort_by_key(|&(_, _, _, (_, py))| py);
        for &(_, _, _, (px, py)) in &order {
            placed.push((px - 7, py - 7, px + 7, py + 7));
        }
        for &(m, us, err, (px, py)) in &order {
            let colour = match m.kind {
                Kind::Wrong => red,
                Kind::Core => RGBColor(30, 70, 170),
                Kind::Float | Kind::SpeedRef => RGBColor(90, 90, 90),
            };
            chart.draw_series(std::iter::once(Circle::new((us, err), 6, colour.filled())))?;
            let zero = if m.errors.max() == 0.0 { ", exactly 0: drawn at the floor" } else { "" };
            let text = format!("{} ({}){zero}", m.label, axis.show(us));
            let width = 7 * text.chars().count() as i32;
            // A label that would leave the picture goes left of its point.
            let lx = if px + 10 + width > width_px as i32 - 10 { px - 10 - width } else { px + 10 };
            let mut ly = py - 20;
            while placed.iter().any(|&(x0, y0, x1, y1)| lx < x1 && lx + width > x0 && ly < y1 && ly + 16 > y0)
            {
                ly += 5;
            }
            placed.push((lx, ly, lx + width, ly + 16));
            labels.push((text, (px, py), (lx, ly)));
        }
        for (text, (px, py), (lx, ly)) in labels {
            if ly != py - 20 {
                root.draw(&PathElement::new([(px, py), (lx, ly + 8)], BLACK.mix(0.4)))?;
            }
            root.draw(&Text::new(text, (lx, ly), ("sans-serif", 13).into_font()))?;
        }
        chart
            .configure_series_labels()
            // Lower left: empty on both charts (the points sit high, the f64 forms to the right).
            .position(SeriesLabelPosition::LowerLeft)
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    let mut encoder =
        png::Encoder::new(std::io::BufWriter::new(fs::File::create(path)?), width_px, height_px);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(&pixels)?;
    Ok(())
}
