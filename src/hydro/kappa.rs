//! A measured heat conductivity fed back into hydrostatics (issue 21,
//! item 3): `κ = c(ν) κ_Enskog` with a straight line
//! ```text
//! c(ν) = c₀ + c₁ ν,     ν = Z*/Z
//! ```
//! fitted (inverse-variance weights, in `crate::compare`) to the ratios
//! κ_MD/κ_Enskog that an MD run measured at its bulk bin edges
//! ([`crate::compare::transport`]).
//!
//! κ enters the density equation only through F = F1 F2, and F1 is
//! proportional to κ (paper eq. (funct); [`super::constitutive`]), so the
//! corrected closure multiplies F by c and carries the product rule into
//! its derivatives:
//! ```text
//! (cF)'  = c' F + c F',     (cF)'' = c'' F + 2 c' F' + c F''
//! c'     = c₁ dν/dZ = −c₁ ν/Z,     c'' = c₁ d²ν/dZ² = 2 c₁ ν/Z²
//! ```
//! Q (the loss), G and the EOS are untouched; the temperature-jump length
//! ξ = κ/(2h) is multiplied by c(ν) at the wall density
//! ([`super::model::solve_from_f`]).
//!
//! The fit's covariance is propagated by re-solving at the fit shifted by
//! ±1σ along each principal axis of the covariance (central differences,
//! [`KappaCorrection::principal_shifts`]).
use super::closure::Constitutive;
use super::constitutive::Z_STAR;
use crate::{InvalidParameter, Param};

/// `c(ν) = c₀ + c₁ ν` with the covariance of (c₀, c₁).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct KappaCorrection {
    /// Intercept c₀.
    pub c0: f64,
    /// Slope c₁ (per unit area fraction).
    pub c1: f64,
    /// Covariance of (c₀, c₁), scaled by the Birge ratio² max(1, χ²/dof).
    pub cov: [[f64; 2]; 2],
    /// χ² of the fit with the measured errors.
    pub chi2: f64,
    /// Degrees of freedom (points − 2).
    pub dof: usize,
}

impl KappaCorrection {
    /// An exact correction (zero covariance), e.g. from the command line.
    pub fn exact(c0: f64, c1: f64) -> Self {
        Self {
            c0,
            c1,
            cov: [[0.0; 2]; 2],
            chi2: 0.0,
            dof: 0,
        }
    }

    /// Parse `c₀,c₁` (the `--kappa` flag) and check it.
    ///
    /// # Errors
    /// [`InvalidParameter`] `--kappa` for a malformed pair or a κ that is
    /// not positive on 0 ≤ ν ≤ 1.
    pub fn parse(s: &str) -> Result<Self, InvalidParameter> {
        let bad = || {
            InvalidParameter::new(
                Param::Kappa,
                s,
                "two numbers c₀,c₁ (κ = (c₀ + c₁ν) κ_Enskog)",
            )
        };
        let (a, b) = s.split_once(',').ok_or_else(bad)?;
        let (c0, c1) = (
            a.trim().parse::<f64>().map_err(|_| bad())?,
            b.trim().parse::<f64>().map_err(|_| bad())?,
        );
        let c = Self::exact(c0, c1);
        c.check()?;
        Ok(c)
    }

    /// κ must be positive wherever a profile can reach, 0 ≤ ν ≤ 1: c₀ > 0
    /// and c₀ + c₁ > 0 (a line is positive on an interval iff at its ends).
    ///
    /// # Errors
    /// [`InvalidParameter`] `--kappa` otherwise.
    pub fn check(&self) -> Result<(), InvalidParameter> {
        let (lo, hi) = (self.at(0.0), self.at(1.0));
        if lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > 0.0 {
            Ok(())
        } else {
            Err(InvalidParameter::new(
                Param::Kappa,
                format!("{},{}", self.c0, self.c1),
                "c₀ > 0 and c₀ + c₁ > 0 (κ positive for 0 ≤ ν ≤ 1)",
            ))
        }
    }

    /// `c(ν)`.
    pub fn at(&self, nu: f64) -> f64 {
        self.c0 + self.c1 * nu
    }

    /// The standard error of c(ν) from the covariance.
    pub fn error_at(&self, nu: f64) -> f64 {
        let v = self.cov[0][0] + 2.0 * nu * self.cov[0][1] + nu * nu * self.cov[1][1];
        v.max(0.0).sqrt()
    }

    /// The fit shifted by +1σ along each principal axis of the covariance
    /// (eigenvectors scaled by the square root of their eigenvalue), as
    /// pairs (plus, minus). Axes with zero variance are left out.
    pub fn principal_shifts(&self) -> Vec<(Self, Self)> {
        let m = nalgebra::Matrix2::new(
            self.cov[0][0],
            self.cov[0][1],
            self.cov[1][0],
            self.cov[1][1],
        );
        let eig = m.symmetric_eigen();
        let mut out = Vec::new();
        for k in 0..2 {
            let lam = eig.eigenvalues[k];
            if lam <= 0.0 {
                continue;
            }
            let v = eig.eigenvectors.column(k) * lam.sqrt();
            let shifted = |s: f64| Self {
                c0: self.c0 + s * v[0],
                c1: self.c1 + s * v[1],
                ..*self
            };
            out.push((shifted(1.0), shifted(-1.0)));
        }
        out
    }
}

/// A closure with its F (∝ κ) multiplied by `c(ν)`.
pub struct KappaScaled<'a> {
    /// The closure corrected.
    pub inner: &'a dyn Constitutive,
    /// The correction.
    pub c: KappaCorrection,
}

impl KappaScaled<'_> {
    /// `(c, dc/dZ, d²c/dZ²)` at Z.
    fn c_jet(&self, z: f64) -> (f64, f64, f64) {
        let nu = Z_STAR / z;
        (
            self.c.at(nu),
            -self.c.c1 * nu / z,
            2.0 * self.c.c1 * nu / (z * z),
        )
    }
}

impl Constitutive for KappaScaled<'_> {
    fn name(&self) -> &'static str {
        "kappa-md"
    }
    fn f_jet(&self, z: f64) -> (f64, f64, f64) {
        let (f, f1, f2) = self.inner.f_jet(z);
        let (c, c1, c2) = self.c_jet(z);
        (c * f, c1 * f + c * f1, c2 * f + 2.0 * c1 * f1 + c * f2)
    }
    fn q_jet(&self, z: f64) -> (f64, f64, f64) {
        self.inner.q_jet(z)
    }
    fn g(&self, z: f64) -> f64 {
        self.inner.g(z)
    }
    fn dg_dz(&self, z: f64) -> f64 {
        self.inner.dg_dz(z)
    }
    /// Unchanged by κ → cκ: c multiplies F on both sides of the wall
    /// condition ([`super::wall`]).
    fn wall_h_jet(&self, z: f64) -> (f64, f64, f64) {
        self.inner.wall_h_jet(z)
    }
    fn z_min(&self) -> f64 {
        self.inner.z_min()
    }
    fn z_search_min(&self) -> f64 {
        self.inner.z_search_min()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::closure::Henderson;

    /// The scaled jet is the product rule of c(ν(Z)) F(Z): checked against
    /// central differences of the scaled F and F'.
    #[test]
    fn scaled_jet_matches_finite_differences() {
        let h = Henderson::PAPER;
        let k = KappaScaled {
            inner: &h,
            c: KappaCorrection::exact(1.3, -0.7),
        };
        for z in [1.5, 3.0, 10.0] {
            let d = 1e-5 * z;
            let (f, f1, f2) = k.f_jet(z);
            assert!((f / h.f_jet(z).0 - (1.3 - 0.7 * Z_STAR / z)).abs() < 1e-14);
            let fd1 = (k.f_jet(z + d).0 - k.f_jet(z - d).0) / (2.0 * d);
            let fd2 = (k.f_jet(z + d).1 - k.f_jet(z - d).1) / (2.0 * d);
            assert!(
                (fd1 - f1).abs() < 1e-7 * f1.abs().max(1e-6),
                "{z}: {fd1} {f1}"
            );
            assert!(
                (fd2 - f2).abs() < 1e-6 * f2.abs().max(1e-6),
                "{z}: {fd2} {f2}"
            );
            assert_eq!(k.q_jet(z), h.q_jet(z));
        }
    }
}
