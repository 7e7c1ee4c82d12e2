//! Block averaging: means, standard errors and effective sample counts of
//! correlated time series.
//!
//! # Method
//! Flyvbjerg–Petersen blocking. Level 0 is the series itself; level k+1
//! replaces consecutive pairs of level k by their mean (an odd last element
//! is dropped). At each level k with n_k ≥ 2 blocks b_i:
//!
//! ```text
//! s_k²      = (1/n_k) Σ_i (b_i − b̄)²                       (biased variance)
//! γ_k       = (1/n_k) Σ_{i<n_k−1} (b_i − b̄)(b_{i+1} − b̄)    (lag-1 autocovariance)
//! σ_k²      = s_k² / (n_k − 1)                             (squared error of the mean
//!                                                           if blocks were independent)
//! ```
//!
//! # Plateau rule
//! σ_k² rises with k and flattens (the plateau) once the blocks are longer
//! than the correlation time. The level is chosen with Jonsson's automated
//! test: blocks of level k are uncorrelated when their bias-corrected lag-1
//! autocorrelation vanishes; under that hypothesis for all levels ≥ j
//!
//! ```text
//! M_j = Σ_{k=j}^{d−1} n_k [(γ_k + (n_k − 1) s_k² / n_k²) / s_k²]²  ~  χ²(d − j)
//! ```
//!
//! (d = number of levels). The chosen level j* is the smallest j with
//! M_j below the 99 % quantile of χ²(d − j). The standard error is σ_{j*}.
//! The rule stops at the first level whose blocks are statistically
//! uncorrelated, so it keeps many blocks but leaves a small downward bias:
//! for AR(1) with τ_int = 9.5 and N = 2¹⁸ it picks 128-sample blocks and
//! returns 0.94 × the analytic error (the blocked-variance bias at that
//! block length is −4 % in the error, the rest is scatter).
//!
//! The estimate is flagged **unreliable** (`reliable = false`) when no level
//! passes the test (then the last level, with 2–3 blocks, is reported: a
//! lower bound of the true error, not an estimate) or when fewer than
//! [`MIN_PLATEAU_BLOCKS`] blocks remain at j*. Callers must propagate the
//! flag; it is never silently dropped.
//!
//! # Effective samples and autocorrelation time
//! ```text
//! s²      = N s_0² / (N − 1)                (unbiased variance of the series)
//! n_eff   = s² / σ_{j*}²                    (≈ N for i.i.d. data)
//! τ_int   = N / (2 n_eff)                   (Sokal's convention: τ_int = ½ + Σ_{t≥1} ρ(t),
//!                                            so σ_mean² = 2 τ_int s² / N; i.i.d. → ½)
//! ```
//! A constant series has error 0, n_eff = N, τ_int = ½ (exactly known
//! mean). If the error vanishes for a non-constant series (perfectly
//! anticorrelated pairs) n_eff is reported as N (conservative).
//!
//! # References
//! * H. Flyvbjerg and H. G. Petersen, J. Chem. Phys. 91, 461 (1989).
//! * M. Jonsson, Phys. Rev. E 98, 043304 (2018), "Standard error estimation
//!   by an automated blocking method".
//! * A. D. Sokal, "Monte Carlo methods in statistical mechanics" (1996)
//!   for τ_int.
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Fewer blocks than this at the plateau level make an estimate unreliable.
pub const MIN_PLATEAU_BLOCKS: usize = 16;

/// Confidence of Jonsson's plateau test.
const PLATEAU_CONFIDENCE: f64 = 0.99;

/// Why a statistic cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// Fewer than two samples: no error can be estimated.
    #[error("series too short for an error estimate: {len} samples (need at least {need})")]
    TooShort {
        /// Length of the series.
        len: usize,
        /// Minimum length.
        need: usize,
    },
    /// A NaN or infinite sample.
    #[error("non-finite sample {value} at index {index}")]
    NonFinite {
        /// Index of the first bad sample.
        index: usize,
        /// Its value, as text.
        value: String,
    },
    /// The denominator of a ratio estimate has zero mean.
    #[error("ratio estimate with a zero-mean denominator")]
    ZeroDenominator,
}

/// A block-averaged estimate of the mean of a time series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Sample mean of the whole series.
    pub mean: f64,
    /// Standard error of the mean at the plateau level.
    pub error: f64,
    /// Effective number of independent samples, s² / error².
    pub n_eff: f64,
    /// Integrated autocorrelation time in samples, N / (2 n_eff).
    pub tau_int: f64,
    /// False when no plateau was found or it has fewer than
    /// [`MIN_PLATEAU_BLOCKS`] blocks.
    pub reliable: bool,
    /// Number of samples N.
    pub samples: usize,
    /// Blocking level chosen (block length 2^level samples).
    pub level: usize,
    /// Number of blocks at the chosen level.
    pub blocks: usize,
}

/// One level of the blocking transformation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BlockLevel {
    /// Number of blocks n_k.
    pub blocks: usize,
    /// σ_k, the standard error if these blocks were independent.
    pub error: f64,
    /// Uncertainty of σ_k itself, σ_k / √(2 (n_k − 1)).
    pub error_of_error: f64,
    /// Bias-corrected lag-1 autocorrelation of the blocks.
    pub lag1: f64,
}

/// The blocking table (Flyvbjerg–Petersen), level 0 first. Useful to plot
/// the plateau. Needs `x.len() ≥ 2` and finite samples.
///
/// # Errors
/// [`StatsError::TooShort`], [`StatsError::NonFinite`].
pub fn blocking_table(x: &[f64]) -> Result<Vec<BlockLevel>, StatsError> {
    check_series(x)?;
    Ok(levels(x)
        .into_iter()
        .map(|l| BlockLevel {
            blocks: l.n,
            error: (l.s2 / (l.n as f64 - 1.0)).sqrt(),
            error_of_error: (l.s2 / (l.n as f64 - 1.0)).sqrt() / (2.0 * (l.n as f64 - 1.0)).sqrt(),
            lag1: l.corrected_lag1(),
        })
        .collect())
}

/// Block-averaged mean and standard error of `x` (see the module doc for
/// the plateau rule and the definitions of n_eff and τ_int).
///
/// # Errors
/// [`StatsError::TooShort`] for fewer than 2 samples,
/// [`StatsError::NonFinite`] for a NaN or infinite sample.
pub fn block_average(x: &[f64]) -> Result<Estimate, StatsError> {
    check_series(x)?;
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let lv = levels(x);
    let s2_0 = lv[0].s2;
    if s2_0 == 0.0 {
        return Ok(Estimate {
            mean,
            error: 0.0,
            n_eff: n as f64,
            tau_int: 0.5,
            reliable: true,
            samples: n,
            level: 0,
            blocks: n,
        });
    }
    let d = lv.len();
    // M_j for j = d−1 down to 0 (cumulative sum from the top level).
    let mut m = vec![0.0; d];
    let mut acc = 0.0;
    for k in (0..d).rev() {
        let r = lv[k].corrected_lag1();
        acc += lv[k].n as f64 * r * r;
        m[k] = acc;
    }
    let mut chosen = None;
    for (j, &mj) in m.iter().enumerate() {
        if mj < chi2_quantile(PLATEAU_CONFIDENCE, (d - j) as f64) {
            chosen = Some(j);
            break;
        }
    }
    let plateau_found = chosen.is_some();
    let level = chosen.unwrap_or(d - 1);
    let l = &lv[level];
    let var_mean = l.s2 / (l.n as f64 - 1.0);
    let error = var_mean.sqrt();
    let s2 = s2_0 * n as f64 / (n as f64 - 1.0);
    let n_eff = if var_mean > 0.0 {
        s2 / var_mean
    } else {
        n as f64
    };
    Ok(Estimate {
        mean,
        error,
        n_eff,
        tau_int: n as f64 / (2.0 * n_eff),
        reliable: plateau_found && l.n >= MIN_PLATEAU_BLOCKS,
        samples: n,
        level,
        blocks: l.n,
    })
}

/// Estimate of a ratio of means R = ⟨a⟩ / ⟨b⟩ from paired series, with the
/// error of the delta method: the block-averaged error of the linearised
/// series y_i = (a_i − R b_i) / ⟨b⟩ (whose mean is zero by construction).
/// `n_eff`, `tau_int`, `reliable` are those of y.
///
/// # Errors
/// As [`block_average`]; [`StatsError::ZeroDenominator`] if ⟨b⟩ = 0;
/// [`StatsError::TooShort`] if the lengths differ (the shorter length is
/// reported).
pub fn ratio_estimate(a: &[f64], b: &[f64]) -> Result<Estimate, StatsError> {
    if a.len() != b.len() {
        return Err(StatsError::TooShort {
            len: a.len().min(b.len()),
            need: a.len().max(b.len()),
        });
    }
    check_series(a)?;
    check_series(b)?;
    let n = a.len() as f64;
    let ma = a.iter().sum::<f64>() / n;
    let mb = b.iter().sum::<f64>() / n;
    if mb == 0.0 {
        return Err(StatsError::ZeroDenominator);
    }
    let r = ma / mb;
    let y: Vec<f64> = a.iter().zip(b).map(|(ai, bi)| (ai - r * bi) / mb).collect();
    let e = block_average(&y)?;
    Ok(Estimate { mean: r, ..e })
}

/// The block-averaged estimate on a leading part of a series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrefixEstimate {
    /// Fraction of the series used (¼, ½ or 1).
    pub fraction: f64,
    /// Number of leading samples used, ⌈fraction · N⌉.
    pub samples: usize,
    /// The estimate on those samples.
    pub estimate: Estimate,
}

/// Estimates on the first ¼, ½ and all of `x`: the error against run time.
/// For a well-sampled stationary series the error falls like
/// 1/√fraction; an error that does not fall signals drift or too short a
/// run.
///
/// # Errors
/// As [`block_average`] on the ¼ prefix (needs `x.len() ≥ 5`).
pub fn error_vs_length(x: &[f64]) -> Result<Vec<PrefixEstimate>, StatsError> {
    [0.25, 0.5, 1.0]
        .iter()
        .map(|&fraction| {
            let samples = ((fraction * x.len() as f64).ceil() as usize).min(x.len());
            Ok(PrefixEstimate {
                fraction,
                samples,
                estimate: block_average(&x[..samples])?,
            })
        })
        .collect()
}

fn check_series(x: &[f64]) -> Result<(), StatsError> {
    if x.len() < 2 {
        return Err(StatsError::TooShort {
            len: x.len(),
            need: 2,
        });
    }
    if let Some((index, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(StatsError::NonFinite {
            index,
            value: v.to_string(),
        });
    }
    Ok(())
}

/// Moments of one blocking level.
struct Level {
    n: usize,
    s2: f64,
    gamma: f64,
}

impl Level {
    /// (γ + (n−1) s²/n²) / s²: the lag-1 autocorrelation with the O(1/n)
    /// bias of a mean-subtracted estimator removed; 0 for a level whose
    /// blocks are all equal.
    fn corrected_lag1(&self) -> f64 {
        if self.s2 > 0.0 {
            (self.gamma + (self.n as f64 - 1.0) * self.s2 / (self.n as f64).powi(2)) / self.s2
        } else {
            0.0
        }
    }
}

fn levels(x: &[f64]) -> Vec<Level> {
    let mut out = Vec::new();
    let mut b: Vec<f64> = x.to_vec();
    while b.len() >= 2 {
        let n = b.len();
        let mu = b.iter().sum::<f64>() / n as f64;
        let s2 = b.iter().map(|v| (v - mu).powi(2)).sum::<f64>() / n as f64;
        let gamma = b.windows(2).map(|w| (w[0] - mu) * (w[1] - mu)).sum::<f64>() / n as f64;
        out.push(Level { n, s2, gamma });
        b = b.chunks_exact(2).map(|p| 0.5 * (p[0] + p[1])).collect();
    }
    out
}

/// The `p` quantile of χ²(dof); `dof ≥ 1`.
fn chi2_quantile(p: f64, dof: f64) -> f64 {
    match ChiSquared::new(dof) {
        Ok(c) => c.inverse_cdf(p),
        // dof ≥ 1 always here; keep a safe fallback rather than a panic.
        Err(_) => f64::INFINITY,
    }
}

/// Least-squares line `y = a + b x`.
pub fn line_fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let b = sxy / sxx;
    (my - b * mx, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_fit_is_exact_on_a_line() {
        let (a, b) = line_fit(&[1.0, 2.0, 4.0], &[3.0, 5.0, 9.0]);
        assert!((a - 1.0).abs() < 1e-14 && (b - 2.0).abs() < 1e-14);
    }
    use crate::rng::{Purpose, stream, uniform_open0};

    fn gaussians(seed: u64, n: usize) -> Vec<f64> {
        let mut r = stream(seed, Purpose::Other(900));
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            // Box–Muller.
            let u1 = uniform_open0(&mut r);
            let u2 = uniform_open0(&mut r);
            let rad = (-2.0 * u1.ln()).sqrt();
            out.push(rad * (2.0 * std::f64::consts::PI * u2).cos());
            out.push(rad * (2.0 * std::f64::consts::PI * u2).sin());
        }
        out.truncate(n);
        out
    }

    /// AR(1) with unit stationary variance: x' = φ x + √(1−φ²) ε.
    fn ar1(seed: u64, n: usize, phi: f64) -> Vec<f64> {
        let e = gaussians(seed, n);
        let mut x = e[0];
        e.iter()
            .map(|&eps| {
                x = phi * x + (1.0 - phi * phi).sqrt() * eps;
                x
            })
            .collect()
    }

    #[test]
    fn iid_gaussian_error_is_sigma_over_sqrt_n() {
        let n = 1 << 16;
        let x = gaussians(1, n);
        let e = block_average(&x).unwrap();
        let expected = 1.0 / (n as f64).sqrt();
        // The estimated error's own relative uncertainty is 1/√(2 n_blocks).
        let rel_unc = 1.0 / (2.0 * e.blocks as f64).sqrt();
        eprintln!("iid: error·√N/σ = {:.4}, {e:?}", e.error / expected);
        assert!(e.reliable);
        assert!(
            (e.error / expected - 1.0).abs() < 4.0 * rel_unc + 0.01,
            "{e:?}"
        );
        assert!(e.mean.abs() < 4.0 * expected);
        assert!((e.tau_int - 0.5).abs() < 0.1, "{e:?}");
        assert!((e.n_eff / n as f64 - 1.0).abs() < 0.2);
    }

    #[test]
    fn ar1_error_matches_analytic() {
        // σ_mean² → (s²/N)(1+φ)/(1−φ); τ_int = ½ (1+φ)/(1−φ) = 9.5 for φ = 0.9.
        let n = 1 << 18;
        let phi = 0.9;
        let x = ar1(2, n, phi);
        let e = block_average(&x).unwrap();
        let expected = ((1.0 + phi) / (1.0 - phi) / n as f64).sqrt();
        let rel_unc = 1.0 / (2.0 * e.blocks as f64).sqrt();
        eprintln!(
            "AR(1) φ=0.9: error/analytic = {:.4}, τ_int = {:.3} (9.5), {e:?}",
            e.error / expected,
            e.tau_int
        );
        assert!(e.reliable, "{e:?}");
        assert!(
            (e.error / expected - 1.0).abs() < 4.0 * rel_unc + 0.05,
            "{e:?} vs {expected}"
        );
        assert!((e.tau_int / 9.5 - 1.0).abs() < 8.0 * rel_unc + 0.1, "{e:?}");
        assert!(e.mean.abs() < 4.0 * expected);
    }

    #[test]
    fn ar1_naive_error_would_be_too_small() {
        // The plateau must lie above level 0: blocking is doing real work.
        let x = ar1(3, 1 << 14, 0.95);
        let e = block_average(&x).unwrap();
        assert!(e.level >= 4, "{e:?}");
        assert!(e.tau_int > 10.0, "{e:?}");
    }

    #[test]
    fn constant_series_is_exact() {
        let e = block_average(&[2.5; 100]).unwrap();
        assert_eq!(e.mean, 2.5);
        assert_eq!(e.error, 0.0);
        assert!(e.reliable);
        assert_eq!(e.n_eff, 100.0);
    }

    #[test]
    fn too_short_series() {
        assert!(matches!(
            block_average(&[1.0]),
            Err(StatsError::TooShort { .. })
        ));
        assert!(matches!(
            block_average(&[]),
            Err(StatsError::TooShort { .. })
        ));
        let e = block_average(&gaussians(4, 12)).unwrap();
        assert!(!e.reliable, "12 samples cannot leave 16 blocks: {e:?}");
        assert!(e.error.is_finite() && e.error > 0.0);
    }

    #[test]
    fn strongly_correlated_short_series_is_unreliable() {
        // τ ≈ 200 samples in a series of 2000: no trustworthy plateau.
        let e = block_average(&ar1(5, 2000, 0.995)).unwrap();
        assert!(!e.reliable, "{e:?}");
    }

    #[test]
    fn non_finite_is_an_error() {
        assert!(matches!(
            block_average(&[1.0, f64::NAN, 2.0]),
            Err(StatsError::NonFinite { index: 1, .. })
        ));
    }

    #[test]
    fn ratio_of_iid_means() {
        // a = 2 + g1, b = 1 + 0.1 g2 independent: R = 2, error ≈ √(1 + 4·0.01)/√N.
        let n = 1 << 14;
        let g1 = gaussians(6, n);
        let g2 = gaussians(7, n);
        let a: Vec<f64> = g1.iter().map(|g| 2.0 + g).collect();
        let b: Vec<f64> = g2.iter().map(|g| 1.0 + 0.1 * g).collect();
        let e = ratio_estimate(&a, &b).unwrap();
        let expected = (1.0f64 + 4.0 * 0.01).sqrt() / (n as f64).sqrt();
        assert!((e.mean - 2.0).abs() < 4.0 * expected);
        assert!((e.error / expected - 1.0).abs() < 0.1, "{e:?}");
        assert_eq!(
            ratio_estimate(&[1.0, 2.0], &[0.0, 0.0]),
            Err(StatsError::ZeroDenominator)
        );
    }

    #[test]
    fn error_falls_with_run_length() {
        let x = ar1(8, 1 << 16, 0.8);
        let v = error_vs_length(&x).unwrap();
        assert_eq!(v.len(), 3);
        assert_eq!(v[2].samples, x.len());
        // error ∝ 1/√fraction within the estimators' own scatter.
        let ratio = v[0].estimate.error / v[2].estimate.error;
        assert!((ratio / 2.0 - 1.0).abs() < 0.3, "{v:?}");
        assert!(error_vs_length(&[1.0, 2.0, 3.0]).is_err());
    }

    #[test]
    fn blocking_table_rises_to_plateau() {
        let t = blocking_table(&ar1(9, 1 << 14, 0.9)).unwrap();
        assert!(t[5].error > 2.0 * t[0].error);
        assert_eq!(t[0].blocks, 1 << 14);
    }
}

pub mod growth;
pub mod two_state;
