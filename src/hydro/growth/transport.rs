//! The Navier–Stokes closures of the linearised hydrodynamics: the
//! Jenkins–Richman (Enskog, first Sonine, hard disks, nearly elastic)
//! pressure, shear and bulk viscosities, heat conductivity and collisional
//! loss, in MD units (`d = m = T_0 = 1`), generic over dual numbers so that
//! the partial derivatives in `n` and `T` are exact.
//!
//! ```text
//! p  = n T (1 + 2G̃)
//! η  = (n T^½ G̃/√π) [1 + (π/8)(1 + 1/G̃)²]          shear viscosity
//! ζ  = 2 n T^½ G̃/√π                               bulk viscosity
//! κ  = (2 n T^½ G̃/√π) [1 + (9π/16)(1 + 2/(3G̃))²]   heat conductivity
//! I  = 8 (1 − μ) n T^{3/2} G̃/√π                    loss per unit area
//! G̃ = ν χ(ν) = ν (1 − 7ν/16)/(1 − ν)²,   ν = π n/4
//! ```
//!
//! `G̃(n)` is `crate::hydro::constitutive::g_d` at `Z = n_c/n` (the same
//! function the hydrostatics uses, so the perturbation hook acts alike).
//!
//! # Where η and ζ come from
//! Enskog's first-Sonine transport coefficients of elastic hard spheres in
//! `d` dimensions (Garzó & Dufty 1999, eqs. (C1)–(C10) at `α = 1`):
//!
//! ```text
//! η/η₀ = (1/χ)(1 + 2^d φχ/(d + 2))² + (d/(d + 2)) γ*,   ζ/η₀ = γ*,
//! κ/κ₀ = (1/χ)(1 + 3·2^{d−1} φχ/(d + 2))² + (2(d − 1)/(d(d + 2))) γ*,
//! γ*   = 2^{2d+2} φ²χ/(π(d + 2)),
//! η₀ = ((d + 2)/8) Γ(d/2) π^{−(d−1)/2} √(mT)/σ^{d−1},   κ₀ = d(d + 2) η₀/(2(d − 1) m).
//! ```
//!
//! At `d = 2` (`η₀ = ½ √(T/π)`, `κ₀ = 2 √(T/π)`, Gass 1971) the κ line is
//! exactly the Jenkins–Richman κ the paper uses (the test
//! `enskog_d2_conductivity_is_jenkins_richman` checks this identity, which
//! pins the specialisation), and the η and ζ lines are the forms above,
//! which are the disk viscosities of Jenkins & Richman (1985). The
//! inelastic `O(1 − μ)` corrections of the transport coefficients are
//! neglected, as in the paper (nearly elastic limit).
//!
//! # References
//! * J. T. Jenkins and M. W. Richman, Phys. Fluids 28, 3485 (1985) — plane
//!   flows of a dense gas of inelastic disks: p, η, ζ, κ, I.
//! * V. Garzó and J. W. Dufty, Phys. Rev. E 59, 5895 (1999) — Enskog
//!   transport coefficients in `d` dimensions (their `α → 1` limit).
//! * D. M. Gass, J. Chem. Phys. 54, 1898 (1971) — Enskog theory of the rigid
//!   disk fluid.
use crate::hydro::constitutive::{Henderson, Real};
use crate::units::N_CLOSE;
use std::f64::consts::PI;

/// `G̃ = νχ` of the closure `h` as a function of the number density (`d = 1`).
///
/// Every coefficient below takes the closure `h` (the coefficient c of G̃,
/// [`Henderson::of`] the parameters being solved).
pub fn g_tilde_n<D: Real>(h: &Henderson, n: D) -> D {
    h.g_d(n.recip() * N_CLOSE)
}

/// `p = n T (1 + 2G̃)`.
pub fn pressure<D: Real>(h: &Henderson, n: D, t: D) -> D {
    n * t * (g_tilde_n(h, n) * 2.0 + 1.0)
}

/// Shear viscosity `η = (n T^½ G̃/√π)[1 + (π/8)(1 + 1/G̃)²]`.
pub fn shear_viscosity<D: Real>(h: &Henderson, n: D, t: D) -> D {
    let g = g_tilde_n(h, n);
    let b = g.recip() + 1.0;
    n * t.sqrt() * g * (b * b * (PI / 8.0) + 1.0) / PI.sqrt()
}

/// Bulk viscosity `ζ = 2 n T^½ G̃/√π`.
pub fn bulk_viscosity<D: Real>(h: &Henderson, n: D, t: D) -> D {
    n * t.sqrt() * g_tilde_n(h, n) * (2.0 / PI.sqrt())
}

/// Heat conductivity `κ = (2 n T^½ G̃/√π)[1 + (9π/16)(1 + 2/(3G̃))²]`.
pub fn conductivity<D: Real>(h: &Henderson, n: D, t: D) -> D {
    let g = g_tilde_n(h, n);
    let b = (g * 1.5).recip() + 1.0;
    n * t.sqrt() * g * (b * b * (9.0 * PI / 16.0) + 1.0) * (2.0 / PI.sqrt())
}

/// Collisional loss per unit area `I = 8(1 − μ) n T^{3/2} G̃/√π`.
pub fn loss_rate<D: Real>(h: &Henderson, n: D, t: D, one_minus_mu: f64) -> D {
    n * t * t.sqrt() * g_tilde_n(h, n) * (8.0 * one_minus_mu / PI.sqrt())
}

/// A closure's value and its partial derivatives `(φ, ∂φ/∂n, ∂φ/∂T)`.
pub fn partials(
    f: impl Fn(num_dual::Dual64, num_dual::Dual64) -> num_dual::Dual64,
    n: f64,
    t: f64,
) -> (f64, f64, f64) {
    use num_dual::Dual64;
    let a = f(Dual64::from(n).derivative(), Dual64::from(t));
    let b = f(Dual64::from(n), Dual64::from(t).derivative());
    (a.re, a.eps, b.eps)
}

/// Enskog first-Sonine coefficients in `d` dimensions at `α = 1`, as
/// `(η/η₀, ζ/η₀, κ/κ₀)` for packing fraction `φ` and contact value `χ`
/// (Garzó & Dufty 1999; see the module docs). Used only to check the
/// `d = 2` specialisation.
pub fn enskog_ratios(d: f64, phi: f64, chi: f64) -> (f64, f64, f64) {
    let gamma = 2f64.powf(2.0 * d + 2.0) * phi * phi * chi / (PI * (d + 2.0));
    let a = 1.0 + 2f64.powf(d) * phi * chi / (d + 2.0);
    let b = 1.0 + 3.0 * 2f64.powf(d - 1.0) * phi * chi / (d + 2.0);
    (
        a * a / chi + d / (d + 2.0) * gamma,
        gamma,
        b * b / chi + 2.0 * (d - 1.0) / (d * (d + 2.0)) * gamma,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::constitutive;

    const H: Henderson = Henderson::PAPER;
    use crate::tol::close_rel;

    #[test]
    fn generic_closures_equal_the_hydrostatic_ones() {
        for i in 1..60 {
            let nu = 0.85 * i as f64 / 60.0;
            let n = 4.0 * nu / PI;
            for t in [0.05, 0.3, 1.0] {
                assert!(close_rel(pressure(&H, n, t), H.pressure(n, t), 1e-13));
                assert!(close_rel(
                    conductivity(&H, n, t),
                    H.conductivity(n, t),
                    1e-13
                ));
                assert!(close_rel(
                    loss_rate(&H, n, t, 0.08),
                    H.loss_rate(n, t, 0.92),
                    1e-13
                ));
            }
        }
    }

    /// The d = 2 Enskog κ is the Jenkins–Richman κ (so the same
    /// specialisation gives η and ζ); η and ζ equal the closed forms.
    #[test]
    fn enskog_d2_conductivity_is_jenkins_richman() {
        for i in 1..60 {
            let nu = 0.85 * i as f64 / 60.0;
            let n = 4.0 * nu / PI;
            let t = 0.7;
            let chi = constitutive::g_tilde(nu) / nu;
            let (eta, zeta, kappa) = enskog_ratios(2.0, nu, chi);
            let eta0 = 0.5 * (t / PI).sqrt();
            let kappa0 = 2.0 * (t / PI).sqrt();
            assert!(
                close_rel(kappa * kappa0, conductivity(&H, n, t), 1e-12),
                "κ at ν={nu}"
            );
            assert!(
                close_rel(eta * eta0, shear_viscosity(&H, n, t), 1e-12),
                "η at ν={nu}"
            );
            assert!(
                close_rel(zeta * eta0, bulk_viscosity(&H, n, t), 1e-12),
                "ζ at ν={nu}"
            );
        }
        // d = 3 reproduces Chapman–Cowling's first-Sonine Enskog viscosity
        // η/η₀ = bρ [1/y + 4/5 + (4/25)(1 + 12/π) y], y = bρχ, bρ = 4φ.
        let (phi, chi) = (0.2, 1.7);
        let (br, y) = (4.0 * phi, 4.0 * phi * chi);
        let cc = br * (1.0 / y + 0.8 + 4.0 / 25.0 * (1.0 + 12.0 / PI) * y);
        assert!(close_rel(enskog_ratios(3.0, phi, chi).0, cc, 1e-13));
    }

    #[test]
    fn dilute_limits_are_the_boltzmann_values() {
        let (n, t) = (1e-9, 2.0);
        assert!(close_rel(
            shear_viscosity(&H, n, t),
            0.5 * (t / PI).sqrt(),
            1e-7
        ));
        assert!(close_rel(
            conductivity(&H, n, t),
            2.0 * (t / PI).sqrt(),
            1e-7
        ));
        assert!(bulk_viscosity(&H, n, t) < 1e-15);
    }

    #[test]
    fn partials_match_finite_differences() {
        let (n, t) = (0.5, 0.8);
        let (v, dn, dt) = partials(|a, b| shear_viscosity(&H, a, b), n, t);
        assert_eq!(v, shear_viscosity(&H, n, t));
        let h = 1e-6;
        let fdn = (shear_viscosity(&H, n + h, t) - shear_viscosity(&H, n - h, t)) / (2.0 * h);
        let fdt = (shear_viscosity(&H, n, t + h) - shear_viscosity(&H, n, t - h)) / (2.0 * h);
        assert!(close_rel(dn, fdn, 1e-8) && close_rel(dt, fdt, 1e-8));
    }
}
