//! The inelastic non-thermal wall: its energy condition in the
//! hydrostatic variables.
//!
//! # Derivation (m = d = 1)
//! A disk that hits the flat wall with normal speed `v_n` leaves with
//! `μ_w v_n` (the MD's wall rule, the same as its disk–disk rule; paper,
//! Sec. IV) and loses `(1 − μ_w²) v_n²/2`. With a Maxwellian at the gas
//! temperature `T` at contact and the contact density `n_w = p/T` (the
//! hard-wall contact theorem, as in the jump model of [`super::model`]), the
//! wall collision rate per unit length is `j = n_w √(T/(2π))` and the
//! flux-weighted `⟨v_n²⟩ = 2T`, so the wall absorbs per unit length and time
//!
//! ```text
//! D_w = (1 − μ_w²) n_w T^{3/2} / √(2π) = (1 − μ_w²) p T^{1/2} / √(2π).
//! ```
//!
//! The heat flux into the wall carries it: `−κ ∂T/∂n = D_w`, `n` the
//! gas-side normal pointing into the wall. With the paper's closure,
//! `κ∇T = (2/√π) p^{3/2} n_c^{−1/2} F(Z) ∇Z` and
//! `T = p Z/(n_c (1 + 2G))`, so in `r = r_phys/R`
//!
//! ```text
//! F(z) ∂z/∂n = −β_w h(z),   h(z) = √(z/(1 + 2G(z))) = √(T/P),
//! β_w = (1 − μ_w²) R/(2√2)            (R in disk diameters).
//! ```
//!
//! `β_w` is the new dimensionless group (the wall's loss over the
//! conduction across the annulus); `h` carries the contact density and the
//! wall's velocity weighting. At `μ_w = 1`, `β_w = 0` and the condition is
//! the paper's `z'(Ω) = 0`. Unlike Λ = (2π/3)(1 − μ)R², `β_w` is linear in
//! `R` and fixes `R` and `μ_w` separately: at fixed Λ a larger annulus has
//! a wall that matters more. The same closure `κ → c κ`
//! ([`super::kappa`]) enters both sides (`F → cF`), so `h` is unchanged.
//!
//! Linearised about the annular state `z`, the condition on the
//! perturbation `Γ = F(z) Ξ` of `Ψ = ∫F dZ` is the Robin condition
//! `∂Γ/∂n = −β_w (h'(z)/F(z)) Γ` ([`super::stability`]).
//!
//! # References
//! * J. T. Jenkins and M. W. Richman, J. Fluid Mech. 171, 53 (1986):
//!   boundary conditions for plane flows of smooth, nearly elastic disks.
//! * J. T. Jenkins, J. Appl. Mech. 59, 120 (1992): flat, frictional walls.
//! * The loss per collision and the flux weighting follow from the
//!   Maxwellian directly (above); no coefficient is taken from either paper.
use super::annular::AnnularState;
use super::closure::Constitutive;
use super::constitutive::Henderson;
use crate::{InvalidParameter, Param};
use std::f64::consts::PI;

/// `β_w = (1 − μ_w²) R/(2√2)`, `R` the hydrostatic unit of length in disk
/// diameters (module docs). Exactly 0 at `μ_w = 1`.
///
/// # Errors
/// [`InvalidParameter`] naming μ_w unless `0 < μ_w ≤ 1`, or R unless
/// `R > 0`, both finite.
pub fn loss_group(mu_wall: f64, r_unit: f64) -> Result<f64, InvalidParameter> {
    if !(mu_wall.is_finite() && mu_wall > 0.0 && mu_wall <= 1.0) {
        return Err(InvalidParameter::new(Param::MuWall, mu_wall, "0 < μ_w ≤ 1"));
    }
    InvalidParameter::check_gt(
        Param::RInt,
        r_unit,
        0.0,
        "R_int > 0 disk diameters (finite; the inelastic wall's loss group needs the size)",
    )?;
    Ok((1.0 - mu_wall * mu_wall) * r_unit / (2.0 * 2f64.sqrt()))
}

/// The wall's energy loss per unit length and time,
/// `D_w = (1 − μ_w²) p T^{1/2}/√(2π)` (m = d = 1; `p` and `T` at the wall,
/// any consistent units).
pub fn energy_loss_rate(mu_wall: f64, pressure: f64, temperature: f64) -> f64 {
    (1.0 - mu_wall * mu_wall) * pressure * temperature.sqrt() / (2.0 * PI).sqrt()
}

/// The fraction of the energy injected at the thermal wall that the
/// non-thermal wall absorbs, `w(r_w)/w(r_t)` with `w = r F(z) z'`
/// (the rest is lost in collisions in the bulk; 0 for the elastic wall),
/// for a state of the paper's closure ([`Henderson::of`] its parameters).
pub fn loss_fraction(state: &AnnularState) -> f64 {
    loss_fraction_with(state, &Henderson::of(state.params()))
}

/// [`loss_fraction`] of a state solved with the closure `closure` (the
/// heat flux at the thermal wall is `F z'` of that closure).
pub fn loss_fraction_with(state: &AnnularState, closure: &dyn Constitutive) -> f64 {
    let p = state.params();
    if p.has_elastic_wall() {
        return 0.0;
    }
    let w = |r: f64| r * closure.f_jet(state.z(r)).0 * state.dz(r);
    let (r_w, r_t) = (
        p.setting().elastic_r(p.omega()),
        p.setting().thermal_r(p.omega()),
    );
    w(r_w) / w(r_t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `D_w` against a direct quadrature of the wall flux of a Maxwellian:
    /// `n_w ∫₀^∞ v_n φ(v_n) · (1 − μ_w²) v_n²/2 dv_n`, `φ` the 1-D Maxwellian
    /// at `T`, `n_w = p/T` (composite Simpson on [0, 12√T]).
    #[test]
    fn loss_rate_is_the_maxwellian_wall_flux() {
        for &(mu_w, p, t) in &[(0.99, 0.3, 1.0), (0.8, 2.0, 0.05), (0.5, 1e-3, 7.0)] {
            let phi = |v: f64| (-v * v / (2.0 * t)).exp() / (2.0 * PI * t).sqrt();
            let integrand = |v: f64| v * phi(v) * (1.0 - mu_w * mu_w) * v * v / 2.0;
            let (a, b, n) = (0.0, 12.0 * t.sqrt(), 20_000);
            let h = (b - a) / n as f64;
            let mut s = integrand(a) + integrand(b);
            for i in 1..n {
                s += integrand(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let quadrature = p / t * s * h / 3.0;
            let closed = energy_loss_rate(mu_w, p, t);
            assert!(
                (quadrature / closed - 1.0).abs() < 1e-10,
                "{quadrature} vs {closed}"
            );
        }
    }

    /// The condition in the hydrostatic variables is `D_w` in physical
    /// units: with `κ∂T/∂r` rebuilt from the paper's κ at the wall state,
    /// `−κ ∂T/∂n = D_w` when `F z'_n = −β_w h` (R = 22, μ_w = 0.95).
    #[test]
    fn hydrostatic_condition_is_the_physical_energy_balance() {
        let (mu_w, r_unit) = (0.95, 22.0);
        let beta = loss_group(mu_w, r_unit).unwrap();
        let c = Henderson::PAPER;
        // z from near close packing (Z* ≈ 0.907) to dilute.
        for &z in &[1.3, 2.35, 10.0, 300.0] {
            let one_2g = 1.0 + 2.0 * c.g(z);
            let h = (z / one_2g).sqrt();
            // Gradient in physical units (per d) from F dz/dn = −β h, r = R r̂.
            let dz_dn = -beta * h / c.f_total(z) / r_unit;
            // Physical state at pressure p (n_c = 2/√3, m = d = 1).
            let p = 0.7;
            let n_c = 2.0 / 3f64.sqrt();
            let n = n_c / z;
            let t = p / (n * one_2g);
            // dT/dn = (p/n_c) τ'(z) dz/dn, τ' = F2/(1 + 2G)².
            let dt_dn = p / n_c * c.f2(z) / (one_2g * one_2g) * dz_dn;
            let kappa = c.conductivity(n, t);
            let flux = -kappa * dt_dn;
            let d_w = energy_loss_rate(mu_w, p, t);
            assert!((flux / d_w - 1.0).abs() < 1e-12, "z = {z}: {flux} vs {d_w}");
        }
    }

    #[test]
    fn group_is_zero_at_an_elastic_wall_and_refuses_bad_input() {
        assert_eq!(loss_group(1.0, 22.0).unwrap(), 0.0);
        assert!(loss_group(0.99, 22.0).unwrap() > 0.0);
        for bad in [0.0, -0.5, 1.0 + 1e-12, f64::NAN, f64::INFINITY] {
            let e = loss_group(bad, 22.0).unwrap_err();
            assert_eq!(e.param, Param::MuWall, "{bad}");
        }
        for bad in [0.0, -1.0, f64::NAN] {
            assert_eq!(loss_group(0.9, bad).unwrap_err().param, Param::RInt);
        }
    }
}

#[cfg(test)]
#[path = "wall_tests.rs"]
mod wall_tests;
