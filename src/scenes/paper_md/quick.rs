//! The cheap variant of the paper's MD figures (quick suite): two short
//! runs at Ω = 5, Λ = 81.09 through the same pipeline as the full scenes
//! (P_1 classification, snapshot picture + XYZ, COM and A_1²/a_0² series):
//! N = 527 (f = 0.0125, far below the k = 1 instability (0.041, 0.098):
//! annular) and N = 3000 (f = 0.071, deep inside it: phase separated).
use super::cases::{Case, CaseRun, Lengths, Wants, finished_runs, run_cases};
use super::figures::{self, State};
use crate::harness::{
    Check, Family, Plot, Reference, Rule, Scene, SceneContext, SceneMeta, SceneOutput, Source,
    Suite, Value,
};

const CASES: [(Case, Wants); 2] = [
    (Case::paper("o5_n527", 5.0, 527), Wants::COM_AND_SNAPSHOT),
    (Case::paper("o5_n3000", 5.0, 3000), Wants::COM_AND_SNAPSHOT),
];

const LEN: Lengths = Lengths {
    warmup_cpp: 500.0,
    cpp: 1000.0,
    sample_every_cpp: 10.0,
    p1_bin_width: 0.02,
};

/// The quick scene.
pub struct Quick;

impl Scene for Quick {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "paper_md_quick",
            "Paper MD figure pipeline, cheap: Ω = 5, N = 527 (annular) and N = 3000 (phase separated) at Λ = 81.09, 1000 cpp: P_1 maximum classification, snapshot picture + XYZ, COM and A_1²/a_0² series",
            &[Suite::Quick],
            Family::Md,
            LEN.expected_seconds(&CASES),
        )
        .seeded(5300)
        .with_parameters(LEN.scene_parameters(&CASES))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let runs = finished_runs(
            &mut out,
            run_cases(self.name(), 5300, &CASES, &LEN, ctx.perturbation),
        );
        let src =
            "paper Sec. III: annular far below the instability, phase separated deep inside it";
        let mut com = Vec::new();
        let mut a1 = Vec::new();
        for (run, state) in runs.iter().zip([State::Annular, State::Separated]) {
            out.checks.push(figures::classification_check(
                &run.case.label(),
                run,
                state,
                src,
            ));
            out.checks.push(figures::snapshot_check(run));
            match figures::snapshot_artifacts(run, run.case.key, &run.case.label()) {
                Ok(a) => out.artifacts.extend(a),
                Err(e) => out.checks.push(Check::error("snapshot", &e, Rule::Exact)),
            }
            com.extend(figures::com_series(run, &LEN));
            a1.push(figures::a1_time_series(run, &LEN));
            out.notes.push(figures::p1_summary(run));
            let (w, note) = figures::work_points(run, &LEN);
            out.work.extend(w);
            out.notes.push(note);
            out.notes.push(figures::cost_note(run));
            out.golden.push(figures::golden_state(run));
            if state == State::Annular {
                // The dilute annular run decorrelates within a few samples
                // (reliable error); the cluster's mean does not in 1000 cpp.
                out.golden.push(figures::golden_mean(run));
            }
        }
        if let [dilute, dense] = &runs[..] {
            out.checks.push(Check::compare(
                "⟨A_1²/a_0²⟩ of the separated state above the annular one",
                Value::from(&dense.p1.mean),
                Reference {
                    value: Value::from(&dilute.p1.mean),
                    source: Source::Literature("paper Sec. III (Fig. 6)".into()),
                },
                Rule::Above,
            ));
        }
        let refs: Vec<&CaseRun> = runs.iter().collect();
        out.plots.push(figures::p1_plot(
            "p1",
            "P_1(A_1²/a_0²) at Ω = 5 (quick)",
            &refs,
        ));
        out.plots.push(Plot {
            name: "com".into(),
            title: "centre of mass every 150 cpp (quick)".into(),
            x_label: "x_com [d]".into(),
            y_label: "y_com [d]".into(),
            log_x: false,
            log_y: false,
            series: com,
        });
        out.plots.push(Plot {
            name: "a1".into(),
            title: "A_1²/a_0² every 150 cpp (quick)".into(),
            x_label: "collisions per particle after the warm-up [1]".into(),
            y_label: "A_1²/a_0² [1]".into(),
            log_x: false,
            log_y: false,
            series: a1,
        });
        out
    }
}
