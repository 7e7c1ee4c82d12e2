//! Fig. 8 of `validate figures`, from the stored full-suite goldens only
//! (no MD, no 2-D solve): the Ω–f phase diagram at Λ = 81.09 (main
//! setting) with
//! * the MD grid points by their P₁ class (`paper_fig8_phase_diagram`'s
//!   classification text) and the dense-side points of
//!   `paper_md_dense_border_full`;
//! * the hydrostatic k = 1 marginal borders and the spinodal with their
//!   onsets (the scalars `marginal_{low,high}_omega*`, `*_onset` of
//!   `paper_fig8_phase_diagram`) and the 2-D hydrostatic binodal
//!   (`paper_fig8_phase_diagram`'s `binodal_*` scalars);
//! * the MD binodal: on the dilute side the refined border of
//!   `paper_md_dilute_border_full` (the midpoint of its bracket), on the
//!   dense side the estimate from the points (midpoint between the last
//!   separated and the first annular N).
//!
//! f of an MD point is the paper's f = N/(π n_c R_int²(Ω² − 1)), R_int = 22.
use super::figures::{bad, read_scalar_file, scalar_source};
use crate::Error;
use crate::harness::golden::ScalarFile;
use crate::sweep::merge::{Class, Classified};
use crate::sweep::phase::{self, Binodal, HydroLine, LineKind};
use std::path::Path;

/// The golden files Fig. 8 is drawn from.
const FIG8: &str = "paper_fig8_phase_diagram.json";
const DILUTE: &str = "paper_md_dilute_border_full.json";
const DENSE: &str = "paper_md_dense_border_full.json";

/// An MD point of `n` disks at `omega` seen `separated` times in `seeds`.
fn point(omega: f64, n: usize, seeds: usize, separated: usize) -> Classified {
    let class = match (separated, seeds) {
        (_, 0) => Class::Failed,
        (0, _) => Class::Annular,
        (s, t) if s == t => Class::PhaseSeparated,
        _ => Class::Uncertain,
    };
    Classified {
        omega,
        n,
        f: crate::units::f_of_n(n, crate::paper::R_INT, omega),
        seeds,
        annular: seeds - separated,
        phase_separated: separated,
        failed: 0,
        class,
        max_location: f64::NAN,
        width_half_max: f64::NAN,
        a1_mean: f64::NAN,
        resolved: true,
    }
}

/// The points of a classification text
/// `Ω=3 N=700 annular (0/2 separated); …`.
///
/// # Errors
/// A malformed entry (named).
pub fn parse_classification(text: &str) -> Result<Vec<Classified>, String> {
    let mut out = Vec::new();
    for entry in text.split(';').map(str::trim).filter(|e| !e.is_empty()) {
        let err = || format!("classification entry {entry:?}");
        let mut words = entry.split_whitespace();
        let omega = words
            .next()
            .and_then(|w| w.strip_prefix("Ω="))
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or_else(err)?;
        let n = words
            .next()
            .and_then(|w| w.strip_prefix("N="))
            .and_then(|v| v.parse::<usize>().ok())
            .ok_or_else(err)?;
        let counts = entry
            .split_once('(')
            .and_then(|(_, r)| r.split_once(' '))
            .and_then(|(c, _)| c.split_once('/'))
            .and_then(|(s, t)| Some((s.parse::<usize>().ok()?, t.parse::<usize>().ok()?)))
            .ok_or_else(err)?;
        out.push(point(omega, n, counts.1, counts.0));
    }
    Ok(out)
}

/// The dense-border states `o5_n11500_state = annular | phase_separated`.
fn dense_points(f: &ScalarFile) -> Vec<Classified> {
    f.texts
        .iter()
        .filter_map(|(k, v)| {
            let rest = k.strip_prefix('o')?.strip_suffix("_state")?;
            let (o, n) = rest.split_once("_n")?;
            let separated = match v.as_str() {
                "phase_separated" => 1,
                "annular" => 0,
                _ => return None,
            };
            Some(point(o.parse().ok()?, n.parse().ok()?, 1, separated))
        })
        .collect()
}

/// One hydrostatic line from the scalars `{name}_{low,high}_omega{Ω}` at
/// `omegas` and its onset `{name}_{low,high}_onset` at `{name}_onset_omega`.
fn line(f: &ScalarFile, name: &str, omegas: &[f64], kind: LineKind, label: &str) -> HydroLine {
    let get = |k: String| f.scalars.get(&k).map(|s| s.value);
    let mut points: Vec<(f64, Option<f64>, Option<f64>)> = omegas
        .iter()
        .map(|&o| {
            (
                o,
                get(format!("{name}_low_omega{o}")),
                get(format!("{name}_high_omega{o}")),
            )
        })
        .collect();
    if let Some(o) = get(format!("{name}_onset_omega")) {
        points.push((
            o,
            get(format!("{name}_low_onset")),
            get(format!("{name}_high_onset")),
        ));
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    HydroLine {
        kind,
        label: label.into(),
        points,
    }
}

/// The refined dilute MD border at each Ω: the midpoint of the bracket
/// `dilute_border_omega{Ω} = (f_a, f_b)`.
fn dilute_borders(f: &ScalarFile) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = f
        .texts
        .iter()
        .filter_map(|(k, v)| {
            let o: f64 = k.strip_prefix("dilute_border_omega")?.parse().ok()?;
            let (a, b) = v
                .trim()
                .strip_prefix('(')?
                .strip_suffix(')')?
                .split_once(',')?;
            let (a, b): (f64, f64) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
            Some((o, 0.5 * (a + b)))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// What Fig. 8 is drawn from: the points, the lines, the MD binodal and
/// the provenance line of each source.
pub struct Fig8 {
    /// MD points.
    pub rows: Vec<Classified>,
    /// Hydrostatic lines.
    pub lines: Vec<HydroLine>,
    /// MD binodal (dilute side refined).
    pub binodal: Vec<Binodal>,
    /// `file (scene; commit; date)` of each golden used.
    pub sources: Vec<String>,
}

/// Read Fig. 8's data from the goldens in `golden`.
///
/// # Errors
/// Bad input (exit 2) when a golden is missing or malformed.
pub fn load(golden: &Path) -> Result<Fig8, Error> {
    let fig8 = read_scalar_file(golden, FIG8)?;
    let dilute = read_scalar_file(golden, DILUTE)?;
    let dense = read_scalar_file(golden, DENSE)?;
    let class = fig8
        .texts
        .get("classification")
        .ok_or_else(|| bad(&golden.join(FIG8), "no classification text"))?;
    let mut rows = parse_classification(class).map_err(|e| bad(&golden.join(FIG8), e))?;
    rows.extend(dense_points(&dense));
    let omegas: Vec<f64> = fig8.provenance.parameters["hydro_omegas"]
        .as_array()
        .map(|a| a.iter().filter_map(|v| v.as_f64()).collect())
        .unwrap_or_default();
    if omegas.is_empty() {
        return Err(bad(&golden.join(FIG8), "no hydro_omegas in its parameters"));
    }
    let lines = vec![
        line(
            &fig8,
            "spinodal",
            &omegas,
            LineKind::Spinodal,
            "spinodal f₁(Ω), f₂(Ω) (∂P/∂f = 0)",
        ),
        line(
            &fig8,
            "marginal",
            &omegas,
            LineKind::Marginal,
            "hydrostatic k = 1 instability borders f_min(Ω), f_max(Ω)",
        ),
        line(
            &fig8,
            "binodal",
            &omegas,
            LineKind::Binodal,
            "hydrostatic binodal (2-D, 40×32: fold or marginal point)",
        ),
    ];
    let refined = dilute_borders(&dilute);
    let mut binodal = phase::estimate_binodal(&rows);
    for b in &mut binodal {
        b.low = refined
            .iter()
            .find(|(o, _)| *o == b.omega)
            .map(|&(_, f)| f)
            .or(b.low);
    }
    Ok(Fig8 {
        rows,
        lines,
        binodal,
        sources: vec![
            scalar_source(FIG8, &fig8),
            scalar_source(DILUTE, &dilute),
            scalar_source(DENSE, &dense),
        ],
    })
}

/// Write `fig8.svg` and its tables (`fig8_points.csv`, `fig8_lines.csv`,
/// `fig8_binodal.csv`, the crate's dialect with `.csv.json` sidecars; `python3
/// ci/plot.py fig8_points.csv` redraws the figure) into `out`; the row of
/// the index.
///
/// # Errors
/// Bad input as [`load`]; plot or i/o errors (exit 1).
pub fn write(golden: &Path, out: &Path) -> Result<String, Error> {
    let d = load(golden)?;
    let svg = phase::phase_diagram_svg(
        &format!(
            "Fig. 8: Ω–f phase diagram, Λ = {:.2} (main setting)",
            crate::paper::LAMBDA
        ),
        &d.rows,
        &d.lines,
        &d.binodal,
    )?;
    let p = out.join("fig8.svg");
    crate::io::write_atomic(&p, svg.as_bytes())
        .map_err(|e| crate::harness::HarnessError::io(&p, e))?;
    let meta = [
        ("written by", "validate figures".to_string()),
        ("plot", "fig8".to_string()),
        ("drawn from", d.sources.join(" and ").replace('`', "")),
        (
            "f",
            "f = N/(pi n_c R_int^2 (Omega^2 - 1)), R_int = 22: the paper's area fraction of an MD point".to_string(),
        ),
    ];
    let tables = [
        (
            "fig8_points.csv",
            crate::sweep::merge::classification_table(&d.rows, &meta),
        ),
        ("fig8_lines.csv", phase::lines_table(&d.lines, &meta)),
        ("fig8_binodal.csv", phase::binodal_table(&d.binodal, &meta)),
    ];
    for (name, t) in tables {
        let p = out.join(name);
        crate::table::write(&p, &t).map_err(|e| crate::harness::HarnessError::io(&p, e))?;
    }
    Ok(format!(
        "| [fig8](fig8.svg) | Fig. 8 phase diagram: MD points by P₁ class (dense-side points of the dense-border scene included), hydrostatic k = 1 borders, spinodal, 2-D binodal, MD binodal (dilute side: the refined border's bracket midpoint; dense side: estimated from the points); tables `fig8_points.csv`, `fig8_lines.csv`, `fig8_binodal.csv` | {} |",
        d.sources.join("<br>")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classification_text_parses_and_bad_entries_are_named() {
        let rows = parse_classification(
            "Ω=3 N=700 annular (0/2 separated); Ω=4 N=1200 phase_separated (2/2 separated); Ω=5 N=9 uncertain (1/2 separated);",
        )
        .unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(
            (rows[0].omega, rows[0].n, rows[0].class),
            (3.0, 700, Class::Annular)
        );
        assert_eq!(rows[1].class, Class::PhaseSeparated);
        assert_eq!(rows[2].class, Class::Uncertain);
        let f = crate::units::f_of_n(700, 22.0, 3.0);
        assert_eq!(rows[0].f, f);
        let e = parse_classification("Ω=3 N=seven annular (0/2 separated)").unwrap_err();
        assert!(e.contains("N=seven"), "{e}");
    }
}
