//! Event-driven molecular dynamics of inelastic hard disks (paper Section III).
mod error;
pub mod observables;

pub use error::MdError;
