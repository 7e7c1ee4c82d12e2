//! `com`: centre-of-mass trajectory of the granulate (paper Sec. III, Fig. 6).
//!
//! ```text
//! R_cm(t) = (1/N) Σ_i r_i(t)       (origin at the annulus centre)
//! ```
//! Annulus only (in a periodic box the centre of mass of wrapped positions
//! is meaningless). Also ⟨|R_cm|⟩ ± error, a scalar measure of how far the
//! granulate sits off-centre (zero for a deterministic annular state, a
//! fluctuation level ∝ 1/√N for a fluctuating one).
use super::{RunError, Scalar};
use crate::md::fmath;
use crate::md::sample::{Observer, SampleView};
use serde::{Deserialize, Serialize};

/// Collects R_cm per sample.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ComObserver {
    time: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
}

/// `observables.com`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComResult {
    /// Sample times.
    pub time: Vec<f64>,
    /// x of the centre of mass (d).
    pub x: Vec<f64>,
    /// y of the centre of mass (d).
    pub y: Vec<f64>,
    /// ⟨|R_cm|⟩.
    pub radius: Scalar,
}

impl ComObserver {
    /// An empty observer.
    pub fn new() -> Self {
        Self::default()
    }

    /// The result.
    ///
    /// # Errors
    /// [`RunError::Statistics`] with fewer than 2 samples.
    pub fn finish(&self) -> Result<ComResult, RunError> {
        let r: Vec<f64> = self
            .x
            .iter()
            .zip(&self.y)
            .map(|(x, y)| fmath::hypot(*x, *y))
            .collect();
        Ok(ComResult {
            time: self.time.clone(),
            x: self.x.clone(),
            y: self.y.clone(),
            radius: Scalar::of_series("com", &r)?,
        })
    }
}

impl Observer for ComObserver {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        let n = v.n.max(1) as f64;
        self.time.push(v.time);
        self.x
            .push(v.positions.iter().map(|p| p[0]).sum::<f64>() / n);
        self.y
            .push(v.positions.iter().map(|p| p[1]).sum::<f64>() / n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::observables::testing::view;
    use crate::md::sample::Accumulators;

    #[test]
    fn centre_of_mass_of_known_points() {
        let acc = Accumulators::default();
        let vel = [[0.0; 2]; 3];
        let mut o = ComObserver::new();
        o.on_sample(&view(
            0.0,
            &[[1.0, 0.0], [2.0, 0.0], [3.0, 3.0]],
            &vel,
            &acc,
        ));
        o.on_sample(&view(
            1.0,
            &[[-1.0, 0.0], [1.0, 0.0], [0.0, 0.0]],
            &vel,
            &acc,
        ));
        let r = o.finish().unwrap();
        assert_eq!(r.x, vec![2.0, 0.0]);
        assert_eq!(r.y, vec![1.0, 0.0]);
        assert!((r.radius.value - 0.5 * 5f64.sqrt()).abs() < 1e-12);
    }
}
