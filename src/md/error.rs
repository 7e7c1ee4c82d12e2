//! Errors of the MD layer.
use crate::InvalidParameter;

/// Why a MD run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MdError {
    /// An input outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// The initial state could not be built (too dense to place N disks).
    #[error("cannot place {n} disks (covered fraction ν = {nu:.4}): {why}")]
    Placement {
        /// Number of disks requested.
        n: usize,
        /// Covered area fraction.
        nu: f64,
        /// What failed.
        why: String,
    },
    /// A checkpoint that cannot be read or does not match the configuration.
    #[error("bad checkpoint: {0}")]
    Checkpoint(String),
    /// Audit mode found a violated invariant (overlap, energy ledger).
    #[error("audit failed at event {event}: {what}")]
    Audit {
        /// Event count when the violation was found.
        event: u64,
        /// The violated invariant, with numbers.
        what: String,
    },
}

impl MdError {
    /// True when the error is the caller's input (exit code 2): a bad
    /// parameter, an unplaceable N, or a corrupt/mismatched checkpoint.
    pub fn is_invalid_input(&self) -> bool {
        matches!(
            self,
            MdError::Invalid(_) | MdError::Placement { .. } | MdError::Checkpoint(_)
        )
    }

    /// The offending input, when the error is one.
    pub fn invalid_parameter(&self) -> Option<&InvalidParameter> {
        match self {
            MdError::Invalid(p) => Some(p),
            _ => None,
        }
    }
}
