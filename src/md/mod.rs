//! Event-driven molecular dynamics of inelastic hard disks (paper Section III).
//!
//! | module | what lives there |
//! |---|---|
//! | [`config`] | run configuration, density variables, validation |
//! | [`geometry`] | pure collision times (disk–disk, circular walls, cells) |
//! | [`collide`] | collision rules (disks, walls, thermal re-emission) |
//! | [`engine`] | the cell-list event-driven engine, checkpoints, audit |
//! | [`reference`] | slow all-pairs oracle scheduler |
//! | [`bench`] | speed benchmark |
pub mod config;
mod error;
pub mod observables;
pub mod sample;

pub use config::{Domain, MdConfig, RadialGrid, WallKind};
pub use error::MdError;
