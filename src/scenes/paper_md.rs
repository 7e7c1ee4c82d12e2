//! The paper's MD figures and table: Figs. 1 (MD side), 5, 6, 7, 10, Table I and the swapped-setting MD case (issue 5).
use crate::harness::Scene;

/// The scenes of this file.
pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    Vec::new()
}
