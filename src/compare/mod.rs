//! MD against hydrostatics: one MD run's radial profiles compared with the
//! matching hydrostatic state of each model, the extrapolation of the
//! residuals to R_int → ∞, and the comparison table.
//!
//! The definitions of every reported number (bins, `l2_rel`, `pressure_ratio`,
//! `t_gas_wall`, …) are in the docs of `validate md compare-hydro`
//! ([`crate::cli::compare_hydro`]), which, like the hydrodynamic-limit
//! scenes, calls [`evaluate`], [`extrapolate`] and [`table`] from here.
use crate::InvalidParameter;
use crate::hydro::kappa::KappaCorrection;
use crate::hydro::model::{self, HydroModel, Kappa, ModelState, PhysicalScale};
use crate::hydro::{HydroError, HydroParams, WallSetting};
use crate::md::observables::{
    MdResult, ObservableKind, Observables, PlanSpec, RadialProfile, RunError,
};
use crate::md::{Domain, MdConfig};
use crate::units::{CentreMapping, centre_accessible};
use std::time::Instant;

pub mod binwise;
pub mod cost;
pub mod plots;
pub mod start;
pub mod transport;

/// Why a comparison could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// An input outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// The MD run or its result.
    #[error(transparent)]
    Run(#[from] RunError),
    /// A hydrostatic solve.
    #[error(transparent)]
    Hydro(#[from] HydroError),
    /// A kappa-md model whose correction c(ν) cannot be fitted in this run.
    #[error("kappa-md: {0}")]
    NoKappaFit(String),
}

impl From<crate::md::MdError> for CompareError {
    fn from(e: crate::md::MdError) -> Self {
        CompareError::Run(RunError::Md(e))
    }
}

impl CompareError {
    /// True for bad input (exit code 2).
    pub fn is_invalid_input(&self) -> bool {
        match self {
            CompareError::Invalid(_) => true,
            CompareError::Run(e) => e.is_invalid_input(),
            CompareError::Hydro(e) => e.is_invalid_input(),
            CompareError::NoKappaFit(_) => false,
        }
    }

    /// The offending input, when the error is one.
    pub fn invalid_parameter(&self) -> Option<&InvalidParameter> {
        match self {
            CompareError::Invalid(p) => Some(p),
            CompareError::Run(e) => e.invalid_parameter(),
            CompareError::Hydro(e) => e.invalid_parameter(),
            CompareError::NoKappaFit(_) => None,
        }
    }
}

/// Non-contact bins next to the thermal wall fitted for `t_gas_wall` (a
/// straight line extrapolated to the wall). They lie inside the Knudsen
/// layer, so the fit gives the gas temperature next to the wall, the T_gas
/// of the jump condition, not the outer solution's extrapolation.
pub const WALL_FIT_BINS: usize = 4;
/// Default `--sample-every-cpp` of compare-hydro (denser than `md run`'s
/// 150, so that profiles get block errors from a few-thousand-cpp run).
pub const DEFAULT_SAMPLE_EVERY_CPP: f64 = 10.0;
/// Relative tolerance of the hydrostatic solves.
pub const RTOL: f64 = 1e-9;

/// A number with its standard error.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Measured {
    /// The value.
    pub value: f64,
    /// Its standard error.
    pub error: f64,
}

/// The comparison of one model with the MD run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModelComparison {
    /// Model name ([`HydroModel::name`]).
    pub model: String,
    /// RMS of n_MD/n_hydro − 1 over the kept bins.
    pub l2_rel: f64,
    /// Its delta-method standard error.
    pub l2_rel_error: f64,
    /// The RMS with the noise floor removed.
    pub l2_rel_debiased: f64,
    /// RMS of (n_MD − n_hydro)/σ_MD.
    pub l2_sigma: f64,
    /// Largest |n_MD/n_hydro − 1| over the kept bins.
    pub max_rel: f64,
    /// The error of that bin's ratio.
    pub max_rel_error: f64,
    /// Radius (d) of that bin.
    pub max_rel_r: f64,
    /// RMS of T_MD/T_hydro − 1 over the kept bins.
    pub t_l2_rel: f64,
    /// Its delta-method standard error.
    pub t_l2_rel_error: f64,
    /// Bulk MD pressure, n_c T_w units.
    pub pressure_md: Measured,
    /// The model's pressure, n_c T_w units.
    pub pressure_hydro: f64,
    /// pressure_md / pressure_hydro.
    pub pressure_ratio: Measured,
    /// MD T/T_w extrapolated to the thermal wall.
    pub t_gas_wall: Measured,
    /// The model's T_gas − T_w at the wall (T_w units).
    pub t_jump_predicted: f64,
    /// The model's jump length ξ (d) at the wall density.
    pub jump_length: f64,
    /// Λ integrated (Λ' or Λ'(1 + μ)/2).
    pub lambda_eff: f64,
    /// Seconds of the hydrostatic solve.
    pub seconds: f64,
    /// The κ correction used and its propagated uncertainty (kappa-md
    /// models only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa: Option<KappaFeedback>,
    /// The share of the injected energy the inelastic wall absorbs in the
    /// model ([`crate::hydro::wall`]; runs with an inelastic wall only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_loss_fraction: Option<f64>,
}

/// The κ correction of a kappa-md model, and the standard errors that its
/// covariance gives the model's residuals: central differences at ±1σ
/// along each principal axis of the fit, added in quadrature.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct KappaFeedback {
    /// `c(ν) = c₀ + c₁ ν`, fitted in this run or given (`--kappa`).
    pub correction: KappaCorrection,
    /// `in-situ` (fitted to this run's bulk edges) or `given`.
    pub source: &'static str,
    /// Error of `l2_rel` from the fit.
    pub l2_rel_model_error: f64,
    /// Error of `t_l2_rel` from the fit.
    pub t_l2_rel_model_error: f64,
    /// Error of `pressure_ratio` from the fit.
    pub pressure_ratio_model_error: f64,
}

/// Per-bin profiles of one model (the `--csv` rows).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileRows {
    /// Bin centres, d.
    pub r: Vec<f64>,
    /// n_hydro/n_c per bin.
    pub n_hydro: Vec<f64>,
    /// T_hydro/T_w per bin.
    pub t_hydro: Vec<f64>,
}

/// The whole comparison.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// Setting `main` or `swapped`.
    pub setting: String,
    /// N.
    pub n: usize,
    /// μ.
    pub mu: f64,
    /// R_int (d).
    pub r_int: f64,
    /// Ω.
    pub omega: f64,
    /// T_w.
    pub t_wall: f64,
    /// The centre-accessible mapping.
    pub mapping: CentreMapping,
    /// Number of radial bins (the first and last are excluded).
    pub bins: usize,
    /// Disk–disk collisions of the run.
    pub collisions: u64,
    /// Wall seconds of the MD run.
    pub md_seconds: f64,
    /// One entry per model.
    pub models: Vec<ModelComparison>,
    /// MD global outer-(non-thermal-)wall momentum flux, n_c T_w units.
    pub pressure_wall_elastic: Option<Measured>,
    /// Heat conductivity and loss measured in the run against Enskog
    /// (when the run observed `transport`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transport: Option<transport::TransportComparison>,
    /// μ_w of the inelastic non-thermal wall; every model then carries its
    /// wall condition (`β_w` of the mapped R').
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu_wall: Option<f64>,
    /// MD share of the dissipated power lost at that wall (the run
    /// observed `transport`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_loss_fraction_md: Option<Measured>,
}

/// The observables a comparison reads: profile, temperature, pressure and
/// transport ([`evaluate`]).
pub fn observables() -> std::collections::BTreeSet<ObservableKind> {
    [
        ObservableKind::Profile,
        ObservableKind::Temperature,
        ObservableKind::Pressure,
        ObservableKind::Transport,
    ]
    .into_iter()
    .collect()
}

/// The run plan of a comparison in an annulus of `r_int`, `omega`:
/// [`observables`], [`default_bins`], a sample every
/// [`DEFAULT_SAMPLE_EVERY_CPP`].
pub fn comparison_plan(warmup_cpp: f64, cpp: f64, r_int: f64, omega: f64) -> PlanSpec {
    PlanSpec {
        warmup_cpp,
        cpp,
        sample_every_cpp: DEFAULT_SAMPLE_EVERY_CPP,
        observe: observables(),
        bins: default_bins(r_int, omega),
        ..PlanSpec::default()
    }
}

/// `⌊(R_ext − R_int) − 1⌋`: bins about one diameter wide.
pub fn default_bins(r_int: f64, omega: f64) -> usize {
    (((omega - 1.0) * r_int - 1.0).floor() as usize).max(3)
}

fn setting_of(cfg: &MdConfig) -> WallSetting {
    match cfg.domain() {
        Domain::Annulus {
            inner: crate::md::WallKind::Thermal { .. },
            ..
        } => WallSetting::Main,
        _ => WallSetting::Swapped,
    }
}

/// μ_w of an inelastic wall of the run's annulus (the non-thermal one).
fn mu_wall_of(cfg: &MdConfig) -> Option<f64> {
    match cfg.domain() {
        Domain::Annulus { inner, outer, .. } => [inner, outer].iter().find_map(|w| match w {
            crate::md::WallKind::Inelastic { mu_wall } => Some(*mu_wall),
            _ => None,
        }),
        _ => None,
    }
}

fn t_wall_of(cfg: &MdConfig) -> f64 {
    match cfg.domain() {
        Domain::Annulus { inner, outer, .. } => match (inner, outer) {
            (
                crate::md::WallKind::Thermal {
                    temperature: t_wall,
                },
                _,
            )
            | (
                _,
                crate::md::WallKind::Thermal {
                    temperature: t_wall,
                },
            ) => *t_wall,
            _ => 1.0,
        },
        Domain::PeriodicBox { .. } => 1.0,
    }
}

/// The value and error of bin `i` of a profile (`None` when missing or not finite).
pub fn bin_values(p: &RadialProfile, i: usize) -> Option<(f64, f64)> {
    match (
        p.value.get(i).copied().flatten(),
        p.error.get(i).copied().flatten(),
    ) {
        (Some(v), Some(e)) if v.is_finite() && e.is_finite() => Some((v, e)),
        _ => None,
    }
}

/// Weighted straight-line fit `y = a + b x`; returns `(a, b, σ_a, σ_b, cov_ab)`.
pub fn weighted_line(x: &[f64], y: &[f64], err: &[f64]) -> Option<(f64, f64, f64, f64, f64)> {
    let (mut s, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for ((&x, &y), &e) in x.iter().zip(y).zip(err) {
        if !(e > 0.0 && e.is_finite()) {
            return None;
        }
        let w = 1.0 / (e * e);
        s += w;
        sx += w * x;
        sy += w * y;
        sxx += w * x * x;
        sxy += w * x * y;
    }
    let det = s * sxx - sx * sx;
    if x.len() < 2 || det.abs() <= 1e-300 {
        return None;
    }
    let a = (sxx * sy - sx * sxy) / det;
    let b = (s * sxy - sx * sy) / det;
    Some((a, b, (sxx / det).sqrt(), (s / det).sqrt(), -sx / det))
}

/// A weighted least-squares fit `y = Σ_j c_j x^j` (j ≤ degree) and its
/// value at x = 0 (the R_int → ∞ extrapolation when x = 1/R_int).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Extrapolation {
    /// Polynomial degree (1: a + b x; 2: a + b x + c x²).
    pub degree: usize,
    /// Coefficients c_0 … c_degree.
    pub coefficients: Vec<f64>,
    /// Their standard errors (covariance scaled by max(1, χ²/dof)).
    pub errors: Vec<f64>,
    /// That scaled covariance, row-major (degree + 1)² (not serialised:
    /// the outputs carry `errors`).
    #[serde(skip)]
    pub covariance: Vec<f64>,
    /// χ² of the fit with the given errors.
    pub chi2: f64,
    /// Degrees of freedom (points − degree − 1).
    pub dof: usize,
}

impl Extrapolation {
    /// The extrapolated value c_0 and its error.
    pub fn at_zero(&self) -> (f64, f64) {
        (self.coefficients[0], self.errors[0])
    }

    /// The stated rule: asymptotically exact iff |c_0| ≤ 3 σ(c_0).
    pub fn consistent_with_zero(&self) -> bool {
        let (a, e) = self.at_zero();
        a.abs() <= 3.0 * e
    }
}

/// Weighted least squares of `y ± err` on `1, x, …, x^degree` (normal
/// equations, weights 1/err²). The covariance is (AᵀWA)⁻¹, multiplied by
/// the Birge ratio² max(1, χ²/dof) when dof > 0, so that a scatter beyond
/// the error bars widens the extrapolation's error instead of being ignored.
/// `None` for fewer than degree + 1 points, a non-positive error or a
/// singular system.
pub fn extrapolate(x: &[f64], y: &[f64], err: &[f64], degree: usize) -> Option<Extrapolation> {
    let k = degree + 1;
    if x.len() < k || x.len() != y.len() || x.len() != err.len() {
        return None;
    }
    let mut ata = nalgebra::DMatrix::<f64>::zeros(k, k);
    let mut aty = nalgebra::DVector::<f64>::zeros(k);
    for ((&xi, &yi), &ei) in x.iter().zip(y).zip(err) {
        if !(ei > 0.0 && ei.is_finite() && xi.is_finite() && yi.is_finite()) {
            return None;
        }
        let w = 1.0 / (ei * ei);
        for a in 0..k {
            aty[a] += w * xi.powi(a as i32) * yi;
            for b in 0..k {
                ata[(a, b)] += w * xi.powi((a + b) as i32);
            }
        }
    }
    let cov = ata.try_inverse()?;
    let c = &cov * &aty;
    let chi2: f64 = x
        .iter()
        .zip(y)
        .zip(err)
        .map(|((&xi, &yi), &ei)| {
            let m: f64 = (0..k).map(|j| c[j] * xi.powi(j as i32)).sum();
            ((yi - m) / ei).powi(2)
        })
        .sum();
    let dof = x.len() - k;
    let birge = if dof > 0 {
        (chi2 / dof as f64).max(1.0)
    } else {
        1.0
    };
    let covariance: Vec<f64> = (0..k * k).map(|i| cov[(i / k, i % k)] * birge).collect();
    Some(Extrapolation {
        degree,
        coefficients: c.iter().copied().collect(),
        errors: (0..k).map(|j| covariance[j * k + j].sqrt()).collect(),
        covariance,
        chi2,
        dof,
    })
}

/// Compare one finished MD run (with profile, temperature and pressure)
/// with each model's hydrostatic state. `cfg` is the run's configuration.
///
/// # Errors
/// Hydrostatic solver errors; [`RunError::Contract`] when an observable
/// is missing or the profile has fewer than 3 usable kept bins.
pub fn evaluate(
    cfg: &MdConfig,
    md: &MdResult,
    models: &[HydroModel],
) -> Result<(Comparison, Vec<ProfileRows>), CompareError> {
    evaluate_with_kappa(cfg, md, models, None)
}

/// The κ correction of the kappa-md models: `given`, or fitted to the
/// run's bulk edges ([`KappaCorrection::fit`] of κ_MD/κ_Enskog against ν).
fn kappa_of(
    given: Option<KappaCorrection>,
    tc: Option<&transport::TransportComparison>,
) -> Result<(KappaCorrection, &'static str), CompareError> {
    if let Some(c) = given {
        return Ok((c, "given"));
    }
    let tc = tc.ok_or_else(|| {
        CompareError::NoKappaFit("the run has no transport observable to fit c(ν)".into())
    })?;
    let (mut nu, mut y, mut e) = (vec![], vec![], vec![]);
    for j in (0..tc.edge_r.len()).filter(|&j| tc.bulk[j]) {
        nu.push(tc.edge_nu[j]);
        y.push(tc.kappa_md[j] / tc.kappa_enskog[j]);
        e.push(tc.kappa_md_err[j] / tc.kappa_enskog[j]);
    }
    let c = kappa_fit(&nu, &y, &e).ok_or_else(|| {
        CompareError::NoKappaFit(format!(
            "{} bulk edges with a significant temperature gradient; fitting c(ν) needs 3 over a range of ν (a longer run or a larger R_int), or give the correction c₀,c₁ explicitly",
            nu.len()
        ))
    })?;
    Ok((c, "in-situ"))
}

/// Weighted straight-line fit of `ratio ± err` against `nu` ([`extrapolate`],
/// degree 1, its Birge-scaled covariance); `None` for fewer than 3 points
/// (a line needs a dof to test it), a non-positive error or a degenerate ν
/// range.
fn kappa_fit(nu: &[f64], ratio: &[f64], err: &[f64]) -> Option<KappaCorrection> {
    if nu.len() < 3 {
        return None;
    }
    let e = extrapolate(nu, ratio, err, 1)?;
    let v = &e.covariance;
    Some(KappaCorrection {
        c0: e.coefficients[0],
        c1: e.coefficients[1],
        cov: [[v[0], v[1]], [v[2], v[3]]],
        chi2: e.chi2,
        dof: e.dof,
    })
}

/// [`evaluate`], with the kappa-md models' correction `given` instead of
/// fitted in the run.
///
/// # Errors
/// As [`evaluate`]; [`CompareError::NoKappaFit`] when a kappa-md model
/// has no correction to use (too few bulk edges).
pub fn evaluate_with_kappa(
    cfg: &MdConfig,
    md: &MdResult,
    models: &[HydroModel],
    given: Option<KappaCorrection>,
) -> Result<(Comparison, Vec<ProfileRows>), CompareError> {
    let &Domain::Annulus { r_int, omega, .. } = cfg.domain() else {
        return Err(RunError::Contract("compare-hydro needs an annulus".into()).into());
    };
    let setting = setting_of(cfg);
    let t_wall = t_wall_of(cfg);
    let map = centre_accessible(r_int, omega, cfg.mu(), cfg.n());
    let obs = MdProfiles::of(md)?;
    let nb = obs.dens.r.len();
    if nb < 3 {
        return Err(RunError::Contract("fewer than 3 radial bins".into()).into());
    }
    let kept: Vec<usize> = (1..nb - 1).collect();
    let pn = crate::units::N_CLOSE * t_wall;
    let side = MdSide {
        dens: obs.dens,
        temp: obs.temp,
        pressure_md: bulk_pressure(obs.dens, obs.pressure_profile, &kept, pn)?,
        t_gas_wall: t_gas_wall(obs.temp, nb, setting, &map, t_wall),
        kept,
    };
    let transport = md.observables.transport.as_ref().and_then(|tr| {
        transport::compare(tr, obs.dens, obs.temp, cfg.mu(), (r_int, omega * r_int))
    });
    let kappa = if models.iter().any(|m| m.kappa == Kappa::Measured) {
        Some(kappa_of(given, transport.as_ref())?)
    } else {
        None
    };
    let mu_wall = mu_wall_of(cfg);
    let solver = Solver {
        params: hydro_params(cfg, &map, setting, mu_wall)?,
        map,
        mu: cfg.mu(),
        mu_wall,
        side,
    };
    let mut out = Vec::new();
    let mut rows = Vec::new();
    for m in models {
        let c = kappa.filter(|_| m.kappa == Kappa::Measured);
        let (mut cmp, n_hydro, t_hydro) = solver.solve(m, c.map(|c| c.0))?;
        if let Some((c, source)) = c {
            cmp.kappa = Some(solver.kappa_feedback(m, c, source)?);
        }
        out.push(cmp);
        rows.push(ProfileRows {
            r: obs.dens.r.clone(),
            n_hydro,
            t_hydro,
        });
    }
    Ok((
        Comparison {
            setting: setting.name().into(),
            n: cfg.n(),
            mu: cfg.mu(),
            r_int,
            omega,
            t_wall,
            mapping: map,
            bins: nb,
            collisions: md.collisions,
            md_seconds: md.seconds,
            models: out,
            pressure_wall_elastic: wall_pressure(obs.pressure, setting, pn),
            wall_loss_fraction_md: wall_loss_fraction_md(md),
            transport,
            mu_wall,
        },
        rows,
    ))
}

/// The MD observables a comparison reads, each one required.
struct MdProfiles<'a> {
    /// The density profile.
    dens: &'a RadialProfile,
    /// The temperature profile.
    temp: &'a RadialProfile,
    /// The pressure observable (its wall fluxes).
    pressure: &'a crate::md::observables::pressure::PressureResult,
    /// Its profile.
    pressure_profile: &'a RadialProfile,
}

/// A [`RunError::Contract`] naming an observable the MD result lacks.
fn missing_observable(what: &str) -> RunError {
    RunError::Contract(format!("no {what} in the MD result"))
}

/// The density and temperature profiles of a run's observables, or a
/// [`RunError::Contract`] naming the first one missing.
pub fn density_and_temperature(
    o: &Observables,
) -> Result<(&RadialProfile, &RadialProfile), RunError> {
    let dens = &o
        .profile
        .as_ref()
        .ok_or_else(|| missing_observable("profile"))?
        .profile;
    let temp = o
        .temperature
        .as_ref()
        .and_then(|t| t.profile.as_ref())
        .ok_or_else(|| missing_observable("temperature profile"))?;
    Ok((dens, temp))
}

impl<'a> MdProfiles<'a> {
    /// The profiles of `md`, or a [`RunError::Contract`] naming the first
    /// one missing.
    fn of(md: &'a MdResult) -> Result<Self, CompareError> {
        let missing = |w: &str| -> CompareError { missing_observable(w).into() };
        let o = &md.observables;
        let (dens, temp) = density_and_temperature(o)?;
        let pressure = o.pressure.as_ref().ok_or_else(|| missing("pressure"))?;
        let pressure_profile = pressure
            .profile
            .as_ref()
            .ok_or_else(|| missing("pressure profile"))?;
        Ok(MdProfiles {
            dens,
            temp,
            pressure,
            pressure_profile,
        })
    }
}

/// Bulk MD pressure in units of `pn` = n_c T_w: the area-weighted average
/// of the pressure profile over the `kept` bins.
fn bulk_pressure(
    dens: &RadialProfile,
    pres: &RadialProfile,
    kept: &[usize],
    pn: f64,
) -> Result<Measured, CompareError> {
    let area = |i: usize| {
        let (a, b) = (dens.r_edges[i], dens.r_edges[i + 1]);
        b * b - a * a
    };
    let (mut pw, mut pe, mut aw) = (0.0, 0.0, 0.0);
    for &i in kept {
        if let Some((v, e)) = bin_values(pres, i) {
            pw += area(i) * v;
            pe += area(i) * e;
            aw += area(i);
        }
    }
    if aw <= 0.0 {
        return Err(RunError::Contract("no usable pressure bin in the MD result".into()).into());
    }
    Ok(Measured {
        value: pw / aw / pn,
        error: pe / aw / pn,
    })
}

/// MD momentum flux on the non-thermal wall, in units of `pn` = n_c T_w.
fn wall_pressure(
    pressure: &crate::md::observables::pressure::PressureResult,
    setting: WallSetting,
    pn: f64,
) -> Option<Measured> {
    match setting {
        WallSetting::Main => pressure.wall_outer.as_ref(),
        WallSetting::Swapped => pressure.wall_inner.as_ref(),
    }
    .map(|s| Measured {
        value: s.value / pn,
        error: s.error / pn,
    })
}

/// MD T/T_w extrapolated to the thermal wall (the centre-accessible
/// radius): a weighted line through the [`WALL_FIT_BINS`] non-contact bins
/// next to it (of `nb`); NaN when the fit fails.
fn t_gas_wall(
    temp: &RadialProfile,
    nb: usize,
    setting: WallSetting,
    map: &CentreMapping,
    t_wall: f64,
) -> Measured {
    let (wall_r, wall_bins): (f64, Vec<usize>) = match setting {
        WallSetting::Main => (map.r_unit, (1..=WALL_FIT_BINS.min(nb - 2)).collect()),
        WallSetting::Swapped => (
            map.r_unit * map.omega,
            (nb.saturating_sub(1 + WALL_FIT_BINS).max(1)..nb - 1).collect(),
        ),
    };
    let mut fx = Vec::new();
    let mut fy = Vec::new();
    let mut fe = Vec::new();
    for &i in &wall_bins {
        if let Some((v, e)) = bin_values(temp, i) {
            fx.push(temp.r[i] - wall_r);
            fy.push(v / t_wall);
            fe.push(e / t_wall);
        }
    }
    weighted_line(&fx, &fy, &fe)
        .map(|(a, _, sa, _, _)| Measured {
            value: a,
            error: sa,
        })
        .unwrap_or(Measured {
            value: f64::NAN,
            error: f64::NAN,
        })
}

/// The hydrostatic parameters of the mapped run (Ω', Λ', the wall setting,
/// the run's perturbation, and the inelastic wall's loss group if any).
fn hydro_params(
    cfg: &MdConfig,
    map: &CentreMapping,
    setting: WallSetting,
    mu_wall: Option<f64>,
) -> Result<HydroParams, CompareError> {
    let mut p =
        HydroParams::new(map.omega, map.lambda, setting)?.with_perturbation(cfg.perturbation());
    if let Some(mw) = mu_wall {
        p = p.with_wall_loss(crate::hydro::wall::loss_group(mw, map.r_unit)?)?;
    }
    Ok(p)
}

/// MD share of the dissipated power lost at the inelastic wall (runs that
/// observed `transport`).
fn wall_loss_fraction_md(md: &MdResult) -> Option<Measured> {
    md.observables
        .transport
        .as_ref()
        .and_then(|t| t.wall_loss_fraction.as_ref())
        .map(|f| Measured {
            value: f.value,
            error: f.error,
        })
}

/// The MD side of every model's comparison.
struct MdSide<'a> {
    /// The density profile.
    dens: &'a RadialProfile,
    /// The temperature profile.
    temp: &'a RadialProfile,
    /// The bins compared (all but the contact bins).
    kept: Vec<usize>,
    /// Bulk MD pressure, n_c T_w units.
    pressure_md: Measured,
    /// MD T/T_w extrapolated to the thermal wall.
    t_gas_wall: Measured,
}

/// One hydrostatic solve per model (and per κ correction), compared with
/// the MD side.
struct Solver<'a> {
    /// The mapped hydrostatic parameters.
    params: HydroParams,
    /// The centre-accessible mapping.
    map: CentreMapping,
    /// μ of the run.
    mu: f64,
    /// μ_w of the inelastic wall, if any.
    mu_wall: Option<f64>,
    /// What the models are compared with.
    side: MdSide<'a>,
}

impl Solver<'_> {
    /// Model `m`'s state with κ correction `c`, compared with the MD side;
    /// also its per-bin n/n_c and T/T_w.
    fn solve(
        &self,
        m: &HydroModel,
        c: Option<KappaCorrection>,
    ) -> Result<(ModelComparison, Vec<f64>, Vec<f64>), CompareError> {
        let s = &self.side;
        let t0 = Instant::now();
        let scale = PhysicalScale {
            mu: self.mu,
            r_unit: self.map.r_unit,
            t_wall: 1.0,
            kappa: c,
        };
        let st = model::solve_from_f(*m, &self.params, self.map.f, Some(scale), RTOL)?;
        let (nh, th) = bin_averages(&st, s.dens, self.map.r_unit);
        let seconds = t0.elapsed().as_secs_f64();
        let cmp = compare_one(
            m,
            &st,
            s.dens,
            s.temp,
            &s.kept,
            &nh,
            &th,
            s.pressure_md,
            s.t_gas_wall,
            seconds,
        )?;
        let cmp = ModelComparison {
            wall_loss_fraction: self.mu_wall.map(|_| st.wall_loss_fraction),
            ..cmp
        };
        Ok((cmp, nh, th))
    }

    /// The residuals' errors from κ correction `c`'s covariance: central
    /// differences at ±1σ along each principal axis, in quadrature.
    fn kappa_feedback(
        &self,
        m: &HydroModel,
        c: KappaCorrection,
        source: &'static str,
    ) -> Result<KappaFeedback, CompareError> {
        let (mut sl, mut st, mut sp) = (0.0f64, 0.0f64, 0.0f64);
        for (plus, minus) in c.principal_shifts() {
            let (a, b) = (self.solve(m, Some(plus))?.0, self.solve(m, Some(minus))?.0);
            sl += (0.5 * (a.l2_rel - b.l2_rel)).powi(2);
            st += (0.5 * (a.t_l2_rel - b.t_l2_rel)).powi(2);
            sp += (0.5 * (a.pressure_ratio.value - b.pressure_ratio.value)).powi(2);
        }
        Ok(KappaFeedback {
            correction: c,
            source,
            l2_rel_model_error: sl.sqrt(),
            t_l2_rel_model_error: st.sqrt(),
            pressure_ratio_model_error: sp.sqrt(),
        })
    }
}

/// Area average of n/n_c = 1/z and density-weighted average of T/T_w over
/// each bin (composite Simpson, 16 panels, in physical r).
fn bin_averages(st: &ModelState, dens: &RadialProfile, r_unit: f64) -> (Vec<f64>, Vec<f64>) {
    let om = st.state.params().omega();
    let panels = 16;
    let nb = dens.r.len();
    let mut nh = Vec::with_capacity(nb);
    let mut th = Vec::with_capacity(nb);
    for i in 0..nb {
        let (a, b) = (dens.r_edges[i], dens.r_edges[i + 1]);
        let h = (b - a) / panels as f64;
        let (mut sa, mut sn, mut snt) = (0.0, 0.0, 0.0);
        for k in 0..=panels {
            let w = if k == 0 || k == panels {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let r = a + k as f64 * h;
            let rs = (r / r_unit).clamp(1.0, om);
            let n = 1.0 / st.state.z(rs);
            sa += w * r;
            sn += w * r * n;
            snt += w * r * n * st.temperature(rs);
        }
        nh.push(sn / sa);
        th.push(snt / sn);
    }
    (nh, th)
}

#[allow(clippy::too_many_arguments)]
fn compare_one(
    m: &HydroModel,
    st: &ModelState,
    dens: &RadialProfile,
    temp: &RadialProfile,
    kept: &[usize],
    nh: &[f64],
    th: &[f64],
    pressure_md: Measured,
    t_gas_wall: Measured,
    seconds: f64,
) -> Result<ModelComparison, CompareError> {
    let (mut s2, mut s2e, mut snoise, mut ssig, mut k) = (0.0, 0.0, 0.0, 0.0, 0usize);
    let (mut max_rel, mut max_err, mut max_r) = (0.0f64, 0.0, f64::NAN);
    for &i in kept {
        let Some((v, e)) = bin_values(dens, i) else {
            continue;
        };
        let d = v / nh[i] - 1.0;
        let sd = e / nh[i];
        s2 += d * d;
        s2e += (d * sd).powi(2);
        snoise += sd * sd;
        if e > 0.0 {
            ssig += ((v - nh[i]) / e).powi(2);
        }
        if d.abs() > max_rel {
            max_rel = d.abs();
            max_err = sd;
            max_r = dens.r[i];
        }
        k += 1;
    }
    if k < 3 {
        return Err(RunError::Contract("fewer than 3 usable density bins".into()).into());
    }
    let kf = k as f64;
    let l2 = (s2 / kf).sqrt();
    let (mut t2, mut t2e, mut kt) = (0.0, 0.0, 0usize);
    for &i in kept {
        if let Some((v, e)) = bin_values(temp, i) {
            let d = v / th[i] - 1.0;
            t2 += d * d;
            t2e += (d * e / th[i]).powi(2);
            kt += 1;
        }
    }
    let tl2 = if kt > 0 {
        (t2 / kt as f64).sqrt()
    } else {
        f64::NAN
    };
    let ratio = pressure_md.value / st.pressure;
    Ok(ModelComparison {
        model: m.name(),
        l2_rel: l2,
        l2_rel_error: if l2 > 0.0 {
            s2e.sqrt() / (kf * l2)
        } else {
            0.0
        },
        l2_rel_debiased: ((s2 - snoise) / kf).max(0.0).sqrt(),
        l2_sigma: (ssig / kf).sqrt(),
        max_rel,
        max_rel_error: max_err,
        max_rel_r: max_r,
        t_l2_rel: tl2,
        t_l2_rel_error: if tl2 > 0.0 {
            t2e.sqrt() / (kt as f64 * tl2)
        } else {
            0.0
        },
        pressure_md,
        pressure_hydro: st.pressure,
        pressure_ratio: Measured {
            value: ratio,
            error: pressure_md.error / st.pressure,
        },
        t_gas_wall,
        t_jump_predicted: st.t_jump,
        jump_length: st.jump_length,
        lambda_eff: st.lambda_eff,
        seconds,
        kappa: None,
        wall_loss_fraction: None,
    })
}

/// Human-readable table of a comparison.
pub fn table(c: &Comparison) -> String {
    let mut s = format!(
        "compare-hydro ({} setting, N = {}, μ = {}, R_int = {}, Ω = {}; mapped R' = {}, Ω' = {:.5}, Λ' = {:.3}, f' = {:.5}; {} bins, contact bins excluded)\n",
        c.setting,
        c.n,
        c.mu,
        c.r_int,
        c.omega,
        c.mapping.r_unit,
        c.mapping.omega,
        c.mapping.lambda,
        c.mapping.f,
        c.bins
    );
    s += &format!(
        "{:<18} {:>16} {:>9} {:>16} {:>8} {:>16} {:>10} {:>16} {:>16} {:>9}\n",
        "model",
        "l2_rel",
        "l2_sigma",
        "max_rel",
        "t_l2_rel",
        "pressure_md",
        "p_hydro",
        "p_ratio",
        "t_gas_wall",
        "t_jump"
    );
    for m in &c.models {
        s += &format!(
            "{:<18} {:>8.4}±{:<7.4} {:>9.2} {:>8.4}±{:<7.4} {:>8.4} {:>8.5}±{:<7.5} {:>10.5} {:>8.4}±{:<7.4} {:>8.4}±{:<7.4} {:>9.4}\n",
            m.model,
            m.l2_rel,
            m.l2_rel_error,
            m.l2_sigma,
            m.max_rel,
            m.max_rel_error,
            m.t_l2_rel,
            m.pressure_md.value,
            m.pressure_md.error,
            m.pressure_hydro,
            m.pressure_ratio.value,
            m.pressure_ratio.error,
            m.t_gas_wall.value,
            m.t_gas_wall.error,
            m.t_jump_predicted
        );
    }
    for m in &c.models {
        if let Some(k) = &m.kappa {
            let c = &k.correction;
            s += &format!(
                "{}: κ = c(ν) κ_Enskog, c(ν) = {:.4} ± {:.4} + ({:.4} ± {:.4}) ν ({}, χ² = {:.1} for {} dof); from the fit's covariance: l2_rel ± {:.4}, t_l2_rel ± {:.4}, p_ratio ± {:.4}\n",
                m.model,
                c.c0,
                c.cov[0][0].sqrt(),
                c.c1,
                c.cov[1][1].sqrt(),
                k.source,
                c.chi2,
                c.dof,
                k.l2_rel_model_error,
                k.t_l2_rel_model_error,
                k.pressure_ratio_model_error
            );
        }
    }
    if let Some(mw) = c.mu_wall {
        let md = c
            .wall_loss_fraction_md
            .map_or("not observed (add transport)".into(), |f| {
                format!("{:.4} ± {:.4}", f.value, f.error)
            });
        let models: Vec<String> = c
            .models
            .iter()
            .filter_map(|m| m.wall_loss_fraction.map(|w| format!("{} {w:.4}", m.model)))
            .collect();
        s += &format!(
            "inelastic wall μ_w = {mw}: share of the injected energy it absorbs: MD {md}; {}\n",
            models.join(", ")
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::kappa_fit;

    /// A line through noiseless points is recovered; its covariance is
    /// that of the normal equations, and the principal shifts reproduce it:
    /// Σ_k v_k v_kᵀ = cov.
    #[test]
    fn fit_recovers_a_line_and_shifts_span_the_covariance() {
        let nu = [0.1, 0.2, 0.3, 0.4];
        let y: Vec<f64> = nu.iter().map(|x| 1.2 - 0.5 * x).collect();
        let e = [0.02; 4];
        let c = kappa_fit(&nu, &y, &e).unwrap();
        assert!((c.c0 - 1.2).abs() < 1e-12 && (c.c1 + 0.5).abs() < 1e-12);
        assert_eq!(c.dof, 2);
        // σ(c(ν̄)) at the weighted mean ν̄ = 0.25 is σ/√n.
        assert!((c.error_at(0.25) - 0.01).abs() < 1e-12);
        let mut sum = [[0.0; 2]; 2];
        for (p, m) in c.principal_shifts() {
            let v = [p.c0 - c.c0, p.c1 - c.c1];
            assert!((m.c0 - c.c0 + v[0]).abs() < 1e-15);
            for (row, va) in sum.iter_mut().zip(v) {
                for (x, vb) in row.iter_mut().zip(v) {
                    *x += va * vb;
                }
            }
        }
        for (row, crow) in sum.iter().zip(&c.cov) {
            for (x, cx) in row.iter().zip(crow) {
                assert!((x - cx).abs() < 1e-12 * c.cov[1][1]);
            }
        }
        assert!(kappa_fit(&nu[..2], &y[..2], &e[..2]).is_none());
    }
}
