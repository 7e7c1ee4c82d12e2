//! The growth rate of a mode's mean power in its linear stage (issue 23).
//!
//! In linear fluctuating hydrodynamics the ensemble mean of a mode's power
//! `y(t) = ⟨A_k²⟩/a₀²` obeys `dy/dt = 2γ y + D`: growth (or decay) at twice
//! the mode's rate γ, fed by the noise D of the molecular fluctuations. So
//! ```text
//! y(t) = B e^{2γ (t − t₀)} + C,          C = −D/(2γ)
//! ```
//! (C < 0 for a growing mode that starts at the noise level, C > 0 the
//! plateau of a damped one). [`fit`] finds (γ, B, C) by least squares on
//! the relative residuals `(model − y)/y` (the seed-mean of an exponential
//! variable has a relative error that does not depend on its size): for
//! each γ the best (B, C) is a 2 × 2 linear problem, and γ minimises the
//! residual over a scan refined by golden-section search.
//!
//! A plain line through ln y would read the noise feed D as growth (its
//! slope is 2γ + D/y); the constant C takes it out.
//!
//! # References
//! J. M. Ortiz de Zárate and J. V. Sengers, *Hydrodynamic Fluctuations in
//! Fluids and Fluid Mixtures* (Elsevier, 2006), ch. 2 (linear Langevin
//! dynamics of hydrodynamic modes: the mean power relaxes as above).

/// The fitted `y = B e^{2γ (t − t₀)} + C`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GrowthFit {
    /// The rate γ (of the amplitude; the power grows as e^{2γt}).
    pub gamma: f64,
    /// Amplitude B at t₀ (the first time of the window).
    pub b: f64,
    /// The constant C.
    pub c: f64,
    /// RMS relative residual.
    pub rms: f64,
}

/// Points of the γ scan before the golden-section refinement.
const SCAN_POINTS: usize = 400;
/// Golden-section steps (the bracket shrinks by 0.618 per step).
const REFINE_STEPS: usize = 80;

/// The best (B, C) at rate `gamma`, and the sum of squared relative residuals.
fn linear_part(t: &[f64], y: &[f64], gamma: f64) -> (f64, f64, f64) {
    let t0 = t[0];
    // weighted normal equations for y ≈ B e + C with weights 1/y²
    let (mut see, mut se, mut s1, mut sey, mut sy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&ti, &yi) in t.iter().zip(y) {
        let w = 1.0 / (yi * yi);
        let e = (2.0 * gamma * (ti - t0)).exp();
        see += w * e * e;
        se += w * e;
        s1 += w;
        sey += w * e * yi;
        sy += w * yi;
    }
    let det = see * s1 - se * se;
    let (b, c) = if det.abs() > 1e-300 {
        ((sey * s1 - se * sy) / det, (see * sy - se * sey) / det)
    } else {
        (sy / s1, 0.0)
    };
    let ss = t
        .iter()
        .zip(y)
        .map(|(&ti, &yi)| {
            let r = (b * (2.0 * gamma * (ti - t0)).exp() + c - yi) / yi;
            r * r
        })
        .sum();
    (b, c, ss)
}

/// Fit `y = B e^{2γ (t − t[0])} + C` on the window `t`, `y` (y > 0), with
/// γ searched in `[−gamma_max, gamma_max]`. `None` for fewer than 4 points,
/// unequal lengths, a non-positive or non-finite y, or a bad bound.
pub fn fit(t: &[f64], y: &[f64], gamma_max: f64) -> Option<GrowthFit> {
    if t.len() < 4
        || t.len() != y.len()
        || !(gamma_max.is_finite() && gamma_max > 0.0)
        || y.iter().any(|v| !(v.is_finite() && *v > 0.0))
        || t.iter().any(|v| !v.is_finite())
    {
        return None;
    }
    let ss = |g: f64| linear_part(t, y, g).2;
    let step = 2.0 * gamma_max / SCAN_POINTS as f64;
    let grid = |i: usize| -gamma_max + step * i as f64;
    let best = (0..=SCAN_POINTS)
        .map(|i| (i, ss(grid(i))))
        .filter(|(_, s)| s.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))?
        .0;
    // golden section on the bracket around the best grid point
    let (mut a, mut b) = (
        grid(best.saturating_sub(1)),
        grid((best + 1).min(SCAN_POINTS)),
    );
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - phi * (b - a), a + phi * (b - a));
    let (mut f1, mut f2) = (ss(x1), ss(x2));
    for _ in 0..REFINE_STEPS {
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - phi * (b - a);
            f1 = ss(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + phi * (b - a);
            f2 = ss(x2);
        }
    }
    let gamma = 0.5 * (a + b);
    let (bb, c, s) = linear_part(t, y, gamma);
    Some(GrowthFit {
        gamma,
        b: bb,
        c,
        rms: (s / t.len() as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_growth_with_a_noise_feed_and_a_damped_plateau() {
        let t: Vec<f64> = (0..40).map(|i| 100.0 * i as f64).collect();
        // growing: starts at 1, fed: C = −0.8
        let y: Vec<f64> = t
            .iter()
            .map(|&x| 1.8 * (2.0 * 4e-4 * x).exp() - 0.8)
            .collect();
        let f = fit(&t, &y, 3e-3).unwrap();
        assert!((f.gamma - 4e-4).abs() < 1e-9, "{f:?}");
        assert!((f.c + 0.8).abs() < 1e-6 && f.rms < 1e-9);
        // damped towards a plateau 50
        let y: Vec<f64> = t
            .iter()
            .map(|&x| 50.0 - 49.0 * (-2.0 * 5e-4 * x).exp())
            .collect();
        let f = fit(&t, &y, 3e-3).unwrap();
        assert!(
            (f.gamma + 5e-4).abs() < 1e-9 && (f.c - 50.0).abs() < 1e-5,
            "{f:?}"
        );
        // a line through ln y would read the feed as faster growth
        let y: Vec<f64> = t
            .iter()
            .map(|&x| 1.8 * (2.0 * 4e-4 * x).exp() - 0.8)
            .collect();
        let (_, slope) = crate::stats::line_fit(
            &t[..10],
            &y[..10].iter().map(|v| v.ln()).collect::<Vec<_>>(),
        );
        assert!(slope / 2.0 > 5e-4);
    }

    #[test]
    fn refuses_bad_windows() {
        let t = [0.0, 1.0, 2.0, 3.0];
        assert!(fit(&t, &[1.0, 2.0, 3.0], 1.0).is_none());
        assert!(fit(&t, &[1.0, 2.0, -3.0, 4.0], 1.0).is_none());
        assert!(fit(&t[..3], &[1.0, 2.0, 3.0], 1.0).is_none());
        assert!(fit(&t, &[1.0, 2.0, 3.0, 4.0], 0.0).is_none());
    }
}
