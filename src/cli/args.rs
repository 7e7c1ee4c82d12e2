//! Flag sets shared by several subcommands, one per concept, each
//! converting into the validated library type.
use crate::hydro::{HydroError, HydroParams, WallSetting};

/// The hydrostatic problem (Ω, Λ, which wall drives): `--omega`,
/// `--lambda`, `--swapped`. Flattened into the hydrostatic subcommands.
#[derive(Debug, Clone, clap::Args)]
pub struct HydroStateArgs {
    /// Aspect ratio Ω = R_ext/R_int (> 1).
    #[arg(long, allow_negative_numbers = true)]
    pub omega: f64,
    /// Inelastic loss parameter Λ = (2π/3)(1 − μ)(R_int/d)² (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub lambda: f64,
    /// Swapped setting: thermal wall at r = Ω, elastic wall at r = 1.
    #[arg(long)]
    pub swapped: bool,
}

/// `--swapped` as a wall setting.
pub fn setting(swapped: bool) -> WallSetting {
    if swapped {
        WallSetting::Swapped
    } else {
        WallSetting::Main
    }
}

impl HydroStateArgs {
    /// The wall setting of `--swapped`.
    pub fn setting(&self) -> WallSetting {
        setting(self.swapped)
    }
}

impl TryFrom<&HydroStateArgs> for HydroParams {
    type Error = HydroError;
    fn try_from(a: &HydroStateArgs) -> Result<Self, HydroError> {
        HydroParams::new(a.omega, a.lambda, a.setting())
    }
}
