//! `temperature`: granular temperature, globally and per radial bin, plus
//! equipartition checks and a bounded velocity subsample.
//!
//! 2-D, m = 1 (two degrees of freedom per disk, T = ½ ⟨|v − ū|²⟩):
//! ```text
//! global, annulus:  T_s = Σ_i |v_i|² / (2N)                  (walls absorb momentum; ū = 0 on average)
//! global, box:      T_s = Σ_i |v_i − V|² / (2(N − 1))        (V = centre-of-mass velocity, conserved)
//! per bin k:        T_k = Σ_s K_{k,s} / Σ_s c_{k,s} − ½ |ū_k|²,
//!                   K_{k,s} = ½ Σ_{i∈k} (v_r² + v_θ²),  ū_k = (Σ v_r, Σ v_θ)/Σ c
//! components:       T_{r,k} = Σ_s Σ_{i∈k} v_r² / Σ_s c_{k,s} − ū_r²,  T_{θ,k} likewise
//! ```
//! (c = number of centres in the bin; a density-weighted average, so bins
//! with few disks are not biased by per-sample division). The per-bin error
//! is the delta-method ratio error of ⟨K⟩/⟨c⟩ ([`crate::stats::ratio_estimate`]);
//! the small ½|ū_k|² correction is not included in it. Bins never visited
//! are `null`.
//!
//! Equipartition: ⟨v_x²⟩, ⟨v_y²⟩ (per-disk means, then sample means), and
//! in the annulus ⟨v_r²⟩, ⟨v_θ²⟩. In an elastic, thermally driven gas all
//! equal T_w.
//!
//! Velocity subsample (for a Kolmogorov–Smirnov test): each admitted sample
//! contributes [v_x, v_y] of [`DISKS_PER_SAMPLE`] disks chosen by a fixed
//! hash of (sample, j). When the store exceeds its bound, every other entry
//! is dropped and only every second sample is admitted afterwards: the
//! subsample stays bounded, spread over the whole run, and deterministic.
use super::{RadialBins, RadialProfile, Region, RunError, Scalar};
use crate::md::fmath;
use crate::md::sample::{Observer, SampleView};
use serde::{Deserialize, Serialize};

/// Disks per admitted sample in the velocity subsample.
pub const DISKS_PER_SAMPLE: usize = 8;

/// Collects kinetic sums.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TemperatureObserver {
    region: Region,
    bins: Option<RadialBins>,
    /// `kin_r[k][s]`: Σ_{i∈k} v_r² at sample s.
    kin_r: Vec<Vec<f64>>,
    /// `kin_t[k][s]`: Σ_{i∈k} v_θ² at sample s.
    kin_t: Vec<Vec<f64>>,
    /// `count[k][s]`.
    count: Vec<Vec<f64>>,
    /// Σ_s Σ_{i∈k} v_r and v_θ.
    flow: Vec<[f64; 2]>,
    global: Vec<f64>,
    vx2: Vec<f64>,
    vy2: Vec<f64>,
    vr2: Vec<f64>,
    vt2: Vec<f64>,
    max_velocity_samples: usize,
    velocity_samples: Vec<[f64; 2]>,
    stride: u64,
    sample_index: u64,
}

/// `observables.temperature`: global `{"value", "error"}` plus profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TemperatureResult {
    /// Global temperature.
    #[serde(flatten)]
    pub global: Scalar,
    /// T(r) = ½ (T_r + T_θ) per bin (annulus only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<RadialProfile>,
    /// T_r(r) = ⟨v_r²⟩ − ū_r² per bin (annulus only): the radial-normal
    /// kinetic temperature (anisotropic next to a thermal wall, whose
    /// re-emitted normal speeds have ⟨v_n²⟩ = 2 T_w).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radial_profile: Option<RadialProfile>,
    /// T_θ(r) = ⟨v_θ²⟩ − ū_θ² per bin (annulus only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub azimuthal_profile: Option<RadialProfile>,
    /// ⟨v_x²⟩.
    pub mean_vx2: Scalar,
    /// ⟨v_y²⟩.
    pub mean_vy2: Scalar,
    /// ⟨v_r²⟩ (annulus only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_vr2: Option<Scalar>,
    /// ⟨v_θ²⟩ (annulus only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_vt2: Option<Scalar>,
    /// Subsample of lab-frame velocities [v_x, v_y] (see module doc).
    pub velocity_samples: Vec<[f64; 2]>,
}

impl TemperatureObserver {
    /// Observer for `region`; `bins` for the profile (annulus).
    pub fn new(region: Region, bins: Option<RadialBins>, max_velocity_samples: usize) -> Self {
        let k = bins.as_ref().map_or(0, |b| b.len());
        Self {
            region,
            bins,
            kin_r: vec![Vec::new(); k],
            kin_t: vec![Vec::new(); k],
            count: vec![Vec::new(); k],
            flow: vec![[0.0; 2]; k],
            global: Vec::new(),
            vx2: Vec::new(),
            vy2: Vec::new(),
            vr2: Vec::new(),
            vt2: Vec::new(),
            max_velocity_samples: max_velocity_samples.max(DISKS_PER_SAMPLE),
            velocity_samples: Vec::new(),
            stride: 1,
            sample_index: 0,
        }
    }

    /// The result.
    ///
    /// # Errors
    /// [`RunError::Statistics`] with fewer than 2 samples.
    pub fn finish(&self) -> Result<TemperatureResult, RunError> {
        const NAME: &str = "temperature";
        // ⟨Σ x⟩/⟨c⟩ − u² per bin (None for a bin never visited).
        let per_bin = |sums: &dyn Fn(usize) -> Vec<f64>,
                       u2: &dyn Fn([f64; 2]) -> f64|
         -> Result<Vec<Option<crate::stats::Estimate>>, RunError> {
            let nb = self.count.len();
            let mut est = Vec::with_capacity(nb);
            for k in 0..nb {
                let total: f64 = self.count[k].iter().sum();
                if total == 0.0 {
                    est.push(None);
                    continue;
                }
                let mut e =
                    super::stat(NAME, crate::stats::ratio_estimate(&sums(k), &self.count[k]))?;
                e.mean -= u2([self.flow[k][0] / total, self.flow[k][1] / total]);
                est.push(Some(e));
            }
            Ok(est)
        };
        let (profile, radial_profile, azimuthal_profile) = match &self.bins {
            None => (None, None, None),
            Some(bins) => {
                let t = per_bin(
                    &|k| {
                        self.kin_r[k]
                            .iter()
                            .zip(&self.kin_t[k])
                            .map(|(a, b)| 0.5 * (a + b))
                            .collect()
                    },
                    &|u| 0.5 * (u[0] * u[0] + u[1] * u[1]),
                )?;
                let tr = per_bin(&|k| self.kin_r[k].clone(), &|u| u[0] * u[0])?;
                let tt = per_bin(&|k| self.kin_t[k].clone(), &|u| u[1] * u[1])?;
                (
                    Some(RadialProfile::from_estimates(bins, &t, 1.0)),
                    Some(RadialProfile::from_estimates(bins, &tr, 1.0)),
                    Some(RadialProfile::from_estimates(bins, &tt, 1.0)),
                )
            }
        };
        let annulus = matches!(self.region, Region::Annulus { .. });
        Ok(TemperatureResult {
            global: Scalar::of_series(NAME, &self.global)?,
            profile,
            radial_profile,
            azimuthal_profile,
            mean_vx2: Scalar::of_series(NAME, &self.vx2)?,
            mean_vy2: Scalar::of_series(NAME, &self.vy2)?,
            mean_vr2: if annulus {
                Some(Scalar::of_series(NAME, &self.vr2)?)
            } else {
                None
            },
            mean_vt2: if annulus {
                Some(Scalar::of_series(NAME, &self.vt2)?)
            } else {
                None
            },
            velocity_samples: self.velocity_samples.clone(),
        })
    }

    fn subsample(&mut self, v: &SampleView<'_>) {
        let s = self.sample_index;
        self.sample_index += 1;
        if v.n == 0 || !s.is_multiple_of(self.stride) {
            return;
        }
        for j in 0..DISKS_PER_SAMPLE.min(v.n) {
            // splitmix64 of (s, j): a fixed, well-spread choice of disks.
            let mut z = (s << 8 | j as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            self.velocity_samples
                .push(v.velocities[(z % v.n as u64) as usize]);
        }
        if self.velocity_samples.len() > self.max_velocity_samples {
            let kept: Vec<[f64; 2]> = self.velocity_samples.iter().step_by(2).copied().collect();
            self.velocity_samples = kept;
            self.stride *= 2;
        }
    }
}

impl Observer for TemperatureObserver {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        let n = v.n.max(1) as f64;
        let (mut sx, mut sy, mut sr, mut st) = (0.0, 0.0, 0.0, 0.0);
        let nb = self.count.len();
        let mut kr = vec![0.0; nb];
        let mut kt = vec![0.0; nb];
        let mut cnt = vec![0.0; nb];
        for (p, u) in v.positions.iter().zip(v.velocities) {
            sx += u[0] * u[0];
            sy += u[1] * u[1];
            if let Region::Annulus { .. } = self.region {
                let r = fmath::hypot(p[0], p[1]);
                let (c, s) = if r > 0.0 {
                    (p[0] / r, p[1] / r)
                } else {
                    (1.0, 0.0)
                };
                let vr = u[0] * c + u[1] * s;
                let vt = -u[0] * s + u[1] * c;
                sr += vr * vr;
                st += vt * vt;
                if let Some(k) = self.bins.as_ref().and_then(|b| b.bin_of(r)) {
                    kr[k] += vr * vr;
                    kt[k] += vt * vt;
                    cnt[k] += 1.0;
                    self.flow[k][0] += vr;
                    self.flow[k][1] += vt;
                }
            }
        }
        let t = match self.region {
            Region::Annulus { .. } => 0.5 * (sx + sy) / n,
            Region::PeriodicBox { .. } => {
                let vx: f64 = v.velocities.iter().map(|u| u[0]).sum::<f64>() / n;
                let vy: f64 = v.velocities.iter().map(|u| u[1]).sum::<f64>() / n;
                let dof = if v.n > 1 { n - 1.0 } else { 1.0 };
                0.5 * (sx + sy - n * (vx * vx + vy * vy)) / dof
            }
        };
        self.global.push(t);
        self.vx2.push(sx / n);
        self.vy2.push(sy / n);
        self.vr2.push(sr / n);
        self.vt2.push(st / n);
        for k in 0..nb {
            self.kin_r[k].push(kr[k]);
            self.kin_t[k].push(kt[k]);
            self.count[k].push(cnt[k]);
        }
        self.subsample(v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::observables::testing::view;
    use crate::md::sample::Accumulators;
    use crate::rng::{Purpose, stream, uniform_open0};
    use rand::RngExt;

    fn maxwell(seed: u64, n: usize, t: f64) -> Vec<[f64; 2]> {
        let mut r = stream(seed, Purpose::Other(902));
        (0..n)
            .map(|_| {
                let rad = (-2.0 * t * fmath::ln(uniform_open0(&mut r))).sqrt();
                let th = r.random::<f64>() * std::f64::consts::TAU;
                fmath::polar(rad, th)
            })
            .collect()
    }

    #[test]
    fn maxwellian_gives_its_temperature_everywhere() {
        let bins = RadialBins::new(10.0, 20.0, 4).unwrap();
        let region = Region::Annulus {
            r_int: 10.0,
            r_ext: 20.0,
        };
        let mut o = TemperatureObserver::new(region, Some(bins), 1000);
        let acc = Accumulators::default();
        let n = 500;
        let pos: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let th = i as f64 * 0.37;
                let r = 10.5 + 9.0 * (i as f64 + 0.5) / n as f64;
                fmath::polar(r, th)
            })
            .collect();
        for s in 0..100 {
            let vel = maxwell(s, n, 2.0);
            o.on_sample(&view(s as f64, &pos, &vel, &acc));
        }
        let r = o.finish().unwrap();
        let dev = |s: &Scalar, x: f64| (s.value - x).abs() / s.error;
        assert!(dev(&r.global, 2.0) < 4.0, "{:?}", r.global);
        assert!(dev(&r.mean_vx2, 2.0) < 4.0);
        assert!(dev(&r.mean_vy2, 2.0) < 4.0);
        assert!(dev(r.mean_vr2.as_ref().unwrap(), 2.0) < 4.0);
        assert!(dev(r.mean_vt2.as_ref().unwrap(), 2.0) < 4.0);
        for q in [
            r.radial_profile.as_ref().unwrap(),
            r.azimuthal_profile.as_ref().unwrap(),
        ] {
            for (v, e) in q.value.iter().zip(&q.error) {
                assert!((v.unwrap() - 2.0).abs() < 4.0 * e.unwrap(), "{v:?} ± {e:?}");
            }
        }
        let p = r.profile.unwrap();
        for (v, e) in p.value.iter().zip(&p.error) {
            assert!((v.unwrap() - 2.0).abs() < 4.0 * e.unwrap(), "{v:?} ± {e:?}");
        }
        // Bounded, deterministic subsample.
        assert!(r.velocity_samples.len() <= 1000 && r.velocity_samples.len() >= 500);
    }

    #[test]
    fn box_temperature_removes_centre_of_mass_motion() {
        let mut o = TemperatureObserver::new(Region::PeriodicBox { side: 10.0 }, None, 100);
        let acc = Accumulators::default();
        let pos = [[1.0, 1.0], [2.0, 2.0]];
        // Relative speed 2 along x plus drift (5, 5): T = ½ (1 + 1) / (N − 1) = 1.
        let vel = [[6.0, 5.0], [4.0, 5.0]];
        o.on_sample(&view(0.0, &pos, &vel, &acc));
        o.on_sample(&view(1.0, &pos, &vel, &acc));
        let r = o.finish().unwrap();
        assert!((r.global.value - 1.0).abs() < 1e-12);
        assert!(r.profile.is_none() && r.mean_vr2.is_none());
    }
}
