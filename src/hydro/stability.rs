//! Marginal stability of the annular state (paper eqs. (MSA), (MSA_BC)).
//!
//! Linearising `∇·[F(Z)∇Z] = ΛQ(Z)` about the annular state `z(r)` with
//! `Z = z + ε Ξ(r) sin kθ`, the function `Γ = F(z) Ξ` obeys
//!
//! ```text
//! Γ'' + Γ'/r − (k²/r² + Λ Q'(z)/F(z)) Γ = 0,   Γ(thermal wall) = 0,   Γ'(elastic wall) = 0.
//! ```
//!
//! In the log-radius measured from the thermal wall, `x = ln r` (main
//! setting, thermal wall at r = 1) or `x = ln(Ω/r)` (swapped setting,
//! thermal wall at r = Ω), this is a Schrödinger problem of unit weight on
//! `0 ≤ x ≤ L = ln Ω`:
//!
//! ```text
//! −Γ_xx + W(x) Γ = λ Γ,   W(x) = r² Λ Q'(z(r))/F(z(r)),   λ = −k²,
//! Γ(0) = 0 (thermal wall),   Γ_x(L) = 0 (elastic wall).
//! ```
//!
//! Its lowest eigenvalue `λ0` belongs to the fundamental radial mode (no
//! interior node). Mode `k` is marginal when `λ0 = −k²` and unstable when
//! `k² < −λ0` (the operator `−∂²ₓ + W + k²` then has a negative eigenvalue,
//! a growing direction of the linearised time-dependent problem), so the
//! marginal curve is `k(f) = √(−λ0(f))` and the annular state is unstable
//! *below* it, as the paper's Fig. 2 states. Where `λ0 ≥ 0` every mode is
//! stable. At `k → 0` the marginal condition is `∂z_t/∂z_Ω = 0`, i.e.
//! `∂P/∂f = 0`: the marginal borders tend to the spinodal borders.
//!
//! # Numerics
//! The eigenvalue comes from a scaled Prüfer transform `Γ = ρ sin φ`,
//! `Γ_x = σ ρ cos φ` (constant scale `σ`), whose angle obeys
//!
//! ```text
//! φ' = σ cos²φ − ((W − λ)/σ) sin²φ,
//! ```
//!
//! integrated with error control (Dormand–Prince 8(5,3), `ode_solvers`)
//! from the Dirichlet end (`φ = 0`) forward and from the Neumann end
//! (`φ = π/2`) backward to a matching point `x_m` in the potential well.
//! The angle is bounded, so the exponentially growing solutions of the
//! forbidden zones (`W > λ`, rates up to `√Λ ≈ 10³` at Λ = 10⁶) never
//! overflow: in each direction they are the stable fixed point of the angle
//! equation. The mismatch `Δ(λ) = φ_L(x_m) − φ_R(x_m)` increases strictly
//! with `λ` (`∂φ'/∂λ = sin²φ/σ ≥ 0`) from `−π` (λ → −∞); its zero is the
//! lowest eigenvalue (oscillation theorem: the `n`-th eigenvalue has
//! `Δ = nπ`). `∂Δ/∂λ` comes from the variational equation of `φ`, so the
//! root is found by a bracketed (safeguarded) Newton iteration, and the
//! sign of `Δ(−k²)` alone says whether mode `k` is stable.
//!
//! Over the family of annular states the search variable is
//! `u = ln(z_Ω − Z*)` (as in [`super::annular::z_elastic_of_f`]), f being
//! monotone in z_Ω. A scan of 25 states tests the sign of `Δ(0)` (is any
//! mode unstable?) and computes `λ0` only where it is negative (if none is,
//! `λ0` everywhere, so that a narrow instability near the critical point is
//! still found). The scan brackets the minimum of `λ0` (→ `k_max`, refined
//! by Brent's minimisation) and the crossings `λ0 = −k²` (→ the instability
//! interval, refined by Brent's root finder on `Δ(−k²)/∂Δ/∂λ`: one annular
//! solve and one Prüfer integration per iterate, the bracket re-verified at
//! full accuracy).
//!
//! # References
//! * The paper, Section II, eqs. (MSA), (MSA_BC), Figs. 2, 3, 9.
//! * P. B. Bailey, M. K. Gordon, L. F. Shampine, "Automatic solution of the
//!   Sturm–Liouville problem", ACM TOMS 4, 193 (1978) — scaled Prüfer
//!   transform, matching of two angles.
//! * J. D. Pryce, *Numerical Solution of Sturm–Liouville Problems*
//!   (Oxford, 1993), ch. 5 — the oscillation (node-count) theorem.
//! * R. P. Brent, *Algorithms for Minimization without Derivatives*
//!   (Prentice-Hall, 1973), ch. 5 — `localmin`.
use super::HydroError;
use super::annular::{self, AnnularState, HydroParams, WallSetting, z_elastic_search};
use super::constitutive::{Z_STAR, dq_dz, f_total};
use super::roots::brent_known;
use crate::InvalidParameter;
use ode_solvers::{Dop853, OutputType, System, Vector3};
use std::f64::consts::FRAC_PI_2;

/// Number of points on which `W` is sampled to choose the scale and the
/// matching point (they affect the conditioning, not the result).
const SAMPLE_POINTS: usize = 257;

/// Smallest ODE tolerance used: below this Dop853 is limited by round-off.
const MIN_ODE_TOL: f64 = 1e-14;

/// Smallest ODE tolerance of the error check (a few ulps of an O(1) angle).
const MIN_CHECK_TOL: f64 = 1e-15;

/// Largest ODE tolerance used, whatever the requested accuracy.
const MAX_ODE_TOL: f64 = 1e-4;

/// Ratio between the working and the checking ODE tolerance.
const CHECK_TOL_RATIO: f64 = 100.0;

/// Step budget per integration (Λ = 10⁶ needs a few thousand).
const MAX_STEPS: u32 = 500_000;

/// Newton iterations allowed per eigenvalue.
const MAX_NEWTON: usize = 200;

/// Eigenvalue floor of the accuracy target: `|δλ| ≤ rtol · max(|λ|, 1)`,
/// i.e. `k` to relative `rtol` for `k ≥ 1` (the smallest azimuthal mode).
const LAMBDA_FLOOR: f64 = 1.0;

/// Scan points of `λ0(u)` over the z_Ω search range.
const SCAN_POINTS: usize = 25;

/// Error for a quantity that could not be computed to the requested accuracy.
fn not_converged(what: &str, rtol: f64, reason: String) -> HydroError {
    HydroError::NoConvergence {
        what: what.to_string(),
        rtol,
        reason,
    }
}

// ===========================================================================
// The generic mode problem
// ===========================================================================

/// The Prüfer angle and its λ-derivative, as an ODE system in `x`.
///
/// ```text
/// φ' = σ cos²φ − ((W − λ)/σ) sin²φ
/// η' = sin²φ/σ − sin 2φ (σ + (W − λ)/σ) η,     η = ∂φ/∂λ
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
    lambda: f64,
    scale: f64,
}

impl<W: Fn(f64) -> f64> System<f64, Vector3<f64>> for PruferSystem<'_, W> {
    fn system(&self, _x: f64, y: &Vector3<f64>, dy: &mut Vector3<f64>) {
        let (s, c) = y[0].sin_cos();
        let q = ((self.coef)(y[2]) - self.lambda) / self.scale;
        dy[0] = self.scale * c * c - q * s * s;
        dy[1] = s * s / self.scale - 2.0 * s * c * (self.scale + q) * y[1];
        dy[2] = 1.0;
    }
}

/// Value and slope of the Prüfer mismatch `Δ(λ) = φ_L(x_m) − φ_R(x_m)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mismatch {
    /// `Δ(λ)`: negative below the lowest eigenvalue, zero at it, `nπ` at the `n`-th.
    pub delta: f64,
    /// `∂Δ/∂λ > 0`.
    pub slope: f64,
}

impl Mismatch {
    /// `Δ/(∂Δ/∂λ)`: the Newton distance `λ − λ0` to first order; its sign is
    /// that of `λ − λ0` exactly.
    pub fn distance(&self) -> f64 {
        self.delta / self.slope
    }
}

/// The lowest eigenvalue of a mode problem and how well it is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundState {
    /// The lowest eigenvalue `λ0` (any sign); the marginal `k` is `√(−λ0)`.
    pub lambda: f64,
    /// Estimated absolute error of `lambda`: the Newton correction from a
    /// re-evaluation at a 100 times tighter ODE tolerance (already applied).
    pub error: f64,
    /// Number of Prüfer integrations (pairs of shots) spent.
    pub integrations: u32,
    /// The ODE tolerance the iteration settled on.
    pub ode_tol: f64,
}

impl GroundState {
    /// `k = √(−λ0)` when `λ0 < 0` (some mode is unstable), else `None`.
    pub fn marginal_k(&self) -> Option<f64> {
        (self.lambda < 0.0).then(|| (-self.lambda).sqrt())
    }
}

/// The mode problem `−Γ'' + W(x) Γ = λ Γ` on `[0, L]`, `Γ(0) = 0`, `Γ'(L) = 0`.
///
/// Generic in the coefficient, so that it is tested on manufactured and
/// Bessel problems independently of the annular state.
pub struct ModeProblem<W> {
    coef: W,
    length: f64,
    scale: f64,
    x_match: f64,
    /// Presumed lower bound of `λ0` (`min W + k0²`).
    lower: f64,
    /// Presumed upper bound of `λ0` (Rayleigh quotient).
    upper: f64,
    /// Range of `W` (or `k0²`, or 1): the scale of bracket margins.
    spread: f64,
    /// `W` on the sample grid (for the finite-difference starting value).
    samples: Vec<f64>,
}

/// Lowest eigenvalue of the second-order finite-difference matrix of
/// `−Γ'' + WΓ` on the equispaced samples `w[0..n]` of `[0, L]` (`Γ_0 = 0`,
/// ghost-point Neumann at the end), by bisection on the Sturm count of the
/// symmetrised tridiagonal matrix in `[lo, hi]`; a starting value only.
fn fd_ground_state(w: &[f64], length: f64, lo: f64, hi: f64) -> f64 {
    let n = w.len() - 1; // unknowns Γ_1..Γ_n
    let h2 = (length / n as f64).powi(2);
    let diag: Vec<f64> = w[1..].iter().map(|wi| 2.0 / h2 + wi).collect();
    let (off, off_last) = (1.0 / (h2 * h2), 2.0 / (h2 * h2));
    let has_eigenvalue_below = |lambda: f64| {
        let mut d = diag[0] - lambda;
        if d < 0.0 {
            return true;
        }
        for (i, di) in diag.iter().enumerate().skip(1) {
            let o = if i == n - 1 { off_last } else { off };
            d = di - lambda - o / d.max(f64::MIN_POSITIVE);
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
    while b - a > 1e-6 * a.abs().max(b.abs()).max(LAMBDA_FLOOR) {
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
    /// starting bracket of `λ0`:
    ///
    /// ```text
    /// min W + k0² ≤ λ0 ≤ k0² + ∫W sin²(k0 x) dx / ∫sin²(k0 x) dx,   k0 = π/(2L)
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
            scale,
            x_match,
            lower: w_min + k0 * k0,
            upper: k0 * k0 + num / den,
            spread: (w_max - w_min).max(k0 * k0).max(LAMBDA_FLOOR),
            samples,
        })
    }

    /// The interval length `L`.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The starting bracket of `λ0` (see [`Self::new`]).
    pub fn bounds(&self) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// Integrate the Prüfer system from `from` (angle `phi0`) to `to`.
    fn shoot(
        &self,
        from: f64,
        to: f64,
        phi0: f64,
        lambda: f64,
        tol: f64,
    ) -> Result<Vector3<f64>, HydroError> {
        if from == to {
            return Ok(Vector3::new(phi0, 0.0, to));
        }
        let system = PruferSystem {
            coef: &self.coef,
            lambda,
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
            .map_err(|e| not_converged(what, tol, format!("{e} (λ = {lambda:e})")))?;
        let y = *solver
            .y_out()
            .last()
            .expect("Dop853 stores the initial value");
        if !(y[0].is_finite() && y[1].is_finite()) || (y[2] - to).abs() > 1e-9 * self.length {
            return Err(not_converged(
                what,
                tol,
                format!("no finite angle at x = {to} (λ = {lambda:e})"),
            ));
        }
        Ok(y)
    }

    /// `Δ(λ)` and `∂Δ/∂λ` with the angle integrated at tolerance `tol`.
    ///
    /// # Errors
    /// [`HydroError::NoConvergence`] if the integrator fails.
    pub fn mismatch(&self, lambda: f64, tol: f64) -> Result<Mismatch, HydroError> {
        let left = self.shoot(0.0, self.x_match, 0.0, lambda, tol)?;
        let right = self.shoot(self.length, self.x_match, FRAC_PI_2, lambda, tol)?;
        Ok(Mismatch {
            delta: left[0] - right[0],
            slope: left[1] - right[1],
        })
    }

    /// The lowest eigenvalue `λ0`, to `|δλ| ≤ rtol · max(|λ0|, 1)`.
    ///
    /// `guess` (e.g. the eigenvalue of a nearby state) only speeds up the
    /// Newton iteration; any value is safe. Without one, the iteration starts
    /// from the finite-difference eigenvalue of the sampled `W`.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] for `rtol` outside `[1e-14, 1e-2]`;
    /// [`HydroError::NoConvergence`] when the iteration fails or a
    /// re-evaluation at a 100 times tighter ODE tolerance moves `λ0` by more
    /// than the requested accuracy even at the smallest usable tolerance.
    pub fn ground_state(&self, rtol: f64, guess: Option<f64>) -> Result<GroundState, HydroError> {
        let rtol = annular::check_rtol(rtol)?;
        let mut integrations = 0u32;
        let mut ode_tol = (0.1 * rtol).clamp(MIN_ODE_TOL, MAX_ODE_TOL);
        let mut tuned = false;
        let mut lambda = guess.unwrap_or_else(|| {
            let margin = 1e-3 * self.spread;
            fd_ground_state(
                &self.samples,
                self.length,
                self.lower - margin,
                self.upper + margin,
            )
        });
        // A few rounds: Newton at `ode_tol`, then the check; tighten on failure.
        for _round in 0..4 {
            lambda = self.newton(lambda, rtol, &mut ode_tol, &mut tuned, &mut integrations)?;
            let tight = (ode_tol / CHECK_TOL_RATIO).max(MIN_CHECK_TOL);
            let m = self.mismatch(lambda, tight)?;
            integrations += 1;
            let correction = -m.distance();
            let corrected = lambda + correction;
            let achieved = correction.abs() / corrected.abs().max(LAMBDA_FLOOR);
            if achieved <= rtol {
                return Ok(GroundState {
                    lambda: corrected,
                    error: correction.abs(),
                    integrations,
                    ode_tol,
                });
            }
            if !achieved.is_finite() {
                return Err(not_converged(
                    "lowest eigenvalue λ0 of the mode problem",
                    rtol,
                    format!(
                        "non-finite error estimate (Δ = {}, ∂Δ/∂λ = {})",
                        m.delta, m.slope
                    ),
                ));
            }
            if ode_tol <= MIN_ODE_TOL {
                return Err(not_converged(
                    "lowest eigenvalue λ0 of the mode problem",
                    rtol,
                    format!(
                        "error estimate {achieved:.2e} at the smallest ODE tolerance {MIN_ODE_TOL:e}"
                    ),
                ));
            }
            ode_tol = (ode_tol * 0.1 * rtol / achieved)
                .min(0.1 * ode_tol)
                .max(MIN_ODE_TOL);
            lambda = corrected;
        }
        Err(not_converged(
            "lowest eigenvalue λ0 of the mode problem",
            rtol,
            "error check failed after tightening the ODE tolerance".to_string(),
        ))
    }

    /// Safeguarded Newton iteration on `Δ(λ) = 0` at tolerance `ode_tol`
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
        let mut lambda = if start.is_finite() && start > lo && start < hi {
            start
        } else {
            hi
        };
        for _ in 0..MAX_NEWTON {
            let m = self.mismatch(lambda, *ode_tol)?;
            *integrations += 1;
            if !*tuned && m.slope > 0.0 {
                // |δλ| = |δΔ|/slope: ask |δΔ| ≲ 0.1 rtol max(|λ|, 1) slope.
                *ode_tol = (0.1 * rtol * lambda.abs().max(LAMBDA_FLOOR) * m.slope)
                    .clamp(MIN_ODE_TOL, MAX_ODE_TOL);
                *tuned = true;
            }
            if m.delta < 0.0 {
                lo = lambda;
                lo_ok = true;
                if !hi_ok && lambda >= hi {
                    hi = lambda + 2.0 * (hi - lo).max(self.spread);
                }
            } else {
                hi = lambda;
                hi_ok = true;
                if !lo_ok && lambda <= lo {
                    lo = lambda - 2.0 * (hi - lo).max(self.spread);
                }
            }
            if m.delta == 0.0 {
                return Ok(lambda);
            }
            let target = 0.1 * rtol * lambda.abs().max(LAMBDA_FLOOR);
            let newton = if m.slope > 0.0 {
                lambda - m.distance()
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
            let converged =
                (next - lambda).abs() <= target || (lo_ok && hi_ok && hi - lo <= target);
            lambda = next;
            if converged {
                return Ok(lambda);
            }
        }
        Err(not_converged(
            "lowest eigenvalue λ0 of the mode problem",
            rtol,
            format!("no convergence in {MAX_NEWTON} Newton steps"),
        ))
    }
}

// ===========================================================================
// The mode problem of an annular state
// ===========================================================================

/// The coefficient `W(x) = r² Λ Q'(z(r))/F(z(r))` of an annular state, with
/// `r = eˣ` (main setting) or `r = Ω e⁻ˣ` (swapped): `x = 0` is the
/// thermal wall, `x = ln Ω` the elastic wall.
pub fn mode_coefficient(state: &AnnularState) -> impl Fn(f64) -> f64 + '_ {
    let p = *state.params();
    move |x: f64| {
        let r = match p.setting {
            WallSetting::Main => x.exp(),
            WallSetting::Swapped => p.omega * (-x).exp(),
        };
        let z = state.z(r);
        r * r * p.lambda * dq_dz(z) / f_total(z)
    }
}

/// The mode problem of an annular state, on `[0, ln Ω]`.
///
/// # Errors
/// [`HydroError::Invalid`] if the coefficient is not finite (a broken state).
pub fn mode_problem(
    state: &AnnularState,
) -> Result<ModeProblem<impl Fn(f64) -> f64 + '_>, HydroError> {
    ModeProblem::new(mode_coefficient(state), state.params().omega.ln())
}

/// The lowest eigenvalue `λ0` of the state's mode problem (see module docs).
///
/// # Errors
/// As [`ModeProblem::ground_state`].
pub fn ground_state(
    state: &AnnularState,
    rtol: f64,
    guess: Option<f64>,
) -> Result<GroundState, HydroError> {
    mode_problem(state)?.ground_state(rtol, guess)
}

/// `k(f)` of the fundamental radial mode: `√(−λ0)` when `λ0 < 0`; `None`
/// when `λ0 ≥ 0` (the state is stable for every `k ≥ 0`).
///
/// ```text
/// k(f)² = −λ0,   −Γ_xx + r²ΛQ'(z)/F(z) Γ = λ0 Γ,   Γ(thermal) = 0, Γ_x(elastic) = 0
/// ```
/// Accuracy: relative `rtol` on `k` for `k ≥ 1` (absolute `rtol` on `k²`
/// below), for the eigenproblem of the given state (whose own accuracy is
/// the caller's).
///
/// # Errors
/// [`HydroError::Invalid`] for `rtol` outside `[1e-14, 1e-2]`;
/// [`HydroError::NoConvergence`] if `λ0` cannot be computed to `rtol`.
///
/// # References
/// The paper, eqs. (MSA), (MSA_BC), Fig. 2.
pub fn marginal_k(state: &AnnularState, rtol: f64) -> Result<Option<f64>, HydroError> {
    Ok(ground_state(state, rtol, None)?.marginal_k())
}

// ===========================================================================
// Curves over the family of annular states
// ===========================================================================

/// One annular state of the family and its lowest mode eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// The search variable `u = ln(z_Ω − Z*)`.
    pub u: f64,
    /// z at the elastic wall.
    pub z_elastic: f64,
    /// The area fraction over close packing.
    pub f: f64,
    /// The lowest eigenvalue `λ0`; `k(f) = √(−λ0)` where negative.
    pub lambda0: f64,
    /// The ODE tolerance of its eigenvalue iteration.
    pub ode_tol: f64,
}

impl CurvePoint {
    /// `k(f)`, or `None` where every mode is stable.
    pub fn k(&self) -> Option<f64> {
        (self.lambda0 < 0.0).then(|| (-self.lambda0).sqrt())
    }
}

/// Tolerance of the annular solves under an eigenvalue of accuracy `rtol`.
fn state_rtol(rtol: f64) -> f64 {
    (0.1 * rtol).max(annular::RTOL_MIN)
}

/// `z_Ω` of the search variable `u`.
fn z_of_u(u: f64) -> f64 {
    Z_STAR + u.exp()
}

/// The search range of `u` ([`z_elastic_search`], as `f_range` uses).
fn u_range(p: &HydroParams) -> (f64, f64) {
    let (lo, hi) = z_elastic_search(p);
    ((lo - Z_STAR).ln(), (hi - Z_STAR).ln())
}

/// The state at `u` and its `λ0`.
fn curve_point(
    p: &HydroParams,
    u: f64,
    rtol: f64,
    guess: Option<f64>,
) -> Result<CurvePoint, HydroError> {
    let z = z_of_u(u);
    let state = annular::solve_from_z_elastic(p, z, state_rtol(rtol))?;
    let gs = ground_state(&state, rtol, guess)?;
    Ok(CurvePoint {
        u,
        z_elastic: z,
        f: state.f(),
        lambda0: gs.lambda,
        ode_tol: gs.ode_tol,
    })
}

/// `λ0` on `n ≥ 2` states equally spaced in `u = ln(z_Ω − Z*)` over the
/// search range of [`z_elastic_search`] (`z_Ω` from `Z*(1 + 10⁻⁶)` to
/// `max(10⁴, 100 Ω √Λ)`; f decreasing along the list).
///
/// # Errors
/// [`HydroError::Invalid`] for bad parameters or `n < 2`; solver errors of
/// the annular state or the eigenvalue.
pub fn lambda0_scan(p: &HydroParams, n: usize, rtol: f64) -> Result<Vec<CurvePoint>, HydroError> {
    let p = HydroParams::new(p.omega, p.lambda, p.setting)?;
    annular::check_rtol(rtol)?;
    if n < 2 {
        return Err(InvalidParameter::new("points", n, "n ≥ 2").into());
    }
    let (u0, u1) = u_range(&p);
    let mut out: Vec<CurvePoint> = Vec::with_capacity(n);
    for i in 0..n {
        let u = u0 + (u1 - u0) * i as f64 / (n - 1) as f64;
        out.push(curve_point(&p, u, rtol, None)?);
    }
    Ok(out)
}

/// The maximum of the marginal curve `k(f)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KMax {
    /// `k_max = max_f k(f)`; `0` when the annular state is stable for every
    /// `k ≥ 0` at every f (`λ0 ≥ 0` throughout).
    pub k: f64,
    /// The f where the maximum is reached (where `λ0` is smallest, also when
    /// `k = 0`). Known only to about `√rtol` relative: `k` is stationary there.
    pub f: f64,
}

/// One state of the coarse scan: the sign of `λ0` always, its value where
/// negative (or where the fallback scan computed it).
#[derive(Debug, Clone, Copy, PartialEq)]
struct ScanPoint {
    u: f64,
    f: f64,
    /// `λ0` if computed; `None` for states known to have `λ0 > 0` only.
    lambda0: Option<f64>,
}

impl ScanPoint {
    /// Is mode `k` (`λ = −k²`) stable here?
    fn stable_for(&self, k: f64) -> bool {
        self.lambda0.is_none_or(|l| l > -k * k)
    }
}

/// The refined minimum of `λ0(u)` and the scan it was bracketed on.
#[derive(Debug, Clone)]
struct CurveMinimum {
    scan: Vec<ScanPoint>,
    best: CurvePoint,
}

/// ODE tolerance of a sign-only test of `Δ` (the sign is re-verified where it matters).
fn sign_tol(rtol: f64) -> f64 {
    (0.1 * rtol).clamp(1e-10, 1e-6)
}

/// Scan the states, then refine the minimum of `λ0(u)` by Brent's `localmin`.
///
/// Phase 1: on [`SCAN_POINTS`] states equally spaced in `u`, the sign of
/// `Δ(0)` says whether `λ0 < 0` (one integration each); `λ0` is computed
/// only where negative. If no state is unstable, the smooth `λ0(u)` is
/// computed everywhere instead, so that a narrow instability between scan
/// points (near the critical point) is still found by the minimisation.
fn curve_minimum(p: &HydroParams, rtol: f64) -> Result<CurveMinimum, HydroError> {
    let p = HydroParams::new(p.omega, p.lambda, p.setting)?;
    annular::check_rtol(rtol)?;
    let (u0, u1) = u_range(&p);
    let h = (u1 - u0) / (SCAN_POINTS - 1) as f64;
    let mut scan: Vec<ScanPoint> = Vec::with_capacity(SCAN_POINTS);
    for i in 0..SCAN_POINTS {
        let u = u0 + h * i as f64;
        let state = annular::solve_from_z_elastic(&p, z_of_u(u), state_rtol(rtol))?;
        let mp = mode_problem(&state)?;
        let lambda0 = if mp.mismatch(0.0, sign_tol(rtol))?.delta < 0.0 {
            None
        } else {
            Some(mp.ground_state(rtol, None)?.lambda)
        };
        scan.push(ScanPoint {
            u,
            f: state.f(),
            lambda0,
        });
    }
    if scan.iter().all(|c| c.lambda0.is_none()) {
        scan = lambda0_scan(&p, SCAN_POINTS, rtol)?
            .into_iter()
            .map(|c| ScanPoint {
                u: c.u,
                f: c.f,
                lambda0: Some(c.lambda0),
            })
            .collect();
    }
    let value = |c: &ScanPoint| c.lambda0.unwrap_or(f64::INFINITY);
    let i = (0..scan.len())
        .min_by(|&a, &b| value(&scan[a]).total_cmp(&value(&scan[b])))
        .expect("n ≥ 2");
    let m = scan[i];
    let m_lambda = value(&m);
    let edge = i == 0 || i == scan.len() - 1;
    if edge && m_lambda < 0.0 {
        // λ0 smallest at an end of the search range: the extremum is not
        // bracketed (k(f) would still grow beyond the searched f).
        return Err(HydroError::NoBracket {
            what: format!(
                "maximum of k(f) (λ0 smallest at the end z_Ω = {:e} of the search range)",
                z_of_u(m.u)
            ),
            lo: scan[scan.len() - 1].f,
            hi: scan[0].f,
        });
    }
    let start = curve_point(&p, m.u, rtol, Some(m_lambda))?;
    if edge {
        // Stable everywhere, least stable at an end: nothing to refine.
        return Ok(CurveMinimum { scan, best: start });
    }
    // λ0 varies by O(|λ0|) over one scan spacing h, so λ0'' ~ |λ0|/h² and
    // ½ λ0'' δu² ≤ 0.1 rtol |λ0| needs δu ≲ h √(0.1 rtol).
    let u_tol = h * (0.1 * rtol).sqrt();
    let mut best = start;
    let mut eval = |u: f64| -> Result<f64, HydroError> {
        let c = curve_point(&p, u, rtol, Some(best.lambda0))?;
        if c.lambda0 < best.lambda0 {
            best = c;
        }
        Ok(c.lambda0)
    };
    brent_localmin(
        &mut eval,
        scan[i - 1].u,
        scan[i + 1].u,
        start.u,
        start.lambda0,
        u_tol,
    )?;
    Ok(CurveMinimum { scan, best })
}

/// `k_max = max_f k(f)` of the fundamental radial mode and the f where it is
/// reached (`k = 0` if no mode is ever unstable).
///
/// A scan of 25 states equally spaced in `ln(z_Ω − Z*)` brackets the
/// minimum of `λ0`, refined by Brent's minimisation; `k_max` is accurate to
/// relative `rtol` (the f of the maximum only to about `√rtol`).
///
/// # Errors
/// [`HydroError::Invalid`] for bad parameters; [`HydroError::NoBracket`] if
/// `k(f)` is largest at an end of the search range; solver errors.
///
/// # References
/// The paper, Fig. 2 and its inset.
pub fn kmax(p: &HydroParams, rtol: f64) -> Result<KMax, HydroError> {
    let m = curve_minimum(p, rtol)?;
    Ok(kmax_of(&m))
}

fn kmax_of(m: &CurveMinimum) -> KMax {
    KMax {
        k: m.best.k().unwrap_or(0.0),
        f: m.best.f,
    }
}

/// `Δ(−k²)/∂Δ/∂λ` of the state at `u` (≈ `−k² − λ0`, sign exact: positive
/// where mode `k` is unstable).
fn instability_distance(
    p: &HydroParams,
    u: f64,
    k: f64,
    rtol: f64,
    ode_tol: f64,
) -> Result<f64, HydroError> {
    let state = annular::solve_from_z_elastic(p, z_of_u(u), state_rtol(rtol))?;
    Ok(mode_problem(&state)?.mismatch(-k * k, ode_tol)?.distance())
}

/// The instability interval of mode `k` from a refined curve minimum.
fn interval_of(
    p: &HydroParams,
    m: &CurveMinimum,
    k: f64,
    rtol: f64,
) -> Result<Option<(f64, f64)>, HydroError> {
    let target = -k * k;
    if m.best.lambda0 >= target {
        return Ok(None);
    }
    let scan = &m.scan;
    // Several separate unstable intervals are not one (f_min, f_max).
    let crossings = scan
        .windows(2)
        .filter(|w| w[0].stable_for(k) != w[1].stable_for(k))
        .count();
    if crossings > 2 {
        return Err(not_converged(
            &format!("instability interval of mode k = {k}"),
            rtol,
            format!("λ0(f) crosses −k² {crossings} times: the unstable set is not one interval"),
        ));
    }
    // Stable scan points on each side of the minimum.
    let left = scan
        .iter()
        .rev()
        .find(|c| c.u < m.best.u && c.stable_for(k));
    let right = scan.iter().find(|c| c.u > m.best.u && c.stable_for(k));
    let (Some(left), Some(right)) = (left, right) else {
        return Err(HydroError::NoBracket {
            what: format!(
                "border of the instability interval of mode k = {k} (unstable up to the end of the z_Ω search range)"
            ),
            lo: scan[scan.len() - 1].f,
            hi: scan[0].f,
        });
    };
    // δλ ≲ 0.1 rtol max(k², 1): the eigenvalue iteration's tolerance at the
    // minimum, rescaled from |λ0| to k².
    let ode_tol = (m.best.ode_tol * target.abs().max(LAMBDA_FLOOR)
        / m.best.lambda0.abs().max(LAMBDA_FLOOR))
    .clamp(MIN_ODE_TOL, MAX_ODE_TOL);
    let p = *p;
    let distance = |u: f64| instability_distance(&p, u, k, rtol, ode_tol);
    let inner = distance(m.best.u)?;
    let border = |outer: &ScanPoint| -> Result<f64, HydroError> {
        let what = format!("border of the instability interval of mode k = {k}");
        let d_outer = distance(outer.u)?;
        if !(d_outer < 0.0 && inner > 0.0) {
            return Err(HydroError::NoBracket {
                what: format!("{what} (signs not confirmed at full accuracy)"),
                lo: outer.f.min(m.best.f),
                hi: outer.f.max(m.best.f),
            });
        }
        let u = brent_known(
            &what,
            distance,
            outer.u,
            d_outer,
            m.best.u,
            inner,
            0.1 * rtol,
        )?;
        Ok(annular::solve_from_z_elastic(&p, z_of_u(u), state_rtol(rtol))?.f())
    };
    let f_dense = border(left)?; // small z_Ω: dense side, large f
    let f_dilute = border(right)?;
    Ok(Some((f_dilute.min(f_dense), f_dilute.max(f_dense))))
}

/// The interval `(f_min, f_max)` where mode `k` (any `k > 0`; the paper's
/// modes are integers) is unstable: the two roots of `k(f) = k`, bracketed
/// on the scan of `λ0` and refined by Brent's method; `None` if `k ≥ k_max`.
///
/// ```text
/// f_min < f < f_max  ⇔  λ0(f) < −k²
/// ```
/// The borders are accurate to about relative `rtol` (the state and the
/// eigenproblem are solved to `rtol/10`), except where the interval
/// degenerates (`k → k_max`).
///
/// # Errors
/// [`HydroError::Invalid`] for `k` not finite and positive or bad
/// parameters; [`HydroError::NoBracket`] if the state is unstable up to an
/// end of the search range; [`HydroError::NoConvergence`] if the unstable
/// set is not one interval; solver errors.
pub fn marginal_interval(
    p: &HydroParams,
    k: f64,
    rtol: f64,
) -> Result<Option<(f64, f64)>, HydroError> {
    InvalidParameter::check_gt("--k", k, 0.0, "k > 0 (finite)")?;
    let m = curve_minimum(p, rtol)?;
    interval_of(p, &m, k, rtol)
}

/// Marginal borders of one mode and the curve maximum, sharing one scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilityBorders {
    /// [`marginal_interval`] of the mode.
    pub interval: Option<(f64, f64)>,
    /// [`kmax`].
    pub kmax: KMax,
}

/// [`marginal_interval`] and [`kmax`] at once (one scan, one minimisation):
/// what `validate hydro borders` needs.
///
/// # Errors
/// As [`marginal_interval`].
pub fn stability_borders(
    p: &HydroParams,
    k: f64,
    rtol: f64,
) -> Result<StabilityBorders, HydroError> {
    InvalidParameter::check_gt("--k", k, 0.0, "k > 0 (finite)")?;
    let m = curve_minimum(p, rtol)?;
    Ok(StabilityBorders {
        interval: interval_of(p, &m, k, rtol)?,
        kmax: kmax_of(&m),
    })
}

// ===========================================================================
// Large-Λ scaling
// ===========================================================================

/// `k_max(Λ)` at fixed Ω fitted by `k_max = a + b Λ^½`, and the log-log slope.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingFit {
    /// `(Λ, k_max, f at the maximum)` per requested Λ, in input order.
    pub points: Vec<(f64, f64, f64)>,
    /// Intercept `a` of the least-squares line `k_max = a + b Λ^½`.
    pub a: f64,
    /// Slope `b`.
    pub b: f64,
    /// Least-squares slope of `ln k_max` against `ln Λ` over all points
    /// (→ ½ at large Λ).
    pub loglog_slope: f64,
    /// Local log-log slopes between consecutive points (sorted by Λ).
    pub local_slopes: Vec<f64>,
}

/// Least-squares line `y = a + b x`.
fn line_fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let b = sxy / sxx;
    (my - b * mx, b)
}

/// [`kmax`] at each `Λ` of `lambdas` and the fit `k_max = a + b Λ^½`
/// (paper, Fig. 2 inset: `k_max ∝ Λ^½` at large Λ).
///
/// # Errors
/// [`HydroError::Invalid`] for fewer than two distinct Λ, a Λ not finite
/// and positive, or bad Ω; [`HydroError::NoConvergence`] if some `k_max`
/// is 0 (no instability: no scaling to fit); errors of [`kmax`].
pub fn kmax_scaling(
    omega: f64,
    setting: WallSetting,
    lambdas: &[f64],
    rtol: f64,
) -> Result<ScalingFit, HydroError> {
    let mut sorted: Vec<f64> = lambdas.to_vec();
    for &l in &sorted {
        InvalidParameter::check_gt("--lambda", l, 0.0, "Λ > 0 (finite)")?;
    }
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    if sorted.len() < 2 {
        return Err(InvalidParameter::new(
            "lambdas",
            format!("{lambdas:?}"),
            "at least two distinct Λ > 0",
        )
        .into());
    }
    let mut points = Vec::with_capacity(lambdas.len());
    for &l in lambdas {
        let km = kmax(&HydroParams::new(omega, l, setting)?, rtol)?;
        if km.k <= 0.0 {
            return Err(not_converged(
                "k_max scaling",
                rtol,
                format!("no unstable mode at Λ = {l} (k_max = 0)"),
            ));
        }
        points.push((l, km.k, km.f));
    }
    let sq: Vec<f64> = points.iter().map(|p| p.0.sqrt()).collect();
    let ks: Vec<f64> = points.iter().map(|p| p.1).collect();
    let (a, b) = line_fit(&sq, &ks);
    let ll: Vec<f64> = points.iter().map(|p| p.0.ln()).collect();
    let lk: Vec<f64> = ks.iter().map(|k| k.ln()).collect();
    let (_, loglog_slope) = line_fit(&ll, &lk);
    let mut by_lambda = points.clone();
    by_lambda.sort_by(|x, y| x.0.total_cmp(&y.0));
    by_lambda.dedup_by(|x, y| x.0 == y.0);
    let local_slopes = by_lambda
        .windows(2)
        .map(|w| (w[1].1 / w[0].1).ln() / (w[1].0 / w[0].0).ln())
        .collect();
    Ok(ScalingFit {
        points,
        a,
        b,
        loglog_slope,
        local_slopes,
    })
}

// ===========================================================================
// Brent's localmin
// ===========================================================================

/// Minimise `g` on `[a, b]` from an interior point `x` with known `g(x)`,
/// to `|δx| ≲ tol` (golden section with parabolic steps; Brent 1973, ch. 5).
///
/// Written here because the crate's root finder (`roots`) has no minimiser
/// and our objective is fallible (`Result`); see `roots.rs` for the same
/// reasoning about crates.
fn brent_localmin<G>(
    g: &mut G,
    a: f64,
    b: f64,
    x: f64,
    gx: f64,
    tol: f64,
) -> Result<(f64, f64), HydroError>
where
    G: FnMut(f64) -> Result<f64, HydroError>,
{
    const GOLD: f64 = 0.381_966_011_250_105_1; // (3 − √5)/2
    let (mut a, mut b) = (a.min(b), a.max(b));
    let (mut x, mut w, mut v) = (x, x, x);
    let (mut fx, mut fw, mut fv) = (gx, gx, gx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let tol1 = f64::EPSILON.sqrt() * x.abs() * 1e-4 + tol / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            return Ok((x, fx));
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let r = e;
            e = d;
            if p.abs() < (0.5 * q * r).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = if x < m { tol1 } else { -tol1 };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { b - x } else { a - x };
            d = GOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = g(u)?;
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    Err(not_converged(
        "minimum of λ0 over the annular states",
        tol,
        "Brent's localmin did not converge in 200 steps".to_string(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Constant W: λ_n = W + ((n + ½)π/L)² exactly.
    #[test]
    fn constant_coefficient_eigenvalue_is_exact() {
        for &(w0, len) in &[(-50.0, 0.4), (3.0, 1.0), (-1e6, 0.405), (0.0, 2.0)] {
            let p = ModeProblem::new(|_x: f64| w0, len).unwrap();
            let gs = p.ground_state(1e-10, None).unwrap();
            let exact = w0 + (FRAC_PI_2 / len).powi(2);
            assert!(
                (gs.lambda - exact).abs() <= 1e-9 * exact.abs().max(1.0),
                "W={w0}, L={len}: {} vs {exact}",
                gs.lambda
            );
        }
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

    #[test]
    fn localmin_finds_a_parabola_minimum() {
        let mut g = |x: f64| -> Result<f64, HydroError> { Ok((x - 0.3).powi(2) + 2.0) };
        let (x, fx) = brent_localmin(&mut g, -1.0, 2.0, 0.0, 2.09, 1e-8).unwrap();
        assert!((x - 0.3).abs() < 1e-7 && (fx - 2.0).abs() < 1e-14);
    }

    #[test]
    fn line_fit_is_exact_on_a_line() {
        let (a, b) = line_fit(&[1.0, 2.0, 4.0], &[3.0, 5.0, 9.0]);
        assert!((a - 1.0).abs() < 1e-14 && (b - 2.0).abs() < 1e-14);
    }
}
