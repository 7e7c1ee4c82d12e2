//! The parameters of the hydrostatic problem besides the density: the
//! aspect ratio Ω, the inelasticity Λ and which wall is thermal.
use super::HydroError;
use crate::InvalidParameter;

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
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HydroParams {
    /// Aspect ratio Ω = R_ext/R_int > 1.
    pub omega: f64,
    /// Inelastic loss parameter Λ = (2π/3)(1 − μ)(R_int/d)² > 0.
    pub lambda: f64,
    /// Which wall drives.
    pub setting: WallSetting,
}

impl HydroParams {
    /// Validated parameters.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] unless Ω > 1 and Λ > 0, both finite.
    pub fn new(omega: f64, lambda: f64, setting: WallSetting) -> Result<Self, HydroError> {
        InvalidParameter::check_gt("--omega", omega, 1.0, "Ω > 1 (finite)")?;
        InvalidParameter::check_gt("--lambda", lambda, 0.0, "Λ > 0 (finite)")?;
        Ok(Self {
            omega,
            lambda,
            setting,
        })
    }
}
