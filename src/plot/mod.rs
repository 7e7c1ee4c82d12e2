//! Plotting: the report's curve plots (SVG via plotters) and their CSV.
//!
//! One look for every figure:
//! * 720 × 480 px, drawn at [`SCALE`]× that resolution inside a
//!   `viewBox`, so curves are smooth and markers sit at quarter-pixel
//!   positions (plotters' SVG backend rounds to whole backend pixels);
//! * series differ by colour (Okabe–Ito, colour-blind safe, without its
//!   yellow: [`PALETTE`]), by marker shape and by dash pattern;
//! * markers are hollow and error bars are drawn over them with caps
//!   wider than the marker, so even short bars stay visible;
//! * log axes are true log scales (decade ticks, labels in data units);
//! * linear axes end on a tick ([`nice_range`]), so the last tick is shown;
//! * the legend sits below the axes, never over the data;
//! * the title shrinks to fit the width instead of being clipped.
//!
//! [`field`] draws the 2-D hydrostatic states (`validate hydro field`);
//! the Ω–f phase diagram ([`crate::sweep::phase`]) uses this module's
//! title, legend, marker and scale helpers; [`disk_picture`] draws MD
//! snapshots to scale.
pub mod disk_picture;
pub mod field;

use crate::harness::HarnessError;
use crate::harness::scene::Plot;
use plotters::coord::Shift;
use plotters::coord::combinators::IntoLogRange;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;
use std::path::Path;

/// Nominal size of a figure in px.
pub const SIZE: (u32, u32) = (720, 480);

/// Drawing resolution per nominal px.
pub const SCALE: u32 = 4;

/// Okabe & Ito (2008) colour-blind-safe palette, yellow left out (it
/// vanishes on white): blue, vermillion, bluish green, reddish purple,
/// sky blue, orange, black.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x00, 0x00, 0x00),
];

/// Marker shapes, in the order series get them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Hollow circle.
    Circle,
    /// Hollow square.
    Square,
    /// Hollow triangle, point up.
    Triangle,
    /// Hollow diamond.
    Diamond,
    /// Diagonal cross.
    Cross,
}

/// Dash patterns, in the order line series get them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    /// Solid.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Short dashes.
    Short,
}

/// The look of series `k`: colour, marker, dash.
pub fn look(k: usize) -> (RGBColor, Marker, Dash) {
    const M: [Marker; 5] = [
        Marker::Circle,
        Marker::Square,
        Marker::Triangle,
        Marker::Diamond,
        Marker::Cross,
    ];
    const D: [Dash; 4] = [Dash::Solid, Dash::Dashed, Dash::Dotted, Dash::Short];
    (PALETTE[k % PALETTE.len()], M[k % M.len()], D[k % D.len()])
}

/// Nominal px → drawing units.
pub fn px(v: f64) -> i32 {
    (v * SCALE as f64).round() as i32
}

/// A step of 1, 2 or 5 × 10^k giving about `n` intervals over `span`.
pub fn nice_step(span: f64, n: f64) -> f64 {
    let raw = (span / n).abs().max(f64::MIN_POSITIVE);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// `[lo, hi]` widened to whole multiples of a nice step (about 6 ticks),
/// so that both ends carry a tick; a zero-width range is opened around
/// its value.
pub fn nice_range(lo: f64, hi: f64) -> (f64, f64, f64) {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        let d = 0.5 * lo.abs().max(1.0);
        (lo - d, hi + d)
    };
    let step = nice_step(hi - lo, 6.0);
    // Round to the step's multiples (the ±1e-9 keeps an end that is
    // already a multiple, up to round-off, where it is).
    let a = (lo / step + 1e-9).floor() * step;
    let b = (hi / step - 1e-9).ceil() * step;
    (a, b, step)
}

/// Decades enclosing `[lo, hi]` (both > 0).
pub fn decade_range(lo: f64, hi: f64) -> (f64, f64) {
    let a = 10f64.powf((lo.log10() + 1e-9).floor());
    let mut b = 10f64.powf((hi.log10() - 1e-9).ceil());
    if b <= a {
        b = a * 10.0;
    }
    (a, b)
}

/// A tick label: plain decimals for moderate numbers, `1e-5` otherwise,
/// no trailing zeros.
pub fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let e = a.log10().floor();
        let m = v / 10f64.powf(e);
        if (m.abs() - 1.0).abs() < 1e-9 {
            return format!("{}1e{}", if v < 0.0 { "-" } else { "" }, e as i32);
        }
        return format!("{m:.2}e{}", e as i32)
            .replace(".00e", "e")
            .replace("0e", "e");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// One plotted point: (x, y, optional error-bar ends).
type Point = (f64, f64, Option<(f64, f64)>);

/// The plottable points of each series: finite, and > 0 on a log axis.
fn points(plot: &Plot) -> Vec<Vec<Point>> {
    let ok = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
    plot.series
        .iter()
        .map(|s| {
            s.x.iter()
                .zip(&s.y)
                .enumerate()
                .filter(|(_, (x, y))| ok(**x, plot.log_x) && ok(**y, plot.log_y))
                .map(|(i, (&x, &y))| {
                    let bar = s
                        .err
                        .as_ref()
                        .map(|e| e[i])
                        .filter(|e| e.is_finite() && *e > 0.0)
                        .map(|e| (y - e, y + e));
                    (x, y, bar)
                })
                .collect()
        })
        .collect()
}

/// Draw a marker of `kind` centred at backend point `c`, radius `r`
/// (drawing units), outlined or filled by `style`.
pub fn marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    kind: Marker,
    c: (i32, i32),
    r: i32,
    style: ShapeStyle,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (x, y) = c;
    match kind {
        Marker::Circle => area.draw(&Circle::new(c, r, style)).map_err(e),
        Marker::Square => {
            // A closed path, not plotters' Rectangle: its SVG rect
            // ignores the stroke width.
            let q = (r as f64 * 0.85).round() as i32;
            if style.filled {
                return area
                    .draw(&Rectangle::new([(x - q, y - q), (x + q, y + q)], style))
                    .map_err(e);
            }
            area.draw(&PathElement::new(
                vec![
                    (x - q, y - q),
                    (x + q, y - q),
                    (x + q, y + q),
                    (x - q, y + q),
                    (x - q, y - q),
                ],
                style,
            ))
            .map_err(e)
        }
        Marker::Triangle => {
            let h = (r as f64 * 1.1).round() as i32;
            let w = (r as f64 * 0.95).round() as i32;
            area.draw(&PathElement::new(
                vec![
                    (x, y - h),
                    (x + w, y + h * 2 / 3),
                    (x - w, y + h * 2 / 3),
                    (x, y - h),
                ],
                style,
            ))
            .map_err(e)
        }
        Marker::Diamond => {
            let d = (r as f64 * 1.15).round() as i32;
            area.draw(&PathElement::new(
                vec![(x, y - d), (x + d, y), (x, y + d), (x - d, y), (x, y - d)],
                style,
            ))
            .map_err(e)
        }
        Marker::Cross => {
            area.draw(&PathElement::new(
                vec![(x - r, y - r), (x + r, y + r)],
                style,
            ))
            .map_err(e)?;
            area.draw(&PathElement::new(
                vec![(x - r, y + r), (x + r, y - r)],
                style,
            ))
            .map_err(e)
        }
    }
}

/// Dash and gap lengths (drawing units) of a pattern.
pub fn dash_lengths(d: Dash) -> Option<(i32, i32)> {
    match d {
        Dash::Solid => None,
        Dash::Dashed => Some((px(7.0), px(4.0))),
        Dash::Dotted => Some((px(1.5), px(2.5))),
        Dash::Short => Some((px(3.5), px(2.5))),
    }
}

/// A legend entry's width in nominal px (sample + label).
fn entry_width(label: &str) -> f64 {
    // The naive font estimate of plotters without a font backend:
    // 0.7 em per character, em = size / 1.24².
    34.0 + 12.0 / 1.24 / 1.24 * 0.7 * label.chars().count() as f64 + 14.0
}

/// Legend rows (entry indices) packed left to right within `width` px.
fn legend_rows(labels: &[&str], width: f64) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = width;
    for (k, l) in labels.iter().enumerate() {
        let w = entry_width(l);
        if used + w > width && !rows.last().is_some_and(Vec::is_empty) {
            rows.push(Vec::new());
            used = 0.0;
        }
        rows.last_mut().expect("a row").push(k);
        used += w;
    }
    rows
}

/// Render `plot` as SVG text (see the module doc).
///
/// # Errors
/// The backend's message when drawing fails.
pub fn render_svg(plot: &Plot) -> Result<String, String> {
    let data = points(plot);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y, b) in data.iter().flatten() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        let (lo, hi) = b.unwrap_or((y, y));
        let lo = if plot.log_y && lo <= 0.0 { y } else { lo };
        y0 = y0.min(y.min(lo));
        y1 = y1.max(y.max(hi));
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (1.0, 10.0, 1.0, 10.0);
    }
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (SIZE.0 * SCALE, SIZE.1 * SCALE)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let xs = if plot.log_x {
            Axis::Log(decade_range(x0, x1))
        } else {
            let (a, b, _) = nice_range(x0, x1);
            Axis::Lin(a, b)
        };
        let ys = if plot.log_y {
            Axis::Log(decade_range(y0, y1))
        } else {
            let (a, b, _) = nice_range(y0, y1);
            Axis::Lin(a, b)
        };
        match (xs, ys) {
            (Axis::Lin(a, b), Axis::Lin(c, d)) => draw(&root, plot, &data, a..b, c..d)?,
            (Axis::Lin(a, b), Axis::Log((c, d))) => {
                draw(&root, plot, &data, a..b, (c..d).log_scale())?
            }
            (Axis::Log((a, b)), Axis::Lin(c, d)) => {
                draw(&root, plot, &data, (a..b).log_scale(), c..d)?
            }
            (Axis::Log((a, b)), Axis::Log((c, d))) => {
                draw(&root, plot, &data, (a..b).log_scale(), (c..d).log_scale())?
            }
        }
        root.present().map_err(|e| e.to_string())?;
    }
    // The drawing is SCALE× the nominal size; the viewBox keeps it, the
    // width and height make it 720 × 480 on screen.
    Ok(shown_at(svg, SIZE))
}

/// The title's font size: 18 px, shrunk (to 10 px at least) until the
/// naive width estimate fits `width` − 24 px.
pub fn title_size(title: &str, width: f64) -> f64 {
    let est = |s: f64| s / 1.24 / 1.24 * 0.7 * title.chars().count() as f64;
    let mut size = 18.0;
    while size > 10.0 && est(size) > width - 24.0 {
        size -= 0.5;
    }
    size
}

/// The chart builder of every figure: the margins (8, 22, 4 px left,
/// right, top) and the label areas (42 px under, 66 px left of the axes).
pub fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin_left(px(8.0))
        .margin_right(px(22.0))
        .margin_top(px(4.0))
        .x_label_area_size(px(42.0))
        .y_label_area_size(px(66.0));
    b
}

/// The grid of every figure: 12/13 pt tick and axis labels, light grey
/// major and minor lines, black axes, 4 px tick marks.
pub fn grid_style<'m, 'a, 'b, X, Y, DB>(
    mesh: &'m mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>,
) -> &'m mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>
where
    X: Ranged,
    Y: Ranged,
    DB: DrawingBackend,
{
    mesh.label_style(("sans-serif", 12.0 * SCALE as f64))
        .axis_desc_style(("sans-serif", 13.0 * SCALE as f64))
        .bold_line_style(RGBColor(0xdd, 0xdd, 0xdd).stroke_width(px(1.0) as u32))
        .light_line_style(RGBColor(0xf2, 0xf2, 0xf2).stroke_width(px(0.5) as u32))
        .axis_style(BLACK.stroke_width(px(1.0) as u32))
        .set_all_tick_mark_size(px(4.0))
}

/// Draw `title` centred in the band `area` of height `h` px.
///
/// # Errors
/// The backend's message.
pub fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: f64,
    h: f64,
) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    area.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, px(h / 2.0 + 2.0)),
        ("sans-serif", size * SCALE as f64)
            .into_font()
            .color(&BLACK)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            )),
    ))
    .map_err(|e| e.to_string())
}

/// One legend entry: a line sample (with its dash) and/or a marker
/// (`true`: filled), then the label.
#[derive(Debug, Clone)]
pub struct LegendEntry {
    /// The text.
    pub label: String,
    /// The colour.
    pub colour: RGBColor,
    /// Marker and whether it is filled.
    pub marker: Option<(Marker, bool)>,
    /// Line sample and its dash.
    pub dash: Option<Dash>,
    /// Line width, nominal px.
    pub width: f64,
}

/// Height in px of a legend of `rows` rows.
pub fn legend_height(rows: &[Vec<usize>]) -> f64 {
    if rows.is_empty() || rows.iter().all(Vec::is_empty) {
        0.0
    } else {
        8.0 + 18.0 * rows.len() as f64
    }
}

/// Legend rows for `entries` within `width` px ([`legend_rows`]).
pub fn legend_layout(entries: &[LegendEntry], width: f64) -> Vec<Vec<usize>> {
    let labels: Vec<&str> = entries.iter().map(|e| e.label.as_str()).collect();
    legend_rows(&labels, width)
}

/// Draw the legend `entries` in `rows` into `area` (a band below the axes).
///
/// # Errors
/// The backend's message.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    rows: &[Vec<usize>],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut y = px(12.0);
    for row in rows {
        let mut x = px(72.0);
        for &k in row {
            let en = &entries[k];
            let st = en.colour.stroke_width(px(en.width) as u32);
            if let Some(dash) = en.dash {
                let (a, b) = (x, x + px(26.0));
                match dash_lengths(dash) {
                    None => area
                        .draw(&PathElement::new(vec![(a, y), (b, y)], st))
                        .map_err(err)?,
                    Some((on, off)) => {
                        let mut p = a;
                        while p < b {
                            let q = (p + on).min(b);
                            area.draw(&PathElement::new(vec![(p, y), (q, y)], st))
                                .map_err(err)?;
                            p = q + off;
                        }
                    }
                }
            }
            if let Some((mk, filled)) = en.marker {
                let style = if filled {
                    en.colour.filled()
                } else {
                    en.colour.stroke_width(px(1.6) as u32)
                };
                marker(area, mk, (x + px(13.0), y), px(3.5), style)?;
            }
            area.draw(&Text::new(
                en.label.clone(),
                (x + px(32.0), y),
                ("sans-serif", 12.0 * SCALE as f64)
                    .into_font()
                    .color(&BLACK)
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Left,
                        plotters::style::text_anchor::VPos::Center,
                    )),
            ))
            .map_err(err)?;
            x += px(entry_width(&en.label));
        }
        y += px(18.0);
    }
    Ok(())
}

/// The SVG text of a drawing made at [`SCALE`]× `size`, shown at `size`
/// (the viewBox keeps the drawing's units).
pub fn shown_at(svg: String, size: (u32, u32)) -> String {
    let (w, h) = (size.0 * SCALE, size.1 * SCALE);
    svg.replacen(
        &format!("width=\"{w}\" height=\"{h}\""),
        &format!("width=\"{}\" height=\"{}\"", size.0, size.1),
        1,
    )
}

enum Axis {
    Lin(f64, f64),
    Log((f64, f64)),
}

fn draw<XS, YS>(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    plot: &Plot,
    data: &[Vec<Point>],
    xs: XS,
    ys: YS,
) -> Result<(), String>
where
    XS: AsRangedCoord<Value = f64>,
    YS: AsRangedCoord<Value = f64>,
    XS::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    YS::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let width = SIZE.0 as f64;
    let size = title_size(&plot.title, width);
    let title_h = 34.0;
    let labels: Vec<&str> = plot.series.iter().map(|s| s.label.as_str()).collect();
    let rows = legend_rows(&labels, width - 80.0);
    let legend_h = legend_height(&rows);
    let (top, rest) = root.split_vertically(px(title_h));
    let chart_h = SIZE.1 as f64 - title_h - legend_h;
    let (chart_area, legend_area) = rest.split_vertically(px(chart_h));
    draw_title(&top, &plot.title, size, title_h)?;
    let mut chart = chart_builder(&chart_area)
        .build_cartesian_2d(xs, ys)
        .map_err(|e| err(&e))?;
    let fmt = |v: &f64| tick_label(*v);
    grid_style(&mut chart.configure_mesh())
        .x_desc(plot.x_label.clone())
        .y_desc(plot.y_label.clone())
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .x_labels(8)
        .y_labels(8)
        .draw()
        .map_err(|e| err(&e))?;
    let line_w = px(2.0) as u32;
    let r = px(3.5);
    let cap = px(4.0);
    for (k, (s, d)) in plot.series.iter().zip(data).enumerate() {
        let (colour, mk, dash) = look(k);
        let line = colour.stroke_width(line_w);
        if s.points {
            // Hollow markers, then the error bars over them.
            for &(x, y, _) in d {
                let c = chart.backend_coord(&(x, y));
                marker(root, mk, c, r, colour.stroke_width(px(1.6) as u32))?;
            }
            for &(x, y, b) in d {
                let Some((lo, hi)) = b else { continue };
                let lo = if lo > 0.0 || !plot.log_y { lo } else { y };
                let (cx, ylo) = chart.backend_coord(&(x, lo));
                let (_, yhi) = chart.backend_coord(&(x, hi));
                let st = colour.stroke_width(px(1.3) as u32);
                root.draw(&PathElement::new(vec![(cx, ylo), (cx, yhi)], st))
                    .map_err(|e| err(&e))?;
                for yy in [ylo, yhi] {
                    root.draw(&PathElement::new(vec![(cx - cap, yy), (cx + cap, yy)], st))
                        .map_err(|e| err(&e))?;
                }
            }
        } else {
            let pts: Vec<(f64, f64)> = d.iter().map(|&(x, y, _)| (x, y)).collect();
            match dash_lengths(dash) {
                None => {
                    chart
                        .draw_series(LineSeries::new(pts, line))
                        .map_err(|e| err(&e))?;
                }
                Some((on, off)) => {
                    chart
                        .draw_series(DashedLineSeries::new(pts, on, off, line))
                        .map_err(|e| err(&e))?;
                }
            }
        }
    }
    // The legend, below the axes.
    let entries: Vec<LegendEntry> = plot
        .series
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let (colour, mk, dash) = look(k);
            LegendEntry {
                label: s.label.clone(),
                colour,
                marker: s.points.then_some((mk, false)),
                dash: (!s.points).then_some(dash),
                width: 2.0,
            }
        })
        .collect();
    draw_legend(&legend_area, &entries, &rows)?;
    Ok(())
}

/// Write `plot` as an SVG file at `path` ([`render_svg`]). Non-finite
/// values, and non-positive values on a log axis, are left out.
///
/// # Errors
/// `Plot` when the backend fails, `Io` when the file cannot be written.
pub fn write_svg(plot: &Plot, path: &Path) -> Result<(), HarnessError> {
    let svg = render_svg(plot).map_err(|message| HarnessError::Plot {
        path: path.display().to_string(),
        message,
    })?;
    crate::io::write_atomic(path, svg.as_bytes()).map_err(|e| HarnessError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::scene::Series;

    fn plot(log: bool) -> Plot {
        Plot {
            name: "t".into(),
            title: "a title that is rather long and would not fit at eighteen points in seven hundred and twenty pixels".into(),
            x_label: "r / R_int".into(),
            y_label: "n / n_c".into(),
            log_x: log,
            log_y: log,
            series: vec![
                Series {
                    label: "MD".into(),
                    x: vec![1.0, 2.0, 3.0],
                    y: vec![0.1, 0.2, 0.35],
                    err: Some(vec![0.01, 0.001, 0.02]),
                    points: true,
                },
                Series {
                    label: "hydro".into(),
                    x: vec![1.0, 1.5, 2.0, 2.5, 3.0],
                    y: vec![0.1, 0.15, 0.2, 0.27, 0.33],
                    err: None,
                    points: false,
                },
                Series {
                    label: "other".into(),
                    x: vec![1.0, 3.0],
                    y: vec![0.12, 0.3],
                    err: None,
                    points: false,
                },
            ],
        }
    }

    #[test]
    fn svg_is_720_by_480_drawn_at_the_scale_and_deterministic() {
        let s = render_svg(&plot(false)).unwrap();
        assert!(
            s.contains("width=\"720\" height=\"480\" viewBox=\"0 0 2880 1920\""),
            "{}",
            &s[..200]
        );
        assert_eq!(s, render_svg(&plot(false)).unwrap());
        // No yellow, and the series colours are the palette's.
        assert!(!s.to_ascii_uppercase().contains("#F0E442"));
        assert!(s.contains("#0072B2") && s.contains("#D55E00"));
        // The second line series is dashed: many short paths of its colour.
        assert!(s.matches("#009E73").count() > 5);
    }

    #[test]
    fn log_axes_are_log_scales_with_decade_labels() {
        let s = render_svg(&plot(true)).unwrap();
        // Text contents are on their own lines in plotters' SVG.
        let texts: Vec<&str> = s.lines().map(str::trim).collect();
        assert!(
            texts.contains(&"0.1") && texts.contains(&"1"),
            "decade labels in data units"
        );
        assert!(!s.contains("log10"));
    }

    #[test]
    fn ranges_end_on_ticks() {
        assert_eq!(nice_range(23.0, 43.0), (20.0, 45.0, 5.0));
        assert_eq!(nice_range(1.0, 2.0).1, 2.0);
        assert_eq!(decade_range(0.02, 0.3), (0.01, 1.0));
        assert_eq!(tick_label(1e-10), "1e-10");
        assert_eq!(tick_label(2.5e-7), "2.5e-7");
        assert_eq!(tick_label(0.25), "0.25");
        assert_eq!(tick_label(40.0), "40");
    }

    #[test]
    fn legend_rows_wrap() {
        let rows = legend_rows(&["a", "b", "c"], 10_000.0);
        assert_eq!(rows, vec![vec![0, 1, 2]]);
        let rows = legend_rows(&["aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"; 4], 600.0);
        assert!(rows.len() >= 2);
    }
}
