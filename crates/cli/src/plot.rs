//! Line plots (PNG) with plotters, text rendered from an embedded font (no system fonts).

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .unwrap_or_else(|_| panic!("the embedded DejaVuSans.ttf is a valid font"));
    });
}

/// One curve.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Drawn thicker (a reference solution).
    pub bold: bool,
}

/// Writes a PNG line plot of `series`.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    register_font();
    let pts = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if x0 >= x1 || x0.is_infinite() {
        return Err(anyhow!("nothing to plot in {}", path.display()));
    }
    let pad = 0.05 * (y1 - y0).max(1e-12);
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, (y0 - pad).min(0.0)..y1 + pad)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 16))
        .draw()
        .map_err(|e| err(&e))?;
    // reference (bold) curves last, so that they are drawn on top
    let order = (0..series.len())
        .filter(|&k| !series[k].bold)
        .chain((0..series.len()).filter(|&k| series[k].bold));
    for k in order {
        let s = &series[k];
        let color = Palette99::pick(k).to_rgba();
        let style = ShapeStyle::from(color).stroke_width(if s.bold { 4 } else { 2 });
        chart
            .draw_series(LineSeries::new(s.points.iter().copied(), style))
            .map_err(|e| err(&e))?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// One panel of a heat map: `values[iy * xs.len() + ix]` at (xs[ix], ys[iy]); NaN is "no value".
pub struct HeatPanel {
    pub title: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub values: Vec<f64>,
}

/// Colour of a relative error on a log scale: blue at 1e-4 and below, red at 1 and above.
fn error_color(e: f64) -> RGBColor {
    if !e.is_finite() {
        return RGBColor(190, 190, 190);
    }
    let t = ((e.max(1e-300).log10() + 4.0) / 4.0).clamp(0.0, 1.0);
    let (r, g, b) = (
        255.0 * t,
        255.0 * (1.0 - (2.0 * t - 1.0).abs()),
        255.0 * (1.0 - t),
    );
    RGBColor(r as u8, g as u8, b as u8)
}

/// Writes a PNG of heat-map panels side by side (cells by grid index, labelled with the grid
/// values), relative errors coloured on a log scale from 1e-4 (blue) to 1 (red).
pub fn heat_maps(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    panels: &[HeatPanel],
) -> Result<()> {
    register_font();
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    let root =
        BitMapBackend::new(path, (420 * panels.len().max(1) as u32, 470)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(
            &format!("{title}; colour: log10 error, -4 blue .. 0 red"),
            ("sans-serif", 18),
        )
        .map_err(|e| err(&e))?;
    for (area, p) in root
        .split_evenly((1, panels.len().max(1)))
        .iter()
        .zip(panels)
    {
        let (nx, ny) = (p.xs.len(), p.ys.len());
        let xs = p.xs.clone();
        let ys = p.ys.clone();
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_labels(nx.min(6))
            .y_labels(ny.min(6))
            .x_label_formatter(&|x| {
                xs.get(*x as usize)
                    .map_or(String::new(), |v| format!("{v:.0e}"))
            })
            .y_label_formatter(&|y| {
                ys.get(*y as usize)
                    .map_or(String::new(), |v| format!("{v:.1}"))
            })
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(|e| err(&e))?;
        chart
            .draw_series(
                (0..ny)
                    .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
                    .map(|(ix, iy)| {
                        let c = error_color(p.values[iy * nx + ix]);
                        Rectangle::new(
                            [(ix as f64, iy as f64), (ix as f64 + 1.0, iy as f64 + 1.0)],
                            c.filled(),
                        )
                    }),
            )
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// One labelled point of a scatter plot; `marked` points are drawn filled (e.g. a Pareto
/// front), the others hollow.
pub struct Labelled {
    pub label: String,
    pub x: f64,
    pub y: f64,
    pub marked: bool,
}

/// Writes a log-log scatter plot (PNG) of labelled points, with the marked ones joined in
/// order of x (a front).
pub fn log_scatter(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[Labelled],
) -> Result<()> {
    register_font();
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    let ok: Vec<&Labelled> = points
        .iter()
        .filter(|p| p.x > 0.0 && p.y > 0.0 && p.x.is_finite() && p.y.is_finite())
        .collect();
    if ok.is_empty() {
        return Err(anyhow!("nothing to plot in {}", path.display()));
    }
    let bounds = |f: &dyn Fn(&Labelled) -> f64| {
        let (lo, hi) = ok.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
            (lo.min(f(p)), hi.max(f(p)))
        });
        (lo / 3.0, hi * 3.0)
    };
    let (x0, x1) = bounds(&|p| p.x);
    let (y0, y1) = bounds(&|p| p.y);
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|v| format!("{v:.0e}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    let mut front: Vec<(f64, f64)> = ok.iter().filter(|p| p.marked).map(|p| (p.x, p.y)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(LineSeries::new(front, BLUE.stroke_width(2)))
        .map_err(|e| err(&e))?
        .label("Pareto front (no model both cheaper and more accurate)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    for p in &ok {
        let style = if p.marked {
            BLUE.filled()
        } else {
            RGBColor(200, 80, 0).stroke_width(2)
        };
        chart
            .draw_series(std::iter::once(Circle::new((p.x, p.y), 6, style)))
            .map_err(|e| err(&e))?;
        chart
            .draw_series(std::iter::once(Text::new(
                p.label.clone(),
                (p.x * 1.12, p.y),
                ("sans-serif", 14),
            )))
            .map_err(|e| err(&e))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
