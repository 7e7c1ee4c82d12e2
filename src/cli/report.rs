//! `validate report`, `validate scenes`, `validate bless` (owned by the harness work; placeholder until it lands).
use crate::Error;

/// Arguments of `validate report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {}
/// Arguments of `validate scenes`.
#[derive(Debug, clap::Args)]
pub struct ScenesArgs {}
/// Arguments of `validate bless`.
#[derive(Debug, clap::Args)]
pub struct BlessArgs {}

/// Run `validate report`.
pub fn run_report(_a: ReportArgs) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("report", "", "not yet implemented").into())
}
/// Run `validate scenes`.
pub fn run_scenes(_a: ScenesArgs) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("scenes", "", "not yet implemented").into())
}
/// Run `validate bless`.
pub fn run_bless(_a: BlessArgs) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("bless", "", "not yet implemented").into())
}
