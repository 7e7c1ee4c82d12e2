//! Test-only perturbations, used to prove that the regression gate bites.
//!
//! `validate report --test-perturb NAME` (a hidden flag) puts one of these
//! into the [`crate::harness::SceneContext`]; each scene passes it into the
//! configurations it builds ([`crate::hydro::HydroParams::with_perturbation`],
//! [`crate::md::MdConfig::with_perturbation`]), and the physics code reads
//! it from there at the one place each perturbation acts. It is data, not
//! process state: with [`Perturbation::None`] (the default) results are
//! unaffected, and the report states it when one is active.

/// A deliberate, documented change of one physics rule.
#[derive(
    Debug,
    Clone,
    Copy,
    Default,
    PartialEq,
    Eq,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Perturbation {
    /// No perturbation (the default).
    #[default]
    None,
    /// The 7/16 coefficient of the Carnahan–Starling/Henderson factor G̃(ν)
    /// is multiplied by (1 + 1e-3) in `hydro::constitutive`.
    ConstitutiveG,
    /// The disk–disk restitution used by the MD collision rule is
    /// μ − 0.02 instead of μ.
    Restitution,
}

impl Perturbation {
    /// True for [`Perturbation::None`].
    pub fn is_none(&self) -> bool {
        *self == Perturbation::None
    }

    /// The coefficient c of G̃(ν) = ν(1 − cν)/(1 − ν)²: 7/16, or
    /// 7/16 · (1 + 1e-3) under [`Perturbation::ConstitutiveG`]. Read by
    /// [`crate::hydro::constitutive::Henderson::new`] only.
    pub fn cs_coefficient(self) -> f64 {
        let c = 7.0 / 16.0;
        match self {
            Perturbation::ConstitutiveG => c * (1.0 + 1e-3),
            _ => c,
        }
    }
}
