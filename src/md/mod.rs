//! Event-driven molecular dynamics of inelastic hard disks (paper Section III).
mod error;
pub mod observables;
pub mod sample;

pub use error::MdError;
