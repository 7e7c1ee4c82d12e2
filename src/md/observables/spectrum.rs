//! `spectrum`: azimuthal Fourier amplitudes A_k²/a_0², k = 1..K (paper
//! Sec. III, eq. spectral).
//!
//! Derivation for point particles. The integrated density of N centres at
//! angles θ_i is ν̂(θ) = (1/(n_c R_int²)) Σ_i δ(θ − θ_i) (it satisfies the
//! paper's normalisation ∫ν̂ dθ = N/(n_c R_int²)). Its Fourier coefficients
//! ```text
//! a_0 = (1/2π) ∫ ν̂ dθ = N / (2π n_c R_int²)
//! a_k = (1/π) ∫ ν̂ cos kθ dθ = (1/(π n_c R_int²)) Σ_i cos kθ_i,   b_k likewise with sin
//! ⇒ A_k²/a_0² = (a_k² + b_k²)/a_0² = 4 |Σ_i e^{ikθ_i}|² / N²
//! ```
//! exactly (no binning). Range 0 ≤ A_k²/a_0² ≤ 4 (4 when all disks share
//! one angle). Baseline: for N independent uniform angles E|Σ e^{ikθ}|² = N,
//! so ⟨A_k²⟩/a_0² = 4/N — an annular state is judged against 4/N, not 0.
use super::{RunError, Scalar};
use crate::md::fmath;
use crate::md::sample::{Observer, SampleView};
use serde::{Deserialize, Serialize};

/// Collects A_k²/a_0² per sample.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SpectrumObserver {
    kmax: usize,
    n: usize,
    /// `series[k-1][s]`.
    series: Vec<Vec<f64>>,
}

/// `observables.spectrum`: arrays `k`, `value`, `error` of ⟨A_k²⟩/a_0².
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectrumResult {
    /// Modes 1..=K.
    pub k: Vec<usize>,
    /// ⟨A_k²⟩/a_0².
    pub value: Vec<f64>,
    /// Standard errors.
    pub error: Vec<f64>,
    /// Effective sample counts.
    pub n_eff: Vec<f64>,
    /// Reliability flags.
    pub reliable: Vec<bool>,
    /// 4/N, the value for independent uniform angles.
    pub uniform_baseline: f64,
    /// The per-sample values, `series[k-1][s]` (in memory only: for
    /// estimators that need the whole series, e.g. the regenerative error
    /// of [`crate::stats::two_state`]; not serialised).
    #[serde(skip)]
    pub series: Vec<Vec<f64>>,
}

/// A_k²/a_0² = 4 |Σ e^{ikθ_i}|²/N² for k = 1..=kmax of centres `pos`
/// (angles about the origin; a centre at the origin counts as θ = 0).
pub fn amplitudes(pos: &[[f64; 2]], kmax: usize) -> Vec<f64> {
    let mut re = vec![0.0; kmax];
    let mut im = vec![0.0; kmax];
    for p in pos {
        let r = fmath::hypot(p[0], p[1]);
        let (c, s) = if r > 0.0 {
            (p[0] / r, p[1] / r)
        } else {
            (1.0, 0.0)
        };
        // e^{ikθ} by repeated complex multiplication.
        let (mut wr, mut wi) = (1.0, 0.0);
        for k in 0..kmax {
            let t = wr * c - wi * s;
            wi = wr * s + wi * c;
            wr = t;
            re[k] += wr;
            im[k] += wi;
        }
    }
    let n2 = (pos.len().max(1) as f64).powi(2);
    re.iter()
        .zip(&im)
        .map(|(a, b)| 4.0 * (a * a + b * b) / n2)
        .collect()
}

impl SpectrumObserver {
    /// Observer for k = 1..=kmax.
    pub fn new(kmax: usize) -> Self {
        Self {
            kmax,
            n: 0,
            series: vec![Vec::new(); kmax],
        }
    }

    /// The result.
    ///
    /// # Errors
    /// [`RunError::Statistics`] with fewer than 2 samples.
    pub fn finish(&self) -> Result<SpectrumResult, RunError> {
        let est = self
            .series
            .iter()
            .map(|s| Scalar::of_series("spectrum", s))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SpectrumResult {
            k: (1..=self.kmax).collect(),
            value: est.iter().map(|e| e.value).collect(),
            error: est.iter().map(|e| e.error).collect(),
            n_eff: est.iter().map(|e| e.n_eff).collect(),
            reliable: est.iter().map(|e| e.reliable).collect(),
            uniform_baseline: 4.0 / self.n.max(1) as f64,
            series: self.series.clone(),
        })
    }
}

impl Observer for SpectrumObserver {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        self.n = v.n;
        for (s, a) in self
            .series
            .iter_mut()
            .zip(amplitudes(v.positions, self.kmax))
        {
            s.push(a);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::observables::testing::view;
    use crate::md::sample::Accumulators;
    use crate::rng::{Purpose, stream};
    use rand::RngExt;

    #[test]
    fn six_fold_symmetric_ring() {
        // 6 disks at angles 2πj/6: A_k = 0 unless 6 | k, where A_k²/a_0² = 4.
        let pos: Vec<[f64; 2]> = (0..6)
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / 6.0 + 0.3;
                fmath::polar(30.0, t)
            })
            .collect();
        let a = amplitudes(&pos, 12);
        for (k, v) in (1..=12).zip(&a) {
            let expected = if k % 6 == 0 { 4.0 } else { 0.0 };
            assert!((v - expected).abs() < 1e-12, "k = {k}: {v}");
        }
    }

    #[test]
    fn single_cluster_gives_four() {
        let pos = vec![[3.0, 4.0]; 10];
        assert!(amplitudes(&pos, 3).iter().all(|v| (v - 4.0).abs() < 1e-12));
    }

    #[test]
    fn uniform_angles_average_to_four_over_n() {
        let n = 200;
        let mut rng = stream(3, Purpose::Other(903));
        let acc = Accumulators::default();
        let vel = vec![[0.0; 2]; n];
        let mut o = SpectrumObserver::new(3);
        for s in 0..2000 {
            let pos: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    let t = rng.random::<f64>() * std::f64::consts::TAU;
                    let r = 20.0 + 10.0 * rng.random::<f64>();
                    fmath::polar(r, t)
                })
                .collect();
            o.on_sample(&view(s as f64, &pos, &vel, &acc));
        }
        let r = o.finish().unwrap();
        assert_eq!(r.uniform_baseline, 0.02);
        for k in 0..3 {
            assert!(
                (r.value[k] - 0.02).abs() < 4.0 * r.error[k],
                "k={}: {} ± {}",
                k + 1,
                r.value[k],
                r.error[k]
            );
            // |S|²/N is Exp(1): its standard deviation equals its mean.
            let expected_err = 0.02 / (2000f64).sqrt();
            assert!((r.error[k] / expected_err - 1.0).abs() < 0.2);
        }
    }
}
