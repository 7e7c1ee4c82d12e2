//! `mode`: the complex Fourier modes of the disk angles,
//! `a_k(t) = (1/N) Σ_j e^{ikθ_j(t)}` (k = 1 … K), as time series, and the
//! decay time of the autocorrelation of a₁ (issue 16: Onsager regression against the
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
use super::RunError;
use crate::md::fmath;
use crate::md::sample::{Observer, SampleView};
use serde::{Deserialize, Serialize};

/// Upper end of the fit window in C.
pub const C_HI: f64 = 0.8;
/// Lower end of the fit window in C (above the noise floor of C, which is
/// about `√(2τ/T)` for a block of length T ≫ τ).
pub const C_LO: f64 = 0.25;

/// Collects `(t, a_k)` per sample for k = 1 … K, `a_k = (1/N) Σ_j
/// e^{ikθ_j}` (radians measured from the annulus centre at the origin;
/// `e^{ikθ} = (e^{iθ})^k` by repeated complex multiplication, so a₁ is
/// `(x/r, y/r)` summed).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ModeObserver {
    kmax: usize,
    /// Sample times.
    times: Vec<f64>,
    /// `a[k-1][s] = (Re a_k, Im a_k)`.
    a: Vec<Vec<[f64; 2]>>,
}

impl Default for ModeObserver {
    /// The first mode only (the growth scenes' relaxation series).
    fn default() -> Self {
        Self::new(1)
    }
}

impl ModeObserver {
    /// Modes 1 … `kmax` (≥ 1).
    pub fn new(kmax: usize) -> Self {
        let kmax = kmax.max(1);
        Self {
            kmax,
            times: Vec::new(),
            a: vec![Vec::new(); kmax],
        }
    }

    /// Sample times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The series of mode `k` (1 ≤ k ≤ K), one `(Re, Im)` per sample.
    pub fn mode(&self, k: usize) -> &[[f64; 2]] {
        &self.a[k - 1]
    }

    /// The result: the series of every mode and A_k²/a₀² = 4|a_k|².
    ///
    /// # Errors
    /// [`RunError::Statistics`] with no sample.
    pub fn finish(&self) -> Result<ModeResult, RunError> {
        if self.times.is_empty() {
            return Err(RunError::Statistics {
                observable: "mode",
                source: crate::stats::StatsError::TooShort { len: 0, need: 1 },
            });
        }
        Ok(ModeResult {
            k: (1..=self.kmax).collect(),
            time: self.times.clone(),
            re: self
                .a
                .iter()
                .map(|s| s.iter().map(|z| z[0]).collect())
                .collect(),
            im: self
                .a
                .iter()
                .map(|s| s.iter().map(|z| z[1]).collect())
                .collect(),
            a_sq: self
                .a
                .iter()
                .map(|s| {
                    s.iter()
                        .map(|z| 4.0 * (z[0] * z[0] + z[1] * z[1]))
                        .collect()
                })
                .collect(),
        })
    }
}

impl Observer for ModeObserver {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        let mut sum = vec![[0.0f64; 2]; self.kmax];
        for p in view.positions {
            let r = fmath::hypot(p[0], p[1]);
            if r > 0.0 {
                let e1 = [p[0] / r, p[1] / r];
                let mut z = e1;
                for (k, acc) in sum.iter_mut().enumerate() {
                    if k > 0 {
                        z = [z[0] * e1[0] - z[1] * e1[1], z[0] * e1[1] + z[1] * e1[0]];
                    }
                    acc[0] += z[0];
                    acc[1] += z[1];
                }
            }
        }
        let n = view.n as f64;
        self.times.push(view.time);
        for (series, acc) in self.a.iter_mut().zip(&sum) {
            series.push([acc[0] / n, acc[1] / n]);
        }
    }
}

/// `observables.mode`: the time series of the complex Fourier modes of the
/// disk angles, `a_k(t) = (1/N) Σ_j e^{ikθ_j(t)}`, k = 1 … K, and the
/// paper's A_k²/a₀² = 4|a_k|² ([`super::spectrum`]) per sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeResult {
    /// Modes 1 … K.
    pub k: Vec<usize>,
    /// Sample times.
    pub time: Vec<f64>,
    /// `re[k-1][s]` = Re a_k at sample s.
    pub re: Vec<Vec<f64>>,
    /// `im[k-1][s]` = Im a_k.
    pub im: Vec<Vec<f64>>,
    /// `a_sq[k-1][s]` = A_k²/a₀² = 4|a_k|².
    pub a_sq: Vec<Vec<f64>>,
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
    let ln_c: Vec<f64> = (start..end).map(|l| fmath::ln(c[l])).collect();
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
        let phi = fmath::exp(-dt / tau);
        let s = (1.0 - phi * phi).sqrt();
        let mut x = [0.0, 0.0];
        let mut a = Vec::with_capacity(n);
        for _ in 0..n {
            // Box–Muller pair
            let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
            let g = (-2.0 * fmath::ln(u1)).sqrt();
            x = [
                phi * x[0] + s * g * fmath::cos(std::f64::consts::TAU * u2),
                phi * x[1] + s * g * fmath::sin(std::f64::consts::TAU * u2),
            ];
            a.push(x);
        }
        let (m, e, _) = jackknife_decay_time(&a, dt, 200, 10).unwrap();
        assert!((m - tau).abs() < 3.0 * e && e < 0.1 * tau, "τ = {m} ± {e}");
        // the fit window excludes the noise floor: C(ℓ) of the whole series is exponential there
        let c = autocorrelation(&a, 200);
        assert!((c[25] - fmath::exp(-1.0)).abs() < 0.05, "C(τ) = {}", c[25]);
        assert!(autocorrelation(&a[..10], 20).is_empty());
    }
}
