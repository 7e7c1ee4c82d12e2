//! The paper's main-setting MD results at Λ = 81.09 (μ = 0.92, R_int = 22,
//! elastic exterior wall) from one set of twelve runs, each used by every
//! figure it appears in (no MD run twice):
//!
//! | key | Ω | N | Fig. 5 | Fig. 6 | Fig. 7 | Table I |
//! |---|---|---|---|---|---|---|
//! | o3_n562 | 3 | 562 | | | (a) | |
//! | o3_n1250 | 3 | 1250 | | (d) border | (b) | (d) |
//! | o3_n2634 | 3 | 2634 | | | (c) | (a) |
//! | o3_n5267 | 3 | 5267 | (b) | (b) dense annular | (d) | |
//! | o5_n527 | 5 | 527 | | (a) dilute annular | (e) | |
//! | o5_n3000 | 5 | 3000 | | (c) deep | (f) | |
//! | o5_n6000 | 5 | 6000 | | | (g) | |
//! | o5_n7800 | 5 | 7800 | | | (h) | |
//! | o6_n1250 | 6 | 1250 | (a) | | | |
//! | o6_n6320 | 6 | 6320 | (c) | | | |
//! | o4_n5267 | 4 | 5267 | | | | (b) |
//! | o225_n1000 | 2.25 | 1000 | | | | (c) |
//!
//! Fig. 5 and Table I use the paper's N and Ω. The paper does not give the
//! parameters of Figs. 6 and 7; they are chosen as its text describes:
//! Fig. 6 two annular states (dilute, dense) and two broken-symmetry states
//! (deep inside the hydrostatic k = 1 instability of Ω = 5: f = 0.071 near
//! its most unstable f = 0.075; near the border: Ω = 3, f = 0.089, between
//! the spinodal 0.074 and the marginal border 0.099); Fig. 7 at Ω = 3 and
//! 5 from dilute annular through separated to dense annular within the
//! paper's 527 ≤ N ≤ 7800. Fig. 1 (MD side) is `md_profile_fig1_full`.
use super::cases::{Case, CaseRun, Lengths, Wants, finished_runs, run_cases};
use super::figures::{self, State};
use crate::harness::scene::OrCheck;
use crate::harness::{
    Artifact, ArtifactKind, Check, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene,
    SceneContext, SceneMeta, SceneOutput, Series, Source, Suite, Value,
};

const SNAP: Wants = Wants {
    spectrum: false,
    com: false,
    snapshot: true,
};
const FIG6: Wants = Wants::COM_AND_SNAPSHOT;
const TABLE: Wants = Wants::TABLE;
const NONE: Wants = Wants::P1_ONLY;
const BOTH: Wants = Wants {
    spectrum: true,
    com: true,
    snapshot: true,
};

/// The twelve cases, in the order of the module table.
const CASES: [(Case, Wants); 12] = [
    (Case::paper("o3_n562", 3.0, 562), NONE),
    (Case::paper("o3_n1250", 3.0, 1250), BOTH),
    (Case::paper("o3_n2634", 3.0, 2634), TABLE),
    (Case::paper("o3_n5267", 3.0, 5267), FIG6),
    (Case::paper("o5_n527", 5.0, 527), FIG6),
    (Case::paper("o5_n3000", 5.0, 3000), FIG6),
    (Case::paper("o5_n6000", 5.0, 6000), NONE),
    (Case::paper("o5_n7800", 5.0, 7800), NONE),
    (Case::paper("o6_n1250", 6.0, 1250), SNAP),
    (Case::paper("o6_n6320", 6.0, 6320), SNAP),
    (Case::paper("o4_n5267", 4.0, 5267), TABLE),
    (Case::paper("o225_n1000", 2.25, 1000), TABLE),
];

/// A row of Table I: (case letter, key, [⟨A_k²⟩/a_0² ± error for k = 1, 2, 3]).
type TableRow = (&'static str, &'static str, [(f64, f64); 3]);

/// Table I of the paper ([`crate::paper::TABLE_I`]) with our run keys.
const TABLE_I: [TableRow; 4] = [
    ("a", "o3_n2634", crate::paper::TABLE_I[0].3),
    ("b", "o4_n5267", crate::paper::TABLE_I[1].3),
    ("c", "o225_n1000", crate::paper::TABLE_I[2].3),
    ("d", "o3_n1250", crate::paper::TABLE_I[3].3),
];

/// Fig. 5 panels: (letter, key, the paper's state).
const FIG5: [(&str, &str, State); 3] = [
    ("a", "o6_n1250", State::Annular),
    ("b", "o3_n5267", State::Annular),
    ("c", "o6_n6320", State::Separated),
];

/// Fig. 6 rows: (letter, key, the paper's state).
const FIG6_ROWS: [(&str, &str, State); 4] = [
    ("a", "o5_n527", State::Annular),
    ("b", "o3_n5267", State::Annular),
    ("c", "o5_n3000", State::Separated),
    ("d", "o3_n1250", State::Separated),
];

/// Fig. 7 panels: (letter, key, the paper's state: annular at the ends,
/// separated inside).
const FIG7: [(&str, &str, State); 8] = [
    ("a", "o3_n562", State::Annular),
    ("b", "o3_n1250", State::Separated),
    ("c", "o3_n2634", State::Separated),
    ("d", "o3_n5267", State::Annular),
    ("e", "o5_n527", State::Annular),
    ("f", "o5_n3000", State::Separated),
    ("g", "o5_n6000", State::Separated),
    ("h", "o5_n7800", State::Annular),
];

/// The scene.
pub struct MainFigures {
    /// Run lengths.
    pub len: Lengths,
    /// Seed of the first case (case i: seed + i).
    pub seed: u64,
}

impl Scene for MainFigures {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "paper_md_main_full",
            "Paper Figs. 5, 6, 7 and Table I (MD, Λ = 81.09: μ = 0.92, R_int = 22, main setting): twelve runs; snapshots to scale + XYZ, COM and A_1²/a_0² series, P_1 classification and widths at Ω = 3 and 5, ⟨A_k²⟩/a_0² against the paper's table in σ",
            &[Suite::Full],
            Family::Md,
            self.len.expected_seconds(&CASES),
        )
        .seeded(self.seed)
        .with_parameters({
            let mut p = self.len.scene_parameters(&CASES);
            p["rule_table_i"] = "|ours − paper| ≤ 3σ combined (tol::SIGMA_PASS)".into();
            p
        })
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let results = run_cases(self.name(), self.seed, &CASES, &self.len, ctx.perturbation);
        let runs = finished_runs(&mut out, results);
        let get = |key: &str| runs.iter().find(|r| r.case.key == key);
        fig5(&mut out, &get);
        fig6(&mut out, &get, &self.len);
        fig7(&mut out, &get);
        table_i(&mut out, &get);
        figure_goldens(&mut out, &get, &self.len);
        for run in &runs {
            let (w, note) = figures::work_points(run, &self.len);
            out.work.extend(w);
            out.notes.push(note);
            out.notes.push(figures::cost_note(run));
            out.golden.push(figures::golden_mean(run));
        }
        let collisions: u64 = runs.iter().map(|r| r.collisions).sum();
        out.notes.push(format!(
            "{collisions} collisions in all. Errors are block-averaging standard errors; where 1/√t holds, halving an error costs 4× the measured length ({} cpp now).",
            self.len.cpp
        ));
        out.notes.push("Fig. 1 (MD side): the scene md_profile_fig1_full (MD n(r)/n_c at Ω = 2, N = 1250 beside the hydrostatic line; the caption's f = 0.356 is f(Ω²−1)/2).".into());
        out
    }
}

type Get<'a> = dyn Fn(&str) -> Option<&'a CaseRun> + 'a;

/// The curves of Figs. 5, 6 and 7 as record-only golden tables
/// ([`figures::stored`]): `fig5_snapshots`, `fig6_snapshots`, `fig6_a1`,
/// `fig6_com`, `fig7_p1`, each in its figure's panel order.
fn figure_goldens<'a>(out: &mut SceneOutput, get: &Get<'a>, len: &Lengths) {
    let runs = |keys: &mut dyn Iterator<Item = &'static str>| -> Vec<&'a CaseRun> {
        keys.filter_map(get).collect()
    };
    let fig5 = runs(&mut FIG5.iter().map(|p| p.1));
    let fig6 = runs(&mut FIG6_ROWS.iter().map(|p| p.1));
    let fig7 = runs(&mut FIG7.iter().map(|p| p.1));
    out.golden.extend([
        figures::stored::snapshots("fig5_snapshots", &fig5),
        figures::stored::snapshots("fig6_snapshots", &fig6),
        figures::stored::a1_series("fig6_a1", &fig6, len),
        figures::stored::com("fig6_com", &fig6, len),
        figures::stored::p1("fig7_p1", &fig7),
    ]);
}

fn fig5<'a>(out: &mut SceneOutput, get: &Get<'a>) {
    for (letter, key, state) in FIG5 {
        let Some(run) = get(key) else { continue };
        let name = format!("Fig. 5({letter}) {}", run.case.label());
        out.checks.push(figures::classification_check(
            &name,
            run,
            state,
            "paper Fig. 5: (a), (b) annular, (c) broken symmetry (phase separated)",
        ));
        out.checks.push(figures::snapshot_check(run));
        snapshot_panel(out, run, 5, letter);
    }
}

/// The snapshot artifacts of panel `letter` of Fig. `fig`, or an error
/// check when they cannot be drawn.
fn snapshot_panel(out: &mut SceneOutput, run: &CaseRun, fig: u32, letter: &str) {
    let artifacts = figures::snapshot_artifacts(
        run,
        &format!("fig{fig}{letter}"),
        &format!("Fig. {fig}({letter}): {}", run.case.label()),
    )
    .or_check(format!("Fig. {fig}({letter}) snapshot"), Rule::Exact);
    if let Some(a) = out.ok(artifacts) {
        out.artifacts.extend(a);
    }
}

fn fig6<'a>(out: &mut SceneOutput, get: &Get<'a>, len: &Lengths) {
    let mut com = Vec::new();
    let mut a1 = Vec::new();
    let mut rows: Vec<(&str, &CaseRun)> = Vec::new();
    for (letter, key, state) in FIG6_ROWS {
        let Some(run) = get(key) else { continue };
        rows.push((letter, run));
        out.checks.push(figures::classification_check(
            &format!("Fig. 6({letter}) {}", run.case.label()),
            run,
            state,
            "paper Fig. 6: (a), (b) annular, (c), (d) broken symmetry",
        ));
        snapshot_panel(out, run, 6, letter);
        if let Some(mut s) = figures::com_series(run, len) {
            s.label = format!("({letter}) {}", s.label);
            com.push(s);
        }
        let mut s = figures::a1_time_series(run, len);
        s.label = format!("({letter}) {}", s.label);
        a1.push(s);
        if let Some(c) = &run.com {
            out.golden.push(GoldenItem::Scalar {
                name: format!("{}_com_radius", run.case.key),
                value: Value::from(&c.radius),
                rule: GoldenRule::Statistical,
            });
            out.notes.push(format!(
                "Fig. 6({letter}) {}: ⟨|R_cm|⟩ = {:.3} ± {:.3} d (R_int = {}, R_ext = {})",
                run.case.label(),
                c.radius.value,
                c.radius.error,
                run.case.r_int,
                run.case.r_int * run.case.omega
            ));
        }
    }
    out.plots.push(figures::fig6_com_plot(com));
    out.plots.push(figures::fig6_a1_plot(a1));
    let find = |l: &str| rows.iter().find(|(x, _)| *x == l).map(|(_, r)| *r);
    let src = |s: &str| Source::Literature(format!("paper Sec. III (Fig. 6): {s}"));
    if let (Some(c), Some(d)) = (find("c"), find("d")) {
        out.checks.push(Check::compare(
            "Fig. 6: ⟨A_1²/a_0²⟩ of (c) (deep) above that of (d) (near the border)",
            Value::from(&c.p1.mean),
            Reference {
                value: Value::from(&d.p1.mean),
                source: src("the averaged A_1²/a_0² in (c) is larger than in (d)"),
            },
            Rule::Above,
        ));
        out.checks.push(Check::statement(
            "Fig. 6: P_1 of (d) (near the border) wider than that of (c) (deep), beyond one bin",
            d.p1.width_half_max > c.p1.width_half_max + d.p1.bin_width,
            format!(
                "width at half maximum (d) {:.3}, (c) {:.3}, bin width {}",
                d.p1.width_half_max, c.p1.width_half_max, d.p1.bin_width
            ),
            src("near the phase separation border the fluctuations are stronger (case (d))"),
        ));
    }
    let radius = |r: &CaseRun| r.com.as_ref().map(|c| Value::from(&c.radius));
    if let (Some(a), Some(b)) = (find("a").and_then(radius), find("b").and_then(radius)) {
        out.checks.push(Check::compare(
            "Fig. 6: COM fluctuations of (b) (dense annular) below those of (a) (dilute annular)",
            b,
            Reference {
                value: a,
                source: src("in case (b) the fluctuations are much weaker than in case (a)"),
            },
            Rule::Below,
        ));
        for l in ["c", "d"] {
            if let Some(s) = find(l).and_then(radius) {
                let big = if a.value > b.value { a } else { b };
                out.checks.push(Check::compare(
                    format!("Fig. 6: ⟨|R_cm|⟩ of the annular states below that of ({l})"),
                    big,
                    Reference {
                        value: s,
                        source: src("annular states: COM near the centre; broken symmetry: a droplet off-centre"),
                    },
                    Rule::Below,
                ));
            }
        }
    }
}

fn fig7<'a>(out: &mut SceneOutput, get: &Get<'a>) {
    let mut csv = String::from(
        "panel,omega,n,f,max_location,width_half_max,bin_width,mean_a1_sq,mean_a1_sq_error,state,paper_state\n",
    );
    for (omega, panels) in [(3.0, &FIG7[..4]), (5.0, &FIG7[4..])] {
        let runs: Vec<&CaseRun> = panels.iter().filter_map(|(_, k, _)| get(k)).collect();
        out.plots.push(figures::p1_plot(
            &format!("fig7_omega{omega}"),
            &format!("Fig. 7: P_1(A_1²/a_0²) at Ω = {omega}"),
            &runs,
        ));
        for (letter, key, state) in panels {
            let Some(run) = get(key) else { continue };
            out.checks.push(figures::classification_check(
                &format!("Fig. 7({letter}) {}", run.case.label()),
                run,
                *state,
                "paper Fig. 7: annular at the lowest and highest N, phase separated in between",
            ));
            out.notes
                .push(format!("Fig. 7({letter}) {}", figures::p1_summary(run)));
            let p = &run.p1;
            csv.push_str(&format!(
                "{letter},{omega},{},{},{},{},{},{},{},{},{}\n",
                run.case.n,
                run.case.f(),
                p.max_location,
                p.width_half_max,
                p.bin_width,
                p.mean.value,
                p.mean.error,
                State::of(run).label(),
                state.label()
            ));
        }
    }
    out.artifacts.push(Artifact {
        name: "fig7_summary".into(),
        title: "Fig. 7: maximum and width at half maximum of each P_1".into(),
        kind: ArtifactKind::Csv,
        content: csv,
    });
}

fn table_i<'a>(out: &mut SceneOutput, get: &Get<'a>) {
    let mut csv =
        String::from("case,omega,n,k,ours,ours_error,paper,paper_error,deviation_sigma\n");
    let mut series = Vec::new();
    for (letter, key, paper) in TABLE_I {
        let Some(run) = get(key) else { continue };
        let Some(sp) = &run.spectrum else {
            out.checks.push(Check::error(
                format!("Table I ({letter})"),
                &"no spectrum",
                Rule::Exact,
            ));
            continue;
        };
        let ks: Vec<f64> = (1..=3).map(|k| k as f64).collect();
        series.push(Series {
            label: format!("({letter}) {} MD", run.case.label()),
            x: ks.clone(),
            y: sp.value[..3].to_vec(),
            err: Some(sp.error[..3].to_vec()),
            points: true,
            colour: None,
        });
        series.push(Series {
            label: format!("({letter}) paper"),
            x: ks,
            y: paper.iter().map(|p| p.0).collect(),
            err: Some(paper.iter().map(|p| p.1).collect()),
            points: true,
            colour: None,
        });
        figures::table_i_entries(
            out,
            &mut csv,
            letter,
            letter,
            &format!("Table I ({letter}) {}", run.case.label()),
            run,
            sp,
            &paper,
        );
        // 1/√t: the run-length factor that brings our error to e'.
        let (e, pe) = (sp.error[0], paper[0].1);
        let factor = |target: f64| (e / target).powi(2);
        out.notes.push(format!(
            "Table I ({letter}) k = 1: our error {e:.4} vs the paper's {pe:.2}; a run {:.2}× as long would give the paper's error, {:.2}× half of it (if 1/√t holds, see the work table)",
            factor(pe),
            factor(0.5 * pe)
        ));
    }
    out.plots.push(Plot {
        name: "table_i".into(),
        title: "Table I: ⟨A_k²⟩/a_0², MD against the paper".into(),
        x_label: "azimuthal wavenumber k [1]".into(),
        y_label: "⟨A_k²⟩/a_0² [1]".into(),
        log_x: false,
        log_y: false,
        series,
    });
    out.artifacts.push(Artifact {
        name: "table_i".into(),
        title: "Table I: ours ± error beside the paper's, deviation in σ combined".into(),
        kind: ArtifactKind::Csv,
        content: csv,
    });
}
