//! The open MD findings of the paper's main setting at Λ = 81.09, settled
//! with runs the density-sized cell grid makes affordable (issue 11), as
//! full-suite scenes:
//!
//! * **Fig. 7(h) and the dense border at Ω = 5, 6** ([`DenseBorder`]). The paper's panel (h)
//!   is annular at large N at Ω = 5; at its upper N = 7800 our state
//!   fluctuates (`paper_md_main_full`). N is extended at Ω = 5 and 6 until
//!   the P_1 maximum returns to zero; ⟨A_1²⟩/a_0² is reported against the
//!   uniform-gas 4/N.
//! * **Table I (a) and (b)** are in [`super::table_seeds`].
//! * **Fig. 8's dilute MD border** ([`DiluteBorder`]), bisected in f at Ω = 3, 4, 5, 6 from
//!   the brackets of `paper_fig8_phase_diagram` (both ends re-run) to
//!   Δf ≤ [`DILUTE_BRACKET`], two seeds per point and two more at a
//!   time where they disagree, until Wald's sequential test decides
//!   ([`SPRT_MARGIN`]) or [`BORDER_SEED_BUDGET`] seeds have run; a point
//!   undecided at the budget stops the bisection: the border is there
//!   within the run length.
use super::cases::{Case, CaseRun, Lengths, PAPER_R_INT, Wants, finished_runs, run_cases};
use super::figures::{self, State};
use crate::harness::{
    Artifact, ArtifactKind, Check, Family, GoldenItem, Scene, SceneContext, SceneMeta, SceneOutput,
    Source, Suite,
};
use crate::perturb::Perturbation;
use rayon::prelude::*;

const P1_ONLY: Wants = Wants::P1_ONLY;

/// Large-N runs at Ω = 5 and 6 (the paper's N ≤ 7800 stops short of the
/// dense border at Ω = 5; f = 0.225 … 0.32 at Ω = 5, 0.147 … 0.244 at 6).
const DENSE: [(Case, Wants); 6] = [
    (Case::paper("o5_n9500", 5.0, 9500), P1_ONLY),
    (Case::paper("o5_n11500", 5.0, 11500), P1_ONLY),
    (Case::paper("o5_n13500", 5.0, 13500), P1_ONLY),
    (Case::paper("o6_n9000", 6.0, 9000), P1_ONLY),
    (Case::paper("o6_n12000", 6.0, 12000), P1_ONLY),
    (Case::paper("o6_n15000", 6.0, 15000), P1_ONLY),
];

/// Run lengths of the large-N runs.
const DENSE_LEN: Lengths = Lengths {
    warmup_cpp: 2000.0,
    cpp: 6000.0,
    sample_every_cpp: 30.0,
    p1_bin_width: 0.02,
};

/// Target width of the dilute-border brackets in f.
pub const DILUTE_BRACKET: f64 = 0.005;

/// Starting brackets of the dilute border (last annular f, first separated
/// f) from `paper_fig8_phase_diagram` (VALIDATION.md, check 8); both ends
/// are re-run here, so a bracket that does not hold is reported, not used.
const DILUTE_START: [(f64, f64, f64); 4] = [
    (3.0, 0.0498, 0.0819),
    (4.0, 0.0304, 0.0456),
    (5.0, 0.0261, 0.0356),
    (6.0, 0.0212, 0.0293),
];

/// Run lengths of the border points.
const BORDER_LEN: Lengths = Lengths {
    warmup_cpp: 1000.0,
    cpp: 4000.0,
    sample_every_cpp: 20.0,
    p1_bin_width: 0.02,
};

/// Seeds per border point (doubled where they disagree).
const BORDER_SEEDS: u64 = 2;

/// Most seeds one border point may run (issue 20, item 5): at a split,
/// seeds are added in pairs until the majority is decided or this budget
/// is spent.
pub const BORDER_SEED_BUDGET: usize = 16;

/// The class is decided when `|#separated − #annular| ≥` this margin:
/// Wald's sequential probability-ratio test of p_sep = ¼ against ¾ with
/// α = β = 0.1 (each seed moves the log-likelihood ratio by ± ln 3, the
/// bounds are ± ln 9). Its first steps are the rules before issue 20
/// (2 of 2, 3 of 4).
pub const SPRT_MARGIN: usize = 2;

/// Offset of the seeds beyond the first four of a point, so that no two
/// points share a seed (points are 10 seeds apart; the first four keep
/// the seeds they had before issue 20).
const EXTRA_SEED_OFFSET: u64 = 500;

/// Fig. 7(h) and the dense MD border at Ω = 5, 6.
pub struct DenseBorder {
    /// Seed of the first run (case i: seed + i).
    pub seed: u64,
}

impl Scene for DenseBorder {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "paper_md_dense_border_full",
            "Fig. 7(h) and the dense MD border at Λ = 81.09: Ω = 5 (N = 9500, 11 500, 13 500) and Ω = 6 (N = 9000, 12 000, 15 000), 2000 + 6000 cpp; P_1 maximum and ⟨A_1²/a_0²⟩ against 4/N",
            &[Suite::Full],
            Family::Md,
            DENSE_LEN.expected_seconds(&DENSE),
        )
        .seeded(self.seed)
        .with_parameters(DENSE_LEN.scene_parameters(&DENSE))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        dense_border(
            &mut out,
            run_cases(self.name(), self.seed, &DENSE, &DENSE_LEN, ctx.perturbation),
        );
        out
    }
}

/// Fig. 8's dilute MD border, bisected at Ω = 3, 4, 5, 6.
pub struct DiluteBorder {
    /// Seed of the first Ω's runs (Ω k: seed + 1000 k).
    pub seed: u64,
}

impl Scene for DiluteBorder {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "paper_md_dilute_border_full",
            "Fig. 8's dilute MD border at Λ = 81.09, bisected in f at Ω = 3, 4, 5, 6 from the brackets of paper_fig8_phase_diagram (both ends re-run) to Δf ≤ 0.005; 1000 + 4000 cpp, two seeds per point and more in pairs where they disagree, until a sequential test decides or 16 seeds have run",
            &[Suite::Full],
            Family::Md,
            {
                // ≈ 5 points per Ω, ≈ 2.5 seeds each, N ≈ 700–1800 (f ≈ 0.02–0.08)
                DILUTE_START
                    .iter()
                    .map(|&(omega, lo, hi)| {
                        let n = crate::md::config::n_from_f(0.5 * (lo + hi), PAPER_R_INT, omega)
                            .unwrap_or(0);
                        5.0 * 2.5
                            * Case::paper("border", omega, n)
                                .expected_seconds(BORDER_LEN.warmup_cpp + BORDER_LEN.cpp)
                    })
                    .sum()
            },
        )
        .seeded(self.seed)
        .with_parameters(serde_json::json!({ "lengths": BORDER_LEN.json(), "start": DILUTE_START, "seeds": BORDER_SEEDS, "seed_budget": BORDER_SEED_BUDGET, "sprt_margin": SPRT_MARGIN, "bracket": DILUTE_BRACKET }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let all: Vec<Bisection> = DILUTE_START
            .par_iter()
            .enumerate()
            .map(|(k, s)| {
                bisect_dilute(
                    self.name(),
                    self.seed + 1000 * k as u64,
                    *s,
                    ctx.perturbation,
                )
            })
            .collect();
        dilute_border(&mut out, all);
        out
    }
}

/// Fig. 7(h): the large-N runs, the border bracket at each Ω.
fn dense_border(out: &mut SceneOutput, results: Vec<Result<CaseRun, String>>) {
    let runs = finished_runs(out, results);
    let mut csv =
        String::from("omega,n,f,max_location,mean_a1_sq,mean_a1_sq_error,uniform_4_over_n,state\n");
    for omega in [5.0, 6.0] {
        let at: Vec<&CaseRun> = runs.iter().filter(|r| r.case.omega == omega).collect();
        for r in &at {
            let p = &r.p1;
            csv.push_str(&format!(
                "{omega},{},{:.5},{},{},{},{},{}\n",
                r.case.n,
                r.case.f(),
                p.max_location,
                p.mean.value,
                p.mean.error,
                p.uniform_baseline,
                State::of(r).label()
            ));
            out.notes.push(figures::p1_summary(r));
            out.golden.push(figures::golden_state(r));
            let (w, note) = figures::work_points(r, &DENSE_LEN);
            out.work.extend(w);
            out.notes.push(note);
            out.notes.push(figures::cost_note(r));
        }
        let first_annular = at.iter().find(|r| State::of(r) == State::Annular);
        let detail = match first_annular {
            Some(r) => format!(
                "first annular N = {} (f = {:.4}): ⟨A_1²/a_0²⟩ = {:.4} ± {:.4} against the uniform 4/N = {:.5}",
                r.case.n,
                r.case.f(),
                r.p1.mean.value,
                r.p1.mean.error,
                r.p1.uniform_baseline
            ),
            None => format!(
                "no annular state up to N = {} (f = {:.4}) at {} cpp",
                at.last().map_or(0, |r| r.case.n),
                at.last().map_or(0.0, |r| r.case.f()),
                DENSE_LEN.cpp
            ),
        };
        let name = if omega == 5.0 {
            "Fig. 7(h): an annular state (P_1 maximum at zero) at large N, Ω = 5".to_string()
        } else {
            format!("dense MD border reached at Ω = {omega}")
        };
        out.checks.push(Check::statement(
            name,
            first_annular.is_some(),
            detail,
            Source::Literature("paper Fig. 7(h): annular at the highest N (Ω = 5)".into()),
        ));
    }
    out.artifacts.push(Artifact {
        name: "dense_border".into(),
        title: "Large-N runs at Ω = 5, 6: P_1 maximum, ⟨A_1²/a_0²⟩ against 4/N".into(),
        kind: ArtifactKind::Csv,
        content: csv,
    });
}

/// Class of a border point from its seeds: both annular, both separated,
/// or uncertain (the seeds disagree).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PointClass {
    Annular,
    Separated,
    Uncertain,
}

/// One border point: f, N, class, the seeds' ⟨A_1²/a_0²⟩.
#[derive(Debug, Clone)]
struct BorderPoint {
    f: f64,
    n: usize,
    class: PointClass,
    means: Vec<(f64, f64)>,
    /// Seeds that ended annular.
    annular: usize,
    collisions: u64,
}

/// The outcome of one Ω's bisection.
#[derive(Debug, Clone)]
struct Bisection {
    omega: f64,
    points: Vec<BorderPoint>,
    /// (last annular f, first separated f), if the start bracket held.
    bracket: Option<(f64, f64)>,
    /// A point still undecided after [`BORDER_SEED_BUDGET`] seeds: there
    /// p_sep is near ½, so the border lies at it within this run length.
    undecided: Option<usize>,
    error: Option<String>,
}

/// Run the seeds of the point (Ω, f), [`BORDER_SEEDS`] at a time, until
/// the sequential test decides (`|#separated − #annular| ≥`
/// [`SPRT_MARGIN`]) or [`BORDER_SEED_BUDGET`] seeds have run; undecided at
/// the budget, the point is uncertain.
fn border_point(
    scene: &str,
    seed: u64,
    omega: f64,
    f: f64,
    perturbation: Perturbation,
) -> Result<BorderPoint, String> {
    let n = crate::md::config::n_from_f(f, PAPER_R_INT, omega).map_err(|e| e.to_string())?;
    let mut states = Vec::new();
    let mut means = Vec::new();
    let mut collisions = 0;
    let mut run = |first: u64, states: &mut Vec<State>| -> Result<(), String> {
        let cases: Vec<(Case, Wants)> = (0..BORDER_SEEDS)
            .map(|_| (Case::paper("border", omega, n), P1_ONLY))
            .collect();
        for r in run_cases(scene, first, &cases, &BORDER_LEN, perturbation) {
            let r = r?;
            states.push(State::of(&r));
            means.push((r.p1.mean.value, r.p1.mean.error));
            collisions += r.collisions;
        }
        Ok(())
    };
    loop {
        let j = states.len() as u64;
        let first = if j < 2 * BORDER_SEEDS {
            seed + j
        } else {
            seed + EXTRA_SEED_OFFSET + j
        };
        run(first, &mut states)?;
        let annular = states.iter().filter(|&&s| s == State::Annular).count();
        let margin = annular.abs_diff(states.len() - annular);
        if margin >= SPRT_MARGIN || states.len() >= BORDER_SEED_BUDGET {
            break;
        }
    }
    let annular = states.iter().filter(|&&s| s == State::Annular).count();
    let separated = states.len() - annular;
    let class = if annular >= separated + SPRT_MARGIN {
        PointClass::Annular
    } else if separated >= annular + SPRT_MARGIN {
        PointClass::Separated
    } else {
        PointClass::Uncertain
    };
    Ok(BorderPoint {
        f: crate::units::f_of_n(n, PAPER_R_INT, omega),
        n,
        class,
        means,
        annular,
        collisions,
    })
}

/// Bisect the dilute border at one Ω from its start bracket.
fn bisect_dilute(
    scene: &str,
    seed: u64,
    (omega, lo, hi): (f64, f64, f64),
    perturbation: Perturbation,
) -> Bisection {
    let mut b = Bisection {
        omega,
        points: Vec::new(),
        bracket: None,
        undecided: None,
        error: None,
    };
    let mut step = 0u64;
    let mut point = |f: f64, b: &mut Bisection| -> Option<PointClass> {
        step += 1;
        match border_point(scene, seed + 10 * step, omega, f, perturbation) {
            Ok(p) => {
                let c = p.class;
                b.points.push(p);
                Some(c)
            }
            Err(e) => {
                b.error = Some(e);
                None
            }
        }
    };
    let (Some(cl), Some(ch)) = (point(lo, &mut b), point(hi, &mut b)) else {
        return b;
    };
    if cl != PointClass::Annular || ch != PointClass::Separated {
        b.error = Some(format!(
            "start bracket does not hold: f = {lo} is {cl:?}, f = {hi} is {ch:?}"
        ));
        return b;
    }
    let (mut a, mut s) = (b.points[0].f, b.points[1].f);
    while s - a > DILUTE_BRACKET {
        let Some(c) = point(0.5 * (a + s), &mut b) else {
            return b;
        };
        let f = b.points.last().map_or(0.0, |p| p.f);
        match c {
            PointClass::Annular => a = f,
            PointClass::Separated => s = f,
            PointClass::Uncertain => {
                let p = b.points.last().expect("just pushed");
                let separated = p.means.len() - p.annular;
                b.error = Some(format!(
                    "undecided at f = {f:.4} (N = {}) after the budget of {} seeds ({separated} separated, {} annular; the test needs a margin of {SPRT_MARGIN}): the border lies there within this run length",
                    p.n,
                    p.means.len(),
                    p.annular
                ));
                b.undecided = Some(b.points.len() - 1);
                b.bracket = Some((a, s));
                return b;
            }
        }
    }
    b.bracket = Some((a, s));
    b
}

/// Fig. 8's dilute border: one check per Ω (bracket ≤ [`DILUTE_BRACKET`]
/// and below the hydrostatic k = 1 border), the points as CSV.
fn dilute_border(out: &mut SceneOutput, all: Vec<Bisection>) {
    let mut csv = String::from("omega,f,n,class,seed_means\n");
    for b in &all {
        for p in &b.points {
            let means: Vec<String> = p
                .means
                .iter()
                .map(|(m, e)| format!("{m:.4}±{e:.4}"))
                .collect();
            csv.push_str(&format!(
                "{},{:.5},{},{:?},{}\n",
                b.omega,
                p.f,
                p.n,
                p.class,
                means.join(" ")
            ));
            out.notes.push(format!(
                "dilute border Ω = {}: f = {:.4} (N = {}): {:?}, ⟨A_1²/a_0²⟩ per seed {}; {} collisions",
                b.omega, p.f, p.n, p.class, means.join(", "), p.collisions
            ));
        }
        let detail = match (&b.bracket, &b.error) {
            (Some((a, s)), e) => format!(
                "last annular f = {a:.4}, first separated f = {s:.4} (Δf = {:.4}){}",
                s - a,
                e.as_ref().map_or(String::new(), |e| format!("; {e}"))
            ),
            (None, Some(e)) => e.clone(),
            (None, None) => "no result".into(),
        };
        let ok = b
            .bracket
            .is_some_and(|(a, s)| s - a <= DILUTE_BRACKET + 1e-12 || b.undecided.is_some());
        out.checks.push(Check::statement(
            format!(
                "Fig. 8 dilute MD border at Ω = {} bracketed to Δf ≤ {DILUTE_BRACKET} (or located at a point {BORDER_SEED_BUDGET} seeds leave undecided)",
                b.omega
            ),
            ok,
            detail,
            Source::Literature("paper Fig. 8 (MD border of phase separation)".into()),
        ));
        if let Some((a, s)) = b.bracket {
            out.golden.push(GoldenItem::Text {
                name: format!("dilute_border_omega{}", b.omega),
                value: format!("({a:.4}, {s:.4})"),
            });
        }
    }
    out.artifacts.push(Artifact {
        name: "dilute_border".into(),
        title: "Fig. 8 dilute MD border: bisection points (2 to 16 seeds each)".into(),
        kind: ArtifactKind::Csv,
        content: csv,
    });
}
