//! `transport`: the collisional energy loss per radial bin and the radial
//! heat flux, measured two ways (annulus only; issue 21).
//!
//! Steady energy balance of the driven gas (no mean flow): ∇·q = −I, with
//! I the collisional loss per unit area and time. With the flux radial and
//! zero at the non-thermal (elastic) wall, the power through the circle of
//! radius r, Q(r) = 2π r q(r), is the power dissipated beyond r:
//! ```text
//! Q_balance(r) = ± [ Σ_{bins beyond r} L_k + L_wall ] / Δt
//! ```
//! (sign + with the thermal wall inside, − outside; L_k the loss of the
//! collisions whose contact point lies in bin k, L_wall the loss at an
//! inelastic wall). Independently, the direct (Irving–Kirkwood) estimate
//! adds the kinetic flux and the collisional transfer across the circle:
//! ```text
//! Q_direct(r) = 2π r · Σ_{i near r} ½|v_i|² v_r,i / A  +  (Σ_{pairs straddling r} ΔE) / Δt
//! ```
//! the kinetic part from the velocities at each sample (the bins on both
//! sides of the edge, averaged), the collisional part from the engine's
//! `transfer_by_edge` (the energy gained by the outer disk, or lost by the
//! inner one when the loss happens outside the circle). Both are
//! evaluated at the inner bin edges; errors by block averaging of the
//! per-interval sums (ratio estimates with the interval lengths).
//!
//! Units: MD units (d = m = 1, energies in T units): I in T/(d² t),
//! Q in T/t (power through the whole circle).
use super::{Previous, RadialBins, RadialProfile, RunError, Scalar};
use crate::md::fmath;
use crate::md::sample::{Observer, SampleView};
use crate::stats::ratio_estimate;
use serde::{Deserialize, Serialize};

/// Collects per-interval loss, transfer and kinetic-flux sums.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TransportObserver {
    bins: RadialBins,
    /// The thermal wall is the inner one (main setting).
    thermal_inner: bool,
    prev: Option<Previous>,
    dt: Vec<f64>,
    /// Loss per bin per interval, `[bin][interval]`.
    loss: Vec<Vec<f64>>,
    /// Loss not in any bin (an inelastic wall) per interval.
    wall_loss: Vec<f64>,
    /// Collisional transfer across each edge per interval, `[edge][interval]`.
    transfer: Vec<Vec<f64>>,
    /// Kinetic radial energy flux Σ ½|v|² v_r per bin at the sample that
    /// closes each interval, `[bin][interval]`.
    kinetic: Vec<Vec<f64>>,
    /// The engine's tallies did not match the grid at some sample.
    grid_mismatch: Option<(usize, usize)>,
    /// The domain has an inelastic wall: report its share of the loss.
    #[serde(default)]
    lossy_wall: bool,
}

/// `observables.transport`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransportResult {
    /// Collisional loss per unit area and time per bin, I_MD(r).
    pub loss: RadialProfile,
    /// The inner bin edges (d) where the fluxes are given.
    pub edges: Vec<f64>,
    /// Power through each edge's circle from the energy balance.
    pub q_balance: Vec<Scalar>,
    /// Power through each edge's circle, kinetic + collisional transfer.
    pub q_direct: Vec<Scalar>,
    /// The mean of `q_direct` over every edge, per interval, then its rate
    /// and block error: with no energy lost (μ = 1, elastic or thermal
    /// walls) the power through every circle is the same Q, and averaging
    /// the edges before the error analysis divides the kinetic-flux noise
    /// by ≈ √edges (the edges hold different disks). Meaningless when
    /// energy is lost (Q then varies with r).
    pub q_direct_mean: Scalar,
    /// Of `q_direct`: the collisional-transfer part.
    pub q_collisional: Vec<Scalar>,
    /// Power lost at an inelastic wall (0 with elastic walls).
    pub wall_loss: Scalar,
    /// The share of all dissipated power lost at the inelastic wall,
    /// `Σ L_wall / Σ (L_wall + Σ_k L_k)` (ratio estimate over the
    /// intervals; in a steady state the share of the injected power).
    /// Absent with elastic walls.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_loss_fraction: Option<Scalar>,
    /// Number of sample intervals used.
    pub intervals: usize,
}

impl TransportObserver {
    /// Observer on `bins` (equal to the engine's virial grid, with its
    /// transport tallies on); `thermal_inner` for the main setting.
    pub fn new(bins: RadialBins, thermal_inner: bool) -> Self {
        let k = bins.len();
        Self {
            bins,
            thermal_inner,
            prev: None,
            dt: Vec::new(),
            loss: vec![Vec::new(); k],
            wall_loss: Vec::new(),
            transfer: vec![Vec::new(); k + 1],
            kinetic: vec![Vec::new(); k],
            grid_mismatch: None,
            lossy_wall: false,
        }
    }

    /// With `lossy` (an inelastic wall in the domain) the result carries
    /// the wall's share of the loss, [`TransportResult::wall_loss_fraction`].
    #[must_use]
    pub fn with_lossy_wall(mut self, lossy: bool) -> Self {
        self.lossy_wall = lossy;
        self
    }

    /// The result.
    ///
    /// # Errors
    /// [`RunError::Statistics`] with too few intervals;
    /// [`RunError::Contract`] if the engine's tallies did not match the grid.
    pub fn finish(&self) -> Result<TransportResult, RunError> {
        const NAME: &str = "transport";
        if let Some((got, want)) = self.grid_mismatch {
            return Err(RunError::Contract(format!(
                "transport: engine loss_by_bin has {got} bins, observer grid has {want} (transport tallies off?)"
            )));
        }
        let rate = |x: &[f64]| super::stat(NAME, ratio_estimate(x, &self.dt));
        let areas = self.bins.areas();
        let mut loss_est = Vec::new();
        for (k, l) in self.loss.iter().enumerate() {
            let e = rate(l)?;
            loss_est.push(Some(crate::stats::Estimate {
                mean: e.mean / areas[k],
                error: e.error / areas[k],
                ..e
            }));
        }
        let edges = self.bins.grid.edges();
        let nb = self.bins.len();
        let n_int = self.dt.len();
        let (mut q_balance, mut q_direct, mut q_coll, mut inner_edges) =
            (vec![], vec![], vec![], vec![]);
        let mut direct_sum = vec![0.0; n_int];
        for (j, &e) in edges.iter().enumerate().take(nb).skip(1) {
            // Σ of the losses on the non-thermal side of the edge, per interval.
            let beyond: Vec<f64> = (0..n_int)
                .map(|t| {
                    let bins_beyond: f64 = if self.thermal_inner {
                        (j..nb).map(|k| self.loss[k][t]).sum()
                    } else {
                        -(0..j).map(|k| self.loss[k][t]).sum::<f64>()
                    };
                    let wall = if self.thermal_inner { 1.0 } else { -1.0 } * self.wall_loss[t];
                    bins_beyond + wall
                })
                .collect();
            let kin_flux = |t: usize| {
                let d = |k: usize| self.kinetic[k][t] / areas[k];
                std::f64::consts::TAU * e * 0.5 * (d(j - 1) + d(j))
            };
            let direct: Vec<f64> = (0..n_int)
                .map(|t| self.transfer[j][t] + self.dt[t] * kin_flux(t))
                .collect();
            q_balance.push(Scalar::from_estimate(&rate(&beyond)?));
            for (acc, d) in direct_sum.iter_mut().zip(&direct) {
                *acc += d;
            }
            q_direct.push(Scalar::from_estimate(&rate(&direct)?));
            q_coll.push(Scalar::from_estimate(&rate(&self.transfer[j])?));
            inner_edges.push(e);
        }
        let k = inner_edges.len().max(1) as f64;
        let mean: Vec<f64> = direct_sum.iter().map(|x| x / k).collect();
        let q_direct_mean = Scalar::from_estimate(&rate(&mean)?);
        Ok(TransportResult {
            loss: RadialProfile::from_estimates(&self.bins, &loss_est, 1.0),
            edges: inner_edges,
            q_balance,
            q_direct_mean,
            q_direct,
            q_collisional: q_coll,
            wall_loss: Scalar::from_estimate(&rate(&self.wall_loss)?),
            wall_loss_fraction: self.wall_loss_fraction()?,
            intervals: n_int,
        })
    }
}

impl TransportObserver {
    /// [`TransportResult::wall_loss_fraction`]; `None` without an
    /// inelastic wall.
    fn wall_loss_fraction(&self) -> Result<Option<Scalar>, RunError> {
        if !self.lossy_wall {
            return Ok(None);
        }
        let total: Vec<f64> = (0..self.dt.len())
            .map(|t| self.wall_loss[t] + self.loss.iter().map(|l| l[t]).sum::<f64>())
            .collect();
        let e = super::stat("transport", ratio_estimate(&self.wall_loss, &total))?;
        Ok(Some(Scalar::from_estimate(&e)))
    }
}

impl Observer for TransportObserver {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        let Some((prev, dt)) = Previous::step(&mut self.prev, v) else {
            return;
        };
        let nb = self.bins.len();
        for acc in [v.acc, &prev.acc] {
            if acc.loss_by_bin.len() != nb || acc.transfer_by_edge.len() != nb + 1 {
                self.grid_mismatch = Some((acc.loss_by_bin.len(), nb));
                return;
            }
        }
        self.dt.push(dt);
        let mut in_bins = 0.0;
        for k in 0..nb {
            let l = v.acc.loss_by_bin[k] - prev.acc.loss_by_bin[k];
            in_bins += l;
            self.loss[k].push(l);
        }
        self.wall_loss
            .push(v.acc.energy_dissipated - prev.acc.energy_dissipated - in_bins);
        for (j, t) in self.transfer.iter_mut().enumerate() {
            t.push(v.acc.transfer_by_edge[j] - prev.acc.transfer_by_edge[j]);
        }
        let mut kin = vec![0.0; nb];
        for (p, u) in v.positions.iter().zip(v.velocities) {
            let r = fmath::hypot(p[0], p[1]);
            if let Some(k) = self.bins.bin_of(r) {
                let vr = (u[0] * p[0] + u[1] * p[1]) / r;
                kin[k] += 0.5 * (u[0] * u[0] + u[1] * u[1]) * vr;
            }
        }
        for (series, x) in self.kinetic.iter_mut().zip(kin) {
            series.push(x);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::observables::testing::view;
    use crate::md::sample::Accumulators;

    /// Loss L per unit time in the outer bin only: Q_balance at the one
    /// inner edge is +L (thermal wall inside) or 0 (outside: nothing lies
    /// on the inner side), and the transfer rate is read back.
    #[test]
    fn balance_counts_the_loss_beyond_each_edge() {
        let bins = RadialBins::new(10.0, 20.0, 2).unwrap();
        for (thermal_inner, want) in [(true, 3.0), (false, 0.0)] {
            let mut o = TransportObserver::new(bins.clone(), thermal_inner);
            let pos = [[12.0, 0.0]];
            let vel = [[0.0, 1.0]]; // no radial velocity: no kinetic flux
            for s in 0..20 {
                let t = s as f64;
                let acc = Accumulators {
                    loss_by_bin: vec![0.0, 3.0 * t],
                    transfer_by_edge: vec![0.0, 2.0 * t, 0.0],
                    energy_dissipated: 3.0 * t,
                    ..Default::default()
                };
                o.on_sample(&view(t, &pos, &vel, &acc));
            }
            let r = o.finish().unwrap();
            assert_eq!(r.edges, vec![15.0]);
            assert!((r.q_balance[0].value - want).abs() < 1e-12, "{r:?}");
            assert!((r.q_direct[0].value - 2.0).abs() < 1e-12, "{r:?}");
            assert!((r.q_direct_mean.value - 2.0).abs() < 1e-12, "{r:?}");
            assert!(r.wall_loss.value.abs() < 1e-12);
            let area = bins.areas()[1];
            assert!((r.loss.value[1].unwrap() - 3.0 / area).abs() < 1e-12);
        }
    }

    /// Wall loss W and bulk loss B per unit time: the wall share is
    /// W/(W + B); absent without an inelastic wall.
    #[test]
    fn wall_loss_fraction_is_the_wall_share() {
        let bins = RadialBins::new(10.0, 20.0, 2).unwrap();
        for (wall, want) in [(1.0, Some(0.25)), (0.0, None)] {
            let mut o = TransportObserver::new(bins.clone(), true).with_lossy_wall(wall > 0.0);
            for s in 0..20 {
                let t = s as f64;
                let acc = Accumulators {
                    loss_by_bin: vec![1.0 * t, 2.0 * t],
                    transfer_by_edge: vec![0.0; 3],
                    energy_dissipated: (3.0 + wall) * t,
                    ..Default::default()
                };
                o.on_sample(&view(t, &[[12.0, 0.0]], &[[0.0, 1.0]], &acc));
            }
            let got = o.finish().unwrap().wall_loss_fraction.map(|s| s.value);
            match (got, want) {
                (Some(g), Some(w)) => assert!((g - w).abs() < 1e-12, "{g}"),
                (g, w) => assert_eq!(g, w),
            }
        }
    }

    #[test]
    fn tallies_off_is_a_contract_error() {
        let bins = RadialBins::new(10.0, 20.0, 2).unwrap();
        let mut o = TransportObserver::new(bins, true);
        let acc = Accumulators::default();
        for s in 0..5 {
            o.on_sample(&view(s as f64, &[[12.0, 0.0]], &[[0.0, 1.0]], &acc));
        }
        assert!(matches!(o.finish(), Err(RunError::Contract(_))));
    }
}
