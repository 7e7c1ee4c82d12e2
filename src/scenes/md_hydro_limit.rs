//! Check 3 decided (issue 12): the hydrodynamic limit of MD against
//! hydrostatics at fixed (Λ, f, Ω), the Knudsen layer at the thermal wall,
//! and which model ingredient accounts for the rest.
//!
//! Family: Λ = 81.09, f = 0.2373, Ω = 2 (the Fig. 1 state), and in the full
//! suite a dilute family Ω = 3, f = 0.04 and the swapped setting (thermal
//! outer wall) of the Fig. 1 family, which has no k = 1 instability at
//! this Λ. R_int varies with
//! ```text
//! μ = 1 − 3Λ/(2π R_int²),   N = round(f π n_c R_int² (Ω² − 1))
//! ```
//! so the Knudsen number falls as 1/R_int and 1 − μ as 1/R_int². Each size
//! is one MD run (profile, temperature, pressure) compared with the
//! hydrostatic state of each model ([`crate::hydro::model`]: paper, jump,
//! cooling, eos, all) through [`crate::compare::evaluate`]
//! (centre-accessible mapping, contact bins excluded; definitions there).
//!
//! Every deviation is fitted against x = 1/R_int by weighted least squares
//! ([`crate::compare::extrapolate`]; Birge-scaled errors), in
//! (1/R_int, 1/R_int²) when there are ≥ 4 sizes (both orders are present
//! at fixed Λ: the Knudsen number ∝ 1/R_int and its square, and
//! 1 − μ ∝ 1/R_int²), in 1/R_int otherwise. **Rule**: hydrostatics (with that ingredient) is
//! *asymptotically exact* for a deviation when the extrapolated R_int → ∞
//! value is consistent with 0 within 3σ (one-sided, ≤ 3σ, for an RMS or a
//! maximum, which cannot be negative); otherwise it has a *residual* of
//! the extrapolated size. The full scene gates on that rule (check 3); the
//! quick scene (two sizes, no dof) reports the fits, gates on the
//! deterministic consistency of the jump condition and on the jump moving
//! the pressure ratio towards 1, and pins the numbers by golden data.
//!
//! Costs (one core, ≈ 0.8–1.5 µs per collision, collisions = N · cpp):
//! see [`cases_full`]; VALIDATION.md, check 3, has the measured numbers.
use super::md_common;
use crate::compare::{self as compare_hydro, Comparison, Extrapolation, binwise};
use crate::harness::scene::{SceneError, SceneResult};
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::WallSetting;
use crate::hydro::annular::HydroParams;
use crate::hydro::model::{self, HydroModel, PhysicalScale, WallBc};
use crate::md::MdConfig;
use crate::md::observables::{RunPlan, run_md};
use crate::perturb::Perturbation;
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Λ of the family (the paper's μ = 0.92, R_int = 22).
pub use crate::paper::LAMBDA;

/// One size of a family.
#[derive(Debug, Clone, Copy)]
struct Case {
    r_int: f64,
    warmup_cpp: f64,
    cpp: f64,
}

/// One (Ω, f) family.
#[derive(Debug, Clone)]
struct FamilySpec {
    label: &'static str,
    /// Short tag for plot legends.
    tag: &'static str,
    setting: WallSetting,
    omega: f64,
    f: f64,
    cases: Vec<Case>,
}

/// One size: R_int [d], warm-up and measured length [collisions per disk].
const fn case(r_int: f64, warmup_cpp: f64, cpp: f64) -> Case {
    Case {
        r_int,
        warmup_cpp,
        cpp,
    }
}

/// The Fig. 1 family (Ω = 2, f = 0.2373, main setting) at these sizes.
fn fig1_family(cases: Vec<Case>) -> FamilySpec {
    FamilySpec {
        label: "Fig. 1 family (Ω = 2, f = 0.2373)",
        tag: "Ω = 2",
        setting: WallSetting::Main,
        omega: 2.0,
        f: 0.2373,
        cases,
    }
}

/// Full-suite sizes. Costs (collisions = N·(warm-up + cpp); CPU seconds
/// measured on the shared 2-core machine, VALIDATION.md check 3): main
/// R_int = 22, 33, 44, 66, 88 → N = 1250, 2812, 5000, 11249, 19999 with
/// 15 M, 31 M, 50 M, 112 M, 210 M collisions (7, 15, 26, 74, 170 s;
/// 0.5–0.8 µs per collision); dilute R_int = 22, 44, 88 → N = 562, 2247,
/// 8989 with 7 M, 22 M, 63 M collisions (11, 42, 204 s: more wall and
/// cell events per collision); swapped R_int = 22, 44, 88 as main
/// (15 M, 50 M, 210 M). In all ≈ 12–13 CPU-minutes (budget 20).
/// Warm-ups grow with R_int (the heat-diffusion time in collisions per
/// particle grows as (R_int/ℓ)²); they are generous: at R_int = 44,
/// warm-ups of 1000, 2000 and 4000 cpp give the same density L2 within
/// its error. The measured length shrinks at large R_int, where each
/// sample holds more disks.
fn cases_full() -> Vec<FamilySpec> {
    let c = case;
    vec![
        fig1_family(vec![
            c(22.0, 2000.0, 10000.0),
            c(33.0, 3000.0, 8000.0),
            c(44.0, 4000.0, 6000.0),
            c(66.0, 6000.0, 4000.0),
            c(88.0, 8000.0, 2500.0),
        ]),
        FamilySpec {
            label: "dilute family (Ω = 3, f = 0.04)",
            tag: "Ω = 3",
            omega: 3.0,
            f: 0.04,
            ..fig1_family(vec![
                c(22.0, 2000.0, 10000.0),
                c(44.0, 4000.0, 6000.0),
                c(88.0, 5000.0, 2000.0),
            ])
        },
        FamilySpec {
            label: "swapped Fig. 1 family (thermal outer wall, Ω = 2, f = 0.2373; no k = 1 instability at Λ = 81.09)",
            tag: "swapped Ω = 2",
            setting: WallSetting::Swapped,
            ..fig1_family(vec![
                c(22.0, 2000.0, 10000.0),
                c(44.0, 4000.0, 6000.0),
                c(88.0, 8000.0, 2500.0),
            ])
        },
    ]
}

/// Quick-suite sizes: R_int = 22 and 33 of the Fig. 1 family
/// (N = 1250, 2812; 300 + 1500 cpp: 2.3 M + 5.1 M collisions, ≈ 4
/// CPU-seconds).
fn cases_quick() -> Vec<FamilySpec> {
    vec![fig1_family(vec![
        case(22.0, 300.0, 1500.0),
        case(33.0, 300.0, 1500.0),
    ])]
}

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![
        Box::new(HydroLimit {
            name: "md_hydro_limit_quick",
            desc: "Hydrodynamic limit, quick: MD against hydrostatics at fixed Λ = 81.09, f = 0.2373, Ω = 2 for R_int = 22, 33 (μ = 1 − 3Λ/(2πR²)); models paper, jump, cooling, eos; Knudsen-layer jump consistency (VALIDATION.md check 3)",
            suites: &[Suite::Quick],
            expected: 6.0,
            seed: 1201,
            strict: false,
            families: cases_quick(),
        }) as Box<dyn Scene>,
        Box::new(HydroLimit {
            name: "md_hydro_limit_full",
            desc: "Hydrodynamic limit: MD against hydrostatics at fixed Λ = 81.09 for R_int = 22…88 (Ω = 2, f = 0.2373) and 22…88 (Ω = 3, f = 0.04); every deviation fitted against 1/R_int and extrapolated to R_int → ∞ (exact iff consistent with 0 within 3σ) (VALIDATION.md check 3)",
            suites: &[Suite::Full],
            expected: 750.0,
            seed: 1211,
            strict: true,
            families: cases_full(),
        }),
    ]
}

struct HydroLimit {
    name: &'static str,
    desc: &'static str,
    suites: &'static [Suite],
    expected: f64,
    seed: u64,
    /// Gate on the asymptotic rule (full) or only report it (quick).
    strict: bool,
    families: Vec<FamilySpec>,
}

/// μ = 1 − 3Λ/(2π R_int²) at fixed Λ.
pub fn mu_of(r_int: f64) -> f64 {
    crate::units::mu_of(LAMBDA, r_int)
}

/// N = round(f π n_c R_int² (Ω² − 1)).
pub fn n_of(f: f64, r_int: f64, omega: f64) -> usize {
    crate::units::n_of_f(f, r_int, omega)
}

fn models() -> Vec<HydroModel> {
    ["paper", "jump", "cooling", "eos", "all"]
        .iter()
        .map(|s| HydroModel::parse(s).expect("known model names"))
        .collect()
}

/// One deviation series over the sizes of a family.
struct Deviation {
    label: &'static str,
    y: Vec<f64>,
    e: Vec<f64>,
    /// An RMS or a maximum (≥ 0 by construction): its limit cannot be
    /// negative, so the rule is one-sided (residual iff extrapolation > 3σ).
    nonneg: bool,
}

impl Deviation {
    /// The stated rule on an extrapolation of this deviation.
    fn exact(&self, f: &Extrapolation) -> bool {
        let (a, e) = f.at_zero();
        if self.nonneg {
            a <= 3.0 * e
        } else {
            f.consistent_with_zero()
        }
    }
}

/// The fitted extrapolation of a deviation, by the stated rule: in
/// (1/R_int, 1/R_int²) with ≥ 4 sizes (at fixed Λ both orders are present:
/// Kn ∝ 1/R_int and its square, and 1 − μ ∝ 1/R_int²), else in 1/R_int.
/// With 4 or more sizes the linear fit's p-value is reported beside it.
fn fit(x: &[f64], d: &Deviation) -> Option<(Extrapolation, Option<f64>)> {
    let lin = compare_hydro::extrapolate(x, &d.y, &d.e, 1)?;
    if x.len() >= 4 {
        let p = ChiSquared::new(lin.dof as f64).ok()?.sf(lin.chi2);
        if let Some(q) = compare_hydro::extrapolate(x, &d.y, &d.e, 2) {
            return Some((q, Some(p)));
        }
    }
    Some((lin, None))
}

/// The deviations fitted against 1/R_int: (label, model, (value, error)
/// of one size).
fn deviations(rows: &[Comparison]) -> Vec<Deviation> {
    type Pick = fn(&compare_hydro::ModelComparison) -> (f64, f64);
    let table: [(&'static str, &str, Pick); 9] = [
        ("density L2 rel (paper, noise removed)", "paper", |m| {
            (m.l2_rel_debiased, m.l2_rel_error)
        }),
        ("density L2 rel (exact cooling)", "cooling", |m| {
            (m.l2_rel_debiased, m.l2_rel_error)
        }),
        ("density max |rel dev| (paper)", "paper", |m| {
            (m.max_rel, m.max_rel_error)
        }),
        ("T(r) L2 rel (paper, ideal wall)", "paper", |m| {
            (m.t_l2_rel, m.t_l2_rel_error)
        }),
        ("T(r) L2 rel (jump)", "jump", |m| {
            (m.t_l2_rel, m.t_l2_rel_error)
        }),
        ("pressure ratio − 1 (paper, ideal wall)", "paper", |m| {
            (m.pressure_ratio.value - 1.0, m.pressure_ratio.error)
        }),
        ("pressure ratio − 1 (jump)", "jump", |m| {
            (m.pressure_ratio.value - 1.0, m.pressure_ratio.error)
        }),
        ("MD T_gas(wall) − T_w (measured jump)", "paper", |m| {
            (m.t_gas_wall.value - 1.0, m.t_gas_wall.error)
        }),
        ("MD T_gas(wall) − predicted (jump)", "jump", |m| {
            (
                m.t_gas_wall.value - (1.0 + m.t_jump_predicted),
                m.t_gas_wall.error,
            )
        }),
    ];
    table
        .iter()
        .map(|&(label, model, pick)| {
            let (y, e): (Vec<f64>, Vec<f64>) = rows
                .iter()
                .map(|c| {
                    let m = c.models.iter().find(|m| m.model == model);
                    pick(m.expect("every model is evaluated"))
                })
                .unzip();
            let nonneg = label.contains("L2") || label.contains("max");
            Deviation {
                label,
                y,
                e,
                nonneg,
            }
        })
        .collect()
}

/// Bound on |T_gas − T_w| at Λ = 1e-8: the jump is O(Λ ξ/R) ≈ 1e-8
/// there; 1e-6 leaves a factor 100.
const ELASTIC_JUMP_BOUND: f64 = 1e-6;

/// Bound on jump(1e-6)/jump(1e-8) − 100: the O(Λ) corrections to
/// linearity are ≤ 1e-4 relative at Λ ≤ 1e-6; 1e-2 absolute on 100.
const JUMP_LINEARITY_BOUND: f64 = 1e-2;

/// The jump condition in the elastic limit: T_gas − T_w → 0 linearly
/// with Λ (the heat flux), at the Fig. 1 mapping (Ω' = 1.9333, f' = 0.2486,
/// R' = 22.5): returns (jump at Λ = 1e-8, jump at 1e-6, their ratio).
pub fn elastic_limit_jumps(
    perturbation: Perturbation,
) -> Result<(f64, f64, f64), crate::hydro::HydroError> {
    let m = HydroModel {
        wall_bc: WallBc::Jump,
        ..HydroModel::PAPER
    };
    let scale = PhysicalScale {
        mu: 1.0,
        r_unit: 22.5,
        t_wall: 1.0,
        kappa: None,
    };
    let jump = |lambda: f64| -> Result<f64, crate::hydro::HydroError> {
        let p = HydroParams::new(43.5 / 22.5, lambda, WallSetting::Main)?
            .with_perturbation(perturbation);
        Ok(model::solve_from_f(m, &p, 0.2486, Some(scale), 1e-10)?.t_jump)
    };
    let (a, b) = (jump(1e-8)?, jump(1e-6)?);
    Ok((a, b, b / a))
}

impl Scene for HydroLimit {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.name,
            self.desc,
            self.suites,
            Family::Md,
            self.expected,
        )
        .seeded(self.seed)
        .with_parameters({
                let fams: Vec<serde_json::Value> = self
                    .families
                    .iter()
                    .map(|f| {
                        serde_json::json!({"setting": f.setting.name(), "omega": f.omega, "f": f.f, "lambda": LAMBDA,
                        "cases": f.cases.iter().map(|c| serde_json::json!({"r_int": c.r_int, "n": n_of(f.f, c.r_int, f.omega),
                            "mu": mu_of(c.r_int), "warmup_cpp": c.warmup_cpp, "cpp": c.cpp})).collect::<Vec<_>>()})
                    })
                    .collect();
                serde_json::json!({"families": fams, "sample_every_cpp": compare_hydro::DEFAULT_SAMPLE_EVERY_CPP,
                    "models": models().iter().map(|m| m.name()).collect::<Vec<_>>(),
                    "mapping": "centre-accessible annulus", "contact_bins_excluded": 1, "rtol": compare_hydro::RTOL,
                    "rule": "R_int -> inf extrapolation of each deviation (weighted LSQ in 1/R_int) consistent with 0 within 3 sigma"})
            })
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        jump_checks(&mut out, ctx);
        let families = self.families(&mut out, ctx);
        out.push_stage(families);
        out
    }
}

/// The source of the MD-against-hydrostatics checks.
fn hydro_source() -> Source {
    Source::Engine(
        "hydrostatics (centre-accessible mapping), model variants of src/hydro/model.rs".into(),
    )
}

/// Deterministic consistency of the jump condition: it vanishes with the
/// heat flux, linearly in Λ.
fn jump_checks(out: &mut SceneOutput, ctx: &SceneContext) {
    match elastic_limit_jumps(ctx.perturbation) {
        Ok((a, b, ratio)) => {
            out.checks.push(Check::compare(
                "jump condition, elastic limit: |T_gas − T_w| at Λ = 1e-8",
                Value::exact(a.abs()),
                Reference {
                    value: Value::exact(0.0),
                    source: Source::Analytic("T_gas − T_w = −ξ ∂T/∂n → 0 with the flux".into()),
                },
                Rule::Truncation {
                    bound: ELASTIC_JUMP_BOUND,
                    reason: "the jump is O(Λ ξ/R) ≈ 1e-8 here; 1e-6 leaves a factor 100".into(),
                },
            ));
            out.checks.push(Check::compare(
                "jump condition, elastic limit: jump(Λ = 1e-6)/jump(Λ = 1e-8)",
                Value::exact(ratio),
                Reference {
                    value: Value::exact(100.0),
                    source: Source::Analytic("linear in Λ at small Λ".into()),
                },
                Rule::Truncation {
                    bound: JUMP_LINEARITY_BOUND,
                    reason: "O(Λ) corrections to linearity are ≤ 1e-4 relative at Λ ≤ 1e-6".into(),
                },
            ));
            out.notes.push(format!(
                "elastic limit of the jump condition: T_gas − T_w = {a:.3e} (Λ = 1e-8), {b:.3e} (Λ = 1e-6)"
            ));
        }
        Err(e) => out.checks.push(Check::error(
            "jump condition, elastic limit",
            &e,
            Rule::Exact,
        )),
    }
}

impl HydroLimit {
    /// Every family: MD runs, comparisons, fits; the deviation plot and
    /// (quick variant) the golden table. Stops at the first failed run.
    fn families(&self, out: &mut SceneOutput, ctx: &SceneContext) -> SceneResult<()> {
        let src = hydro_source();
        let mut golden_rows: Vec<(f64, usize, Comparison)> = Vec::new();
        let mut plot_series = Vec::new();
        let mut binwise_series = Vec::new();
        for (fi, fam) in self.families.iter().enumerate() {
            let (rows, radii, cells) = self.family_runs(ctx, fi, fam)?;
            out.notes.push(table_note(fam.label, &rows));
            binwise_limits(out, fam, &radii, &cells, self.strict, &mut binwise_series);
            jump_improves(out, fam, &rows, &src);
            self.fits(out, fam, &rows, &radii, &src, &mut plot_series);
            if self.strict {
                // Every family's sizes are pinned in the full variant.
                let fam_rows: Vec<_> = rows
                    .iter()
                    .zip(&radii)
                    .map(|(c, &r)| (r, c.n, c.clone()))
                    .collect();
                out.golden
                    .push(golden_table(&format!("sizes_{}", slug(fam.tag)), &fam_rows));
            } else if fi == 0 {
                golden_rows.extend(rows.iter().zip(&radii).map(|(c, &r)| (r, c.n, c.clone())));
            }
        }
        out.plots.push(Plot {
            name: "deviations".into(),
            title: "MD − hydrostatics deviations against 1/R_int at fixed Λ = 81.09".into(),
            x_label: "1/R_int [1/d]".into(),
            y_label: "deviation [1; T rows in T_0]".into(),
            log_x: false,
            log_y: false,
            series: plot_series,
        });
        out.plots.push(Plot {
            name: "binwise_limits".into(),
            title: "Residual profiles extrapolated to R_int → ∞ cell by cell (linear in 1/R_int)"
                .into(),
            x_label: "s = (r − R_int)/(R_ext − R_int) [1]".into(),
            y_label: "X_MD/X_hydro − 1 at R_int → ∞ [1]".into(),
            log_x: false,
            log_y: false,
            series: binwise_series,
        });
        if !self.strict {
            out.notes.push("quick variant: the fits have no degrees of freedom and are reported, not gated; the full-suite scene md_hydro_limit_full gates on the asymptotic rule".into());
            out.golden.push(golden_table("sizes", &golden_rows));
        }
        Ok(())
    }

    /// The MD runs of one family, each compared with the hydrostatic models:
    /// the comparisons and their R_int.
    fn family_runs(
        &self,
        ctx: &SceneContext,
        fi: usize,
        fam: &FamilySpec,
    ) -> SceneResult<(Vec<Comparison>, Vec<f64>, Vec<SizeCells>)> {
        let mut rows: Vec<Comparison> = Vec::new();
        let mut radii = Vec::new();
        let mut cells = Vec::new();
        for (ci, c) in fam.cases.iter().enumerate() {
            let n = n_of(fam.f, c.r_int, fam.omega);
            let mu = mu_of(c.r_int);
            let seed = self.seed + 10 * fi as u64 + ci as u64;
            let cfg = MdConfig::new(
                md_common::annulus(fam.setting, c.r_int, fam.omega, None),
                n,
                mu,
                seed,
            )
            .map(|c| c.with_perturbation(ctx.perturbation));
            let plan = compare_hydro::comparison_plan(c.warmup_cpp, c.cpp, c.r_int, fam.omega);
            let res = cfg
                .map_err(compare_hydro::CompareError::from)
                .and_then(|cfg| {
                    RunPlan::new(plan, &cfg)
                        .map_err(compare_hydro::CompareError::from)
                        .and_then(|plan| {
                            run_md(&cfg, &plan).map_err(compare_hydro::CompareError::from)
                        })
                        .and_then(|md| {
                            let (cmp, profiles) = compare_hydro::evaluate(&cfg, &md, &models())?;
                            let cells = SizeCells::of(&md, &profiles, c.r_int, fam.omega)?;
                            Ok((cmp, cells))
                        })
                });
            match res {
                Ok((cmp, size_cells)) => {
                    radii.push(c.r_int);
                    rows.push(cmp);
                    cells.push(size_cells);
                }
                Err(e) => {
                    return Err(SceneError::new(
                        format!("{}: R_int = {}", fam.label, c.r_int),
                        &e,
                        Rule::Sigma {
                            k: crate::tol::SIGMA_PASS,
                        },
                    ));
                }
            }
        }
        Ok((rows, radii, cells))
    }

    /// Fits of each deviation against 1/R_int: notes, plot series and (strict
    /// variant) the falling and extrapolated-to-zero checks.
    fn fits(
        &self,
        out: &mut SceneOutput,
        fam: &FamilySpec,
        rows: &[Comparison],
        radii: &[f64],
        src: &Source,
        plot_series: &mut Vec<Series>,
    ) {
        let x: Vec<f64> = radii.iter().map(|r| 1.0 / r).collect();
        let mut fit_lines = vec![format!(
            "{}: fits against x = 1/R_int (R_int = {:?}); rule: exact iff |extrapolation| ≤ 3σ",
            fam.label, radii
        )];
        for d in deviations(rows) {
            plot_series.push(Series {
                label: format!("{} [{}]", d.label, fam.tag),
                x: x.clone(),
                y: d.y.clone(),
                err: Some(d.e.clone()),
                points: true,
                colour: None,
            });
            let Some((fitted, p_lin)) = fit(&x, &d) else {
                fit_lines.push(format!("  {}: no fit (non-positive error)", d.label));
                continue;
            };
            let (a, ea) = fitted.at_zero();
            let slope = (fitted.coefficients[1], fitted.errors[1]);
            let exact = d.exact(&fitted);
            let verdict = if exact {
                if d.nonneg && a < -3.0 * ea {
                    "asymptotically exact (falls faster than the fit: an RMS cannot be negative)"
                        .to_string()
                } else {
                    "asymptotically exact".to_string()
                }
            } else {
                format!("residual of size {a:.4} ± {ea:.4}")
            };
            let lin_note = p_lin.map_or(String::new(), |p| format!(", linear fit p = {p:.1e}"));
            fit_lines.push(format!(
                "  {}: values {:?}; degree {} fit, R_int → ∞: {a:.4} ± {ea:.4} (slope {:.3} ± {:.3}, χ² = {:.2} for {} dof{lin_note}) → {verdict}",
                d.label,
                d.y.iter()
                    .zip(&d.e)
                    .map(|(y, e)| format!("{y:.4}±{e:.4}"))
                    .collect::<Vec<_>>(),
                fitted.degree,
                slope.0,
                slope.1,
                fitted.chi2,
                fitted.dof
            ));
            if self.strict {
                // The limit is pinned: a finding that grows or shrinks
                // beyond its own error is a regression.
                out.golden.push(GoldenItem::Scalar {
                    name: format!("{}: {} at R_int → ∞", slug(fam.tag), d.label),
                    value: Value::new(a, ea),
                    rule: GoldenRule::Statistical,
                });
                // The deviation falls with R_int beyond its errors
                // (smallest against largest size).
                let (first, last) = (d.y[0].abs(), d.y[d.y.len() - 1].abs());
                let s = (d.e[0].powi(2) + d.e[d.e.len() - 1].powi(2)).sqrt();
                out.checks.push(Check::statement(
                    format!(
                        "{}: |{}| falls from R_int = {} to {}",
                        fam.label,
                        d.label,
                        radii[0],
                        radii[radii.len() - 1]
                    ),
                    first <= 3.0 * d.e[0] || first - last > 3.0 * s,
                    format!(
                        "{first:.4} → {last:.4} (3σ = {:.4}; passes also when already ≤ 3σ at the smallest size)",
                        3.0 * s
                    ),
                    src.clone(),
                ));
                let name = format!("{}: {} extrapolated to R_int → ∞", fam.label, d.label);
                out.checks.push(if d.nonneg {
                    Check::statement(
                        name,
                        exact,
                        format!(
                            "{a:.4} ± {ea:.4} ≤ 3σ (one-sided: ≥ 0 by construction) → {verdict}"
                        ),
                        src.clone(),
                    )
                } else {
                    Check::compare(
                        name,
                        Value::new(a, ea),
                        Reference {
                            value: Value::exact(0.0),
                            source: src.clone(),
                        },
                        Rule::Sigma { k: 3.0 },
                    )
                    .note(verdict)
                });
            }
        }
        out.notes.push(fit_lines.join("\n"));
    }
}

/// Quick gate: the jump condition moves the pressure ratio towards 1.
fn jump_improves(out: &mut SceneOutput, fam: &FamilySpec, rows: &[Comparison], src: &Source) {
    for c in rows {
        let g = |name: &str| c.models.iter().find(|m| m.model == name).cloned();
        if let (Some(p), Some(j)) = (g("paper"), g("jump")) {
            let (dp, dj) = (
                (p.pressure_ratio.value - 1.0).abs(),
                (j.pressure_ratio.value - 1.0).abs(),
            );
            let e = p.pressure_ratio.error + j.pressure_ratio.error;
            out.checks.push(Check::statement(
                format!(
                    "{}, R_int = {}: the jump condition brings P_MD/P_hydro closer to 1",
                    fam.label, c.r_int
                ),
                dj + e < dp,
                format!(
                    "ideal wall {:.4} ± {:.4}, jump {:.4} ± {:.4}",
                    p.pressure_ratio.value,
                    p.pressure_ratio.error,
                    j.pressure_ratio.value,
                    j.pressure_ratio.error
                ),
                src.clone(),
            ));
        }
    }
}

/// Models whose residual profiles are extrapolated bin by bin.
const BINWISE_MODELS: [&str; 2] = ["paper", "cooling+eos+jump"];

/// One size's residual profiles on the cells of s
/// ([`compare_hydro::binwise`]), per model of [`BINWISE_MODELS`]: density
/// and temperature.
struct SizeCells {
    density: Vec<binwise::CellProfile>,
    temperature: Vec<binwise::CellProfile>,
}

impl SizeCells {
    /// From the run and its hydrostatic profiles (one per model of
    /// [`models`], in that order).
    fn of(
        md: &crate::md::observables::MdResult,
        profiles: &[compare_hydro::ProfileRows],
        r_int: f64,
        omega: f64,
    ) -> Result<Self, compare_hydro::CompareError> {
        let (dens, temp) = compare_hydro::density_and_temperature(&md.observables)?;
        let names = models();
        let (mut density, mut temperature) = (Vec::new(), Vec::new());
        for name in BINWISE_MODELS {
            let p = names
                .iter()
                .position(|m| m.name() == name)
                .and_then(|i| profiles.get(i))
                .ok_or_else(|| {
                    crate::md::observables::RunError::Contract(format!(
                        "no hydrostatic profile of model {name} among the comparison's"
                    ))
                })?;
            let (a, b) = (r_int, omega * r_int);
            density.push(binwise::CellProfile::of(dens, &p.n_hydro, a, b));
            temperature.push(binwise::CellProfile::of(temp, &p.t_hydro, a, b));
        }
        Ok(Self {
            density,
            temperature,
        })
    }
}

/// Issue 21, item 4: the residual profiles of density and T(r) extrapolated
/// cell by cell, with each fit form's RMS and their spread (notes; in the
/// full variant also golden pins), and the linear-form profiles for the
/// plot (density of `paper`, T of `cooling+eos+jump` = `all`).
fn binwise_limits(
    out: &mut SceneOutput,
    fam: &FamilySpec,
    radii: &[f64],
    cells: &[SizeCells],
    strict: bool,
    series: &mut Vec<Series>,
) {
    let mut lines = vec![format!(
        "{}: residual profiles extrapolated cell by cell ({} cells of s = (r − R_int)/(R_ext − R_int), contact bins excluded; RMS of the limit ± delta-method error, debiased RMS, Σχ²/Σdof of the cell fits)",
        fam.label,
        binwise::CELLS
    )];
    for (qi, quantity) in ["density", "T(r)"].iter().enumerate() {
        for (mi, model) in BINWISE_MODELS.iter().enumerate() {
            let sizes: Vec<binwise::CellProfile> = cells
                .iter()
                .map(|c| if qi == 0 { &c.density } else { &c.temperature }[mi].clone())
                .collect();
            let lim = binwise::limits(radii, &sizes);
            let forms: Vec<String> = lim
                .iter()
                .flatten()
                .map(|l| {
                    format!(
                        "{} {:.4} ± {:.4} (debiased {:.4}, χ² {:.1}/{})",
                        l.form.name(),
                        l.rms.0,
                        l.rms.1,
                        l.rms_debiased,
                        l.chi2.0,
                        l.chi2.1
                    )
                })
                .collect();
            let spread = binwise::spread(&lim).map_or("—".into(), |s| format!("{s:.4}"));
            lines.push(format!(
                "  {quantity} ({model}): {}; fit-form spread {spread}",
                forms.join("; ")
            ));
            if let Some(Some(l)) = lim.first() {
                lines.push(format!(
                    "    linear limit per cell (s: value ± error): {}",
                    l.profile
                        .iter()
                        .map(|p| format!("{:.2}: {:+.4} ± {:.4}", p.0, p.1, p.2))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
                if (qi == 0) == (mi == 0) {
                    series.push(Series {
                        label: format!("{quantity} ({model}) [{}]", fam.tag),
                        x: l.profile.iter().map(|p| p.0).collect(),
                        y: l.profile.iter().map(|p| p.1).collect(),
                        err: Some(l.profile.iter().map(|p| p.2).collect()),
                        points: true,
                        colour: None,
                    });
                }
            }
            if strict {
                for l in lim.iter().flatten() {
                    out.golden.push(GoldenItem::Scalar {
                        name: format!(
                            "{}: binwise {quantity} RMS ({model}, {}) at R_int → ∞",
                            slug(fam.tag),
                            l.form.name()
                        ),
                        value: Value::new(l.rms.0, l.rms.1),
                        rule: GoldenRule::Statistical,
                    });
                }
            }
        }
    }
    out.notes.push(lines.join("\n"));
}

fn table_note(label: &str, rows: &[Comparison]) -> String {
    let mut s = format!(
        "{label}: per R_int and model (l2_rel, l2 in σ, max |rel|, T L2 rel, P_MD/P_hydro, MD T_gas(wall), predicted T_gas(wall), jump length ξ [d]):"
    );
    for c in rows {
        s += &format!(
            "\n  R_int = {}, N = {}, μ = {:.5}, {} collisions, <sub>{:.1} s</sub>; P_MD = {:.5} ± {:.5} n_c T_w",
            c.r_int,
            c.n,
            c.mu,
            c.collisions,
            c.md_seconds,
            c.models[0].pressure_md.value,
            c.models[0].pressure_md.error
        );
        if let Some(t) = &c.transport {
            let m = |x: &Option<compare_hydro::Measured>| {
                x.as_ref()
                    .map_or("—".into(), |m| format!("{:.4} ± {:.4}", m.value, m.error))
            };
            s += &format!(
                "\n    transport (measured in the run): κ_MD/κ_Enskog = {} over {} bulk edges, I_MD/I_Enskog = {} (exact cooling factor), q_direct vs q_balance χ² = {:.1} for {} edges",
                m(&t.kappa_ratio),
                t.bulk.iter().filter(|&&b| b).count(),
                m(&t.loss_ratio),
                t.flux_chi2.0,
                t.flux_chi2.1
            );
        }
        for m in &c.models {
            s += &format!(
                "\n    {:<16} L2 {:.4} ± {:.4} ({:.1}σ), max {:.4} ± {:.4}, T L2 {:.3} ± {:.3}, P ratio {:.4} ± {:.4} (P_hydro {:.5}), T_wall MD {:.3} ± {:.3} vs {:.3}, ξ = {:.2}",
                m.model,
                m.l2_rel,
                m.l2_rel_error,
                m.l2_sigma,
                m.max_rel,
                m.max_rel_error,
                m.t_l2_rel,
                m.t_l2_rel_error,
                m.pressure_ratio.value,
                m.pressure_ratio.error,
                m.pressure_hydro,
                m.t_gas_wall.value,
                m.t_gas_wall.error,
                1.0 + m.t_jump_predicted,
                m.jump_length
            );
        }
    }
    s
}

/// The golden table of the sizes: R_int, N, then per model the values
/// gated (statistically against their error column, or deterministically
/// at [`compare_hydro::RTOL`]) or only recorded.
fn golden_table(name: &str, rows: &[(f64, usize, Comparison)]) -> GoldenItem {
    type Pick = fn(&compare_hydro::ModelComparison) -> f64;
    let det = GoldenRule::Deterministic {
        rtol: compare_hydro::RTOL,
    };
    // (column, model, value, its standard error: gated statistically
    // with one, deterministically without)
    let by_model: [(&str, &str, Pick, Option<Pick>); 8] = [
        (
            "l2_rel_paper [1]",
            "paper",
            |m| m.l2_rel,
            Some(|m| m.l2_rel_error),
        ),
        (
            "pressure_md [n_c T_w]",
            "paper",
            |m| m.pressure_md.value,
            Some(|m| m.pressure_md.error),
        ),
        (
            "t_gas_wall_md [T_w]",
            "paper",
            |m| m.t_gas_wall.value,
            Some(|m| m.t_gas_wall.error),
        ),
        (
            "pressure_hydro_paper [n_c T_w]",
            "paper",
            |m| m.pressure_hydro,
            None,
        ),
        (
            "pressure_hydro_jump [n_c T_w]",
            "jump",
            |m| m.pressure_hydro,
            None,
        ),
        (
            "pressure_hydro_cooling [n_c T_w]",
            "cooling",
            |m| m.pressure_hydro,
            None,
        ),
        (
            "pressure_hydro_eos [n_c T_w]",
            "eos",
            |m| m.pressure_hydro,
            None,
        ),
        (
            "t_jump_predicted [T_w]",
            "jump",
            |m| m.t_jump_predicted,
            None,
        ),
    ];
    let rec = GoldenRule::RecordOnly;
    let mut columns = vec![
        Column::plain("r_int [d]", rows.iter().map(|r| r.0).collect(), rec),
        Column::plain("n [disks]", rows.iter().map(|r| r.1 as f64).collect(), rec),
    ];
    for (column, model, value, error) in by_model {
        let of_model = |pick: Pick| -> Vec<f64> {
            rows.iter()
                .map(|(_, _, c)| {
                    c.models
                        .iter()
                        .find(|m| m.model == model)
                        .map_or(f64::NAN, pick)
                })
                .collect()
        };
        match error {
            Some(error) => {
                Column::push_with_errors(&mut columns, column, of_model(value), of_model(error));
            }
            None => columns.push(Column::plain(column, of_model(value), det)),
        }
    }
    GoldenItem::Table {
        name: name.into(),
        columns,
    }
}

/// A file-name part from a family tag: "swapped Ω = 2" → "swapped_omega2".
fn slug(tag: &str) -> String {
    tag.replace("Ω = ", "omega").replace(' ', "_")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::Outcome;

    /// The full scene's gating path (quadratic fits with ≥ 4 sizes,
    /// one-sided rule, "falls" checks) on a tiny, cheap family: it runs,
    /// emits the stated checks, none is an ERROR, and the deterministic
    /// jump checks pass.
    #[test]
    fn strict_path_runs_on_a_small_family() {
        let c = |r_int| Case {
            r_int,
            warmup_cpp: 100.0,
            cpp: 200.0,
        };
        let scene = HydroLimit {
            name: "md_hydro_limit_test",
            desc: "test",
            suites: &[Suite::Full],
            expected: 1.0,
            seed: 5,
            strict: true,
            families: vec![FamilySpec {
                label: "small",
                tag: "small",
                setting: WallSetting::Main,
                omega: 2.0,
                f: 0.2373,
                cases: vec![c(12.0), c(14.0), c(16.0), c(18.0)],
            }],
        };
        let out = scene.run(&SceneContext {
            perturbation: crate::perturb::Perturbation::None,
        });
        let n_dev = 9;
        // 2 elastic-limit checks, 4 "closer to 1" statements, per deviation
        // one "falls" and one extrapolation check.
        assert_eq!(out.checks.len(), 2 + 4 + 2 * n_dev, "{:#?}", out.notes);
        assert!(out.checks.iter().all(|c| c.outcome != Outcome::Error));
        assert!(out.checks[..2].iter().all(|c| c.outcome == Outcome::Pass));
        assert!(out.notes.iter().any(|n| n.contains("degree 2 fit")));
        // The full variant pins the family's sizes table and every
        // deviation's limit.
        let tables = out
            .golden
            .iter()
            .filter(|g| matches!(g, GoldenItem::Table { name, .. } if name == "sizes_small"))
            .count();
        let limit_names: Vec<&str> = out
            .golden
            .iter()
            .filter_map(|g| match g {
                GoldenItem::Scalar { name, .. } if name.ends_with("at R_int → ∞") => {
                    Some(name.as_str())
                }
                _ => None,
            })
            .collect();
        let binwise = limit_names.iter().filter(|n| n.contains("binwise")).count();
        assert_eq!((tables, limit_names.len() - binwise), (1, n_dev));
        // And the bin-by-bin limits: 3 fit forms (4 sizes) × density and
        // T(r) × the two models.
        assert_eq!(binwise, 3 * 2 * BINWISE_MODELS.len(), "{limit_names:#?}");
        assert!(out.notes.iter().any(|n| n.contains("fit-form spread")));
    }
}
