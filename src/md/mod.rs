//! Event-driven molecular dynamics of inelastic hard disks (paper Section III).
//!
//! | module | what lives there |
//! |---|---|
//! | [`config`] | run configuration, density variables, validation |
//! | [`geometry`] | pure collision times (disk–disk, circular walls, cells) |
//! | `grid` | the cell grid's cost model: cell side from the local density and speeds |
//! | `kernel` | the neighbour scan's two-lane pair-time kernel |
//! | `disk` | the 64-byte per-disk record the kernel and the collision rule read |
//! | `state` | the particle state and the exact collision execution shared by engine and oracle |
//! | [`collide`] | collision rules (disks, walls, thermal re-emission) |
//! | [`engine`] | the cell-list event-driven engine (cells, prediction, calendar, audit) |
//! | [`init`] | initial state: RSA, melted lattice, Maxwellian velocities; the radial start's draw |
//! | [`start`] | which initial state: uniform (paper) or drawn from a radial profile |
//! | [`checkpoint`] | bitwise checkpoint / restart |
//! | `oracle` | slow all-pairs oracle scheduler (checks the fast engine) |
//! | `bench` | speed benchmark |
//! | [`fmath`] | ln, exp, sin, cos, hypot from one libm on every platform |

// Every transcendental function through `fmath` (clippy.toml lists the
// forbidden platform-libm methods): one event sequence on every platform.
#![deny(clippy::disallowed_methods)]
pub mod bench;
pub mod checkpoint;
pub mod collide;
pub mod config;
mod disk;
pub mod engine;
mod error;
pub mod fmath;
pub mod geometry;
mod grid;
pub mod init;
mod kernel;
pub mod observables;
pub mod oracle;
pub mod sample;
pub mod start;
mod state;

pub use checkpoint::Checkpoint;
pub use config::{Domain, MdConfig, RadialGrid, WallKind};
pub use engine::{Engine, RunSummary, SampleSchedule, Stop};
pub use error::MdError;
pub use start::{RadialStart, Start};
