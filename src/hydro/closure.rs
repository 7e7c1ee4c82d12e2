//! The constitutive closures a hydrostatic solver integrates with: the
//! [`Constitutive`] interface, the paper's [`Henderson`] closure (with its
//! coefficient c, [`super::constitutive`]) and the accurate [`Pade`] one
//! (the EOS variant of [`super::model`]).
//!
//! This module sits between [`super::constitutive`] (pure functions) and
//! the solvers: [`super::annular`] integrates a `&dyn Constitutive`, and
//! [`super::model`] selects one; neither of them is imported here, so the
//! dependency runs one way, model → annular → closure → constitutive.
//!
//! The test-only perturbation [`crate::perturb::Perturbation::ConstitutiveG`]
//! acts on the coefficient c of the Henderson closure only; the Padé
//! closure has no such coefficient and is not perturbed.
pub use super::constitutive::Henderson;
use super::constitutive::{Real, Z_STAR};
use num_dual::second_derivative;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Lower end of the z_el search of the Henderson closure, `Z*(1 + 1e-6)`
/// (f close to its supremum 1/Z* = 2√3/π); the lower end of
/// [`super::annular::Z_ELASTIC_SEARCH`].
pub const Z_SEARCH_MIN: f64 = Z_STAR * (1.0 + 1e-6);

/// The constitutive closure the annular solver integrates with.
pub trait Constitutive: Sync {
    /// Short name (`"henderson"`, `"pade"`).
    fn name(&self) -> &'static str;
    /// `(F, F', F'')` at Z.
    fn f_jet(&self, z: f64) -> (f64, f64, f64);
    /// `(Q, Q', Q'')` at Z.
    fn q_jet(&self, z: f64) -> (f64, f64, f64);
    /// `G(Z) = G̃(ν)`, with `1 + 2G` the compressibility factor.
    fn g(&self, z: f64) -> f64;
    /// `dG/dZ`.
    fn dg_dz(&self, z: f64) -> f64;
    /// `(h, h', h'')` at Z of the inelastic wall's `h(Z) = √(Z/(1 + 2G))`
    /// ([`super::wall`]).
    fn wall_h_jet(&self, z: f64) -> (f64, f64, f64);
    /// Lower end of validity in Z (the Cauchy problem treats z ≤ z_min as
    /// outside the domain).
    fn z_min(&self) -> f64;
    /// Lower end of the z_el search of `f → z_el`.
    fn z_search_min(&self) -> f64;
    /// `P = (1 + 2G(z_t))/z_t`.
    fn pressure_of_z_thermal(&self, z_t: f64) -> f64 {
        (1.0 + 2.0 * self.g(z_t)) / z_t
    }
}

impl Constitutive for Henderson {
    fn name(&self) -> &'static str {
        "henderson"
    }
    fn f_jet(&self, z: f64) -> (f64, f64, f64) {
        Henderson::f_jet(self, z)
    }
    fn q_jet(&self, z: f64) -> (f64, f64, f64) {
        Henderson::q_jet(self, z)
    }
    fn g(&self, z: f64) -> f64 {
        Henderson::g(self, z)
    }
    fn dg_dz(&self, z: f64) -> f64 {
        Henderson::dg_dz(self, z)
    }
    fn wall_h_jet(&self, z: f64) -> (f64, f64, f64) {
        second_derivative(|x| wall_h(x, self.g_d(x)), z)
    }
    fn z_min(&self) -> f64 {
        Z_STAR
    }
    fn z_search_min(&self) -> f64 {
        Z_SEARCH_MIN
    }
}

/// `h = √(Z/(1 + 2G))` of the inelastic wall ([`super::wall`]), generic.
fn wall_h<D: Real>(z: D, g: D) -> D {
    (z / (g * 2.0 + 1.0)).sqrt()
}

/// Largest covered fraction ν of the Padé closure (fluid branch; the
/// [4/5] approximant is pole-free and within its stated uncertainty there,
/// [`crate::reference::eos::accurate`]).
pub const PADE_NU_MAX: f64 = 0.85;

/// The accurate closure: `1 + 2G = [4/5] Padé of the hard-disk virial
/// series` (module docs).
#[derive(Debug, Clone)]
pub struct Pade {
    num: Vec<f64>,
    den: Vec<f64>,
}

impl Pade {
    /// The shared [4/5] closure.
    ///
    /// # Panics
    /// Never in practice: the [4/5] system of the tabulated coefficients
    /// is regular (tested in [`crate::reference::eos`]).
    pub fn get() -> &'static Pade {
        static P: OnceLock<Pade> = OnceLock::new();
        P.get_or_init(|| {
            let p = crate::reference::eos::Pade::new(
                &crate::reference::eos::series_coefficients(),
                4,
                5,
            )
            .expect("the [4/5] Padé of the hard-disk series is regular");
            Pade {
                num: p.num,
                den: p.den,
            }
        })
    }

    fn poly<D: Real>(c: &[f64], x: D) -> D {
        c.iter()
            .rev()
            .fold(D::from(0.0), |acc, &c| acc * x + D::from(c))
    }

    /// `(G, dG/dZ)` at Z, generic: `G = (Z_eos(ν) − 1)/2`, `ν = Z*/Z`,
    /// `dG/dZ = −(ν/Z) Z_eos'(ν)/2`.
    fn g_pair<D: Real>(&self, z: D) -> (D, D) {
        let nu = z.recip() * Z_STAR;
        let (n, d) = (Self::poly(&self.num, nu), Self::poly(&self.den, nu));
        let dn: Vec<f64> = (1..self.num.len())
            .map(|i| i as f64 * self.num[i])
            .collect();
        let dd: Vec<f64> = (1..self.den.len())
            .map(|i| i as f64 * self.den[i])
            .collect();
        let (np, dp) = (Self::poly(&dn, nu), Self::poly(&dd, nu));
        let zeos = n / d;
        let zeos_p = (np * d - n * dp) / (d * d);
        ((zeos - 1.0) * 0.5, -(nu / z) * zeos_p * 0.5)
    }

    fn f_d<D: Real>(&self, z: D) -> D {
        let (g, gp) = self.g_pair(z);
        let one_2g = g * 2.0 + 1.0;
        let b = (g * 1.5).recip() + 1.0;
        let f1 =
            g * (b * b * (9.0 * PI / 16.0) + 1.0) / (z.sqrt() * one_2g.powi(2) * one_2g.sqrt());
        let f2 = one_2g - z * gp * 2.0;
        f1 * f2
    }

    fn q_d<D: Real>(&self, z: D) -> D {
        let (g, _) = self.g_pair(z);
        let one_2g = g * 2.0 + 1.0;
        z.sqrt() * g * (6.0 / PI) / (one_2g * one_2g.sqrt())
    }
}

impl Constitutive for Pade {
    fn name(&self) -> &'static str {
        "pade"
    }
    fn f_jet(&self, z: f64) -> (f64, f64, f64) {
        second_derivative(|x| self.f_d(x), z)
    }
    fn q_jet(&self, z: f64) -> (f64, f64, f64) {
        second_derivative(|x| self.q_d(x), z)
    }
    fn g(&self, z: f64) -> f64 {
        self.g_pair(z).0
    }
    fn dg_dz(&self, z: f64) -> f64 {
        self.g_pair(z).1
    }
    fn wall_h_jet(&self, z: f64) -> (f64, f64, f64) {
        second_derivative(|x| wall_h(x, self.g_pair(x).0), z)
    }
    fn z_min(&self) -> f64 {
        Z_STAR / PADE_NU_MAX
    }
    fn z_search_min(&self) -> f64 {
        Z_STAR / PADE_NU_MAX * (1.0 + 1e-6)
    }
}
