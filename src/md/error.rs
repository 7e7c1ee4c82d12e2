//! Errors of the MD layer.
use crate::InvalidParameter;

/// Why a MD run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MdError {
    /// An input outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
}

impl MdError {
    /// True when the error is the caller's input (exit code 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, MdError::Invalid(_))
    }
}
