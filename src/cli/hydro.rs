//! `validate hydro ...` (owned by the hydrostatics work; placeholder until it lands).
use crate::Error;

/// Arguments of `validate hydro`.
#[derive(Debug, clap::Args)]
pub struct HydroArgs {}

/// Run `validate hydro`.
pub fn run(_a: HydroArgs) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("hydro", "", "not yet implemented").into())
}

/// `validate bench hydro`: writes `bench-hydro.json` into `out_dir` if given.
pub fn bench(_out_dir: Option<&std::path::Path>) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("bench hydro", "", "not yet implemented").into())
}
