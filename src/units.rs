//! Units and the dimensionless groups shared by the MD engine and the
//! hydrostatics.
//!
//! Units: disk diameter d = 1, mass m = 1, wall temperature T_0 = 1; time
//! d (m/T_0)^½. The paper's density f is the number density over close
//! packing n_c; ν is the covered area fraction:
//! ```text
//! n_c = 2/(√3 d²),   f = N / (π n_c R_int² (Ω² − 1)),   ν = (π/(2√3)) f
//! Λ   = (2π/3)(1 − μ)(R_int/d)²                           (paper, Eq. 5)
//! ```
//! The MD annulus maps onto hydrostatics through the radii its disk
//! centres can reach ([`centre_accessible`]).

/// Close-packing number density of hard disks, n_c = 2/(√3 d²).
pub const N_CLOSE: f64 = 1.154_700_538_379_251_5;

/// Λ = (2π/3)(1 − μ) r², the paper's inelasticity parameter for restitution
/// μ at the length r (in d) that is the hydrostatic unit.
pub const fn lambda_of(mu: f64, r: f64) -> f64 {
    2.0 * std::f64::consts::PI / 3.0 * (1.0 - mu) * r * r
}

/// The restitution μ = 1 − 3Λ/(2π r²) that gives Λ at the unit length r
/// (inverse of [`lambda_of`]).
pub fn mu_of(lambda: f64, r: f64) -> f64 {
    1.0 - 3.0 * lambda / (2.0 * std::f64::consts::PI * r * r)
}

/// The paper's f of N disks between walls at R_int and Ω R_int (in d):
/// f = N / (π n_c R_int² (Ω² − 1)).
pub fn f_of_n(n: usize, r_int: f64, omega: f64) -> f64 {
    n as f64 / (std::f64::consts::PI * N_CLOSE * r_int * r_int * (omega * omega - 1.0))
}

/// The number of disks of area fraction f between walls at R_int and
/// Ω R_int (inverse of [`f_of_n`], rounded): N = round(f π n_c R_int² (Ω² − 1)).
pub fn n_of_f(f: f64, r_int: f64, omega: f64) -> usize {
    (f * std::f64::consts::PI * N_CLOSE * r_int * r_int * (omega * omega - 1.0)).round() as usize
}

/// Covered area fraction from the paper's f: ν = (π/(2√3)) f.
pub fn nu_of_f(f: f64) -> f64 {
    f * std::f64::consts::PI / (2.0 * 3f64.sqrt())
}

/// The paper's f from the covered area fraction: f = (2√3/π) ν.
pub fn f_of_nu(nu: f64) -> f64 {
    nu * 2.0 * 3f64.sqrt() / std::f64::consts::PI
}

/// The centre-accessible mapping of an MD annulus onto hydrostatics: disk
/// centres move in R_int + ½ ≤ r ≤ R_ext − ½, so
/// ```text
/// R' = R_int + ½,  Ω' = (R_ext − ½)/R',  Λ' = (2π/3)(1 − μ) R'²,
/// f' = N/(π n_c R'² (Ω'² − 1))
/// ```
/// The one definition, used by the MD profile scenes, by
/// `validate md compare-hydro` and by the `md_hydro_limit_*` scenes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CentreMapping {
    /// R' = R_int + ½, the hydrostatic unit of length, in d.
    pub r_unit: f64,
    /// Ω' = (R_ext − ½)/R'.
    pub omega: f64,
    /// Λ' = (2π/3)(1 − μ) R'².
    pub lambda: f64,
    /// f' = N/(π n_c R'² (Ω'² − 1)).
    pub f: f64,
}

/// [`CentreMapping`] of N disks with restitution μ in walls at `r_int`,
/// `omega · r_int` (d).
pub fn centre_accessible(r_int: f64, omega: f64, mu: f64, n: usize) -> CentreMapping {
    let r_ext = omega * r_int;
    let rp = r_int + 0.5;
    let op = (r_ext - 0.5) / rp;
    CentreMapping {
        r_unit: rp,
        omega: op,
        lambda: lambda_of(mu, rp),
        f: f_of_n(n, rp, op),
    }
}

/// A rate with an SI prefix and its unit, three significant figures:
/// `rate(2_194_396.9, "coll")` is `2.19 M coll/s`.
pub fn rate(per_second: f64, unit: &str) -> String {
    let (v, p) = match per_second.abs() {
        x if x >= 1e9 => (per_second / 1e9, "G "),
        x if x >= 1e6 => (per_second / 1e6, "M "),
        x if x >= 1e3 => (per_second / 1e3, "k "),
        _ => (per_second, ""),
    };
    format!("{} {p}{unit}/s", Sig3(v))
}

/// Three significant figures.
struct Sig3(f64);

impl std::fmt::Display for Sig3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        let d = if a >= 100.0 {
            0
        } else if a >= 10.0 {
            1
        } else {
            2
        };
        write!(f, "{:.*}", d, self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_packing_is_two_over_root_three() {
        assert!((N_CLOSE - 2.0 / 3f64.sqrt()).abs() <= 2.0 * f64::EPSILON);
    }

    #[test]
    fn lambda_and_mu_are_inverse() {
        let lam = lambda_of(0.92, 22.0);
        assert!((lam - 81.0950).abs() < 5e-5, "Λ = {lam}");
        assert!((mu_of(lam, 22.0) - 0.92).abs() < 1e-15);
    }

    #[test]
    fn centre_mapping_keeps_the_disk_count() {
        let m = centre_accessible(22.0, 2.0, 0.92, 1250);
        assert_eq!(m.r_unit, 22.5);
        assert!((m.omega - 43.5 / 22.5).abs() < 1e-15);
        let n_back = m.f * std::f64::consts::PI * N_CLOSE * 22.5 * 22.5 * (m.omega * m.omega - 1.0);
        assert!((n_back - 1250.0).abs() < 1e-9);
    }
}
