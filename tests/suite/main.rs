//! The one integration-test binary; one module per area.
// clippy.toml's platform-libm ban is for the library's md/ only.
#![allow(clippy::disallowed_methods)]
mod architecture;
mod cli_conventions;
mod extxyz;
mod findings;
mod fuzz;
mod growth;
mod harness;
mod hydro;
mod hydro2d;
mod hydro_limit;
mod inelastic_wall;
mod issue13;
mod issue13_props;
mod issue25;
mod issue26;
mod md_cli;
mod md_engine;
mod md_observables;
mod quench;
mod stability;
mod sweep;
