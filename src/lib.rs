//! # granular-annulus
//!
//! A reproducible validation and regression suite for a driven granular gas
//! of inelastic hard disks in a two-dimensional annulus, after
//! M. Díez-Minguito and B. Meerson, "Phase separation of a driven granular
//! gas in annular geometry" (the paper; `shared/paper/annular-granular-gas.tex`).
//!
//! | module | what lives there |
//! |---|---|
//! | [`hydro`] | granular hydrostatics: parameters, constitutive relations, annular state, pressure, spinodal, the Sturm–Liouville solver, marginal stability, critical point, growth rates of the linearised hydrodynamics |
//! | [`hydro2d`] | 2-D steady states of the density equation, branches, the hydrostatic binodal |
//! | [`sweep`] | parameter sweeps: shards, resume, merge |
//! | [`plot`] | SVG figures: palette, markers, dashes, log axes, legends outside the data; disk pictures; 2-D fields |
//! | [`table`] | the one CSV dialect (ASCII names with units, provenance in a `NAME.csv.json` sidecar) |
//! | [`md`] | event-driven MD of inelastic hard disks in an annulus (and a periodic box): engine, oracle, observables and the run driver |
//! | [`units`] | units, n_c, Λ and f of an MD annulus, the centre-accessible MD → hydrostatics mapping, rates with SI prefixes |
//! | [`paper`] | the paper's parameters μ = 0.92, R_int = 22, Λ |
//! | [`stats`] | block averaging, standard errors, effective sample counts, least-squares line, two-state (switching) series |
//! | [`reference`](mod@reference) | literature references: hard-disk equations of state, virial series |
//! | [`harness`] | the Scene trait (meta + run), checks, verdicts, golden data, the markdown report |
//! | [`scenes`] | the registry of named validation scenes |
//! | [`compare`] | MD against hydrostatics: one run's profiles against each model's state, the R_int → ∞ extrapolation, the table |
//! | [`cli`] | the `validate` command line: arguments -> validated settings -> library call |
//! | [`error`] | the ground floor of the errors: [`Param`] and [`InvalidParameter`] |
//! | [`tol`] | the named tolerance policy |
//! | [`io`] | the one writer of output files |
//! | [`perturb`] | test-only physics perturbations that prove the gate bites |
//! | [`rng`] | seed -> named ChaCha streams |
//!
//! Units throughout: disk diameter d = 1, mass m = 1, wall temperature
//! T_0 = 1; time unit d (m/T_0)^½. Hydrostatic lengths are in units of
//! R_int (so the annulus is 1 ≤ r ≤ Ω). `f` is the paper's mean density over
//! close packing, `nu` the covered area fraction ν = (π/(2√3)) f.
#![warn(missing_docs)]
// clippy.toml forbids the platform-libm f64 methods; only md/ denies them
// (md/mod.rs), the rest of the crate may use them.
#![allow(clippy::disallowed_methods)]

pub mod cli;
pub mod compare;
pub mod error;
pub mod harness;
pub mod hydro;
pub mod hydro2d;
pub mod io;
pub mod md;
pub mod paper;
pub mod perturb;
pub mod plot;
pub mod reference;
pub mod rng;
pub mod scenes;
pub mod stats;
pub mod sweep;
pub mod table;
pub mod tol;
pub mod units;

pub use cli::Error;
pub use error::{InvalidParameter, Param};
