//! The `validate` command line.
//!
//! Each subcommand group lives in its own file and owns its clap `Args`
//! type and its `run` function: [`hydro`] (with [`hydro2d`] for the 2-D
//! branch, binodal and field commands), [`md`], [`compare_hydro`], [`sweep`], [`report`] (report,
//! scenes, bless), [`figures`], [`completions`]. `main` is thin (`src/bin/validate.rs`).
use clap::{Parser, Subcommand, ValueEnum};

pub mod args;
pub mod bench_ab;
pub mod compare_hydro;
pub mod completions;
pub mod error;
pub mod fig8;
pub mod figures;
pub mod flags;
pub mod growth;
pub mod hydro;
pub mod hydro2d;
pub mod md;
pub mod md_csv;
pub mod md_figures;
pub mod md_plots;
pub mod report;
pub mod signals;
pub mod sweep;
pub mod table_i;

/// Top-level arguments.
#[derive(Debug, Parser)]
#[command(
    name = "validate",
    version,
    propagate_version = true,
    about = "Validation and regression suite for a driven granular gas in an annulus"
)]
pub struct Cli {
    /// Quieter: warnings and errors only on stderr (no progress or summary lines).
    #[arg(short, long, global = true, conflicts_with = "verbose", help_heading = GLOBAL_HEADING, display_order = GLOBAL_ORDER)]
    pub quiet: bool,
    /// More detail on stderr (repeat for more).
    #[arg(short, long, global = true, action = clap::ArgAction::Count, help_heading = GLOBAL_HEADING, display_order = GLOBAL_ORDER + 1)]
    pub verbose: u8,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The help heading of the global flags (`-q`, `-v`), shown after every
/// command's own options.
pub const GLOBAL_HEADING: &str = "Global options";

/// Display order of the global flags: after every command's own.
const GLOBAL_ORDER: usize = 10_000;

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
    /// Redraw the reference figures (golden/figures) from the stored full-suite goldens.
    Figures(figures::FiguresArgs),
    /// Print a shell completion script (bash, zsh, fish, …) on stdout.
    Completions(completions::CompletionsArgs),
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
    /// MD only: also time the cases of issue 27 with this other build of
    /// `validate` (e.g. one built at another commit), alternated with this
    /// one in the same run, and print the speed-ups (repeatable).
    #[arg(long, value_name = "BIN")]
    pub against: Vec<std::path::PathBuf>,
    /// Alternated rounds: of the benchmark rows (every case timed once a
    /// round; a row's fastest round counts, its ratio to the dense box is
    /// the median within rounds) and of `--against` (each build's fastest
    /// counts).
    #[arg(long, default_value_t = bench_ab::AB_REPETITIONS)]
    pub repetitions: usize,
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

/// How much goes to stderr: -1 quiet (`-q`), 0 normal, ≥ 1 verbose (`-v`).
///
/// Data, not process state: [`run`] puts it into the arguments of the
/// subcommands that print (`#[arg(skip)]` fields), which pass it on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Verbosity(pub i8);

impl Verbosity {
    /// Progress and summary lines are shown (not `-q`).
    pub fn status(self) -> bool {
        self.0 >= 0
    }
    /// Detail lines are shown (`-v`).
    pub fn detail(self) -> bool {
        self.0 >= 1
    }
}

/// `eprintln!` for progress and summary lines: silent under `-q`
/// (`status!(verbosity, "...", ...)`).
#[macro_export]
macro_rules! status {
    ($v:expr, $($t:tt)*) => {
        if $v.status() {
            eprintln!($($t)*);
        }
    };
}

/// `eprintln!` for detail shown only with `-v`
/// (`detail!(verbosity, "...", ...)`).
#[macro_export]
macro_rules! detail {
    ($v:expr, $($t:tt)*) => {
        if $v.detail() {
            eprintln!($($t)*);
        }
    };
}

pub use crate::units::rate;
pub use error::Error;

/// Run a parsed command line; `Ok(exit code)`.
pub fn run(cli: Cli) -> Result<u8, crate::Error> {
    let v = if cli.quiet {
        -1
    } else {
        cli.verbose.min(i8::MAX as u8) as i8
    };
    let v = Verbosity(v);
    match cli.command {
        Command::Hydro(a) => hydro::run(a),
        Command::Md(mut a) => {
            match &mut a.command {
                md::MdCommand::Run(r) => r.verbosity = v,
                md::MdCommand::CompareHydro(c) => c.verbosity = v,
            }
            md::run(a)
        }
        Command::Report(a) => report::run_report(report::ReportArgs { verbosity: v, ..a }),
        Command::Scenes(a) => report::run_scenes(a),
        Command::Completions(a) => completions::run(&a),
        Command::Bless(a) => report::run_bless(report::BlessArgs { verbosity: v, ..a }),
        Command::Sweep(a) => sweep::run_sweep(sweep::SweepArgs { verbosity: v, ..a }),
        Command::Figures(a) => figures::run(figures::FiguresArgs { verbosity: v, ..a }),
        Command::Merge(a) => sweep::run_merge(sweep::MergeArgs { verbosity: v, ..a }),
        Command::Bench(a) => {
            let hydro_on = matches!(a.target, BenchTarget::Hydro | BenchTarget::All);
            let md_on = matches!(a.target, BenchTarget::Md | BenchTarget::All);
            // Every output (the tables, the folder and its JSON files) is
            // checked before the benchmarks run (exit 2).
            let mut plan = crate::io::OutputPlan::new();
            plan.stdout("standard output (the benchmark tables)");
            if let Some(d) = &a.out_dir {
                plan.folder("--out-dir", d, crate::io::Shape::Folder);
                for (on, name) in [
                    (hydro_on, hydro::BENCH_HYDRO_JSON),
                    (md_on, md::BENCH_MD_JSON),
                ] {
                    if on {
                        plan.file("--out-dir", &d.join(name));
                    }
                }
            }
            plan.check()?;
            if !a.against.is_empty() && !md_on {
                return Err(crate::InvalidParameter::new(
                    "--against",
                    a.against[0].display(),
                    "only with `bench md` or `bench all` (it times MD runs)",
                )
                .into());
            }
            if md_on {
                bench_ab::check_binaries(&a.against)?;
                bench_ab::check_repetitions(a.repetitions)?;
            }
            // Both run even if the first fails to write its file.
            let dir = a.out_dir.as_deref();
            let hydro = hydro_on.then(|| hydro::bench(dir));
            let ab = md::AbPlan {
                against: &a.against,
                repetitions: a.repetitions,
                progress: v.status(),
            };
            let md = md_on.then(|| md::bench(dir, &ab));
            let mut code = 0;
            for r in [hydro, md].into_iter().flatten() {
                code = code.max(r?);
            }
            Ok(code)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[test]
    fn rates_have_a_prefix_and_a_unit() {
        assert_eq!(rate(2_194_396.944_6, "coll"), "2.19 M coll/s");
        assert_eq!(rate(523.4, "coll"), "523 coll/s");
        assert_eq!(rate(12_345.0, "coll"), "12.3 k coll/s");
        assert_eq!(rate(3.2e9, "ev"), "3.20 G ev/s");
    }

    #[test]
    fn quiet_and_verbose_parse_anywhere_and_defaults_are_the_constants() {
        let c = Cli::try_parse_from(["validate", "scenes", "-q"]).unwrap();
        assert!(c.quiet);
        let c = Cli::try_parse_from(["validate", "-vv", "scenes"]).unwrap();
        assert_eq!(c.verbose, 2);
        assert!(Cli::try_parse_from(["validate", "-q", "-v", "scenes"]).is_err());
        // `--rtol` defaults are written as text ("1e-10", not
        // 0.0000000001 in --help); they must equal the constant.
        assert_eq!(
            "1e-10".parse::<f64>().unwrap(),
            crate::tol::SOLVER_RTOL_DEFAULT
        );
    }
}
