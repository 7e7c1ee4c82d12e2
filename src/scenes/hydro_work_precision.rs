//! Error against run time of the deterministic solvers: the work-precision
//! table of `crate::hydro::workprecision` (rtol 1e-3 … 1e-12 against a
//! tight reference at 1e-13 and, where one exists, an analytic small-Λ
//! limit). Pinned by `golden/hydro_work_precision.csv`.
use crate::harness::scene::{OrCheck, SceneResult};
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Reference, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Source, Suite, Value, WorkPoint,
};
use crate::hydro::workprecision::{WorkPrecisionOptions, WorkPrecisionRow, table};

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
        let stages = stages(&mut out);
        out.push_stage(stages);
        out
    }
}

/// Outputs at this solver rtol are checked against the tight reference.
const CHECKED_RTOL: f64 = 1e-8;

/// f_c, P_c and k_max's f are stationary points of the border curves:
/// known to √rtol, 1e-4 at [`CHECKED_RTOL`].
const STATIONARY_REL: f64 = 1e-4;

/// Golden rtol of the reference column: a tight row's reference is the
/// same code at 1e-13, but √rtol-known stationary quantities make 1e-13 →
/// rel 1e-11 too strict, so it is compared at the loosest reference
/// accuracy, 1e-7.
const REFERENCE_GOLDEN_RTOL: f64 = 1e-7;

/// The table, its checks, work points, notes and golden table.
fn stages(out: &mut SceneOutput) -> SceneResult<()> {
    let opts = WorkPrecisionOptions::default();
    let rows = table(&opts).or_check("work-precision table", Rule::Exact)?;
    let ids = quantity_ids(&rows);
    tight_checks(out, &rows, &opts);
    for r in &rows {
        out.work.push(WorkPoint {
            series: quantity(r),
            knob: format!("rtol={:.0e}", r.rtol),
            error: r.rel_error,
            seconds: r.seconds,
        });
    }
    for (i, u) in ids.iter().enumerate() {
        out.notes.push(format!("quantity id {i}: {u}"));
    }
    for r in rows.iter().filter(|r| !r.note.is_empty()) {
        out.notes
            .push(format!("{} at rtol {:.0e}: {}", r.quantity, r.rtol, r.note));
    }
    out.golden.push(golden_table(&rows, &ids));
    Ok(())
}

/// "quantity vs reference kind" of a row.
fn quantity(r: &WorkPrecisionRow) -> String {
    format!("{} vs {}", r.quantity, r.reference_kind)
}

/// The distinct quantities, sorted: their index is the id in the golden
/// table (CSV columns are numeric; the legend is in the notes).
fn quantity_ids(rows: &[WorkPrecisionRow]) -> Vec<String> {
    let mut names: Vec<String> = rows.iter().map(quantity).collect();
    names.dedup();
    names.sort();
    names.dedup();
    names
}

/// The error must fall as the tolerance tightens: at [`CHECKED_RTOL`] each
/// tight-referenced output is within solver_rel(1e-8) of its reference.
fn tight_checks(out: &mut SceneOutput, rows: &[WorkPrecisionRow], opts: &WorkPrecisionOptions) {
    for r in rows
        .iter()
        .filter(|r| r.rtol == CHECKED_RTOL && r.reference_kind == "tight")
    {
        let name = format!(
            "{} at rtol 1e-8 vs rtol {:.0e}",
            r.quantity, opts.reference_rtol
        );
        if r.value.is_nan() {
            out.checks.push(Check::error(
                name,
                &r.note,
                Rule::SolverRel { rtol: CHECKED_RTOL },
            ));
            continue;
        }
        let rtol = if r.quantity.contains("critical_f")
            || r.quantity.contains("critical_p")
            || r.quantity.contains("kmax_f")
        {
            STATIONARY_REL
        } else {
            CHECKED_RTOL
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
}

/// The golden table: quantity id, rtol, analytic flag, value, reference
/// (gated at [`REFERENCE_GOLDEN_RTOL`]), relative error, seconds.
fn golden_table(rows: &[WorkPrecisionRow], ids: &[String]) -> GoldenItem {
    type Pick = fn(&WorkPrecisionRow) -> f64;
    let rec = GoldenRule::RecordOnly;
    let id = |r: &WorkPrecisionRow| {
        let n = quantity(r);
        ids.iter().position(|u| *u == n).unwrap_or(usize::MAX) as f64
    };
    let by_row: [(&str, Pick, GoldenRule); 6] = [
        ("rtol [1]", |r| r.rtol, rec),
        (
            "analytic_reference [1]",
            |r| f64::from(u8::from(r.reference_kind == "analytic")),
            rec,
        ),
        ("value [unit of the quantity]", |r| r.value, rec),
        (
            "reference [unit of the quantity]",
            |r| r.reference,
            GoldenRule::Deterministic {
                rtol: REFERENCE_GOLDEN_RTOL,
            },
        ),
        ("rel_error [1]", |r| r.rel_error, rec),
        ("seconds [s]", |r| r.seconds, rec),
    ];
    let mut columns = vec![Column::plain(
        "quantity_id [1]",
        rows.iter().map(id).collect(),
        rec,
    )];
    columns.extend(
        by_row
            .into_iter()
            .map(|(name, pick, rule)| Column::plain(name, rows.iter().map(pick).collect(), rule)),
    );
    GoldenItem::Table {
        name: String::new(),
        columns,
    }
}
