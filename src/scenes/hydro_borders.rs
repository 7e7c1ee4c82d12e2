//! Scenes of the borders: spinodal (`hydro::spinodal`), marginal stability
//! (`hydro::stability`), critical point (`hydro::critical`).
//! Checks 4 (spinodal contains marginal; marginal → spinodal as k → 0) and
//! the hydrostatic half of check 5 (swapped interval narrower, Fig. 9).
use super::hydro_annular::{ANNULAR_RTOL, ANNULAR_RTOL_LOOSE, convergence};
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::hydro::{critical, spinodal, stability};
use crate::perturb::Perturbation;

/// Tolerance of the border computations of these checks (the borders are
/// accurate to ~rtol); a local choice, tighter than [`crate::tol::BORDER_RTOL`]
/// (plot overlays), because the checks compare border bounds themselves.
const BORDER_CHECK_RTOL: f64 = 1e-8;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![
        Box::new(Contains {
            name: "hydro_spinodal_contains_marginal_quick",
            grid: QUICK_GRID,
            suites: &[Suite::Quick],
        }),
        Box::new(Contains {
            name: "hydro_spinodal_contains_marginal_full",
            grid: FULL_GRID,
            suites: &[Suite::Full],
        }),
        Box::new(Narrower),
        Box::new(KmaxScaling),
        Box::new(Critical),
    ]
}

/// (Ω, Λ) grid points where both settings are examined.
use crate::paper::GridLambda::{self, Paper as PAPER, Value as L};
const QUICK_GRID: &[(f64, GridLambda)] = &[(1.5, L(1e4)), (3.0, L(1e3)), (5.0, PAPER)];
const FULL_GRID: &[(f64, GridLambda)] = &[
    (1.5, L(1.5e3)),
    (1.5, L(1e4)),
    (1.5, L(1e5)),
    (2.0, L(1e3)),
    (3.0, PAPER),
    (3.0, L(1e3)),
    (3.0, L(1e4)),
    (5.0, PAPER),
    (5.0, L(1e3)),
    (6.0, PAPER),
];

/// Validated parameters of a grid point (the paper's Λ is the exact one).
pub(super) fn params(
    omega: f64,
    lambda: GridLambda,
    s: WallSetting,
    perturbation: Perturbation,
) -> Result<HydroParams, String> {
    HydroParams::new(omega, lambda.value(), s)
        .map(|p| p.with_perturbation(perturbation))
        .map_err(|e| e.to_string())
}

struct Contains {
    name: &'static str,
    grid: &'static [(f64, GridLambda)],
    suites: &'static [Suite],
}

impl Scene for Contains {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.name,
            "The spinodal interval contains the k = 1 instability interval: f1 < f_min < f_max < f2 on a (Ω, Λ) grid in both settings; the marginal borders tend to the spinodal ones as k → 0 (Richardson in k²) (VALIDATION.md check 4)",
            self.suites,
            Family::Hydro,
            0.1 * self.grid.len() as f64,
        )
        .with_parameters(serde_json::json!({ "grid_omega_lambda": self.grid, "settings": ["main", "swapped"], "k": 1, "k_limit": [0.1, 0.05], "rtol": BORDER_CHECK_RTOL }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let src = || {
            Source::Analytic(
                "paper Sec. II: negative compressibility is necessary for instability".into(),
            )
        };
        let mut cols: [Vec<f64>; 7] = Default::default();
        for setting in [WallSetting::Main, WallSetting::Swapped] {
            for &(omega, lambda) in self.grid {
                let label = format!("{} Ω = {omega}, Λ = {lambda}", setting.name());
                let t0 = std::time::Instant::now();
                let p = match params(omega, lambda, setting, ctx.perturbation) {
                    Ok(p) => p,
                    Err(e) => {
                        out.checks.push(Check::error(label, &e, Rule::Exact));
                        continue;
                    }
                };
                let sp = spinodal::spinodal(&p, BORDER_CHECK_RTOL);
                let mi = stability::marginal_interval(&p, 1.0, BORDER_CHECK_RTOL);
                let secs = t0.elapsed().as_secs_f64();
                match (sp, mi) {
                    (Ok(Some((f1, f2))), Ok(Some((a, b)))) => {
                        let holds = f1 < a && a < b && b < f2;
                        out.checks.push(
                            Check::statement(
                                format!("{label}: f1 < f_min < f_max < f2"),
                                holds,
                                format!("{f1:.6} < {a:.6} < {b:.6} < {f2:.6}"),
                                src(),
                            )
                            .timed(secs),
                        );
                        for (c, v) in cols.iter_mut().zip([
                            omega,
                            lambda.printed(),
                            if setting == WallSetting::Main { 0.0 } else { 1.0 },
                            f1,
                            a,
                            b,
                            f2,
                        ]) {
                            c.push(v);
                        }
                        // k → 0: f_min(k) = f1 + c k² + O(k⁴).
                        let lim = |k: f64| stability::marginal_interval(&p, k, BORDER_CHECK_RTOL);
                        match (lim(0.1), lim(0.05)) {
                            (Ok(Some(i1)), Ok(Some(i2))) => {
                                for (which, x1, x2, f) in [("f_min → f1", i1.0, i2.0, f1), ("f_max → f2", i1.1, i2.1, f2)] {
                                    let extrap = (4.0 * x2 - x1) / 3.0;
                                    out.checks.push(Check::compare(
                                        format!("{label}: {which} as k → 0"),
                                        Value::exact(extrap),
                                        Reference { value: Value::exact(f), source: Source::Engine("hydrostatics: spinodal".into()) },
                                        Rule::Truncation {
                                            bound: 0.25 * (x2 - extrap).abs() + 2.0 * crate::tol::solver_rel(BORDER_CHECK_RTOL) * f,
                                            reason: "Richardson from k = 0.1, 0.05 assuming k²; next term ≤ ¼ of the k² term, plus solver_rel".into(),
                                        },
                                    ));
                                }
                            }
                            (Err(e), _) | (_, Err(e)) => out.checks.push(Check::error(format!("{label}: k → 0"), &e, Rule::Exact)),
                            _ => out.checks.push(Check::statement(format!("{label}: k → 0"), false, "no marginal interval at small k although k = 1 has one", src())),
                        }
                    }
                    (Ok(None), Ok(None)) => out.notes.push(format!("{label}: no spinodal and no k = 1 instability (stable)")),
                    (Ok(Some((f1, f2))), Ok(None)) => out.notes.push(format!(
                        "{label}: spinodal ({f1:.6}, {f2:.6}) but no k = 1 instability (azimuthal conduction stabilises)"
                    )),
                    (Ok(None), Ok(Some((a, b)))) => out.checks.push(
                        Check::statement(format!("{label}: instability implies spinodal"), false, format!("k = 1 unstable on ({a:.6}, {b:.6}) without a spinodal"), src()).timed(secs),
                    ),
                    (Err(e), _) | (_, Err(e)) => out.checks.push(Check::error(label, &e, Rule::Exact).timed(secs)),
                }
            }
        }
        let det = GoldenRule::Deterministic {
            rtol: BORDER_CHECK_RTOL,
        };
        let names = [
            "omega [1]",
            "lambda [1]",
            "swapped [1]",
            "f1 [1]",
            "f_min [1]",
            "f_max [1]",
            "f2 [1]",
        ];
        out.golden.push(GoldenItem::Table {
            name: "borders".into(),
            columns: names
                .iter()
                .zip(cols)
                .enumerate()
                .map(|(i, (n, v))| {
                    Column::plain(n, v, if i < 3 { GoldenRule::RecordOnly } else { det })
                })
                .collect(),
        });
        out
    }
}

/// Paper Fig. 9: the swapped setting's k = 1 interval is narrower.
struct Narrower;

const NARROWER_GRID: &[(f64, GridLambda)] = &[(1.5, L(1e4)), (3.0, L(1e3)), (3.0, L(1e4))];

impl Scene for Narrower {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_swapped_narrower",
            "Paper Fig. 9, hydrostatics: the swapped setting's k = 1 instability interval is narrower than the main setting's at the same (Ω, Λ) (VALIDATION.md check 5)",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            0.2,
        )
        .with_parameters(serde_json::json!({ "grid_omega_lambda": NARROWER_GRID, "k": 1, "rtol": BORDER_CHECK_RTOL }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let mut widths: [Vec<f64>; 4] = Default::default();
        for &(omega, lambda) in NARROWER_GRID {
            let label = format!("Ω = {omega}, Λ = {lambda}");
            let iv = |s| {
                params(omega, lambda, s, ctx.perturbation).and_then(|p| {
                    stability::marginal_interval(&p, 1.0, BORDER_CHECK_RTOL)
                        .map_err(|e| e.to_string())
                })
            };
            match (iv(WallSetting::Main), iv(WallSetting::Swapped)) {
                (Ok(Some(m)), Ok(s)) => {
                    let ws = s.map_or(0.0, |s| s.1 - s.0);
                    let wm = m.1 - m.0;
                    for (col, v) in widths.iter_mut().zip([omega, lambda.value(), wm, ws]) {
                        col.push(v);
                    }
                    out.checks.push(Check::compare(
                        format!("{label}: width swapped < width main"),
                        Value::exact(ws),
                        Reference {
                            value: Value::exact(wm),
                            source: Source::Literature("paper Fig. 9".into()),
                        },
                        Rule::Below,
                    ));
                    out.notes.push(format!(
                        "{label}: main ({:.6}, {:.6}), swapped {}",
                        m.0,
                        m.1,
                        s.map_or("stable".into(), |s| format!("({:.6}, {:.6})", s.0, s.1))
                    ));
                }
                (Ok(None), _) => out.checks.push(Check::statement(
                    format!("{label}: main setting unstable"),
                    false,
                    "no k = 1 instability in the main setting",
                    Source::Literature("paper Fig. 9".into()),
                )),
                (Err(e), _) | (_, Err(e)) => out.checks.push(Check::error(label, &e, Rule::Below)),
            }
        }
        let det = GoldenRule::Deterministic {
            rtol: BORDER_CHECK_RTOL,
        };
        let [omega, lambda, main, swapped] = widths;
        out.golden.push(GoldenItem::Table {
            name: "widths".into(),
            columns: vec![
                Column::plain("omega [1]", omega, GoldenRule::RecordOnly),
                Column::plain("lambda [1]", lambda, GoldenRule::RecordOnly),
                Column::plain("width_main [1]", main, det),
                Column::plain("width_swapped [1]", swapped, det),
            ],
        });
        out
    }
}

/// Paper Fig. 2 inset: k_max ∝ Λ^½ at large Λ.
struct KmaxScaling;

const KMAX_LAMBDAS: [f64; 4] = [1e4, 5e4, 1e5, 1e6];

impl Scene for KmaxScaling {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_kmax_scaling",
            "Paper Fig. 2 inset: k_max/√Λ tends to a constant at large Λ (Ω = 1.5, Λ = 1e4…1e6): the local log-log slope approaches ½ as the fitted intercept predicts",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            0.5,
        )
        .with_parameters(serde_json::json!({ "omega": 1.5, "lambda": KMAX_LAMBDAS, "setting": "main", "rtol": BORDER_CHECK_RTOL }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        match crate::hydro::scaling::kmax_scaling_with(
            1.5,
            WallSetting::Main,
            ctx.perturbation,
            &KMAX_LAMBDAS,
            BORDER_CHECK_RTOL,
        ) {
            Ok(fit) => {
                // With k_max = a + b√Λ the local slope between Λ_i and Λ_j is
                // ½ − ½ a/(b√Λ) + …; the last pair must approach ½ within that.
                let last = *fit.local_slopes.last().unwrap_or(&f64::NAN);
                let lam_mid = (KMAX_LAMBDAS[2] * KMAX_LAMBDAS[3]).sqrt();
                let corr = 0.5 * (fit.a / (fit.b * lam_mid.sqrt())).abs();
                out.checks.push(Check::compare(
                    "local log-log slope of k_max(Λ) at Λ = 1e5…1e6 → ½",
                    Value::exact(last),
                    Reference {
                        value: Value::exact(0.5),
                        source: Source::Literature(
                            "paper Fig. 2 inset; Khain & Meerson PRE 66, 021306".into(),
                        ),
                    },
                    Rule::Truncation {
                        bound: 2.0 * corr + 1e-3 * 0.0,
                        reason: format!("2 × intercept correction ½|a|/(b√Λ) = {:.1e}", 2.0 * corr),
                    },
                ));
                let ratios: Vec<String> = fit
                    .points
                    .iter()
                    .map(|(l, k, _)| {
                        format!(
                            "Λ = {l:.0e}: k_max = {k:.4}, k_max/√Λ = {:.5}",
                            k / l.sqrt()
                        )
                    })
                    .collect();
                out.notes.push(format!("fit k_max = a + b√Λ: a = {:.4}, b = {:.6}; log-log slope {:.4}; local slopes {:?}", fit.a, fit.b, fit.loglog_slope, fit.local_slopes.iter().map(|s| format!("{s:.4}")).collect::<Vec<_>>()));
                out.notes.extend(ratios);
                let det = GoldenRule::Deterministic {
                    rtol: BORDER_CHECK_RTOL,
                };
                // k_max is stationary in f: the k value itself is well conditioned.
                out.golden.push(GoldenItem::Table {
                    name: "kmax".into(),
                    columns: vec![
                        Column::plain(
                            "lambda [1]",
                            fit.points.iter().map(|p| p.0).collect(),
                            GoldenRule::RecordOnly,
                        ),
                        Column::plain("kmax [1]", fit.points.iter().map(|p| p.1).collect(), det),
                    ],
                });
                out.plots.push(Plot {
                    name: "kmax".into(),
                    title: "k_max against √Λ (Ω = 1.5)".into(),
                    x_label: "√Λ [1]".into(),
                    y_label: "k_max [1]".into(),
                    log_x: false,
                    log_y: false,
                    series: vec![
                        Series {
                            label: "k_max".into(),
                            x: fit.points.iter().map(|p| p.0.sqrt()).collect(),
                            y: fit.points.iter().map(|p| p.1).collect(),
                            err: None,
                            points: true,
                            colour: None,
                        },
                        Series {
                            label: "a + b√Λ".into(),
                            x: fit.points.iter().map(|p| p.0.sqrt()).collect(),
                            y: fit
                                .points
                                .iter()
                                .map(|p| fit.a + fit.b * p.0.sqrt())
                                .collect(),
                            err: None,
                            points: false,
                            colour: None,
                        },
                    ],
                });
            }
            Err(e) => out
                .checks
                .push(Check::error("k_max scaling", &e, Rule::Exact)),
        }
        out
    }
}

/// The critical point at Ω = 1.5, 3 in both settings.
struct Critical;

impl Scene for Critical {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_critical_point",
            "Critical point (Λ_c, f_c, P_c) at Ω = 1.5 and 3, both settings: converged as rtol tightens; spinodal present just above Λ_c, absent just below; golden",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            0.3,
        )
        .with_parameters(serde_json::json!({ "omega": [1.5, 3.0], "settings": ["main", "swapped"], "rtol": [ANNULAR_RTOL_LOOSE, ANNULAR_RTOL] }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let mut cols: [Vec<f64>; 5] = Default::default();
        for setting in [WallSetting::Main, WallSetting::Swapped] {
            for omega in [1.5, 3.0] {
                let label = format!("{} Ω = {omega}", setting.name());
                let t0 = std::time::Instant::now();
                let tight =
                    critical::critical_point_with(omega, setting, ctx.perturbation, ANNULAR_RTOL);
                let loose = critical::critical_point_with(
                    omega,
                    setting,
                    ctx.perturbation,
                    ANNULAR_RTOL_LOOSE,
                );
                let secs = t0.elapsed().as_secs_f64();
                out.checks.push(
                    convergence(
                        &format!("{label}: Λ_c"),
                        loose
                            .as_ref()
                            .map(|c| c.lambda_c)
                            .map_err(|e| e.to_string()),
                        tight
                            .as_ref()
                            .map(|c| c.lambda_c)
                            .map_err(|e| e.to_string()),
                    )
                    .timed(secs),
                );
                let Ok(c) = tight else { continue };
                let around = |factor: f64| {
                    params(omega, L(c.lambda_c * factor), setting, ctx.perturbation).and_then(|p| {
                        spinodal::spinodal(&p, BORDER_CHECK_RTOL).map_err(|e| e.to_string())
                    })
                };
                match (around(0.99), around(1.01)) {
                    (Ok(below), Ok(above)) => out.checks.push(Check::statement(
                        format!("{label}: spinodal absent at 0.99 Λ_c, present at 1.01 Λ_c"),
                        below.is_none() && above.is_some(),
                        format!("0.99 Λ_c: {below:?}; 1.01 Λ_c: {above:?}"),
                        Source::Analytic("definition of the critical point".into()),
                    )),
                    (Err(e), _) | (_, Err(e)) => out.checks.push(Check::error(
                        format!("{label}: around Λ_c"),
                        &e,
                        Rule::Exact,
                    )),
                }
                out.notes.push(format!(
                    "{label}: Λ_c = {:.6}, f_c = {:.6}, P_c = {:.6e}, z_Ω,c = {:.6}",
                    c.lambda_c, c.f_c, c.p_c, c.z_elastic_c
                ));
                for (col, v) in cols.iter_mut().zip([
                    omega,
                    if setting == WallSetting::Main {
                        0.0
                    } else {
                        1.0
                    },
                    c.lambda_c,
                    c.f_c,
                    c.p_c,
                ]) {
                    col.push(v);
                }
            }
        }
        // Λ_c is a root (well conditioned); f_c and P_c sit where the spinodal
        // interval closes, determined only to about √rtol.
        let det = GoldenRule::Deterministic { rtol: ANNULAR_RTOL };
        let sqrt_det = GoldenRule::Deterministic {
            rtol: ANNULAR_RTOL.sqrt(),
        };
        out.golden.push(GoldenItem::Table {
            name: "critical".into(),
            columns: vec![
                Column::plain("omega [1]", cols[0].clone(), GoldenRule::RecordOnly),
                Column::plain("swapped [1]", cols[1].clone(), GoldenRule::RecordOnly),
                Column::plain("lambda_c [1]", cols[2].clone(), det),
                Column::plain("f_c [1]", cols[3].clone(), sqrt_det),
                Column::plain("p_c [n_c T_w]", cols[4].clone(), sqrt_det),
            ],
        });
        out
    }
}
