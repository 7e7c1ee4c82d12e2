//! The Ω–f phase diagram (paper Fig. 8): an MD sweep classified by the P_1 maximum, with the hydrostatic marginal, spinodal and binodal lines (issues 5 and 6).
//!
//! Λ = (2π/3)(1 − μ)(R_int/d)² = 81.09 (μ = 0.92, R_int = 22), main setting.
//!
//! * **MD.** A coarse sweep over (Ω, N) in the paper's range
//!   (1.5 ≤ Ω ≤ 6, 527 ≤ N ≤ 7800), run point by point through the sweep
//!   machinery (`sweep::run::run_point`, one [`SweepSpec`] per Ω) and
//!   classified by `sweep::merge::classify`: P_1 maximum at zero → annular,
//!   away from zero → phase separated, seeds disagreeing → uncertain.
//! * **Hydrostatics** at the same Λ on a finer Ω grid: the k = 1 marginal
//!   interval (f_min, f_max), the spinodal (f₁, f₂) and the 2-D hydrostatic
//!   binodal (`hydro2d::branch::binodal_point`: the fold of the
//!   non-symmetric branch where the bifurcation is subcritical, the marginal
//!   point where it is supercritical), plus the onsets Ω* where the k = 1
//!   interval and the spinodal shrink to a point (bisection).
//!
//! Checks:
//! 1. every MD point inside the k = 1 interval is phase separated or
//!    uncertain, with at least one MD point inside at every unstable MD Ω
//!    (the paper's claim "the instability region lies within the phase
//!    separation region");
//! 2. the hydrostatic binodal contains the k = 1 interval (within the
//!    measured discretisation error of the 2-D bifurcation point);
//! 3. the spinodal contains the k = 1 interval;
//!
//! and, per Ω, a note with numbers on where the MD phase-separation region
//! lies relative to the hydrostatic binodal.
//!
//! # References
//! The paper, Sec. II (spinodal, marginal stability), Sec. III (P_1
//! criterion, Fig. 8); issue 6 (hydrostatic binodal).
use crate::harness::{
    Artifact, ArtifactKind, Check, Family, GoldenItem, GoldenRule, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Source, Suite, Value, WorkPoint,
};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::hydro::{spinodal, stability};
use crate::hydro2d::{BinodalPoint, BranchOptions, binodal_point};
use crate::sweep::merge::{Class, Classified, classification_csv, classify};
use crate::sweep::phase::{self, HydroLine, LineKind, MarginalInterval};
use crate::sweep::run::{PointFile, PointRecord, run_point};
use crate::sweep::spec::{Axes, Point, SweepSpec};
use rayon::prelude::*;
use std::fmt::Write as _;

mod checks;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(Fig8(FULL)), Box::new(Fig8(QUICK))]
}

use crate::paper::{LAMBDA, MU, R_INT};
use crate::perturb::Perturbation;
/// Sampling interval, collisions per particle.
const SAMPLE_EVERY_CPP: f64 = 20.0;
/// P_1 bin width: resolves an annular state (w ≥ 8/N) for N ≥ 400.
const P1_BIN_WIDTH: f64 = 0.02;
/// Seeds of every grid point.
const SEEDS: [u64; 2] = [1, 2];
/// Tolerance of the 1-D hydrostatic borders (marginal, spinodal) drawn on
/// Fig. 8: a local choice, far below the plot resolution.
const FIG8_HYDRO_RTOL: f64 = 1e-9;
/// Bisection steps for the onsets Ω* (bracket 0.5 → 0.5/2^20 ≈ 5e-7).
const ONSET_STEPS: usize = 20;
/// The fractions of the measured length in the run-length study.
const STUDY_FRACTIONS: [f64; 2] = [0.25, 0.5];

/// What distinguishes the full scene from its quick variant.
struct Design {
    name: &'static str,
    description: &'static str,
    suites: &'static [Suite],
    expected_seconds: f64,
    /// Spec-name part: `fig8_{tag}_omega…`.
    tag: &'static str,
    /// Warm-up before sampling, collisions per particle.
    warmup_cpp: f64,
    /// Measured length, collisions per particle.
    cpp: f64,
    /// The MD grid: (Ω, spec-name tag, N).
    grid: &'static [(f64, &'static str, &'static [usize])],
    /// Ω grid of the hydrostatic lines.
    hydro_omegas: &'static [f64],
    /// Run-length study: grid points re-run (first seed) with
    /// [`STUDY_FRACTIONS`] of the measured length, same warm-up.
    study: &'static [(f64, usize)],
    /// Locate the onsets Ω* of the k = 1 interval and of the spinodal.
    onsets: bool,
}

/// The full scene. At each unstable Ω the N put one or more points inside
/// the k = 1 interval, one between it and the hydrostatic binodal or
/// spinodal where there is room, and points beyond on both sides; at
/// Ω = 3 and 4 the grid reaches the dense annular states (f ≈ 0.375 at
/// Ω = 3, N = 5267, the paper's Fig. 5b) to bracket the dense MD border.
const FULL: Design = Design {
    name: "paper_fig8_phase_diagram",
    description: "Paper Fig. 8: the Ω–f phase diagram at Λ = 81.09 — a coarse MD sweep (28 (Ω, N) points × 2 seeds, P_1-maximum classification, uncertain when seeds disagree) with the hydrostatic k = 1 marginal, spinodal and 2-D binodal lines; instability ⊂ MD separation, binodal ⊇ marginal, spinodal ⊇ marginal",
    suites: &[Suite::Full],
    expected_seconds: 1000.0,
    tag: "coarse",
    warmup_cpp: 1000.0,
    cpp: 3000.0,
    grid: &[
        (1.5, "1p5", &[527]),
        (2.0, "2", &[527, 1000]),
        (3.0, "3", &[700, 1150, 1500, 1800, 2400, 3500, 5267]),
        (4.0, "4", &[800, 1200, 2000, 2800, 3200, 4200, 5267, 7800]),
        (5.0, "5", &[1100, 1500, 2800, 4500, 5600]),
        (6.0, "6", &[1300, 1800, 3400, 6300, 7800]),
    ],
    hydro_omegas: &[1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0],
    study: &[(4.0, 1200), (5.0, 1500)],
    onsets: true,
};

/// The quick variant: Ω = 3 only, one point well inside the k = 1
/// interval, one far below the spinodal, short runs.
const QUICK: Design = Design {
    name: "paper_fig8_quick",
    description: "Paper Fig. 8, quick: Ω = 3, Λ = 81.09 — N = 1500 (f = 0.107, inside the k = 1 interval) must be phase separated or uncertain, N = 527 (f = 0.038, below the spinodal) is reported; 2 seeds, 300 + 1000 cpp; hydrostatic lines over 1.5 ≤ Ω ≤ 6: binodal ⊇ marginal and spinodal ⊇ marginal",
    suites: &[Suite::Quick, Suite::Full],
    expected_seconds: 12.0,
    tag: "quick",
    warmup_cpp: 300.0,
    cpp: 1000.0,
    grid: &[(3.0, "3", &[527, 1500])],
    // The full scene's hydrostatic lines (a few CPU seconds beside the
    // MD), so that the quick figure shows the diagram over 1.5 ≤ Ω ≤ 6
    // with the two MD points on it (issue 15).
    hydro_omegas: FULL.hydro_omegas,
    study: &[],
    onsets: false,
};

struct Fig8(Design);

/// `(Ω, f_low, f_high)` points of one hydrostatic line.
type LinePoints = Vec<(f64, Option<f64>, Option<f64>)>;

/// An onset to locate: what, the stable/unstable Ω bracket, the line it closes.
type Onset<'a> = (&'static str, Option<(f64, f64)>, &'a mut LinePoints);

/// The sweep spec of one Ω (what `validate sweep` reads from a TOML with
/// the same fields).
fn spec(
    name: String,
    omega: f64,
    ns: &[usize],
    warmup_cpp: f64,
    cpp: f64,
    seeds: &[u64],
) -> Result<SweepSpec, crate::InvalidParameter> {
    let s = SweepSpec {
        name,
        setting: WallSetting::Main,
        mu: MU,
        r_int: R_INT,
        t_wall: 1.0,
        mu_wall: None,
        tc: crate::md::config::TC_DEFAULT,
        warmup_cpp,
        cpp,
        sample_every_cpp: SAMPLE_EVERY_CPP,
        p1_bin_width: P1_BIN_WIDTH,
        kmax: 5,
        bins: 20,
        observables: vec!["p1".into()],
        seeds: seeds.to_vec(),
        n_range: None,
        axes: Axes {
            omega: vec![omega],
            n: Some(ns.to_vec()),
            f: None,
        },
    };
    s.validate()?;
    Ok(s)
}

/// One MD run to do: its spec, the spec digest, the point.
struct Job {
    spec: SweepSpec,
    digest: String,
    point: Point,
    /// Fraction of the measured length (1 for the sweep itself).
    fraction: f64,
}

/// The sweep points of the design's grid followed by the run-length study points.
fn jobs(d: &Design) -> Result<Vec<Job>, crate::InvalidParameter> {
    let mut out = Vec::new();
    let mut push = |s: SweepSpec, fraction: f64| -> Result<(), crate::InvalidParameter> {
        let digest = s.digest();
        for point in s.points()? {
            out.push(Job {
                spec: s.clone(),
                digest: digest.clone(),
                point,
                fraction,
            });
        }
        Ok(())
    };
    for &(omega, tag, ns) in d.grid {
        push(
            spec(
                format!("fig8_{}_omega{tag}", d.tag),
                omega,
                ns,
                d.warmup_cpp,
                d.cpp,
                &SEEDS,
            )?,
            1.0,
        )?;
    }
    for &(omega, n) in d.study {
        for frac in STUDY_FRACTIONS {
            push(
                spec(
                    format!("fig8_{}_study_omega{omega}_n{n}_cpp{}", d.tag, d.cpp * frac)
                        .replace('.', "p"),
                    omega,
                    &[n],
                    d.warmup_cpp,
                    d.cpp * frac,
                    &SEEDS[..1],
                )?,
                frac,
            )?;
        }
    }
    Ok(out)
}

/// The hydrostatic results at one Ω.
struct HydroAt {
    omega: f64,
    marginal: Result<Option<(f64, f64)>, String>,
    spinodal: Result<Option<(f64, f64)>, String>,
    binodal: Result<BinodalPoint, String>,
    seconds: f64,
}

fn hydro_at(omega: f64, perturbation: Perturbation) -> HydroAt {
    let t0 = std::time::Instant::now();
    let (marginal, spinodal, binodal) = match HydroParams::new(omega, LAMBDA, WallSetting::Main)
        .map(|p| p.with_perturbation(perturbation))
    {
        Ok(p) => (
            stability::marginal_interval(&p, 1.0, FIG8_HYDRO_RTOL).map_err(|e| e.to_string()),
            spinodal::spinodal(&p, FIG8_HYDRO_RTOL).map_err(|e| e.to_string()),
            binodal_point(&p, &BranchOptions::default()).map_err(|e| e.to_string()),
        ),
        Err(e) => (Err(e.to_string()), Err(e.to_string()), Err(e.to_string())),
    };
    HydroAt {
        omega,
        marginal,
        spinodal,
        binodal,
        seconds: t0.elapsed().as_secs_f64(),
    }
}

/// The first Ω of the hydrostatic grid where `get` is an interval, and
/// the Ω before it (stable), if both exist.
fn onset_bracket(
    h: &[HydroAt],
    get: impl Fn(&HydroAt) -> Option<(f64, f64)>,
) -> Option<(f64, f64)> {
    let i = h.iter().position(|x| get(x).is_some())?;
    (i > 0).then(|| (h[i - 1].omega, h[i].omega))
}

fn fmt_opt(x: Option<f64>) -> String {
    x.map(|v| format!("{v:.5}")).unwrap_or_else(|| "—".into())
}

fn fmt_iv(x: Option<(f64, f64)>) -> String {
    x.map(|(a, b)| format!("({a:.5}, {b:.5})"))
        .unwrap_or_else(|| "none".into())
}

/// P_1 summary of a record: (max at zero, max location, ⟨A_1²⟩/a_0², error).
fn p1_of(r: &PointRecord) -> Option<(bool, f64, f64, f64)> {
    let p = r.result.as_ref()?.pointer("/observables/p1")?;
    Some((
        p.get("max_at_zero")?.as_bool()?,
        p.get("max_location")?.as_f64()?,
        p.pointer("/mean/value")?.as_f64()?,
        p.pointer("/mean/error")?.as_f64()?,
    ))
}

fn u64_of(r: &PointRecord, key: &str) -> u64 {
    r.result
        .as_ref()
        .and_then(|v| v.get(key))
        .and_then(|v| v.as_u64())
        .unwrap_or(0)
}

impl Scene for Fig8 {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.0.name,
            self.0.description,
            self.0.suites,
            Family::Md,
            self.0.expected_seconds,
        )
        .seeded(SEEDS[0])
        .with_parameters({
            let d = &self.0;
            let grid: Vec<serde_json::Value> = d
                .grid
                .iter()
                .map(|(o, _, ns)| serde_json::json!({ "omega": o, "n": ns }))
                .collect();
            serde_json::json!({ "mu": MU, "r_int": R_INT, "lambda": LAMBDA, "setting": "main",
                    "warmup_cpp": d.warmup_cpp, "cpp": d.cpp, "sample_every_cpp": SAMPLE_EVERY_CPP,
                    "p1_bin_width": P1_BIN_WIDTH, "seeds": SEEDS, "grid": grid,
                    "hydro_omegas": d.hydro_omegas, "hydro_rtol": FIG8_HYDRO_RTOL,
                    "binodal_grid": [BranchOptions::default().nr(), BranchOptions::default().nt()],
                    "study": d.study, "study_fractions": STUDY_FRACTIONS })
        })
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let jobs = match jobs(&self.0) {
            Ok(j) => j,
            Err(e) => {
                out.checks
                    .push(Check::error("sweep specs", &e, Rule::Exact));
                return out;
            }
        };
        // MD points and hydrostatics in parallel; each is a pure function
        // of its inputs, collected in input order.
        let (files, hydro): (Vec<PointFile>, Vec<HydroAt>) = rayon::join(
            || {
                jobs.par_iter()
                    .map(|j| run_point(&j.spec, &j.digest, &j.point))
                    .collect()
            },
            || {
                self.0
                    .hydro_omegas
                    .par_iter()
                    .map(|&o| hydro_at(o, ctx.perturbation))
                    .collect()
            },
        );
        let sweep: Vec<(&Job, &PointFile)> = jobs
            .iter()
            .zip(&files)
            .filter(|(j, _)| j.fraction == 1.0)
            .collect();
        let records: Vec<&PointRecord> = sweep.iter().map(|(_, f)| &f.record).collect();
        let rows = classify(&records);
        let md_seconds: f64 = sweep.iter().map(|(_, f)| f.seconds).sum();
        let hydro_seconds: f64 = hydro.iter().map(|h| h.seconds).sum();

        self.design_notes(&mut out, &sweep);
        failure_notes(&mut out, &hydro, &files);

        let lines = self.lines(&mut out, &hydro, ctx.perturbation);
        let borders: Vec<MarginalInterval> = hydro
            .iter()
            .map(|h| MarginalInterval {
                omega: h.omega,
                interval: h.marginal.clone().ok().flatten(),
            })
            .collect();
        let md_binodal = phase::estimate_binodal(&rows);

        self.check_inclusion(&mut out, &rows, &borders, md_seconds);
        self.check_hydro_lines(&mut out, &hydro, hydro_seconds);
        self.md_against_binodal(&mut out, &rows, &hydro);
        self.run_length_study(&mut out, &jobs, &files);

        figure_and_tables(&mut out, &rows, &lines, &md_binodal);
        self.golden(&mut out, &rows, &lines);
        out
    }
}

impl Fig8 {
    /// Golden: the classification (text) and the hydrostatic lines.
    fn golden(&self, out: &mut SceneOutput, rows: &[Classified], lines: &[HydroLine]) {
        let mut classes = String::new();
        for r in rows {
            let _ = write!(
                classes,
                "Ω={} N={} {} ({}/{} separated); ",
                r.omega,
                r.n,
                r.class.name(),
                r.phase_separated,
                r.seeds
            );
        }
        out.golden.push(GoldenItem::Text {
            name: "classification".into(),
            value: classes.trim_end().to_string(),
        });
        for l in lines {
            let rtol = match l.kind {
                LineKind::Binodal => 1e-7,
                _ => FIG8_HYDRO_RTOL,
            };
            for &(omega, lo, hi) in &l.points {
                // Grid points are keyed by Ω, the bisected onset by name.
                let at = if self.0.hydro_omegas.contains(&omega) {
                    format!("omega{omega}")
                } else {
                    out.golden.push(GoldenItem::Scalar {
                        name: format!("{}_onset_omega", l.kind.name()),
                        value: Value::exact(omega),
                        rule: GoldenRule::Deterministic { rtol: 1e-6 },
                    });
                    "onset".to_string()
                };
                for (side, v) in [("low", lo), ("high", hi)] {
                    if let Some(v) = v {
                        out.golden.push(GoldenItem::Scalar {
                            name: format!("{}_{side}_{at}", l.kind.name()),
                            value: Value::exact(v),
                            rule: GoldenRule::Deterministic { rtol },
                        });
                    }
                }
            }
        }
    }

    /// The grid, the run lengths and their cost.
    fn design_notes(&self, out: &mut SceneOutput, sweep: &[(&Job, &PointFile)]) {
        let collisions: u64 = sweep
            .iter()
            .map(|(_, f)| u64_of(&f.record, "collisions"))
            .sum();
        let events: u64 = sweep.iter().map(|(_, f)| u64_of(&f.record, "events")).sum();
        let disk_cpp: f64 = sweep
            .iter()
            .map(|(j, _)| j.point.n as f64 * (self.0.warmup_cpp + self.0.cpp))
            .sum();
        out.notes.push(format!(
            "MD sweep: {} runs ({} grid points × {} seeds), warm-up {} + {} measured collisions per particle, a sample every {SAMPLE_EVERY_CPP} ({} samples per run), P_1 bin width {P1_BIN_WIDTH}; {collisions} collisions and {events} events in all ({:.1} events per collision; {:.2e} disk-cpp). The dilute points (f ≲ 0.03 at Ω ≥ 4) cost the most per collision: most of their events are cell crossings and wall hits.",
            sweep.len(),
            sweep.len() / SEEDS.len(),
            SEEDS.len(),
            self.0.warmup_cpp,
            self.0.cpp,
            (self.0.cpp / SAMPLE_EVERY_CPP).round(),
            events as f64 / collisions.max(1) as f64,
            disk_cpp
        ));
        out.notes.push(format!(
            "Relation to sweeps/fig8.toml (the shipped full-resolution sweep: 10 Ω × 20 f, 3 seeds, 3000 + 30 000 cpp, a sample every 150 cpp, ~4e10 collisions, ~22 core-hours): this scene is a {:.0}× cheaper coarse version with the same physics, classification and code path. Its {} grid points at {} values of Ω are placed relative to the hydrostatic lines (inside the k = 1 interval, between it and the binodal or spinodal, and beyond), so the borders are bracketed only to the spacing of those N; the full sweep resolves them to Δf = 0.01. More run time buys (a) more seeds per point, which turns borderline points into 'uncertain' rather than a chance class, and (b) longer runs, which shrink the error of ⟨A_1²⟩/a_0² as 1/√t (see the run-length study) and let metastable annular states near the binodal nucleate or not on a longer time scale.",
            4.0e10 / collisions.max(1) as f64,
            self.0.grid.iter().map(|g| g.2.len()).sum::<usize>(),
            self.0.grid.len(),
        ));
    }

    /// The hydrostatic lines (with the onsets), and notes of their values.
    fn lines(
        &self,
        out: &mut SceneOutput,
        hydro: &[HydroAt],
        perturbation: Perturbation,
    ) -> Vec<HydroLine> {
        let mut marginal: LinePoints = Vec::new();
        let mut spin: LinePoints = Vec::new();
        let mut bin: LinePoints = Vec::new();
        for h in hydro {
            let m = h.marginal.clone().ok().flatten();
            let s = h.spinodal.clone().ok().flatten();
            marginal.push((h.omega, m.map(|x| x.0), m.map(|x| x.1)));
            spin.push((h.omega, s.map(|x| x.0), s.map(|x| x.1)));
            let (lo, hi) = match &h.binodal {
                Ok(b) => (
                    b.low.as_ref().and_then(|s| s.border_f),
                    b.high.as_ref().and_then(|s| s.border_f),
                ),
                Err(_) => (None, None),
            };
            bin.push((h.omega, lo, hi));
            let sides = match &h.binodal {
                Ok(b) => {
                    let d = |s: &Option<crate::hydro2d::BinodalSide>| match s {
                        Some(s) => format!(
                            "{} (bifurcation {:.5}, {}, fold {})",
                            fmt_opt(s.border_f),
                            s.bifurcation_f,
                            s.criticality.name(),
                            fmt_opt(s.fold_f)
                        ),
                        None => "—".into(),
                    };
                    format!("low {}, high {}", d(&b.low), d(&b.high))
                }
                Err(_) => "not computed".into(),
            };
            out.notes.push(format!(
                "hydrostatics Ω = {}: k = 1 interval {}, spinodal {}, binodal {sides}",
                h.omega,
                fmt_iv(m),
                fmt_iv(s)
            ));
        }
        // Onsets: the k = 1 interval and the spinodal shrink to a point.
        let lam = LAMBDA;
        let params = move |o: f64| {
            HydroParams::new(o, lam, WallSetting::Main).map(|p| p.with_perturbation(perturbation))
        };
        let onsets: [Onset<'_>; 2] = [
            (
                "k = 1 instability",
                onset_bracket(hydro, |h| h.marginal.clone().ok().flatten()),
                &mut marginal,
            ),
            (
                "spinodal",
                onset_bracket(hydro, |h| h.spinodal.clone().ok().flatten()),
                &mut spin,
            ),
        ];
        for (i, (what, bracket, line)) in onsets.into_iter().enumerate() {
            let Some((a, b)) = bracket.filter(|_| self.0.onsets) else {
                continue;
            };
            let r = phase::onset(a, b, ONSET_STEPS, |o| {
                let p = params(o)?;
                if i == 0 {
                    stability::marginal_interval(&p, 1.0, FIG8_HYDRO_RTOL)
                } else {
                    spinodal::spinodal(&p, FIG8_HYDRO_RTOL)
                }
            });
            match r {
                Ok((o, (lo, hi))) => {
                    line.push((o, Some(lo), Some(hi)));
                    line.sort_by(|x, y| x.0.total_cmp(&y.0));
                    out.notes.push(format!(
                        "onset of the {what}: Ω* = {o:.6} (bisection to {:.0e}), interval there ({lo:.5}, {hi:.5})",
                        (b - a) / 2f64.powi(ONSET_STEPS as i32)
                    ));
                }
                Err(e) => out.notes.push(format!(
                    "onset of the {what} between Ω = {a} and {b} not located: {e}"
                )),
            }
        }
        vec![
            HydroLine {
                kind: LineKind::Spinodal,
                label: "spinodal f₁(Ω), f₂(Ω) (∂P/∂f = 0)".into(),
                points: spin,
            },
            HydroLine::marginal_points(marginal),
            HydroLine {
                kind: LineKind::Binodal,
                label: "hydrostatic binodal (2-D, 40×32: fold or marginal point)".into(),
                points: bin,
            },
        ]
    }
}

/// Notes on every hydrostatic line and MD point that failed.
fn failure_notes(out: &mut SceneOutput, hydro: &[HydroAt], files: &[PointFile]) {
    for h in hydro {
        for (what, e) in [
            ("k = 1 marginal interval", h.marginal.as_ref().err()),
            ("spinodal", h.spinodal.as_ref().err()),
            (
                "2-D binodal (binodal_point, 40×32)",
                h.binodal.as_ref().err(),
            ),
        ] {
            if let Some(e) = e {
                out.notes.push(format!(
                    "hydrostatics FAILED at Ω = {}: {what}: {e}",
                    h.omega
                ));
            }
        }
    }
    for f in files {
        if let Some(e) = &f.record.error {
            out.notes.push(format!(
                "MD point FAILED: Ω = {}, N = {}, seed {}: {} ({})",
                f.record.omega, f.record.n, f.record.seed, e.message, e.kind
            ));
        }
    }
}

/// The phase-diagram SVG and the CSV files of the points, the hydrostatic
/// lines and the MD binodal estimate.
fn figure_and_tables(
    out: &mut SceneOutput,
    rows: &[Classified],
    lines: &[HydroLine],
    md_binodal: &[phase::Binodal],
) {
    match phase::phase_diagram_svg(
        &format!("Ω–f phase diagram, Λ = {:.2} (main setting)", LAMBDA),
        rows,
        lines,
        md_binodal,
    ) {
        Ok(svg) => out.artifacts.push(Artifact {
            name: "phase_diagram".into(),
            title: "Fig. 8: MD points by P_1 class, hydrostatic k = 1 marginal borders, spinodal, 2-D hydrostatic binodal and the MD binodal estimate".into(),
            kind: ArtifactKind::Svg,
            content: svg,
        }),
        Err(e) => out
            .checks
            .push(Check::error("phase-diagram SVG", &e, Rule::Exact)),
    }
    let text = |b: Vec<u8>| String::from_utf8(b).expect("CSV writers emit UTF-8");
    out.artifacts.push(Artifact {
        name: "points".into(),
        title: "MD grid points: classification over seeds (columns of validate merge's classification.csv)".into(),
        kind: ArtifactKind::Csv,
        content: text(classification_csv(rows)),
    });
    out.artifacts.push(Artifact {
        name: "hydro_lines".into(),
        title: "hydrostatic lines at Λ = 81.09: marginal (k = 1), spinodal, 2-D binodal (40×32), long format".into(),
        kind: ArtifactKind::Csv,
        content: text(phase::lines_csv(lines)),
    });
    out.artifacts.push(Artifact {
        name: "md_binodal".into(),
        title: "binodal estimated from the MD points (midpoints between the outermost separated/uncertain point and its annular neighbour)".into(),
        kind: ArtifactKind::Csv,
        content: text(phase::binodal_csv(md_binodal)),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_in_the_papers_range_and_specs_validate() {
        for d in [&FULL, &QUICK] {
            let jobs = jobs(d).unwrap();
            let sweep: Vec<&Job> = jobs.iter().filter(|j| j.fraction == 1.0).collect();
            assert_eq!(
                sweep.len(),
                SEEDS.len() * d.grid.iter().map(|g| g.2.len()).sum::<usize>()
            );
            for j in &sweep {
                assert!((527..=7800).contains(&j.point.n), "N = {}", j.point.n);
                assert!((1.5..=6.0).contains(&j.point.omega));
                // Every MD Ω has its hydrostatic lines.
                assert!(d.hydro_omegas.contains(&j.point.omega));
            }
            // Every study point is a grid point.
            for &(o, n) in d.study {
                assert!(d.grid.iter().any(|g| g.0 == o && g.2.contains(&n)));
            }
        }
        assert!((LAMBDA - crate::paper::LAMBDA_PRINTED).abs() < 0.005);
    }
}
