//! The crate-level error: what the binary sees, and its exit code.
//!
//! Exit-code contract of `validate` (see README):
//! * 0 — success, every check passed;
//! * 1 — a check failed, regressed or errored (with `--gate`), or a
//!   computation could not be done to the requested accuracy;
//! * 2 — bad input (an [`InvalidParameter`] or a usage error).
use crate::InvalidParameter;

/// Crate-level error: what the binary sees.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input (exit code 2).
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// Granular hydrostatics.
    #[error(transparent)]
    Hydro(#[from] crate::hydro::HydroError),
    /// Event-driven MD.
    #[error(transparent)]
    Md(#[from] crate::md::MdError),
    /// Validation harness.
    #[error(transparent)]
    Harness(#[from] crate::harness::HarnessError),
    /// An MD run with observables (input errors exit 2).
    #[error(transparent)]
    Run(#[from] crate::md::observables::RunError),
    /// An MD-against-hydrostatics comparison.
    #[error(transparent)]
    Compare(#[from] crate::compare::CompareError),
    /// A sweep, merge or figure.
    #[error(transparent)]
    Sweep(#[from] crate::sweep::SweepError),
    /// File-system or other I/O.
    #[error("i/o error on {path}: {source}")]
    Io {
        /// The file involved.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    /// The process exit code for this error: 2 for bad input, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Invalid(_) => 2,
            Error::Hydro(e) if e.is_invalid_input() => 2,
            Error::Md(e) if e.is_invalid_input() => 2,
            Error::Harness(e) if e.is_invalid_input() => 2,
            Error::Run(e) if e.is_invalid_input() => 2,
            Error::Sweep(e) if e.is_invalid_input() => 2,
            Error::Compare(e) if e.is_invalid_input() => 2,
            _ => 1,
        }
    }

    /// The offending input, when the error is one.
    pub fn invalid_parameter(&self) -> Option<&InvalidParameter> {
        match self {
            Error::Invalid(p) => Some(p),
            Error::Hydro(e) => e.invalid_parameter(),
            Error::Md(e) => e.invalid_parameter(),
            Error::Harness(e) => e.invalid_parameter(),
            Error::Run(e) => e.invalid_parameter(),
            Error::Sweep(e) => e.invalid_parameter(),
            Error::Compare(e) => e.invalid_parameter(),
            Error::Io { .. } => None,
        }
    }

    /// The message for the user: as `Display`, with the offending
    /// parameter called by its command-line flag ([`super::flags`]) and
    /// long plain decimals (the 301 digits of `1e300`) in exponent form.
    pub fn render(&self) -> String {
        let text = crate::error::compact_numbers_in(&self.to_string());
        match self.invalid_parameter() {
            Some(p) => super::flags::with_flag(&text, p),
            None => text,
        }
    }
}
