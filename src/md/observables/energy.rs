//! `energy`: total kinetic energy and collisions per particle.
//!
//! ```text
//! E(t)   = ½ Σ_i |v_i|²          (m = 1; paper Sec. III, steady-state monitor)
//! cpp(t) = collisions(t) / N     (disk–disk collisions per particle)
//! ```
//! The result carries the series (time, cpp, E) and ⟨E⟩ ± block error over
//! the samples after the warm-up.
use super::{RunError, Scalar};
use crate::md::sample::{Observer, SampleView};
use serde::{Deserialize, Serialize};

/// Collects E(t) and cpp(t) at each sample.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct EnergyObserver {
    n: usize,
    time: Vec<f64>,
    cpp: Vec<f64>,
    energy: Vec<f64>,
}

/// `observables.energy`: `{"value": ⟨E⟩, "error": ..., ...}` plus series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnergyResult {
    /// ⟨E⟩ over the samples.
    #[serde(flatten)]
    pub mean: Scalar,
    /// ⟨E⟩ / N, the energy per disk.
    pub per_disk: Scalar,
    /// Sample times.
    pub time: Vec<f64>,
    /// Collisions per particle at each sample.
    pub cpp: Vec<f64>,
    /// Kinetic energy at each sample.
    pub kinetic_energy: Vec<f64>,
}

/// Total kinetic energy ½ Σ |v|² of a set of velocities (m = 1).
pub fn kinetic_energy(v: &[[f64; 2]]) -> f64 {
    0.5 * v.iter().map(|u| u[0] * u[0] + u[1] * u[1]).sum::<f64>()
}

impl EnergyObserver {
    /// An empty observer.
    pub fn new() -> Self {
        Self::default()
    }

    /// The result.
    ///
    /// # Errors
    /// [`RunError::Statistics`] with fewer than 2 samples.
    pub fn finish(&self) -> Result<EnergyResult, RunError> {
        let e = super::stat("energy", crate::stats::block_average(&self.energy))?;
        Ok(EnergyResult {
            mean: Scalar::from_estimate(&e),
            per_disk: Scalar::scaled(&e, 1.0 / self.n.max(1) as f64),
            time: self.time.clone(),
            cpp: self.cpp.clone(),
            kinetic_energy: self.energy.clone(),
        })
    }
}

impl Observer for EnergyObserver {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        self.n = v.n;
        self.time.push(v.time);
        self.cpp.push(v.collisions as f64 / v.n.max(1) as f64);
        self.energy.push(kinetic_energy(v.velocities));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::observables::testing::view;
    use crate::md::sample::Accumulators;

    #[test]
    fn energy_of_known_velocities() {
        let acc = Accumulators::default();
        let pos = [[0.0, 0.0]; 2];
        let mut o = EnergyObserver::new();
        o.on_sample(&view(1.0, &pos, &[[1.0, 0.0], [0.0, 2.0]], &acc));
        o.on_sample(&view(2.0, &pos, &[[3.0, 0.0], [0.0, 0.0]], &acc));
        let r = o.finish().unwrap();
        assert_eq!(r.kinetic_energy, vec![2.5, 4.5]);
        assert_eq!(r.mean.value, 3.5);
        assert_eq!(r.per_disk.value, 1.75);
        assert_eq!(r.cpp, vec![50.0, 100.0]);
        // Two samples: an error exists but cannot be trusted.
        assert!(!r.mean.reliable);
        assert!(EnergyObserver::new().finish().is_err());
    }
}
