//! The open MD findings of the paper's main setting at Λ = 81.09, settled
//! with runs the density-sized cell grid makes affordable (issue 11), as
//! three full-suite scenes:
//!
//! * **Fig. 7(h) and the dense border at Ω = 5, 6** ([`DenseBorder`]). The paper's panel (h)
//!   is annular at large N at Ω = 5; at its upper N = 7800 our state
//!   fluctuates (`paper_md_main_full`). N is extended at Ω = 5 and 6 until
//!   the P_1 maximum returns to zero; ⟨A_1²⟩/a_0² is reported against the
//!   uniform-gas 4/N.
//! * **Table I (a) and (b)** ([`TableLong`]; Ω = 3, N = 2634; Ω = 4, N = 5267), whose
//!   errors were unreliable at 18 000 cpp (the state switches on and off):
//!   run several times longer, with the ¼, ½ and full error estimates
//!   compared (1/√t).
//! * **Fig. 8's dilute MD border** ([`DiluteBorder`]), bisected in f at Ω = 3, 4, 5, 6 from
//!   the brackets of `paper_fig8_phase_diagram` (both ends re-run) to
//!   Δf ≤ [`DILUTE_BRACKET`], two seeds per point and two more where
//!   they disagree (a point takes the class of ≥ ¾ of its seeds; an even
//!   split stops the bisection: the border is there within the run
//!   length).
use super::cases::{Case, CaseRun, Lengths, PAPER_R_INT, Wants, run_cases};
use super::figures::{self, State};
use crate::harness::{
    Artifact, ArtifactKind, Check, Family, GoldenItem, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Source, Suite,
};
use crate::perturb::Perturbation;
use rayon::prelude::*;

const P1_ONLY: Wants = Wants::P1_ONLY;
const TABLE: Wants = Wants::TABLE;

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

/// A Table I case: letter, case, the paper's ⟨A_k²⟩/a_0² ± error, k = 1..3.
type TableCase = (&'static str, Case, [(f64, f64); 3]);

/// Table I (a) and (b) with the paper's values of ⟨A_k²⟩/a_0², k = 1..3.
const TABLE_AB: [TableCase; 2] = [
    (
        "a",
        Case::paper("o3_n2634_long", 3.0, 2634),
        [(0.66, 0.05), (0.04, 0.02), (0.03, 0.02)],
    ),
    (
        "b",
        Case::paper("o4_n5267_long", 4.0, 5267),
        [(0.39, 0.04), (0.05, 0.02), (0.03, 0.03)],
    ),
];

/// Run lengths of Table I (a), (b): 4× the main scene's 18 000 cpp.
const TABLE_LEN: Lengths = Lengths {
    warmup_cpp: 2000.0,
    cpp: 72000.0,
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
            {
                DENSE
                    .iter()
                    .map(|(c, _)| c.expected_seconds(DENSE_LEN.warmup_cpp + DENSE_LEN.cpp))
                    .sum()
            },
        )
        .seeded(self.seed)
        .with_parameters(serde_json::json!({ "lengths": DENSE_LEN.json(), "cases": DENSE.iter().map(|(c, _)| c.json()).collect::<Vec<_>>() }))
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

/// Table I (a) and (b) at 72 000 cpp.
pub struct TableLong {
    /// Seed of the first run (case i: seed + i).
    pub seed: u64,
}

impl Scene for TableLong {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "paper_md_table_i_long_full",
            "Table I (a) Ω = 3, N = 2634 and (b) Ω = 4, N = 5267 at Λ = 81.09, 2000 + 72 000 cpp (4× the main scene): ⟨A_k²⟩/a_0² against the paper, and whether the ¼, ½ and full error estimates agree (1/√t)",
            &[Suite::Full],
            Family::Md,
            {
                TABLE_AB
                    .iter()
                    .map(|(_, c, _)| c.expected_seconds(TABLE_LEN.warmup_cpp + TABLE_LEN.cpp))
                    .sum()
            },
        )
        .seeded(self.seed)
        .with_parameters(serde_json::json!({ "lengths": TABLE_LEN.json(), "cases": TABLE_AB.iter().map(|(_, c, _)| c.json()).collect::<Vec<_>>() }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let cases: Vec<(Case, Wants)> = TABLE_AB
            .iter()
            .map(|(_, c, _)| (c.clone(), TABLE))
            .collect();
        table_i_long(
            &mut out,
            run_cases(self.name(), self.seed, &cases, &TABLE_LEN, ctx.perturbation),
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
            "Fig. 8's dilute MD border at Λ = 81.09, bisected in f at Ω = 3, 4, 5, 6 from the brackets of paper_fig8_phase_diagram (both ends re-run) to Δf ≤ 0.005; 1000 + 4000 cpp, two seeds per point (four where they disagree)",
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
        .with_parameters(serde_json::json!({ "lengths": BORDER_LEN.json(), "start": DILUTE_START, "seeds": BORDER_SEEDS, "bracket": DILUTE_BRACKET }))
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
    let mut runs = Vec::new();
    for r in results {
        match r {
            Ok(run) => runs.push(run),
            Err(e) => out.checks.push(Check::error("MD run", &e, Rule::Exact)),
        }
    }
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

/// Table I (a), (b) at 4× the run length, with the 1/√t check.
fn table_i_long(out: &mut SceneOutput, results: Vec<Result<CaseRun, String>>) {
    let mut csv =
        String::from("case,omega,n,k,ours,ours_error,paper,paper_error,deviation_sigma\n");
    for ((letter, _, paper), r) in TABLE_AB.iter().zip(results) {
        let run = match r {
            Ok(run) => run,
            Err(e) => {
                out.checks
                    .push(Check::error(format!("Table I ({letter})"), &e, Rule::Exact));
                continue;
            }
        };
        let Some(sp) = &run.spectrum else {
            out.checks.push(Check::error(
                format!("Table I ({letter})"),
                &"no spectrum",
                Rule::Exact,
            ));
            continue;
        };
        figures::table_i_entries(
            out,
            &mut csv,
            letter,
            &format!("{letter}_long"),
            &format!(
                "Table I ({letter}) {}, {} cpp",
                run.case.label(),
                TABLE_LEN.cpp
            ),
            &run,
            sp,
            paper,
        );
        let (w, note) = figures::work_points(&run, &TABLE_LEN);
        let holds = note.contains("1/√t holds");
        out.work.extend(w);
        out.checks.push(Check::statement(
            format!(
                "Table I ({letter}) {}: ¼, ½ and full error estimates of ⟨A_1²/a_0²⟩ agree (1/√t)",
                run.case.label()
            ),
            holds,
            note,
            Source::Analytic(
                "block averaging: the error of a stationary series falls as 1/√t".into(),
            ),
        ));
        out.notes.push(figures::p1_summary(&run));
        out.notes.push(figures::cost_note(&run));
    }
    out.artifacts.push(Artifact {
        name: "table_i_long".into(),
        title: "Table I (a), (b) at 72 000 cpp: ours ± error beside the paper's".into(),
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
    collisions: u64,
}

/// The outcome of one Ω's bisection.
#[derive(Debug, Clone)]
struct Bisection {
    omega: f64,
    points: Vec<BorderPoint>,
    /// (last annular f, first separated f), if the start bracket held.
    bracket: Option<(f64, f64)>,
    error: Option<String>,
}

/// Run the seeds of the point (Ω, f): [`BORDER_SEEDS`] first; if they
/// disagree, as many again, and the point takes the class of at least
/// three quarters of all its seeds (else it is uncertain).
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
    run(seed, &mut states)?;
    if states.iter().any(|&s| s != states[0]) {
        run(seed + BORDER_SEEDS, &mut states)?;
    }
    let annular = states.iter().filter(|&&s| s == State::Annular).count();
    let class = if 4 * annular >= 3 * states.len() {
        PointClass::Annular
    } else if 4 * (states.len() - annular) >= 3 * states.len() {
        PointClass::Separated
    } else {
        PointClass::Uncertain
    };
    Ok(BorderPoint {
        f: crate::units::f_of_n(n, PAPER_R_INT, omega),
        n,
        class,
        means,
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
                b.error = Some(format!(
                    "seeds split evenly at f = {f:.4} (N = {}): the border lies there within this run length",
                    b.points.last().map_or(0, |p| p.n)
                ));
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
            .is_some_and(|(a, s)| s - a <= DILUTE_BRACKET + 1e-12);
        out.checks.push(Check::statement(
            format!(
                "Fig. 8 dilute MD border at Ω = {} bracketed to Δf ≤ {DILUTE_BRACKET}",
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
        title: "Fig. 8 dilute MD border: bisection points (two seeds each)".into(),
        kind: ArtifactKind::Csv,
        content: csv,
    });
}
