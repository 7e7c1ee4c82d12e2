//! Check 6 completed (issue 22 item 2): MD with an inelastic outer wall
//! against the inelastic-wall hydrostatics, in the annular cases of check 6
//! and Fig. 10 (μ = 0.92, R_int = 22, μ_w = 0.99, main setting).
//!
//! Per case one MD run with profile, temperature, pressure and transport,
//! through [`crate::compare::evaluate`] twice: with the wall condition of
//! [`crate::hydro::wall`] (β_w of the mapped R') and, for contrast, with
//! the elastic wall. Checked:
//! * the wall's share of the injected energy, MD (`transport`: wall loss
//!   over all dissipated power) against the model's w(r_w)/w(r_t);
//! * the density profile: L2 in MD error bars, the rule of check 3;
//! * the wall condition fits the MD density no worse than the elastic wall.
//!
//! The separated cases are not compared: their 1-D state is unstable.
use crate::compare::{self as compare_hydro, Comparison};
use crate::harness::scene::{SceneError, SceneResult};
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Reference, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Source, Suite, Value,
};
use crate::hydro::model::HydroModel;
use crate::md::observables::{RunPlan, run_md};
use crate::md::{Domain, MdConfig};

/// One annular MD case with the inelastic wall.
#[derive(Debug, Clone, Copy)]
struct Case {
    label: &'static str,
    omega: f64,
    n: usize,
    seed: u64,
}

const CASES: [Case; 2] = [
    Case {
        label: "check 6 annular",
        omega: 3.0,
        n: 421,
        seed: 611,
    },
    Case {
        label: "Fig. 10 annular",
        omega: 5.0,
        n: 527,
        seed: 612,
    },
];

const MU_WALL: f64 = 0.99;
const WARMUP_CPP: f64 = 2000.0;
const CPP: f64 = 40000.0;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(WallCompare)]
}

struct WallCompare;

fn cfg(c: &Case, mu_wall: Option<f64>, ctx: &SceneContext) -> Result<MdConfig, String> {
    MdConfig::new(
        Domain::main_setting(crate::paper::R_INT, c.omega, 1.0, mu_wall),
        c.n,
        crate::paper::MU,
        c.seed,
    )
    .map(|c| c.with_perturbation(ctx.perturbation))
    .map_err(|e| e.to_string())
}

/// The MD run and its comparisons with the wall and with the elastic wall.
fn compare(c: &Case, ctx: &SceneContext) -> Result<(Comparison, Comparison, f64, String), String> {
    let with = cfg(c, Some(MU_WALL), ctx)?;
    let plan = compare_hydro::comparison_plan(WARMUP_CPP, CPP, crate::paper::R_INT, c.omega);
    let plan = RunPlan::new(plan, &with).map_err(|e| e.to_string())?;
    let md = run_md(&with, &plan).map_err(|e| e.to_string())?;
    let models = [HydroModel::PAPER];
    let wall = compare_hydro::evaluate(&with, &md, &models).map_err(|e| e.to_string())?;
    // The same MD data against the elastic-wall hydrostatics: only the
    // configuration's wall differs, which is all evaluate reads of it.
    let elastic =
        compare_hydro::evaluate(&cfg(c, None, ctx)?, &md, &models).map_err(|e| e.to_string())?;
    Ok((wall.0, elastic.0, md.seconds, local_wall_note(c, &md)))
}

/// The wall formula on the MD's own wall data: the wall power W and the
/// momentum flux Π = (1 + μ_w)/2 · p_w per unit length at R_ext give
/// `W/(2π R_ext p_w) = (1 − μ_w²) √T_eff/√(2π)`
/// ([`crate::hydro::wall::energy_loss_rate`]); T_eff against the MD
/// temperature of the bin at the wall.
fn local_wall_note(c: &Case, md: &crate::md::observables::MdResult) -> String {
    let o = &md.observables;
    let (Some(tr), Some(pw), Some(t)) = (
        o.transport.as_ref(),
        o.pressure.as_ref().and_then(|p| p.wall_outer.as_ref()),
        o.temperature
            .as_ref()
            .and_then(|t| t.profile.as_ref())
            .and_then(|t| t.value.last().copied().flatten()),
    ) else {
        return format!("{}: no local wall data", c.label);
    };
    let r_ext = c.omega * crate::paper::R_INT;
    let p = pw.value * 2.0 / (1.0 + MU_WALL);
    let per_len = tr.wall_loss.value / (std::f64::consts::TAU * r_ext);
    let t_eff = std::f64::consts::TAU * (per_len / (p * (1.0 - MU_WALL * MU_WALL))).powi(2);
    format!(
        "{}: the wall formula on the MD's own wall data: W = {:.5} ± {:.5}, p_w = {:.6}: T_eff = {t_eff:.4}, MD T in the wall bin {t:.4} (ratio {:.3}: the disks reach the wall hotter than the local T)",
        c.label,
        tr.wall_loss.value,
        tr.wall_loss.error,
        p,
        t_eff / t
    )
}

impl Scene for WallCompare {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "md_inelastic_wall_compare_full",
            "MD with an inelastic outer wall (μ_w = 0.99, μ = 0.92, R_int = 22) against the inelastic-wall hydrostatics in the annular cases of check 6 (Ω = 3, N = 421) and Fig. 10 (Ω = 5, N = 527): the wall's share of the injected energy, the density profile (rule of check 3) and the wall condition against the elastic wall (VALIDATION.md check 6)",
            &[Suite::Full],
            Family::Md,
            CASES.iter().map(|c| c.n as f64).sum::<f64>() * (WARMUP_CPP + CPP) / 3e5,
        )
        .seeded(CASES[0].seed)
        .with_parameters(serde_json::json!({
            "cases": CASES.iter().map(|c| serde_json::json!({"label": c.label, "omega": c.omega, "n": c.n, "seed": c.seed,
                "mu_wall": MU_WALL, "mu": crate::paper::MU, "r_int": crate::paper::R_INT})).collect::<Vec<_>>(),
            "setting": "main", "warmup_cpp": WARMUP_CPP, "cpp": CPP,
            "sample_every_cpp": compare_hydro::DEFAULT_SAMPLE_EVERY_CPP, "model": "paper" }))
    }

    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let mut rows = Vec::new();
        for c in &CASES {
            let stage = compare(c, ctx)
                .map_err(|e| SceneError::new(c.label, &e, Rule::Exact))
                .and_then(|(w, e, s, note)| {
                    self.checks(&mut out, c, &w, &e, s)?;
                    out.notes.push(note);
                    rows.push((*c, w, e));
                    Ok(())
                });
            out.push_stage(stage);
        }
        if rows.len() == CASES.len() {
            out.golden.push(golden_table(&rows));
        }
        out
    }
}

impl WallCompare {
    fn checks(
        &self,
        out: &mut SceneOutput,
        c: &Case,
        wall: &Comparison,
        elastic: &Comparison,
        seconds: f64,
    ) -> SceneResult<()> {
        let f = crate::units::f_of_n(c.n, crate::paper::R_INT, c.omega);
        let head = format!("{} (Ω = {}, N = {}, f = {f:.4})", c.label, c.omega, c.n);
        let (m, me) = (&wall.models[0], &elastic.models[0]);
        let frac_md = wall
            .wall_loss_fraction_md
            .ok_or_else(|| SceneError::new(&head, &"no wall loss in the MD result", Rule::Exact))?;
        let frac_h = m
            .wall_loss_fraction
            .ok_or_else(|| SceneError::new(&head, &"no wall loss in the model", Rule::Exact))?;
        let src = Source::Engine(format!(
            "hydrostatics with the inelastic-wall condition (β_w of R' = {})",
            wall.mapping.r_unit
        ));
        out.checks.push(
            Check::compare(
                format!("{head}: wall's share of the injected energy, MD vs hydrostatics"),
                Value::new(frac_md.value, frac_md.error),
                Reference {
                    value: Value::exact(frac_h),
                    source: src.clone(),
                },
                Rule::Sigma {
                    k: crate::tol::SIGMA_PASS,
                },
            )
            .timed(seconds),
        );
        let k = (wall.bins - 2) as f64;
        out.checks.push(
            Check::compare(
                format!("{head}: density L2 in MD error bars, inelastic-wall hydrostatics"),
                Value::exact(m.l2_sigma),
                Reference {
                    value: Value::exact(1.0),
                    source: src.clone(),
                },
                Rule::Truncation {
                    bound: 3.0 * (2.0 / k).sqrt(),
                    reason: "√(χ²/k) of a correct model is 1 ± √(2/k); 3 of those".into(),
                },
            )
            .timed(seconds),
        );
        out.checks.push(Check::statement(
            format!("{head}: the wall condition fits the MD density no worse than the elastic wall"),
            m.l2_rel <= me.l2_rel,
            format!(
                "density L2 rel {:.5} ± {:.5} with the wall, {:.5} ± {:.5} elastic (in MD error bars {:.3}, {:.3})",
                m.l2_rel, m.l2_rel_error, me.l2_rel, me.l2_rel_error, m.l2_sigma, me.l2_sigma
            ),
            src,
        ));
        out.notes.push(format!(
            "{head}: wall share MD {:.5} ± {:.5}, hydrostatics {frac_h:.5}; pressure ratio MD/hydro {:.4} ± {:.4} (elastic wall {:.4}); T_gas at the thermal wall {:.4} ± {:.4} T_w; {} collisions",
            frac_md.value,
            frac_md.error,
            m.pressure_ratio.value,
            m.pressure_ratio.error,
            me.pressure_ratio.value,
            m.t_gas_wall.value,
            m.t_gas_wall.error,
            wall.collisions
        ));
        Ok(())
    }
}

fn golden_table(rows: &[(Case, Comparison, Comparison)]) -> GoldenItem {
    let pick = |f: fn(&(Case, Comparison, Comparison)) -> f64| rows.iter().map(f).collect();
    use GoldenRule::RecordOnly as Rec;
    let det = GoldenRule::Deterministic {
        rtol: compare_hydro::RTOL,
    };
    let mut columns = vec![
        Column::plain("omega [1]", pick(|r| r.0.omega), Rec),
        Column::plain("n [disks]", pick(|r| r.0.n as f64), Rec),
    ];
    Column::push_with_errors(
        &mut columns,
        "wall_share_md [1]",
        pick(|r| r.1.wall_loss_fraction_md.map_or(f64::NAN, |m| m.value)),
        pick(|r| r.1.wall_loss_fraction_md.map_or(f64::NAN, |m| m.error)),
    );
    columns.push(Column::plain(
        "wall_share_hydro [1]",
        pick(|r| r.1.models[0].wall_loss_fraction.unwrap_or(f64::NAN)),
        det,
    ));
    Column::push_with_errors(
        &mut columns,
        "l2_rel_wall [1]",
        pick(|r| r.1.models[0].l2_rel),
        pick(|r| r.1.models[0].l2_rel_error),
    );
    Column::push_with_errors(
        &mut columns,
        "l2_rel_elastic [1]",
        pick(|r| r.2.models[0].l2_rel),
        pick(|r| r.2.models[0].l2_rel_error),
    );
    columns.push(Column::plain(
        "l2_sigma_wall [1]",
        pick(|r| r.1.models[0].l2_sigma),
        Rec,
    ));
    GoldenItem::Table {
        name: "cases".into(),
        columns,
    }
}
