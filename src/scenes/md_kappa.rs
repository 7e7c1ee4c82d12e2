//! The heat conductivity of elastic hard disks measured between two
//! thermal walls, against Enskog (issue 21, item 2): the independent,
//! elastic measurement beside the in-situ κ of the driven runs.
//!
//! Annulus R_int = W, Ω = 2 (width W), inner thermal wall at
//! T_hot = 1.05, outer at T_cold = 0.95 (ΔT/T = 10 %), μ = 1, so the
//! steady state carries a constant power Q through every circle and no
//! energy is lost. Per run:
//! ```text
//! Q        = Q_direct averaged over every edge per interval (kinetic + collisional transfer)
//! I(r_k)   = ∫_{r_0}^{r_k} dr / (2π r κ_E(n(r), T(r)))   (trapezoid on the bin centres)
//! T(r_k)   = A + B I(r_k)                                 (weighted fit over the bulk bins)
//! c        = κ_MD/κ_E = −Q/B
//! ```
//! with n, T the measured profiles, κ_E the Enskog (first-Sonine)
//! conductivity of [`crate::hydro::growth::transport::conductivity`] at
//! the local n, T, and the *bulk* the bins more than
//! [`BULK_MEAN_FREE_PATHS`] Enskog mean free paths from both walls (outside
//! the Knudsen layers and the contact layering). Fourier's law with a
//! conductivity proportional to κ_E holds when the fit's χ² is acceptable;
//! c is then the measured correction, constant over the bulk by
//! construction. With μ = 1 the power Q is the same through every circle,
//! Knudsen layers included, so Q is the mean over all edges of each
//! sampling interval's power, with the block error of that series
//! ([`crate::md::observables::transport::TransportResult::q_direct_mean`]),
//! combined with σ_B.
//!
//! Widths: W = max(30, 10 ℓ_E(ν)) and 2W, at each mean area fraction ν.
//! In 2-D the long-time tails make κ grow as ln L (Ernst, Hauge & van
//! Leeuwen, PRL 25, 1254 (1970)); the two widths show whether that is
//! visible at this precision.
//!
//! References: D. Risso & P. Cordero, J. Stat. Phys. 82, 1453 (1996)
//! (two-wall NEMD of hard disks, N = 100–8000: the profiles agree with the
//! continuum theory, κ differs from Enskog's systematically, the
//! difference decreasing with density); D. M. Gass, J. Chem. Phys. 54,
//! 1898 (1971) (Enskog theory of the rigid-disk fluid).
use super::md_common;
use crate::compare::{bin_values, weighted_line};
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::constitutive::Henderson;
use crate::hydro::growth::transport::{conductivity, g_tilde_n};
use crate::md::observables::{ObservableKind, PlanSpec};
use crate::md::{Domain, MdConfig, WallKind};
use crate::perturb::Perturbation;
use crate::units::N_CLOSE;
use statrs::distribution::{ChiSquared, ContinuousCDF};
use std::f64::consts::{PI, TAU};

/// Hot (inner) wall temperature.
pub const T_HOT: f64 = 1.05;
/// Cold (outer) wall temperature.
pub const T_COLD: f64 = 0.95;
/// Mean area fractions ν of the runs.
pub const NUS: [f64; 6] = [0.02, 0.05, 0.1, 0.2, 0.3, 0.45];
/// A bin is bulk when its centre is this many Enskog mean free paths from both walls.
pub const BULK_MEAN_FREE_PATHS: f64 = 3.0;
/// The narrow width is at least this many mean free paths…
const WIDTH_PATHS: f64 = 10.0;
/// …and at least this many diameters (the contact layering decays).
const WIDTH_MIN: f64 = 30.0;
/// Bins across the narrow width (twice as many across the wide one: same bin width).
const BINS: usize = 24;
/// Disk–disk collisions per run at ν ≥ [`NU_FULL_BUDGET`] (≈ 20–30 s on
/// one core); below it the budget falls as ν/[`NU_FULL_BUDGET`] (a dilute
/// gas costs ≈ 20× more per collision: cell crossings and wall events).
const COLLISIONS: f64 = 3.0e7;
/// The area fraction from which a run gets the full [`COLLISIONS`].
const NU_FULL_BUDGET: f64 = 0.1;
/// Warm-up (the 10 % temperature difference relaxes diffusively).
const WARMUP_CPP: f64 = 500.0;
/// Sampling interval.
const SAMPLE_EVERY_CPP: f64 = 10.0;
/// Seed of the scene (run i: `replica_seed(SEED, i)`).
const SEED: u64 = 2601;

/// The Enskog mean free path ℓ = 1/(2√2 n χ) at area fraction ν.
fn mean_free_path(nu: f64) -> f64 {
    let n = 4.0 * nu / PI;
    let chi = g_tilde_n(&Henderson::PAPER, n) / nu;
    1.0 / (2.0 * 2f64.sqrt() * n * chi)
}

/// One run: mean ν, width W (= R_int, Ω = 2), bins.
#[derive(Debug, Clone, Copy, serde::Serialize)]
struct Case {
    nu: f64,
    width: f64,
    bins: usize,
    wide: bool,
}

fn cases() -> Vec<Case> {
    NUS.iter()
        .flat_map(|&nu| {
            let w = (WIDTH_PATHS * mean_free_path(nu)).max(WIDTH_MIN).round();
            [(w, BINS, false), (2.0 * w, 2 * BINS, true)].map(|(width, bins, wide)| Case {
                nu,
                width,
                bins,
                wide,
            })
        })
        .collect()
}

/// What one run gives.
#[derive(Debug, Clone)]
struct Measured {
    case: Case,
    n: usize,
    /// κ_MD/κ_E and its error.
    ratio: (f64, f64),
    /// Q (power through a circle) and its error.
    q: (f64, f64),
    /// χ² and dof of the Fourier fit.
    chi2: (f64, usize),
    /// Largest |Q_j − Q|/σ_j over the bulk edges (Q constant in r).
    q_spread: f64,
    /// Mean local ν over the bulk bins.
    nu_bulk: f64,
    collisions: u64,
    seconds: f64,
}

fn config(c: &Case, seed: u64, perturbation: Perturbation) -> Result<MdConfig, String> {
    let omega = 2.0;
    let n =
        crate::md::config::n_from_nu_annulus(c.nu, c.width, omega).map_err(|e| e.to_string())?;
    let domain = Domain::Annulus {
        r_int: c.width,
        omega,
        inner: WallKind::Thermal { temperature: T_HOT },
        outer: WallKind::Thermal {
            temperature: T_COLD,
        },
    };
    Ok(MdConfig::new(domain, n, 1.0, seed)
        .map_err(|e| e.to_string())?
        .with_perturbation(perturbation))
}

fn measure(c: &Case, seed: u64, perturbation: Perturbation) -> Result<Measured, String> {
    let cfg = config(c, seed, perturbation)?;
    let n = cfg.n();
    let spec = PlanSpec {
        warmup_cpp: WARMUP_CPP,
        cpp: (COLLISIONS * (c.nu / NU_FULL_BUDGET).min(1.0) / n as f64).round(),
        sample_every_cpp: SAMPLE_EVERY_CPP,
        observe: [
            ObservableKind::Profile,
            ObservableKind::Temperature,
            ObservableKind::Transport,
        ]
        .into_iter()
        .collect(),
        bins: c.bins,
        ..PlanSpec::default()
    };
    let run = md_common::run(&cfg, &spec)?;
    let (dens, temp) =
        crate::compare::density_and_temperature(&run.obs).map_err(|e| e.to_string())?;
    let missing = |what: &str| format!("the run has no {what}");
    let tr = run
        .obs
        .transport
        .as_ref()
        .ok_or_else(|| missing("transport"))?;
    let ell = mean_free_path(c.nu);
    let (r_lo, r_hi) = (c.width, 2.0 * c.width);
    let h = Henderson::PAPER;
    // Bulk bins, with n (per d²), T and its error, κ_E.
    let mut bulk = Vec::new();
    for k in 1..dens.r.len().saturating_sub(1) {
        let r = dens.r[k];
        if (r - r_lo).min(r_hi - r) <= BULK_MEAN_FREE_PATHS * ell {
            continue;
        }
        let (nz, _) = bin_values(dens, k).ok_or_else(|| missing("density in a bulk bin"))?;
        let (t, te) = bin_values(temp, k).ok_or_else(|| missing("temperature in a bulk bin"))?;
        let nn = nz * N_CLOSE;
        bulk.push((r, nn, t, te, conductivity(&h, nn, t)));
    }
    if bulk.len() < 4 {
        return Err(format!(
            "only {} bulk bins (> {BULK_MEAN_FREE_PATHS} mean free paths of {ell:.2} d from both walls)",
            bulk.len()
        ));
    }
    // I(r_k) = ∫ dr/(2π r κ_E), trapezoid from the first bulk bin.
    let mut integral = vec![0.0];
    for w in bulk.windows(2) {
        let f = |b: &(f64, f64, f64, f64, f64)| 1.0 / (TAU * b.0 * b.4);
        integral.push(
            integral.last().copied().unwrap_or(0.0)
                + 0.5 * (w[1].0 - w[0].0) * (f(&w[0]) + f(&w[1])),
        );
    }
    let ts: Vec<f64> = bulk.iter().map(|b| b.2).collect();
    let tes: Vec<f64> = bulk.iter().map(|b| b.3).collect();
    let (a, b, _, sb, _) =
        weighted_line(&integral, &ts, &tes).ok_or("the Fourier fit is singular")?;
    let chi2: f64 = integral
        .iter()
        .zip(&ts)
        .zip(&tes)
        .map(|((x, y), e)| ((y - a - b * x) / e).powi(2))
        .sum();
    // Q: the mean over every edge of each interval's power (the same Q
    // through every circle when nothing is lost), with its block error;
    // the bulk edges' own values only test that Q is constant.
    let (q, qe) = (tr.q_direct_mean.value, tr.q_direct_mean.error);
    let (b_first, b_last) = (bulk[0].0, bulk[bulk.len() - 1].0);
    let q_spread = tr
        .edges
        .iter()
        .zip(&tr.q_direct)
        .filter(|(e, _)| **e > b_first && **e < b_last)
        .map(|(_, x)| (x.value - q).abs() / x.error)
        .fold(0.0, f64::max);
    let c_ratio = -q / b;
    let c_err = c_ratio.abs() * ((qe / q).powi(2) + (sb / b).powi(2)).sqrt();
    let nu_bulk = bulk.iter().map(|x| 0.25 * PI * x.1).sum::<f64>() / bulk.len() as f64;
    Ok(Measured {
        case: *c,
        n,
        ratio: (c_ratio, c_err),
        q: (q, qe),
        chi2: (chi2, bulk.len() - 2),
        q_spread,
        nu_bulk,
        collisions: run.collisions,
        seconds: run.seconds,
    })
}

struct TwoWallKappa;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(TwoWallKappa)]
}

impl Scene for TwoWallKappa {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "md_kappa_two_wall_full",
            "Heat conductivity of elastic hard disks between two thermal walls (T = 1.05, 0.95) at ν = 0.02 … 0.45 and two widths, against Enskog's κ at the measured local density and temperature",
            &[Suite::Full],
            Family::Md,
            450.0,
        )
        .seeded(SEED)
        .with_parameters(serde_json::json!({
            "t_hot": T_HOT, "t_cold": T_COLD, "mu": 1.0, "omega": 2.0, "cases_nu_width_bins": cases(),
            "collisions_per_run": COLLISIONS, "collisions_scaled_below_nu": NU_FULL_BUDGET, "warmup_cpp": WARMUP_CPP, "sample_every_cpp": SAMPLE_EVERY_CPP,
            "bulk_mean_free_paths": BULK_MEAN_FREE_PATHS, "kappa_enskog": "first Sonine, Henderson chi (hydro::growth::transport::conductivity)",
        }))
    }

    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        use rayon::prelude::*;
        let mut out = SceneOutput::default();
        let cases = cases();
        let results: Vec<Result<Measured, String>> = cases
            .par_iter()
            .enumerate()
            .map(|(i, c)| {
                measure(
                    c,
                    crate::rng::replica_seed(SEED, i as u32),
                    ctx.perturbation,
                )
            })
            .collect();
        let mut ok = Vec::new();
        for (c, r) in cases.iter().zip(results) {
            let label = format!("ν = {}, W = {} d", c.nu, c.width);
            match r {
                Ok(m) => ok.push(m),
                Err(e) => out.checks.push(Check::error(label, &e, Rule::Exact)),
            }
        }
        for m in &ok {
            checks_of(&mut out, m);
        }
        width_checks(&mut out, &ok);
        out.golden
            .extend([false, true].map(|wide| golden_table(&ok, wide)));
        out.plots.push(ratio_plot(&ok));
        out
    }
}

fn label(m: &Measured) -> String {
    format!(
        "ν = {}, W = {} d ({})",
        m.case.nu,
        m.case.width,
        if m.case.wide { "wide" } else { "narrow" }
    )
}

fn checks_of(out: &mut SceneOutput, m: &Measured) {
    let (chi2, dof) = m.chi2;
    let p = ChiSquared::new(dof as f64).map_or(f64::NAN, |d| d.sf(chi2));
    out.checks.push(md_common::p_check(
        format!(
            "{}: Fourier's law in the bulk, T(r) = A + B ∫dr/(2πr κ_E)",
            label(m)
        ),
        p,
        &format!("χ² = {chi2:.1} for {dof} dof"),
        Source::Analytic("steady conduction, ∇·q = 0, q = −c κ_E ∇T".into()),
    ));
    out.checks.push(
        Check::compare(
            format!("{}: κ_MD/κ_Enskog", label(m)),
            Value::new(m.ratio.0, m.ratio.1),
            Reference {
                value: Value::exact(1.0),
                source: Source::Literature(
                    "Enskog (first Sonine), Gass, J. Chem. Phys. 54, 1898 (1971)".into(),
                ),
            },
            Rule::Sigma {
                k: crate::tol::SIGMA_PASS,
            },
        )
        .timed(m.seconds),
    );
    out.notes.push(format!(
        "{}: N = {}, bulk ν = {:.4}, Q = {:.5} ± {:.5} (bulk edges within {:.1}σ of it), κ_MD/κ_E = {:.4} ± {:.4}, Fourier χ² = {:.1}/{}; {} collisions, <sub>{:.0} collisions/s</sub>",
        label(m),
        m.n,
        m.nu_bulk,
        m.q.0,
        m.q.1,
        m.q_spread,
        m.ratio.0,
        m.ratio.1,
        m.chi2.0,
        m.chi2.1,
        m.collisions,
        m.collisions as f64 / m.seconds.max(1e-9)
    ));
}

/// The two widths at each ν: the difference of κ_MD/κ_E, wide − narrow.
fn width_checks(out: &mut SceneOutput, ok: &[Measured]) {
    for nu in NUS {
        let find = |wide: bool| ok.iter().find(|m| m.case.nu == nu && m.case.wide == wide);
        if let (Some(a), Some(b)) = (find(false), find(true)) {
            out.checks.push(Check::compare(
                format!(
                    "ν = {nu}: κ_MD/κ_E at W = {} d against W = {} d",
                    b.case.width, a.case.width
                ),
                Value::new(b.ratio.0, b.ratio.1),
                Reference {
                    value: Value::new(a.ratio.0, a.ratio.1),
                    source: Source::Analytic(
                        "a size-independent κ (2-D long-time tails: κ ∝ ln L)".into(),
                    ),
                },
                Rule::Sigma {
                    k: crate::tol::SIGMA_PASS,
                },
            ));
        }
    }
}

fn golden_table(ok: &[Measured], wide: bool) -> GoldenItem {
    let rows: Vec<&Measured> = ok.iter().filter(|m| m.case.wide == wide).collect();
    let col = |f: &dyn Fn(&Measured) -> f64| rows.iter().map(|m| f(m)).collect::<Vec<f64>>();
    let det = GoldenRule::Deterministic { rtol: 1e-12 };
    let mut columns = vec![
        Column::new("nu [1]", col(&|m| m.case.nu), det, None),
        Column::new("width [d]", col(&|m| m.case.width), det, None),
        Column::new(
            "nu_bulk [1]",
            col(&|m| m.nu_bulk),
            GoldenRule::RecordOnly,
            None,
        ),
    ];
    Column::push_with_errors(
        &mut columns,
        "kappa_ratio [1]",
        col(&|m| m.ratio.0),
        col(&|m| m.ratio.1),
    );
    Column::push_with_errors(
        &mut columns,
        "q [T_0 sqrt(T_0/m)/d]",
        col(&|m| m.q.0),
        col(&|m| m.q.1),
    );
    GoldenItem::Table {
        name: if wide { "kappa_wide" } else { "kappa_narrow" }.into(),
        columns,
    }
}

fn ratio_plot(ok: &[Measured]) -> Plot {
    let series = |wide: bool, label: &str| {
        let rows: Vec<&Measured> = ok.iter().filter(|m| m.case.wide == wide).collect();
        Series {
            label: label.into(),
            x: rows.iter().map(|m| m.nu_bulk).collect(),
            y: rows.iter().map(|m| m.ratio.0).collect(),
            err: Some(rows.iter().map(|m| m.ratio.1).collect()),
            points: true,
            colour: None,
        }
    };
    Plot {
        name: "kappa_ratio".into(),
        title: "Heat conductivity between two thermal walls (μ = 1): MD over Enskog".into(),
        x_label: "bulk area fraction ν [1]".into(),
        y_label: "κ_MD/κ_Enskog [1]".into(),
        log_x: false,
        log_y: false,
        series: vec![
            series(false, "width W = max(30, 10ℓ)"),
            series(true, "width 2W"),
            Series {
                label: "Enskog".into(),
                x: vec![0.0, 0.5],
                y: vec![1.0, 1.0],
                err: None,
                points: false,
                colour: None,
            },
        ],
    }
}
