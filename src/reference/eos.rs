//! Hard-disk equations of state: compressibility factor Z = p/(n T).
//!
//! Variables: ν = n π d²/4 is the covered area fraction. For disks the
//! second virial coefficient is B₂ = π d²/2 (half the excluded area
//! π d²), so B₂ n = 2ν and the virial series reads
//!
//! ```text
//! Z(ν) = 1 + Σ_{k=2}^{10} b_k (2ν)^{k−1},   b_k = B_k / B₂^{k−1}
//! ```
//!
//! (check: Z = 1 + 2ν + … agrees with Henderson's leading term).
//!
//! * [`henderson`]: Z = (1 + ν²/8)/(1 − ν)², the paper's p = nT(1 + 2G̃)
//!   with G̃ = ν(1 − 7ν/16)/(1 − ν)² (identical in real numbers).
//! * [`virial_series`]: the truncated series above.
//! * [`pade`]: an [L/M] Padé resummation of the series; [`accurate`] is the
//!   reference used by the checks: [4/5] with an uncertainty from the
//!   spread of the neighbouring approximants.
//!
//! The Kolafa & Rottner (Mol. Phys. 104, 3435 (2006)) equation of state is
//! not included: its formula could not be obtained from a primary source
//! during this work, and a transcription from memory would be a silent
//! wrong number. The Padé-resummed virial series is the accurate
//! reference instead (at ν ≤ 0.65, well below the liquid–hexatic
//! transition at ν ≈ 0.70).
//!
//! # References
//! * D. Henderson, Mol. Phys. 30, 971 (1975).
//! * N. Clisby and B. M. McCoy, J. Stat. Phys. 122, 15 (2006), Table 1
//!   (D = 2 column): b₅ … b₁₀ by Monte Carlo with the quoted standard
//!   errors; b₃, b₄ exact (closed forms in [`b3_exact`], [`b4_exact`]).
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Why a reference value cannot be given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EosError {
    /// ν outside the range where the reference is defined.
    #[error(transparent)]
    Invalid(#[from] crate::InvalidParameter),
    /// The Padé linear system is singular for this order.
    #[error(
        "Padé [{l}/{m}] of the hard-disk virial series is degenerate (singular Toeplitz system)"
    )]
    Degenerate {
        /// Numerator degree.
        l: usize,
        /// Denominator degree.
        m: usize,
    },
    /// The approximant has a pole inside (0, ν].
    #[error("Padé [{l}/{m}] has a pole at ν = {pole:.4} ≤ requested ν = {nu:.4}")]
    Pole {
        /// Numerator degree.
        l: usize,
        /// Denominator degree.
        m: usize,
        /// Smallest positive ν where the denominator vanishes (within 1e-3).
        pole: f64,
        /// The requested ν.
        nu: f64,
    },
}

/// Published digits of b₃ and b₄ (Clisby & McCoy Table 1 prints
/// "0.782004..." and "0.53223180..."); the code uses the closed forms and
/// a test checks them against these digits.
pub const PUBLISHED_B3_B4: [(f64, f64); 2] = [(0.782_004, 1e-6), (0.532_231_80, 1e-8)];

/// Reduced virial coefficients b_k = B_k/B₂^{k−1} of hard disks, k = 2…10,
/// and their standard errors (0 for the exact ones): b₂ = 1, b₃ and b₄
/// exact ([`b3_exact`], [`b4_exact`]), b₅…b₁₀ Monte Carlo.
///
/// # References
/// Clisby & McCoy, J. Stat. Phys. 122, 15 (2006), Table 1, D = 2.
pub fn reduced_virial() -> [(usize, f64, f64); 9] {
    let mut t = MC_VIRIAL;
    t[1].1 = b3_exact();
    t[2].1 = b4_exact();
    t
}

const MC_VIRIAL: [(usize, f64, f64); 9] = [
    (2, 1.0, 0.0),
    (3, f64::NAN, 0.0), // exact, filled by reduced_virial()
    (4, f64::NAN, 0.0), // exact, filled by reduced_virial()
    (5, 0.333_556_04, 1e-8),
    (6, 0.198_842_5, 4.2e-9),
    (7, 0.114_872_8, 4.3e-9),
    (8, 0.064_993_0, 3.4e-9),
    (9, 0.036_219_3, 3.5e-9),
    (10, 0.019_953_7, 8.0e-9),
];

/// Exact b₃ = B₃/B₂² of hard disks: 4/3 − √3/π.
pub fn b3_exact() -> f64 {
    4.0 / 3.0 - 3f64.sqrt() / PI
}

/// Exact b₄ = B₄/B₂³ of hard disks: 2 − 9√3/(2π) + 10/π².
pub fn b4_exact() -> f64 {
    2.0 - 9.0 * 3f64.sqrt() / (2.0 * PI) + 10.0 / (PI * PI)
}

fn check_nu(nu: f64) -> Result<f64, EosError> {
    Ok(crate::InvalidParameter::check_in(
        "nu",
        nu,
        0.0,
        0.9,
        "0 ≤ ν ≤ 0.9 (fluid branch, finite)",
    )?)
}

/// Henderson's hard-disk equation of state.
///
/// ```text
/// Z = (1 + ν²/8) / (1 − ν)²
/// ```
///
/// # Errors
/// ν outside [0, 0.9].
pub fn henderson(nu: f64) -> Result<f64, EosError> {
    let nu = check_nu(nu)?;
    Ok((1.0 + nu * nu / 8.0) / ((1.0 - nu) * (1.0 - nu)))
}

/// Power-series coefficients c_j of Z in ν: Z = Σ_{j=0}^{9} c_j ν^j,
/// c₀ = 1, c_{k−1} = b_k 2^{k−1}.
pub fn series_coefficients() -> [f64; 10] {
    let mut c = [0.0; 10];
    c[0] = 1.0;
    for &(k, b, _) in reduced_virial().iter() {
        c[k - 1] = b * 2f64.powi(k as i32 - 1);
    }
    c
}

/// The virial series truncated after B₁₀.
///
/// # Errors
/// ν outside [0, 0.9].
pub fn virial_series(nu: f64) -> Result<f64, EosError> {
    let nu = check_nu(nu)?;
    Ok(series_coefficients()
        .iter()
        .rev()
        .fold(0.0, |acc, c| acc * nu + c))
}

/// An [L/M] Padé approximant P_L(ν)/Q_M(ν) of a power series.
#[derive(Debug, Clone, PartialEq)]
pub struct Pade {
    /// Numerator coefficients p₀…p_L.
    pub num: Vec<f64>,
    /// Denominator coefficients q₀ = 1, q₁…q_M.
    pub den: Vec<f64>,
}

impl Pade {
    /// Build [l/m] from series coefficients `c` (needs l + m + 1 of them):
    ///
    /// ```text
    /// Σ_{j=1}^{m} q_j c_{l+i−j} = −c_{l+i},  i = 1…m   (c_k = 0 for k < 0)
    /// p_i = Σ_{j=0}^{min(i,m)} q_j c_{i−j},   i = 0…l
    /// ```
    ///
    /// # Errors
    /// [`EosError::Degenerate`] when the system is singular, or too few
    /// coefficients are given (reported the same way).
    pub fn new(c: &[f64], l: usize, m: usize) -> Result<Self, EosError> {
        if c.len() < l + m + 1 {
            return Err(EosError::Degenerate { l, m });
        }
        let coef = |k: isize| if k < 0 { 0.0 } else { c[k as usize] };
        let mut q = vec![1.0];
        if m > 0 {
            let a = DMatrix::from_fn(m, m, |i, j| {
                coef(l as isize + i as isize + 1 - (j as isize + 1))
            });
            let b = DVector::from_fn(m, |i, _| -coef((l + i + 1) as isize));
            let sol = a.lu().solve(&b).ok_or(EosError::Degenerate { l, m })?;
            if sol.iter().any(|x| !x.is_finite()) {
                return Err(EosError::Degenerate { l, m });
            }
            q.extend(sol.iter());
        }
        let num = (0..=l)
            .map(|i| {
                (0..=i.min(m))
                    .map(|j| q[j] * coef(i as isize - j as isize))
                    .sum()
            })
            .collect();
        Ok(Self { num, den: q })
    }

    fn poly(c: &[f64], x: f64) -> f64 {
        c.iter().rev().fold(0.0, |acc, c| acc * x + c)
    }

    /// Smallest ν in (0, `upto`] where the denominator changes sign, scanned
    /// on a 1e-3 grid, if any.
    pub fn first_pole(&self, upto: f64) -> Option<f64> {
        let steps = (upto / 1e-3).ceil() as usize;
        let mut prev = Self::poly(&self.den, 0.0);
        for i in 1..=steps {
            let x = (i as f64 * 1e-3).min(upto);
            let d = Self::poly(&self.den, x);
            if d == 0.0 || d.signum() != prev.signum() {
                return Some(x);
            }
            prev = d;
        }
        None
    }

    /// Value at ν.
    ///
    /// # Errors
    /// [`EosError::Pole`] when the denominator vanishes in (0, ν].
    pub fn eval(&self, nu: f64) -> Result<f64, EosError> {
        if let Some(pole) = self.first_pole(nu) {
            return Err(EosError::Pole {
                l: self.num.len() - 1,
                m: self.den.len() - 1,
                pole,
                nu,
            });
        }
        Ok(Self::poly(&self.num, nu) / Self::poly(&self.den, nu))
    }
}

/// The [l/m] Padé resummation of the hard-disk virial series at ν.
///
/// # Errors
/// ν outside [0, 0.9]; a degenerate approximant; a pole in (0, ν].
pub fn pade(nu: f64, l: usize, m: usize) -> Result<f64, EosError> {
    let nu = check_nu(nu)?;
    Pade::new(&series_coefficients(), l, m)?.eval(nu)
}

/// The accurate reference Z(ν) ± its uncertainty.
///
/// ```text
/// Z_ref = [4/5](ν),  δZ = max(|[4/5] − [5/4]|, |[4/5] − [4/4]|)
/// ```
///
/// [4/5] and [5/4] use all ten known coefficients; [4/4] uses nine. The
/// spread is a conservative estimate of the resummation (truncation)
/// error; the Monte Carlo errors of b₅…b₁₀ contribute < 1e-6 in Z at
/// ν ≤ 0.65 and are added linearly.
///
/// # Errors
/// As [`pade`].
pub fn accurate(nu: f64) -> Result<(f64, f64), EosError> {
    let z45 = pade(nu, 4, 5)?;
    let z54 = pade(nu, 5, 4)?;
    let z44 = pade(nu, 4, 4)?;
    let coeff_err: f64 = reduced_virial()
        .iter()
        .map(|&(k, _, e)| e * (2.0 * nu).powi(k as i32 - 1))
        .sum();
    Ok((z45, (z45 - z54).abs().max((z45 - z44).abs()) + coeff_err))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabulated_exact_coefficients_match_closed_forms() {
        let [(b3, e3), (b4, e4)] = PUBLISHED_B3_B4;
        assert!((b3 - b3_exact()).abs() < e3, "{}", b3_exact());
        assert!((b4 - b4_exact()).abs() < e4, "{}", b4_exact());
    }

    #[test]
    fn henderson_agrees_with_virial_to_second_order() {
        // Henderson's Taylor coefficients: 1, 2, 25/8, 17/4; virial: 1, 2, 4 b3, 8 b4.
        let c = series_coefficients();
        assert_eq!(c[1], 2.0);
        assert!((c[2] - 25.0 / 8.0).abs() < 4e-3);
        let nu = 1e-3;
        let d = (henderson(nu).unwrap() - virial_series(nu).unwrap()) / (nu * nu);
        assert!((d - (25.0 / 8.0 - c[2])).abs() < 1e-2 * nu + 1e-6, "{d}");
    }

    #[test]
    fn pade_reproduces_a_rational_function_exactly() {
        // 1/(1-x) = Σ x^j: [0/1] must be exact.
        let c = [1.0; 10];
        let p = Pade::new(&c, 0, 1).unwrap();
        assert!((p.eval(0.5).unwrap() - 2.0).abs() < 1e-14);
    }

    #[test]
    fn pade_and_series_agree_at_low_density() {
        for nu in [0.01, 0.05] {
            let s = virial_series(nu).unwrap();
            let (z, e) = accurate(nu).unwrap();
            // the series' first omitted term is below b10 (2ν)^10.
            assert!(
                (s - z).abs() <= e + 0.02 * (2.0 * nu).powi(10) + 1e-15,
                "{nu}"
            );
        }
    }

    #[test]
    fn accurate_is_pole_free_on_the_fluid_branch() {
        for i in 1..=70 {
            let nu = i as f64 * 0.01;
            let (z, e) = accurate(nu).unwrap();
            assert!(z.is_finite() && e.is_finite() && z > 1.0);
        }
    }

    #[test]
    fn bad_density_is_a_typed_error() {
        assert!(matches!(henderson(-0.1), Err(EosError::Invalid(_))));
        assert!(matches!(accurate(f64::NAN), Err(EosError::Invalid(_))));
    }
}
