//! Issue 6, first scene: the bifurcating k = 1 branch of 2-D steady states
//! at the paper's Λ = 81.09, Ω = 4 (main setting, dense border), on two
//! grids.
//!
//! Checks:
//! * the discrete bifurcation point converges to the continuous marginal
//!   border `stability::marginal_interval` (1-D eigenvalue solver, an
//!   independent engine): on a second-order scheme the finer grid's error is
//!   about ⅓ of the difference between the two grids, so it must lie within
//!   that difference;
//! * the dense border is subcritical: the branch's fold lies beyond the
//!   bifurcation point;
//! * the fold's f and amplitude, the criticality and the bifurcation f are
//!   pinned by golden data (the fold's second-order grid convergence is a
//!   test in `tests/suite/hydro2d.rs`; the coarse-grid fold is in the notes).
use crate::harness::{
    Check, Family, GoldenItem, GoldenRule, Reference, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Source, Suite, Value,
};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::hydro2d::{BorderSide, BranchOptions, Criticality, follow_branch};

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(BranchQuick)]
}

const OMEGA: f64 = 4.0;
use crate::paper::LAMBDA;
/// Coarse and fine grids (radial × angular intervals on [0, π]).
const GRIDS: [(usize, usize); 2] = [(20, 16), (40, 32)];

struct BranchQuick;

impl Scene for BranchQuick {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro2d_branch_quick",
            "2-D steady states (the full θ-dependent hydrostatics): the k = 1 branch from the dense marginal point at Ω = 4, Λ = 81.09 (main) on 20×16 and 40×32 grids: bifurcation f → 1-D marginal border, fold f converges, criticality; golden",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            2.0,
        )
        .with_parameters(serde_json::json!({ "omega": OMEGA, "lambda": LAMBDA, "setting": "main", "border": "high", "grids": GRIDS, "stop_at_fold": true }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let p = match HydroParams::new(OMEGA, LAMBDA, WallSetting::Main)
            .map(|p| p.with_perturbation(ctx.perturbation))
        {
            Ok(p) => p,
            Err(e) => {
                out.checks.push(Check::error("parameters", &e, Rule::Exact));
                return out;
            }
        };
        let mut runs = Vec::new();
        for (nr, nt) in GRIDS {
            let opt = BranchOptions::new(nr, nt).map(|o| o.stopping_at_fold(true));
            match opt.and_then(|opt| follow_branch(&p, BorderSide::High, &opt)) {
                Ok(b) => runs.push(b),
                Err(e) => {
                    out.checks.push(Check::error(
                        format!("branch on {nr}×{nt}"),
                        &e,
                        Rule::Exact,
                    ));
                    return out;
                }
            }
        }
        let (coarse, fine) = (&runs[0], &runs[1]);
        let secs = coarse.seconds + fine.seconds;
        let bif = |b: &crate::hydro2d::Branch| b.bifurcation.f;
        out.checks.push(
            Check::compare(
                "bifurcation f (40×32) = continuous f_max",
                Value::exact(bif(fine)),
                Reference {
                    value: Value::exact(fine.bifurcation.f_continuous),
                    source: Source::Engine("hydrostatics: 1-D marginal stability".into()),
                },
                Rule::Truncation {
                    bound: (bif(coarse) - bif(fine)).abs(),
                    reason: "second order: fine-grid error ≈ ⅓ |f(20×16) − f(40×32)|".into(),
                },
            )
            .timed(secs),
        );
        match (coarse.folds.first(), fine.folds.first()) {
            (Some(_), Some(ff)) => {
                out.checks.push(
                    Check::statement(
                        "fold lies beyond the bifurcation (subcritical dense border)",
                        ff.f > bif(fine) && fine.criticality == Criticality::Subcritical,
                        format!(
                            "bifurcation f = {:.7}, fold f = {:.7}, A_1²/a_0² at fold = {:.4}, {:?}",
                            bif(fine),
                            ff.f,
                            ff.a1sq,
                            fine.criticality
                        ),
                        Source::Engine("hydro2d continuation".into()),
                    )
                    .timed(secs),
                );
                out.golden.push(GoldenItem::Scalar {
                    name: "fold_f_40x32".into(),
                    value: Value::exact(ff.f),
                    rule: GoldenRule::Deterministic { rtol: 1e-8 },
                });
                out.golden.push(GoldenItem::Scalar {
                    name: "fold_a1sq_40x32".into(),
                    value: Value::exact(ff.a1sq),
                    rule: GoldenRule::Deterministic { rtol: 1e-6 },
                });
            }
            _ => out.checks.push(Check::statement(
                "fold found on both grids",
                false,
                format!(
                    "folds: {} (20×16), {} (40×32)",
                    coarse.folds.len(),
                    fine.folds.len()
                ),
                Source::Engine("hydro2d continuation".into()),
            )),
        }
        out.golden.push(GoldenItem::Scalar {
            name: "bifurcation_f_40x32".into(),
            value: Value::exact(bif(fine)),
            rule: GoldenRule::Deterministic { rtol: 1e-8 },
        });
        out.golden.push(GoldenItem::Text {
            name: "criticality".into(),
            value: format!("{:?}", fine.criticality),
        });
        if let Some(fc) = coarse.folds.first() {
            out.notes.push(format!("fold f on 20×16: {:.7}", fc.f));
        }
        out.notes.push(format!(
            "continuous marginal interval (k = 1): ({:.7}, {:.7}); branch points: {} (20×16), {} (40×32); end: {:?}",
            fine.bifurcation.f_other_continuous,
            fine.bifurcation.f_continuous,
            coarse.points.len(),
            fine.points.len(),
            fine.end
        ));
        out
    }
}
