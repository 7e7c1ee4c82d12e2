//! Scenes of the annular state (`crate::hydro::annular`): the paper's
//! Fig. 1 parameters and the stiff/extreme cases.
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::annular::{self, HydroParams, WallSetting};

/// Solver tolerance of the golden values of the annular scenes (a local
/// choice: the golden profile is pinned at `solver_rel` of it).
pub const ANNULAR_RTOL: f64 = 1e-10;
/// The looser tolerance a convergence check compares against.
pub const ANNULAR_RTOL_LOOSE: f64 = 1e-7;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(Fig1), Box::new(Stiff)]
}

/// Converged-as-tolerance-tightens check of a deterministic output.
pub fn convergence(name: &str, loose: Result<f64, String>, tight: Result<f64, String>) -> Check {
    match (loose, tight) {
        (Ok(a), Ok(b)) => Check::compare(
            format!("{name}: rtol {ANNULAR_RTOL_LOOSE:.0e} → {ANNULAR_RTOL:.0e}"),
            Value::exact(a),
            Reference {
                value: Value::exact(b),
                source: Source::Engine(format!("same solver at rtol {ANNULAR_RTOL:.0e}")),
            },
            Rule::SolverRel {
                rtol: ANNULAR_RTOL_LOOSE,
            },
        ),
        (Err(e), _) | (_, Err(e)) => Check::error(
            name,
            &e,
            Rule::SolverRel {
                rtol: ANNULAR_RTOL_LOOSE,
            },
        ),
    }
}

struct Fig1;

impl Scene for Fig1 {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_annular_fig1",
            "Annular state at the paper's Fig. 1 parameters (Ω = 2, Λ = 81.09, z_Ω = 2.351): consistency of the caption's f, N, z_Ω; convergence; golden profile z(r)",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            0.05,
        )
        .with_parameters(serde_json::json!({ "omega": 2.0, "lambda": crate::paper::LAMBDA, "z_omega": 2.351, "n": 1250, "r_int": crate::paper::R_INT, "mu": crate::paper::MU, "rtol": ANNULAR_RTOL }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let lam = crate::paper::LAMBDA;
        let p = match HydroParams::new(2.0, lam, WallSetting::Main)
            .map(|p| p.with_perturbation(ctx.perturbation))
        {
            Ok(p) => p,
            Err(e) => {
                out.checks.push(Check::error("parameters", &e, Rule::Exact));
                return out;
            }
        };
        out.checks.push(Check::compare(
            "Λ = (2π/3)(1 − μ)(R_int/d)² = 81.09",
            Value::exact(lam),
            Reference {
                value: Value::exact(crate::paper::LAMBDA_PRINTED),
                source: Source::Literature("paper, Fig. 1 caption".into()),
            },
            Rule::Truncation {
                bound: 0.005,
                reason: "printed to 2 decimals".into(),
            },
        ));
        let f_n = crate::units::f_of_n(1250, crate::paper::R_INT, 2.0);
        let f_tight = annular::f_of_z_elastic(&p, 2.351, ANNULAR_RTOL).map_err(|e| e.to_string());
        out.checks.push(convergence(
            "f(z_Ω = 2.351)",
            annular::f_of_z_elastic(&p, 2.351, ANNULAR_RTOL_LOOSE).map_err(|e| e.to_string()),
            f_tight.clone(),
        ));
        match annular::solve_from_z_elastic(&p, 2.351, ANNULAR_RTOL) {
            Ok(s) => {
                // f from the hydrostatics against f from N = 1250: the caption's z_Ω is
                // printed to 4 digits, so f is known to |df/dz_Ω| · 5e-4.
                let dfdz = match (
                    annular::f_of_z_elastic(&p, 2.3515, ANNULAR_RTOL),
                    annular::f_of_z_elastic(&p, 2.3505, ANNULAR_RTOL),
                ) {
                    (Ok(a), Ok(b)) => (a - b) / 1e-3,
                    _ => f64::NAN,
                };
                out.checks.push(Check::compare(
                    "f(z_Ω = 2.351) = N/(π n_c R_int²(Ω²−1)) with N = 1250",
                    Value::exact(s.f()),
                    Reference {
                        value: Value::exact(f_n),
                        source: Source::Literature("paper, Fig. 1 caption (N, R_int, Ω)".into()),
                    },
                    Rule::Truncation {
                        bound: dfdz.abs() * 5e-4,
                        reason: "z_Ω printed to 4 digits: |df/dz_Ω| · 5e-4".into(),
                    },
                ));
                let f_scaled = s.f() * (2.0f64 * 2.0 - 1.0) / 2.0;
                out.notes.push(format!(
                    "Fig. 1 caption: z_Ω = 2.351 gives f = {:.5} (N = 1250 gives f = {f_n:.5}, consistent); the caption's \"f = 0.356\" is not f but f(Ω²−1)/2 = {f_scaled:.4}, the ordinate of the paper's Fig. 3. z at the thermal wall {:.4}, P = {:.6}.",
                    s.f(),
                    s.z_thermal(),
                    s.pressure()
                ));
                let st = s.stats();
                out.notes.push(format!("solver statistics at rtol {ANNULAR_RTOL:.0e}: {} evaluations, {} accepted, {} rejected steps", st.evaluations, st.accepted, st.rejected));
                let det = GoldenRule::Deterministic { rtol: ANNULAR_RTOL };
                out.golden.push(GoldenItem::Scalar {
                    name: "f".into(),
                    value: Value::exact(s.f()),
                    rule: det,
                });
                out.golden.push(GoldenItem::Scalar {
                    name: "z_thermal".into(),
                    value: Value::exact(s.z_thermal()),
                    rule: det,
                });
                out.golden.push(GoldenItem::Scalar {
                    name: "pressure".into(),
                    value: Value::exact(s.pressure()),
                    rule: det,
                });
                let r: Vec<f64> = (0..=40).map(|i| 1.0 + i as f64 / 40.0).collect();
                let z: Vec<f64> = r.iter().map(|&x| s.z(x)).collect();
                out.golden.push(GoldenItem::Table {
                    name: "profile".into(),
                    columns: vec![
                        Column::plain("r [R_int]", r.clone(), GoldenRule::RecordOnly),
                        Column::plain("z [1]", z.clone(), det),
                    ],
                });
                out.plots.push(Plot {
                    name: "density".into(),
                    title: "annular state n/n_c = 1/z(r), Fig. 1 parameters".into(),
                    x_label: "r / R_int [1]".into(),
                    y_label: "n / n_c [1]".into(),
                    log_x: false,
                    log_y: false,
                    series: vec![Series {
                        label: "hydrostatics".into(),
                        x: r,
                        y: z.iter().map(|v| 1.0 / v).collect(),
                        err: None,
                        points: false,
                        colour: None,
                    }],
                });
            }
            Err(e) => out.checks.push(Check::error(
                "annular state",
                &e,
                Rule::SolverRel { rtol: ANNULAR_RTOL },
            )),
        }
        out
    }
}

/// Stiff and extreme parameters (issue 2): each passes when its output
/// converges as the tolerance tightens, or when a typed error says why it
/// cannot be computed.
struct Stiff;

/// (label, Ω, Λ, z_Ω).
const STIFF_CASES: [(&str, f64, f64, f64); 7] = [
    ("Λ = 1e6, Ω = 1.5", 1.5, 1e6, 3.0),
    ("Λ = 1, Ω = 1.5", 1.5, 1.0, 3.0),
    ("Ω = 1.01", 1.01, 100.0, 2.0),
    ("Ω = 20", 20.0, crate::paper::LAMBDA_PRINTED, 50.0),
    (
        "z_Ω near close packing",
        2.0,
        crate::paper::LAMBDA_PRINTED,
        0.9069 * (1.0 + 1e-4),
    ),
    ("z_Ω = 1e4 (dilute)", 2.0, crate::paper::LAMBDA_PRINTED, 1e4),
    ("Λ = 1e6, Ω = 20", 20.0, 1e6, 1e4),
];

impl Scene for Stiff {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_stiff_cases",
            "Stiff and extreme hydrostatic parameters (Λ 1…1e6, Ω 1.01…20, z_Ω near close packing to 1e4), both settings: f converges as rtol tightens, or a typed error says why not; the growth rate of a dense cold layer (Ω = 3, Λ = 3000, f = 0.2) converges on a grid mapped to its front",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            5.0,
        )
        .with_parameters({
                let cases: Vec<_> = STIFF_CASES
                    .iter()
                    .map(|c| serde_json::json!({"case": c.0, "omega": c.1, "lambda": c.2, "z_omega": c.3}))
                    .collect();
                serde_json::json!({ "cases": cases, "settings": ["main", "swapped"], "rtol": [ANNULAR_RTOL_LOOSE, ANNULAR_RTOL],
                    "growth_cases": [{"setting": "main", "omega": 3.0, "lambda": 3000.0, "r_int": 60.0, "f": 0.2, "k": 1},
                                     {"setting": "swapped", "omega": 5.0, "lambda": crate::paper::LAMBDA, "r_int": 22.0, "f": 0.2, "k": 1}] })
            })
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let mut golden_names = Vec::new();
        let mut golden_values = Vec::new();
        for setting in [WallSetting::Main, WallSetting::Swapped] {
            for (i, &(label, omega, lambda, z)) in STIFF_CASES.iter().enumerate() {
                let name = format!("{} {label}", setting.name());
                let t0 = std::time::Instant::now();
                let p = match HydroParams::new(omega, lambda, setting)
                    .map(|p| p.with_perturbation(ctx.perturbation))
                {
                    Ok(p) => p,
                    Err(e) => {
                        out.checks.push(Check::error(name, &e, Rule::Exact));
                        continue;
                    }
                };
                let loose = annular::f_of_z_elastic(&p, z, ANNULAR_RTOL_LOOSE);
                let tight = annular::f_of_z_elastic(&p, z, ANNULAR_RTOL);
                let secs = t0.elapsed().as_secs_f64();
                match (loose, tight) {
                    (Ok(a), Ok(b)) => {
                        out.checks
                            .push(convergence(&format!("{name}: f"), Ok(a), Ok(b)).timed(secs));
                        golden_names.push(
                            i as f64
                                + if setting == WallSetting::Swapped {
                                    100.0
                                } else {
                                    0.0
                                },
                        );
                        golden_values.push(b);
                    }
                    // A typed error saying why is an acceptable answer; it is shown.
                    (Err(e), _) | (_, Err(e)) => {
                        let typed = !matches!(e, crate::hydro::HydroError::Invalid(_));
                        out.checks.push(
                            Check::statement(
                                format!("{name}: typed error"),
                                typed,
                                e.to_string(),
                                Source::Engine("hydrostatics".into()),
                            )
                            .timed(secs),
                        );
                    }
                }
            }
        }
        // k(f) at Λ = 1e6 (issue 2: the eigenvalue shooting must stay well
        // conditioned there) converges as the tolerance tightens.
        let k_at = |rtol: f64| -> Result<f64, String> {
            let p = HydroParams::new(1.5, 1e6, WallSetting::Main)
                .map_err(|e| e.to_string())?
                .with_perturbation(ctx.perturbation);
            let s = annular::solve_from_z_elastic(&p, 3.0, rtol).map_err(|e| e.to_string())?;
            crate::hydro::stability::marginal_k(&s, rtol)
                .map_err(|e| e.to_string())?
                .ok_or_else(|| "stable: no marginal k".to_string())
        };
        let t0 = std::time::Instant::now();
        let (kl, kt) = (k_at(ANNULAR_RTOL_LOOSE), k_at(ANNULAR_RTOL));
        out.checks.push(
            convergence("main Λ = 1e6, Ω = 1.5, z_Ω = 3: marginal k", kl, kt.clone())
                .timed(t0.elapsed().as_secs_f64()),
        );
        if let Ok(k) = kt {
            out.golden.push(GoldenItem::Scalar {
                name: "k_lambda_1e6".into(),
                value: Value::exact(k),
                rule: GoldenRule::Deterministic { rtol: ANNULAR_RTOL },
            });
        }
        stiff_growth(&mut out, ctx);
        out.golden.push(GoldenItem::Table {
            name: "f".into(),
            columns: vec![
                Column::plain("case [1]", golden_names, GoldenRule::RecordOnly),
                Column::plain(
                    "f [1]",
                    golden_values,
                    GoldenRule::Deterministic { rtol: ANNULAR_RTOL },
                ),
            ],
        });
        out
    }
}

/// Growth rates of dense, cold layers: main Ω = 3, Λ = 3000, R = 60,
/// f = 0.2 converges only on the grid mapped to the base state's front
/// ([`crate::hydro::growth::GrowthProblem::converged`]) and agrees with the
/// finest plain grid within that grid's own error estimate; swapped Ω = 5,
/// Λ = 81.09, f = 0.2 (a layer at the inner wall) is still refused with a
/// typed error that says why.
fn stiff_growth(out: &mut SceneOutput, ctx: &SceneContext) {
    use crate::hydro::growth::{GRIDS, GrowthProblem};
    let t0 = std::time::Instant::now();
    let run = |omega: f64, lambda: f64, setting: WallSetting, r: f64| {
        HydroParams::new(omega, lambda, setting)
            .map(|p| p.with_perturbation(ctx.perturbation))
            .and_then(|p| annular::solve_from_f(&p, 0.2, crate::hydro::growth::scan::STATE_RTOL))
            .and_then(|st| {
                let prob = GrowthProblem::new(&st, r)?;
                let (n1, n0) = (GRIDS[GRIDS.len() - 1], GRIDS[GRIDS.len() - 2]);
                let (fine, coarse) = (prob.spectrum(1, n1)?, prob.spectrum(1, n0)?);
                Ok((
                    prob.converged(1),
                    fine.gamma(),
                    (fine.gamma() - coarse.gamma()).abs(),
                ))
            })
    };
    let name = "growth main Ω = 3, Λ = 3000, R = 60, f = 0.2 (k = 1)";
    match run(3.0, 3000.0, WallSetting::Main, 60.0) {
        Ok((Ok(s), plain, plain_err)) => {
            out.checks.push(
                Check::compare(
                    format!("{name}: γ₀ on the mapped grid vs the finest plain grid"),
                    Value::exact(s.gamma()),
                    Reference {
                        value: Value::exact(plain),
                        source: Source::Engine(format!(
                            "plain Chebyshev grid {} (error estimate {plain_err:.2e} from grid {})",
                            GRIDS[GRIDS.len() - 1],
                            GRIDS[GRIDS.len() - 2]
                        )),
                    },
                    Rule::Truncation {
                        bound: plain_err,
                        reason: "the plain grid's own error estimate".into(),
                    },
                )
                .timed(t0.elapsed().as_secs_f64()),
            );
            out.checks.push(Check::statement(
                format!("{name}: converged to 1e-6 on a grid mapped to the front"),
                s.front.is_some() && s.error_estimate.is_some(),
                format!(
                    "γ₀ = {:.10e}, grid {}, front {:?}, error estimate {:.2e}",
                    s.gamma(),
                    s.grid,
                    s.front,
                    s.error_estimate.unwrap_or(f64::NAN)
                ),
                Source::Engine("growth operator, Bayliss–Turkel mapped grid".into()),
            ));
            out.golden.push(GoldenItem::Scalar {
                name: "growth_dense_layer_gamma0".into(),
                value: Value::exact(s.gamma()),
                rule: GoldenRule::Deterministic {
                    rtol: crate::hydro::growth::CONVERGED_REL,
                },
            });
        }
        Ok((Err(e), _, _)) | Err(e) => out.checks.push(Check::error(name, &e, Rule::Exact)),
    }
    let name = "growth swapped Ω = 5, Λ = 81.09, R = 22, f = 0.2 (k = 1)";
    match run(5.0, crate::paper::LAMBDA, WallSetting::Swapped, 22.0) {
        Ok((Ok(s), _, _)) => out.notes.push(format!(
            "{name}: converged, γ₀ = {:.6e} (grid {}, front {:?})",
            s.gamma(),
            s.grid,
            s.front
        )),
        Ok((Err(e), _, _)) => out.checks.push(Check::statement(
            format!("{name}: typed error"),
            matches!(e, crate::hydro::HydroError::NoConvergence { .. }),
            e.to_string(),
            Source::Engine("growth operator".into()),
        )),
        Err(e) => out.checks.push(Check::error(name, &e, Rule::Exact)),
    }
}
