//! Errors of the harness.
use crate::InvalidParameter;

/// Why the harness failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HarnessError {
    /// An input outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
}

impl HarnessError {
    /// True when the error is the caller's input (exit code 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, HarnessError::Invalid(_))
    }
}
