//! The validation harness: scenes, checks, verdicts, golden data, report.
mod error;

pub use error::HarnessError;
