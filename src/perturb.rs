//! Test-only perturbations, used to prove that the regression gate bites.
//!
//! `validate report --test-perturb NAME` (a hidden flag) switches one of
//! these on for the whole process before any scene runs; the physics code
//! reads [`active`] at the one place each perturbation acts. With no flag
//! the state is [`Perturbation::None`] and results are unaffected.
//! Never set in production runs; the report states it when one is active.
use std::sync::atomic::{AtomicU8, Ordering};

/// A deliberate, documented change of one physics rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Perturbation {
    /// No perturbation (the default).
    None,
    /// The 7/16 coefficient of the Carnahan–Starling/Henderson factor G̃(ν)
    /// is multiplied by (1 + 1e-3) in `hydro::constitutive`.
    ConstitutiveG,
    /// The disk–disk restitution used by the MD collision rule is
    /// μ − 0.02 instead of μ.
    Restitution,
}

static ACTIVE: AtomicU8 = AtomicU8::new(0);

/// Switch a perturbation on (or off with `Perturbation::None`) for this process.
pub fn set(p: Perturbation) {
    let v = match p {
        Perturbation::None => 0,
        Perturbation::ConstitutiveG => 1,
        Perturbation::Restitution => 2,
    };
    ACTIVE.store(v, Ordering::SeqCst);
}

/// The active perturbation.
pub fn active() -> Perturbation {
    match ACTIVE.load(Ordering::Relaxed) {
        1 => Perturbation::ConstitutiveG,
        2 => Perturbation::Restitution,
        _ => Perturbation::None,
    }
}
