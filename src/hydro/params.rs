//! The parameters of the hydrostatic problem besides the density: the
//! aspect ratio Ω, the inelasticity Λ, which wall is thermal, and the
//! loss group β_w of an inelastic non-thermal wall ([`super::wall`]).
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
    /// β_w of the non-thermal wall ([`super::wall`]); 0: elastic.
    #[serde(default, skip_serializing_if = "is_zero")]
    wall_loss: f64,
    #[serde(skip_serializing_if = "Perturbation::is_none")]
    perturbation: Perturbation,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The unchecked serialised form of [`HydroParams`].
#[derive(serde::Deserialize)]
struct HydroParamsRaw {
    omega: f64,
    lambda: f64,
    setting: WallSetting,
    #[serde(default)]
    wall_loss: f64,
    #[serde(default)]
    perturbation: Perturbation,
}

impl TryFrom<HydroParamsRaw> for HydroParams {
    type Error = HydroError;
    fn try_from(r: HydroParamsRaw) -> Result<Self, HydroError> {
        Self::new(r.omega, r.lambda, r.setting)?
            .with_wall_loss(r.wall_loss)
            .map(|p| p.with_perturbation(r.perturbation))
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
            wall_loss: 0.0,
            perturbation: Perturbation::None,
        })
    }

    /// The same parameters with an inelastic non-thermal wall of loss
    /// group `beta` = β_w = (1 − μ_w²) R/(2√2 d) ([`super::wall::loss_group`]);
    /// 0 is the elastic wall (the paper).
    ///
    /// # Errors
    /// [`HydroError::Invalid`] naming μ_w unless β_w ≥ 0 and finite.
    pub fn with_wall_loss(mut self, beta: f64) -> Result<Self, HydroError> {
        if !(beta.is_finite() && beta >= 0.0) {
            return Err(InvalidParameter::new(
                crate::Param::MuWall,
                format!("β_w = {beta}"),
                "β_w = (1 − μ_w²) R/(2√2 d) ≥ 0 (finite), i.e. 0 < μ_w ≤ 1",
            )
            .into());
        }
        self.wall_loss = beta;
        Ok(self)
    }

    /// The same parameters at another Λ (everything else kept).
    ///
    /// # Errors
    /// [`HydroError::Invalid`] unless Λ > 0 and finite.
    pub fn with_lambda(self, lambda: f64) -> Result<Self, HydroError> {
        InvalidParameter::check_gt(crate::Param::Lambda, lambda, 0.0, "Λ > 0 (finite)")?;
        Ok(Self { lambda, ..self })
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

    /// The loss group β_w of the non-thermal wall (0: elastic).
    pub fn wall_loss(&self) -> f64 {
        self.wall_loss
    }

    /// True for the paper's elastic non-thermal wall (β_w = 0).
    pub fn has_elastic_wall(&self) -> bool {
        self.wall_loss == 0.0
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
