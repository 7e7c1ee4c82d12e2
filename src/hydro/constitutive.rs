//! Constitutive relations of granular hydrostatics (paper eqs. (JR), (CS), (funct)).
//!
//! Pure functions of the rescaled inverse density `Z = n_c / n`
//! (hexagonal close packing `Z = 1`, Carnahan–Starling/Henderson
//! singularity `Z* = π/(2√3) ≈ 0.9069`, where the covered area fraction
//! `ν = Z*/Z` reaches 1). No solver lives here: the 1-D annular solvers and
//! the later 2-D solver both build on this layer.
//!
//! ```text
//! G(Z)  = Z* (Z − c Z*) / (Z − Z*)²,           c = 7/16   (= G̃(ν) at ν = Z*/Z)
//! F1(Z) = G [1 + (9π/16)(1 + 2/(3G))²] / (Z^½ (1 + 2G)^{5/2})
//! F2(Z) = 1 + 2G − 2Z G'(Z)                     (= 1 + 2G + (π/√3) Z (Z + π/(16√3)) / (Z − Z*)³)
//! F(Z)  = F1 F2
//! Q(Z)  = (6/π) Z^½ G / (1 + 2G)^{3/2}
//! ```
//!
//! `F2` is written as `1 + 2G − 2Z G'`, which is what the paper's closed
//! form is (it comes from `T ∝ Z/(1 + 2G)` at constant pressure), so that a
//! change of `c` (the test-only perturbation) acts consistently everywhere.
//!
//! Every function is generic over [`num_dual::DualNum`] (suffix `_d`), so
//! that exact first and second derivatives are available to the
//! variational equations; the plain `f64` functions are thin wrappers.
//!
//! # References
//! * J. T. Jenkins and M. W. Richman, Phys. Fluids 28, 3485 (1985) — κ, I.
//! * D. Henderson, Mol. Phys. 30, 971 (1975) — the hard-disk equation of
//!   state `(1 + ν²/8)/(1 − ν)²` that the paper calls Carnahan–Starling.
//! * The paper, Section II, eqs. (JR), (CS), (funct).
use super::HydroParams;
use crate::perturb::Perturbation;
use num_dual::{DualNum, second_derivative};
use std::f64::consts::PI;

/// The Carnahan–Starling (Henderson) singularity `Z* = π/(2√3)` (ν = 1).
pub const Z_STAR: f64 = PI / (2.0 * 1.732_050_807_568_877_2);

/// A dual number type usable by the generic constitutive functions.
pub trait Real: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Real for T {}

/// The Carnahan–Starling/Henderson closure, carrying the coefficient `c`
/// of `G̃(ν) = ν(1 − cν)/(1 − ν)²`: every function of this module is a
/// method of it, so that `c` is data of the problem being solved.
///
/// `c = 7/16` ([`Henderson::PAPER`]) except under the test-only
/// perturbation [`Perturbation::ConstitutiveG`], the single place where it
/// acts (`c → c (1 + 1e-3)`). A solver takes its closure from the
/// parameters it solves, [`Henderson::of`]`(&p)`, so a perturbation that a
/// scene put into its [`HydroParams`] reaches every evaluation, and one
/// that it did not put there reaches none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Henderson {
    c: f64,
}

impl Default for Henderson {
    fn default() -> Self {
        Self::PAPER
    }
}

impl Henderson {
    /// The paper's closure, `c = 7/16` (no perturbation).
    pub const PAPER: Henderson = Henderson { c: 7.0 / 16.0 };

    /// The closure under `perturbation` (`c` from
    /// [`Perturbation::cs_coefficient`]).
    pub fn new(perturbation: Perturbation) -> Self {
        Self {
            c: perturbation.cs_coefficient(),
        }
    }

    /// The closure of the parameters `p` (their perturbation).
    pub fn of(p: &HydroParams) -> Self {
        Self::new(p.perturbation())
    }

    /// The coefficient `c` of `G̃(ν) = ν(1 − cν)/(1 − ν)²`.
    pub fn c(&self) -> f64 {
        self.c
    }

    /// `G̃(ν) = ν (1 − cν)/(1 − ν)²` (paper, below eq. (CS)).
    pub fn g_tilde(&self, nu: f64) -> f64 {
        let c = self.c;
        nu * (1.0 - c * nu) / ((1.0 - nu) * (1.0 - nu))
    }

    /// `G(Z) = Z* (Z − c Z*)/(Z − Z*)²`, generic (see module docs).
    pub fn g_d<D: Real>(&self, z: D) -> D {
        let c = self.c;
        let dz = z - Z_STAR;
        (z - c * Z_STAR) * Z_STAR / (dz * dz)
    }

    /// `dG/dZ = Z* (2cZ* − Z − Z*)/(Z − Z*)³`, generic.
    pub fn dg_dz_d<D: Real>(&self, z: D) -> D {
        let c = self.c;
        let dz = z - Z_STAR;
        (-z + (2.0 * c - 1.0) * Z_STAR) * Z_STAR / (dz * dz * dz)
    }

    /// `F1(Z)`, generic.
    pub fn f1_d<D: Real>(&self, z: D) -> D {
        let g = self.g_d(z);
        let one_2g = g * 2.0 + 1.0;
        let b = (g * 1.5).recip() + 1.0;
        g * (b * b * (9.0 * PI / 16.0) + 1.0) / (z.sqrt() * one_2g.powi(2) * one_2g.sqrt())
    }

    /// `F2(Z) = 1 + 2G − 2Z G'`, generic.
    pub fn f2_d<D: Real>(&self, z: D) -> D {
        self.g_d(z) * 2.0 + 1.0 - z * self.dg_dz_d(z) * 2.0
    }

    /// `F(Z) = F1(Z) F2(Z)`, generic, in a form free of cancellation near Z*.
    ///
    /// With `δ = Z − Z*`, `γ = δ² G = Z*(Z − cZ*)` and `γ' = δ³ G' = Z*((2c − 1)Z* − Z)`
    /// (both smooth), the factors `δ^{±3}` of F1 and F2 cancel analytically:
    ///
    /// ```text
    /// F = γ H (δ³ + 2γδ − 2Zγ') / (Z^½ (δ² + 2γ)^{5/2}),   H = 1 + (9π/16)(1 + 2δ²/(3γ))²
    /// ```
    ///
    /// Computing `F1 · F2` instead loses `|log10 δ|` digits in F and twice as
    /// many in F', F'' (dual numbers), which stalls a tight-tolerance
    /// integrator near close packing.
    pub fn f_total_d<D: Real>(&self, z: D) -> D {
        let (d, gam, gamp) = self.reduced(z);
        let d2 = d * d;
        let b = d2 / (gam * 1.5) + 1.0;
        let h = b * b * (9.0 * PI / 16.0) + 1.0;
        let den = d2 + gam * 2.0;
        gam * h * (d2 * d + gam * d * 2.0 - z * gamp * 2.0) / (z.sqrt() * den * den * den.sqrt())
    }

    /// `(δ, γ, γ') = (Z − Z*, δ²G, δ³G')`, see [`Henderson::f_total_d`].
    fn reduced<D: Real>(&self, z: D) -> (D, D, D) {
        let c = self.c;
        let d = z - Z_STAR;
        let gam = (z - c * Z_STAR) * Z_STAR;
        let gamp = (-z + (2.0 * c - 1.0) * Z_STAR) * Z_STAR;
        (d, gam, gamp)
    }

    /// `Q(Z) = (6/π) Z^½ G/(1 + 2G)^{3/2} = (6/π) Z^½ γ δ/(δ² + 2γ)^{3/2}`,
    /// generic (the second form, free of cancellation near Z*).
    pub fn q_d<D: Real>(&self, z: D) -> D {
        let (d, gam, _) = self.reduced(z);
        let den = d * d + gam * 2.0;
        z.sqrt() * gam * d * (6.0 / PI) / (den * den.sqrt())
    }

    /// `G(Z)`; see [`Henderson::g_d`].
    pub fn g(&self, z: f64) -> f64 {
        self.g_d(z)
    }

    /// `dG/dZ`; see [`Henderson::dg_dz_d`].
    pub fn dg_dz(&self, z: f64) -> f64 {
        self.dg_dz_d(z)
    }

    /// `F1(Z)`; see [`Henderson::f1_d`].
    pub fn f1(&self, z: f64) -> f64 {
        self.f1_d(z)
    }

    /// `F2(Z)`; see [`Henderson::f2_d`].
    pub fn f2(&self, z: f64) -> f64 {
        self.f2_d(z)
    }

    /// `F(Z) = F1 F2`.
    pub fn f_total(&self, z: f64) -> f64 {
        self.f_total_d(z)
    }

    /// `dF/dZ`, exact (dual numbers).
    pub fn df_dz(&self, z: f64) -> f64 {
        second_derivative(|x| self.f_total_d(x), z).1
    }

    /// `Q(Z)`; see [`Henderson::q_d`].
    pub fn q(&self, z: f64) -> f64 {
        self.q_d(z)
    }

    /// `dQ/dZ`, analytic (logarithmic derivative of `Q`):
    ///
    /// ```text
    /// dQ/dZ = Q [ 1/(2Z) + G'/G − 3G'/(1 + 2G) ]
    ///       = Q [ 1/(2Z) + γ'(δ² − γ)/(δ γ (δ² + 2γ)) ]     (δ, γ, γ' as in f_total_d)
    /// ```
    pub fn dq_dz(&self, z: f64) -> f64 {
        let (d, gam, gamp) = self.reduced(z);
        let d2 = d * d;
        self.q(z) * (0.5 / z + gamp * (d2 - gam) / (d * gam * (d2 + 2.0 * gam)))
    }

    /// `(F, F', F'')` at `Z`, exact (dual numbers).
    pub fn f_jet(&self, z: f64) -> (f64, f64, f64) {
        second_derivative(|x| self.f_total_d(x), z)
    }

    /// `(Q, Q', Q'')` at `Z`, exact (dual numbers).
    pub fn q_jet(&self, z: f64) -> (f64, f64, f64) {
        second_derivative(|x| self.q_d(x), z)
    }

    /// Rescaled pressure of a gas at inverse density `Z` and temperature
    /// `T/T_0`: `P = p/(n_c T_0) = T (1 + 2G(Z))/Z`.
    pub fn pressure_scaled(&self, z: f64, t: f64) -> f64 {
        t * (1.0 + 2.0 * self.g(z)) / z
    }

    /// Equation of state in physical units (eq. (CS), `d = 1`):
    /// `p = n T (1 + 2G̃(ν))`, `ν = π n/4`.
    pub fn pressure(&self, n: f64, t: f64) -> f64 {
        n * t * (1.0 + 2.0 * self.g_tilde(PI * n / 4.0))
    }

    /// Jenkins–Richman heat conductivity (eq. (JR), `d = m = 1`):
    /// `κ = (2 n T^½ G̃/√π) [1 + (9π/16)(1 + 2/(3G̃))²]`.
    pub fn conductivity(&self, n: f64, t: f64) -> f64 {
        let gt = self.g_tilde(PI * n / 4.0);
        let b = 1.0 + 2.0 / (3.0 * gt);
        2.0 * n * t.sqrt() * gt / PI.sqrt() * (1.0 + 9.0 * PI / 16.0 * b * b)
    }

    /// Jenkins–Richman collisional loss rate per unit area (eq. (JR), `d = 1`):
    /// `I = 8 (1 − μ) n T^{3/2} G̃/√π`.
    pub fn loss_rate(&self, n: f64, t: f64, mu: f64) -> f64 {
        let gt = self.g_tilde(PI * n / 4.0);
        8.0 * (1.0 - mu) * n * t.powf(1.5) * gt / PI.sqrt()
    }
}

/// Covered area fraction `ν = Z*/Z` of the inverse density `Z`.
pub fn nu_of_z(z: f64) -> f64 {
    Z_STAR / z
}

/// Henderson's hard-disk compressibility `(1 + ν²/8)/(1 − ν)²`,
/// which equals `1 + 2G̃(ν)` identically (Henderson 1975).
pub fn henderson_z(nu: f64) -> f64 {
    (1.0 + nu * nu / 8.0) / ((1.0 - nu) * (1.0 - nu))
}

// The unperturbed paper closure as plain functions, for callers that hold
// no `HydroParams` (tables of the closure itself). A solver never uses
// these: it evaluates `Henderson::of(&p)`.

/// `G̃(ν)` of [`Henderson::PAPER`].
pub fn g_tilde(nu: f64) -> f64 {
    Henderson::PAPER.g_tilde(nu)
}

/// `F(Z)` of [`Henderson::PAPER`].
pub fn f_total(z: f64) -> f64 {
    Henderson::PAPER.f_total(z)
}

/// `Q(Z)` of [`Henderson::PAPER`].
pub fn q(z: f64) -> f64 {
    Henderson::PAPER.q(z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tol::{ROUNDOFF_REL, close_rel};
    use crate::units::N_CLOSE;

    /// The paper closure, whose methods the checks below call.
    const P: Henderson = Henderson::PAPER;
    fn conductivity(n: f64, t: f64) -> f64 {
        Henderson::PAPER.conductivity(n, t)
    }
    fn loss_rate(n: f64, t: f64, mu: f64) -> f64 {
        Henderson::PAPER.loss_rate(n, t, mu)
    }

    /// The perturbation acts through the parameters and only through them:
    /// the closure of perturbed `HydroParams` has c = 7/16 (1 + 1e-3), so
    /// `G̃(ν) − ν/(1 − ν)²` (which is `−c ν²/(1 − ν)²`) scales by exactly
    /// that factor up to round-off; unperturbed parameters, and the plain
    /// functions, keep the paper's c bit for bit.
    #[test]
    fn the_perturbation_changes_g_tilde_by_its_factor_only_when_carried() {
        use crate::hydro::WallSetting;
        let p = HydroParams::new(4.0, 81.0, WallSetting::Main).unwrap();
        let pp = p.with_perturbation(Perturbation::ConstitutiveG);
        assert_eq!(Henderson::of(&p), Henderson::PAPER);
        assert_eq!(Henderson::PAPER.c(), 7.0 / 16.0);
        assert_eq!(Henderson::of(&pp).c(), 7.0 / 16.0 * (1.0 + 1e-3));
        for nu in [0.1, 0.4, 0.7] {
            let ideal = nu / ((1.0 - nu) * (1.0 - nu));
            let (g0, g1) = (
                Henderson::of(&p).g_tilde(nu),
                Henderson::of(&pp).g_tilde(nu),
            );
            assert_eq!(g0.to_bits(), P.g_tilde(nu).to_bits());
            assert!(
                close_rel((g1 - ideal) / (g0 - ideal), 1.0 + 1e-3, 1e-12),
                "ν = {nu}"
            );
            // and in the Z form the solvers use
            let z = Z_STAR / nu;
            assert_eq!(Henderson::of(&p).g(z).to_bits(), P.g(z).to_bits());
            assert!(Henderson::of(&pp).g(z) < P.g(z));
        }
    }

    #[test]
    fn z_star_and_n_close_match_their_definitions() {
        assert!(close_rel(
            Z_STAR,
            PI / (2.0 * 3f64.sqrt()),
            4.0 * f64::EPSILON
        ));
        assert!(close_rel(N_CLOSE, 2.0 / 3f64.sqrt(), 4.0 * f64::EPSILON));
        // ν at close packing Z = 1 is the hexagonal packing fraction π/(2√3).
        assert!(close_rel(nu_of_z(1.0), 0.906_899_682_117_108_9, 1e-15));
    }

    #[test]
    fn one_plus_two_g_is_henderson_to_roundoff() {
        for i in 1..200 {
            let nu = 0.99 * i as f64 / 200.0;
            let lhs = 1.0 + 2.0 * P.g_tilde(nu);
            assert!(
                close_rel(lhs, henderson_z(nu), ROUNDOFF_REL),
                "ν={nu}: {lhs} vs {}",
                henderson_z(nu)
            );
            // The Z form agrees with the ν form.
            let z = Z_STAR / nu;
            assert!(
                close_rel(1.0 + 2.0 * P.g(z), henderson_z(nu), ROUNDOFF_REL),
                "Z={z}"
            );
        }
    }

    #[test]
    fn f2_equals_the_papers_closed_form() {
        let s3 = 3f64.sqrt();
        for i in 0..100 {
            let z = Z_STAR * (1.0 + 1e-3) * 1.1f64.powi(i);
            let paper =
                1.0 + 2.0 * P.g(z) + PI / s3 * z * (z + PI / (16.0 * s3)) / (z - Z_STAR).powi(3);
            assert!(
                close_rel(P.f2(z), paper, 1e-13),
                "Z={z}: {} vs {paper}",
                P.f2(z)
            );
        }
    }

    /// 8th-order central difference, used only as an independent check.
    fn fd8(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
        let c = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
        (1..=4)
            .map(|k| c[k - 1] * (f(x + k as f64 * h) - f(x - k as f64 * h)))
            .sum::<f64>()
            / h
    }

    #[test]
    fn dq_dz_matches_high_order_finite_difference() {
        for i in 0..60 {
            let z = Z_STAR * (1.0 + 0.02) * 1.2f64.powi(i);
            let h = 1e-3 * (z - Z_STAR);
            let fd = fd8(q, z, h);
            let an = P.dq_dz(z);
            assert!(
                (an - fd).abs() <= 1e-9 * an.abs().max(P.q(z) / z),
                "Z={z}: {an} vs {fd}"
            );
            // the dual-number derivative agrees with the hand formula
            assert!(
                close_rel(P.q_jet(z).1, an, 1e-12)
                    || (P.q_jet(z).1 - an).abs() < 1e-14 * P.q(z) / z
            );
        }
    }

    #[test]
    fn df_dz_and_second_derivatives_match_finite_differences() {
        for i in 0..40 {
            let z = Z_STAR * 1.05 * 1.3f64.powi(i);
            let h = 1e-3 * (z - Z_STAR);
            let (f, fp, fpp) = P.f_jet(z);
            assert!(close_rel(f, P.f_total(z), 1e-15));
            assert!(
                (fp - fd8(f_total, z, h)).abs() <= 1e-8 * fp.abs().max(f / z),
                "F' at {z}"
            );
            assert!(
                (fpp - fd8(|z| P.df_dz(z), z, h)).abs() <= 1e-7 * fpp.abs().max(f / (z * z)),
                "F'' at {z}"
            );
            let (_, _, qpp) = P.q_jet(z);
            assert!(
                (qpp - fd8(|z| P.dq_dz(z), z, h)).abs() <= 1e-7 * qpp.abs().max(P.q(z) / (z * z)),
                "Q'' at {z}"
            );
        }
    }

    /// Near close packing F and Q are smooth; their dual-number derivatives
    /// must not be swamped by cancellation (F1 ∝ δ³, F2 ∝ δ⁻³).
    #[test]
    fn derivatives_stay_accurate_next_to_the_singularity() {
        for e in [1e-3, 1e-5, 1e-7] {
            let z = Z_STAR * (1.0 + e);
            let h = 0.1 * (z - Z_STAR);
            let (f, fp, fpp) = P.f_jet(z);
            assert!(close_rel(f, P.f1(z) * P.f2(z), 1e-6), "F at δ = {e}");
            assert!(
                (fp - fd8(f_total, z, h)).abs() < 1e-6 * f,
                "F' at δ = {e}: {fp}"
            );
            assert!(
                (fpp - fd8(|z| P.df_dz(z), z, h)).abs() < 1e-5 * f,
                "F'' at δ = {e}: {fpp}"
            );
            let (_, qp, qpp) = P.q_jet(z);
            assert!((qp - P.dq_dz(z)).abs() < 1e-12 * qp.abs(), "Q' at δ = {e}");
            assert!(
                (qpp - fd8(|z| P.dq_dz(z), z, h)).abs() < 1e-5 * qp.abs(),
                "Q'' at δ = {e}"
            );
        }
        // Closer in, differences are round-off limited; F, F', F'', Q' are
        // smooth, so they barely change between δ = 1e-10 and 1e-8.
        let (a, b) = (
            P.f_jet(Z_STAR * (1.0 + 1e-10)),
            P.f_jet(Z_STAR * (1.0 + 1e-8)),
        );
        assert!((a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6 && (a.2 - b.2).abs() < 1e-5);
        let (a, b) = (
            P.q_jet(Z_STAR * (1.0 + 1e-10)),
            P.q_jet(Z_STAR * (1.0 + 1e-8)),
        );
        assert!((a.1 - b.1).abs() < 1e-6 && (a.2 - b.2).abs() < 1e-5);
    }

    #[test]
    fn dilute_limits() {
        // Z → ∞ : G → Z*/Z, F2 → 1, F1 → (π/4)/(G Z^½) → (π/4) Z^½/Z*, Q → (6/π) Z* Z^{-1/2}.
        let z = 1e8;
        assert!(close_rel(P.g(z), Z_STAR / z, 2e-8));
        assert!(close_rel(P.f2(z), 1.0, 1e-7));
        assert!(close_rel(P.f1(z), PI / 4.0 * z.sqrt() / Z_STAR, 1e-7));
        assert!(close_rel(P.q(z), 6.0 / PI * Z_STAR / z.sqrt(), 1e-7));
        // Q has a single maximum: Q' > 0 near Z*, Q' < 0 dilute.
        assert!(P.dq_dz(Z_STAR * 1.01) > 0.0 && P.dq_dz(100.0) < 0.0);
    }

    #[test]
    fn dense_limits() {
        // Z → Z*: F = F1 F2 stays finite, Q → 0 linearly in (Z − Z*).
        let e = 1e-6;
        let z = Z_STAR * (1.0 + e);
        let z2 = Z_STAR * (1.0 + e / 2.0);
        assert!(close_rel(P.f_total(z), P.f_total(z2), 1e-5));
        assert!(close_rel(P.q(z) / P.q(z2), 2.0, 1e-5));
    }

    /// The reduction of (JR), (CS) to (funct): at constant pressure P (scaled),
    /// `T = P Z/(1+2G)`, `κ dT/dZ = (2 n_c P^{3/2}/√π) F(Z)` and
    /// `I = (8(1−μ) n_c P^{3/2}/√π)(π/6) Q(Z)`, whence `Λ = (2π/3)(1−μ)R_int²`.
    #[test]
    fn physical_units_reduce_to_the_scaled_functions() {
        let (p, mu) = (0.37, 0.92);
        for i in 0..30 {
            let z = Z_STAR * 1.01 * 1.25f64.powi(i);
            // n with π n/4 = Z*/z to the last bit: near close packing G̃
            // amplifies a 1-ulp difference between π n_c/4 and Z* by
            // 2ν/(1 − ν) ≈ 180, which this algebraic check is not about.
            let n = 4.0 * (Z_STAR / z) / PI;
            let t = p * z / (1.0 + 2.0 * P.g(z));
            assert!(close_rel(P.pressure(n, t) / N_CLOSE, p, 1e-14));
            assert!(close_rel(P.pressure_scaled(z, t), p, 1e-14));
            let dt_dz = p * P.f2(z) / (1.0 + 2.0 * P.g(z)).powi(2);
            let scale = 2.0 * N_CLOSE * p.powf(1.5) / PI.sqrt();
            assert!(
                close_rel(conductivity(n, t) * dt_dz / scale, P.f_total(z), 1e-13),
                "κ at Z={z}"
            );
            let iscale = 8.0 * (1.0 - mu) * N_CLOSE * p.powf(1.5) / PI.sqrt() * PI / 6.0;
            assert!(
                close_rel(loss_rate(n, t, mu) / iscale, P.q(z), 1e-13),
                "I at Z={z}"
            );
        }
        assert_eq!(loss_rate(0.3, 1.0, 1.0), 0.0);
    }
}
