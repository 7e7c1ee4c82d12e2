//! The Ω–f phase diagram (paper Fig. 8) from classified sweep points, with
//! the hydrostatic instability borders of the k = 1 mode overlaid.
//!
//! ```text
//! instability region at Ω:  f_min(Ω) < f < f_max(Ω),   (f_min, f_max) = stability::marginal_interval(Ω, Λ, k = 1)
//! ```
//! Axes as in the paper: f horizontal, Ω vertical. Filled circles: phase
//! separated; hollow circles: annular; crosses: uncertain (seeds disagree).
//! The estimated binodal (dashed) joins, at each Ω, the midpoints between
//! the outermost phase-separated points and their annular neighbours.
//!
//! # References
//! The paper, Sec. III, Fig. 8.
use super::SweepError;
use super::merge::{Class, Classified};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::hydro::stability;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Accuracy of the overlaid borders (relative; far below the plot's resolution).
pub const BORDER_RTOL: f64 = 1e-6;

/// The k = 1 instability interval at one Ω.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Border {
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
) -> Result<Vec<Border>, SweepError> {
    omegas
        .iter()
        .map(|&omega| {
            let p = HydroParams::new(omega, lambda, setting)?;
            Ok(Border {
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
    borders: &[Border],
) -> Vec<(f64, usize, f64)> {
    rows.iter()
        .filter(|r| r.class == Class::Annular)
        .filter(|r| interval_at(borders, r.omega).is_some_and(|(lo, hi)| r.f > lo && r.f < hi))
        .map(|r| (r.omega, r.n, r.f))
        .collect()
}

/// The interval at Ω, linear between neighbouring computed borders (both
/// must be unstable), exact at a computed Ω.
fn interval_at(borders: &[Border], omega: f64) -> Option<(f64, f64)> {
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

/// CSV of the borders: `omega,f_min,f_max` (empty cells where stable).
pub fn borders_csv(borders: &[Border]) -> Vec<u8> {
    let mut s = String::from("omega,f_min,f_max\n");
    for b in borders {
        match b.interval {
            Some((lo, hi)) => {
                let _ = writeln!(s, "{},{lo},{hi}", b.omega);
            }
            None => {
                let _ = writeln!(s, "{},,", b.omega);
            }
        }
    }
    s.into_bytes()
}

/// CSV of the binodal estimate: `omega,f_low,f_high`.
pub fn binodal_csv(b: &[Binodal]) -> Vec<u8> {
    let mut s = String::from("omega,f_low,f_high\n");
    let o = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
    for x in b {
        let _ = writeln!(s, "{},{},{}", x.omega, o(x.low), o(x.high));
    }
    s.into_bytes()
}

/// Draw the phase diagram SVG at `path`.
///
/// # Errors
/// [`SweepError::Plot`] if the backend fails.
pub fn draw_phase_diagram(
    path: &Path,
    title: &str,
    rows: &[Classified],
    borders: &[Border],
    binodal: &[Binodal],
) -> Result<(), SweepError> {
    let perr = |e: &dyn std::fmt::Display| SweepError::Plot {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let mut fmax: f64 = 0.0;
    let (mut omin, mut omax) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in rows {
        fmax = fmax.max(r.f);
        omin = omin.min(r.omega);
        omax = omax.max(r.omega);
    }
    for b in borders {
        if let Some((_, hi)) = b.interval {
            fmax = fmax.max(hi);
        }
        omin = omin.min(b.omega);
        omax = omax.max(b.omega);
    }
    if !omin.is_finite() {
        (omin, omax, fmax) = (1.0, 2.0, 1.0);
    }
    let fpad = 0.05 * fmax.max(1e-3);
    let opad = 0.05 * (omax - omin).max(0.1);
    let root = SVGBackend::new(path, (760, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| perr(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(56)
        // Headroom above the data for the legend.
        .build_cartesian_2d(0.0..(fmax + fpad), (omin - opad)..(omax + 6.0 * opad))
        .map_err(|e| perr(&e))?;
    chart
        .configure_mesh()
        .x_desc("f")
        .y_desc("Ω")
        .draw()
        .map_err(|e| perr(&e))?;
    // Hydrostatic borders: f_min(Ω) and f_max(Ω) as one closed curve over
    // the contiguous unstable Ω runs.
    let mut runs: Vec<Vec<(f64, f64, f64)>> = vec![Vec::new()];
    for b in borders {
        match b.interval {
            Some((lo, hi)) => runs.last_mut().expect("non-empty").push((b.omega, lo, hi)),
            None => {
                if !runs.last().expect("non-empty").is_empty() {
                    runs.push(Vec::new());
                }
            }
        }
    }
    // Each border as its own line (joining them at the ends of the Ω grid
    // would draw borders that were not computed).
    let mut labelled = false;
    for run in runs.iter().filter(|r| !r.is_empty()) {
        for side in [0, 1] {
            let pts: Vec<(f64, f64)> = run
                .iter()
                .map(|&(o, lo, hi)| (if side == 0 { lo } else { hi }, o))
                .collect();
            let s = chart
                .draw_series(LineSeries::new(pts, BLACK.stroke_width(2)))
                .map_err(|e| perr(&e))?;
            if !labelled {
                s.label("hydrostatic k = 1 instability borders f_min(Ω), f_max(Ω)")
                    .legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 16, y)], BLACK.stroke_width(2))
                    });
                labelled = true;
            }
        }
    }
    // Binodal estimate, dashed.
    let blue = RGBColor(30, 90, 200);
    for side in [0, 1] {
        let pts: Vec<(f64, f64)> = binodal
            .iter()
            .filter_map(|b| if side == 0 { b.low } else { b.high }.map(|f| (f, b.omega)))
            .collect();
        if pts.len() >= 2 {
            let s = chart
                .draw_series(DashedLineSeries::new(pts, 6, 4, blue.stroke_width(2)))
                .map_err(|e| perr(&e))?;
            if side == 0 {
                s.label("estimated binodal (MD)").legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], blue.stroke_width(2))
                });
            }
        }
    }
    let red = RGBColor(200, 30, 30);
    let pick = |c: Class| {
        rows.iter()
            .filter(move |r| r.class == c)
            .map(|r| (r.f, r.omega))
    };
    chart
        .draw_series(pick(Class::PhaseSeparated).map(|p| Circle::new(p, 5, red.filled())))
        .map_err(|e| perr(&e))?
        .label("phase separated (P_1 maximum away from 0)")
        .legend(move |(x, y)| Circle::new((x + 8, y), 5, red.filled()));
    chart
        .draw_series(pick(Class::Annular).map(|p| Circle::new(p, 5, red.stroke_width(2))))
        .map_err(|e| perr(&e))?
        .label("annular (P_1 maximum at 0)")
        .legend(move |(x, y)| Circle::new((x + 8, y), 5, red.stroke_width(2)));
    chart
        .draw_series(pick(Class::Uncertain).map(|p| Cross::new(p, 6, BLACK.stroke_width(2))))
        .map_err(|e| perr(&e))?
        .label("uncertain (seeds disagree)")
        .legend(|(x, y)| Cross::new((x + 8, y), 6, BLACK.stroke_width(2)));
    if rows.iter().any(|r| r.class == Class::Failed) {
        chart
            .draw_series(
                pick(Class::Failed)
                    .map(|p| TriangleMarker::new(p, 5, RGBColor(128, 128, 128).filled())),
            )
            .map_err(|e| perr(&e))?
            .label("failed (no P_1)")
            .legend(|(x, y)| TriangleMarker::new((x + 8, y), 5, RGBColor(128, 128, 128).filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| perr(&e))?;
    root.present().map_err(|e| perr(&e))?;
    Ok(())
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
    super::write_file(
        &dir.join("phase_diagram_borders.csv"),
        &borders_csv(&borders),
    )?;
    super::write_file(
        &dir.join("phase_diagram_binodal.csv"),
        &binodal_csv(&binodal),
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

#[cfg(test)]
mod tests {
    use super::*;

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
            Border {
                omega: 3.0,
                interval: Some((0.08, 0.12)),
            },
            Border {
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
            Border {
                omega: 3.0,
                interval: Some((0.08, 0.12)),
            },
            Border {
                omega: 5.0,
                interval: None,
            },
        ];
        assert!(annular_inside_instability(&rows, &stable_gap).is_empty());
    }
}
