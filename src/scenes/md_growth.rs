//! `md_growth_relaxation_full` (issue 16): MD against the growth rates of
//! the linearised hydrodynamics ([`crate::hydro::growth`]).
//!
//! 1. Onsager regression, Ω = 5 below the dilute border f_min: the decay
//!    time τ of the autocorrelation of the complex first Fourier mode of the
//!    disk angles ([`crate::md::observables::mode`]) against 1/|γ₀(k = 1)|,
//!    at four N approaching the border (critical slowing down, one plot).
//! 2. Inside the interval: the ensemble mean ⟨A₁²⟩/a₀² from a random
//!    (near-annular) start against e^{2γ₀t} over its first decade.
//!
//! MD → hydrodynamics by the centre-accessible mapping of
//! [`crate::units::centre_accessible`] (R' = R_int + ½, Ω', Λ', f'),
//! with R' as the length unit of the rates.
use super::md_common;
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::hydro::growth::CONVERGED_REL;
use crate::hydro::growth::scan;
use crate::hydro::model::WallBc;
use crate::md::observables::mode::{ModeObserver, jackknife_decay_time};
use crate::md::{Domain, MdConfig};
use crate::units::centre_accessible;

use crate::paper::{MU, R_INT};
use crate::perturb::Perturbation;
const OMEGA: f64 = 5.0;
/// N and seed of the relaxation runs (f' from 0.019 to 0.034), all below
/// the MD's own dilute border at Ω = 5 (f ≈ 0.031–0.036, check 8; N = 1400
/// lies in that bracket); the hydro f_min' = 0.04122 (ideal wall), 0.0385
/// (jump). N = 1600 (f' = 0.0384, seed 1604) was dropped: it lies in the MD
/// separated region, so it is no linear-relaxation test (issue 22 item 5).
const RELAX: [(usize, u64); 4] = [(800, 1605), (1000, 1601), (1200, 1602), (1400, 1603)];
/// Length of each relaxation run in units of the hydrodynamic 1/|γ₀|
/// (sets the statistics: ≈ 30 τ per block with 10 blocks).
const RUN_TAUS: f64 = 300.0;
/// Shortest relaxation run in time units: far from the border the MD τ
/// came out 3–4× the hydro 1/|γ₀|, so 300 hydro times alone would give
/// fewer than 100 MD correlation times.
const RUN_TIME_MIN: f64 = 3e5;
/// Sample spacing and largest lag, in units of 1/|γ₀| (the lag range
/// reaches 20 hydro times so that a τ several times longer is still fitted).
const SAMPLE_TAUS: f64 = 1.0 / 40.0;
const MAX_LAG_TAUS: f64 = 20.0;
/// Jackknife blocks of each series (error of τ).
const BLOCKS: usize = 10;
/// Warm-up (collisions per disk) before sampling: the radial profile
/// relaxes at the k = 0 rates, ≳ 10× faster than the k = 1 mode here.
const WARMUP_CPP: f64 = 200.0;
/// The growth run: N inside the interval, seeds, sample spacing, duration.
const GROW_N: usize = 2000;
const GROW_SEEDS: u64 = 12;
const GROW_DT: f64 = 100.0;
const GROW_T: f64 = 9000.0;
/// Golden tolerance of the mapped area fraction f' (a closed-form mapping).
const GOLDEN_F_RTOL: f64 = 1e-8;

/// One relaxation case that ran: N, f', hydro 1/|γ₀| (ideal and jump
/// thermal wall), MD τ ± error.
struct RelaxRow {
    n: usize,
    f: f64,
    hydro_time: f64,
    hydro_time_jump: f64,
    tau: f64,
    tau_err: f64,
}

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(Relaxation { seed: 1601 })]
}

struct Relaxation {
    seed: u64,
}

fn hydro_gamma(n: usize, perturbation: Perturbation) -> Result<(f64, f64, bool), String> {
    hydro_gamma_with(n, perturbation, WallBc::Ideal)
}

/// f', γ₀(k = 1) and whether it is real at N disks, with the thermal-wall
/// condition `bc` of the growth operator (R = the mapped R').
fn hydro_gamma_with(
    n: usize,
    perturbation: Perturbation,
    bc: WallBc,
) -> Result<(f64, f64, bool), String> {
    let m = centre_accessible(R_INT, OMEGA, MU, n);
    let p = HydroParams::new(m.omega, m.lambda, WallSetting::Main)
        .map_err(|e| e.to_string())?
        .with_perturbation(perturbation);
    let pt = scan::at_f(&p, m.r_unit, bc, m.f, 1).map_err(|e| e.to_string())?;
    Ok((m.f, pt.spectrum.gamma(), pt.spectrum.leading_real))
}

fn run_series(
    n: usize,
    seed: u64,
    t_total: f64,
    dt: f64,
    warmup: f64,
    perturbation: Perturbation,
) -> Result<ModeObserver, String> {
    let domain = Domain::main_setting(R_INT, OMEGA, 1.0, None);
    let cfg = MdConfig::new(domain, n, MU, seed)
        .map_err(|e| e.to_string())?
        .with_perturbation(perturbation);
    let mut obs = ModeObserver::default();
    // Warm-up by collisions, then sample for t_total time units.
    md_common::run_timed(&cfg, warmup, dt, t_total, &mut [&mut obs])?;
    Ok(obs)
}

impl Scene for Relaxation {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "md_growth_relaxation_full",
            "Linear relaxation in MD: the decay time of the first Fourier mode of the disk angles vs hydrodynamic 1/|γ₀(k=1)| at Ω = 5 below f_min (N = 1000…1600, R_int = 22, μ = 0.92; critical slowing down), and the early MD growth of ⟨A₁²⟩ inside the interval (N = 2000, 12 seeds) vs e^{2γ₀t}",
            &[Suite::Full],
            Family::Md,
            150.0,
        )
        .seeded(self.seed)
        .with_parameters(serde_json::json!({ "omega": OMEGA, "r_int": R_INT, "mu": MU, "relax_n_seed": RELAX, "hydro_wall_bc": ["ideal", "jump"], "run_taus": RUN_TAUS, "run_time_min": RUN_TIME_MIN,
                    "sample_taus": SAMPLE_TAUS, "max_lag_taus": MAX_LAG_TAUS, "blocks": BLOCKS, "warmup_cpp": WARMUP_CPP,
                    "fit_window_c": [crate::md::observables::mode::C_HI, crate::md::observables::mode::C_LO],
                    "grow_n": GROW_N, "grow_seeds": GROW_SEEDS, "grow_dt": GROW_DT, "grow_t": GROW_T,
                    "mapping": "centre-accessible R' = R_int + 1/2, Omega' = (R_ext - 1/2)/R'" }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let rows: Vec<RelaxRow> = RELAX
            .iter()
            .filter_map(|&(n, seed)| self.relaxation(&mut out, ctx, seed, n))
            .collect();
        out.golden.push(relaxation_table(&rows));
        slowing_down_plot(
            &mut out,
            ctx,
            rows.iter().map(|r| r.f).collect(),
            rows.iter().map(|r| r.tau).collect(),
            rows.iter().map(|r| r.tau_err).collect(),
        );
        match self.growth_runs(ctx) {
            Ok((f, g, runs)) => {
                growth_checks(&mut out, f, g, &runs);
                match hydro_gamma_with(GROW_N, ctx.perturbation, WallBc::Jump) {
                    Ok((_, gj, _)) => out.notes.push(format!(
                        "Ω = {OMEGA}, N = {GROW_N}: hydro γ₀ = {g:.4e} (ideal wall), {gj:.4e} (temperature jump)"
                    )),
                    Err(e) => out.checks.push(Check::error(
                        "growth: hydro γ₀ with the temperature jump",
                        &e,
                        Rule::Exact,
                    )),
                }
            }
            Err(e) => out
                .checks
                .push(Check::error("growth runs", &e, Rule::Exact)),
        }
        out
    }
}

impl Relaxation {
    /// One relaxation case below f_min: hydro γ₀, the MD decay time of a₁
    /// and their check; the row for the plot and the golden table, `None`
    /// if it failed.
    fn relaxation(
        &self,
        out: &mut SceneOutput,
        ctx: &SceneContext,
        seed: u64,
        n: usize,
    ) -> Option<RelaxRow> {
        let label = format!("Ω = {OMEGA}, N = {n}");
        let (f, g, real) = match hydro_gamma(n, ctx.perturbation) {
            Ok(v) => v,
            Err(e) => {
                out.checks
                    .push(Check::error(format!("{label}: hydro γ₀"), &e, Rule::Exact));
                return None;
            }
        };
        if g >= 0.0 {
            out.checks.push(Check::statement(
                format!("{label}: hydro stable"),
                false,
                format!("γ₀ = {g:e} at f' = {f:.5}"),
                Source::Engine("growth".into()),
            ));
            return None;
        }
        let th = 1.0 / g.abs();
        let dt = th * SAMPLE_TAUS;
        let t0 = std::time::Instant::now();
        let t_run = (RUN_TAUS * th).max(RUN_TIME_MIN);
        let obs = match run_series(n, seed, t_run, dt, WARMUP_CPP, ctx.perturbation) {
            Ok(o) => o,
            Err(e) => {
                out.checks
                    .push(Check::error(format!("{label}: MD run"), &e, Rule::Exact));
                return None;
            }
        };
        let secs = t0.elapsed().as_secs_f64();
        let max_lag = (MAX_LAG_TAUS / SAMPLE_TAUS) as usize;
        match jackknife_decay_time(obs.mode(1), dt, max_lag, BLOCKS) {
            Some((m, e, _)) => {
                // MD τ ± error against the hydro 1/|γ₀| of one wall model.
                let tau_check = |name: String, hydro_time: f64, source: String| {
                    Check::compare(
                        name,
                        Value::new(m, e),
                        Reference {
                            value: Value::exact(hydro_time),
                            source: Source::Engine(source),
                        },
                        Rule::Sigma {
                            k: crate::tol::SIGMA_PASS,
                        },
                    )
                    .timed(secs)
                };
                let kind = |real: bool| if real { "real" } else { "complex pair" };
                out.checks.push(tau_check(
                    format!("{label} (f' = {f:.5}): MD τ of a₁ vs hydro 1/|γ₀|"),
                    th,
                    format!("linearised hydrodynamics (γ₀ = {g:.4e}, {})", kind(real)),
                ));
                // The same comparison with the jump model's rates (its
                // colder wall and linearised jump and slip): the ratio MD
                // τ / hydro 1/|γ₀| for both wall models.
                let tj = match hydro_gamma_with(n, ctx.perturbation, WallBc::Jump) {
                    Ok((_, gj, realj)) if gj < 0.0 => {
                        let tj = 1.0 / gj.abs();
                        out.checks.push(tau_check(
                            format!("{label} (f' = {f:.5}): MD τ of a₁ vs hydro 1/|γ₀| with the temperature jump"),
                            tj,
                            format!(
                                "linearised hydrodynamics, jump thermal wall (γ₀ = {gj:.4e}, {})",
                                kind(realj)
                            ),
                        ));
                        tj
                    }
                    Ok((_, gj, _)) => {
                        out.checks.push(Check::statement(
                            format!("{label}: hydro stable with the temperature jump"),
                            false,
                            format!("γ₀ = {gj:e} at f' = {f:.5}"),
                            Source::Engine("growth, jump thermal wall".into()),
                        ));
                        f64::NAN
                    }
                    Err(err) => {
                        out.checks.push(Check::error(
                            format!("{label}: hydro γ₀ with the temperature jump"),
                            &err,
                            Rule::Exact,
                        ));
                        f64::NAN
                    }
                };
                out.notes.push(format!(
                    "{label}: f' = {f:.5}, hydro 1/|γ₀| = {th:.1} (ideal wall), {tj:.1} (jump); MD τ = {m:.1} ± {e:.1} (jackknife, {BLOCKS} blocks; {} samples, Δt = {dt:.2}, run {:.3e} time units = {:.0} MD τ, <sub>{:.1} s</sub>); ratio MD/hydro {:.3} (ideal), {:.3} (jump)",
                    obs.mode(1).len(),
                    t_run,
                    t_run / m,
                    secs,
                    m / th,
                    m / tj
                ));
                Some(RelaxRow {
                    n,
                    f,
                    hydro_time: th,
                    hydro_time_jump: tj,
                    tau: m,
                    tau_err: e,
                })
            }
            None => {
                out.checks.push(Check::error(
                    format!("{label}: MD τ"),
                    &format!("the autocorrelation (or a leave-one-block-out one) did not fall below {} within {MAX_LAG_TAUS} hydro times", crate::md::observables::mode::C_LO),
                    Rule::Exact,
                ));
                None
            }
        }
    }

    /// Growth inside the interval: hydro γ₀ at `GROW_N` and the A₁² series
    /// of `GROW_SEEDS` seeds from a random start.
    fn growth_runs(&self, ctx: &SceneContext) -> Result<(f64, f64, Vec<Vec<f64>>), String> {
        let (f, g, _) = hydro_gamma(GROW_N, ctx.perturbation)?;
        let mut runs = Vec::new();
        for s in 0..GROW_SEEDS {
            let o = run_series(
                GROW_N,
                self.seed + 100 + s,
                GROW_T,
                GROW_DT,
                0.0,
                ctx.perturbation,
            )?;
            runs.push(
                o.mode(1)
                    .iter()
                    .map(|a| 4.0 * (a[0] * a[0] + a[1] * a[1]))
                    .collect::<Vec<f64>>(),
            );
        }
        Ok((f, g, runs))
    }
}

/// The golden table of the relaxation cases: N, f', hydro 1/|γ₀| (at the
/// growth solver's convergence tolerance) and the MD τ with its error.
fn relaxation_table(rows: &[RelaxRow]) -> GoldenItem {
    let values = |pick: fn(&RelaxRow) -> f64| rows.iter().map(pick).collect();
    let hydro = GoldenRule::Deterministic {
        rtol: CONVERGED_REL,
    };
    let mut columns = vec![
        Column::plain("n [disks]", values(|r| r.n as f64), GoldenRule::RecordOnly),
        Column::plain(
            "f_mapped [1]",
            values(|r| r.f),
            GoldenRule::Deterministic {
                rtol: GOLDEN_F_RTOL,
            },
        ),
        Column::plain(
            "hydro_inv_gamma0 [d sqrt(m/T_0)]",
            values(|r| r.hydro_time),
            hydro,
        ),
        Column::plain(
            "hydro_inv_gamma0_jump [d sqrt(m/T_0)]",
            values(|r| r.hydro_time_jump),
            hydro,
        ),
    ];
    Column::push_with_errors(
        &mut columns,
        "tau_md [d sqrt(m/T_0)]",
        values(|r| r.tau),
        values(|r| r.tau_err),
    );
    GoldenItem::Table {
        name: "relaxation".into(),
        columns,
    }
}

/// Critical slowing down: hydro 1/|γ₀| on a finer f' grid up to the
/// border, beside the MD decay times.
fn slowing_down_plot(
    out: &mut SceneOutput,
    ctx: &SceneContext,
    fx: Vec<f64>,
    tau_md: Vec<f64>,
    tau_err: Vec<f64>,
) {
    let (mut fh, mut th) = (vec![], vec![]);
    let (mut fj, mut tj) = (vec![], vec![]);
    for n in (720..=1680).step_by(30) {
        if let Ok((f, g, _)) = hydro_gamma(n, ctx.perturbation)
            && g < 0.0
        {
            fh.push(f);
            th.push(1.0 / g.abs());
        }
        if let Ok((f, g, _)) = hydro_gamma_with(n, ctx.perturbation, WallBc::Jump)
            && g < 0.0
        {
            fj.push(f);
            tj.push(1.0 / g.abs());
        }
    }
    out.plots.push(Plot {
        name: "critical_slowing_down".into(),
        title: format!(
            "Critical slowing down, Ω = {OMEGA}, R_int = {R_INT}, μ = {MU}: decay time of a₁"
        ),
        x_label: "f' (centre-accessible) [1]".into(),
        y_label: "τ [d (m/T₀)^½]".into(),
        log_x: false,
        log_y: true,
        series: vec![
            Series {
                label: "hydro 1/|γ₀(k=1)|, ideal thermal wall".into(),
                x: fh,
                y: th,
                err: None,
                points: false,
                colour: None,
            },
            Series {
                label: "hydro 1/|γ₀(k=1)|, temperature jump".into(),
                x: fj,
                y: tj,
                err: None,
                points: false,
                colour: None,
            },
            Series {
                label: "MD τ (10 blocks)".into(),
                x: fx,
                y: tau_md,
                err: Some(tau_err),
                points: true,
                colour: None,
            },
        ],
    });
}

/// The early growth of the seeds' mean ⟨A₁²⟩ over its first decade against
/// e^{2γ₀t}: rate (jackknife over seeds), notes and the plot.
fn growth_checks(out: &mut SceneOutput, f: f64, g: f64, runs: &[Vec<f64>]) {
    let len = runs.iter().map(Vec::len).min().unwrap_or(0);
    let mean = |skip: Option<usize>| -> Vec<f64> {
        (0..len)
            .map(|t| {
                let v: Vec<f64> = runs
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| Some(*i) != skip)
                    .map(|(_, r)| r[t])
                    .collect();
                v.iter().sum::<f64>() / v.len() as f64
            })
            .collect()
    };
    let m = mean(None);
    // First decade above the uniform-angle baseline 4/N (the
    // random start has ⟨A₁²⟩/a₀² below it, RSA packing): from
    // the first sample above 2·4/N to the first above 20·4/N.
    let base = m[0];
    let floor = 4.0 / GROW_N as f64;
    let a = m.iter().position(|&x| x > 2.0 * floor);
    let b = m.iter().position(|&x| x > 20.0 * floor);
    let fit = |y: &[f64], a: usize, b: usize| -> f64 {
        let t: Vec<f64> = (a..=b).map(|t| t as f64 * GROW_DT).collect();
        let ln_y: Vec<f64> = (a..=b).map(|t| y[t].ln()).collect();
        0.5 * crate::stats::line_fit(&t, &ln_y).1
    };
    match (a, b) {
        (Some(a), Some(b)) if b > a + 2 => {
            let gm = fit(&m, a, b);
            // Jackknife over seeds.
            let k = runs.len() as f64;
            let jk: Vec<f64> = (0..runs.len()).map(|i| fit(&mean(Some(i)), a, b)).collect();
            let jm = jk.iter().sum::<f64>() / k;
            let je = ((k - 1.0) / k * jk.iter().map(|x| (x - jm) * (x - jm)).sum::<f64>()).sqrt();
            out.checks.push(Check::compare(
        format!("Ω = {OMEGA}, N = {GROW_N} (f' = {f:.5}): MD growth rate of ⟨A₁²⟩/2 over its first decade vs hydro γ₀"),
        Value::new(gm, je),
        Reference { value: Value::exact(g), source: Source::Engine("linearised hydrodynamics".into()) },
        Rule::Sigma { k: crate::tol::SIGMA_PASS },
    ));
            out.golden.push(GoldenItem::Scalar {
                name: "growth rate MD".into(),
                value: Value::new(gm, je),
                rule: GoldenRule::Statistical,
            });
            out.golden.push(GoldenItem::Scalar {
                name: "growth rate hydro γ₀".into(),
                value: Value::exact(g),
                rule: GoldenRule::Deterministic {
                    rtol: CONVERGED_REL,
                },
            });
            out.notes.push(format!(
        "growth, N = {GROW_N}, f' = {f:.5}: ⟨A₁²⟩/a₀² = {base:.4} at t = 0 ({GROW_SEEDS} seeds; 4/N = {floor:.4}), 2·4/N at t = {:.0}, 20·4/N at t = {:.0}; fitted rate {gm:.4e} ± {je:.1e} (jackknife over seeds) vs hydro γ₀ = {g:.4e} (ratio {:.3})",
        a as f64 * GROW_DT,
        b as f64 * GROW_DT,
        gm / g
    ));
        }
        _ => out.checks.push(Check::statement(
            format!("Ω = {OMEGA}, N = {GROW_N}: ⟨A₁²⟩ grows by a decade within t = {GROW_T}"),
            false,
            format!(
                "mean A₁²/a₀² from {base:.4} to {:.4}",
                m.last().copied().unwrap_or(f64::NAN)
            ),
            Source::Engine("linearised hydrodynamics".into()),
        )),
    }
    let t: Vec<f64> = (0..len).map(|i| i as f64 * GROW_DT).collect();
    let t_a = a.map_or(0.0, |a| a as f64 * GROW_DT);
    let pred: Vec<f64> = t
        .iter()
        .map(|&x| 2.0 * floor * (2.0 * g * (x - t_a)).exp())
        .collect();
    out.plots.push(Plot {
        name: "growth".into(),
        title: format!(
            "⟨A₁²⟩/a₀² from a random start, Ω = {OMEGA}, N = {GROW_N}, {GROW_SEEDS} seeds"
        ),
        x_label: "t [d (m/T₀)^½]".into(),
        y_label: "⟨A₁²⟩/a₀² [1]".into(),
        log_x: false,
        log_y: true,
        series: vec![
            Series {
                label: "MD ensemble mean".into(),
                x: t.clone(),
                y: m,
                err: None,
                points: true,
                colour: None,
            },
            Series {
                label: "(8/N) e^{2γ₀(t − t_a)} (hydro)".into(),
                x: t,
                y: pred,
                err: None,
                points: false,
                colour: None,
            },
        ],
    });
}
