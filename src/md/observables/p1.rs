//! `p1`: the probability density P_1 of A_1²/a_0² (paper Sec. III, Fig. 7),
//! the paper's classification tool.
//!
//! Histogram on [0, 4] (the range of A_1²/a_0², see [`super::spectrum`])
//! with a bin width w (a parameter): bin j covers [j w, (j+1) w), the
//! value 4 goes to the last bin.
//! ```text
//! density_j = count_j / (S w)        (S samples; Σ_j density_j w = 1)
//! ```
//! Output arrays stop at the last non-empty bin. `bins` are bin **centres**
//! (j + ½) w, `edges` the bin edges.
//!
//! Classification (paper: "maximum of P_1 at zero → annular state, away from
//! zero → phase separated"): the maximum is **at zero** when the first bin
//! [0, w) holds the largest density (ties go to the lower bin). For an
//! annular state of N disks A_1²/a_0² ≈ (4/N)·Exp(1), so its mass sits
//! below a few × 4/N. Its density falls by e^{wN/4} from the first bin to
//! the second; with w ≥ 2 · 4/N that is a factor ≥ e² ≈ 7.4, so noise
//! cannot move the maximum off the first bin (`bin_width_resolves_annular`
//! reports whether w ≥ 8/N; with a narrower w an annular state can be
//! misclassified by noise). The width at half maximum is measured on the
//! histogram: (number of contiguous bins around the maximum with
//! density ≥ ½ max) × w, so it is resolved only to ±w.
use super::{RunError, Scalar};
use crate::md::sample::{Observer, SampleView};
use serde::{Deserialize, Serialize};

/// Collects A_1²/a_0² per sample.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct P1Observer {
    width: f64,
    n: usize,
    values: Vec<f64>,
}

/// `observables.p1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct P1Result {
    /// Bin centres in A_1²/a_0².
    pub bins: Vec<f64>,
    /// Bin edges (`bins.len() + 1`).
    pub edges: Vec<f64>,
    /// Normalised density P_1 per bin.
    pub density: Vec<f64>,
    /// Block-averaged error of each density value.
    pub error: Vec<f64>,
    /// Bin width w.
    pub bin_width: f64,
    /// Centre of the bin with the largest density.
    pub max_location: f64,
    /// True when the maximum is in the first bin [0, w).
    pub max_at_zero: bool,
    /// Width of the contiguous region around the maximum with density ≥ ½ max.
    pub width_half_max: f64,
    /// `"annular"` if `max_at_zero`, else `"phase_separated"`.
    pub classification: String,
    /// ⟨A_1²⟩/a_0².
    pub mean: Scalar,
    /// 4/N (independent uniform angles).
    pub uniform_baseline: f64,
    /// w ≥ 8/N: the first bin holds 86 % of an annular state's P_1.
    pub bin_width_resolves_annular: bool,
    /// Number of samples S.
    pub samples: usize,
    /// The sampled A_1²/a_0², one per sample in time order (for time-series
    /// plots and error-against-run-time studies). Not serialised: the JSON
    /// of `validate md run` holds the histogram only, and a deserialised
    /// result has an empty series.
    #[serde(skip)]
    pub series: Vec<f64>,
}

impl P1Observer {
    /// Observer with bin width `width` (0 < w ≤ 4; checked by the plan).
    pub fn new(width: f64) -> Self {
        Self {
            width,
            n: 0,
            values: Vec::new(),
        }
    }

    /// The histogram and its maximum.
    ///
    /// # Errors
    /// [`RunError::Statistics`] with fewer than 2 samples.
    pub fn finish(&self) -> Result<P1Result, RunError> {
        let mean = Scalar::of_series("p1", &self.values)?;
        let w = self.width;
        let nbins = ((4.0 / w).ceil() as usize).max(1);
        let bin = |x: f64| ((x / w).floor().max(0.0) as usize).min(nbins - 1);
        let mut counts = vec![0usize; nbins];
        for &x in &self.values {
            counts[bin(x)] += 1;
        }
        let used = counts.iter().rposition(|&c| c > 0).map_or(1, |j| j + 1);
        let s = self.values.len() as f64;
        let density: Vec<f64> = counts[..used].iter().map(|&c| c as f64 / (s * w)).collect();
        // Per-bin error: block average of the indicator series, / w.
        let mut error = Vec::with_capacity(used);
        for j in 0..used {
            let ind: Vec<f64> = self
                .values
                .iter()
                .map(|&x| if bin(x) == j { 1.0 } else { 0.0 })
                .collect();
            error.push(super::stat("p1", crate::stats::block_average(&ind))?.error / w);
        }
        let (jmax, &dmax) = density
            .iter()
            .enumerate()
            .fold(
                (0, &f64::MIN),
                |best, (j, d)| if *d > *best.1 { (j, d) } else { best },
            );
        let half = 0.5 * dmax;
        let lo = (0..=jmax)
            .rev()
            .take_while(|&j| density[j] >= half)
            .last()
            .unwrap_or(jmax);
        let hi = (jmax..used)
            .take_while(|&j| density[j] >= half)
            .last()
            .unwrap_or(jmax);
        let max_at_zero = jmax == 0;
        let baseline = 4.0 / self.n.max(1) as f64;
        Ok(P1Result {
            bins: (0..used).map(|j| (j as f64 + 0.5) * w).collect(),
            edges: (0..=used).map(|j| j as f64 * w).collect(),
            density,
            error,
            bin_width: w,
            max_location: (jmax as f64 + 0.5) * w,
            max_at_zero,
            width_half_max: (hi - lo + 1) as f64 * w,
            classification: if max_at_zero {
                "annular"
            } else {
                "phase_separated"
            }
            .to_string(),
            mean,
            uniform_baseline: baseline,
            bin_width_resolves_annular: w >= 2.0 * baseline,
            samples: self.values.len(),
            series: self.values.clone(),
        })
    }
}

impl Observer for P1Observer {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        self.n = v.n;
        self.values
            .push(super::spectrum::amplitudes(v.positions, 1)[0]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::observables::testing::view;
    use crate::md::sample::Accumulators;
    use crate::rng::{Purpose, stream};
    use rand::RngExt;

    fn ring(rng: &mut rand_chacha::ChaCha20Rng, n: usize, spread: f64) -> Vec<[f64; 2]> {
        (0..n)
            .map(|_| {
                let t = spread * (rng.random::<f64>() - 0.5) * std::f64::consts::TAU;
                crate::md::fmath::polar(25.0, t)
            })
            .collect()
    }

    /// P_1 of `samples` frames of 400 disks at angles uniform in a sector
    /// of `spread` turns, binned at `width`.
    fn observe_rings(
        mut rng: rand_chacha::ChaCha20Rng,
        spread: f64,
        width: f64,
        samples: usize,
    ) -> P1Result {
        let acc = Accumulators::default();
        let vel = vec![[0.0; 2]; 400];
        let mut o = P1Observer::new(width);
        for s in 0..samples {
            o.on_sample(&view(s as f64, &ring(&mut rng, 400, spread), &vel, &acc));
        }
        o.finish().unwrap()
    }

    #[test]
    fn uniform_angles_are_annular_and_normalised() {
        let r = observe_rings(stream(4, Purpose::Other(904)), 1.0, 0.02, 500);
        let total: f64 = r.density.iter().sum::<f64>() * r.bin_width;
        assert!((total - 1.0).abs() < 1e-12);
        assert!(r.max_at_zero && r.classification == "annular");
        assert!(r.bin_width_resolves_annular);
        // P(A_1²/a_0² < w) = 1 − exp(−w N/4) = 1 − e^{−2} for w = 0.02, N = 400.
        let p0 = r.density[0] * r.bin_width;
        let expected = 1.0 - crate::md::fmath::exp(-2.0);
        assert!(
            (p0 - expected).abs() < 4.0 * r.error[0] * r.bin_width,
            "{p0} vs {expected}"
        );
    }

    #[test]
    fn a_cluster_is_phase_separated() {
        // Angles uniform in a 90° sector: |⟨e^{iθ}⟩| = sin(π/4)/(π/4) = 0.9003,
        // so A_1²/a_0² ≈ 4 · 0.8106 = 3.24.
        let r = observe_rings(stream(5, Purpose::Other(905)), 0.25, 0.05, 300);
        assert!(!r.max_at_zero && r.classification == "phase_separated");
        let expected = 4.0
            * (crate::md::fmath::sin(std::f64::consts::FRAC_PI_4) / std::f64::consts::FRAC_PI_4)
                .powi(2);
        assert!(
            (r.max_location - expected).abs() < 0.1,
            "{} vs {expected}",
            r.max_location
        );
        assert!((r.mean.value - expected).abs() < 0.02);
        assert!(r.width_half_max >= r.bin_width && r.width_half_max < 0.5);
    }
}
