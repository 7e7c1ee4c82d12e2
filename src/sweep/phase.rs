//! The Ω–f phase diagram (paper Fig. 8) from classified sweep points, with
//! the hydrostatic instability borders of the k = 1 mode overlaid.
//!
//! ```text
//! instability region at Ω:  f_min(Ω) < f < f_max(Ω),   (f_min, f_max) = stability::marginal_interval(Ω, Λ, k = 1)
//! ```
//! Axes as in the paper's Fig. 8: Ω horizontal, f vertical. Filled
//! circles: phase separated; hollow circles: annular; crosses: uncertain
//! (seeds disagree). The estimated binodal (dashed) joins, at each Ω, the
//! midpoints between the outermost phase-separated points and their
//! annular neighbours. Further hydrostatic lines (spinodal, the 2-D
//! hydrostatic binodal) are [`HydroLine`]s, drawn by [`phase_diagram_svg`].
//!
//! # References
//! The paper, Sec. III, Fig. 8.
use super::SweepError;
use super::merge::{Class, Classified};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::hydro::stability;
use crate::table::{TableFile, num};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Accuracy of the overlaid borders (relative); the value lives in `tol.rs`.
pub use crate::tol::BORDER_RTOL;

/// The k = 1 instability interval at one Ω.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginalInterval {
    /// Ω.
    pub omega: f64,
    /// `(f_min, f_max)`, `None` where the annular state is stable for k = 1.
    pub interval: Option<(f64, f64)>,
}

/// The k = 1 instability borders at each Ω of `omegas`.
///
/// # Errors
/// Hydrostatic solver errors of [`stability::marginal_interval`].
pub fn instability_borders(
    omegas: &[f64],
    lambda: f64,
    setting: WallSetting,
) -> Result<Vec<MarginalInterval>, SweepError> {
    omegas
        .iter()
        .map(|&omega| {
            let p = HydroParams::new(omega, lambda, setting)?;
            Ok(MarginalInterval {
                omega,
                interval: stability::marginal_interval(&p, 1.0, BORDER_RTOL)?,
            })
        })
        .collect()
}

/// The estimated binodal at one Ω: `(f_low, f_high)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Binodal {
    /// Ω.
    pub omega: f64,
    /// Midpoint between the lowest-f phase-separated point and the annular
    /// point below it (`None` if there is none below).
    pub low: Option<f64>,
    /// Likewise on the dense side.
    pub high: Option<f64>,
}

/// Estimate the binodal from the classified points (uncertain points count
/// as phase separated: the region where separation was seen at all).
pub fn estimate_binodal(rows: &[Classified]) -> Vec<Binodal> {
    let mut omegas: Vec<f64> = rows.iter().map(|r| r.omega).collect();
    omegas.sort_by(f64::total_cmp);
    omegas.dedup();
    let sep = |c: Class| matches!(c, Class::PhaseSeparated | Class::Uncertain);
    omegas
        .into_iter()
        .filter_map(|omega| {
            let mut at: Vec<&Classified> = rows
                .iter()
                .filter(|r| r.omega == omega && r.class != Class::Failed)
                .collect();
            at.sort_by(|a, b| a.f.total_cmp(&b.f));
            let first = at.iter().position(|r| sep(r.class))?;
            let last = at.iter().rposition(|r| sep(r.class))?;
            Some(Binodal {
                omega,
                low: (first > 0).then(|| 0.5 * (at[first - 1].f + at[first].f)),
                high: (last + 1 < at.len()).then(|| 0.5 * (at[last].f + at[last + 1].f)),
            })
        })
        .collect()
}

/// MD points inside the hydrostatic instability interval of their Ω (the
/// border interpolated linearly in Ω between computed borders) that are
/// classified annular: the paper's claim "the instability region lies
/// inside the phase-separation region" fails at each of them.
pub fn annular_inside_instability(
    rows: &[Classified],
    borders: &[MarginalInterval],
) -> Vec<(f64, usize, f64)> {
    rows.iter()
        .filter(|r| r.class == Class::Annular)
        .filter(|r| interval_at(borders, r.omega).is_some_and(|(lo, hi)| r.f > lo && r.f < hi))
        .map(|r| (r.omega, r.n, r.f))
        .collect()
}

/// The k = 1 instability interval at Ω: exact at a computed Ω, linear
/// between the neighbouring computed borders (both must be unstable),
/// `None` outside the computed Ω range or next to a stable Ω.
pub fn interval_at(borders: &[MarginalInterval], omega: f64) -> Option<(f64, f64)> {
    if let Some(b) = borders.iter().find(|b| b.omega == omega) {
        return b.interval;
    }
    let lo = borders
        .iter()
        .filter(|b| b.omega < omega)
        .max_by(|a, b| a.omega.total_cmp(&b.omega))?;
    let hi = borders
        .iter()
        .filter(|b| b.omega > omega)
        .min_by(|a, b| a.omega.total_cmp(&b.omega))?;
    let ((a0, a1), (b0, b1)) = (lo.interval?, hi.interval?);
    let t = (omega - lo.omega) / (hi.omega - lo.omega);
    Some((a0 + t * (b0 - a0), a1 + t * (b1 - a1)))
}

/// The borders in the crate's dialect ([`crate::table`]):
/// `omega [1],f_min [1],f_max [1]` (empty cells where stable), `meta` in
/// the sidecar.
pub fn borders_table(borders: &[MarginalInterval], meta: &[(&str, String)]) -> TableFile {
    let rows: Vec<Vec<String>> = borders
        .iter()
        .map(|b| {
            vec![
                num(Some(b.omega)),
                num(b.interval.map(|i| i.0)),
                num(b.interval.map(|i| i.1)),
            ]
        })
        .collect();
    crate::table::described(
        "hydrostatic k = 1 instability interval f_min(Omega) < f < f_max(Omega) (empty: stable for every f)",
        meta,
        &["omega [1]", "f_min [1]", "f_max [1]"],
        &rows,
    )
}

/// CSV of the borders (the CSV of [`borders_table`], no provenance).
pub fn borders_csv(borders: &[MarginalInterval]) -> Vec<u8> {
    borders_table(borders, &[]).csv
}

/// The binodal estimate in the crate's dialect:
/// `omega [1],f_low [1],f_high [1]`, `meta` in the sidecar.
pub fn binodal_table(b: &[Binodal], meta: &[(&str, String)]) -> TableFile {
    let rows: Vec<Vec<String>> = b
        .iter()
        .map(|x| vec![num(Some(x.omega)), num(x.low), num(x.high)])
        .collect();
    crate::table::described(
        "binodal estimated from the MD points: f of the midpoint between the outermost phase-separated (or uncertain) point and its annular neighbour, dilute (f_low) and dense (f_high) side",
        meta,
        &["omega [1]", "f_low [1]", "f_high [1]"],
        &rows,
    )
}

/// CSV of the binodal estimate (the CSV of [`binodal_table`]).
pub fn binodal_csv(b: &[Binodal]) -> Vec<u8> {
    binodal_table(b, &[]).csv
}

/// Which hydrostatic border a [`HydroLine`] is (decides its style).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineKind {
    /// The k = 1 marginal-stability borders f_min(Ω), f_max(Ω) (solid black).
    Marginal,
    /// The spinodal borders f₁(Ω), f₂(Ω), ∂P/∂f = 0 (dotted grey).
    Spinodal,
    /// The hydrostatic binodal: the existence border of non-symmetric
    /// steady states (solid green).
    Binodal,
}

impl LineKind {
    /// Name in CSV files.
    pub fn name(self) -> &'static str {
        match self {
            LineKind::Marginal => "marginal",
            LineKind::Spinodal => "spinodal",
            LineKind::Binodal => "binodal",
        }
    }
}

/// A pair of hydrostatic border lines f_low(Ω), f_high(Ω) on the diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct HydroLine {
    /// What the line is.
    pub kind: LineKind,
    /// Legend label.
    pub label: String,
    /// `(Ω, f_low, f_high)` in increasing Ω; `None` where that border does
    /// not exist or was not computed (the line is broken there, never
    /// bridged).
    pub points: Vec<(f64, Option<f64>, Option<f64>)>,
}

impl HydroLine {
    /// The k = 1 marginal line of computed [`MarginalInterval`]s.
    pub fn marginal(borders: &[MarginalInterval]) -> Self {
        Self::marginal_points(
            borders
                .iter()
                .map(|b| (b.omega, b.interval.map(|i| i.0), b.interval.map(|i| i.1)))
                .collect(),
        )
    }

    /// The k = 1 marginal line of `(Ω, f_min, f_max)` points (sorted by Ω here).
    pub fn marginal_points(mut points: Vec<(f64, Option<f64>, Option<f64>)>) -> Self {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        Self {
            kind: LineKind::Marginal,
            label: "hydrostatic k = 1 instability borders f_min(Ω), f_max(Ω)".into(),
            points,
        }
    }
}

/// Hydrostatic lines in the crate's dialect, long format:
/// `line,omega [1],f_low [1],f_high [1]` (empty cells where a border does
/// not exist), each line's legend label and `meta` in the sidecar.
pub fn lines_table(lines: &[HydroLine], meta: &[(&str, String)]) -> TableFile {
    let mut rows = Vec::new();
    for l in lines {
        for &(omega, lo, hi) in &l.points {
            rows.push(vec![
                l.kind.name().to_string(),
                num(Some(omega)),
                num(lo),
                num(hi),
            ]);
        }
    }
    let labels: Vec<String> = lines
        .iter()
        .map(|l| format!("{}: {}", l.kind.name(), l.label.replace('∂', "d")))
        .collect();
    let mut m: Vec<(&str, String)> = vec![("lines", labels.join("; "))];
    m.extend(meta.iter().cloned());
    crate::table::described(
        "hydrostatic border lines f_low(Omega), f_high(Omega), long format (column line)",
        &m,
        &["line", "omega [1]", "f_low [1]", "f_high [1]"],
        &rows,
    )
}

/// CSV of hydrostatic lines (the CSV of [`lines_table`], no provenance).
pub fn lines_csv(lines: &[HydroLine]) -> Vec<u8> {
    lines_table(lines, &[]).csv
}

/// Draw the phase diagram SVG at `path` (the k = 1 marginal borders, the
/// MD points and the MD binodal estimate; see [`phase_diagram_svg`]).
///
/// # Errors
/// [`SweepError::Plot`] if the backend fails, [`SweepError::Io`] if the
/// file cannot be written.
pub fn draw_phase_diagram(
    path: &Path,
    title: &str,
    rows: &[Classified],
    borders: &[MarginalInterval],
    binodal: &[Binodal],
) -> Result<(), SweepError> {
    let svg =
        phase_diagram_svg(title, rows, &[HydroLine::marginal(borders)], binodal).map_err(|e| {
            match e {
                SweepError::Plot { message, .. } => SweepError::Plot {
                    path: path.display().to_string(),
                    message,
                },
                other => other,
            }
        })?;
    super::write_file(path, svg.as_bytes())
}

/// The runs of consecutive Ω where one side of a line is defined, as
/// `(Ω, f)` polylines.
fn side_runs(points: &[(f64, Option<f64>, Option<f64>)], high: bool) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for &(omega, lo, hi) in points {
        match if high { hi } else { lo } {
            Some(f) => runs.last_mut().expect("non-empty").push((omega, f)),
            None => {
                if !runs.last().expect("non-empty").is_empty() {
                    runs.push(Vec::new());
                }
            }
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// The Ω range and largest f of the points and lines (a unit box when
/// there is nothing to show).
fn data_range(rows: &[Classified], lines: &[HydroLine]) -> (f64, f64, f64) {
    let mut fmax: f64 = 0.0;
    let (mut omin, mut omax) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in rows {
        fmax = fmax.max(r.f);
        omin = omin.min(r.omega);
        omax = omax.max(r.omega);
    }
    // A line counts only where it is defined: its undefined Ω (no
    // instability there) would widen the axis with nothing drawn.
    for l in lines {
        for &(o, lo, hi) in &l.points {
            for f in [lo, hi].into_iter().flatten() {
                fmax = fmax.max(f);
                omin = omin.min(o);
                omax = omax.max(o);
            }
        }
    }
    if !omin.is_finite() || fmax.is_nan() || fmax <= 0.0 {
        (omin, omax, fmax) = (1.0, 2.0, 1.0);
    }
    (omin, omax, fmax)
}

/// Colour, dash and width of a hydrostatic line: marginal black solid,
/// spinodal blue dashed, 2-D binodal green solid (thick).
fn line_look(k: LineKind) -> (RGBColor, crate::plot::Dash, f64) {
    use crate::plot::{Dash, PALETTE};
    match k {
        LineKind::Marginal => (BLACK, Dash::Solid, 2.0),
        LineKind::Spinodal => (PALETTE[0], Dash::Dashed, 2.0),
        LineKind::Binodal => (PALETTE[2], Dash::Solid, 3.0),
    }
}

/// The MD binodal estimate: purple dotted.
const MD_LINE: (RGBColor, crate::plot::Dash, f64) =
    (crate::plot::PALETTE[3], crate::plot::Dash::Dotted, 2.5);
/// Failed points.
const GREY: RGBColor = RGBColor(120, 120, 120);

/// The legend: the lines, the MD binodal (if drawn), the point classes
/// (failed only if any failed).
fn legend_entries(
    rows: &[Classified],
    lines: &[HydroLine],
    binodal: &[Binodal],
) -> Vec<crate::plot::LegendEntry> {
    use crate::plot::{LegendEntry, Marker, PALETTE};
    let (md_line, red, grey) = (MD_LINE, PALETTE[1], GREY);
    let mut entries: Vec<LegendEntry> = Vec::new();
    for l in lines {
        let (colour, dash, width) = line_look(l.kind);
        entries.push(LegendEntry {
            label: l.label.clone(),
            colour,
            marker: None,
            dash: Some(dash),
            width,
        });
    }
    if binodal.iter().filter(|b| b.low.is_some()).count() >= 2
        || binodal.iter().filter(|b| b.high.is_some()).count() >= 2
    {
        entries.push(LegendEntry {
            label: "estimated binodal (MD)".into(),
            colour: md_line.0,
            marker: None,
            dash: Some(md_line.1),
            width: md_line.2,
        });
    }
    for (label, colour, mk, filled, class) in [
        (
            "MD phase separated (P_1 maximum away from 0)",
            red,
            Marker::Circle,
            true,
            Class::PhaseSeparated,
        ),
        (
            "MD annular (P_1 maximum at 0)",
            red,
            Marker::Circle,
            false,
            Class::Annular,
        ),
        (
            "MD uncertain (seeds disagree)",
            BLACK,
            Marker::Cross,
            false,
            Class::Uncertain,
        ),
        (
            "MD failed (no P_1)",
            grey,
            Marker::Triangle,
            true,
            Class::Failed,
        ),
    ] {
        // Only classes that occur get an entry (a legend names what is drawn).
        if rows.iter().any(|r| r.class == class) {
            entries.push(LegendEntry {
                label: label.into(),
                colour,
                marker: Some((mk, filled)),
                dash: None,
                width: 2.0,
            });
        }
    }
    entries
}

/// The phase diagram as SVG text: Ω horizontal, f vertical (the paper's
/// Fig. 8). Filled circles: phase separated; hollow circles: annular;
/// crosses: uncertain (seeds disagree); grey triangles: failed. Each
/// [`HydroLine`] side is drawn over its contiguous defined Ω runs (a
/// single defined point as a short tick); the MD binodal estimate dashed
/// blue.
///
/// # Errors
/// [`SweepError::Plot`] if the backend fails.
pub fn phase_diagram_svg(
    title: &str,
    rows: &[Classified],
    lines: &[HydroLine],
    binodal: &[Binodal],
) -> Result<String, SweepError> {
    let perr = |e: &dyn std::fmt::Display| SweepError::Plot {
        path: "(in-memory SVG)".into(),
        message: e.to_string(),
    };
    let (omin, omax, fmax) = data_range(rows, lines);
    use crate::plot::{self, Dash, Marker, PALETTE, px};
    // A 4 % margin on Ω: the sweep's points sit on its first and last Ω.
    let pad = 0.04 * (omax - omin).max(1e-9);
    let (o0, o1) = (omin - pad, omax + pad);
    let (_, f1) = plot::fitted_range(0.0, fmax);
    // Colours and dashes: marginal black solid, spinodal blue dashed,
    // 2-D binodal green solid (thick), MD binodal estimate purple dotted;
    // MD points vermillion (filled: separated, hollow: annular), black
    // crosses (uncertain), grey triangles (failed).
    let (md_line, red, grey) = (MD_LINE, PALETTE[1], GREY);
    let entries = legend_entries(rows, lines, binodal);
    let width = plot::SIZE.0;
    let legend_rows = plot::legend_layout(&entries, width as f64 - 48.0);
    let legend_h = plot::legend_height(&legend_rows);
    let title = plot::TitleBlock::new(title, width as f64);
    let title_h = title.height();
    let size = (width, plot::figure_height(title_h, legend_h));
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (size.0 * plot::SCALE, size.1 * plot::SCALE))
            .into_drawing_area();
        root.fill(&WHITE).map_err(|e| perr(&e))?;
        let (top, rest) = root.split_vertically(px(title_h));
        let (chart_area, legend_area) = rest.split_vertically(px(plot::CHART_H));
        plot::draw_title(&top, &title).map_err(|e| perr(&e))?;
        let mut chart = plot::chart_builder(&chart_area, plot::tick_chars(0.0, f1, false))
            .build_cartesian_2d(o0..o1, 0.0..f1)
            .map_err(|e| perr(&e))?;
        let fx = |v: &f64| plot::axis_tick_label(*v, o1 - o0);
        let fy = |v: &f64| plot::axis_tick_label(*v, f1);
        plot::grid_style(&mut chart.configure_mesh())
            .x_desc("Ω = R_ext/R_int [1]")
            .y_desc("area fraction f [1]")
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .draw()
            .map_err(|e| perr(&e))?;
        let opad = 0.01 * (o1 - o0);
        let draw_run = |run: Vec<(f64, f64)>, colour: RGBColor, dash: Dash, width: f64| {
            let style = colour.stroke_width(px(width) as u32);
            let run = if run.len() == 1 {
                let (o, f) = run[0];
                vec![(o - opad, f), (o + opad, f)]
            } else {
                run
            };
            let pts: Vec<(i32, i32)> = run.iter().map(|p| chart.backend_coord(p)).collect();
            plot::draw_line(&root, &pts, dash, style).map_err(|e| perr(&e))
        };
        for l in lines {
            let (colour, dash, width) = line_look(l.kind);
            for high in [false, true] {
                for run in side_runs(&l.points, high) {
                    draw_run(run, colour, dash, width)?;
                }
            }
        }
        for high in [false, true] {
            let pts: Vec<(f64, f64)> = binodal
                .iter()
                .filter_map(|b| if high { b.high } else { b.low }.map(|f| (b.omega, f)))
                .collect();
            if pts.len() >= 2 {
                draw_run(pts, md_line.0, md_line.1, md_line.2)?;
            }
        }
        let r = px(plot::MARKER_R);
        for row in rows {
            let c = chart.backend_coord(&(row.omega, row.f));
            let (mk, style) = match row.class {
                Class::PhaseSeparated => (Marker::Circle, red.filled()),
                Class::Annular => (Marker::Circle, red.stroke_width(px(2.0) as u32)),
                Class::Uncertain => (Marker::Cross, BLACK.stroke_width(px(2.0) as u32)),
                Class::Failed => (Marker::Triangle, grey.filled()),
            };
            plot::marker(&root, mk, c, r, style).map_err(|e| perr(&e))?;
        }
        plot::draw_legend(&legend_area, &entries, &legend_rows).map_err(|e| perr(&e))?;
        root.present().map_err(|e| perr(&e))?;
    }
    Ok(plot::shown_at(buf, size))
}

/// Classified points + hydrostatic borders at the spec's Λ on `omegas` →
/// `phase_diagram.svg`, `phase_diagram_borders.csv`,
/// `phase_diagram_binodal.csv` in `dir`. Returns a one-paragraph summary
/// (the inclusion check of the paper, with the offending points).
///
/// # Errors
/// Hydrostatic errors, [`SweepError::Plot`], [`SweepError::Io`].
pub fn write_phase_diagram(
    dir: &Path,
    rows: &[Classified],
    lambda: f64,
    setting: WallSetting,
    omegas: &[f64],
) -> Result<String, SweepError> {
    std::fs::create_dir_all(dir).map_err(|source| SweepError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let borders = instability_borders(omegas, lambda, setting)?;
    let binodal = estimate_binodal(rows);
    let meta = [
        ("written by", "validate merge (phase diagram)".to_string()),
        ("lambda", format!("{lambda}")),
        ("setting", setting.name().to_string()),
        ("commit", crate::harness::provenance::commit()),
    ];
    super::write_table(
        &dir.join("phase_diagram_borders.csv"),
        &borders_table(&borders, &meta),
    )?;
    super::write_table(
        &dir.join("phase_diagram_binodal.csv"),
        &binodal_table(&binodal, &meta),
    )?;
    draw_phase_diagram(
        &dir.join("phase_diagram.svg"),
        &format!(
            "Ω–f phase diagram, Λ = {lambda:.2} ({} setting)",
            setting.name()
        ),
        rows,
        &borders,
        &binodal,
    )?;
    let bad = annular_inside_instability(rows, &borders);
    let count = |c: Class| rows.iter().filter(|r| r.class == c).count();
    let mut s = format!(
        "{} grid points: {} phase separated, {} annular, {} uncertain, {} failed. ",
        rows.len(),
        count(Class::PhaseSeparated),
        count(Class::Annular),
        count(Class::Uncertain),
        count(Class::Failed)
    );
    if bad.is_empty() {
        s.push_str("Instability region inside the MD phase-separation region: yes (no annular point inside the hydrostatic k = 1 interval).");
    } else {
        let _ = write!(
            s,
            "Instability region inside the MD phase-separation region: NO, {} annular point(s) inside the k = 1 interval:",
            bad.len()
        );
        for (o, n, f) in bad {
            let _ = write!(s, " (Ω = {o}, N = {n}, f = {f:.4})");
        }
    }
    Ok(s)
}

/// Bisection on Ω for the onset of an interval `of(Ω)` (None below, Some
/// above), `steps` halvings of the bracket [stable, unstable]: `(Ω just
/// above the onset, the interval there)`.
pub fn onset(
    stable: f64,
    unstable: f64,
    steps: usize,
    of: impl Fn(f64) -> Result<Option<(f64, f64)>, crate::hydro::HydroError>,
) -> Result<(f64, (f64, f64)), crate::hydro::HydroError> {
    let (mut lo, mut hi) = (stable, unstable);
    let mut at_hi = of(hi)?.ok_or_else(|| crate::hydro::HydroError::NoBracket {
        what: "onset (upper end stable)".into(),
        lo,
        hi,
    })?;
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        match of(mid)? {
            Some(iv) => {
                hi = mid;
                at_hi = iv;
            }
            None => lo = mid,
        }
    }
    Ok((hi, at_hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn onset_bisection_finds_a_known_threshold() {
        let of = |o: f64| -> Result<Option<(f64, f64)>, crate::hydro::HydroError> {
            Ok((o > 2.7).then(|| (0.1 - (o - 2.7).sqrt(), 0.1 + (o - 2.7).sqrt())))
        };
        let (o, (lo, hi)) = onset(2.5, 3.0, 20, of).unwrap();
        assert!(o > 2.7 && o - 2.7 < 1e-6, "{o}");
        assert!(hi - lo < 2e-3);
        assert!(onset(2.5, 2.6, 20, of).is_err());
    }

    fn row(omega: f64, f: f64, class: Class) -> Classified {
        Classified {
            omega,
            n: (f * 1e4) as usize,
            f,
            seeds: 1,
            annular: 0,
            phase_separated: 0,
            failed: 0,
            class,
            max_location: 0.0,
            width_half_max: 0.0,
            a1_mean: 0.0,
            resolved: true,
        }
    }

    #[test]
    fn binodal_midpoints_and_inclusion_check() {
        use Class::*;
        let rows = vec![
            row(3.0, 0.05, Annular),
            row(3.0, 0.09, PhaseSeparated),
            row(3.0, 0.11, Uncertain),
            row(3.0, 0.15, Annular),
            row(4.0, 0.10, Annular),
            row(4.0, 0.12, Annular),
        ];
        let b = estimate_binodal(&rows);
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].omega, 3.0);
        assert!((b[0].low.unwrap() - 0.07).abs() < 1e-12);
        assert!((b[0].high.unwrap() - 0.13).abs() < 1e-12);
        let borders = [
            MarginalInterval {
                omega: 3.0,
                interval: Some((0.08, 0.12)),
            },
            MarginalInterval {
                omega: 5.0,
                interval: Some((0.06, 0.14)),
            },
        ];
        // Ω = 4: interval interpolated to (0.07, 0.13): both annular points inside.
        let bad = annular_inside_instability(&rows, &borders);
        assert_eq!(
            bad.iter().map(|b| b.2).collect::<Vec<_>>(),
            vec![0.10, 0.12]
        );
        let stable_gap = [
            MarginalInterval {
                omega: 3.0,
                interval: Some((0.08, 0.12)),
            },
            MarginalInterval {
                omega: 5.0,
                interval: None,
            },
        ];
        assert!(annular_inside_instability(&rows, &stable_gap).is_empty());
    }
    #[test]
    fn lines_are_broken_where_undefined_and_written_long_format() {
        let pts = vec![
            (2.0, None, None),
            (3.0, Some(0.1), Some(0.11)),
            (4.0, Some(0.05), None),
            (5.0, Some(0.04), Some(0.12)),
        ];
        let low = side_runs(&pts, false);
        assert_eq!(low, vec![vec![(3.0, 0.1), (4.0, 0.05), (5.0, 0.04)]]);
        let high = side_runs(&pts, true);
        assert_eq!(high, vec![vec![(3.0, 0.11)], vec![(5.0, 0.12)]]);
        let line = HydroLine {
            kind: LineKind::Binodal,
            label: "b".into(),
            points: pts,
        };
        let csv = String::from_utf8(lines_csv(std::slice::from_ref(&line))).unwrap();
        assert_eq!(
            csv,
            "line,omega [1],f_low [1],f_high [1]\nbinodal,2,,\nbinodal,3,0.1,0.11\nbinodal,4,0.05,\nbinodal,5,0.04,0.12\n"
        );
        let m = HydroLine::marginal(&[
            MarginalInterval {
                omega: 4.0,
                interval: Some((0.05, 0.11)),
            },
            MarginalInterval {
                omega: 3.0,
                interval: None,
            },
        ]);
        assert_eq!(
            m.points,
            vec![(3.0, None, None), (4.0, Some(0.05), Some(0.11))]
        );
    }

    #[test]
    fn svg_has_every_class_and_line_in_its_legend_and_is_deterministic() {
        use Class::*;
        let rows = vec![
            row(3.0, 0.05, Annular),
            row(3.0, 0.10, PhaseSeparated),
            row(4.0, 0.11, Uncertain),
            row(4.0, 0.15, Failed),
        ];
        let lines = [
            HydroLine::marginal(&[
                MarginalInterval {
                    omega: 3.0,
                    interval: Some((0.099, 0.114)),
                },
                MarginalInterval {
                    omega: 4.0,
                    interval: Some((0.056, 0.111)),
                },
            ]),
            HydroLine {
                kind: LineKind::Spinodal,
                label: "spinodal".into(),
                points: vec![(3.0, Some(0.07), Some(0.13)), (4.0, Some(0.04), Some(0.12))],
            },
        ];
        let b = estimate_binodal(&rows);
        let svg = phase_diagram_svg("t", &rows, &lines, &b).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..40]);
        for label in [
            "instability borders",
            "spinodal",
            "MD phase separated",
            "MD annular",
            "MD uncertain",
            "MD failed",
        ] {
            assert!(svg.contains(label), "{label} missing");
        }
        assert_eq!(svg, phase_diagram_svg("t", &rows, &lines, &b).unwrap());
        // Issue 26: text ≥ 7 pt at one column's width.
        let min = crate::plot::pt_px(crate::plot::MIN_TEXT_PT, crate::plot::SIZE.0 as f64);
        for f in crate::plot::tests::font_sizes(&svg) {
            assert!(f >= min, "{f} px < {min} px");
        }
    }

    /// Issue 26: the Ω axis is fitted to where there is something to
    /// draw: a line undefined at Ω = 1 (no instability there) does not
    /// start the axis at 1 when the data start at 3.
    #[test]
    fn omega_axis_starts_where_the_data_do() {
        let rows = vec![
            row(3.0, 0.05, Class::Annular),
            row(5.0, 0.1, Class::Annular),
        ];
        let line = HydroLine::marginal(&[
            MarginalInterval {
                omega: 1.0,
                interval: None,
            },
            MarginalInterval {
                omega: 4.0,
                interval: Some((0.06, 0.1)),
            },
        ]);
        let (omin, omax, _) = data_range(&rows, &[line]);
        assert_eq!((omin, omax), (3.0, 5.0));
    }
}
