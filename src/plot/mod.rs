//! Plotting: the report's curve plots (SVG via plotters) and their CSV.
//!
//! One look for every figure:
//! * 720 px wide, axes 440 px high plus the title and legend bands, drawn at [`SCALE`]× that resolution inside a
//!   `viewBox`, so curves are smooth and markers sit at quarter-pixel
//!   positions (plotters' SVG backend rounds to whole backend pixels);
//! * text sized for print at one journal column ([`PRINT_WIDTH_CM`] =
//!   8.5 cm): no text below [`MIN_TEXT_PT`] = 7 pt there ([`pt_px`]);
//! * series differ by colour ([`PALETTE`]: Okabe–Ito without its yellow,
//!   plus two of Tol's), and also in greyscale: by marker shape and
//!   filling, and by dash pattern ([`look`]);
//! * markers are hollow; error bars are drawn where they reach beyond the
//!   marker, and a note under the legend says so where some do not;
//! * axis ranges are fitted to the data ([`fitted_range`],
//!   [`fitted_log_range`]); log axes are true log scales with labels in
//!   data units; a tick within round-off of 0 reads `0`;
//! * the title is set above the axes, wrapped onto more lines rather than
//!   shrunk; the legend sits below the axes, never over the data.
//!
//! [`field`] draws the 2-D hydrostatic states (`validate hydro field`);
//! the Ω–f phase diagram ([`crate::sweep::phase`]) uses this module's
//! title, legend, marker and scale helpers; [`disk_picture`] draws MD
//! snapshots to scale.
pub mod disk_picture;
pub mod field;
pub mod png;

use crate::harness::HarnessError;
use crate::harness::scene::Plot;
use plotters::coord::Shift;
use plotters::coord::combinators::IntoLogRange;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Nominal width of a figure in px, and its height with a one-line title
/// and a one-row legend; a figure grows below [`CHART_H`] with its title
/// and legend (the axes keep their size).
pub const SIZE: (u32, u32) = (720, 520);

/// Height of the axes band (tick labels and axis labels included), px.
pub const CHART_H: f64 = 440.0;

/// The height of a figure whose title and legend bands take `title_h`
/// and `legend_h` px: the axes band [`CHART_H`] between them.
pub fn figure_height(title_h: f64, legend_h: f64) -> u32 {
    (title_h + CHART_H + legend_h).ceil() as u32
}

/// Print width the figures are laid out for: one journal column, cm.
pub const PRINT_WIDTH_CM: f64 = 8.5;

/// Smallest text at [`PRINT_WIDTH_CM`], pt (the referee's rule).
pub const MIN_TEXT_PT: f64 = 7.0;

/// Tick labels and the legend, pt at print width.
pub const TICK_PT: f64 = 7.0;
/// Axis labels, pt at print width.
pub const LABEL_PT: f64 = 8.0;
/// The title, pt at print width.
pub const TITLE_PT: f64 = 8.5;

/// Nominal px of `pt` points on a figure `width` px wide printed
/// [`PRINT_WIDTH_CM`] wide (1 pt = 2.54/72 cm).
pub fn pt_px(pt: f64, width: f64) -> f64 {
    pt * 2.54 / 72.0 / PRINT_WIDTH_CM * width
}

/// The font size to hand plotters for text `size` nominal px tall (its
/// SVG backend writes `font-size` = whole part of the given size / 1.24,
/// hence the rounding up).
pub fn font(size: f64) -> f64 {
    (size * 1.24 * SCALE as f64).ceil()
}

/// Tick and legend text on a [`SIZE`] figure, nominal px.
pub fn tick_px() -> f64 {
    pt_px(TICK_PT, SIZE.0 as f64)
}

/// Axis-label text on a [`SIZE`] figure, nominal px.
pub fn label_px() -> f64 {
    pt_px(LABEL_PT, SIZE.0 as f64)
}

/// Width estimate of `text` at `size` px (sans-serif, DejaVu or
/// Helvetica, averages about 0.55 em per character of mixed text).
pub fn text_width(text: &str, size: f64) -> f64 {
    0.55 * size * text.chars().count() as f64
}

/// Drawing resolution per nominal px.
pub const SCALE: u32 = 4;

/// Okabe & Ito (2008) colour-blind-safe palette, yellow left out (it
/// vanishes on white): blue, vermillion, bluish green, reddish purple,
/// sky blue, orange, black; then Tol's (2021) wine and grey, so that nine
/// series get nine colours.
pub const PALETTE: [RGBColor; 9] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x00, 0x00, 0x00),
    RGBColor(0x88, 0x22, 0x55),
    RGBColor(0x88, 0x88, 0x88),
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
    /// Upright plus.
    Plus,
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
    /// Dash, dot.
    DashDot,
    /// Long dash, two dots.
    DashDotDot,
    /// Long dash, short dash.
    LongShort,
}

/// The line styles in the order line series get them: seven, each told
/// apart without colour.
pub const DASHES: [Dash; 7] = [
    Dash::Solid,
    Dash::Dashed,
    Dash::Dotted,
    Dash::DashDot,
    Dash::Short,
    Dash::DashDotDot,
    Dash::LongShort,
];

/// The look of series `k`: colour, marker (and whether it is filled),
/// dash. Markers: circle, square, triangle, diamond, cross hollow, then
/// the four filled and a plus, so ten point series differ in greyscale;
/// lines: the seven [`DASHES`].
pub fn look(k: usize) -> (RGBColor, (Marker, bool), Dash) {
    const M: [(Marker, bool); 10] = [
        (Marker::Circle, false),
        (Marker::Square, false),
        (Marker::Triangle, false),
        (Marker::Diamond, false),
        (Marker::Cross, false),
        (Marker::Circle, true),
        (Marker::Square, true),
        (Marker::Triangle, true),
        (Marker::Diamond, true),
        (Marker::Plus, false),
    ];
    (
        PALETTE[k % PALETTE.len()],
        M[k % M.len()],
        DASHES[k % DASHES.len()],
    )
}

/// The look of series `s` at position `k`: [`look`]`(k)`, with the
/// colour of its palette index where it names one ([`Series::colour`]).
fn series_look(k: usize, s: &crate::harness::scene::Series) -> (RGBColor, (Marker, bool), Dash) {
    let (colour, mk, dash) = look(k);
    (
        s.colour.map_or(colour, |c| PALETTE[c % PALETTE.len()]),
        mk,
        dash,
    )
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

/// A linear axis range fitted to data in `[lo, hi]`: each end moves out
/// to the next tick of [`nice_range`] if that costs at most 6 % of the
/// span, else by a 3 % margin. A zero-width range is opened around its
/// value.
pub fn fitted_range(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        let d = 0.5 * lo.abs().max(1.0);
        (lo - d, hi + d)
    };
    let span = hi - lo;
    let (a, b, _) = nice_range(lo, hi);
    let a = if lo - a <= 0.06 * span {
        a
    } else {
        lo - 0.03 * span
    };
    let b = if b - hi <= 0.06 * span {
        b
    } else {
        hi + 0.03 * span
    };
    (a, b)
}

/// [`fitted_range`] for a plot with markers: an end that would sit
/// within 2 % of the span of a data point (a marker cut by the axis)
/// gets the 3 % margin instead.
pub fn marker_range(lo: f64, hi: f64) -> (f64, f64) {
    let (a, b) = fitted_range(lo, hi);
    if hi <= lo {
        return (a, b);
    }
    let span = hi - lo;
    let a = if lo - a < 0.02 * span {
        lo - 0.03 * span
    } else {
        a
    };
    let b = if b - hi < 0.02 * span {
        hi + 0.03 * span
    } else {
        b
    };
    (a, b)
}

/// A log axis range fitted to data in `[lo, hi]` (both > 0): as
/// [`fitted_range`] in log10, ends snapping to a decade within 0.15 of a
/// decade; the range holds at least one decade tick and spans at least
/// 0.3 decades.
pub fn fitted_log_range(lo: f64, hi: f64) -> (f64, f64) {
    let (l, h) = (lo.log10(), hi.log10());
    let (l, h) = if h - l < 0.3 {
        let m = 0.5 * (l + h);
        (m - 0.15, m + 0.15)
    } else {
        (l, h)
    };
    let pad = 0.03 * (h - l);
    let snap_lo = (l + 1e-9).floor();
    let snap_hi = (h - 1e-9).ceil();
    let mut a = if l - snap_lo <= 0.15 {
        snap_lo
    } else {
        l - pad
    };
    let mut b = if snap_hi - h <= 0.15 {
        snap_hi
    } else {
        h + pad
    };
    // At least one decade inside: else the labels would be the ends only.
    if a.ceil() > b.floor() {
        if a.ceil() - b < a - a.floor() {
            b = a.ceil();
        } else {
            a = a.floor();
        }
    }
    (10f64.powf(a), 10f64.powf(b))
}

/// A tick label: plain decimals for moderate numbers, `1e-5` otherwise,
/// no trailing zeros.
pub fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e4).contains(&a) {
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

/// The tick label of `v` on a linear axis spanning `span`: a tick within
/// round-off of 0 (|v| < 1e-9 span, e.g. plotters' `-1.11e-16`) reads `0`.
pub fn axis_tick_label(v: f64, span: f64) -> String {
    if v.abs() < 1e-9 * span.abs() {
        "0".into()
    } else {
        tick_label(v)
    }
}

/// The longest tick label (characters) a linear axis `[a, b]` or a log
/// axis (decade labels) shows: what the label area must hold.
pub fn tick_chars(a: f64, b: f64, log: bool) -> usize {
    let labels: Vec<String> = if log {
        let (p, q) = (a.log10().ceil() as i32, b.log10().floor() as i32);
        (p..=q.max(p)).map(|e| tick_label(10f64.powi(e))).collect()
    } else {
        let step = nice_step(b - a, 6.0);
        let k0 = (a / step).ceil() as i64;
        let k1 = (b / step).floor() as i64;
        (k0..=k1.max(k0))
            .map(|k| axis_tick_label(k as f64 * step, b - a))
            .collect()
    };
    labels.iter().map(|l| l.chars().count()).max().unwrap_or(1)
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

/// Marker radius, nominal px.
pub const MARKER_R: f64 = 5.5;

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
    let poly = |v: Vec<(i32, i32)>| {
        if style.filled {
            area.draw(&Polygon::new(v, style)).map_err(e)
        } else {
            area.draw(&PathElement::new(v, style)).map_err(e)
        }
    };
    match kind {
        Marker::Circle => area.draw(&Circle::new(c, r, style)).map_err(e),
        Marker::Square => {
            // A closed path, not plotters' Rectangle: its SVG rect
            // ignores the stroke width.
            let q = (r as f64 * 0.85).round() as i32;
            poly(vec![
                (x - q, y - q),
                (x + q, y - q),
                (x + q, y + q),
                (x - q, y + q),
                (x - q, y - q),
            ])
        }
        Marker::Triangle => {
            let h = (r as f64 * 1.1).round() as i32;
            let w = (r as f64 * 0.95).round() as i32;
            poly(vec![
                (x, y - h),
                (x + w, y + h * 2 / 3),
                (x - w, y + h * 2 / 3),
                (x, y - h),
            ])
        }
        Marker::Diamond => {
            let d = (r as f64 * 1.15).round() as i32;
            poly(vec![
                (x, y - d),
                (x + d, y),
                (x, y + d),
                (x - d, y),
                (x, y - d),
            ])
        }
        Marker::Cross | Marker::Plus => {
            let (a, b) = if kind == Marker::Cross {
                (
                    [(x - r, y - r), (x + r, y + r)],
                    [(x - r, y + r), (x + r, y - r)],
                )
            } else {
                let q = (r as f64 * 1.25).round() as i32;
                ([(x - q, y), (x + q, y)], [(x, y - q), (x, y + q)])
            };
            let st = ShapeStyle {
                filled: false,
                ..style
            };
            area.draw(&PathElement::new(a.to_vec(), st)).map_err(e)?;
            area.draw(&PathElement::new(b.to_vec(), st)).map_err(e)
        }
    }
}

/// The on/off lengths (drawing units) of a dash pattern, repeated along
/// the line; `None` for a solid line.
pub fn dash_lengths(d: Dash) -> Option<Vec<i32>> {
    let v = |l: &[f64]| Some(l.iter().map(|&x| px(x)).collect());
    match d {
        Dash::Solid => None,
        Dash::Dashed => v(&[9.0, 5.0]),
        Dash::Dotted => v(&[2.0, 3.5]),
        Dash::Short => v(&[4.5, 3.5]),
        Dash::DashDot => v(&[9.0, 3.5, 2.0, 3.5]),
        Dash::DashDotDot => v(&[9.0, 3.0, 2.0, 3.0, 2.0, 3.0]),
        Dash::LongShort => v(&[12.0, 3.5, 5.0, 3.5]),
    }
}

/// The "on" pieces of the polyline `pts` (backend coordinates) under the
/// on/off `pattern`, which runs on across vertices.
pub fn dash_pieces(pts: &[(i32, i32)], pattern: &[i32]) -> Vec<Vec<(i32, i32)>> {
    let mut out: Vec<Vec<(i32, i32)>> = Vec::new();
    if pts.len() < 2 || pattern.is_empty() {
        return out;
    }
    let (mut k, mut left) = (0usize, pattern[0] as f64);
    let mut cur: Vec<(i32, i32)> = vec![pts[0]];
    for w in pts.windows(2) {
        let (p, q) = (w[0], w[1]);
        let (dx, dy) = ((q.0 - p.0) as f64, (q.1 - p.1) as f64);
        let len = (dx * dx + dy * dy).sqrt();
        let mut at = 0.0;
        while len - at > left {
            at += left;
            let c = (
                p.0 + (dx * at / len).round() as i32,
                p.1 + (dy * at / len).round() as i32,
            );
            if k % 2 == 0 {
                if cur.last() != Some(&c) {
                    cur.push(c);
                }
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![c];
            }
            k = (k + 1) % pattern.len();
            left = pattern[k] as f64;
        }
        left -= len - at;
        if k % 2 == 0 && cur.last() != Some(&q) {
            cur.push(q);
        }
    }
    if k % 2 == 0 && cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Draw the polyline `pts` (backend coordinates) in `dash` with `style`.
///
/// # Errors
/// The backend's message.
pub fn draw_line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pts: &[(i32, i32)],
    dash: Dash,
    style: ShapeStyle,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    match dash_lengths(dash) {
        None => area.draw(&PathElement::new(pts.to_vec(), style)).map_err(e),
        Some(pattern) => {
            for piece in dash_pieces(pts, &pattern) {
                area.draw(&PathElement::new(piece, style)).map_err(e)?;
            }
            Ok(())
        }
    }
}

/// Width in px of the line sample of a legend entry.
const SAMPLE_W: f64 = 40.0;

/// A legend entry's width in nominal px (sample + gap + label + gap).
fn entry_width(label: &str) -> f64 {
    SAMPLE_W + 8.0 + text_width(label, tick_px()) + 26.0
}

/// Legend rows (entry indices) packed left to right within `width` px.
fn legend_rows(labels: &[&str], width: f64) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = width;
    for (k, l) in labels.iter().enumerate() {
        let w = entry_width(l);
        if used + w > width {
            rows.push(Vec::new());
            used = 0.0;
        }
        rows.last_mut().expect("a row").push(k);
        used += w;
        if w > width {
            // Too wide for a row: its label wraps onto the rows below,
            // left empty for it.
            let lines = wrap_words(l, width - entry_width(""), tick_px()).len();
            rows.extend(std::iter::repeat_n(Vec::new(), lines.saturating_sub(1)));
            used = width;
        }
    }
    rows
}

/// `text` broken at spaces into lines of at most `room` px at `size` px
/// (a single word longer than that stays whole).
pub fn wrap_words(text: &str, room: f64, size: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(l) if text_width(&format!("{l} {word}"), size) <= room => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Width of the legend band, nominal px.
fn legend_width() -> f64 {
    SIZE.0 as f64 - 2.0 * LEGEND_LEFT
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
    let lay = layout(plot, &data);
    let size = (SIZE.0, figure_height(lay.title.height(), lay.legend_h));
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (size.0 * SCALE, size.1 * SCALE)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let markers = plot.series.iter().any(|s| s.points);
        let lin = if markers { marker_range } else { fitted_range };
        let (xa, xb) = if plot.log_x {
            fitted_log_range(x0, x1)
        } else {
            lin(x0, x1)
        };
        let (ya, yb) = if plot.log_y {
            fitted_log_range(y0, y1)
        } else {
            lin(y0, y1)
        };
        let span = |a: f64, b: f64, log: bool| if log { (b / a).log10() } else { b - a };
        let ax = AxisInfo {
            x_span: span(xa, xb, plot.log_x),
            y_span: span(ya, yb, plot.log_y),
            x_log: plot.log_x,
            y_log: plot.log_y,
            x_range: (xa, xb),
            y_range: (ya, yb),
            x_log_range: plot.log_x.then_some((xa, xb)),
            y_log_range: plot.log_y.then_some((ya, yb)),
            y_chars: tick_chars(ya, yb, plot.log_y),
        };
        match (plot.log_x, plot.log_y) {
            (false, false) => draw(&root, plot, &data, xa..xb, ya..yb, &ax, &lay)?,
            (false, true) => draw(&root, plot, &data, xa..xb, (ya..yb).log_scale(), &ax, &lay)?,
            (true, false) => draw(&root, plot, &data, (xa..xb).log_scale(), ya..yb, &ax, &lay)?,
            (true, true) => draw(
                &root,
                plot,
                &data,
                (xa..xb).log_scale(),
                (ya..yb).log_scale(),
                &ax,
                &lay,
            )?,
        }
        root.present().map_err(|e| e.to_string())?;
    }
    // The drawing is SCALE× the nominal size; the viewBox keeps it, the
    // width and height make it `size` on screen.
    Ok(shown_at(svg, size))
}

/// A title set in lines at [`TITLE_PT`], wrapped at spaces to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct TitleBlock {
    /// The lines.
    pub lines: Vec<String>,
    /// Font size, nominal px.
    pub size: f64,
}

impl TitleBlock {
    /// `title` wrapped to fit a figure `width` px wide (12 px margins).
    pub fn new(title: &str, width: f64) -> Self {
        let size = pt_px(TITLE_PT, width);
        let lines = if title.is_empty() {
            Vec::new()
        } else {
            wrap_words(title, width - 24.0, size)
        };
        TitleBlock { lines, size }
    }

    /// Height of the band the title takes, nominal px.
    pub fn height(&self) -> f64 {
        if self.lines.is_empty() {
            0.0
        } else {
            1.25 * self.size * self.lines.len() as f64 + 10.0
        }
    }
}

/// The chart builder of every figure: the margins (8, 26, 8 px left,
/// right, top), the label area under the axes (tick + axis label) and
/// left of them (for `y_chars` tick characters and the axis label).
pub fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    y_chars: usize,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    let (t, l) = (tick_px(), label_px());
    b.margin_left(px(8.0))
        .margin_right(px(26.0))
        .margin_top(px(8.0))
        .x_label_area_size(px(t + 1.3 * l + 16.0))
        .y_label_area_size(px(text_width(&"0".repeat(y_chars), t) + 1.3 * l + 18.0));
    b
}

/// The grid of every figure: tick labels at [`TICK_PT`] and axis labels
/// at [`LABEL_PT`] (print size), light grey major and minor lines, black
/// axes, 6 px tick marks.
pub fn grid_style<'m, 'a, 'b, X, Y, DB>(
    mesh: &'m mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>,
) -> &'m mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>
where
    X: Ranged,
    Y: Ranged,
    DB: DrawingBackend,
{
    mesh.label_style(("sans-serif", font(tick_px())))
        .axis_desc_style(("sans-serif", font(label_px())))
        .bold_line_style(RGBColor(0xdd, 0xdd, 0xdd).stroke_width(px(1.0) as u32))
        .light_line_style(RGBColor(0xf2, 0xf2, 0xf2).stroke_width(px(0.5) as u32))
        .axis_style(BLACK.stroke_width(px(1.2) as u32))
        .set_all_tick_mark_size(px(6.0))
        .x_labels(6)
        .y_labels(6)
}

/// Draw the title `t` centred in the band `area` (of height `t.height()`).
///
/// # Errors
/// The backend's message.
pub fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t: &TitleBlock,
) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    for (i, line) in t.lines.iter().enumerate() {
        area.draw(&Text::new(
            line.clone(),
            (w as i32 / 2, px(6.0 + 1.25 * t.size * (i as f64 + 0.5))),
            ("sans-serif", font(t.size)).into_font().color(&BLACK).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Center,
                ),
            ),
        ))
        .map_err(|e| e.to_string())?;
    }
    Ok(())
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

/// Height of one legend row, nominal px.
fn row_h() -> f64 {
    1.45 * tick_px()
}

/// Height in px of a legend of `rows` rows.
pub fn legend_height(rows: &[Vec<usize>]) -> f64 {
    if rows.is_empty() || rows.iter().all(Vec::is_empty) {
        0.0
    } else {
        8.0 + row_h() * rows.len() as f64
    }
}

/// Legend rows for `entries` within `width` px (`legend_rows`).
pub fn legend_layout(entries: &[LegendEntry], width: f64) -> Vec<Vec<usize>> {
    let labels: Vec<&str> = entries.iter().map(|e| e.label.as_str()).collect();
    legend_rows(&labels, width)
}

/// Left-aligned text at `(x, y)` (drawing units, vertically centred) at
/// the tick size.
fn left_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    at: (i32, i32),
) -> Result<(), String> {
    area.draw(&Text::new(
        text.to_string(),
        at,
        ("sans-serif", font(tick_px()))
            .into_font()
            .color(&BLACK)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            )),
    ))
    .map_err(|e| e.to_string())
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
    let mut y = px(4.0 + 0.5 * row_h());
    for row in rows {
        let mut x = px(LEGEND_LEFT);
        for &k in row {
            let en = &entries[k];
            let st = en.colour.stroke_width(px(en.width) as u32);
            if let Some(dash) = en.dash {
                draw_line(area, &[(x, y), (x + px(SAMPLE_W), y)], dash, st)?;
            }
            if let Some((mk, filled)) = en.marker {
                let style = if filled {
                    en.colour.filled()
                } else {
                    en.colour.stroke_width(px(1.8) as u32)
                };
                marker(area, mk, (x + px(SAMPLE_W / 2.0), y), px(MARKER_R), style)?;
            }
            if row.len() == 1 && entry_width(&en.label) > legend_width() {
                let lines = wrap_words(&en.label, legend_width() - entry_width(""), tick_px());
                for (i, l) in lines.iter().enumerate() {
                    let yi = y + px(row_h() * i as f64);
                    left_text(area, l, (x + px(SAMPLE_W + 8.0), yi))?;
                }
            } else {
                left_text(area, &en.label, (x + px(SAMPLE_W + 8.0), y))?;
            }
            x += px(entry_width(&en.label));
        }
        y += px(row_h());
    }
    Ok(())
}

/// Left edge of the legend, nominal px.
const LEGEND_LEFT: f64 = 24.0;

/// The note under the legend where some error bars are not drawn.
pub const SMALL_BARS_NOTE: &str = "Error bars smaller than the symbol are not drawn.";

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

/// What the layout needs to know of the axes: the span of a linear
/// axis (data units) or of a log axis (decades), and the widest y label.
struct AxisInfo {
    x_span: f64,
    y_span: f64,
    x_log: bool,
    y_log: bool,
    /// The ranges of the axes, for a point inside them.
    x_range: (f64, f64),
    y_range: (f64, f64),
    /// `Some(range)` on a log axis.
    x_log_range: Option<(f64, f64)>,
    y_log_range: Option<(f64, f64)>,
    y_chars: usize,
}

/// A value inside the x range (for the other coordinate of a y mark).
fn x_any(ax: &AxisInfo) -> f64 {
    ax.x_range.0
}

/// A value inside the y range (for the other coordinate of an x mark).
fn y_any(ax: &AxisInfo) -> f64 {
    ax.y_range.0
}

/// Decades below which a log axis labels 2 and 5 × 10^k too.
const FEW_DECADES: f64 = 2.5;

/// The marks of a log axis over `[a, b]`: every m × 10^k (m = 1 … 9)
/// inside, with whether it is labelled (10^k, every second or third one
/// beyond 7 decades; 2 and 5 × 10^k too on an axis of fewer than
/// `FEW_DECADES` decades).
pub fn log_ticks(a: f64, b: f64) -> Vec<(f64, bool)> {
    let decades = (b / a).log10();
    let few = decades < FEW_DECADES;
    // Over many decades, every `step`-th one is labelled (at most ~7).
    let step = ((decades / 7.0).ceil() as i32).max(1);
    let mut out = Vec::new();
    let (k0, k1) = (a.log10().floor() as i32, b.log10().ceil() as i32);
    for k in k0..=k1 {
        for m in 1..=9 {
            let v = f64::from(m) * 10f64.powi(k);
            if v >= a * (1.0 - 1e-9) && v <= b * (1.0 + 1e-9) {
                let decade = m == 1 && k.rem_euclid(step) == 0;
                out.push((v, decade || (few && (m == 2 || m == 5))));
            }
        }
    }
    out
}

/// Draw the marks of a log axis: minor and labelled ticks, the labels
/// (ours, not plotters': it labels only whole decades, and none below
/// the first one inside the range), and a grid line at each label.
fn draw_log_axis<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (xr, yr): (std::ops::Range<i32>, std::ops::Range<i32>),
    ticks: &[(i32, f64, bool)],
    vertical: bool,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let axis = BLACK.stroke_width(px(1.2) as u32);
    let grid = RGBColor(0xdd, 0xdd, 0xdd).stroke_width(px(1.0) as u32);
    for &(c, v, labelled) in ticks {
        let len = if labelled { px(6.0) } else { px(3.5) };
        let (tick, line, at, pos) = if vertical {
            (
                [(xr.start - len, c), (xr.start, c)],
                [(xr.start, c), (xr.end, c)],
                (xr.start - len - px(4.0), c),
                Pos::new(HPos::Right, VPos::Center),
            )
        } else {
            (
                [(c, yr.end), (c, yr.end + len)],
                [(c, yr.start), (c, yr.end)],
                (c, yr.end + len + px(4.0)),
                Pos::new(HPos::Center, VPos::Top),
            )
        };
        if labelled {
            root.draw(&PathElement::new(line.to_vec(), grid))
                .map_err(e)?;
            root.draw(&Text::new(
                tick_label(v),
                at,
                ("sans-serif", font(tick_px()))
                    .into_font()
                    .color(&BLACK)
                    .pos(pos),
            ))
            .map_err(e)?;
        }
        root.draw(&PathElement::new(tick.to_vec(), axis))
            .map_err(e)?;
    }
    Ok(())
}

/// The bands of a figure: title, legend rows, legend height (with the
/// row of the short-bar note when some series has error bars).
struct Layout {
    title: TitleBlock,
    rows: Vec<Vec<usize>>,
    legend_h: f64,
}

fn layout(plot: &Plot, data: &[Vec<Point>]) -> Layout {
    let width = SIZE.0 as f64;
    let labels: Vec<&str> = plot.series.iter().map(|s| s.label.as_str()).collect();
    let rows = legend_rows(&labels, legend_width());
    // Whether bars fall inside their markers is known only on the final
    // coordinates: the note's row is reserved when any point series has
    // error bars (a note row that stays empty is harmless).
    let has_bars = plot
        .series
        .iter()
        .zip(data)
        .any(|(s, d)| s.points && d.iter().any(|p| p.2.is_some()));
    let note_h = if has_bars { row_h() } else { 0.0 };
    Layout {
        title: TitleBlock::new(&plot.title, width),
        legend_h: legend_height(&rows) + note_h,
        rows,
    }
}

/// Whether an error bar from `ylo` to `yhi` (backend units) ends within
/// 2 px of the marker of radius `r`: then it is left out (a bar inside
/// its marker reads as a glyph, not as an error).
fn bar_is_short(ylo: i32, yhi: i32, r: i32) -> bool {
    (ylo - yhi).abs() < 2 * (r + px(2.0))
}

fn draw<XS, YS>(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    plot: &Plot,
    data: &[Vec<Point>],
    xs: XS,
    ys: YS,
    ax: &AxisInfo,
    lay: &Layout,
) -> Result<(), String>
where
    XS: AsRangedCoord<Value = f64>,
    YS: AsRangedCoord<Value = f64>,
    XS::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    YS::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let (title, rows) = (&lay.title, &lay.rows);
    let r = px(MARKER_R);
    let (top, rest) = root.split_vertically(px(title.height()));
    let (chart_area, legend_area) = rest.split_vertically(px(CHART_H));
    draw_title(&top, title)?;
    let mut chart = chart_builder(&chart_area, ax.y_chars)
        .build_cartesian_2d(xs, ys)
        .map_err(|e| err(&e))?;
    // Linear axes: plotters' ticks (near-zero snapped). Log axes: no
    // plotters grid or labels; [`draw_log_axis`] marks them.
    let fx = |v: &f64| {
        if ax.x_log {
            String::new()
        } else {
            axis_tick_label(*v, ax.x_span)
        }
    };
    let fy = |v: &f64| {
        if ax.y_log {
            String::new()
        } else {
            axis_tick_label(*v, ax.y_span)
        }
    };
    let mut mesh = chart.configure_mesh();
    grid_style(&mut mesh)
        .x_desc(plot.x_label.clone())
        .y_desc(plot.y_label.clone())
        .x_label_formatter(&fx)
        .y_label_formatter(&fy);
    if ax.x_log {
        mesh.disable_x_mesh().x_labels(0);
    }
    if ax.y_log {
        mesh.disable_y_mesh().y_labels(0);
    }
    mesh.draw().map_err(|e| err(&e))?;
    let range = chart.plotting_area().get_pixel_range();
    if let Some((a, b)) = ax.x_log_range {
        let t: Vec<(i32, f64, bool)> = log_ticks(a, b)
            .into_iter()
            .map(|(v, l)| (chart.backend_coord(&(v, y_any(ax))).0, v, l))
            .collect();
        draw_log_axis(root, range.clone(), &t, false)?;
    }
    if let Some((a, b)) = ax.y_log_range {
        let t: Vec<(i32, f64, bool)> = log_ticks(a, b)
            .into_iter()
            .map(|(v, l)| (chart.backend_coord(&(x_any(ax), v)).1, v, l))
            .collect();
        draw_log_axis(root, range.clone(), &t, true)?;
    }
    let line_w = px(2.2) as u32;
    let cap = px(MARKER_R + 1.0);
    let mut short_bars = 0usize;
    for (k, (s, d)) in plot.series.iter().zip(data).enumerate() {
        let (colour, (mk, filled), dash) = series_look(k, s);
        if s.points {
            for &(x, y, _) in d {
                let c = chart.backend_coord(&(x, y));
                let style = if filled {
                    colour.filled()
                } else {
                    colour.stroke_width(px(1.8) as u32)
                };
                marker(root, mk, c, r, style)?;
            }
            // The error bars, where they reach beyond the marker.
            for &(x, y, b) in d {
                let Some((lo, hi)) = b else { continue };
                let lo = if lo > 0.0 || !plot.log_y { lo } else { y };
                let (cx, ylo) = chart.backend_coord(&(x, lo));
                let (_, yhi) = chart.backend_coord(&(x, hi));
                if bar_is_short(ylo, yhi, r) {
                    short_bars += 1;
                    continue;
                }
                let st = colour.stroke_width(px(1.5) as u32);
                root.draw(&PathElement::new(vec![(cx, ylo), (cx, yhi)], st))
                    .map_err(|e| err(&e))?;
                for yy in [ylo, yhi] {
                    root.draw(&PathElement::new(vec![(cx - cap, yy), (cx + cap, yy)], st))
                        .map_err(|e| err(&e))?;
                }
            }
        } else {
            let pts: Vec<(i32, i32)> = d
                .iter()
                .map(|&(x, y, _)| chart.backend_coord(&(x, y)))
                .collect();
            draw_line(root, &pts, dash, colour.stroke_width(line_w))?;
        }
    }
    // The legend, below the axes.
    let entries: Vec<LegendEntry> = plot
        .series
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let (colour, mk, dash) = series_look(k, s);
            LegendEntry {
                label: s.label.clone(),
                colour,
                marker: s.points.then_some(mk),
                dash: (!s.points).then_some(dash),
                width: 2.2,
            }
        })
        .collect();
    draw_legend(&legend_area, &entries, rows)?;
    if short_bars > 0 {
        let y = px(legend_height(rows) + 0.5 * row_h());
        left_text(&legend_area, SMALL_BARS_NOTE, (px(LEGEND_LEFT), y))?;
    }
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
pub(crate) mod tests {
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
                    colour: None,
                },
                Series {
                    label: "hydro".into(),
                    x: vec![1.0, 1.5, 2.0, 2.5, 3.0],
                    y: vec![0.1, 0.15, 0.2, 0.27, 0.33],
                    err: None,
                    points: false,
                    colour: None,
                },
                Series {
                    label: "other".into(),
                    x: vec![1.0, 3.0],
                    y: vec![0.12, 0.3],
                    err: None,
                    points: false,
                    colour: None,
                },
            ],
        }
    }

    #[test]
    fn svg_is_720_wide_drawn_at_the_scale_and_deterministic() {
        let s = render_svg(&plot(false)).unwrap();
        let p = plot(false);
        let h = figure_height(
            TitleBlock::new(&p.title, 720.0).height(),
            layout(&p, &points(&p)).legend_h,
        );
        assert!(
            s.contains(&format!(
                "width=\"720\" height=\"{h}\" viewBox=\"0 0 2880 {}\"",
                4 * h
            )),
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

    /// Every `font-size` of an SVG drawn at [`SCALE`], in nominal px.
    pub(crate) fn font_sizes(svg: &str) -> Vec<f64> {
        svg.split("font-size=\"")
            .skip(1)
            .map(|t| t[..t.find('"').unwrap()].parse::<f64>().unwrap() / SCALE as f64)
            .collect()
    }

    /// Issue 26: no text under 7 pt when the figure is printed one
    /// column (8.5 cm) wide: on 720 px that is 20.9 px, not the 9.7 px
    /// of before.
    #[test]
    fn text_is_at_least_7_pt_at_single_column_width() {
        let min = pt_px(MIN_TEXT_PT, SIZE.0 as f64);
        assert!((min - 20.92).abs() < 0.01, "{min}");
        for log in [false, true] {
            let sizes = font_sizes(&render_svg(&plot(log)).unwrap());
            assert!(sizes.len() > 10, "tick, axis, legend and title text");
            for s in sizes {
                assert!(s >= min - 1e-9, "{s} px < {min} px");
            }
        }
    }

    /// Issue 26: the title is set above the axes (wrapped, not shrunk),
    /// and the tick labels sit below it.
    #[test]
    fn title_wraps_above_the_axes() {
        let p = plot(false);
        let t = TitleBlock::new(&p.title, SIZE.0 as f64);
        assert!(t.lines.len() >= 2 && t.size >= pt_px(MIN_TEXT_PT, SIZE.0 as f64));
        assert_eq!(t.lines.join(" "), p.title);
        for l in &t.lines {
            assert!(text_width(l, t.size) <= SIZE.0 as f64 - 24.0, "{l}");
        }
    }

    /// Issue 26: a tick within round-off of 0 reads `0` (the deviation
    /// plot showed `-1.11e-16`).
    #[test]
    fn near_zero_ticks_snap_to_zero() {
        assert_eq!(axis_tick_label(-1.1102230246251565e-16, 0.6), "0");
        assert_eq!(axis_tick_label(1e-12, 1e-3), "0");
        assert_eq!(axis_tick_label(-0.1, 0.6), "-0.1");
        assert_eq!(axis_tick_label(2e-7, 1e-6), "2e-7");
        assert_ne!(
            tick_label(-1.1102230246251565e-16),
            "0",
            "the raw label does not snap"
        );
    }

    /// Issue 26: axis ranges fit the data: a histogram whose bars dip
    /// under 0 does not get an axis down to −10, a log axis does not
    /// carry decades without data.
    #[test]
    fn ranges_are_fitted_to_the_data() {
        // P_1-like: values 0 … 35.4, error bars down to −0.3.
        let (a, b) = fitted_range(-0.3, 35.4);
        assert!(a < -0.3 && a > -0.3 - 0.06 * 35.7, "{a}");
        assert!((35.4..35.4 + 0.06 * 35.7).contains(&b), "{b}");
        // Data that end near a tick keep that tick.
        assert_eq!(fitted_range(0.0, 0.98), (0.0, 1.0));
        // Ω from 3 to 5: the axis starts at 3, not at 1.
        assert_eq!(fitted_range(3.0, 5.0), (3.0, 5.0));
        // With markers, not on the data: a margin instead.
        let (a, b) = marker_range(3.0, 5.0);
        assert!(
            (a - 2.94).abs() < 1e-12 && (b - 5.06).abs() < 1e-12,
            "{a} {b}"
        );
        // Log: P from 3e-3 to 0.062 → within 0.15 decades of the data.
        let (a, b) = fitted_log_range(3e-3, 0.062);
        assert!(a <= 3e-3 && a >= 3e-3 / 10f64.powf(0.15), "{a}");
        assert!(b >= 0.062 && b <= 0.062 * 10f64.powf(0.15), "{b}");
        // Ends near a decade snap to it.
        assert_eq!(fitted_log_range(0.012, 0.95), (0.01, 1.0));
        // At least one decade tick inside a narrow range.
        let (a, b) = fitted_log_range(0.2, 0.6);
        assert!(a.log10().ceil() <= b.log10().floor(), "{a} {b}");
        // And in a drawn SVG: no tick label −10 for the P_1-like data.
        let mut p = plot(false);
        p.series.truncate(1);
        p.series[0].y = vec![0.0, 35.0, 0.2];
        p.series[0].err = Some(vec![0.3, 0.4, 0.3]);
        let s = render_svg(&p).unwrap();
        let texts: Vec<&str> = s.lines().map(str::trim).collect();
        assert!(
            !texts.contains(&"-10") && !texts.contains(&"-5"),
            "fitted y axis"
        );
    }

    /// Issue 26: bars shorter than the marker are not drawn as a glyph
    /// through it; a note under the legend says so. Long bars are drawn,
    /// with no note.
    #[test]
    fn short_error_bars_get_a_note_long_ones_are_drawn() {
        let mut p = plot(false);
        p.series.truncate(1);
        p.series[0].err = Some(vec![1e-6, 1e-6, 1e-6]);
        let s = render_svg(&p).unwrap();
        assert!(s.contains(SMALL_BARS_NOTE));
        p.series[0].err = Some(vec![0.05, 0.05, 0.05]);
        let s = render_svg(&p).unwrap();
        assert!(!s.contains(SMALL_BARS_NOTE));
        // Three bars, each a stem and two caps, in the series' colour.
        let paths = s
            .lines()
            .filter(|l| l.contains("#0072B2") && l.contains("polyline"))
            .count();
        assert_eq!(paths, 9);
    }

    /// A series may name its palette colour, so that the MD points and the
    /// model curve of one state pair up; marker and dash still go by
    /// position. Without it, colours go by position.
    #[test]
    fn a_series_can_share_the_colour_of_another() {
        let count = |s: &str, hex: &str| s.lines().filter(|l| l.contains(hex)).count();
        let mut p = plot(false);
        p.series.truncate(2);
        let hex = |c: RGBColor| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
        let (first, second) = (hex(PALETTE[0]), hex(PALETTE[1]));
        let s = render_svg(&p).unwrap();
        assert!(count(&s, &second) > 0, "by position the line has colour 1");
        p.series[1].colour = Some(0);
        let s = render_svg(&p).unwrap();
        assert_eq!(count(&s, &second), 0, "the line takes colour 0");
        assert!(count(&s, &first) > 2);
        // an index past the palette wraps around
        p.series[1].colour = Some(PALETTE.len() + 1);
        assert!(count(&render_svg(&p).unwrap(), &second) > 0);
    }

    /// Issue 26: series differ without colour: ten point series by
    /// marker shape and filling, seven line series by dash; nine
    /// colours before one repeats.
    #[test]
    fn series_differ_in_greyscale() {
        let marks: std::collections::HashSet<String> =
            (0..10).map(|k| format!("{:?}", look(k).1)).collect();
        assert_eq!(marks.len(), 10);
        let dashes: std::collections::HashSet<String> = (0..7)
            .map(|k| format!("{:?}", dash_lengths(look(k).2)))
            .collect();
        assert_eq!(dashes.len(), 7);
        let colours: std::collections::HashSet<(u8, u8, u8)> =
            (0..9).map(|k| look(k).0.rgb()).collect();
        assert_eq!(colours.len(), 9);
        // A greyscale printer: the dash patterns are told apart by their
        // on/off lengths, not their colour.
        for (k, a) in DASHES.iter().enumerate() {
            for b in &DASHES[..k] {
                assert_ne!(dash_lengths(*a), dash_lengths(*b));
            }
        }
    }

    #[test]
    fn log_axes_label_few_decades_densely_and_many_sparsely() {
        let labelled = |a: f64, b: f64| -> Vec<f64> {
            log_ticks(a, b)
                .into_iter()
                .filter(|t| t.1)
                .map(|t| t.0)
                .collect()
        };
        // 1.4 decades: 0.005, 0.01, 0.02, 0.05.
        let l = labelled(3e-3, 0.07);
        assert_eq!(l.len(), 4, "{l:?}");
        assert!((l[0] - 0.005).abs() < 1e-15 && (l[3] - 0.05).abs() < 1e-15);
        // 12 decades: every second one (13 labels would overlap).
        let l = labelled(1e-15, 1e-3);
        assert!((4..=7).contains(&l.len()), "{l:?}");
    }

    #[test]
    fn dash_pieces_follow_the_pattern_across_vertices() {
        let pieces = dash_pieces(&[(0, 0), (10, 0), (10, 10)], &[4, 2]);
        assert_eq!(pieces[0], vec![(0, 0), (4, 0)]);
        assert_eq!(pieces[1], vec![(6, 0), (10, 0)]);
        // The third dash turns the corner.
        assert_eq!(pieces[2], vec![(10, 2), (10, 6)]);
        assert_eq!(pieces[3], vec![(10, 8), (10, 10)]);
    }

    #[test]
    fn legend_rows_wrap() {
        let rows = legend_rows(&["a", "b", "c"], 10_000.0);
        assert_eq!(rows, vec![vec![0, 1, 2]]);
        let rows = legend_rows(&["aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"; 4], 600.0);
        assert!(rows.len() >= 2);
        // A label wider than the band wraps onto empty rows below it.
        let long =
            "a legend label with many words that is far too long for one row of the legend band";
        let rows = legend_rows(&["x", long, "y"], legend_width());
        let lines = wrap_words(long, legend_width() - entry_width(""), tick_px());
        assert!(lines.len() >= 2);
        assert_eq!(rows[0], vec![0]);
        assert_eq!(rows[1], vec![1]);
        assert!(rows[2..1 + lines.len()].iter().all(Vec::is_empty));
        assert_eq!(rows[1 + lines.len()], vec![2]);
        for l in &lines {
            assert!(text_width(l, tick_px()) <= legend_width() - entry_width(""));
        }
    }
}
