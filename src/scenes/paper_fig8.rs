//! The Ω–f phase diagram (paper Fig. 8): an MD sweep classified by the P_1 maximum, with the hydrostatic marginal, spinodal and binodal lines (issues 5 and 6).
use crate::harness::Scene;

/// The scenes of this file.
pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    Vec::new()
}
