//! The paper's hydrostatic figures (2, 3, 4, 9) as SVG + CSV.
use super::SweepError;
use std::path::Path;

/// Write every figure into `dir`; returns a summary.
///
/// # Errors
/// Hydrostatic, plot and i/o errors.
pub fn write_all(dir: &Path) -> Result<String, SweepError> {
    Err(crate::InvalidParameter::new("--figures", dir.display(), "not yet implemented").into())
}
