//! `mode`: the complex first Fourier mode of the disk angles,
//! `a₁(t) = (1/N) Σ_j e^{iθ_j(t)}`, as a time series, and the decay time of
//! its autocorrelation (issue 16: Onsager regression against the
//! hydrodynamic rate 1/|γ₀(k = 1)|).
//!
//! ```text
//! C(ℓ) = Re Σ_t a₁(t) a₁*(t + ℓΔt) / Σ_t |a₁(t)|²          (lags ℓ ≥ 0, no mean removed:
//!                                                          ⟨a₁⟩ = 0 by rotational symmetry)
//! τ     = −1/slope of ln C(ℓΔt) against ℓΔt, least squares over the
//!         window C_HI ≥ C ≥ C_LO (after the fast, non-exponential start,
//!         before the noise floor)
//! ```
//! `|a₁|² = A₁²/(4a₀²)` in the paper's normalisation
//! ([`super::spectrum`]). τ is fitted on the C of the whole series; its
//! error is the jackknife over `B` consecutive blocks (C recomputed with the
//! pairs that touch block b left out, refitted): a per-block fit would be
//! biased, since a block of a few ten τ has a noise floor of C near C_LO.
//!
//! # References
//! L. Onsager, Phys. Rev. 38, 2265 (1931) (regression of fluctuations);
//! H. Flyvbjerg and H. G. Petersen, J. Chem. Phys. 91, 461 (1989) (blocking).
use crate::md::sample::{Observer, SampleView};

/// Upper end of the fit window in C.
pub const C_HI: f64 = 0.8;
/// Lower end of the fit window in C (above the noise floor of C, which is
/// about `√(2τ/T)` for a block of length T ≫ τ).
pub const C_LO: f64 = 0.25;

/// Collects `(t, a₁)` per sample (radians measured from the annulus centre
/// at the origin).
#[derive(Debug, Clone, Default)]
pub struct ModeObserver {
    /// Sample times.
    pub times: Vec<f64>,
    /// `(Re a₁, Im a₁)` per sample.
    pub a1: Vec<[f64; 2]>,
}

impl Observer for ModeObserver {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        let (mut c, mut s) = (0.0, 0.0);
        for p in view.positions {
            let r = p[0].hypot(p[1]);
            if r > 0.0 {
                c += p[0] / r;
                s += p[1] / r;
            }
        }
        let n = view.n as f64;
        self.times.push(view.time);
        self.a1.push([c / n, s / n]);
    }
}

/// `C(ℓ)` for `ℓ = 0 … max_lag` (see the module docs); empty if the
/// series is shorter than `max_lag + 2` or identically zero.
pub fn autocorrelation(a: &[[f64; 2]], max_lag: usize) -> Vec<f64> {
    if a.len() < max_lag + 2 {
        return Vec::new();
    }
    let norm: f64 = a.iter().map(|x| x[0] * x[0] + x[1] * x[1]).sum::<f64>() / a.len() as f64;
    if norm <= 0.0 {
        return Vec::new();
    }
    (0..=max_lag)
        .map(|l| {
            let m = a.len() - l;
            let s: f64 = (0..m)
                .map(|t| a[t][0] * a[t + l][0] + a[t][1] * a[t + l][1])
                .sum();
            s / m as f64 / norm
        })
        .collect()
}

/// τ from `C` sampled at spacing `dt`: the least-squares slope of `ln C`
/// over the window `C_HI ≥ C ≥ C_LO`, from the first lag below `C_HI` to
/// the last lag before C first falls below `C_LO`. `None` if the window has
/// fewer than 3 points or C never falls below `C_LO` within the lags given.
pub fn decay_time(c: &[f64], dt: f64) -> Option<f64> {
    let start = c.iter().position(|&x| x <= C_HI)?;
    let end = c.iter().position(|&x| x < C_LO)?;
    if end < start + 3 {
        return None;
    }
    let t: Vec<f64> = (start..end).map(|l| l as f64 * dt).collect();
    let ln_c: Vec<f64> = (start..end).map(|l| c[l].ln()).collect();
    let (_, slope) = crate::stats::line_fit(&t, &ln_c);
    (slope < 0.0).then(|| -1.0 / slope)
}

/// `C(ℓ)` from the pairs `(t, t + ℓ)` with neither index in `skip`.
fn autocorrelation_without(
    a: &[[f64; 2]],
    max_lag: usize,
    skip: std::ops::Range<usize>,
) -> Vec<f64> {
    let keep = |t: usize| !skip.contains(&t);
    let (mut norm, mut cnt) = (0.0, 0usize);
    for (t, x) in a.iter().enumerate().filter(|(t, _)| keep(*t)) {
        let _ = t;
        norm += x[0] * x[0] + x[1] * x[1];
        cnt += 1;
    }
    if cnt == 0 || norm <= 0.0 || a.len() < max_lag + 2 {
        return Vec::new();
    }
    let norm = norm / cnt as f64;
    (0..=max_lag)
        .map(|l| {
            let (mut s, mut m) = (0.0, 0usize);
            for t in 0..a.len() - l {
                if keep(t) && keep(t + l) {
                    s += a[t][0] * a[t + l][0] + a[t][1] * a[t + l][1];
                    m += 1;
                }
            }
            s / m.max(1) as f64 / norm
        })
        .collect()
}

/// τ of the whole series ([`decay_time`]) with its jackknife standard error
/// over `blocks ≥ 2` consecutive blocks, and the leave-one-out values;
/// `None` if the whole-series fit or any leave-one-out fit fails.
pub fn jackknife_decay_time(
    a: &[[f64; 2]],
    dt: f64,
    max_lag: usize,
    blocks: usize,
) -> Option<(f64, f64, Vec<f64>)> {
    let tau = decay_time(&autocorrelation(a, max_lag), dt)?;
    let len = a.len() / blocks.max(2);
    let loo: Option<Vec<f64>> = (0..blocks.max(2))
        .map(|b| {
            decay_time(
                &autocorrelation_without(a, max_lag, b * len..(b + 1) * len),
                dt,
            )
        })
        .collect();
    let loo = loo?;
    let k = loo.len() as f64;
    let mean = loo.iter().sum::<f64>() / k;
    let err = ((k - 1.0) / k * loo.iter().map(|t| (t - mean) * (t - mean)).sum::<f64>()).sqrt();
    Some((tau, err, loo))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// A complex Ornstein–Uhlenbeck (AR(1)) series with known τ: the block
    /// estimate must contain it within 3 standard errors.
    #[test]
    fn decay_time_recovers_a_known_exponential() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
        let (tau, dt, n): (f64, f64, usize) = (50.0, 2.0, 200_000);
        let phi = (-dt / tau).exp();
        let s = (1.0 - phi * phi).sqrt();
        let mut x = [0.0, 0.0];
        let mut a = Vec::with_capacity(n);
        for _ in 0..n {
            // Box–Muller pair
            let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
            let g = (-2.0 * u1.ln()).sqrt();
            x = [
                phi * x[0] + s * g * (std::f64::consts::TAU * u2).cos(),
                phi * x[1] + s * g * (std::f64::consts::TAU * u2).sin(),
            ];
            a.push(x);
        }
        let (m, e, _) = jackknife_decay_time(&a, dt, 200, 10).unwrap();
        assert!((m - tau).abs() < 3.0 * e && e < 0.1 * tau, "τ = {m} ± {e}");
        // the fit window excludes the noise floor: C(ℓ) of the whole series is exponential there
        let c = autocorrelation(&a, 200);
        assert!((c[25] - (-1.0f64).exp()).abs() < 0.05, "C(τ) = {}", c[25]);
        assert!(autocorrelation(&a[..10], 20).is_empty());
    }
}
