//! The large-Λ scaling of the most unstable mode: `k_max(Λ)` at fixed Ω
//! fitted by `k_max = a + b Λ^½` (the paper's Fig. 9), with the log-log
//! slope (→ ½).
use super::HydroError;
use super::annular::HydroParams;
use super::annular::WallSetting;
use super::error::not_converged;
use super::stability::kmax;
use crate::InvalidParameter;
use crate::perturb::Perturbation;
use crate::stats::line_fit;

/// `k_max(Λ)` at fixed Ω fitted by `k_max = a + b Λ^½`, and the log-log slope.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingFit {
    /// `(Λ, k_max, f at the maximum)` per requested Λ, in input order.
    pub points: Vec<(f64, f64, f64)>,
    /// Intercept `a` of the least-squares line `k_max = a + b Λ^½`.
    pub a: f64,
    /// Slope `b`.
    pub b: f64,
    /// Least-squares slope of `ln k_max` against `ln Λ` over all points
    /// (→ ½ at large Λ).
    pub loglog_slope: f64,
    /// Local log-log slopes between consecutive points (sorted by Λ).
    pub local_slopes: Vec<f64>,
}

/// [`kmax`] at each `Λ` of `lambdas` and the fit `k_max = a + b Λ^½`
/// (paper, Fig. 2 inset: `k_max ∝ Λ^½` at large Λ).
///
/// # Errors
/// [`HydroError::Invalid`] for fewer than two distinct Λ, a Λ not finite
/// and positive, or bad Ω; [`HydroError::NoConvergence`] if some `k_max`
/// is 0 (no instability: no scaling to fit); errors of [`kmax`].
pub fn kmax_scaling(
    omega: f64,
    setting: WallSetting,
    lambdas: &[f64],
    rtol: f64,
) -> Result<ScalingFit, HydroError> {
    kmax_scaling_with(omega, setting, Perturbation::None, lambdas, rtol)
}

/// [`kmax_scaling`] under a test-only `perturbation`, which every
/// `HydroParams` of the fit carries.
///
/// # Errors
/// As [`kmax_scaling`].
pub fn kmax_scaling_with(
    omega: f64,
    setting: WallSetting,
    perturbation: Perturbation,
    lambdas: &[f64],
    rtol: f64,
) -> Result<ScalingFit, HydroError> {
    let mut sorted: Vec<f64> = lambdas.to_vec();
    for &l in &sorted {
        InvalidParameter::check_gt(crate::Param::Lambda, l, 0.0, "Λ > 0 (finite)")?;
    }
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    if sorted.len() < 2 {
        return Err(InvalidParameter::new(
            "lambdas",
            format!("{lambdas:?}"),
            "at least two distinct Λ > 0",
        )
        .into());
    }
    let mut points = Vec::with_capacity(lambdas.len());
    for &l in lambdas {
        let p = HydroParams::new(omega, l, setting)?.with_perturbation(perturbation);
        let km = kmax(&p, rtol)?;
        if km.k <= 0.0 {
            return Err(not_converged(
                "k_max scaling",
                rtol,
                format!("no unstable mode at Λ = {l} (k_max = 0)"),
            ));
        }
        points.push((l, km.k, km.f));
    }
    let sq: Vec<f64> = points.iter().map(|p| p.0.sqrt()).collect();
    let ks: Vec<f64> = points.iter().map(|p| p.1).collect();
    let (a, b) = line_fit(&sq, &ks);
    let ll: Vec<f64> = points.iter().map(|p| p.0.ln()).collect();
    let lk: Vec<f64> = ks.iter().map(|k| k.ln()).collect();
    let (_, loglog_slope) = line_fit(&ll, &lk);
    let mut by_lambda = points.clone();
    by_lambda.sort_by(|x, y| x.0.total_cmp(&y.0));
    by_lambda.dedup_by(|x, y| x.0 == y.0);
    let local_slopes = by_lambda
        .windows(2)
        .map(|w| (w[1].1 / w[0].1).ln() / (w[1].0 / w[0].0).ln())
        .collect();
    Ok(ScalingFit {
        points,
        a,
        b,
        loglog_slope,
        local_slopes,
    })
}

// ===========================================================================
// Brent's localmin
// ===========================================================================
