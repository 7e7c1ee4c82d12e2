//! The one integration-test binary; one module per area.
mod architecture;
mod extxyz;
mod findings;
mod fuzz;
mod growth;
mod harness;
mod hydro;
mod hydro2d;
mod hydro_limit;
mod issue13;
mod issue13_props;
mod issue25;
mod md_cli;
mod md_engine;
mod md_observables;
mod stability;
mod sweep;
