//! The critical point of the spinodal at fixed Ω.
//!
//! With `φ(z_el; Λ) = ∂z_t/∂z_el` (whose sign is that of `∂P/∂f`, see
//! [`super::spinodal`]), the spinodal at Λ is `{φ < 0}`. It shrinks to a
//! point where the minimum of φ over z_el touches zero:
//!
//! ```text
//! ψ(Λ) = min_{z_el} φ(z_el; Λ),     ψ(Λ_c) = 0
//! ```
//!
//! there `φ = ∂φ/∂z_el = 0`, i.e. `∂P/∂f = ∂²P/∂f² = 0`. The inner minimum
//! is a root of `∂φ/∂z_el` (second variational equations, no differencing;
//! its value is insensitive to the location error); the outer equation is
//! solved by Brent's method in `ln Λ` after a doubling search for a sign
//! change of ψ.
//!
//! # References
//! The paper, Section II (the spinodal shrinks to a point at (Λ_c, f_c));
//! Khain, Meerson & Sasorov, PRE 70, 051310 (2004).
use super::HydroError;
use super::annular::{
    HydroParams, WallSetting, check_rtol, pressure_of_z_thermal, sensitivities, z_elastic_search,
};
use super::constitutive::Z_STAR;
use super::roots::brent_known;
use super::spinodal::{PhiMinimum, phi_minima, phi_minimum_in};
use crate::perturb::Perturbation;
use std::cell::Cell;

/// The critical point `(Λ_c, f_c, P_c)` at fixed Ω.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CriticalPoint {
    /// Ω.
    pub omega: f64,
    /// Critical loss parameter.
    pub lambda_c: f64,
    /// Critical area fraction over close packing.
    pub f_c: f64,
    /// Critical rescaled pressure.
    pub p_c: f64,
    /// z at the elastic wall of the critical state.
    pub z_elastic_c: f64,
}

/// Range of Λ searched for the critical point at Ω:
/// `[1e-8, 1e9 max(1, (Ω − 1)⁻²)]` (in the slab limit Ω → 1,
/// Λ_c ≈ 344/(Ω − 1)²).
pub fn lambda_search(omega: f64) -> (f64, f64) {
    let slab = 1.0 / ((omega - 1.0) * (omega - 1.0));
    (1e-8, 1e9 * slab.max(1.0))
}

fn global_min(p: &HydroParams, rtol: f64) -> Result<Option<PhiMinimum>, HydroError> {
    Ok(phi_minima(p, rtol)?
        .into_iter()
        .min_by(|a, b| a.phi.total_cmp(&b.phi)))
}

/// The critical point at aspect ratio `omega`.
///
/// # Errors
/// [`HydroError::Invalid`] for Ω ≤ 1 or bad rtol; [`HydroError::NoBracket`]
/// if ψ does not change sign in [`lambda_search`]; solver errors.
pub fn critical_point(
    omega: f64,
    setting: WallSetting,
    rtol: f64,
) -> Result<CriticalPoint, HydroError> {
    critical_point_with(omega, setting, Perturbation::None, rtol)
}

/// [`critical_point`] under a test-only `perturbation`, which every
/// `HydroParams` of the Λ search carries.
///
/// # Errors
/// As [`critical_point`].
pub fn critical_point_with(
    omega: f64,
    setting: WallSetting,
    perturbation: Perturbation,
    rtol: f64,
) -> Result<CriticalPoint, HydroError> {
    let template = HydroParams::new(omega, 1.0, setting)?.with_perturbation(perturbation);
    critical_point_of(&template, rtol)
}

/// [`critical_point`] of the family of `template` over Λ: every other
/// parameter (the setting, an inelastic wall's β_w, a test perturbation)
/// is kept, so with an inelastic wall the critical point is that of fixed
/// R and μ_w (β_w fixed, μ varying with Λ).
///
/// # Errors
/// As [`critical_point`].
pub fn critical_point_of(template: &HydroParams, rtol: f64) -> Result<CriticalPoint, HydroError> {
    check_rtol(rtol)?;
    let omega = template.omega();
    let params = |lambda: f64| template.with_lambda(lambda);
    let irtol = (0.1 * rtol).max(super::annular::RTOL_MIN);
    // ψ(Λ) by a full scan, returning the minimum.
    let psi_full = |lambda: f64| -> Result<Option<PhiMinimum>, HydroError> {
        global_min(&params(lambda)?, irtol)
    };
    // Doubling search for a sign change of ψ, starting near the slab
    // estimate 300/(Ω − 1)².
    let (lmin, lmax) = lambda_search(omega);
    let start = (300.0 / ((omega - 1.0) * (omega - 1.0))).clamp(1e-3, 1e12);
    let (mut lo, mut hi): (f64, f64) = (start, start);
    let mut m = psi_full(lo)?;
    let below = |m: &Option<PhiMinimum>| m.is_some_and(|m| m.phi < 0.0);
    let (mut m_lo, mut m_hi);
    if below(&m) {
        m_hi = m;
        loop {
            lo /= 2.0;
            if lo < lmin {
                return Err(no_bracket(omega));
            }
            m = psi_full(lo)?;
            if !below(&m) {
                m_lo = m;
                break;
            }
            hi = lo;
            m_hi = m;
        }
    } else {
        m_lo = m;
        loop {
            hi *= 2.0;
            if hi > lmax {
                return Err(no_bracket(omega));
            }
            m = psi_full(hi)?;
            if below(&m) {
                m_hi = m;
                break;
            }
            lo = hi;
            m_lo = m;
        }
    }
    // ψ(lo) may have no interior minimum at all (φ monotone): use the
    // minimum at hi to seed local scans.
    let seed = m_hi.expect("ψ(hi) < 0 has a minimum");
    let last_x = Cell::new(seed.x);
    let psi_local = |lnl: f64| -> Result<f64, HydroError> {
        let p = params(lnl.exp())?;
        let x0 = last_x.get();
        let m = match phi_minimum_in(&p, irtol, x0 - 1.0, x0 + 1.0, 9) {
            Ok(m) => m,
            Err(HydroError::NoBracket { .. }) => match global_min(&p, irtol)? {
                Some(m) => m,
                // φ monotone: ψ is its smallest end value, which is positive
                None => return positive_end(&p, irtol),
            },
            Err(e) => return Err(e),
        };
        last_x.set(m.x);
        Ok(m.phi)
    };
    let psi_lo = match m_lo {
        Some(m) => m.phi,
        None => positive_end(&params(lo)?, irtol)?,
    };
    let lnl = brent_known(
        "critical Λ (ψ = min ∂z_t/∂z_el = 0)",
        psi_local,
        lo.ln(),
        psi_lo,
        hi.ln(),
        seed.phi,
        rtol,
    )?;
    let lambda_c = lnl.exp();
    let p = params(lambda_c)?;
    let x0 = last_x.get();
    let m = phi_minimum_in(&p, irtol, x0 - 1.0, x0 + 1.0, 9)?;
    let z_c = Z_STAR + m.x.exp();
    let s = sensitivities(&p, z_c, irtol, false)?;
    Ok(CriticalPoint {
        omega,
        lambda_c,
        f_c: s.f,
        p_c: pressure_of_z_thermal(&p, s.z_thermal),
        z_elastic_c: z_c,
    })
}

fn positive_end(p: &HydroParams, rtol: f64) -> Result<f64, HydroError> {
    let (a, b) = z_elastic_search(p);
    Ok(sensitivities(p, a, rtol, false)?
        .dzt
        .min(sensitivities(p, b, rtol, false)?.dzt))
}

fn no_bracket(omega: f64) -> HydroError {
    let (lo, hi) = lambda_search(omega);
    HydroError::NoBracket {
        what: format!("critical Λ at Ω = {omega} (min over z_Ω of ∂z_t/∂z_Ω changes sign)"),
        lo,
        hi,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::spinodal::spinodal;

    /// As Ω → 1 the annulus becomes a slab and both settings tend to the same
    /// critical point, Λ_c (Ω − 1)² → const, with an O(Ω − 1) difference.
    #[test]
    fn both_settings_tend_to_the_same_slab_limit() {
        let scaled = |omega: f64, s| {
            let c = critical_point(omega, s, 1e-9).unwrap();
            (c.lambda_c * (omega - 1.0) * (omega - 1.0), c.f_c)
        };
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        let (m1, s1) = (
            scaled(1.01, WallSetting::Main),
            scaled(1.01, WallSetting::Swapped),
        );
        let (m2, s2) = (
            scaled(1.001, WallSetting::Main),
            scaled(1.001, WallSetting::Swapped),
        );
        for (a, b, c, d) in [(m1.0, s1.0, m2.0, s2.0), (m1.1, s1.1, m2.1, s2.1)] {
            let (d1, d2) = (rel(a, b), rel(c, d));
            assert!(
                d1 < 0.05 && d2 < 0.2 * d1,
                "main vs swapped: {d1} at Ω = 1.01, {d2} at 1.001"
            );
            assert!(rel(c, a) < 0.02, "Ω = 1.001 vs 1.01: {c} vs {a}");
        }
        // the slab limit (Λ_c (Ω−1)² ≈ 344, f_c ≈ 0.0950) also at Ω = 1.0001
        let m3 = scaled(1.0001, WallSetting::Main);
        assert!(
            rel(m3.0, m2.0) < 2e-3 && rel(m3.1, m2.1) < 2e-3,
            "{m3:?} vs {m2:?}"
        );
    }

    #[test]
    fn spinodal_exists_just_above_and_not_just_below_lambda_c() {
        for setting in [WallSetting::Main, WallSetting::Swapped] {
            let c = critical_point(1.5, setting, 1e-9).unwrap();
            let above = HydroParams::new(1.5, c.lambda_c * 1.01, setting).unwrap();
            let below = HydroParams::new(1.5, c.lambda_c * 0.99, setting).unwrap();
            let (f1, f2) = spinodal(&above, 1e-10)
                .unwrap()
                .expect("spinodal above Λ_c");
            assert!(
                f1 < c.f_c && c.f_c < f2,
                "{setting:?}: f_c = {} not in ({f1}, {f2})",
                c.f_c
            );
            assert!(f2 - f1 < 0.2 * c.f_c, "interval not small near Λ_c");
            assert_eq!(spinodal(&below, 1e-10).unwrap(), None, "{setting:?}");
        }
    }
}
