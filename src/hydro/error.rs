//! Errors of the hydrostatic layer.
use crate::InvalidParameter;

/// Why a hydrostatic computation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HydroError {
    /// An input outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
}

impl HydroError {
    /// True when the error is the caller's input (exit code 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, HydroError::Invalid(_))
    }
}
