//! Figs. 5, 6, 7 and 10 of `validate figures`, from the record-only golden
//! tables of the paper's MD scenes ([`crate::scenes`] `paper_md_main_full`:
//! `fig5_snapshots`, `fig6_snapshots`, `fig6_a1`, `fig6_com`, `fig7_p1`;
//! `paper_md_fig10_full`: `p1`, `snapshots`). No MD is run. Each table's
//! rows name their run by `omega [1]`, `n [1]`; runs keep the table's
//! order, which is the figure's panel order.
use super::figures::{Figure, Table, bad, csv_source, read_table, series};
use crate::Error;
use crate::harness::scene::{Plot, Series};
use crate::hydro::WallSetting;
use crate::scenes::paper_md::figures as paper_figures;
use std::path::{Path, PathBuf};

const MAIN: &str = "paper_md_main_full";
const FIG10: &str = "paper_md_fig10_full";

/// A run of a table, `(Ω, N)`, and its row indices.
type Run = ((f64, usize), Vec<usize>);

/// The rows of each run of a table, in order.
fn runs(t: &Table, p: &Path) -> Result<Vec<Run>, Error> {
    let (om, n) = (t.col("omega [1]", p)?, t.col("n [1]", p)?);
    let mut out: Vec<Run> = Vec::new();
    for i in 0..om.len() {
        let key = (om[i], n[i] as usize);
        match out.last_mut() {
            Some((k, rows)) if *k == key => rows.push(i),
            _ => out.push((key, vec![i])),
        }
    }
    if out.is_empty() {
        return Err(bad(p, "no rows"));
    }
    Ok(out)
}

fn label((omega, n): (f64, usize)) -> String {
    format!("Ω = {omega}, N = {n}")
}

/// The golden table `{scene}__{name}.csv`.
fn table(golden: &Path, scene: &str, name: &str) -> Result<(Table, PathBuf), Error> {
    let p = golden.join(format!("{scene}__{name}.csv"));
    Ok((read_table(&p)?, p))
}

/// One series per run of columns `x`, `y` (and `err`) of a table.
fn run_series(
    t: &Table,
    p: &Path,
    (x, y, err): (&str, &str, Option<&str>),
    points: bool,
    keep: impl Fn((f64, usize)) -> bool,
) -> Result<Vec<Series>, Error> {
    let (xs, ys) = (t.col(x, p)?, t.col(y, p)?);
    let es = err.map(|e| t.col(e, p)).transpose()?;
    Ok(runs(t, p)?
        .into_iter()
        .filter(|(k, _)| keep(*k))
        .map(|(k, rows)| {
            let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
            series(
                &label(k),
                pick(&xs),
                pick(&ys),
                es.as_ref().map(|e| pick(e)),
                points,
            )
        })
        .collect())
}

/// The P_1 plot of a table's runs at `omega` (`None`: all runs), drawn as
/// the scene draws it ([`paper_figures::p1_plot_of`]).
fn p1_plot(
    name: &str,
    title: &str,
    t: &Table,
    p: &Path,
    omega: Option<f64>,
) -> Result<Plot, Error> {
    let series = run_series(
        t,
        p,
        ("a1sq [1]", "p1 [1]", Some("p1_err [1]")),
        true,
        |k| omega.is_none_or(|o| k.0 == o),
    )?;
    Ok(paper_figures::p1_plot_of(name, title, series))
}

/// The snapshot panels of a table, one SVG each (disks to scale,
/// R_int = 22, thermal inner wall red; one picture per file, so each is
/// readable at one column's width), captioned `{fig}({letter})`.
fn snapshot_panels(t: &Table, p: &Path, fig: &str) -> Result<Vec<(char, String)>, Error> {
    let (x, y, time) = (
        t.col("x [d]", p)?,
        t.col("y [d]", p)?,
        t.col("t [d/sqrt(T_0/m)]", p)?,
    );
    let mut pictures = Vec::new();
    for (i, (k, rows)) in runs(t, p)?.into_iter().enumerate() {
        let letter = char::from(b'a' + i as u8);
        let pos: Vec<[f64; 2]> = rows.iter().map(|&j| [x[j], y[j]]).collect();
        let r_int = crate::paper::R_INT;
        let svg = crate::plot::disk_picture::disk_picture_svg(
            &pos,
            1.0,
            r_int,
            r_int * k.0,
            Some(WallSetting::Main),
            &format!("{fig}({letter}): {} (t = {:.1})", label(k), time[rows[0]]),
        )
        .map_err(|e| bad(p, e))?;
        pictures.push((letter, svg));
    }
    Ok(pictures)
}

/// The MD figures: plots (written by the caller with their CSVs) and the
/// snapshot panels written here (`fig5a.svg` …, `fig6a_snapshot.svg` …,
/// `fig10a_snapshot.svg` …) with their index rows.
///
/// # Errors
/// Bad input (exit 2) when a golden table is missing or malformed; i/o.
pub fn figures(golden: &Path, out: &Path) -> Result<(Vec<Figure>, Vec<String>), Error> {
    let mut plots = Vec::new();
    let mut rows = Vec::new();
    let panels = [
        (
            MAIN,
            "fig5_snapshots",
            "fig5",
            "",
            "Fig. 5",
            "Fig. 5 snapshots, disks to scale",
        ),
        (
            MAIN,
            "fig6_snapshots",
            "fig6",
            "_snapshot",
            "Fig. 6",
            "Fig. 6 (left column) snapshots",
        ),
        (
            FIG10,
            "snapshots",
            "fig10",
            "_snapshot",
            "Fig. 10",
            "Fig. 10 (μ_w = 0.99) snapshots",
        ),
    ];
    for (scene, name, stem, suffix, fig, what) in panels {
        let (t, p) = table(golden, scene, name)?;
        let mut links = Vec::new();
        for (letter, svg) in snapshot_panels(&t, &p, fig)? {
            let file = format!("{stem}{letter}{suffix}");
            let path = out.join(format!("{file}.svg"));
            crate::io::write_atomic(&path, svg.as_bytes())
                .map_err(|e| crate::harness::HarnessError::io(&path, e))?;
            links.push(format!("[{file}]({file}.svg)"));
        }
        rows.push(format!(
            "| {} | {what} | {} |",
            links.join(" "),
            csv_source(&p, &t)
        ));
    }
    let (t, p) = table(golden, MAIN, "fig6_com")?;
    let com = run_series(&t, &p, ("x_com [d]", "y_com [d]", None), false, |_| true)?;
    plots.push((
        paper_figures::fig6_com_plot(com),
        "Fig. 6 (middle column) centre-of-mass trajectories".into(),
        csv_source(&p, &t),
    ));
    let (t, p) = table(golden, MAIN, "fig6_a1")?;
    let a1 = run_series(
        &t,
        &p,
        ("cpp [collisions per disk]", "a1sq [1]", None),
        false,
        |_| true,
    )?;
    plots.push((
        paper_figures::fig6_a1_plot(a1),
        "Fig. 6 (right column) A_1²/a_0² time series".into(),
        csv_source(&p, &t),
    ));
    let (t, p) = table(golden, MAIN, "fig7_p1")?;
    for omega in [3.0, 5.0] {
        plots.push((
            p1_plot(
                &format!("fig7_omega{omega}"),
                &format!("Fig. 7: P_1(A_1²/a_0²) at Ω = {omega}"),
                &t,
                &p,
                Some(omega),
            )?,
            format!("Fig. 7 P_1 histograms at Ω = {omega}"),
            csv_source(&p, &t),
        ));
    }
    let (t, p) = table(golden, FIG10, "p1")?;
    plots.push((
        p1_plot(
            "fig10_p1",
            "Fig. 10, μ_w = 0.99: P_1(A_1²/a_0²)",
            &t,
            &p,
            None,
        )?,
        "Fig. 10 (μ_w = 0.99) P_1 histograms".into(),
        csv_source(&p, &t),
    ));
    Ok((plots, rows))
}
