//! `pressure`: collisional-virial pressure and the momentum flux on walls.
//!
//! Virial theorem for hard disks in 2-D (PHYSICS-NOTES; Allen & Tildesley,
//! *Computer Simulation of Liquids*, 2nd ed., §2.4 and §5.2):
//! ```text
//! P A = N T + (1/(2 Δt)) Σ_{collisions in Δt} r_ij · Δp_i
//! ```
//! with r_ij = r_i − r_j at contact and Δp_i the impulse on disk i (the
//! engine's cumulative `Accumulators::virial`). Each sample interval
//! (s−1, s] gives one pressure sample, with N T_s from the velocities at
//! sample s; the first sample only sets the baseline.
//!
//! * **Periodic box**: the whole box; T_s = Σ|v − V|²/(2(N−1)) so that
//!   N T_s = Σ|v − V|² N/(2(N−1)). Reduced pressure
//!   βP/n = P A/(N T) = ⟨P A⟩/⟨N T⟩ (delta-method ratio error), to compare
//!   with the hard-disk equation of state at ν = N π/(4 A).
//! * **Annulus**: local pressure per radial bin k (shared grid, see
//!   [`super`]): P_k A_k = K_k + (1/(2Δt)) Σ_{contact point in k} r_ij·Δp_i,
//!   with K_k = ½ Σ_{i∈k} |v_i|² the kinetic part (the mean flow, zero on
//!   average in the annulus, is not removed). The contact-point assignment
//!   of the virial is the usual local approximation; it needs bins of at
//!   least a few diameters and is unreliable in the first diameter or two
//!   next to a wall, where the density has layers. Reduced pressure per bin
//!   P_k/(n_k T_k) = ⟨P_k A_k⟩/⟨K_k⟩.
//! * **Walls**: p_wall = (Σ |Δp_n| over the interval)/(Δt · 2π R_wall), the
//!   normal momentum delivered per unit time per unit wall length at the
//!   wall radius R_int or R_ext (ratio of sums: an exact time average). In
//!   mechanical equilibrium of an isotropic fluid it equals the contact
//!   pressure of the gas at the wall.
use super::{Previous, RadialBins, RadialProfile, Region, RunError, Scalar};
use crate::md::fmath;
use crate::md::sample::{Observer, SampleView};
use crate::stats::{block_average, ratio_estimate};
use serde::{Deserialize, Serialize};

/// Collects per-interval virial and kinetic sums.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PressureObserver {
    region: Region,
    bins: Option<RadialBins>,
    prev: Option<Previous>,
    n: usize,
    dt: Vec<f64>,
    /// Box: P A per interval; annulus: unused.
    pa: Vec<f64>,
    /// Box: N T per interval.
    nt: Vec<f64>,
    /// Annulus: P_k A_k per bin per interval.
    pa_bin: Vec<Vec<f64>>,
    /// Annulus: K_k per bin per interval.
    kin_bin: Vec<Vec<f64>>,
    impulse_inner: Vec<f64>,
    impulse_outer: Vec<f64>,
    /// The engine's `virial_by_bin` did not match the grid at some sample.
    grid_mismatch: Option<(usize, usize)>,
}

/// `observables.pressure`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PressureResult {
    /// Box: P (`value`, `error`); absent in the annulus.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub pressure: Option<Scalar>,
    /// Box: βP/n = P A / (N T).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reduced: Option<Scalar>,
    /// Box: covered fraction ν = N π / (4 A).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nu: Option<f64>,
    /// Annulus: local pressure P(r) per bin.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<RadialProfile>,
    /// Annulus: local P/(n T) per bin (`null` in bins never visited).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reduced_profile: Option<RadialProfile>,
    /// Annulus: momentum flux on the inner wall (per unit length, at R_int).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_inner: Option<Scalar>,
    /// Annulus: momentum flux on the outer wall (per unit length, at R_ext).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_outer: Option<Scalar>,
    /// Number of sample intervals used.
    pub intervals: usize,
}

impl PressureObserver {
    /// Observer for `region`; `bins` (annulus) must equal the engine's
    /// virial grid (see `super::RunPlan::engine_config`).
    pub fn new(region: Region, bins: Option<RadialBins>) -> Self {
        let k = bins.as_ref().map_or(0, |b| b.len());
        Self {
            region,
            bins,
            prev: None,
            n: 0,
            dt: Vec::new(),
            pa: Vec::new(),
            nt: Vec::new(),
            pa_bin: vec![Vec::new(); k],
            kin_bin: vec![Vec::new(); k],
            impulse_inner: Vec::new(),
            impulse_outer: Vec::new(),
            grid_mismatch: None,
        }
    }

    /// The result.
    ///
    /// # Errors
    /// [`RunError::Statistics`] with fewer than 3 samples (2 intervals);
    /// [`RunError::Contract`] if the engine's per-bin virial did not match
    /// the grid.
    pub fn finish(&self) -> Result<PressureResult, RunError> {
        const NAME: &str = "pressure";
        if let Some((got, want)) = self.grid_mismatch {
            return Err(RunError::Contract(format!(
                "pressure: engine virial_by_bin has {got} bins, observer grid has {want}"
            )));
        }
        let intervals = self.dt.len();
        match self.region {
            Region::PeriodicBox { side } => {
                let area = side * side;
                let p = super::stat(NAME, block_average(&self.pa))?;
                let z = super::stat(NAME, ratio_estimate(&self.pa, &self.nt))?;
                Ok(PressureResult {
                    pressure: Some(Scalar::scaled(&p, 1.0 / area)),
                    reduced: Some(Scalar::from_estimate(&z)),
                    nu: Some(self.n as f64 * std::f64::consts::FRAC_PI_4 / area),
                    profile: None,
                    reduced_profile: None,
                    wall_inner: None,
                    wall_outer: None,
                    intervals,
                })
            }
            Region::Annulus { r_int, r_ext } => {
                let bins = self
                    .bins
                    .as_ref()
                    .ok_or_else(|| RunError::Contract("pressure: annulus without bins".into()))?;
                let areas = bins.areas();
                let mut p_est = Vec::new();
                let mut z_est = Vec::new();
                #[allow(
                    clippy::needless_range_loop,
                    reason = "k indexes several parallel per-bin arrays"
                )]
                for k in 0..bins.len() {
                    let p = super::stat(NAME, block_average(&self.pa_bin[k]))?;
                    p_est.push(Some(crate::stats::Estimate {
                        mean: p.mean / areas[k],
                        error: p.error / areas[k],
                        ..p
                    }));
                    z_est.push(match ratio_estimate(&self.pa_bin[k], &self.kin_bin[k]) {
                        Ok(z) => Some(z),
                        Err(crate::stats::StatsError::ZeroDenominator) => None,
                        Err(e) => {
                            return Err(RunError::Statistics {
                                observable: NAME,
                                source: e,
                            });
                        }
                    });
                }
                let tau = std::f64::consts::TAU;
                let wi = super::stat(NAME, ratio_estimate(&self.impulse_inner, &self.dt))?;
                let wo = super::stat(NAME, ratio_estimate(&self.impulse_outer, &self.dt))?;
                Ok(PressureResult {
                    pressure: None,
                    reduced: None,
                    nu: None,
                    profile: Some(RadialProfile::from_estimates(bins, &p_est, 1.0)),
                    reduced_profile: Some(RadialProfile::from_estimates(bins, &z_est, 1.0)),
                    wall_inner: Some(Scalar::scaled(&wi, 1.0 / (tau * r_int))),
                    wall_outer: Some(Scalar::scaled(&wo, 1.0 / (tau * r_ext))),
                    intervals,
                })
            }
        }
    }
}

impl Observer for PressureObserver {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        self.n = v.n;
        let Some((prev, dt)) = Previous::step(&mut self.prev, v) else {
            return;
        };
        self.dt.push(dt);
        self.impulse_inner
            .push(v.acc.wall_impulse_inner - prev.acc.wall_impulse_inner);
        self.impulse_outer
            .push(v.acc.wall_impulse_outer - prev.acc.wall_impulse_outer);
        match self.region {
            Region::PeriodicBox { .. } => {
                let n = v.n.max(1) as f64;
                let (mut sx, mut sy, mut s2) = (0.0, 0.0, 0.0);
                for u in v.velocities {
                    sx += u[0];
                    sy += u[1];
                    s2 += u[0] * u[0] + u[1] * u[1];
                }
                let dof = if v.n > 1 { n - 1.0 } else { 1.0 };
                let nt = n * 0.5 * (s2 - (sx * sx + sy * sy) / n) / dof;
                let dvir = v.acc.virial - prev.acc.virial;
                self.nt.push(nt);
                self.pa.push(nt + dvir / (2.0 * dt));
            }
            Region::Annulus { .. } => {
                let Some(bins) = &self.bins else { return };
                if v.acc.virial_by_bin.len() != bins.len()
                    || prev.acc.virial_by_bin.len() != bins.len()
                {
                    self.grid_mismatch = Some((v.acc.virial_by_bin.len(), bins.len()));
                    return;
                }
                let mut kin = vec![0.0; bins.len()];
                for (p, u) in v.positions.iter().zip(v.velocities) {
                    if let Some(k) = bins.bin_of(fmath::hypot(p[0], p[1])) {
                        kin[k] += 0.5 * (u[0] * u[0] + u[1] * u[1]);
                    }
                }
                #[allow(
                    clippy::needless_range_loop,
                    reason = "k indexes several parallel per-bin arrays"
                )]
                for k in 0..bins.len() {
                    let dvir = v.acc.virial_by_bin[k] - prev.acc.virial_by_bin[k];
                    self.kin_bin[k].push(kin[k]);
                    self.pa_bin[k].push(kin[k] + dvir / (2.0 * dt));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::observables::testing::view;
    use crate::md::sample::Accumulators;

    #[test]
    fn ideal_gas_box_has_reduced_pressure_one() {
        // No collisions: P A = N T exactly, βP/n = 1.
        let mut o = PressureObserver::new(Region::PeriodicBox { side: 10.0 }, None);
        let acc = Accumulators::default();
        let pos = [[1.0, 1.0], [5.0, 5.0], [7.0, 2.0]];
        for s in 0..10 {
            let a = 1.0 + 0.1 * s as f64;
            let vel = [[a, 0.0], [-a, 0.5], [0.0, -0.5]];
            o.on_sample(&view(s as f64, &pos, &vel, &acc));
        }
        let r = o.finish().unwrap();
        let z = r.reduced.unwrap();
        assert!((z.value - 1.0).abs() < 1e-12 && z.error < 1e-12, "{z:?}");
        assert_eq!(r.intervals, 9);
        assert!((r.nu.unwrap() - 3.0 * std::f64::consts::FRAC_PI_4 / 100.0).abs() < 1e-15);
    }

    #[test]
    fn virial_adds_its_rate() {
        // Virial grows by 2 per unit time: P A = N T + 1.
        let mut o = PressureObserver::new(Region::PeriodicBox { side: 4.0 }, None);
        let pos = [[1.0, 1.0], [3.0, 3.0]];
        let vel = [[1.0, 0.0], [-1.0, 0.0]]; // N T = 2 · ½ · 2 / 1 = 2
        for s in 0..5 {
            let acc = Accumulators {
                virial: 2.0 * s as f64,
                ..Default::default()
            };
            o.on_sample(&view(s as f64, &pos, &vel, &acc));
        }
        let r = o.finish().unwrap();
        assert!((r.pressure.unwrap().value - 3.0 / 16.0).abs() < 1e-12);
        assert!((r.reduced.unwrap().value - 1.5).abs() < 1e-12);
    }

    #[test]
    fn wall_flux_per_unit_length() {
        let bins = RadialBins::new(10.0, 20.0, 2).unwrap();
        let mut o = PressureObserver::new(
            Region::Annulus {
                r_int: 10.0,
                r_ext: 20.0,
            },
            Some(bins),
        );
        let pos = [[15.0, 0.0]];
        let vel = [[0.0, 1.0]];
        for s in 0..6 {
            let acc = Accumulators {
                virial_by_bin: vec![0.0, 0.0],
                wall_impulse_inner: 3.0 * s as f64,
                wall_impulse_outer: 1.0 * s as f64,
                ..Default::default()
            };
            o.on_sample(&view(0.5 * s as f64, &pos, &vel, &acc));
        }
        let r = o.finish().unwrap();
        let tau = std::f64::consts::TAU;
        assert!((r.wall_inner.unwrap().value - 6.0 / (tau * 10.0)).abs() < 1e-12);
        assert!((r.wall_outer.unwrap().value - 2.0 / (tau * 20.0)).abs() < 1e-12);
        // Ideal gas in the occupied bin: P/(nT) = 1; the empty bin is null.
        let z = r.reduced_profile.unwrap();
        assert!((z.value[1].unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(z.value[0], None);
    }

    #[test]
    fn missing_engine_virial_grid_is_an_error() {
        let bins = RadialBins::new(10.0, 20.0, 2).unwrap();
        let mut o = PressureObserver::new(
            Region::Annulus {
                r_int: 10.0,
                r_ext: 20.0,
            },
            Some(bins),
        );
        let acc = Accumulators::default();
        for s in 0..3 {
            o.on_sample(&view(s as f64, &[[15.0, 0.0]], &[[0.0, 1.0]], &acc));
        }
        assert!(matches!(o.finish(), Err(RunError::Contract(_))));
    }
}
