//! Scenes of the growth rates from the linearised hydrodynamics (issue 16,
//! [`crate::hydro::growth`]).
//!
//! * `hydro_growth_crossing_quick`: γ₀(k = 1) vanishes at the hydrostatic
//!   marginal borders of [`crate::hydro::stability::marginal_interval`]
//!   (both borders, four (Ω, Λ), both settings), the mode there is static,
//!   and it grows on the inner side.
//! * `hydro_growth_rates_full`: the dispersion relation γ(k) at Table I (a),
//!   γ₀(f) across the instability interval at Ω = 3 and 5, the
//!   fastest-growing k, the grid-convergence table, and the count of
//!   unstable k against the 1-D marginal curve k(f).
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::annular::{self, HydroParams, WallSetting};
use crate::hydro::growth::scan::{self, STATE_RTOL};
use crate::hydro::growth::{GRIDS, GrowthProblem, Spectrum};
use crate::hydro::model::WallBc;
use crate::hydro::stability;
use crate::paper::GridLambda::{self, Paper as PAPER, Value as L};
use crate::paper::{MU, R_INT};
use crate::units::centre_accessible;

/// Tolerance of the 1-D marginal borders (accurate to ~1e-10 relative); a
/// local choice, far tighter than [`crate::tol::BORDER_RTOL`], because the
/// zero of γ₀ is compared with the border at [`CROSSING_REL`].
const GROWTH_BORDER_RTOL: f64 = 1e-10;

/// Issue 16 target: the zero of γ₀ equals the marginal border to this
/// relative accuracy.
const CROSSING_REL: f64 = 1e-5;

/// At the border the leading mode is static: its velocity amplitude
/// (Mach number per relative density amplitude) is ∝ |γ₀| R and |γ₀| is at
/// round-off there (≤ 1e-12 of |γ₁|), so 1e-6 leaves six orders of margin
/// while a non-static (acoustic, shear) mode has U = O(0.1–1).
const STATIC_AT_BORDER: f64 = 1e-6;

/// The statement `name` that the leading mode of `s` is static (real,
/// velocity amplitude below [`STATIC_AT_BORDER`]), with the analytic
/// reason `why`.
fn static_mode_check(name: String, s: &Spectrum, detail: String, why: &str) -> Check {
    Check::statement(
        name,
        s.leading_real && s.velocity_amplitude < STATIC_AT_BORDER,
        detail,
        Source::Analytic(why.into()),
    )
}

/// Issue 16 target: γ₀ at the shipped grid converged to this relative
/// accuracy against the finest grid (N = 112).
const GRID_CONVERGED_REL: f64 = 1e-6;

/// Golden rtol of a scan's abscissa (k or f): set, not computed, so
/// round-off only.
const GOLDEN_X_RTOL: f64 = 1e-8;

/// Golden rtol of γ₀: an eigenvalue of the discretised operator, stable
/// to ~1e-8 across platforms; 1e-6 leaves margin.
const GOLDEN_GAMMA_RTOL: f64 = 1e-6;

/// The golden table of one γ₀ scan: the abscissa column `x_name` and γ₀.
fn gamma_table(name: String, x_name: &str, x: Vec<f64>, gamma: Vec<f64>) -> GoldenItem {
    GoldenItem::Table {
        name,
        columns: vec![
            Column::plain(
                x_name,
                x,
                GoldenRule::Deterministic {
                    rtol: GOLDEN_X_RTOL,
                },
            ),
            Column::plain(
                "gamma [sqrt(T_0/m)/d]",
                gamma,
                GoldenRule::Deterministic {
                    rtol: GOLDEN_GAMMA_RTOL,
                },
            ),
        ],
    }
}

/// R_int at the paper's μ from Λ = (2π/3)(1 − μ)R².
fn r_of_lambda(lambda: f64) -> f64 {
    (lambda / crate::units::lambda_of(MU, 1.0)).sqrt()
}

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(Crossing), Box::new(Rates)]
}

/// (Ω, Λ) cases of the crossing check ([`PAPER`] stands for the paper's exact Λ).
const CASES: &[(f64, GridLambda)] = &[(1.5, L(1e4)), (3.0, L(1e3)), (3.0, PAPER), (5.0, PAPER)];

use super::hydro_borders::params;

struct Crossing;

impl Scene for Crossing {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_growth_crossing_quick",
            "Growth rates: γ₀(k = 1) of the linearised full hydrodynamics changes sign at the 1-D hydrostatic marginal borders (within 1e-5 relative), with a static mode (real, u → 0) there and growth on the inner side; four (Ω, Λ), both settings, μ = 0.92",
            &[Suite::Quick],
            Family::Hydro,
            4.0,
        )
        .with_parameters(serde_json::json!({ "cases_omega_lambda": CASES, "settings": ["main", "swapped"], "k": 1, "mu": MU,
                    "border_rtol": GROWTH_BORDER_RTOL, "crossing_rel": CROSSING_REL, "state_rtol": STATE_RTOL, "grids": GRIDS }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        for setting in [WallSetting::Main, WallSetting::Swapped] {
            for &(omega, lambda) in CASES {
                let label = format!("{} Ω = {omega}, Λ = {lambda}", setting.name());
                let p = match params(omega, lambda, setting, ctx.perturbation) {
                    Ok(p) => p,
                    Err(e) => {
                        out.checks.push(Check::error(label, &e, Rule::Exact));
                        continue;
                    }
                };
                let r = r_of_lambda(p.lambda());
                let (lo, hi) = match stability::marginal_interval(&p, 1.0, GROWTH_BORDER_RTOL) {
                    Ok(Some(i)) => i,
                    Ok(None) => {
                        out.notes.push(format!(
                            "{label}: no k = 1 instability interval (nothing to cross)"
                        ));
                        continue;
                    }
                    Err(e) => {
                        out.checks.push(Check::error(label, &e, Rule::Exact));
                        continue;
                    }
                };
                crossing_checks(&mut out, &p, r, &label, (lo, hi));
            }
        }
        // The inelastic outer wall (μ_w = 0.99, R = 22): the operator's
        // linearised wall row against the hydrostatic Robin end.
        let lossy = params(5.0, PAPER, WallSetting::Main, ctx.perturbation).and_then(|p| {
            crate::hydro::wall::loss_group(0.99, R_INT)
                .map_err(|e| e.to_string())
                .and_then(|b| p.with_wall_loss(b).map_err(|e| e.to_string()))
        });
        let label = "main Ω = 5, Λ = 81.09, μ_w = 0.99 (R = 22)";
        match lossy.and_then(|p| {
            stability::marginal_interval(&p, 1.0, GROWTH_BORDER_RTOL)
                .map_err(|e| e.to_string())
                .map(|iv| (p, iv))
        }) {
            Ok((p, Some(iv))) => crossing_checks(&mut out, &p, R_INT, label, iv),
            Ok((_, None)) => {
                out.checks
                    .push(Check::error(label, &"no k = 1 interval", Rule::Exact))
            }
            Err(e) => out.checks.push(Check::error(label, &e, Rule::Exact)),
        }
        jump_crossing_check(&mut out, ctx);
        out
    }
}

struct Rates;

/// A labelled dispersion case: (label, golden name, (params, f, R_int)).
type DispersionCase = (
    String,
    &'static str,
    Result<(HydroParams, f64, f64), String>,
);

/// Polynomial degrees of the convergence table.
const CONV_GRIDS: [usize; 6] = [24, 32, 40, 56, 80, 112];

/// Points of each γ₀(f) scan.
const SCAN_POINTS: usize = 41;

impl Scene for Rates {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_growth_rates_full",
            "Growth rates: the dispersion γ(k) at Table I (a) (centre-accessible mapping), γ₀(f) across the k = 1 instability interval at Ω = 3 and 5 (Λ = 81.09, R_int = 22), the fastest-growing k, the number of unstable k against the 1-D marginal curve k(f), and the grid-convergence table",
            &[Suite::Full],
            Family::Hydro,
            30.0,
        )
        .with_parameters(serde_json::json!({ "table_i_a": {"n": 2634, "omega": 3.0, "r_int": R_INT, "mu": MU, "mapping": "centre-accessible"},
                    "scan_omegas": [3.0, 5.0], "lambda": crate::paper::LAMBDA, "r_int": R_INT, "scan_points": SCAN_POINTS, "kmax": 6,
                    "convergence_grids": CONV_GRIDS, "state_rtol": STATE_RTOL,
                    "fastest_mode": {"omega": FASTEST_OMEGA, "mu": MU, "lambdas": FASTEST_LAMBDAS, "kmax": FASTEST_KMAX,
                        "f": "middle of the k = 1 marginal interval", "example": {"lambda": 1e4, "f": FASTEST_EXAMPLE_F}} }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        dispersions(&mut out, ctx);
        fastest_mode(&mut out, ctx);
        gamma_of_f(&mut out, ctx);
        convergence(&mut out, ctx);
        out
    }
}

/// Dispersion γ(k), k = 1…6, at Table I (a) and at the maximum of k(f),
/// Ω = 5: the unstable k against the 1-D marginal k(f); golden, plots.
fn dispersions(out: &mut SceneOutput, ctx: &SceneContext) {
    // --- dispersion at Table I (a) and at the maximum of k(f), Ω = 5
    let m = centre_accessible(R_INT, 3.0, MU, 2634);
    let k5 = params(5.0, PAPER, WallSetting::Main, ctx.perturbation).and_then(|p| {
        stability::kmax(&p, GROWTH_BORDER_RTOL)
            .map_err(|e| e.to_string())
            .map(|k| (p, k.f))
    });
    let mut cases: Vec<DispersionCase> = vec![(
        format!(
            "Table I (a) (N = 2634, Ω = 3, R_int = 22, μ = 0.92 → Ω' = {:.6}, Λ' = {:.4}, f' = {:.6}, R' = {})",
            m.omega, m.lambda, m.f, m.r_unit
        ),
        "dispersion",
        HydroParams::new(m.omega, m.lambda, WallSetting::Main)
            .map(|p| (p.with_perturbation(ctx.perturbation), m.f, m.r_unit))
            .map_err(|e| e.to_string()),
    )];
    cases.push((
        "Ω = 5, Λ = 81.09, R_int = 22 at the f of k_max".into(),
        "dispersion_omega5_kmax",
        k5.map(|(p, f)| (p, f, R_INT)),
    ));
    for (label, gname, case) in cases {
        let disp = case.and_then(|(p, f, r)| {
            let st = annular::solve_from_f(&p, f, STATE_RTOL).map_err(|e| e.to_string())?;
            let prob = GrowthProblem::new(&st, r).map_err(|e| e.to_string())?;
            let d = scan::dispersion(&prob, 6).map_err(|e| e.to_string())?;
            let kf = stability::marginal_k(&st, GROWTH_BORDER_RTOL).map_err(|e| e.to_string())?;
            Ok((d, kf, st.f()))
        });
        match disp {
            Ok((d, kf, f)) => {
                let ks: Vec<f64> = d.iter().map(|s| s.k as f64).collect();
                let g: Vec<f64> = d.iter().map(|s| s.gamma()).collect();
                let unstable = g.iter().filter(|&&x| x > 0.0).count();
                let expected = kf.map_or(0, |k| k.ceil() as usize - 1);
                out.checks.push(Check::statement(
                        format!("{label}: number of unstable k = number of integers below the 1-D marginal k(f)"),
                        unstable == expected,
                        format!("{unstable} unstable of k = 1…6 at f = {f:.6}; k(f) = {}", kf.map_or("none (stable for all k)".into(), |k| format!("{k:.6}"))),
                        Source::Engine("hydrostatics: stability::marginal_k".into()),
                    ));
                let kbest = d
                    .iter()
                    .max_by(|a, b| a.gamma().total_cmp(&b.gamma()))
                    .map_or(0, |s| s.k);
                out.notes.push(format!(
                    "{label}: γ(k) = {}; least stable / fastest-growing k = {kbest}",
                    d.iter()
                        .map(|s| format!(
                            "k={}: {:.4e}{}",
                            s.k,
                            s.gamma(),
                            if s.leading_real {
                                String::new()
                            } else {
                                format!("±{:.3e}i", s.eigenvalues[0].im)
                            }
                        ))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
                out.plots.push(Plot {
                    name: gname.into(),
                    title: format!("γ₀(k), {label} (MD units)"),
                    x_label: "azimuthal wavenumber k [1]".into(),
                    y_label: "γ₀ [(T₀/m)^½/d]".into(),
                    log_x: false,
                    log_y: false,
                    series: vec![Series {
                        label: "linearised hydrodynamics".into(),
                        x: ks.clone(),
                        y: g.clone(),
                        err: None,
                        points: true,
                        colour: None,
                    }],
                });
                out.golden.push(gamma_table(gname.into(), "k [1]", ks, g));
            }
            Err(e) => out.checks.push(Check::error(
                format!("{label}: dispersion"),
                &e,
                Rule::Exact,
            )),
        }
    }
}

/// The fastest-growing k against Λ: Ω, μ (R_int from Λ and μ), the Λ grid
/// and the modes examined.
const FASTEST_OMEGA: f64 = 1.5;
const FASTEST_LAMBDAS: [f64; 6] = [2e3, 3e3, 5e3, 1e4, 2e4, 3e4];
const FASTEST_KMAX: u32 = 8;
/// The worked example (Λ = 10⁴, R_int = 244): f of the quench proposal.
const FASTEST_EXAMPLE_F: f64 = 0.045;

/// R_int = (3Λ/(2π(1 − μ)))^½ at the paper's μ.
fn r_int_of(lambda: f64) -> f64 {
    (3.0 * lambda / (2.0 * std::f64::consts::PI * (1.0 - MU))).sqrt()
}

/// γ(k), k = 1 … `FASTEST_KMAX`, and the fastest-growing k at (Λ, f),
/// Ω = `FASTEST_OMEGA`, μ = 0.92.
fn fastest_at(p: &HydroParams, lambda: f64, f: f64) -> Result<(Vec<f64>, u32), String> {
    let st = annular::solve_from_f(p, f, STATE_RTOL).map_err(|e| e.to_string())?;
    let prob = GrowthProblem::new(&st, r_int_of(lambda)).map_err(|e| e.to_string())?;
    let d = scan::dispersion(&prob, FASTEST_KMAX).map_err(|e| e.to_string())?;
    let best = d
        .iter()
        .max_by(|a, b| a.gamma().total_cmp(&b.gamma()))
        .map_or(0, |s| s.k);
    Ok((d.iter().map(|s| s.gamma()).collect(), best))
}

/// The fastest-growing k against Λ at Ω = 1.5 (f in the middle of the
/// k = 1 interval): it is k = 1 only at moderate Λ. Golden table, plot,
/// and the check of the worked example (Λ = 10⁴, f = 0.045: k = 3).
fn fastest_mode(out: &mut SceneOutput, ctx: &SceneContext) {
    let (mut lam, mut fs, mut ks, mut gs) = (vec![], vec![], vec![], vec![]);
    let mut lines = vec![format!(
        "fastest-growing k against Λ (Ω = {FASTEST_OMEGA}, μ = {MU}, R_int = (3Λ/(2π(1 − μ)))^½, f = middle of the k = 1 interval, k = 1 … {FASTEST_KMAX}):"
    )];
    for &lambda in &FASTEST_LAMBDAS {
        let label = format!("Ω = {FASTEST_OMEGA}, Λ = {lambda}");
        let res = params(
            FASTEST_OMEGA,
            L(lambda),
            WallSetting::Main,
            ctx.perturbation,
        )
        .and_then(|p| {
            let iv = stability::marginal_interval(&p, 1.0, GROWTH_BORDER_RTOL)
                .map_err(|e| e.to_string())?;
            let Some((a, b)) = iv else { return Ok(None) };
            let f = 0.5 * (a + b);
            fastest_at(&p, lambda, f).map(|(g, k)| Some((a, b, f, g, k)))
        });
        match res {
            Ok(Some((a, b, f, g, k))) => {
                lines.push(format!(
                    "  Λ = {lambda} (R_int = {:.1}): interval ({a:.6}, {b:.6}), f = {f:.6}, fastest k = {k}; γ(k) = {}",
                    r_int_of(lambda),
                    g.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>().join(", ")
                ));
                lam.push(lambda);
                fs.push(f);
                ks.push(k as f64);
                gs.push(g[k as usize - 1]);
            }
            Ok(None) => lines.push(format!("  Λ = {lambda}: no k = 1 instability")),
            Err(e) => out
                .checks
                .push(Check::error(format!("{label}: fastest k"), &e, Rule::Exact)),
        }
    }
    out.notes.push(lines.join("\n"));
    out.plots.push(Plot {
        name: "fastest_k".into(),
        title: format!(
            "Fastest-growing k against Λ, Ω = {FASTEST_OMEGA}, μ = {MU}, f mid-interval"
        ),
        x_label: "Λ [1]".into(),
        y_label: "fastest-growing k [1]".into(),
        log_x: true,
        log_y: false,
        series: vec![Series {
            label: "linearised hydrodynamics".into(),
            x: lam.clone(),
            y: ks.clone(),
            err: None,
            points: true,
            colour: None,
        }],
    });
    let det = |rtol| GoldenRule::Deterministic { rtol };
    out.golden.push(GoldenItem::Table {
        name: "fastest_k".into(),
        columns: vec![
            Column::plain("lambda [1]", lam, GoldenRule::RecordOnly),
            Column::plain("f [1]", fs, det(GROWTH_BORDER_RTOL)),
            Column::plain("k_fastest [1]", ks, det(GOLDEN_X_RTOL)),
            Column::plain("gamma_max [sqrt(T_0/m)/d]", gs, det(GOLDEN_GAMMA_RTOL)),
        ],
    });
    // The worked example of VALIDATION.md (check 10) and of the quench.
    let example = params(FASTEST_OMEGA, L(1e4), WallSetting::Main, ctx.perturbation)
        .and_then(|p| fastest_at(&p, 1e4, FASTEST_EXAMPLE_F));
    match example {
        Ok((g, k)) => out.checks.push(Check::statement(
            format!("Ω = {FASTEST_OMEGA}, Λ = 1e4, R_int = 244, f = {FASTEST_EXAMPLE_F}: the fastest-growing mode is k = 3, not k = 1"),
            k == 3,
            format!(
                "fastest k = {k}; γ(k) = {}",
                g.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>().join(", ")
            ),
            Source::Engine("linearised hydrodynamics (growth operator)".into()),
        )),
        Err(e) => out.checks.push(Check::error("fastest k at Λ = 1e4, f = 0.045", &e, Rule::Exact)),
    }
}

/// γ₀(f), k = 1, across the instability interval at Ω = 3 and 5: positive
/// exactly inside (f_min, f_max), never oscillatory; golden, plot.
fn gamma_of_f(out: &mut SceneOutput, ctx: &SceneContext) {
    // --- γ₀(f) across the interval, Ω = 3 and 5
    let mut series = Vec::new();
    for omega in [3.0, 5.0] {
        let res = (|| -> Result<_, String> {
            let p = params(omega, PAPER, WallSetting::Main, ctx.perturbation)?;
            let (lo, hi) = stability::marginal_interval(&p, 1.0, GROWTH_BORDER_RTOL)
                .map_err(|e| e.to_string())?
                .ok_or("no k = 1 interval")?;
            let (a, b) = (lo - 0.25 * (hi - lo), hi + 0.25 * (hi - lo));
            let pts = scan::f_scan(&p, R_INT, WallBc::Ideal, 1, (a, b), SCAN_POINTS)
                .map_err(|e| e.to_string())?;
            Ok((lo, hi, pts))
        })();
        match res {
            Ok((lo, hi, pts)) => {
                let f: Vec<f64> = pts.iter().map(|q| q.f).collect();
                let g: Vec<f64> = pts.iter().map(|q| q.spectrum.gamma()).collect();
                let inside_ok = pts
                    .iter()
                    .all(|q| (q.spectrum.gamma() > 0.0) == (q.f > lo && q.f < hi));
                out.checks.push(Check::statement(
                        format!("Ω = {omega}: γ₀(k = 1) > 0 exactly inside (f_min, f_max) on the {SCAN_POINTS}-point scan"),
                        inside_ok,
                        format!("(f_min, f_max) = ({lo:.6}, {hi:.6}); max γ₀ = {:.4e}", g.iter().cloned().fold(f64::MIN, f64::max)),
                        Source::Engine("hydrostatics: stability::marginal_interval".into()),
                    ));
                let osc: Vec<String> = pts
                    .iter()
                    .filter(|q| !q.spectrum.leading_real)
                    .map(|q| format!("{:.4}", q.f))
                    .collect();
                let osc_unstable = pts
                    .iter()
                    .any(|q| !q.spectrum.leading_real && q.spectrum.gamma() > 0.0);
                out.checks.push(Check::statement(
                        format!("Ω = {omega}: no oscillatory instability (every growing leading mode is real)"),
                        !osc_unstable,
                        format!("leading mode a complex pair (decaying) at f = [{}]", osc.join(", ")),
                        Source::Analytic("the instability is the static (MSA) one".into()),
                    ));
                series.push(Series {
                    label: format!("Ω = {omega}"),
                    x: f.clone(),
                    y: g.clone(),
                    err: None,
                    points: false,
                    colour: None,
                });
                out.golden.push(gamma_table(
                    format!("gamma_of_f_omega{omega}"),
                    "f [1]",
                    f,
                    g,
                ));
            }
            Err(e) => out.checks.push(Check::error(
                format!("Ω = {omega}: γ₀(f) scan"),
                &e,
                Rule::Exact,
            )),
        }
    }
    out.plots.push(Plot {
        name: "gamma_of_f".into(),
        title: "γ₀(f), k = 1, Λ = 81.09, R_int = 22 (MD units)".into(),
        x_label: "area fraction f [1]".into(),
        y_label: "γ₀ [(T₀/m)^½/d]".into(),
        log_x: false,
        log_y: false,
        series,
    });
}

/// Grid convergence of γ₀ at three states: the shipped grid against N = 112.
fn convergence(out: &mut SceneOutput, ctx: &SceneContext) {
    // --- convergence table
    for (omega, f) in [(3.0, 0.105), (5.0, 0.07), (3.0, 0.2)] {
        let res = (|| -> Result<Vec<(usize, f64, f64)>, String> {
            let p = params(omega, PAPER, WallSetting::Main, ctx.perturbation)?;
            let st = annular::solve_from_f(&p, f, STATE_RTOL).map_err(|e| e.to_string())?;
            let prob = GrowthProblem::new(&st, R_INT).map_err(|e| e.to_string())?;
            CONV_GRIDS
                .iter()
                .map(|&n| {
                    prob.spectrum(1, n)
                        .map(|s| (n, s.eigenvalues[0].re, s.eigenvalues[0].im))
                        .map_err(|e| e.to_string())
                })
                .collect()
        })();
        match res {
            Ok(rows) => {
                let (_, gref, iref) = rows[rows.len() - 1];
                let scale = gref.hypot(iref);
                let table = rows
                    .iter()
                    .map(|&(n, g, i)| {
                        format!(
                            "N = {n}: {g:.12e}{:+.3e}i (|Δ|/|γ| = {:.1e})",
                            i,
                            (g - gref).hypot(i - iref) / scale
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("; ");
                out.notes
                    .push(format!("convergence Ω = {omega}, f = {f}: {table}"));
                let (_, g40, _) = rows[2];
                debug_assert_eq!(rows[2].0, GRIDS[0]);
                out.checks.push(Check::compare(
                    format!(
                        "Ω = {omega}, f = {f}: γ₀ at the shipped grid N = {} vs N = 112",
                        GRIDS[0]
                    ),
                    Value::exact(g40),
                    Reference {
                        value: Value::exact(gref),
                        source: Source::Engine("growth, N = 112".into()),
                    },
                    Rule::Truncation {
                        bound: GRID_CONVERGED_REL * scale,
                        reason: "target: converged to 1e-6 relative at the shipped grid".into(),
                    },
                ));
            }
            Err(e) => out.checks.push(Check::error(
                format!("convergence Ω = {omega}, f = {f}"),
                &e,
                Rule::Exact,
            )),
        }
    }
}

/// γ₀(k = 1) at both borders `(lo, hi)` of `p` (R = `r`): sign change
/// within [`CROSSING_REL`], the secant zero against the border, a static
/// mode there.
fn crossing_checks(
    out: &mut SceneOutput,
    p: &HydroParams,
    r: f64,
    label: &str,
    (lo, hi): (f64, f64),
) {
    let engine = || Reference {
        value: Value::exact(0.0),
        source: Source::Engine("hydrostatics: stability::marginal_interval (Prüfer)".into()),
    };
    for (which, fb, inward) in [("f_min", lo, 1.0), ("f_max", hi, -1.0)] {
        let name = format!("{label}: {which} = {fb:.8}");
        let t0 = std::time::Instant::now();
        let at = |f: f64| scan::at_f(p, r, WallBc::Ideal, f, 1).map_err(|e| e.to_string());
        let (inner, outer, mid) = match (
            at(fb * (1.0 + inward * CROSSING_REL)),
            at(fb * (1.0 - inward * CROSSING_REL)),
            at(fb),
        ) {
            (Ok(a), Ok(b), Ok(c)) => (a, b, c),
            (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => {
                out.checks.push(Check::error(name, &e, Rule::Exact));
                continue;
            }
        };
        let secs = t0.elapsed().as_secs_f64();
        let (gi, go) = (inner.spectrum.gamma(), outer.spectrum.gamma());
        out.checks.push(
            Check::statement(
                format!(
                    "{name}: γ₀ > 0 at f (1 {} 1e-5) (inside), < 0 outside",
                    if inward > 0.0 { "+" } else { "−" }
                ),
                gi > 0.0 && go < 0.0,
                format!("γ₀ inside {gi:.4e}, outside {go:.4e} (MD units, R_int = {r:.3})"),
                Source::Engine("hydrostatics: marginal border".into()),
            )
            .timed(secs),
        );
        // Secant zero between the two bracketing points.
        let (fi, fo) = (inner.f, outer.f);
        let fx = fo + (fi - fo) * (-go) / (gi - go);
        out.checks.push(Check::compare(
            format!("{name}: zero of γ₀(f) (secant) vs the 1-D border"),
            Value::exact(fx),
            Reference {
                value: Value::exact(fb),
                ..engine()
            },
            Rule::Truncation {
                bound: CROSSING_REL * fb,
                reason: "target: 1e-5 relative".into(),
            },
        ));
        let s = &mid.spectrum;
        out.checks.push(static_mode_check(
                format!("{name}: the mode at the border is static"),
                s,
                format!(
                    "γ₀ = {:.3e}, real = {}, velocity amplitude {:.3e} (< {STATIC_AT_BORDER:e}), γ₁ = {:.4e}{:+.4e}i, grid {}",
                    s.gamma(),
                    s.leading_real,
                    s.velocity_amplitude,
                    s.eigenvalues[1].re,
                    s.eigenvalues[1].im,
                    s.grid
                ),
                "at γ = 0, u = 0 the linearised equations are the (MSA) problem",
            ));
    }
}

/// The Knudsen-layer thermal wall in the growth operator at the mapped
/// Fig. 10 state (Ω' = 4.8667, Λ' = 84.823, R' = 22.5): the k = 1 zero
/// crossing moves from f'_min = 0.04122 (ideal wall) to where issue 22's
/// independent shooting calculation with a linearised jump put it, 0.0385
/// (quoted to 4 decimals), and the mode there is static.
fn jump_crossing_check(out: &mut SceneOutput, ctx: &SceneContext) {
    let m = centre_accessible(R_INT, 5.0, MU, 527);
    let name = format!(
        "main Ω' = {:.4}, Λ' = {:.3}, R' = {}, temperature jump: zero of γ₀(f') (k = 1)",
        m.omega, m.lambda, m.r_unit
    );
    let t0 = std::time::Instant::now();
    let c = HydroParams::new(m.omega, m.lambda, WallSetting::Main)
        .map(|p| p.with_perturbation(ctx.perturbation))
        .map_err(|e| e.to_string())
        .and_then(|p| {
            scan::crossing(&p, m.r_unit, WallBc::Jump, 1, JUMP_CROSSING_REF, 0.01)
                .map_err(|e| e.to_string())
        });
    let border = HydroParams::new(m.omega, m.lambda, WallSetting::Main)
        .map(|p| p.with_perturbation(ctx.perturbation))
        .and_then(|p| {
            stability::marginal_interval_with(
                &p,
                1.0,
                GROWTH_BORDER_RTOL,
                stability::ThermalEnd::Jump { r_unit: m.r_unit },
            )
        })
        .map_err(|e| e.to_string());
    match &border {
        Ok(Some((fb, _))) => {
            if let Ok(c) = &c {
                out.checks.push(Check::compare(
                    format!("{name} vs the jump model's hydrostatic marginal border"),
                    Value::exact(c.f),
                    Reference {
                        value: Value::exact(*fb),
                        source: Source::Engine(
                            "hydrostatics: stability::marginal_interval_with (Prüfer, Robin start of the linearised jump)".into(),
                        ),
                    },
                    Rule::Truncation {
                        bound: CROSSING_REL * fb,
                        reason: "target: 1e-5 relative".into(),
                    },
                ));
            }
        }
        Ok(None) => out.checks.push(Check::error(
            format!("{name}: jump marginal border"),
            &"no k = 1 interval with the jump",
            Rule::Exact,
        )),
        Err(e) => out.checks.push(Check::error(
            format!("{name}: jump marginal border"),
            e,
            Rule::Exact,
        )),
    }
    match c {
        Ok(c) => {
            out.checks.push(
                Check::compare(
                    format!("{name} vs issue 22's shooting result"),
                    Value::exact(c.f),
                    Reference {
                        value: Value::exact(JUMP_CROSSING_REF),
                        source: Source::Literature(
                            "issue 22: a referee's shooting calculation with the linearised jump moved f'_min from 0.0412 to 0.0385 at Ω = 5".into(),
                        ),
                    },
                    Rule::Truncation {
                        bound: 5e-5,
                        reason: "the reference is quoted to 4 decimals".into(),
                    },
                )
                .timed(t0.elapsed().as_secs_f64()),
            );
            let s = &c.spectrum;
            out.checks.push(static_mode_check(
                format!("{name}: the mode at the crossing is static"),
                s,
                format!(
                    "f' = {:.6}, γ₀ = {:.3e}, velocity amplitude {:.3e} (< {STATIC_AT_BORDER:e})",
                    c.f,
                    s.gamma(),
                    s.velocity_amplitude
                ),
                "at γ = 0, u = 0 a static hydrostatic mode",
            ));
        }
        Err(e) => out.checks.push(Check::error(name, &e, Rule::Exact)),
    }
}

/// Issue 22's f'_min with the linearised jump (mapped Fig. 10 state).
const JUMP_CROSSING_REF: f64 = 0.0385;
