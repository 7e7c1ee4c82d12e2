//! `validate sweep`, `validate merge` (issue 5; placeholder until it lands).
use crate::Error;

/// Arguments of `validate sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {}
/// Arguments of `validate merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {}

/// Run `validate sweep`.
pub fn run_sweep(_a: SweepArgs) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("sweep", "", "not yet implemented").into())
}
/// Run `validate merge`.
pub fn run_merge(_a: MergeArgs) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("merge", "", "not yet implemented").into())
}
