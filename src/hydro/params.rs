//! The parameters of the hydrostatic problem besides the density: the
//! aspect ratio Ω, the inelasticity Λ and which wall is thermal.
use super::HydroError;
use crate::InvalidParameter;
use crate::perturb::Perturbation;

/// Which wall is driving (thermal) and which is elastic. The one setting
/// type of the crate: hydrostatics, MD scenes, sweeps and the CLI use it
/// (serialised `"main"` / `"swapped"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallSetting {
    /// Paper's main setting: thermal wall at r = 1, elastic wall at r = Ω.
    Main,
    /// Section IV: thermal wall at r = Ω, elastic wall at r = 1.
    Swapped,
}

impl WallSetting {
    /// Radius of the elastic wall.
    pub fn elastic_r(self, omega: f64) -> f64 {
        match self {
            WallSetting::Main => omega,
            WallSetting::Swapped => 1.0,
        }
    }
    /// Radius of the thermal wall.
    pub fn thermal_r(self, omega: f64) -> f64 {
        match self {
            WallSetting::Main => 1.0,
            WallSetting::Swapped => omega,
        }
    }
    /// `"main"` or `"swapped"`.
    pub fn name(self) -> &'static str {
        match self {
            WallSetting::Main => "main",
            WallSetting::Swapped => "swapped",
        }
    }
}

/// The dimensionless parameters of the hydrostatic problem (besides f).
///
/// The fields are private: a value exists only through [`HydroParams::new`]
/// (or deserialisation, which goes through it), so every `HydroParams` is
/// valid and the solvers that take one never check it again.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "HydroParamsRaw")]
pub struct HydroParams {
    omega: f64,
    lambda: f64,
    setting: WallSetting,
    #[serde(skip_serializing_if = "Perturbation::is_none")]
    perturbation: Perturbation,
}

/// The unchecked serialised form of [`HydroParams`].
#[derive(serde::Deserialize)]
struct HydroParamsRaw {
    omega: f64,
    lambda: f64,
    setting: WallSetting,
    #[serde(default)]
    perturbation: Perturbation,
}

impl TryFrom<HydroParamsRaw> for HydroParams {
    type Error = HydroError;
    fn try_from(r: HydroParamsRaw) -> Result<Self, HydroError> {
        Ok(Self::new(r.omega, r.lambda, r.setting)?.with_perturbation(r.perturbation))
    }
}

impl HydroParams {
    /// Validated parameters.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] unless Ω > 1 and Λ > 0, both finite.
    pub fn new(omega: f64, lambda: f64, setting: WallSetting) -> Result<Self, HydroError> {
        InvalidParameter::check_gt(crate::Param::Omega, omega, 1.0, "Ω > 1 (finite)")?;
        InvalidParameter::check_gt(crate::Param::Lambda, lambda, 0.0, "Λ > 0 (finite)")?;
        #[cfg(test)]
        crate::error::validation_count::count(crate::error::validation_count::Kind::Hydro);
        Ok(Self {
            omega,
            lambda,
            setting,
            perturbation: Perturbation::None,
        })
    }

    /// The same parameters under a test-only physics perturbation
    /// ([`Perturbation::ConstitutiveG`] acts on the closure's G̃).
    pub fn with_perturbation(mut self, perturbation: Perturbation) -> Self {
        self.perturbation = perturbation;
        self
    }

    /// The test-only perturbation ([`Perturbation::None`] in every real run).
    pub fn perturbation(&self) -> Perturbation {
        self.perturbation
    }

    /// Aspect ratio Ω = R_ext/R_int > 1.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Inelastic loss parameter Λ = (2π/3)(1 − μ)(R_int/d)² > 0.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// Which wall drives.
    pub fn setting(&self) -> WallSetting {
        self.setting
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn deserialising_invalid_params_is_refused() {
        let p = HydroParams::new(4.0, 81.0, WallSetting::Main).unwrap();
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(text, r#"{"omega":4.0,"lambda":81.0,"setting":"main"}"#);
        assert_eq!(serde_json::from_str::<HydroParams>(&text).unwrap(), p);
        for bad in [
            r#"{"omega":1.0,"lambda":81.0,"setting":"main"}"#,
            r#"{"omega":4.0,"lambda":-1.0,"setting":"main"}"#,
        ] {
            assert!(serde_json::from_str::<HydroParams>(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_borders_of_one_command_validate_the_parameters_once() {
        // What `validate hydro borders` computes: the spinodal, the k = 1
        // marginal interval and k_max, from one validated HydroParams.
        let before =
            crate::error::validation_count::get(crate::error::validation_count::Kind::Hydro);
        let p = HydroParams::new(5.0, crate::paper::LAMBDA, WallSetting::Main).unwrap();
        let s = crate::hydro::spinodal::spinodal(&p, 1e-8);
        let m = crate::hydro::stability::stability_borders(&p, 1.0, 1e-8);
        assert!(s.is_ok() && m.is_ok());
        assert_eq!(
            crate::error::validation_count::get(crate::error::validation_count::Kind::Hydro)
                - before,
            1
        );
    }
}
