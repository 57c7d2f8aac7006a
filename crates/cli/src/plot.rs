//! Figures with plotters, each written twice: an SVG (for papers: vector, editable) and a
//! PNG beside it, drawn at 3× and averaged over each 3 × 3 block (plotters smooths thin
//! strokes itself; the supersampling smooths wide strokes, their joins, dashes and markers). Text comes from an embedded font (DejaVu Sans,
//! which has the Greek letters: θ, ψ, Ψ), so no system fonts are needed.
//!
//! Conventions of every figure: the Okabe–Ito colour-blind-safe palette without its yellow
//! (unreadable on white), the legend in its own column beside the data (never over it), tick
//! labels without "-0", dashed curves for models outside their validity range, and past the
//! palette's seven colours, circles at the points (hollow, then filled) to tell the curves
//! that share a colour apart.

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::{Path, PathBuf};
use std::sync::Once;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .unwrap_or_else(|_| panic!("the embedded DejaVuSans.ttf is a valid font"));
    });
}

/// Okabe & Ito (2008), "Color Universal Design", without the yellow.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 0, 0),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
];

/// The palette's colour `k` (cycling).
pub fn colour(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// What tells the curves that share a colour apart: the palette's first pass draws lines
/// alone, the second adds hollow circles at the points, the third filled ones (so 21 curves
/// differ without dashes, which mean "outside the model's validity"; the 22nd repeats the
/// first).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Marker {
    None,
    Hollow,
    Filled,
}

/// The [`Marker`] of palette index `k`.
fn marker(k: usize) -> Marker {
    match (k / PALETTE.len()) % 3 {
        0 => Marker::None,
        1 => Marker::Hollow,
        _ => Marker::Filled,
    }
}

/// A marker's circle at `at` of radius `r` in colour `c` (`None` for no marker).
fn circle<C>(m: Marker, at: C, r: u32, c: RGBColor) -> Option<Circle<C, u32>> {
    let style = match m {
        Marker::None => return None,
        Marker::Hollow => c.stroke_width((r / 3).max(1)),
        Marker::Filled => c.filled(),
    };
    Some(Circle::new(at, r, style))
}

/// Supersampling factor of the PNGs.
const AA: u32 = 3;

/// One curve.
#[derive(Debug, Clone, Default)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Drawn thicker and on top (a reference solution).
    pub bold: bool,
    /// Drawn dashed (e.g. a model outside its validity range).
    pub dashed: bool,
    /// Palette index; by default the series' position.
    pub colour: Option<usize>,
}

/// One panel of a line figure.
pub struct Panel<'a> {
    pub title: String,
    pub series: &'a [Series],
}

/// Tick label: up to 6 significant digits, no "-0", no float noise.
fn tick(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        return "0".into();
    }
    let r = format!("{:.6}", v);
    let r = r.trim_end_matches('0').trim_end_matches('.');
    if r == "-0" {
        "0".into()
    } else {
        r.to_string()
    }
}

fn svg_path(path: &Path) -> PathBuf {
    path.with_extension("svg")
}

/// Writes `path` (PNG) and its SVG twin from one drawing routine, given for both backends
/// (`draw_svg` at scale 1, `draw_png` at scale [`AA`]).
fn render<FS, FP>(path: &Path, size: (u32, u32), draw_svg: FS, draw_png: FP) -> Result<()>
where
    FS: FnOnce(&DrawingArea<SVGBackend, Shift>, f64) -> Result<()>,
    FP: FnOnce(&DrawingArea<BitMapBackend, Shift>, f64) -> Result<()>,
{
    register_font();
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    {
        let svg = svg_path(path);
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        draw_svg(&root, 1.0)?;
        root.present().map_err(|e| err(&e))?;
    }
    let (w, h) = (size.0 * AA, size.1 * AA);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        draw_png(&root, f64::from(AA))?;
        root.present().map_err(|e| err(&e))?;
    }
    let (ow, oh) = size;
    let out = downsample(&buf, ow, oh, AA);
    image::save_buffer(path, &out, ow, oh, image::ColorType::Rgb8).map_err(|e| err(&e))
}

/// An RGB image `k` times the size (ow, oh) averaged over each k × k block.
fn downsample(buf: &[u8], ow: u32, oh: u32, k: u32) -> Vec<u8> {
    let w = ow * k;
    let mut out = vec![0u8; (ow * oh * 3) as usize];
    for y in 0..oh {
        for x in 0..ow {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..k {
                    for dx in 0..k {
                        let (sx, sy) = (x * k + dx, y * k + dy);
                        sum += u32::from(buf[((sy * w + sx) * 3 + c) as usize]);
                    }
                }
                out[((y * ow + x) * 3 + c) as usize] = (sum / (k * k)) as u8;
            }
        }
    }
    out
}

/// Writes a line figure of one or more panels side by side (PNG at `path`, SVG beside it).
pub fn line_panels(path: &Path, x_label: &str, y_label: &str, panels: &[Panel]) -> Result<()> {
    let size = (990 * panels.len().max(1) as u32, 560);
    render(
        path,
        size,
        |root, s| draw_panels(root, s, x_label, y_label, panels, path),
        |root, s| draw_panels(root, s, x_label, y_label, panels, path),
    )
}

/// Writes a one-panel line figure (PNG at `path`, SVG beside it).
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    line_panels(
        path,
        x_label,
        y_label,
        &[Panel {
            title: title.to_string(),
            series,
        }],
    )
}

fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    x_label: &str,
    y_label: &str,
    panels: &[Panel],
    path: &Path,
) -> Result<()> {
    let px = |v: f64| (v * s).round() as u32;
    for (area, panel) in root
        .split_evenly((1, panels.len().max(1)))
        .iter()
        .zip(panels)
    {
        // the legend column as wide as its longest label (the text from px(36) on), at least
        // 230 px, at most half the panel
        let (w, _) = area.dim_in_pixel();
        let style = ("sans-serif", 14.0 * s).into_text_style(area);
        let widest = (panel.series.iter())
            .filter_map(|ser| area.estimate_text_size(&ser.label, &style).ok())
            .map(|(tw, _)| tw + px(44.0))
            .max()
            .unwrap_or(0);
        let column = widest.clamp(px(230.0), w / 2);
        let (plot, legend) = area.split_horizontally(w - column);
        draw_panel(&plot, &legend, s, x_label, y_label, panel, path)?;
    }
    Ok(())
}

/// One panel and its legend (the distinct labels in drawing order) in the column beside it.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    legend: &DrawingArea<DB, Shift>,
    s: f64,
    x_label: &str,
    y_label: &str,
    panel: &Panel,
    path: &Path,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    let px = |v: f64| (v * s).round() as u32;
    let font = |v: f64| ("sans-serif", v * s);
    let mut entries: Vec<(String, RGBColor, bool, bool, Marker)> = Vec::new();
    let pts = panel.series.iter().flat_map(|s| s.points.iter());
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
    let (ylo, yhi) = (y0 - pad, y1 + pad);
    let (xspan, yspan) = (x1 - x0, yhi - ylo);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, font(18.0))
        .margin(px(12.0))
        .x_label_area_size(px(48.0))
        .y_label_area_size(px(72.0))
        .build_cartesian_2d(x0..x1, ylo..yhi)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|v| tick(*v, xspan))
        .y_label_formatter(&|v| tick(*v, yspan))
        .label_style(font(15.0))
        .axis_desc_style(font(16.0))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(|e| err(&e))?;
    let order = (0..panel.series.len())
        .filter(|&k| !panel.series[k].bold)
        .chain((0..panel.series.len()).filter(|&k| panel.series[k].bold));
    for k in order {
        let ser = &panel.series[k];
        let index = ser.colour.unwrap_or(k);
        let (c, m) = (colour(index), marker(index));
        let width = px(if ser.bold { 3.5 } else { 1.8 });
        let style = ShapeStyle::from(c).stroke_width(width);
        if ser.dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    ser.points.iter().copied(),
                    px(9.0),
                    px(6.0),
                    style,
                ))
                .map_err(|e| err(&e))?;
        } else {
            chart
                .draw_series(LineSeries::new(ser.points.iter().copied(), style))
                .map_err(|e| err(&e))?;
        }
        let r = px(3.5);
        chart
            .draw_series(ser.points.iter().filter_map(|&p| circle(m, p, r, c)))
            .map_err(|e| err(&e))?;
        if !entries.iter().any(|e| e.0 == ser.label) {
            entries.push((ser.label.clone(), c, ser.bold, ser.dashed, m));
        }
    }
    let (x0, mut y) = (px(4.0) as i32, px(60.0) as i32);
    for (label, c, bold, dashed, m) in entries {
        if let Some(dot) = circle(m, (x0 + px(14.0) as i32, y), px(3.5), c) {
            legend.draw(&dot).map_err(|e| err(&e))?;
        }
        let style = ShapeStyle::from(c).stroke_width(px(if bold { 3.5 } else { 1.8 }));
        let pieces: &[(f64, f64)] = if dashed {
            &[(0.0, 10.0), (18.0, 28.0)]
        } else {
            &[(0.0, 28.0)]
        };
        for &(a, b) in pieces {
            legend
                .draw(&PathElement::new(
                    vec![(x0 + px(a) as i32, y), (x0 + px(b) as i32, y)],
                    style,
                ))
                .map_err(|e| err(&e))?;
        }
        legend
            .draw(&Text::new(
                label,
                (x0 + px(36.0) as i32, y - px(8.0) as i32),
                font(14.0),
            ))
            .map_err(|e| err(&e))?;
        y += px(24.0) as i32;
    }
    Ok(())
}

/// One panel of a heat map: `values[iy * xs.len() + ix]` at (xs[ix], ys[iy]); NaN is "no value".
pub struct HeatPanel {
    pub title: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub values: Vec<f64>,
}

/// Colour of a relative error on the viridis map over decades: 1e-4 and below dark purple,
/// 1 and above yellow; grey where there is no value.
fn error_colour(e: f64) -> RGBColor {
    if !e.is_finite() {
        return RGBColor(200, 200, 200);
    }
    let t = ((e.max(1e-300).log10() + 4.0) / 4.0).clamp(0.0, 1.0);
    ViridisRGB::get_color_normalized(t, 0.0, 1.0)
}

/// Writes heat-map panels side by side (cells by grid index, labelled with the grid values),
/// relative errors on the viridis map from 1e-4 to 1 with a colour bar of decades (PNG at
/// `path`, SVG beside it).
pub fn heat_maps(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    panels: &[HeatPanel],
) -> Result<()> {
    let size = (420 * panels.len().max(1) as u32 + 110, 480);
    render(
        path,
        size,
        |root, s| draw_heat(root, s, title, x_label, y_label, panels, path),
        |root, s| draw_heat(root, s, title, x_label, y_label, panels, path),
    )
}

fn draw_heat<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    title: &str,
    x_label: &str,
    y_label: &str,
    panels: &[HeatPanel],
    path: &Path,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    let px = |v: f64| (v * s).round() as u32;
    let font = |v: f64| ("sans-serif", v * s);
    let root = root
        .titled(&format!("{title}: relative error of F*"), font(18.0))
        .map_err(|e| err(&e))?;
    let (w, _) = root.dim_in_pixel();
    let (maps, bar) = root.split_horizontally(w - px(110.0));
    for (area, p) in maps
        .split_evenly((1, panels.len().max(1)))
        .iter()
        .zip(panels)
    {
        let (nx, ny) = (p.xs.len(), p.ys.len());
        let (xs, ys) = (p.xs.clone(), p.ys.clone());
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, font(16.0))
            .margin(px(10.0))
            .x_label_area_size(px(42.0))
            .y_label_area_size(px(52.0))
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
            .y_label_formatter(&|y| ys.get(*y as usize).map_or(String::new(), |v| tick(*v, 1.0)))
            .label_style(font(12.0))
            .draw()
            .map_err(|e| err(&e))?;
        chart
            .draw_series(
                (0..ny)
                    .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
                    .map(|(ix, iy)| {
                        Rectangle::new(
                            [(ix as f64, iy as f64), (ix as f64 + 1.0, iy as f64 + 1.0)],
                            error_colour(p.values[iy * nx + ix]).filled(),
                        )
                    }),
            )
            .map_err(|e| err(&e))?;
    }
    // the colour bar: decades from 1e-4 to 1
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(px(56.0))
        .margin_bottom(px(52.0))
        .margin_right(px(10.0))
        .y_label_area_size(px(56.0))
        .caption("error", font(14.0))
        .build_cartesian_2d(0.0..1.0, -4.0..0.0)
        .map_err(|e| err(&e))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(5)
        .y_label_formatter(&|v: &f64| format!("1e{}", v.round() as i32))
        .label_style(font(12.0))
        .draw()
        .map_err(|e| err(&e))?;
    cb.draw_series((0..100).map(|k| {
        let (a, b) = (-4.0 + 0.04 * k as f64, -4.0 + 0.04 * (k + 1) as f64);
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            error_colour(10f64.powf(0.5 * (a + b))).filled(),
        )
    }))
    .map_err(|e| err(&e))?;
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

/// Writes a log-log scatter plot of labelled points, with the marked ones joined in order of
/// x (a front) (PNG at `path`, SVG beside it).
pub fn log_scatter(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[Labelled],
) -> Result<()> {
    render(
        path,
        (1000, 700),
        |root, s| draw_scatter(root, s, title, x_label, y_label, points, path),
        |root, s| draw_scatter(root, s, title, x_label, y_label, points, path),
    )
}

fn draw_scatter<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: f64,
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[Labelled],
    path: &Path,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    let px = |v: f64| (v * s).round() as u32;
    let font = |v: f64| ("sans-serif", v * s);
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
    let mut chart = ChartBuilder::on(root)
        .caption(title, font(20.0))
        .margin(px(20.0))
        .x_label_area_size(px(50.0))
        .y_label_area_size(px(80.0))
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|v| format!("{v:.0e}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(font(15.0))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    let mut front: Vec<(f64, f64)> = ok.iter().filter(|p| p.marked).map(|p| (p.x, p.y)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    let front_colour = colour(4);
    chart
        .draw_series(LineSeries::new(front, front_colour.stroke_width(px(2.0))))
        .map_err(|e| err(&e))?
        .label("Pareto front (no model both cheaper and more accurate)")
        .legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], front_colour.stroke_width(2))
        });
    for p in &ok {
        let style = if p.marked {
            front_colour.filled()
        } else {
            colour(5).stroke_width(px(2.0))
        };
        chart
            .draw_series(std::iter::once(Circle::new((p.x, p.y), px(6.0), style)))
            .map_err(|e| err(&e))?;
        chart
            .draw_series(std::iter::once(Text::new(
                p.label.clone(),
                (p.x * 1.12, p.y),
                font(13.0),
            )))
            .map_err(|e| err(&e))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(font(15.0))
        .draw()
        .map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{colour, downsample, marker, render, tick, Marker};
    use plotters::prelude::*;

    /// The averaging conserves the ink of every block (to the truncation of one level), so a
    /// block half black, half white comes out mid-grey: the PNG is the 3× drawing, smoothed.
    #[test]
    fn downsampling_averages_each_block() {
        // 2 × 1 output from a 6 × 3 source: the left block all black, the right one with 4
        // of its 9 pixels black
        let mut buf = vec![255u8; 6 * 3 * 3];
        for y in 0..3 {
            for x in 0..3 {
                buf[(y * 6 + x) * 3..(y * 6 + x) * 3 + 3].fill(0);
            }
        }
        for (x, y) in [(3, 0), (4, 0), (3, 1), (4, 1)] {
            buf[(y * 6 + x) * 3..(y * 6 + x) * 3 + 3].fill(0);
        }
        let out = downsample(&buf, 2, 1, 3);
        assert_eq!(&out[..3], &[0, 0, 0]);
        assert_eq!(&out[3..], &[(255 * 5 / 9) as u8; 3]);
    }

    /// Every figure comes as PNG and SVG from one drawing.
    #[test]
    fn figures_are_written_as_png_and_svg() {
        let dir = std::env::temp_dir().join(format!("meniscus-aa-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let png = dir.join("line.png");
        let line = |s: f64| {
            PathElement::new(
                vec![(0, 0), ((60.0 * s) as i32, (40.0 * s) as i32)],
                BLACK.stroke_width((3.0 * s) as u32),
            )
        };
        render(
            &png,
            (60, 40),
            |root, s| root.draw(&line(s)).map_err(|e| anyhow::anyhow!("{e}")),
            |root, s| root.draw(&line(s)).map_err(|e| anyhow::anyhow!("{e}")),
        )
        .unwrap();
        let img = image::open(&png).unwrap().to_luma8();
        assert_eq!(img.dimensions(), (60, 40));
        assert!(img.pixels().any(|p| p.0[0] < 50), "the line is drawn");
        let svg = std::fs::read_to_string(png.with_extension("svg")).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("<polyline"),
            "{svg}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    /// Three passes of the palette's seven colours, each with its own marker, give 21 curves
    /// that differ in colour or marker; the 22nd repeats the first.
    #[test]
    fn twenty_one_curves_differ_in_colour_or_marker() {
        let looks: Vec<(RGBColor, Marker)> = (0..22).map(|k| (colour(k), marker(k))).collect();
        for a in 0..21 {
            for b in 0..a {
                assert_ne!(looks[a], looks[b], "curves {b} and {a}");
            }
        }
        assert_eq!(looks[21], looks[0]);
        assert_eq!(marker(6), Marker::None);
        assert_eq!(marker(7), Marker::Hollow);
    }

    #[test]
    fn ticks_have_no_negative_zero_or_float_noise() {
        assert_eq!(tick(-0.0, 1.0), "0");
        assert_eq!(tick(-1e-17, 1.0), "0");
        assert_eq!(tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick(-0.25, 1.0), "-0.25");
        assert_eq!(tick(2.0, 1.0), "2");
    }
}
