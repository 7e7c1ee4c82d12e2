//! `validate hydro growth`, `validate hydro dispersion` and the growth-rate
//! rows of `validate bench hydro` (issue 16).
//!
//! | subcommand | output |
//! |---|---|
//! | `growth --omega W --lambda L (--f F \| --z-omega Z) [--k K] [--swapped] [--r-int R] [--grid N] --json` | `gamma`, `eigenvalues` ([re, im] pairs, first few), `static`, `real`, `velocity_amplitude`, `k`, `f`, `z_omega`, `r_int`, `mu`, `grid`, `error_estimate`, `seconds` |
//! | `dispersion ... (--f F \| --z-omega Z) [--kmax K] --csv FILE` | γ(k) for k = 1 … K |
//! | `dispersion ... --f-from A --f-to B --points N [--k K] --csv FILE` | γ₀(f) of mode k |
//!
//! CSV columns (the crate's dialect, [`crate::table`]; provenance and units
//! in the `FILE.json` sidecar): `f [1], z_omega [1], k [1], gamma, gamma_im,
//! gamma1, gamma1_im (all [sqrt(T_0/m)/d]), real, static,
//! velocity_amplitude [1/sqrt(m)], grid [1], error_estimate [sqrt(T_0/m)/d],
//! error`; a point that cannot be computed has only `f`, `k` and `error`
//! (exit code 1).
//!
//! Rates are in MD units `d (m/T₀)^½`; `--r-int` (the inner radius in `d`,
//! default 22, the paper's MD) fixes the restitution `μ = 1 − 3Λ/(2πR²)`
//! and the time unit ([`crate::hydro::growth`]). Bad input exits with 2.
use crate::Error;
use crate::InvalidParameter;
use crate::hydro::HydroError;
use crate::hydro::annular::{self, AnnularState, HydroParams, WallSetting};
use crate::hydro::growth::scan::{self, STATE_RTOL};
use crate::hydro::growth::{GrowthProblem, Spectrum};
use crate::hydro::model::WallBc;
use std::path::PathBuf;
use std::time::Instant;

/// Default `--r-int`: the paper's MD inner radius (`R_int = 22 d`).
pub const DEFAULT_R_INT: f64 = crate::paper::R_INT;

/// Largest `--kmax` and `--points`.
pub const MAX_SCAN: usize = 10_000;

/// Flags shared by `growth` and `dispersion`.
#[derive(Debug, Clone, clap::Args)]
pub struct GrowthFlags {
    /// Ω, Λ and the wall setting.
    #[command(flatten)]
    pub hydro: super::args::HydroStateArgs,
    /// Area fraction over close packing.
    #[arg(long, allow_negative_numbers = true)]
    pub f: Option<f64>,
    /// Inverse density at the elastic wall, z_Ω > π/(2√3).
    #[arg(long, allow_negative_numbers = true)]
    pub z_omega: Option<f64>,
    /// Thermal-wall condition: `ideal` (T₁ = 0, no slip: the paper's wall)
    /// or `jump` (the jump model's base state and temperature scale, the
    /// linearised temperature jump and Maxwell slip; R = --r-int).
    #[arg(long = "wall-bc", default_value = "ideal")]
    pub wall_bc: String,
}

impl GrowthFlags {
    fn params(&self) -> Result<HydroParams, HydroError> {
        self.hydro.params(true)
    }

    /// Inner radius R_int in disk diameters (the hydrostatic unit of
    /// length, `--r-int`, default 22); with Λ it fixes μ = 1 − 3Λ/(2πR²)
    /// and the time unit.
    fn r_int(&self) -> f64 {
        self.hydro.wall.r_int.unwrap_or(DEFAULT_R_INT)
    }

    fn wall_bc(&self) -> Result<WallBc, HydroError> {
        Ok(WallBc::parse("--wall-bc", &self.wall_bc)?)
    }

    /// The growth problem of `state` with these flags' R and wall condition.
    fn problem<'a>(&self, state: &'a AnnularState) -> Result<GrowthProblem<'a>, HydroError> {
        Ok(GrowthProblem::new(state, self.r_int())?.with_wall_bc(self.wall_bc()?))
    }

    fn state(&self) -> Result<AnnularState, HydroError> {
        let p = self.params()?;
        match (self.z_omega, self.f) {
            (Some(z), None) => annular::solve_from_z_elastic(&p, z, STATE_RTOL),
            (None, Some(f)) => annular::solve_from_f(&p, f, STATE_RTOL),
            _ => Err(InvalidParameter::new(
                "--z-omega/--f",
                "both or neither",
                "exactly one of --z-omega, --f",
            )
            .into()),
        }
    }
}

/// `validate hydro growth`.
#[derive(Debug, Clone, clap::Args)]
pub struct GrowthArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub flags: GrowthFlags,
    /// Azimuthal wavenumber (integer ≥ 1).
    #[arg(long, default_value_t = 1)]
    pub k: u32,
    /// Fixed Chebyshev degree instead of the converged grid sequence.
    #[arg(long)]
    pub grid: Option<usize>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `validate hydro dispersion`.
#[derive(Debug, Clone, clap::Args)]
pub struct DispersionArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub flags: GrowthFlags,
    /// γ(k) for k = 1 … K (with --f or --z-omega).
    #[arg(long, default_value_t = 10)]
    pub kmax: u32,
    /// Mode of a γ₀(f) scan.
    #[arg(long, default_value_t = 1)]
    pub k: u32,
    /// Start of a γ₀(f) scan.
    #[arg(long, allow_negative_numbers = true, requires = "f_to")]
    pub f_from: Option<f64>,
    /// End of a γ₀(f) scan.
    #[arg(long, allow_negative_numbers = true, requires = "f_from")]
    pub f_to: Option<f64>,
    /// Points of a γ₀(f) scan (≥ 2).
    #[arg(long, default_value_t = 100)]
    pub points: usize,
    /// Write the CSV here (units in the column names, provenance in the
    /// `FILE.json` sidecar: `pandas.read_csv(path)`).
    #[arg(long)]
    pub csv: PathBuf,
}

fn pairs(s: &Spectrum) -> Vec<[f64; 2]> {
    s.eigenvalues.iter().map(|e| [e.re, e.im]).collect()
}

/// Run `validate hydro growth`.
///
/// # Errors
/// Bad input (exit 2), solver failure (1).
pub fn run_growth(a: &GrowthArgs) -> Result<u8, Error> {
    let t = Instant::now();
    let bc = a.flags.wall_bc()?;
    let state = a.flags.state()?;
    let prob = a.flags.problem(&state)?;
    let s = match a.grid {
        Some(g) => prob.spectrum(a.k, g)?,
        None => prob.converged(a.k)?,
    };
    let seconds = t.elapsed().as_secs_f64();
    if a.json {
        println!(
            "{}",
            serde_json::json!({
                "omega": a.flags.hydro.omega, "lambda": a.flags.hydro.lambda, "setting": state.params().setting().name(),
                "f": state.f(), "z_omega": state.z_elastic(), "r_int": prob.r_unit(), "mu": prob.mu(),
                "k": s.k, "gamma": s.gamma(), "eigenvalues": pairs(&s), "real": s.leading_real,
                "static": s.is_static(), "velocity_amplitude": s.velocity_amplitude, "grid": s.grid,
                "error_estimate": s.error_estimate, "wall_bc": a.flags.wall_bc, "pressure": prob.pressure(),
                "t_gas_wall": prob.t_gas_wall(), "mu_wall": a.flags.hydro.wall.mu_wall, "seconds": seconds,
            })
        );
    } else {
        let e = s.eigenvalues[0];
        println!(
            "k = {}: γ₀ = {:.10e}{} (MD units; {} mode, velocity amplitude {:.3e}); γ₁ = {:.6e} {:+.6e}i; f = {:.10}, μ = {:.6}, grid {}{} ({:.3} s)",
            s.k,
            e.re,
            if s.leading_real {
                String::new()
            } else {
                format!(" ± {:.6e}i", e.im)
            },
            if s.is_static() {
                "static"
            } else if s.leading_real {
                "real"
            } else {
                "oscillatory"
            },
            s.velocity_amplitude,
            s.eigenvalues.get(1).map_or(f64::NAN, |e| e.re),
            s.eigenvalues.get(1).map_or(f64::NAN, |e| e.im),
            state.f(),
            prob.mu(),
            s.grid,
            match (bc, a.flags.hydro.wall.mu_wall) {
                (WallBc::Ideal, None) => String::new(),
                (bc, mw) => format!(
                    "; {} thermal wall, P = {:.6e}, T_gas(wall) = {:.5} T_w{}",
                    if bc == WallBc::Jump { "jump" } else { "ideal" },
                    prob.pressure(),
                    prob.t_gas_wall(),
                    mw.map_or(String::new(), |m| format!(", μ_w = {m}"))
                ),
            },
            seconds
        );
    }
    Ok(0)
}

fn record(f: f64, z: f64, s: &Spectrum) -> Vec<String> {
    let num = crate::table::num;
    let e1 = s.eigenvalues.get(1).copied();
    vec![
        num(Some(f)),
        num(Some(z)),
        s.k.to_string(),
        num(Some(s.eigenvalues[0].re)),
        num(Some(s.eigenvalues[0].im)),
        num(e1.map(|e| e.re)),
        num(e1.map(|e| e.im)),
        s.leading_real.to_string(),
        s.is_static().to_string(),
        num(Some(s.velocity_amplitude)),
        s.grid.to_string(),
        num(s.error_estimate),
        String::new(),
    ]
}

/// The row of a point that could not be computed: f (or z_Ω) and k, the
/// error text in `error`, every number empty (never a guessed value).
fn failed_record(f: Option<f64>, z: Option<f64>, k: u32, e: &HydroError) -> Vec<String> {
    let mut r = vec![String::new(); HEADER.len()];
    r[0] = crate::table::num(f);
    r[1] = crate::table::num(z);
    r[2] = k.to_string();
    r[HEADER.len() - 1] = e.to_string();
    r
}

const HEADER: [&str; 13] = [
    "f [1]",
    "z_omega [1]",
    "k [1]",
    "gamma [sqrt(T_0/m)/d]",
    "gamma_im [sqrt(T_0/m)/d]",
    "gamma1 [sqrt(T_0/m)/d]",
    "gamma1_im [sqrt(T_0/m)/d]",
    "real",
    "static",
    "velocity_amplitude [1/sqrt(m)]",
    "grid [1]",
    "error_estimate [sqrt(T_0/m)/d]",
    "error",
];

/// Run `validate hydro dispersion`. A point (f, or k) whose rate cannot be
/// computed (e.g. [`HydroError::NoConvergence`] in an unresolved dense
/// layer) is written as a row with its error text and empty numbers, the
/// scan goes on, and the exit code is 1.
///
/// # Errors
/// Bad input (exit 2), i/o (1).
pub fn run_dispersion(a: &DispersionArgs) -> Result<u8, Error> {
    super::hydro::check_outputs(None, &[("--csv", Some(&a.csv))])?;
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut failed = 0usize;
    match (a.f_from, a.f_to) {
        (Some(f0), Some(f1)) => {
            if a.flags.f.is_some() || a.flags.z_omega.is_some() {
                return Err(InvalidParameter::new(
                    "--f-from",
                    f0,
                    "a γ₀(f) scan (--f-from/--f-to) without --f or --z-omega",
                )
                .into());
            }
            if !(2..=MAX_SCAN).contains(&a.points) {
                return Err(InvalidParameter::new(
                    "--points",
                    a.points,
                    format!("2 ≤ points ≤ {MAX_SCAN}"),
                )
                .into());
            }
            let p = a.flags.params()?;
            for i in 0..a.points {
                let f = f0 + (f1 - f0) * i as f64 / (a.points - 1) as f64;
                match scan::at_f(&p, a.flags.r_int(), a.flags.wall_bc()?, f, a.k) {
                    Ok(pt) => rows.push(record(pt.f, pt.z_omega, &pt.spectrum)),
                    Err(e) if e.is_invalid_input() => return Err(e.into()),
                    Err(e) => {
                        failed += 1;
                        rows.push(failed_record(Some(f), None, a.k, &e));
                    }
                }
            }
        }
        _ => {
            if a.kmax == 0 || a.kmax as usize > MAX_SCAN {
                return Err(
                    InvalidParameter::new("--kmax", a.kmax, format!("1 ≤ K ≤ {MAX_SCAN}")).into(),
                );
            }
            let state = a.flags.state()?;
            let prob = a.flags.problem(&state)?;
            for k in 1..=a.kmax {
                match prob.converged(k) {
                    Ok(s) => rows.push(record(state.f(), state.z_elastic(), &s)),
                    Err(e) if e.is_invalid_input() => return Err(e.into()),
                    Err(e) => {
                        failed += 1;
                        rows.push(failed_record(
                            Some(state.f()),
                            Some(state.z_elastic()),
                            k,
                            &e,
                        ));
                    }
                }
            }
        }
    }
    let mut meta = super::hydro::csv_meta("hydro dispersion");
    if let Ok(p) = a.flags.params() {
        meta.push(super::hydro::params_meta(&p));
    }
    meta.push(("r_int", format!("{} d", a.flags.r_int())));
    meta.push((
        "units",
        "rates (gamma, the real parts; gamma_im, the imaginary ones; error_estimate) per MD time unit d sqrt(m/T_0), i.e. in sqrt(T_0/m)/d; velocity_amplitude = max|u|/sqrt(T_0) over max|n_1|/n_0; empty numbers: the point could not be computed (see error)".into(),
    ));
    super::hydro::write_rows(&a.csv, &meta, &HEADER, &rows)?;
    if failed > 0 {
        eprintln!(
            "{failed} of {} points could not be computed (see the `error` column of {})",
            rows.len(),
            a.csv.display()
        );
        return Ok(1);
    }
    Ok(0)
}

/// Target of one converged (f, k) rate, seconds (issue 16).
pub const RATE_TARGET_SECONDS: f64 = 0.2;
/// Target of a 100-point γ₀(f) scan, seconds (issue 16).
pub const SCAN_TARGET_SECONDS: f64 = 10.0;

/// The k = 1 unstable f interval of `p` (rtol 1e-10) for the benchmark;
/// an error when there is none.
fn unstable_interval(p: &HydroParams) -> Result<(f64, f64), Error> {
    crate::hydro::stability::marginal_interval(p, 1.0, 1e-10)?.ok_or_else(|| {
        Error::from(HydroError::Unresolvable {
            what: format!("Ω = {} interval", p.omega()),
            reason: "none".into(),
        })
    })
}

/// The growth-rate rows of `validate bench hydro` (issue 16): one
/// converged (f, k = 1) rate at Ω = 3, Λ = 81.09, R_int = 22, f = 0.105
/// (best of 5, annular solve included); a 100-point γ₀(f) scan across the
/// Ω = 5 interval (one run); the error estimate of the rate; the zero of
/// γ₀ against the 1-D border f_min at Ω = 3. Printed, and returned as JSON.
/// A benchmark, not a test.
///
/// # Errors
/// Solver failure.
pub fn bench() -> Result<serde_json::Value, Error> {
    let lam = 2.0 * std::f64::consts::PI / 3.0 * 0.08 * 22.0 * 22.0;
    let p3 = HydroParams::new(3.0, lam, WallSetting::Main)?;
    let p5 = HydroParams::new(5.0, lam, WallSetting::Main)?;
    let mut best = f64::INFINITY;
    let mut pt = None;
    for _ in 0..5 {
        let t = Instant::now();
        let r = scan::at_f(&p3, DEFAULT_R_INT, WallBc::Ideal, 0.105, 1)?;
        best = best.min(t.elapsed().as_secs_f64());
        pt = Some(r);
    }
    let pt = pt.expect("five runs");
    let (lo, hi) = unstable_interval(&p5)?;
    let t = Instant::now();
    let sc = scan::f_scan(
        &p5,
        DEFAULT_R_INT,
        WallBc::Ideal,
        1,
        (lo * 0.9, hi * 1.02),
        100,
    )?;
    let t_scan = t.elapsed().as_secs_f64();
    let (fmin3, _) = unstable_interval(&p3)?;
    let cr = scan::crossing(&p3, DEFAULT_R_INT, WallBc::Ideal, 1, fmin3, 1e-4)?;
    let cross_rel = (cr.f - fmin3).abs() / fmin3;
    let err_rel = pt.spectrum.error_estimate.unwrap_or(f64::NAN) / pt.spectrum.gamma().abs();
    let gmax = sc
        .iter()
        .map(|q| q.spectrum.gamma())
        .fold(f64::MIN, f64::max);
    println!("growth rates (issue 16; Λ = 81.09, R_int = 22, main, k = 1)");
    println!(
        "  one (f, k) rate, Ω = 3, f = 0.105: {:.1} ms (target {:.0} ms, {}); γ₀ = {:.10e}, grid {}, error estimate {:.1e} relative (target 1e-6)",
        best * 1e3,
        RATE_TARGET_SECONDS * 1e3,
        if best < RATE_TARGET_SECONDS {
            "met"
        } else {
            "NOT met"
        },
        pt.spectrum.gamma(),
        pt.spectrum.grid,
        err_rel
    );
    println!(
        "  γ₀(f) scan, Ω = 5, 100 points over [{:.5}, {:.5}]: {:.2} s (target {:.0} s, {}); max γ₀ = {gmax:.4e}",
        lo * 0.9,
        hi * 1.02,
        t_scan,
        SCAN_TARGET_SECONDS,
        if t_scan < SCAN_TARGET_SECONDS {
            "met"
        } else {
            "NOT met"
        }
    );
    println!(
        "  zero of γ₀, Ω = 3: f = {:.12} vs 1-D f_min = {fmin3:.12}: {cross_rel:.1e} relative (target 1e-5)",
        cr.f
    );
    Ok(serde_json::json!({
        "rate_seconds": best, "rate_target_seconds": RATE_TARGET_SECONDS, "rate_gamma": pt.spectrum.gamma(),
        "rate_grid": pt.spectrum.grid, "rate_error_estimate_rel": err_rel,
        "scan_seconds": t_scan, "scan_points": 100, "scan_target_seconds": SCAN_TARGET_SECONDS,
        "crossing_f": cr.f, "marginal_f_min": fmin3, "crossing_rel": cross_rel,
    }))
}
