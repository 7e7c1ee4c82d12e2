//! The tolerance policy: every named closeness criterion of the crate.
//!
//! In the spirit of `statrs::prec`, each kind of closeness has one named
//! constant and a note on when it applies. A check that needs a tolerance
//! not listed here must add it here, with its reason, rather than write a
//! bare number at the call site.
//!
//! Kinds:
//! * **Round-off** (`ROUNDOFF_*`): pure arithmetic identities that hold
//!   exactly in real numbers (e.g. `1 + 2G = Henderson`). Measured in
//!   relative terms, a small multiple of `f64::EPSILON` per operation.
//! * **Solver** (`SOLVER_*`): outputs of an adaptive ODE integrator or a
//!   root finder run at relative tolerance `rtol`. A deterministic output is
//!   compared with a reference of the same code at `SOLVER_SAFETY * rtol`
//!   relative (global error of an error-controlled integrator is a modest
//!   multiple of the local tolerance).
//! * **Statistical** (`SIGMA_*`): stochastic MD results, compared in units of
//!   the combined standard error `sqrt(e1² + e2²)` from block averages.

/// Relative closeness for identities evaluated in a few dozen flops.
pub const ROUNDOFF_REL: f64 = 64.0 * f64::EPSILON;

/// Default relative tolerance of the hydrostatic solvers.
pub const SOLVER_RTOL_DEFAULT: f64 = 1e-10;

/// A deterministic solver output at tolerance `rtol` is trusted to
/// `SOLVER_SAFETY * rtol` relative: an error-controlled integrator's global
/// error is a modest multiple of its local tolerance; the work-precision
/// study (golden/hydro_work_precision.csv) measures the actual factor.
pub const SOLVER_SAFETY: f64 = 100.0;

/// Relative tolerance for comparing a deterministic solver output at `rtol`.
pub fn solver_rel(rtol: f64) -> f64 {
    SOLVER_SAFETY * rtol
}

/// Stochastic checks pass within this many combined standard errors.
///
/// 3σ: for a Gaussian estimator a single correct check fails with
/// probability 0.27 %; the suites are seeded, so a given seed either passes
/// or fails reproducibly.
pub const SIGMA_PASS: f64 = 3.0;

/// A seeded MD statistic regresses from its golden value beyond this many
/// combined standard errors (golden and new run are independent estimates
/// only when the seed changes; with the same seed they agree exactly unless
/// the code changed).
pub const SIGMA_REGRESSION: f64 = 4.0;

/// Significance level of distribution tests (Kolmogorov–Smirnov, χ²).
pub const SIGNIFICANCE: f64 = 1e-3;

/// A declared finding (golden/findings.toml) with a standard error is
/// pinned within this many combined standard errors of its blessed value
/// √(e_m² + e_pin²): the same reasoning as [`SIGMA_REGRESSION`] (with the
/// same seed and code the value is reproduced exactly; 4σ admits
/// reorderings of floating-point sums, never a physics change of a few σ).
pub const FINDING_PIN_SIGMA: f64 = SIGMA_REGRESSION;

/// A declared finding reported without a standard error by a seeded MD
/// scene (an L2 deviation in σ, a p-value, a margin) is pinned to this
/// relative closeness. With the same seed and code it is reproduced bit
/// for bit; any change of the trajectory moves it by a statistical amount
/// ≫ 1e-9, which must be looked at and re-pinned by `validate bless
/// --findings`, exactly as a changed event hash is.
pub const FINDING_PIN_SEEDED_REL: f64 = 1e-9;

/// Relative closeness of two floats, `|a - b| <= rel * max(|a|, |b|)`.
pub fn close_rel(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

/// Deviation of `a ± ea` from `b ± eb` in combined standard errors.
pub fn sigma_deviation(a: f64, ea: f64, b: f64, eb: f64) -> f64 {
    (a - b).abs() / (ea * ea + eb * eb).sqrt()
}

/// MD audit: largest tolerated overlap of two disks (or of a disk and a
/// wall), in disk diameters. Positions carry round-off of a few ULP of the
/// largest coordinate (|x| ≲ 200 d → ~1e-13); a genuinely missed collision
/// grows an overlap of order v·Δt ≫ 1e-9 before the next check.
pub const AUDIT_OVERLAP: f64 = 1e-9;

/// MD audit: relative closure of the energy ledger
/// KE(t) − KE(0) − (injected − dissipated), relative to the sum of the
/// magnitudes involved. Round-off per event is ~1e-16 relative and
/// accumulates like a random walk, so 1e-9 holds for ≫ 1e7 events.
pub const ENERGY_LEDGER_REL: f64 = 1e-9;

// --- MD and support floors (issue 24) ---

/// Solver accuracy (relative) of every hydrostatic figure that `sweep`
/// draws (Figs. 2, 3, 4, 9): far below a line width on the plots.
pub const FIGURE_RTOL: f64 = 1e-6;

/// Solver accuracy (relative) of the hydrostatic borders overlaid on the
/// MD phase diagram and checked by the hydro_borders scenes: far below
/// the plot's resolution and below every border bound they enter.
pub const BORDER_RTOL: f64 = 1e-6;

// --- scenes (issue 24 item 8) ---

/// Closed forms (Henderson, Padé, constitutive identities) compared with
/// each other: round-off only, a few hundred flops at ~1e-16 each.
pub const CLOSED_FORM_RTOL: f64 = 1e-13;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_rel_is_symmetric_and_strict() {
        assert!(close_rel(1.0, 1.0 + 1e-12, 1e-11));
        assert!(!close_rel(1.0, 1.0 + 1e-10, 1e-11));
        assert_eq!(close_rel(2.0, 3.0, 0.4), close_rel(3.0, 2.0, 0.4));
    }

    #[test]
    fn sigma_deviation_combines_in_quadrature() {
        assert!((sigma_deviation(5.0, 3.0, 0.0, 4.0) - 1.0).abs() < 1e-15);
    }
}
