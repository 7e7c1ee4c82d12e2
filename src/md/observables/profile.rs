//! `profile`: radial density n(r)/n_c on annular bins.
//!
//! ```text
//! n_k / n_c = (count of centres in bin k at a sample) / (A_k n_c),
//! A_k = π (r_{k+1}² − r_k²),  n_c = 2/√3
//! ```
//! averaged over samples with block errors. Bins: see the module doc of
//! [`super`] (equal widths over R_int + ½ ≤ r ≤ R_ext − ½). By construction
//! Σ_k (n_k/n_c) n_c A_k = N at every sample: the profile integrates to N.
//! Because centres cannot reach the walls, the hydrostatic n(r) (defined
//! wall to wall) must be compared on this region.
use super::{RadialBins, RadialProfile, RunError};
use crate::md::fmath;
use crate::md::sample::{Observer, SampleView};
use serde::{Deserialize, Serialize};

/// Per-bin density series.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ProfileObserver {
    bins: RadialBins,
    /// `density[k][s]`: n/n_c in bin k at sample s.
    density: Vec<Vec<f64>>,
    /// Centres found outside the accessible region (should stay 0).
    outside: u64,
    n: usize,
}

/// `observables.profile`: `{"r", "r_scaled", "r_edges", "value", "error", ...}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileResult {
    /// n(r)/n_c per bin.
    #[serde(flatten)]
    pub profile: RadialProfile,
    /// Σ_k value_k n_c A_k: equals N (a check of the normalisation).
    pub integral: f64,
    /// Number of disks N.
    pub n: usize,
    /// Centre positions seen outside R_int + ½ ≤ r ≤ R_ext − ½ (0 unless
    /// the engine is wrong).
    pub outside: u64,
}

impl ProfileObserver {
    /// An observer on `bins`.
    pub fn new(bins: RadialBins) -> Self {
        let k = bins.len();
        Self {
            bins,
            density: vec![Vec::new(); k],
            outside: 0,
            n: 0,
        }
    }

    /// The result.
    ///
    /// # Errors
    /// [`RunError::Statistics`] with fewer than 2 samples.
    pub fn finish(&self) -> Result<ProfileResult, RunError> {
        let est = self
            .density
            .iter()
            .map(|s| super::stat("profile", crate::stats::block_average(s)).map(Some))
            .collect::<Result<Vec<_>, _>>()?;
        let profile = RadialProfile::from_estimates(&self.bins, &est, 1.0);
        let integral = profile
            .value
            .iter()
            .zip(self.bins.areas())
            .map(|(v, a)| v.unwrap_or(0.0) * crate::units::N_CLOSE * a)
            .sum();
        Ok(ProfileResult {
            profile,
            integral,
            n: self.n,
            outside: self.outside,
        })
    }
}

impl Observer for ProfileObserver {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        self.n = v.n;
        let mut counts = vec![0u64; self.bins.len()];
        for p in v.positions {
            match self.bins.bin_of(fmath::hypot(p[0], p[1])) {
                Some(k) => counts[k] += 1,
                None => self.outside += 1,
            }
        }
        for ((series, c), a) in self.density.iter_mut().zip(counts).zip(self.bins.areas()) {
            series.push(c as f64 / (a * crate::units::N_CLOSE));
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

    /// Uniform random centres in the accessible annulus.
    fn uniform_annulus(seed: u64, n: usize, lo: f64, hi: f64) -> Vec<[f64; 2]> {
        let mut r = stream(seed, Purpose::Other(901));
        (0..n)
            .map(|_| {
                let u: f64 = r.random();
                let th: f64 = r.random::<f64>() * std::f64::consts::TAU;
                let rad = (lo * lo + u * (hi * hi - lo * lo)).sqrt();
                fmath::polar(rad, th)
            })
            .collect()
    }

    #[test]
    fn profile_integrates_to_n_and_is_flat_for_uniform_disks() {
        let bins = RadialBins::new(10.0, 30.0, 8).unwrap();
        let n = 2000;
        let mut o = ProfileObserver::new(bins.clone());
        let acc = Accumulators::default();
        let vel = vec![[0.0, 0.0]; n];
        for s in 0..64 {
            let pos = uniform_annulus(s, n, 10.5, 29.5);
            o.on_sample(&view(s as f64, &pos, &vel, &acc));
        }
        let r = o.finish().unwrap();
        assert!(
            (r.integral - n as f64).abs() < 1e-9 * n as f64,
            "{}",
            r.integral
        );
        assert_eq!(r.outside, 0);
        // Uniform density n = N / (π (29.5² − 10.5²)) in every bin, within 4σ.
        let expected = n as f64
            / (std::f64::consts::PI * (29.5f64.powi(2) - 10.5f64.powi(2)))
            / crate::units::N_CLOSE;
        for (v, e) in r.profile.value.iter().zip(&r.profile.error) {
            let (v, e) = (v.unwrap(), e.unwrap());
            assert!((v - expected).abs() < 4.0 * e, "{v} ± {e} vs {expected}");
        }
        assert_eq!(r.profile.r_scaled[0], r.profile.r[0] / 10.0);
    }

    #[test]
    fn centres_outside_are_counted_not_binned() {
        let bins = RadialBins::new(10.0, 30.0, 2).unwrap();
        let mut o = ProfileObserver::new(bins);
        let acc = Accumulators::default();
        let pos = [[10.2, 0.0], [20.0, 0.0]];
        let vel = [[0.0; 2]; 2];
        o.on_sample(&view(0.0, &pos, &vel, &acc));
        o.on_sample(&view(1.0, &pos, &vel, &acc));
        let r = o.finish().unwrap();
        assert_eq!(r.outside, 2);
        assert!((r.integral - 1.0).abs() < 1e-12);
    }
}
