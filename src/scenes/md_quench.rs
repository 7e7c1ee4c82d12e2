//! `md_quench_full`, `md_quench_long`, `md_quench_hydrodynamic_long`
//! (issue 23): the dispersion relation of the instability measured in MD
//! after a quench, against the linearised hydrodynamics.
//!
//! The states: Ω = 1.5, f = 0.045, Λ' = 10⁴ (μ from Λ' at each R_int;
//! full and long), and Ω = 1.25, f = 0.0391, Λ' = 3 × 10⁴ at R_int = 1040,
//! the cheapest state with a hydrodynamic bulk (long), where the growth
//! operator puts the fastest mode at k ≥ 2 and k = 8 stable. Each
//! run starts from the prepared annular state ([`crate::compare::start`],
//! jump model): disks drawn from n(r), velocities at the local T(r), a
//! short warm-up, then A_k²(t)/a₀² for k = 1 … 8 at fixed time steps
//! ([`crate::md::observables::mode`]).
//!
//! γ_MD(k) is fitted on the seed-mean ⟨A_k²⟩/a₀² by
//! [`crate::stats::growth::fit`] (`B e^{2γt} + C`, the constant taking the
//! noise feed of linear fluctuating hydrodynamics) over the linear window:
//! from [`WINDOW_START_RATES`]/γ_max after the first sample (the decaying
//! modes of the start have gone) to the first sample where the mean
//! reaches [`A_NONLINEAR`]. Errors: jackknife over seeds (same windows).
//!
//! Two R_int at fixed Λ' show the trend towards the hydrodynamic limit
//! (Kn falls as 1/R_int at fixed Λ). One longer run of the largest case
//! follows the clusters past the linear stage: the dominant k against time,
//! snapshots at six times.
use super::md_common;
use crate::compare::start::annular_start;
use crate::harness::{
    Artifact, ArtifactKind, Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule,
    Scene, SceneContext, SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::annular::{self, HydroParams, WallSetting};
use crate::hydro::growth::scan::{STATE_RTOL, dispersion};
use crate::hydro::growth::{CONVERGED_REL, GrowthProblem};
use crate::hydro::model::{self, HydroModel, WallBc};
use crate::md::observables::mode::ModeObserver;
use crate::md::sample::{Observer, SampleView};
use crate::md::{Domain, MdConfig, Start};
use crate::perturb::Perturbation;
use crate::stats::growth::fit;
use crate::units::{centre_accessible, mu_of};

/// The state family of a quench scene: aspect ratio, the MD f and the
/// mapped Λ' shared by its cases (μ follows from Λ' at each R_int).
#[derive(Debug, Clone, Copy)]
struct StateFamily {
    omega: f64,
    f: f64,
    lambda: f64,
    /// Λ' as the titles print it.
    lambda_text: &'static str,
}

/// The candidate family (full and long suites): Ω = 1.5,
/// f = 0.045, Λ' = 10⁴.
const CANDIDATE: StateFamily = StateFamily {
    omega: 1.5,
    f: 0.045,
    lambda: 1e4,
    lambda_text: "10⁴",
};
/// The cheapest state whose bulk is hydrodynamic (Kn ≤ 0.1 beyond one
/// wall mean free path) with its fastest mode clear of k = 1
/// (γ₃/γ₁ = 1.44): the hydrostatics-only search of VALIDATION.md check 11.
const HYDRODYNAMIC: StateFamily = StateFamily {
    omega: 1.25,
    f: 0.0391,
    lambda: 3e4,
    lambda_text: "3 × 10⁴",
};
/// Modes measured and compared.
const KMAX: usize = 8;
/// The cases (R_int in d, seeds, first seed) of the full suite and of
/// the long suite's larger system. At fixed Λ', 1 − μ ∝ 1/R'² and the
/// Knudsen number ∝ 1/R'.
const FULL_CASES: &[(f64, u64, u64)] = &[(172.0, 48, 2301), (244.0, 48, 2401)];
const LONG_CASES: &[(f64, u64, u64)] = &[(345.0, 48, 2501)];
/// The hydrodynamic state's one size (N ≈ 86 000), 16 seeds (issue 23's
/// least).
const HYDRODYNAMIC_CASES: &[(f64, u64, u64)] = &[(1040.0, 16, 2601)];
/// Warm-up after the prepared start, collisions per disk (≈ 0.05/γ_max:
/// the contact-scale structure of the random placement relaxes in a few
/// collisions, far faster than any growth).
const WARMUP_CPP: f64 = 10.0;
/// Run length, sample spacing and fit-window start in units of 1/γ_max
/// (γ_max the largest hydro rate, ideal wall). The hydrodynamic state
/// runs [`RUN_RATES_HYDRODYNAMIC`]: at N ≈ 86 000 the modes start from
/// A_k²/a₀² ≈ 1/N and stay linear for ≈ 4/γ_max, so its window is the
/// whole run from 0.5/γ_max, and a seed costs ≈ 5.6 × 10⁷ collisions per
/// 1/γ_max.
const RUN_RATES: f64 = 3.0;
const RUN_RATES_HYDRODYNAMIC: f64 = 2.0;
const SAMPLE_RATES: f64 = 0.04;
const WINDOW_START_RATES: f64 = 0.5;
/// End of the linear window: ⟨A_k²⟩/a₀² = δ² for a density modulation
/// 1 + δ cos kθ, so 0.03 is δ ≈ 0.17 (second-order terms ≈ δ of the first).
const A_NONLINEAR: f64 = 0.03;
/// Fewest samples in a window.
const WINDOW_MIN: usize = 6;
/// The γ scan of the fit spans ± this many γ_max.
const FIT_SPAN_RATES: f64 = 10.0;
/// The post-linear run (largest case, its first seed): length, and the
/// snapshot times, in units of 1/γ_max.
const LATE_RATES: f64 = 15.0;
const SNAPSHOT_RATES: [f64; 6] = [0.0, 2.0, 4.0, 7.0, 11.0, 15.0];
/// Knudsen number allowed in the bulk for a hydrodynamic state (issue 23),
/// and the thermal-wall layer left out of that test, in wall mean free
/// paths (the Knudsen layer is about one mean free path thick; the
/// temperature-jump condition treats it).
const KN_BULK_MAX: f64 = 0.1;
const WALL_LAYER_PATHS: f64 = 1.0;
/// The relative systematic allowed between γ_MD and γ_hydro on top of the
/// statistical errors: terms of first order in the bulk Knudsen number
/// (≤ [`KN_BULK_MAX`]) neglected by Navier–Stokes order hydrodynamics,
/// doubled for the wall layer the jump condition only approximates.
const RATE_SYSTEMATIC: f64 = 2.0 * KN_BULK_MAX;
/// Golden tolerance of the Knudsen diagnostics (closed forms on the solved
/// state).
const KN_RTOL: f64 = 1e-8;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![
        Box::new(Quench {
            name: "md_quench_full",
            description: "Beyond the paper: the dispersion relation γ(k), k = 1 … 8, of the instability measured in MD after a quench from the prepared annular state (Ω = 1.5, f = 0.045, Λ' = 10⁴; R_int = 172 and 244, 48 seeds each) against the linearised hydrodynamics with the ideal and the jump thermal wall; the clusters past the linear stage",
            suites: &[Suite::Full],
            family: CANDIDATE,
            cases: FULL_CASES,
            run_rates: RUN_RATES,
            late_stage: true,
            expected_seconds: 900.0,
        }),
        Box::new(Quench {
            name: "md_quench_long",
            description: "The quench of md_quench_full at R_int = 345 (N ≈ 24 300, 48 seeds): the trend of γ_MD/γ_hydro towards the hydrodynamic limit at fixed Λ'; the clusters past the linear stage",
            suites: &[Suite::Long],
            family: CANDIDATE,
            cases: LONG_CASES,
            run_rates: RUN_RATES,
            late_stage: true,
            expected_seconds: 2400.0,
        }),
        Box::new(Quench {
            name: "md_quench_hydrodynamic_long",
            description: "The quench at a state whose bulk is hydrodynamic (Ω = 1.25, f = 0.0391, Λ' = 3 × 10⁴, R_int = 1040, N ≈ 86 000, 16 seeds, 2/γ_max each): γ_MD(k), k = 1 … 8, against the linearised hydrodynamics with the ideal and the jump thermal wall, at Kn ≤ 0.1 outside the wall layer",
            suites: &[Suite::Long],
            family: HYDRODYNAMIC,
            cases: HYDRODYNAMIC_CASES,
            run_rates: RUN_RATES_HYDRODYNAMIC,
            late_stage: false,
            expected_seconds: 6000.0,
        }),
    ]
}

/// The quench of `family` at the R_int of `cases`; with `late_stage`
/// the largest also runs past the linear stage.
struct Quench {
    name: &'static str,
    description: &'static str,
    suites: &'static [Suite],
    family: StateFamily,
    cases: &'static [(f64, u64, u64)],
    /// Run length of each seed, in 1/γ_max.
    run_rates: f64,
    late_stage: bool,
    expected_seconds: f64,
}

/// One case: the mapped state, the hydro rates and the MD series.
struct Case {
    omega: f64,
    r_int: f64,
    mu: f64,
    n: usize,
    f_mapped: f64,
    seeds: u64,
    seed0: u64,
    gamma_ideal: Vec<f64>,
    gamma_jump: Vec<f64>,
    kn: Knudsen,
    /// The prepared start of every seed (the jump model's state; it does
    /// not depend on the seed, so it is solved once).
    start: Start,
}

/// Knudsen numbers ℓ/L of the base state (paper model): at the thermal
/// wall, and the largest outside the wall layer; L = min(n/|n'|, T/|T'|).
#[derive(Debug, Clone, Copy)]
struct Knudsen {
    wall: f64,
    wall_mean_free_path: f64,
    bulk_max: f64,
    bulk_max_at: f64,
    /// Share of the annulus width (in r) where Kn ≤ [`KN_BULK_MAX`].
    hydrodynamic_share: f64,
}

/// The fitted rates of one case.
struct Measured {
    gamma: Vec<Option<(f64, f64)>>,
    window: Vec<Option<(f64, f64)>>,
    times: Vec<f64>,
    mean: Vec<Vec<f64>>,
    seconds: f64,
}

impl Scene for Quench {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.name,
            self.description,
            self.suites,
            Family::Md,
            self.expected_seconds,
        )
        .seeded(self.cases[0].2)
        .with_parameters(serde_json::json!({ "omega": self.family.omega, "f": self.family.f, "lambda_mapped": self.family.lambda, "kmax": KMAX,
            "cases_r_int_seeds_seed0": self.cases, "start": "annular (jump model)", "warmup_cpp": WARMUP_CPP,
            "run_rates": self.run_rates, "sample_rates": SAMPLE_RATES, "window_start_rates": WINDOW_START_RATES,
            "a_nonlinear": A_NONLINEAR, "window_min": WINDOW_MIN, "late_rates": LATE_RATES, "snapshot_rates": SNAPSHOT_RATES,
            "kn_bulk_max": KN_BULK_MAX, "wall_layer_paths": WALL_LAYER_PATHS, "rate_systematic": RATE_SYSTEMATIC,
            "mapping": "centre-accessible R' = R_int + 1/2, Omega' = (R_ext - 1/2)/R', mu = 1 - 3 Lambda'/(2 pi R'^2)" }))
    }

    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let mut dispersion_series = Vec::new();
        // cases in the dispersion figure so far (each gets its own colour)
        let mut drawn = 0;
        let mut last = None;
        for &(r_int, seeds, seed0) in self.cases {
            let case = match hydro_case(self.family, r_int, seeds, seed0, ctx.perturbation) {
                Ok(c) => c,
                Err(e) => {
                    out.checks.push(Check::error(
                        format!("R_int = {r_int}: hydro rates"),
                        &e,
                        Rule::Exact,
                    ));
                    continue;
                }
            };
            kn_check(&mut out, &case);
            match measure(&case, self.run_rates, ctx.perturbation) {
                Ok(m) => {
                    rate_checks(&mut out, &case, &m);
                    out.golden.push(dispersion_table(&case, &m));
                    growth_plot(&mut out, &case, &m);
                    dispersion_series.extend(dispersion_plot_series(&case, &m, drawn));
                    drawn += 1;
                    last = Some(case);
                }
                Err(e) => out.checks.push(Check::error(
                    format!("R_int = {r_int}: MD quench runs"),
                    &e,
                    Rule::Exact,
                )),
            }
        }
        out.plots.push(Plot {
            name: "dispersion".into(),
            title: format!(
                "Growth rate γ(k) after the quench, Ω = {}, f = {}, Λ' = {}: MD (seed-mean fit, jackknife errors; points with σ > γ_max left out) vs linearised hydrodynamics",
                self.family.omega, self.family.f, self.family.lambda_text
            ),
            x_label: "azimuthal wavenumber k [1]".into(),
            y_label: "γ/γ_max [1] (γ_max: hydro, ideal wall, same R_int)".into(),
            log_x: false,
            log_y: false,
            series: dispersion_series,
        });
        if let Some(case) = last.filter(|_| self.late_stage)
            && let Err(e) = late_stage(&mut out, &case, ctx.perturbation)
        {
            out.checks.push(Check::error(
                "past the linear stage: long run",
                &e,
                Rule::Exact,
            ));
        }
        out
    }
}

/// The mapped state of a case, its hydro rates for both wall models and
/// its Knudsen numbers.
fn hydro_case(
    family: StateFamily,
    r_int: f64,
    seeds: u64,
    seed0: u64,
    perturbation: Perturbation,
) -> Result<Case, String> {
    let StateFamily {
        omega, f, lambda, ..
    } = family;
    let mu = mu_of(lambda, r_int + 0.5);
    let n = crate::md::config::n_from_f(f, r_int, omega).map_err(|e| e.to_string())?;
    let map = centre_accessible(r_int, omega, mu, n);
    let p = HydroParams::new(map.omega, map.lambda, WallSetting::Main)
        .map_err(|e| e.to_string())?
        .with_perturbation(perturbation);
    let state = annular::solve_from_f(&p, map.f, STATE_RTOL).map_err(|e| e.to_string())?;
    let rates = |bc: WallBc| -> Result<Vec<f64>, String> {
        let prob = GrowthProblem::new(&state, map.r_unit)
            .map_err(|e| e.to_string())?
            .with_wall_bc(bc);
        Ok(dispersion(&prob, KMAX as u32)
            .map_err(|e| e.to_string())?
            .iter()
            .map(|s| s.gamma())
            .collect())
    };
    let cfg = main_setting_config(r_int, omega, n, mu, seed0, perturbation)?;
    let jump = HydroModel {
        wall_bc: WallBc::Jump,
        ..HydroModel::PAPER
    };
    let start = Start::Radial(annular_start(&cfg, jump).map_err(|e| e.to_string())?);
    Ok(Case {
        omega,
        r_int,
        mu,
        n,
        f_mapped: map.f,
        seeds,
        seed0,
        gamma_ideal: rates(WallBc::Ideal)?,
        gamma_jump: rates(WallBc::Jump)?,
        kn: knudsen(&state, &p, map.r_unit),
        start,
    })
}

/// [`Knudsen`] of the base state on 400 radii (R' = `r_unit` d).
fn knudsen(state: &annular::AnnularState, p: &HydroParams, r_unit: f64) -> Knudsen {
    let closure = HydroModel::PAPER.closure(p);
    let c = closure.as_dyn();
    let tau = |z: f64| z / (1.0 + 2.0 * c.g(z));
    let om = p.omega();
    let at = |r: f64| {
        let (z, dz) = (state.z(r), state.dz(r));
        let h = 1e-6 * z;
        let dtau = (tau(z + h) - tau(z - h)) / (2.0 * h);
        let l_n = z / dz.abs();
        let l_t = tau(z) / (dtau * dz).abs();
        let ell = model::mean_free_path(c, z);
        (ell, ell / (l_n.min(l_t) * r_unit))
    };
    let (ell_wall, kn_wall) = at(1.0);
    let layer = 1.0 + WALL_LAYER_PATHS * ell_wall / r_unit;
    let (mut bulk_max, mut bulk_max_at) = (0.0, layer);
    let mut hydrodynamic = 0usize;
    const POINTS: usize = 400;
    for i in 0..=POINTS {
        let r = 1.0 + (om - 1.0) * i as f64 / POINTS as f64;
        let kn = at(r).1;
        if kn <= KN_BULK_MAX {
            hydrodynamic += 1;
        }
        if r >= layer && kn > bulk_max {
            bulk_max = kn;
            bulk_max_at = r;
        }
    }
    Knudsen {
        wall: kn_wall,
        wall_mean_free_path: ell_wall,
        bulk_max,
        bulk_max_at,
        hydrodynamic_share: hydrodynamic as f64 / (POINTS + 1) as f64,
    }
}

/// The state is hydrodynamic outside the wall layer (issue 23's criterion).
fn kn_check(out: &mut SceneOutput, c: &Case) {
    let k = c.kn;
    out.checks.push(Check::statement(
        format!("R_int = {}: the bulk is hydrodynamic (Kn ≤ {KN_BULK_MAX} beyond {WALL_LAYER_PATHS} wall mean free paths)", c.r_int),
        k.bulk_max <= KN_BULK_MAX,
        format!(
            "max Kn = ℓ/min(n/|n'|, T/|T'|) = {:.4} at r/R' = {:.4}; at the thermal wall Kn = {:.4}, ℓ = {:.2} d (the jump condition treats that layer); Kn ≤ {KN_BULK_MAX} on {:.0} % of the width",
            k.bulk_max, k.bulk_max_at, k.wall, k.wall_mean_free_path, 100.0 * k.hydrodynamic_share
        ),
        Source::Engine("hydrostatic state (paper model), Enskog mean free path".into()),
    ));
    out.golden.push(GoldenItem::Scalar {
        name: format!("R_int = {}: Kn bulk max", c.r_int),
        value: Value::exact(k.bulk_max),
        rule: GoldenRule::Deterministic { rtol: KN_RTOL },
    });
}

/// The largest hydro rate of a case (ideal wall).
fn gamma_max(c: &Case) -> f64 {
    c.gamma_ideal.iter().copied().fold(0.0, f64::max)
}

/// The engine configuration of the quench annulus (main setting, T_w = 1,
/// elastic outer wall) before its start is set: the one the start is
/// prepared for and every seed runs in.
fn main_setting_config(
    r_int: f64,
    omega: f64,
    n: usize,
    mu: f64,
    seed: u64,
    perturbation: Perturbation,
) -> Result<MdConfig, String> {
    Ok(
        MdConfig::new(Domain::main_setting(r_int, omega, 1.0, None), n, mu, seed)
            .map_err(|e| e.to_string())?
            .with_perturbation(perturbation),
    )
}

/// The engine configuration of one seed of a case, from the prepared start.
fn quench_config(c: &Case, seed: u64, perturbation: Perturbation) -> Result<MdConfig, String> {
    main_setting_config(c.r_int, c.omega, c.n, c.mu, seed, perturbation)?
        .with_start(c.start.clone())
        .map_err(|e| e.to_string())
}

/// The seeds' A_k²/a₀² series, their mean, and the fitted rates with
/// jackknife errors over seeds.
fn measure(c: &Case, run_rates: f64, perturbation: Perturbation) -> Result<Measured, String> {
    use rayon::prelude::*;
    let g = gamma_max(c);
    if g <= 0.0 {
        return Err("no growing mode in the hydro dispersion".into());
    }
    let dt = SAMPLE_RATES / g;
    let t0 = std::time::Instant::now();
    let runs: Vec<Result<ModeObserver, String>> = (0..c.seeds)
        .into_par_iter()
        .map(|i| {
            let cfg = quench_config(c, c.seed0 + i, perturbation)?;
            let mut obs = ModeObserver::new(KMAX);
            md_common::run_timed(&cfg, WARMUP_CPP, dt, run_rates / g, &mut [&mut obs])?;
            Ok(obs)
        })
        .collect();
    let runs: Vec<ModeObserver> = runs.into_iter().collect::<Result<_, _>>()?;
    let seconds = t0.elapsed().as_secs_f64();
    let len = runs.iter().map(|o| o.times().len()).min().unwrap_or(0);
    // power[seed][k-1][sample] = A_k²/a₀², cut to the shortest run
    let power: Vec<Vec<Vec<f64>>> = runs
        .iter()
        .map(|o| -> Result<Vec<Vec<f64>>, String> {
            let mut a_sq = o.finish().map_err(|e| e.to_string())?.a_sq;
            a_sq.iter_mut().for_each(|series| series.truncate(len));
            Ok(a_sq)
        })
        .collect::<Result<_, _>>()?;
    let mean = |skip: Option<usize>| -> Vec<Vec<f64>> {
        (0..KMAX)
            .map(|k| {
                (0..len)
                    .map(|s| {
                        let (sum, cnt) = power
                            .iter()
                            .enumerate()
                            .filter(|(i, _)| Some(*i) != skip)
                            .fold((0.0, 0.0), |(a, n), (_, p)| (a + p[k][s], n + 1.0));
                        sum / cnt
                    })
                    .collect()
            })
            .collect()
    };
    let all = mean(None);
    let times: Vec<f64> = (0..len).map(|s| s as f64 * dt).collect();
    let start = (WINDOW_START_RATES / SAMPLE_RATES).round() as usize;
    let windows: Vec<Option<(usize, usize)>> = all
        .iter()
        .map(|m| {
            let end = m.iter().position(|&x| x >= A_NONLINEAR).unwrap_or(len);
            (end >= start + WINDOW_MIN).then_some((start, end))
        })
        .collect();
    let rate = |m: &[f64], w: (usize, usize)| -> Option<f64> {
        fit(&times[w.0..w.1], &m[w.0..w.1], FIT_SPAN_RATES * g).map(|f| f.gamma)
    };
    let loo: Vec<Vec<Vec<f64>>> = (0..runs.len()).map(|i| mean(Some(i))).collect();
    let gamma = (0..KMAX)
        .map(|k| {
            let w = windows[k]?;
            let full = rate(&all[k], w)?;
            let jk: Option<Vec<f64>> = loo.iter().map(|m| rate(&m[k], w)).collect();
            let jk = jk?;
            let nj = jk.len() as f64;
            let jm = jk.iter().sum::<f64>() / nj;
            let var = (nj - 1.0) / nj * jk.iter().map(|x| (x - jm) * (x - jm)).sum::<f64>();
            Some((full, var.sqrt()))
        })
        .collect();
    Ok(Measured {
        gamma,
        window: windows
            .iter()
            .map(|w| w.map(|(a, b)| (times[a], times[b - 1])))
            .collect(),
        times,
        mean: all,
        seconds,
    })
}

/// Sign per mode, the fastest mode, and the rate against both wall models.
fn rate_checks(out: &mut SceneOutput, c: &Case, m: &Measured) {
    let label = format!("R_int = {} (N = {}, μ = {:.6})", c.r_int, c.n, c.mu);
    let src = || Source::Engine("linearised hydrodynamics (growth operator)".into());
    for k in 1..=KMAX {
        let (gi, gj) = (c.gamma_ideal[k - 1], c.gamma_jump[k - 1]);
        let Some((g, e)) = m.gamma[k - 1] else {
            out.checks.push(Check::statement(
                format!("{label}: k = {k} has a linear window"),
                false,
                format!("the mean ⟨A_{k}²⟩/a₀² reaches {A_NONLINEAR} before {WINDOW_MIN} samples past the window start, or the fit failed"),
                src(),
            ));
            continue;
        };
        let unstable = gi > 0.0 && gj > 0.0;
        let holds = if unstable { g > 2.0 * e } else { g < 2.0 * e };
        out.checks.push(Check::statement(
            format!(
                "{label}: k = {k} {} in MD as in hydrodynamics",
                if unstable { "grows" } else { "does not grow" }
            ),
            holds,
            format!(
                "γ_MD = {g:.4e} ± {e:.1e} (2σ rule); hydro γ = {gi:.4e} (ideal), {gj:.4e} (jump)"
            ),
            src(),
        ));
        if unstable {
            for (model, gh) in [("ideal", gi), ("jump", gj)] {
                out.checks.push(Check::compare(
                    format!("{label}: γ_MD(k = {k}) vs hydro, {model} thermal wall"),
                    Value::new(g, e),
                    Reference {
                        value: Value::exact(gh),
                        source: src(),
                    },
                    Rule::Truncation {
                        bound: RATE_SYSTEMATIC * gh.abs(),
                        reason: format!("{RATE_SYSTEMATIC} relative: first order in the bulk Kn ≤ {KN_BULK_MAX}, doubled for the wall layer"),
                    },
                ));
            }
        }
    }
    fastest_check(out, c, m, &label);
}

/// The fastest-growing k: MD's (largest γ_MD) against hydro's, and whether
/// hydro's fastest is within 2 combined σ of the MD maximum.
fn fastest_check(out: &mut SceneOutput, c: &Case, m: &Measured, label: &str) {
    let argmax = |v: &[f64]| {
        (0..v.len())
            .max_by(|&a, &b| v[a].total_cmp(&v[b]))
            .map_or(0, |i| i + 1)
    };
    let (ki, kj) = (argmax(&c.gamma_ideal), argmax(&c.gamma_jump));
    let md: Vec<f64> = m
        .gamma
        .iter()
        .map(|g| g.map_or(f64::NEG_INFINITY, |x| x.0))
        .collect();
    let kmd = argmax(&md);
    let (Some((gm, em)), Some((gh, eh))) = (m.gamma[kmd - 1], m.gamma[kj - 1]) else {
        return;
    };
    let gap = gm - gh;
    let sigma = (em * em + eh * eh).sqrt();
    out.checks.push(Check::statement(
        format!("{label}: the fastest-growing k of MD is hydro's"),
        kmd == kj || gap <= 2.0 * sigma,
        format!("MD fastest k = {kmd} (γ = {gm:.4e} ± {em:.1e}); hydro fastest k = {ki} (ideal), {kj} (jump), MD γ there {gh:.4e} ± {eh:.1e}: {:.2} σ below the MD maximum", if sigma > 0.0 { gap / sigma } else { 0.0 }),
        Source::Engine("linearised hydrodynamics (growth operator)".into()),
    ));
    out.notes.push(format!(
        "{label}: f' = {:.6}; fastest k: MD {kmd}, hydro {ki} (ideal) / {kj} (jump); Kn at the thermal wall {:.3} (ℓ = {:.1} d), bulk max {:.3}; {} seeds × {:.0} time units in <sub>{:.0} s</sub>",
        c.f_mapped,
        c.kn.wall,
        c.kn.wall_mean_free_path,
        c.kn.bulk_max,
        c.seeds,
        m.times.last().copied().unwrap_or(0.0),
        m.seconds
    ));
}

/// The golden dispersion table of a case.
fn dispersion_table(c: &Case, m: &Measured) -> GoldenItem {
    let det = GoldenRule::Deterministic {
        rtol: CONVERGED_REL,
    };
    let pick = |f: fn(&(f64, f64)) -> f64| -> Vec<f64> {
        m.gamma
            .iter()
            .map(|g| g.as_ref().map_or(f64::NAN, f))
            .collect()
    };
    let win = |f: fn(&(f64, f64)) -> f64| -> Vec<f64> {
        m.window
            .iter()
            .map(|w| w.as_ref().map_or(f64::NAN, f))
            .collect()
    };
    let mut columns = vec![
        Column::plain(
            "k [1]",
            (1..=KMAX).map(|k| k as f64).collect(),
            GoldenRule::RecordOnly,
        ),
        Column::plain(
            "gamma_hydro_ideal [sqrt(T_0/m)/d]",
            c.gamma_ideal.clone(),
            det,
        ),
        Column::plain(
            "gamma_hydro_jump [sqrt(T_0/m)/d]",
            c.gamma_jump.clone(),
            det,
        ),
    ];
    Column::push_with_errors(
        &mut columns,
        "gamma_md [sqrt(T_0/m)/d]",
        pick(|g| g.0),
        pick(|g| g.1),
    );
    columns.extend([
        Column::plain(
            "window_from [d sqrt(m/T_0)]",
            win(|w| w.0),
            GoldenRule::RecordOnly,
        ),
        Column::plain(
            "window_to [d sqrt(m/T_0)]",
            win(|w| w.1),
            GoldenRule::RecordOnly,
        ),
    ]);
    GoldenItem::Table {
        name: format!("dispersion_r{}", c.r_int),
        columns,
    }
}

/// ⟨A_k²⟩/a₀²(t) of a case with the fitted curves over their windows.
fn growth_plot(out: &mut SceneOutput, c: &Case, m: &Measured) {
    let mut series = Vec::new();
    for k in 1..=KMAX {
        series.push(Series {
            label: format!("k = {k}"),
            x: m.times.clone(),
            y: m.mean[k - 1].clone(),
            err: None,
            points: false,
            colour: None,
        });
    }
    out.plots.push(Plot {
        name: format!("growth_r{}", c.r_int),
        title: format!(
            "Seed-mean ⟨A_k²⟩/a₀² after the quench, R_int = {}, N = {}, {} seeds (4/N = {:.2e}; linear window ends at {A_NONLINEAR})",
            c.r_int,
            c.n,
            c.seeds,
            4.0 / c.n as f64
        ),
        x_label: "t after the warm-up [d (m/T_w)^½]".into(),
        y_label: "⟨A_k²⟩/a₀² [1]".into(),
        log_x: false,
        log_y: true,
        series,
    });
}

/// The dispersion plot's series of a case, in units of its γ_max (hydro,
/// ideal wall) so that the sizes compare: MD points (those with an error
/// below γ_max; all are in the golden table), both hydro curves, all three
/// in palette colour `colour` (one per case).
fn dispersion_plot_series(c: &Case, m: &Measured, colour: usize) -> Vec<Series> {
    let g = gamma_max(c);
    let ks: Vec<f64> = (1..=KMAX).map(|k| k as f64).collect();
    let (x, y, e) = dispersion_points(&ks, &m.gamma, g);
    let scaled = |v: &[f64]| v.iter().map(|x| x / g).collect();
    vec![
        Series {
            label: format!("MD, R_int = {}", c.r_int),
            x,
            y,
            err: Some(e),
            points: true,
            colour: Some(colour),
        },
        Series {
            label: format!("hydro ideal wall, R_int = {}", c.r_int),
            x: ks.clone(),
            y: scaled(&c.gamma_ideal),
            err: None,
            points: false,
            colour: Some(colour),
        },
        Series {
            label: format!("hydro jump, R_int = {}", c.r_int),
            x: ks,
            y: scaled(&c.gamma_jump),
            err: None,
            points: false,
            colour: Some(colour),
        },
    ]
}

/// The MD points of a dispersion figure in units of γ_max = `g`: k, γ/g
/// and σ/g of each mode `ks[i]` whose rate `rates[i]` (γ, σ) exists with
/// σ < g (a larger error bar would dwarf the figure; every rate is in the
/// golden table). Shared by the scene's figure and `validate figures`.
pub(crate) fn dispersion_points(
    ks: &[f64],
    rates: &[Option<(f64, f64)>],
    g: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut x, mut y, mut e) = (Vec::new(), Vec::new(), Vec::new());
    for (&k, rate) in ks.iter().zip(rates) {
        if let Some((v, s)) = rate
            && *s < g
        {
            x.push(k);
            y.push(v / g);
            e.push(s / g);
        }
    }
    (x, y, e)
}

/// Copies the positions at the first sample at or after each target time
/// (measured from the first sample).
struct PositionsAt {
    targets: Vec<f64>,
    first: Option<f64>,
    frames: Vec<(f64, Vec<[f64; 2]>)>,
}

impl Observer for PositionsAt {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        let t = view.time - *self.first.get_or_insert(view.time);
        if let Some(&next) = self.targets.get(self.frames.len())
            && t >= next - 1e-9 * next.abs().max(1.0)
        {
            self.frames.push((t, view.positions.to_vec()));
        }
    }
}

/// Past the linear stage: one long run of `c`'s first seed; the dominant k
/// of the angular spectrum against time (plot, and when it reaches 1) and
/// snapshots at [`SNAPSHOT_RATES`] in one figure.
fn late_stage(out: &mut SceneOutput, c: &Case, perturbation: Perturbation) -> Result<(), String> {
    let g = gamma_max(c);
    let dt = SAMPLE_RATES / g;
    let cfg = quench_config(c, c.seed0, perturbation)?;
    let mut modes = ModeObserver::new(KMAX);
    let mut frames = PositionsAt {
        targets: SNAPSHOT_RATES.iter().map(|r| r / g).collect(),
        first: None,
        frames: Vec::new(),
    };
    md_common::run_timed(
        &cfg,
        WARMUP_CPP,
        dt,
        LATE_RATES / g + 0.5 * dt,
        &mut [&mut modes, &mut frames],
    )?;
    let a_sq = modes.finish().map_err(|e| e.to_string())?.a_sq;
    let dominant: Vec<f64> = (0..modes.times().len())
        .map(|s| {
            (1..=KMAX)
                .max_by(|&a, &b| a_sq[a - 1][s].total_cmp(&a_sq[b - 1][s]))
                .unwrap_or(1) as f64
        })
        .collect();
    let t0 = modes.times().first().copied().unwrap_or(0.0);
    let times: Vec<f64> = modes.times().iter().map(|t| t - t0).collect();
    // k = 1 reached: the first sample from which the dominant k stays 1.
    let settled = (0..dominant.len())
        .rev()
        .take_while(|&s| dominant[s] == 1.0)
        .last();
    out.notes.push(match settled {
        Some(s) if s + 1 < dominant.len() || s == 0 => format!(
            "past the linear stage (R_int = {}, seed {}): the dominant k is 1 from t = {:.0} (γ_max t = {:.1}) to the end of the run, γ_max t = {LATE_RATES}",
            c.r_int,
            c.seed0,
            times[s],
            times[s] * g
        ),
        _ => format!(
            "past the linear stage (R_int = {}, seed {}): the dominant k at the end of the run (γ_max t = {LATE_RATES}) is {}; k = 1 not reached",
            c.r_int,
            c.seed0,
            dominant.last().copied().unwrap_or(f64::NAN)
        ),
    });
    out.plots.push(Plot {
        name: "dominant_k".into(),
        title: format!(
            "Clusters past the linear stage: dominant k of the angular spectrum, R_int = {}, seed {}",
            c.r_int, c.seed0
        ),
        x_label: "γ_max t [1] (hydro γ_max, ideal wall)".into(),
        y_label: "dominant k (argmax A_k²) [1]".into(),
        log_x: false,
        log_y: false,
        series: vec![Series {
            label: "MD, one seed".into(),
            x: times.iter().map(|t| t * g).collect(),
            y: dominant,
            err: None,
            points: true,
            colour: None,
        }],
    });
    let r_ext = c.r_int * c.omega;
    let panels: Result<Vec<String>, String> = frames
        .frames
        .iter()
        .map(|(t, pos)| {
            crate::plot::disk_picture::disk_picture_svg(
                pos,
                1.0,
                c.r_int,
                r_ext,
                Some(WallSetting::Main),
                &format!("γ_max t = {:.1}", t * g),
            )
            .map_err(|e| e.to_string())
        })
        .collect();
    out.artifacts.push(Artifact {
        name: "snapshots".into(),
        title: format!(
            "Snapshots after the quench, R_int = {}, N = {}, seed {} (thermal wall red; disks to scale)",
            c.r_int, c.n, c.seed0
        ),
        kind: ArtifactKind::Svg,
        content: crate::plot::disk_picture::panel_grid_svg(&panels?, 3),
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small quench annulus of the candidate family (R_int = 100,
    /// N ≈ 2000, μ ≈ 0.53): cheap enough for a unit test, same code path
    /// (μ > 0 needs R_int ≳ 69 at Λ' = 10⁴).
    fn small_case(seeds: u64) -> Case {
        hydro_case(CANDIDATE, 100.0, seeds, 7, Perturbation::None).expect("hydro case")
    }

    #[test]
    fn hydro_case_maps_the_state_and_has_a_growing_mode() {
        let c = small_case(2);
        // μ = 1 − 3Λ'/(2π R'²) at the centre-accessible radius
        // R' = R_int + 1/2, Λ' = 10⁴; N from f
        let r = 100.5f64;
        assert_eq!(c.mu, 1.0 - 3.0 * 1e4 / (2.0 * std::f64::consts::PI * r * r));
        assert_eq!(
            c.n,
            crate::md::config::n_from_f(CANDIDATE.f, 100.0, CANDIDATE.omega).unwrap()
        );
        assert!(c.f_mapped > 0.0 && c.f_mapped < 1.0, "f' = {}", c.f_mapped);
        assert_eq!(c.gamma_ideal.len(), KMAX);
        assert_eq!(c.gamma_jump.len(), KMAX);
        assert!(
            gamma_max(&c) > 0.0,
            "the scene's premise: a growing mode ({:?})",
            c.gamma_ideal
        );
        assert!(c.kn.wall.is_finite() && c.kn.wall > 0.0);
        assert!(c.kn.bulk_max.is_finite() && c.kn.bulk_max > 0.0);
        assert!((0.0..=1.0).contains(&c.kn.hydrodynamic_share));
        // the prepared start places the case's N disks in its annulus
        let cfg = quench_config(&c, 7, Perturbation::None).expect("config");
        assert_eq!(cfg.n(), c.n);
        assert!(matches!(c.start, Start::Radial(_)));
    }

    #[test]
    fn measure_gives_windows_rates_and_jackknife_errors() {
        let c = small_case(3);
        let g = gamma_max(&c);
        let m = measure(&c, RUN_RATES, Perturbation::None).expect("runs");
        assert_eq!(m.gamma.len(), KMAX);
        assert_eq!(m.window.len(), KMAX);
        assert_eq!(m.mean.len(), KMAX);
        assert!(m.mean.iter().all(|s| s.len() == m.times.len()));
        // samples every SAMPLE_RATES/γ_max from 0 to about RUN_RATES/γ_max
        let dt = SAMPLE_RATES / g;
        assert!(m.times.iter().enumerate().all(|(s, &t)| t == s as f64 * dt));
        assert!(*m.times.last().unwrap() >= 0.9 * RUN_RATES / g);
        // seed-mean mode powers are positive and finite
        assert!(m.mean.iter().flatten().all(|&a| a.is_finite() && a > 0.0));
        let fitted: Vec<_> = m.gamma.iter().flatten().collect();
        assert!(!fitted.is_empty(), "no mode was fitted: {:?}", m.gamma);
        for (k, (gamma, window)) in m.gamma.iter().zip(&m.window).enumerate() {
            let Some((rate, err)) = gamma else { continue };
            let (t0, t1) = window.expect("a fitted mode has a window");
            assert!(
                rate.is_finite() && err.is_finite() && *err >= 0.0,
                "k = {}",
                k + 1
            );
            // the window starts once the start's decaying modes are gone
            // and holds at least WINDOW_MIN samples
            let start = (WINDOW_START_RATES / SAMPLE_RATES).round() * dt;
            assert_eq!(t0, start, "k = {}", k + 1);
            assert!(t1 - t0 >= (WINDOW_MIN - 1) as f64 * dt * (1.0 - 1e-12));
        }
        // one seed fewer changes the jackknife: the runs differ by seed
        let m2 = measure(&small_case(2), RUN_RATES, Perturbation::None).expect("runs");
        assert_ne!(m.mean, m2.mean);
    }
}
