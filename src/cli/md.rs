//! `validate md ...` (owned by the mdstatics work; placeholder until it lands).
use crate::Error;

/// Arguments of `validate md`.
#[derive(Debug, clap::Args)]
pub struct MdArgs {}

/// Run `validate md`.
pub fn run(_a: MdArgs) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("md", "", "not yet implemented").into())
}

/// `validate bench md`: writes `bench-md.json` into `out_dir` if given.
pub fn bench(_out_dir: Option<&std::path::Path>) -> Result<u8, Error> {
    Err(crate::InvalidParameter::new("bench md", "", "not yet implemented").into())
}
