//! The `validate` command line.
//!
//! Each subcommand group lives in its own file and owns its clap `Args`
//! type and its `run` function: [`hydro`] (with [`hydro2d`] for the 2-D
//! branch, binodal and field commands), [`md`], [`compare_hydro`], [`sweep`], [`report`] (report,
//! scenes, bless). `main` is thin (`src/bin/validate.rs`).
use clap::{Parser, Subcommand, ValueEnum};

pub mod compare_hydro;
pub mod growth;
pub mod hydro;
pub mod hydro2d;
pub mod md;
pub mod report;
pub mod sweep;

/// Top-level arguments.
#[derive(Debug, Parser)]
#[command(
    name = "validate",
    version,
    about = "Validation and regression suite for a driven granular gas in an annulus"
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Granular hydrostatics: annular state, borders, critical point, curves.
    Hydro(hydro::HydroArgs),
    /// Event-driven MD runs.
    Md(md::MdArgs),
    /// Run a validation suite and write its markdown verdict.
    Report(report::ReportArgs),
    /// List the validation scenes with description, suite and expected cost.
    Scenes(report::ScenesArgs),
    /// Regenerate golden data (the only writer of golden/).
    Bless(report::BlessArgs),
    /// Benchmarks (speed targets stated as ratios measured in the same run).
    Bench(BenchArgs),
    /// Run a parameter sweep described by a TOML/JSON spec (optionally one shard of it).
    Sweep(sweep::SweepArgs),
    /// Merge shard result files into the single-machine output, byte for byte.
    Merge(sweep::MergeArgs),
}

/// `validate bench TARGET`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Which engine to benchmark.
    #[arg(value_enum, default_value = "all")]
    pub target: BenchTarget,
    /// Also write the results as JSON into this folder
    /// (`bench-hydro.json`, `bench-md.json`).
    #[arg(long)]
    pub out_dir: Option<std::path::PathBuf>,
}

/// Benchmark targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BenchTarget {
    /// Hydrostatic solvers.
    Hydro,
    /// Event-driven MD.
    Md,
    /// Both.
    All,
}

/// Run a parsed command line; `Ok(exit code)`.
pub fn run(cli: Cli) -> Result<u8, crate::Error> {
    match cli.command {
        Command::Hydro(a) => hydro::run(a),
        Command::Md(a) => md::run(a),
        Command::Report(a) => report::run_report(a),
        Command::Scenes(a) => report::run_scenes(a),
        Command::Bless(a) => report::run_bless(a),
        Command::Sweep(a) => sweep::run_sweep(a),
        Command::Merge(a) => sweep::run_merge(a),
        Command::Bench(a) => {
            let mut code = 0;
            if matches!(a.target, BenchTarget::Hydro | BenchTarget::All) {
                code = code.max(hydro::bench(a.out_dir.as_deref())?);
            }
            if matches!(a.target, BenchTarget::Md | BenchTarget::All) {
                code = code.max(md::bench(a.out_dir.as_deref())?);
            }
            Ok(code)
        }
    }
}
