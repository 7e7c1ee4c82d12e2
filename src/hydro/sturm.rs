//! A Sturm–Liouville eigenvalue solver for the Schrödinger problem of unit
//! weight on `0 ≤ x ≤ L`:
//!
//! ```text
//! −Γ_xx + W(x) Γ = E Γ,   Γ(0) = 0 (Dirichlet),   Γ_x(L) + α Γ(L) = 0 (Robin),
//! ```
//!
//! with `α = 0` (Neumann, the elastic wall) unless
//! [`ModeProblem::with_robin_end`] sets it (an inelastic wall, [`super::wall`]);
//!
//! the lowest eigenvalue `E₀` and the sign of the angle mismatch at a trial
//! `E`. [`super::stability`] applies it to the marginal stability of the
//! annular state (`W = r² Λ Q'(z)/F(z)`, `E = −k²`).
//!
//! # Numerics
//! The eigenvalue comes from a scaled Prüfer transform `Γ = ρ sin φ`,
//! `Γ_x = σ ρ cos φ` (constant scale `σ`), whose angle obeys
//!
//! ```text
//! φ' = σ cos²φ − ((W − E)/σ) sin²φ,
//! ```
//!
//! integrated with error control (Dormand–Prince 8(5,3), `ode_solvers`)
//! from the Dirichlet end (`φ = 0`) forward and from the Robin end
//! (`σ cos φ + α sin φ = 0`, `φ = π/2 + atan(α/σ)`; `π/2` for Neumann)
//! backward to a matching point `x_m` in the potential well.
//! The angle is bounded, so the exponentially growing solutions of the
//! forbidden zones (`W > E`, rates up to `√Λ ≈ 10³` at Λ = 10⁶) never
//! overflow: in each direction they are the stable fixed point of the angle
//! equation. The mismatch `Δ(E) = φ_L(x_m) − φ_R(x_m)` increases strictly
//! with `E` (`∂φ'/∂E = sin²φ/σ ≥ 0`) from `−π` (E → −∞); its zero is the
//! lowest eigenvalue (oscillation theorem: the `n`-th eigenvalue has
//! `Δ = nπ`). `∂Δ/∂E` comes from the variational equation of `φ`, so the
//! root is found by a bracketed (safeguarded) Newton iteration, and the
//! sign of `Δ(−k²)` alone says whether mode `k` is stable.
//!
//! # References
//! * P. B. Bailey, M. K. Gordon, L. F. Shampine, "Automatic solution of the
//!   Sturm–Liouville problem", ACM TOMS 4, 193 (1978) — scaled Prüfer
//!   transform, matching of two angles.
//! * J. D. Pryce, *Numerical Solution of Sturm–Liouville Problems*
//!   (Oxford, 1993), ch. 5 — the oscillation (node-count) theorem.
use super::HydroError;
use super::annular;
use super::error::not_converged;
use crate::InvalidParameter;
use ode_solvers::{Dop853, OutputType, System, Vector3};
use std::f64::consts::FRAC_PI_2;

/// Number of points on which `W` is sampled to choose the scale and the
/// matching point (they affect the conditioning, not the result).
const SAMPLE_POINTS: usize = 257;

/// Smallest ODE tolerance used: below this Dop853 is limited by round-off.
pub(crate) const MIN_ODE_TOL: f64 = 1e-14;

/// Smallest ODE tolerance of the error check (a few ulps of an O(1) angle).
const MIN_CHECK_TOL: f64 = 1e-15;

/// Largest ODE tolerance used, whatever the requested accuracy.
pub(crate) const MAX_ODE_TOL: f64 = 1e-4;

/// Ratio between the working and the checking ODE tolerance.
const CHECK_TOL_RATIO: f64 = 100.0;

/// Step budget per integration (Λ = 10⁶ needs a few thousand).
const MAX_STEPS: u32 = 500_000;

/// Newton iterations allowed per eigenvalue.
const MAX_NEWTON: usize = 200;

/// Eigenvalue floor of the accuracy target: `|δE| ≤ rtol · max(|E|, 1)`,
/// i.e. `k` to relative `rtol` for `k ≥ 1` (the smallest azimuthal mode).
pub(crate) const EIG_FLOOR: f64 = 1.0;

// ===========================================================================
// The generic mode problem
// ===========================================================================

/// The Prüfer angle and its E-derivative, as an ODE system in `x`.
///
/// ```text
/// φ' = σ cos²φ − ((W − E)/σ) sin²φ
/// η' = sin²φ/σ − sin 2φ (σ + (W − E)/σ) η,     η = ∂φ/∂E
/// x' = 1
/// ```
///
/// The system is made autonomous (`x` is the third component) because
/// `ode_solvers` 0.6.2's Dop853 has wrong nodes `c₁₂ = c₁₃ = 0` (should be
/// 1): it is silently wrong for non-autonomous right-hand sides (first-order
/// error behaviour, spurious stiffness), correct for autonomous ones
/// (srenevey/ode-solvers PR #42; reproduced on `y' = cos x`).
struct PruferSystem<'a, W> {
    coef: &'a W,
    eig: f64,
    scale: f64,
}

impl<W: Fn(f64) -> f64> System<f64, Vector3<f64>> for PruferSystem<'_, W> {
    fn system(&self, _x: f64, y: &Vector3<f64>, dy: &mut Vector3<f64>) {
        let (s, c) = y[0].sin_cos();
        let q = ((self.coef)(y[2]) - self.eig) / self.scale;
        dy[0] = self.scale * c * c - q * s * s;
        dy[1] = s * s / self.scale - 2.0 * s * c * (self.scale + q) * y[1];
        dy[2] = 1.0;
    }
}

/// Value and slope of the Prüfer mismatch `Δ(E) = φ_L(x_m) − φ_R(x_m)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mismatch {
    /// `Δ(E)`: negative below the lowest eigenvalue, zero at it, `nπ` at the `n`-th.
    pub delta: f64,
    /// `∂Δ/∂E > 0`.
    pub slope: f64,
}

impl Mismatch {
    /// `Δ/(∂Δ/∂E)`: the Newton distance `E − E₀` to first order; its sign is
    /// that of `E − E₀` exactly.
    pub fn distance(&self) -> f64 {
        self.delta / self.slope
    }
}

/// The lowest eigenvalue of a mode problem and how well it is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundState {
    /// The lowest eigenvalue `E₀` (any sign); the marginal `k` is `√(−E₀)`.
    pub eig: f64,
    /// Estimated absolute error of `eig`: the Newton correction from a
    /// re-evaluation at a 100 times tighter ODE tolerance (already applied).
    pub error: f64,
    /// Number of Prüfer integrations (pairs of shots) spent.
    pub integrations: u32,
    /// The ODE tolerance the iteration settled on.
    pub ode_tol: f64,
}

impl GroundState {
    /// `k = √(−E₀)` when `E₀ < 0` (some mode is unstable), else `None`.
    pub fn marginal_k(&self) -> Option<f64> {
        (self.eig < 0.0).then(|| (-self.eig).sqrt())
    }
}

/// The mode problem `−Γ'' + W(x) Γ = E Γ` on `[0, L]`, `Γ(0) = 0`,
/// `Γ'(L) + αΓ(L) = 0` (α = 0 unless [`Self::with_robin_end`]).
///
/// Generic in the coefficient, so that it is tested on manufactured and
/// Bessel problems independently of the annular state.
pub struct ModeProblem<W> {
    coef: W,
    length: f64,
    /// The Robin coefficient α of the end `x = L` (0: Neumann).
    robin: f64,
    /// The extrapolation length ℓ of the start, `Γ(0) = ℓ Γ_x(0)`
    /// (0: Dirichlet).
    start_length: f64,
    scale: f64,
    x_match: f64,
    /// Presumed lower bound of `E₀` (`min W + k0²`).
    lower: f64,
    /// Presumed upper bound of `E₀` (Rayleigh quotient).
    upper: f64,
    /// Range of `W` (or `k0²`, or 1): the scale of bracket margins.
    spread: f64,
    /// `W` on the sample grid (for the finite-difference starting value).
    samples: Vec<f64>,
}

/// Lowest eigenvalue of the second-order finite-difference matrix of
/// `−Γ'' + WΓ` on the equispaced samples `w[0..n]` of `[0, L]` (`Γ_0 = 0`,
/// ghost-point Robin/Neumann at the end), by bisection on the Sturm count of the
/// symmetrised tridiagonal matrix in `[lo, hi]`; a starting value only.
fn fd_ground_state(w: &[f64], length: f64, robin: f64, lo: f64, hi: f64) -> f64 {
    let n = w.len() - 1; // unknowns Γ_1..Γ_n
    let h = length / n as f64;
    let h2 = h * h;
    let mut diag: Vec<f64> = w[1..].iter().map(|wi| 2.0 / h2 + wi).collect();
    // Ghost point Γ_{n+1} = Γ_{n−1} − 2hαΓ_n (Robin end).
    diag[n - 1] += 2.0 * robin / h;
    let (off, off_last) = (1.0 / (h2 * h2), 2.0 / (h2 * h2));
    let has_eigenvalue_below = |eig: f64| {
        let mut d = diag[0] - eig;
        if d < 0.0 {
            return true;
        }
        for (i, di) in diag.iter().enumerate().skip(1) {
            let o = if i == n - 1 { off_last } else { off };
            d = di - eig - o / d.max(f64::MIN_POSITIVE);
            if d < 0.0 {
                return true;
            }
        }
        false
    };
    let (mut a, mut b) = (lo, hi);
    if has_eigenvalue_below(a) || !has_eigenvalue_below(b) {
        return f64::NAN;
    }
    while b - a > 1e-6 * a.abs().max(b.abs()).max(EIG_FLOOR) {
        let m = 0.5 * (a + b);
        if has_eigenvalue_below(m) {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

impl<W: Fn(f64) -> f64> ModeProblem<W> {
    /// Set up the problem; samples `W` to choose the Prüfer scale
    /// `σ = √max(1, max|W|)`, the matching point `x_m = argmin W` and the
    /// starting bracket of `E₀`:
    ///
    /// ```text
    /// min W + k0² ≤ E₀ ≤ k0² + ∫W sin²(k0 x) dx / ∫sin²(k0 x) dx,   k0 = π/(2L)
    /// ```
    /// (comparison with constant `W = min W`; Rayleigh quotient of the
    /// constant-`W` eigenfunction — both up to sampling error, hence
    /// verified and widened lazily).
    ///
    /// # Errors
    /// [`HydroError::Invalid`] if `length` is not finite and positive or `W`
    /// is not finite on `[0, L]`.
    pub fn new(coef: W, length: f64) -> Result<Self, HydroError> {
        InvalidParameter::check_gt("length", length, 0.0, "L > 0 (finite)")?;
        let k0 = FRAC_PI_2 / length;
        let mut w_min = f64::INFINITY;
        let mut w_max = f64::NEG_INFINITY;
        let mut x_match = 0.0;
        let (mut num, mut den) = (0.0, 0.0);
        let mut samples = Vec::with_capacity(SAMPLE_POINTS);
        for i in 0..SAMPLE_POINTS {
            let x = length * i as f64 / (SAMPLE_POINTS - 1) as f64;
            let w = coef(x);
            if !w.is_finite() {
                return Err(InvalidParameter::new(
                    "W(x)",
                    format!("{w} at x = {x}"),
                    "a finite mode coefficient on [0, L]",
                )
                .into());
            }
            if w < w_min {
                w_min = w;
                x_match = x;
            }
            w_max = w_max.max(w);
            samples.push(w);
            let weight = if i == 0 || i == SAMPLE_POINTS - 1 {
                0.5
            } else {
                1.0
            };
            let s2 = (k0 * x).sin().powi(2) * weight;
            num += w * s2;
            den += s2;
        }
        let scale = w_min.abs().max(w_max.abs()).max(1.0).sqrt();
        Ok(Self {
            coef,
            length,
            robin: 0.0,
            start_length: 0.0,
            scale,
            x_match,
            lower: w_min + k0 * k0,
            upper: k0 * k0 + num / den,
            spread: (w_max - w_min).max(k0 * k0).max(EIG_FLOOR),
            samples,
        })
    }

    /// The same problem with the Robin end `Γ'(L) + αΓ(L) = 0`; the
    /// starting bracket takes the boundary term of the Rayleigh quotient
    /// (`α/∫sin²(k₀x)dx = 2α/L` for α > 0) and, for α < 0, the bound
    /// state of the half line (`min W − α²`). `α = 0` is the unchanged
    /// Neumann problem.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] if α is not finite.
    pub fn with_robin_end(mut self, alpha: f64) -> Result<Self, HydroError> {
        if !alpha.is_finite() {
            return Err(InvalidParameter::new("α (Robin end)", alpha, "finite").into());
        }
        if alpha > 0.0 {
            self.upper += 2.0 * alpha / self.length;
        } else if alpha < 0.0 {
            self.lower -= alpha * alpha;
        }
        self.spread = self.spread.max(alpha.abs() / self.length);
        self.robin = alpha;
        Ok(self)
    }

    /// The same problem with the Robin start `Γ(0) = ℓ Γ_x(0)` (a
    /// temperature jump at the thermal wall, [`super::stability::jump_robin`]);
    /// `ℓ = 0` is the unchanged Dirichlet problem. For ℓ > 0 the lower
    /// bound drops the `k₀²` of the Dirichlet end (the eigenvalue can only
    /// fall). The start angle `atan(ℓσ)` lies in `[0, π/2)`, so the node
    /// count of the oscillation theorem is unchanged.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] unless ℓ ≥ 0 and finite (an extrapolation
    /// length inside the domain has no place in this solver).
    pub fn with_robin_start(mut self, ell: f64) -> Result<Self, HydroError> {
        if !(ell.is_finite() && ell >= 0.0) {
            return Err(InvalidParameter::new("ℓ (Robin start)", ell, "ℓ ≥ 0 (finite)").into());
        }
        if ell > 0.0 {
            let k0 = FRAC_PI_2 / self.length;
            self.lower -= k0 * k0;
        }
        self.start_length = ell;
        Ok(self)
    }

    /// The Prüfer angle of the start: `atan(ℓσ)` (`sin φ = ℓσ cos φ`; 0
    /// exactly for Dirichlet).
    fn start_angle(&self) -> f64 {
        if self.start_length == 0.0 {
            0.0
        } else {
            (self.start_length * self.scale).atan()
        }
    }

    /// The Prüfer angle of the Robin end, `π/2 + atan(α/σ)` (`π/2` exactly
    /// for Neumann).
    fn end_angle(&self) -> f64 {
        if self.robin == 0.0 {
            FRAC_PI_2
        } else {
            FRAC_PI_2 + (self.robin / self.scale).atan()
        }
    }

    /// The interval length `L`.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The starting bracket of `E₀` (see [`Self::new`]).
    pub fn bounds(&self) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// Integrate the Prüfer system from `from` (angle `phi0`) to `to`.
    fn shoot(
        &self,
        from: f64,
        to: f64,
        phi0: f64,
        eig: f64,
        tol: f64,
    ) -> Result<Vector3<f64>, HydroError> {
        if from == to {
            return Ok(Vector3::new(phi0, 0.0, to));
        }
        let system = PruferSystem {
            coef: &self.coef,
            eig,
            scale: self.scale,
        };
        let span = (to - from).abs();
        let mut solver = Dop853::from_param(
            system,
            from,
            to,
            span,
            Vector3::new(phi0, 0.0, from),
            tol,
            tol,
            0.9,
            0.0,
            0.333,
            6.0,
            span,
            0.0,
            MAX_STEPS,
            // The forbidden zones are mildly stiff by design (the stable
            // fixed point of the angle): stiffness detection off.
            u32::MAX,
            OutputType::Sparse,
        );
        let what = "Prüfer angle of the mode problem";
        solver
            .integrate()
            .map_err(|e| not_converged(what, tol, format!("{e} (E = {eig:e})")))?;
        let y = *solver
            .y_out()
            .last()
            .expect("Dop853 stores the initial value");
        if !(y[0].is_finite() && y[1].is_finite()) || (y[2] - to).abs() > 1e-9 * self.length {
            return Err(not_converged(
                what,
                tol,
                format!("no finite angle at x = {to} (E = {eig:e})"),
            ));
        }
        Ok(y)
    }

    /// `Δ(E)` and `∂Δ/∂E` with the angle integrated at tolerance `tol`.
    ///
    /// # Errors
    /// [`HydroError::NoConvergence`] if the integrator fails.
    pub fn mismatch(&self, eig: f64, tol: f64) -> Result<Mismatch, HydroError> {
        let left = self.shoot(0.0, self.x_match, self.start_angle(), eig, tol)?;
        let right = self.shoot(self.length, self.x_match, self.end_angle(), eig, tol)?;
        Ok(Mismatch {
            delta: left[0] - right[0],
            slope: left[1] - right[1],
        })
    }

    /// The lowest eigenvalue `E₀`, to `|δE| ≤ rtol · max(|E₀|, 1)`.
    ///
    /// `guess` (e.g. the eigenvalue of a nearby state) only speeds up the
    /// Newton iteration; any value is safe. Without one, the iteration starts
    /// from the finite-difference eigenvalue of the sampled `W`.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] for `rtol` outside `[1e-14, 1e-2]`;
    /// [`HydroError::NoConvergence`] when the iteration fails or a
    /// re-evaluation at a 100 times tighter ODE tolerance moves `E₀` by more
    /// than the requested accuracy even at the smallest usable tolerance.
    pub fn ground_state(&self, rtol: f64, guess: Option<f64>) -> Result<GroundState, HydroError> {
        let rtol = annular::check_rtol(rtol)?;
        let mut integrations = 0u32;
        let mut ode_tol = (0.1 * rtol).clamp(MIN_ODE_TOL, MAX_ODE_TOL);
        let mut tuned = false;
        let mut eig = guess.unwrap_or_else(|| {
            let margin = 1e-3 * self.spread;
            fd_ground_state(
                &self.samples,
                self.length,
                self.robin,
                self.lower - margin,
                self.upper + margin,
            )
        });
        // A few rounds: Newton at `ode_tol`, then the check; tighten on failure.
        for _round in 0..4 {
            eig = self.newton(eig, rtol, &mut ode_tol, &mut tuned, &mut integrations)?;
            let tight = (ode_tol / CHECK_TOL_RATIO).max(MIN_CHECK_TOL);
            let m = self.mismatch(eig, tight)?;
            integrations += 1;
            let correction = -m.distance();
            let corrected = eig + correction;
            let achieved = correction.abs() / corrected.abs().max(EIG_FLOOR);
            if achieved <= rtol {
                return Ok(GroundState {
                    eig: corrected,
                    error: correction.abs(),
                    integrations,
                    ode_tol,
                });
            }
            if !achieved.is_finite() {
                return Err(not_converged(
                    "lowest eigenvalue E₀ of the mode problem",
                    rtol,
                    format!(
                        "non-finite error estimate (Δ = {}, ∂Δ/∂E = {})",
                        m.delta, m.slope
                    ),
                ));
            }
            if ode_tol <= MIN_ODE_TOL {
                return Err(not_converged(
                    "lowest eigenvalue E₀ of the mode problem",
                    rtol,
                    format!(
                        "error estimate {achieved:.2e} at the smallest ODE tolerance {MIN_ODE_TOL:e}"
                    ),
                ));
            }
            ode_tol = (ode_tol * 0.1 * rtol / achieved)
                .min(0.1 * ode_tol)
                .max(MIN_ODE_TOL);
            eig = corrected;
        }
        Err(not_converged(
            "lowest eigenvalue E₀ of the mode problem",
            rtol,
            "error check failed after tightening the ODE tolerance".to_string(),
        ))
    }

    /// Safeguarded Newton iteration on `Δ(E) = 0` at tolerance `ode_tol`
    /// (tuned after the first evaluation so that `|δΔ|/slope` meets the target).
    fn newton(
        &self,
        start: f64,
        rtol: f64,
        ode_tol: &mut f64,
        tuned: &mut bool,
        integrations: &mut u32,
    ) -> Result<f64, HydroError> {
        // Presumed bounds (see `new`), verified and widened lazily.
        let margin = 1e-3 * self.spread;
        let (mut lo, mut hi) = (self.lower - margin, self.upper + margin);
        let (mut lo_ok, mut hi_ok) = (false, false);
        // From above, where Δ is nearly linear, unless a guess is given.
        let mut eig = if start.is_finite() && start > lo && start < hi {
            start
        } else {
            hi
        };
        for _ in 0..MAX_NEWTON {
            let m = self.mismatch(eig, *ode_tol)?;
            *integrations += 1;
            if !*tuned && m.slope > 0.0 {
                // |δE| = |δΔ|/slope: ask |δΔ| ≲ 0.1 rtol max(|E|, 1) slope.
                *ode_tol = (0.1 * rtol * eig.abs().max(EIG_FLOOR) * m.slope)
                    .clamp(MIN_ODE_TOL, MAX_ODE_TOL);
                *tuned = true;
            }
            if m.delta < 0.0 {
                lo = eig;
                lo_ok = true;
                if !hi_ok && eig >= hi {
                    hi = eig + 2.0 * (hi - lo).max(self.spread);
                }
            } else {
                hi = eig;
                hi_ok = true;
                if !lo_ok && eig <= lo {
                    lo = eig - 2.0 * (hi - lo).max(self.spread);
                }
            }
            if m.delta == 0.0 {
                return Ok(eig);
            }
            let target = 0.1 * rtol * eig.abs().max(EIG_FLOOR);
            let newton = if m.slope > 0.0 {
                eig - m.distance()
            } else {
                f64::NAN
            };
            let next = if newton > lo && newton < hi {
                newton
            } else if lo_ok && hi_ok {
                0.5 * (lo + hi)
            } else if !hi_ok {
                hi
            } else {
                lo
            };
            let converged = (next - eig).abs() <= target || (lo_ok && hi_ok && hi - lo <= target);
            eig = next;
            if converged {
                return Ok(eig);
            }
        }
        Err(not_converged(
            "lowest eigenvalue E₀ of the mode problem",
            rtol,
            format!("no convergence in {MAX_NEWTON} Newton steps"),
        ))
    }
}

/// Test support: `mp` has the constant coefficient `w0`, so its ground
/// state is E = w0 + q² with q the root of its boundary conditions'
/// `secular` function in `bracket` (a sign change; 200 bisections). The
/// solver's ground state matches to 1e-8 relative.
#[cfg(test)]
pub(crate) fn assert_constant_w_exact<W: Fn(f64) -> f64>(
    mp: &ModeProblem<W>,
    w0: f64,
    secular: impl Fn(f64) -> f64,
    bracket: (f64, f64),
) {
    let (mut a, mut b) = bracket;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if secular(a) * secular(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    let q = 0.5 * (a + b);
    let exact = w0 + q * q;
    let e = mp.ground_state(1e-10, None).unwrap().eig;
    assert!(
        (e - exact).abs() < 1e-8 * exact.abs().max(1.0),
        "W = {w0}, bracket {bracket:?}: {e} vs {exact}"
    );
}

// ===========================================================================
// The mode problem of an annular state
// ===========================================================================

#[cfg(test)]
mod tests {
    use super::*;

    /// Constant W: E_n = W + ((n + ½)π/L)² exactly.
    #[test]
    fn constant_coefficient_eigenvalue_is_exact() {
        for &(w0, len) in &[(-50.0, 0.4), (3.0, 1.0), (-1e6, 0.405), (0.0, 2.0)] {
            let p = ModeProblem::new(|_x: f64| w0, len).unwrap();
            let gs = p.ground_state(1e-10, None).unwrap();
            let exact = w0 + (FRAC_PI_2 / len).powi(2);
            assert!(
                (gs.eig - exact).abs() <= 1e-9 * exact.abs().max(1.0),
                "W={w0}, L={len}: {} vs {exact}",
                gs.eig
            );
        }
    }

    /// Constant W with the Robin start Γ(0) = ℓΓ'(0) and Neumann end:
    /// Γ = sin(qx + θ), tan θ = ℓq, qL + atan(ℓq) = π/2, E = W + q².
    #[test]
    fn robin_start_eigenvalue_is_exact_for_constant_w() {
        for &(w0, len, ell) in &[(-50.0, 0.4, 0.05), (3.0, 1.0, 0.5), (0.0, 2.0, 10.0)] {
            let mp = ModeProblem::new(|_x: f64| w0, len)
                .unwrap()
                .with_robin_start(ell)
                .unwrap();
            let secular = |q: f64| q * len + (ell * q).atan() - FRAC_PI_2;
            assert_constant_w_exact(&mp, w0, secular, (0.0, FRAC_PI_2 / len));
        }
        assert!(
            ModeProblem::new(|_x: f64| 0.0, 1.0)
                .unwrap()
                .with_robin_start(-0.1)
                .is_err()
        );
    }

    /// The first excited state has Δ = π (one node): the mismatch counts nodes.
    #[test]
    fn mismatch_counts_nodes() {
        let len = 1.0;
        let p = ModeProblem::new(|_x: f64| 0.0, len).unwrap();
        let l1 = (3.0 * FRAC_PI_2 / len).powi(2);
        let m = p.mismatch(l1, 1e-12).unwrap();
        assert!((m.delta - std::f64::consts::PI).abs() < 1e-9, "{m:?}");
        let below = p.mismatch(-100.0, 1e-10).unwrap();
        assert!(below.delta < 0.0 && below.delta > -std::f64::consts::PI && below.slope > 0.0);
    }
}
