//! The hydrostatic binodal line over Ω with its grid-convergence study, branch diagrams of both wall settings (issue 6).
use crate::harness::Scene;

/// The scenes of this file.
pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    Vec::new()
}
