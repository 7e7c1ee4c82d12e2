//! Error against run time of the deterministic solvers: the work-precision
//! table of `crate::hydro::workprecision` (rtol 1e-3 … 1e-12 against a
//! tight reference at 1e-13 and, where one exists, an analytic small-Λ
//! limit). Pinned by `golden/hydro_work_precision.csv`.
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Reference, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Source, Suite, Value, WorkPoint,
};
use crate::hydro::workprecision::{WorkPrecisionOptions, table};

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(WorkPrecision)]
}

struct WorkPrecision;

impl Scene for WorkPrecision {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_work_precision",
            "Work-precision study of the hydrostatic solvers (f(z_Ω), z_Ω(f), P, spinodal and marginal borders, k_max, critical point): error against a tight reference and an analytic limit for rtol 1e-3…1e-12, beside the run time",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            5.0,
        )
        .with_parameters({
                let o = WorkPrecisionOptions::default();
                serde_json::json!({ "rtols": o.rtols, "reference_rtol": o.reference_rtol, "stability": o.stability, "critical": o.critical,
                    "cases": "hydro::workprecision: Ω = 1.5, Λ = 1e4, main, z_Ω = 2; critical at Ω = 1.5; analytic at Ω = 2, Λ = 1e-6" })
            })
    }
    fn run(&self, _ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let opts = WorkPrecisionOptions::default();
        let rows = match table(&opts) {
            Ok(r) => r,
            Err(e) => {
                out.checks
                    .push(Check::error("work-precision table", &e, Rule::Exact));
                return out;
            }
        };
        // Quantity names become ids (CSV columns are numeric); the legend is in the notes.
        let mut names: Vec<String> = rows
            .iter()
            .map(|r| format!("{} vs {}", r.quantity, r.reference_kind))
            .collect();
        names.dedup();
        let mut uniq = names.clone();
        uniq.sort();
        uniq.dedup();
        let id = |r: &crate::hydro::workprecision::WorkPrecisionRow| {
            let n = format!("{} vs {}", r.quantity, r.reference_kind);
            uniq.iter().position(|u| *u == n).unwrap_or(usize::MAX) as f64
        };
        // The error must fall as the tolerance tightens: at rtol = 1e-8 each
        // tight-referenced output is within solver_rel(1e-8) of its reference.
        for r in rows
            .iter()
            .filter(|r| r.rtol == 1e-8 && r.reference_kind == "tight")
        {
            let name = format!(
                "{} at rtol 1e-8 vs rtol {:.0e}",
                r.quantity, opts.reference_rtol
            );
            if r.value.is_nan() {
                out.checks
                    .push(Check::error(name, &r.note, Rule::SolverRel { rtol: 1e-8 }));
                continue;
            }
            // f_c and P_c are stationary points of the border curves: known to √rtol.
            let rtol = if r.quantity.contains("critical_f")
                || r.quantity.contains("critical_p")
                || r.quantity.contains("kmax_f")
            {
                1e-4
            } else {
                1e-8
            };
            out.checks.push(
                Check::compare(
                    name,
                    Value::exact(r.value),
                    Reference {
                        value: Value::exact(r.reference),
                        source: Source::Engine(format!(
                            "same solver at rtol {:.0e}",
                            opts.reference_rtol
                        )),
                    },
                    Rule::SolverRel { rtol },
                )
                .timed(r.seconds),
            );
        }
        for r in &rows {
            out.work.push(WorkPoint {
                series: format!("{} vs {}", r.quantity, r.reference_kind),
                knob: format!("rtol={:.0e}", r.rtol),
                error: r.rel_error,
                seconds: r.seconds,
            });
        }
        for (i, u) in uniq.iter().enumerate() {
            out.notes.push(format!("quantity id {i}: {u}"));
        }
        for r in rows.iter().filter(|r| !r.note.is_empty()) {
            out.notes
                .push(format!("{} at rtol {:.0e}: {}", r.quantity, r.rtol, r.note));
        }
        let col = |name: &str, v: Vec<f64>, rule| Column {
            name: name.into(),
            values: v,
            rule,
            error_column: None,
        };
        out.golden.push(GoldenItem::Table {
            name: String::new(),
            columns: vec![
                col(
                    "quantity_id",
                    rows.iter().map(id).collect(),
                    GoldenRule::RecordOnly,
                ),
                col(
                    "rtol",
                    rows.iter().map(|r| r.rtol).collect(),
                    GoldenRule::RecordOnly,
                ),
                col(
                    "analytic_reference",
                    rows.iter()
                        .map(|r| {
                            if r.reference_kind == "analytic" {
                                1.0
                            } else {
                                0.0
                            }
                        })
                        .collect(),
                    GoldenRule::RecordOnly,
                ),
                col(
                    "value",
                    rows.iter().map(|r| r.value).collect(),
                    GoldenRule::RecordOnly,
                ),
                // The reference of a tight row is the same code at 1e-13; √rtol-known
                // stationary quantities make 1e-13 → rel 1e-11 too strict, so the
                // reference column is compared at the loosest reference accuracy, 1e-7.
                col(
                    "reference",
                    rows.iter().map(|r| r.reference).collect(),
                    GoldenRule::Deterministic { rtol: 1e-7 },
                ),
                col(
                    "rel_error",
                    rows.iter().map(|r| r.rel_error).collect(),
                    GoldenRule::RecordOnly,
                ),
                col(
                    "seconds",
                    rows.iter().map(|r| r.seconds).collect(),
                    GoldenRule::RecordOnly,
                ),
            ],
        });
        out
    }
}
