//! Figure pieces built from finished [`CaseRun`]s: snapshot pictures and
//! XYZ files, P_1 plots, the P_1-maximum classification check, the
//! centre-of-mass and A_1²/a_0² time-series plots (Fig. 6), and the
//! error-against-run-time rows of ⟨A_1²/a_0²⟩.
use super::cases::{CaseRun, Lengths};
use crate::harness::{
    Artifact, Check, GoldenItem, GoldenRule, Plot, Reference, Rule, SceneOutput, Series, Source,
    Value, WorkPoint,
};
use crate::md::observables::spectrum::SpectrumResult;

/// The paper's sampling interval of the Fig. 6 time series, in collisions
/// per particle.
pub const FIG6_EVERY_CPP: f64 = 150.0;

/// The state of a case by the paper's criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// Maximum of P_1 at zero.
    Annular,
    /// Maximum of P_1 away from zero.
    Separated,
}

impl State {
    /// "annular" / "phase separated".
    pub fn label(self) -> &'static str {
        match self {
            State::Annular => "annular",
            State::Separated => "phase separated",
        }
    }

    /// The state a run's P_1 shows.
    pub fn of(run: &CaseRun) -> Self {
        if run.p1.max_at_zero {
            State::Annular
        } else {
            State::Separated
        }
    }
}

/// A one-line summary of a run's P_1: maximum, width at half maximum,
/// ⟨A_1²/a_0²⟩ and its sample count.
pub fn p1_summary(run: &CaseRun) -> String {
    let p = &run.p1;
    format!(
        "{}: P_1 maximum at {:.3} ({}), width at half maximum {:.3} (± bin width {}), ⟨A_1²/a_0²⟩ = {:.4} ± {:.4} (τ_int = {:.1} samples, uniform baseline 4/N = {:.4}), {} samples; {}",
        run.case.label(),
        p.max_location,
        State::of(run).label(),
        p.width_half_max,
        p.bin_width,
        p.mean.value,
        p.mean.error,
        p.mean.tau_int,
        p.uniform_baseline,
        p.samples,
        run.case.hydro_position(run.perturbation)
    )
}

/// The check "the P_1 maximum says `expected`", sourced to `source` (the
/// paper's statement this reproduces).
pub fn classification_check(name: &str, run: &CaseRun, expected: State, source: &str) -> Check {
    let claim = match expected {
        State::Annular => "maximum of P_1 at zero (annular)",
        State::Separated => "maximum of P_1 away from zero (phase separated)",
    };
    Check::statement(
        format!("{name}: {claim}"),
        State::of(run) == expected,
        p1_summary(run),
        Source::Literature(source.to_string()),
    )
    .timed(run.seconds)
}

/// The P_1 histogram of a run as a plot series (points with error bars).
pub fn p1_series(run: &CaseRun) -> Series {
    Series {
        label: run.case.label(),
        x: run.p1.bins.clone(),
        y: run.p1.density.clone(),
        err: Some(run.p1.error.clone()),
        points: true,
        colour: None,
    }
}

/// A P_1 plot of several runs.
pub fn p1_plot(name: &str, title: &str, runs: &[&CaseRun]) -> Plot {
    p1_plot_of(name, title, runs.iter().map(|r| p1_series(r)).collect())
}

/// A P_1 plot of `series` (the report's and `validate figures`' look).
pub fn p1_plot_of(name: &str, title: &str, series: Vec<Series>) -> Plot {
    Plot {
        name: name.into(),
        title: title.into(),
        x_label: "A_1²/a_0² [1]".into(),
        y_label: "P_1(A_1²/a_0²) [1]".into(),
        log_x: false,
        log_y: false,
        series,
    }
}

/// Fig. 6's middle column: centre-of-mass trajectories ([`com_series`]).
pub fn fig6_com_plot(series: Vec<Series>) -> Plot {
    Plot {
        name: "fig6_com".into(),
        title:
            "Fig. 6 (middle column): centre-of-mass trajectories, every 150 collisions per particle"
                .into(),
        x_label: "x_com [d]".into(),
        y_label: "y_com [d]".into(),
        log_x: false,
        log_y: false,
        series,
    }
}

/// Fig. 6's right column: A_1²/a_0² series ([`a1_time_series`]).
pub fn fig6_a1_plot(series: Vec<Series>) -> Plot {
    Plot {
        name: "fig6_a1".into(),
        title: "Fig. 6 (right column): A_1²/a_0² every 150 collisions per particle".into(),
        x_label: "collisions per particle after the warm-up [1]".into(),
        y_label: "A_1²/a_0² [1]".into(),
        log_x: false,
        log_y: false,
        series,
    }
}

/// The snapshot of a run as a to-scale SVG picture and an extended-XYZ
/// frame (artifacts `{name}_picture.svg`, `{name}_frame.xyz`).
///
/// # Errors
/// Text for the report when the run has no frame or the picture's inputs
/// are invalid.
pub fn snapshot_artifacts(run: &CaseRun, name: &str, title: &str) -> Result<Vec<Artifact>, String> {
    let frame = run
        .frame
        .as_ref()
        .ok_or_else(|| format!("{}: the run kept no snapshot", run.case.key))?;
    let c = &run.case;
    let thermal = Some(c.setting);
    crate::plot::disk_picture::snapshot_artifacts(
        frame,
        c.r_int,
        c.r_int * c.omega,
        thermal,
        name,
        title,
    )
}

/// The check that a snapshot frame holds N disks, each inside the
/// centre-accessible annulus R_int + ½ ≤ r ≤ R_ext − ½ (to 1e-9 d).
pub fn snapshot_check(run: &CaseRun) -> Check {
    let c = &run.case;
    let (lo, hi) = (c.r_int + 0.5 - 1e-9, c.r_int * c.omega - 0.5 + 1e-9);
    let (count, outside) = match &run.frame {
        Some(f) => (
            f.positions.len(),
            f.positions
                .iter()
                .filter(|p| {
                    let r = p[0].hypot(p[1]);
                    !(lo..=hi).contains(&r)
                })
                .count(),
        ),
        None => (0, 0),
    };
    Check::statement(
        format!("{}: snapshot holds N disks inside the walls", c.label()),
        count == c.n && outside == 0,
        format!(
            "{count} disks in the frame (N = {}), {outside} centres outside [{lo:.3}, {hi:.3}]",
            c.n
        ),
        Source::Analytic("hard disks between the walls".into()),
    )
}

/// The A_1²/a_0² series of a run thinned to one sample every
/// [`FIG6_EVERY_CPP`] (the paper's interval; `len.sample_every_cpp` must
/// divide it, else every sample is kept), against collisions per particle
/// since the warm-up.
pub fn a1_time_series(run: &CaseRun, len: &Lengths) -> Series {
    let ratio = FIG6_EVERY_CPP / len.sample_every_cpp;
    let stride = if (ratio - ratio.round()).abs() < 1e-9 && ratio >= 1.0 {
        ratio.round() as usize
    } else {
        1
    };
    let (x, y): (Vec<f64>, Vec<f64>) = run
        .p1
        .series
        .iter()
        .enumerate()
        .step_by(stride)
        .map(|(i, &a)| (i as f64 * len.sample_every_cpp, a))
        .unzip();
    Series {
        label: run.case.label(),
        x,
        y,
        err: None,
        points: false,
        colour: None,
    }
}

/// The centre-of-mass trajectory (x_com, y_com) of a run, thinned like
/// [`a1_time_series`].
pub fn com_series(run: &CaseRun, len: &Lengths) -> Option<Series> {
    let com = run.com.as_ref()?;
    let ratio = FIG6_EVERY_CPP / len.sample_every_cpp;
    let stride = if (ratio - ratio.round()).abs() < 1e-9 && ratio >= 1.0 {
        ratio.round() as usize
    } else {
        1
    };
    Some(Series {
        label: run.case.label(),
        x: com.x.iter().copied().step_by(stride).collect(),
        y: com.y.iter().copied().step_by(stride).collect(),
        err: None,
        points: false,
        colour: None,
    })
}

/// Error against run time of ⟨A_1²/a_0²⟩ of a run (¼, ½, all of the
/// series) and the note on whether 1/√t holds.
pub fn work_points(run: &CaseRun, len: &Lengths) -> (Vec<WorkPoint>, String) {
    super::super::md_common::work_rows(
        &format!("⟨A_1²/a_0²⟩ {}", run.case.label()),
        &run.p1.series,
        run.seconds,
        len.warmup_cpp,
        len.cpp,
    )
}

/// Golden pin of a run's ⟨A_1²/a_0²⟩ (statistical rule).
pub fn golden_mean(run: &CaseRun) -> GoldenItem {
    GoldenItem::Scalar {
        name: format!("{}_mean_a1_sq", run.case.key),
        value: Value::from(&run.p1.mean),
        rule: GoldenRule::Statistical,
    }
}

/// "collisions, TC" note of a run (no wall-clock numbers: notes are
/// byte-stable; the run times are in the work table).
pub fn cost_note(run: &CaseRun) -> String {
    format!(
        "{} (seed {}): {} collisions, TC-model elastic collisions: {}",
        run.case.label(),
        run.seed,
        run.collisions,
        run.tc_elastic
    )
}

/// Golden pin of a run's classification by the P_1 maximum (exact text):
/// robust to a changed event sequence, unlike a mean with a short run's
/// unreliable error bar.
pub fn golden_state(run: &CaseRun) -> GoldenItem {
    GoldenItem::Text {
        name: format!("{}_state", run.case.key),
        value: run.p1.classification.clone(),
    }
}

/// Table I entries of one run, k = 1, 2, 3: a CSV line
/// (`case,omega,n,k,ours,ours_error,paper,paper_error,deviation_sigma`),
/// the check "ours against the paper's ⟨A_k²⟩/a_0², ≤ 3σ combined" named
/// `{name}: ⟨A_k²⟩/a_0²`, and a statistical golden pin
/// `table_i_{tag}_k{k}`.
#[allow(clippy::too_many_arguments)]
pub fn table_i_entries(
    out: &mut SceneOutput,
    csv: &mut String,
    letter: &str,
    tag: &str,
    name: &str,
    run: &CaseRun,
    sp: &SpectrumResult,
    paper: &[(f64, f64); 3],
) {
    let ours: Vec<(f64, f64, String)> = (0..paper.len())
        .map(|k| {
            (
                sp.value[k],
                sp.error[k],
                format!(
                    "ours reliable: {}, n_eff = {:.0}",
                    sp.reliable[k], sp.n_eff[k]
                ),
            )
        })
        .collect();
    table_i_rows(
        out,
        csv,
        (letter, tag, name),
        &run.case,
        &ours,
        run.seconds,
        paper,
    );
}

/// The Table I checks, CSV rows and golden pins of one case from our
/// `(value, error, note)` per k = 1..3; `id` = (letter, golden tag, check
/// name prefix); `seconds` is the run time the checks report.
pub fn table_i_rows(
    out: &mut SceneOutput,
    csv: &mut String,
    (letter, tag, name): (&str, &str, &str),
    case: &super::cases::Case,
    ours: &[(f64, f64, String)],
    seconds: f64,
    paper: &[(f64, f64); 3],
) {
    for (k, (&(pv, pe), (v, e, note))) in paper.iter().zip(ours).enumerate() {
        let (v, e) = (*v, *e);
        let dev = (v - pv) / (e * e + pe * pe).sqrt();
        csv.push_str(&format!(
            "{letter},{},{},{},{v},{e},{pv},{pe},{dev:.3}\n",
            case.omega,
            case.n,
            k + 1
        ));
        out.checks.push(
            Check::compare(
                format!("{name}: ⟨A_{}²⟩/a_0²", k + 1),
                Value::new(v, e),
                Reference {
                    value: Value::new(pv, pe),
                    source: Source::Literature("paper Table I".into()),
                },
                Rule::Sigma {
                    k: crate::tol::SIGMA_PASS,
                },
            )
            .note(format!("deviation {dev:+.2}σ combined; {note}"))
            .timed(seconds),
        );
        out.golden.push(GoldenItem::Scalar {
            name: format!("table_i_{tag}_k{}", k + 1),
            value: Value::new(v, e),
            rule: GoldenRule::Statistical,
        });
    }
}

/// Figure data stored as golden tables, so that `validate figures`
/// redraws the MD figures with no MD (record-only: nothing compares
/// them; the statistical pins are the scalars). Every table has the
/// columns `omega [1]`, `n [1]` naming the run of each row, in the order
/// of `runs`.
pub mod stored {
    use super::{CaseRun, Lengths, a1_time_series, com_series};
    use crate::harness::{Column, GoldenItem, GoldenRule};

    fn table(name: &str, names: &[&str], rows: Vec<Vec<f64>>) -> GoldenItem {
        let columns = names
            .iter()
            .enumerate()
            .map(|(i, n)| Column {
                name: (*n).into(),
                values: rows.iter().map(|r| r[i]).collect(),
                rule: GoldenRule::RecordOnly,
                error_column: None,
            })
            .collect();
        GoldenItem::Table {
            name: name.into(),
            columns,
        }
    }

    fn id(run: &CaseRun) -> [f64; 2] {
        [run.case.omega, run.case.n as f64]
    }

    /// `{name}`: the P_1 histograms, `a1sq [1]`, `p1 [1]`, `p1_err [1]`.
    pub fn p1(name: &str, runs: &[&CaseRun]) -> GoldenItem {
        let mut rows = Vec::new();
        for r in runs {
            for i in 0..r.p1.bins.len() {
                rows.push(
                    [
                        id(r).as_slice(),
                        &[r.p1.bins[i], r.p1.density[i], r.p1.error[i]],
                    ]
                    .concat(),
                );
            }
        }
        table(
            name,
            &["omega [1]", "n [1]", "a1sq [1]", "p1 [1]", "p1_err [1]"],
            rows,
        )
    }

    /// `{name}`: the snapshot positions, `t [d/sqrt(T_0/m)]`, `x [d]`, `y [d]`
    /// (runs without a frame are left out).
    pub fn snapshots(name: &str, runs: &[&CaseRun]) -> GoldenItem {
        let mut rows = Vec::new();
        for r in runs {
            let Some(f) = &r.frame else { continue };
            for p in &f.positions {
                rows.push([id(r).as_slice(), &[f.time, p[0], p[1]]].concat());
            }
        }
        let cols = ["omega [1]", "n [1]", "t [d/sqrt(T_0/m)]", "x [d]", "y [d]"];
        table(name, &cols, rows)
    }

    /// `{name}`: the Fig. 6 A_1²/a_0² series ([`a1_time_series`]),
    /// `cpp [collisions per disk]`, `a1sq [1]`.
    pub fn a1_series(name: &str, runs: &[&CaseRun], len: &Lengths) -> GoldenItem {
        let mut rows = Vec::new();
        for r in runs {
            let s = a1_time_series(r, len);
            for (x, y) in s.x.iter().zip(&s.y) {
                rows.push([id(r).as_slice(), &[*x, *y]].concat());
            }
        }
        table(
            name,
            &[
                "omega [1]",
                "n [1]",
                "cpp [collisions per disk]",
                "a1sq [1]",
            ],
            rows,
        )
    }

    /// `{name}`: the Fig. 6 centre-of-mass trajectories ([`com_series`]),
    /// `x_com [d]`, `y_com [d]`.
    pub fn com(name: &str, runs: &[&CaseRun], len: &Lengths) -> GoldenItem {
        let mut rows = Vec::new();
        for r in runs {
            let Some(s) = com_series(r, len) else {
                continue;
            };
            for (x, y) in s.x.iter().zip(&s.y) {
                rows.push([id(r).as_slice(), &[*x, *y]].concat());
            }
        }
        table(
            name,
            &["omega [1]", "n [1]", "x_com [d]", "y_com [d]"],
            rows,
        )
    }
}
