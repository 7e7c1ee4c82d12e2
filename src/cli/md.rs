//! `validate md run` and `validate bench md`.
//!
//! Raw flags become a validated [`MdConfig`] + [`RunPlan`], then the library
//! call [`run_md_resumable`]; the JSON result goes to `--json FILE` (written
//! atomically: temp file + rename, so an existing output is never lost or
//! half-written) or to stdout.
//!
//! Geometry and walls:
//! * main setting (default): thermal inner wall at T_w, outer wall elastic,
//!   or inelastic with `--mu-wall`;
//! * `--swapped`: thermal **outer** wall, and the other (inner) wall elastic,
//!   or inelastic with `--mu-wall` — `--mu-wall` always applies to the
//!   non-thermal wall;
//! * `--box`: periodic square box, side from `--n` and `--nu`
//!   (L = √(N π / (4 ν))).
//!
//! Density: exactly one of `--n` (number of disks), `--f` (the paper's
//! f = N/(π n_c R_int² (Ω² − 1)), n_c = 2/√3) or `--nu` (covered area
//! fraction ν = (π/(2√3)) f); in the box `--n` and `--nu` both.
//!
//! Run length: `--warmup-cpp` (default 1000 collisions per particle, no
//! samples), then `--cpp` measured (default 3000) with a sample every
//! `--sample-every-cpp` (default 150, as in the paper).
//!
//! `--checkpoint FILE` writes the full state (engine, observers, plan) at
//! the end; `--resume FILE` continues such a state up to the (possibly
//! larger) `--cpp`; the geometry flags must match the checkpoint's.
//!
//! Exit codes: 0 ok; 2 bad input (one line naming the flag and range);
//! 1 anything else (engine failure, too few samples, i/o).
use crate::Error;
use crate::InvalidParameter;
use crate::md::config::{self, TC_DEFAULT};
use crate::md::observables::snapshots::write_atomic;
use crate::md::observables::{ObservableKind, RunError, RunPlan, RunState, run_md_resumable};
use crate::md::{Domain, MdConfig};
use std::path::{Path, PathBuf};

/// Arguments of `validate md`.
#[derive(Debug, clap::Args)]
pub struct MdArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: MdCommand,
}

/// `validate md` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum MdCommand {
    /// One event-driven MD run with the requested observables.
    Run(Box<RunArgs>),
}

/// Flags of `validate md run`. Negative numbers are accepted as values so
/// that they reach the range checks (one-line error naming the flag).
#[derive(Debug, Clone, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct RunArgs {
    /// Aspect ratio Ω = R_ext / R_int (> 1).
    #[arg(long, default_value_t = 4.0)]
    pub omega: f64,
    /// Inner wall radius R_int in disk diameters.
    #[arg(long = "r-int", default_value_t = 22.0)]
    pub r_int: f64,
    /// Number of disks N.
    #[arg(long)]
    pub n: Option<usize>,
    /// The paper's f (mean density over close packing); converted to N.
    #[arg(long)]
    pub f: Option<f64>,
    /// Covered area fraction ν = (π/(2√3)) f; converted to N (annulus) or
    /// the box side (with --box).
    #[arg(long)]
    pub nu: Option<f64>,
    /// Disk–disk restitution μ in (0, 1].
    #[arg(long, default_value_t = 0.92)]
    pub mu: f64,
    /// Restitution μ_w of the non-thermal wall (outer; inner with
    /// --swapped); omitted: elastic.
    #[arg(long = "mu-wall")]
    pub mu_wall: Option<f64>,
    /// Swapped setting: thermal outer wall, elastic (or --mu-wall) inner wall.
    #[arg(long)]
    pub swapped: bool,
    /// Periodic square box instead of the annulus (needs --n and --nu).
    #[arg(long = "box")]
    pub periodic_box: bool,
    /// Thermal wall temperature T_w.
    #[arg(long = "t-wall", default_value_t = 1.0)]
    pub t_wall: f64,
    /// Seed of all random streams.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Warm-up in collisions per particle (no samples).
    #[arg(long = "warmup-cpp", default_value_t = 1000.0)]
    pub warmup_cpp: f64,
    /// Measured run length after the warm-up, collisions per particle.
    #[arg(long, default_value_t = 3000.0)]
    pub cpp: f64,
    /// Sampling interval in collisions per particle (paper: 150).
    #[arg(long = "sample-every-cpp", default_value_t = 150.0)]
    pub sample_every_cpp: f64,
    /// Comma-separated observables: energy, profile, temperature, pressure,
    /// spectrum, p1, com, snapshots.
    #[arg(long, default_value = "energy")]
    pub observe: String,
    /// TC-model duration t_c (0 switches it off).
    #[arg(long, default_value_t = TC_DEFAULT)]
    pub tc: f64,
    /// Write the final state here (engine, observers, plan).
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Continue the state in this checkpoint.
    #[arg(long)]
    pub resume: Option<PathBuf>,
    /// Write the JSON result here (atomically) instead of stdout.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Extended-XYZ file for the `snapshots` observable.
    #[arg(long)]
    pub snapshots: Option<PathBuf>,
    /// Write a snapshot frame every this many samples.
    #[arg(long = "snapshot-every", default_value_t = 1)]
    pub snapshot_every: usize,
    /// Radial bins of profile, temperature and pressure.
    #[arg(long, default_value_t = 20)]
    pub bins: usize,
    /// Largest azimuthal mode K of the spectrum.
    #[arg(long, default_value_t = 5)]
    pub kmax: usize,
    /// Bin width of the P_1 histogram in A_1²/a_0².
    #[arg(long = "p1-bin-width", default_value_t = 0.02)]
    pub p1_bin_width: f64,
    /// Audit mode (overlap checks and energy ledger after every event; slow).
    #[arg(long)]
    pub audit: bool,
}

/// Run `validate md`.
///
/// # Errors
/// [`Error::Invalid`] / [`Error::Md`] for bad input (exit 2); other
/// failures are printed as one `error:` line and give exit code 1.
pub fn run(a: MdArgs) -> Result<u8, Error> {
    match a.command {
        MdCommand::Run(r) => run_one(&r),
    }
}

fn run_one(a: &RunArgs) -> Result<u8, Error> {
    let (cfg, plan) = settings(a)?;
    let resume = match &a.resume {
        Some(path) => Some(read_checkpoint(path, &cfg)?),
        None => None,
    };
    let (result, state) = match run_md_resumable(&cfg, &plan, resume) {
        Ok(x) => x,
        Err(e) => return fail(e),
    };
    let json = match serde_json::to_string_pretty(&result) {
        Ok(s) => s,
        Err(e) => return fail(RunError::Contract(format!("result not serialisable: {e}"))),
    };
    // Outputs only after success; each atomically.
    if let Some(path) = &a.checkpoint {
        let text = match serde_json::to_vec(&state) {
            Ok(t) => t,
            Err(e) => {
                return fail(RunError::Contract(format!(
                    "checkpoint not serialisable: {e}"
                )));
            }
        };
        if let Err(e) = write_atomic(path, &text) {
            return fail(e);
        }
    }
    match &a.json {
        Some(path) => {
            if let Err(e) = write_atomic(path, json.as_bytes()) {
                return fail(e);
            }
        }
        None => println!("{json}"),
    }
    eprintln!(
        "md run: {} collisions in {:.2} s ({:.3e} /s), {} samples, t_c elastic {}",
        result.collisions,
        result.seconds,
        result.collisions_per_second,
        result.samples,
        result.tc_elastic_collisions
    );
    Ok(0)
}

/// Map a run error: parameter and engine errors are returned as crate
/// errors (exit 2 for input, 1 otherwise); statistics, contract and i/o
/// errors (which the crate error has no variant for) are printed here as
/// one `error:` line and give exit code 1.
fn fail(e: RunError) -> Result<u8, Error> {
    match e {
        RunError::Invalid(p) => Err(p.into()),
        // The crate error maps these to 2 (input) or 1 (engine failure).
        RunError::Md(m) => Err(m.into()),
        other => {
            eprintln!("error: {other}");
            Ok(1)
        }
    }
}

/// Validated engine configuration and run plan from the flags.
///
/// # Errors
/// [`Error::Invalid`] / [`Error::Md`] naming the flag and range.
pub fn settings(a: &RunArgs) -> Result<(MdConfig, RunPlan), Error> {
    let observe = ObservableKind::parse_list(&a.observe)?;
    let domain = if a.periodic_box {
        if a.swapped || a.mu_wall.is_some() || a.f.is_some() {
            return Err(InvalidParameter::new(
                "--box",
                "with --swapped/--mu-wall/--f",
                "--box takes --n and --nu only",
            )
            .into());
        }
        let (Some(n), Some(nu)) = (a.n, a.nu) else {
            return Err(InvalidParameter::new(
                "--box",
                "without --n and --nu",
                "--box needs both --n and --nu",
            )
            .into());
        };
        if n < 1 {
            return Err(InvalidParameter::new("--n", n, "N ≥ 1").into());
        }
        Domain::PeriodicBox {
            side: config::box_side_for_nu(n, nu)?,
        }
    } else if a.swapped {
        Domain::swapped_setting(a.r_int, a.omega, a.t_wall, a.mu_wall)
    } else {
        Domain::main_setting(a.r_int, a.omega, a.t_wall, a.mu_wall)
    };
    if let Some(mw) = a.mu_wall {
        // mu_wall = 1 is mapped to an elastic wall; check the range here so
        // that values outside (0, 1] never pass silently.
        if !(mw.is_finite() && mw > 0.0 && mw <= 1.0) {
            return Err(InvalidParameter::new("--mu-wall", mw, "0 < μ_w ≤ 1").into());
        }
    }
    let n = if a.periodic_box {
        a.n.unwrap_or(0)
    } else {
        let given = [a.n.is_some(), a.f.is_some(), a.nu.is_some()]
            .iter()
            .filter(|b| **b)
            .count();
        if given != 1 {
            return Err(InvalidParameter::new(
                "--n/--f/--nu",
                format!("{given} given"),
                "exactly one of --n (disks), --f (paper's f) or --nu (area fraction)",
            )
            .into());
        }
        // Check the geometry before converting densities with it.
        InvalidParameter::check_gt("--omega", a.omega, 1.0, "Ω > 1 (finite)")?;
        if !(a.r_int.is_finite() && a.r_int >= config::R_INT_MIN) {
            return Err(InvalidParameter::new(
                "--r-int",
                a.r_int,
                format!("R_int ≥ {} disk diameters (finite)", config::R_INT_MIN),
            )
            .into());
        }
        match (a.n, a.f, a.nu) {
            (Some(n), _, _) => n,
            (_, Some(f), _) => config::n_from_f(f, a.r_int, a.omega)?,
            (_, _, Some(nu)) => config::n_from_nu_annulus(nu, a.r_int, a.omega)?,
            _ => unreachable!("exactly one density flag was checked above"),
        }
    };
    let mut cfg = MdConfig::new(domain, n, a.mu, a.seed);
    cfg.tc = a.tc;
    cfg.audit = a.audit;
    cfg.validate()?;
    let plan = RunPlan {
        warmup_cpp: a.warmup_cpp,
        cpp: a.cpp,
        sample_every_cpp: a.sample_every_cpp,
        observe,
        bins: a.bins,
        kmax: a.kmax,
        p1_bin_width: a.p1_bin_width,
        snapshots: a.snapshots.clone(),
        snapshot_every: a.snapshot_every,
        max_velocity_samples: RunPlan::default().max_velocity_samples,
    };
    plan.validate(&cfg.domain)?;
    Ok((cfg, plan))
}

/// Read and check a checkpoint against the configuration from the flags.
fn read_checkpoint(path: &Path, cfg: &MdConfig) -> Result<RunState, Error> {
    let bad =
        |why: String| -> Error { InvalidParameter::new("--resume", path.display(), why).into() };
    let text = std::fs::read(path).map_err(|e| bad(format!("a readable checkpoint file ({e})")))?;
    let state: RunState = serde_json::from_slice(&text).map_err(|e| {
        bad(format!(
            "a checkpoint written by --checkpoint (corrupt: {e})"
        ))
    })?;
    if let Some(why) = state.mismatch(cfg) {
        return Err(bad(format!(
            "a checkpoint of the same configuration ({why})"
        )));
    }
    Ok(state)
}

/// Warm-up of each benchmark case, collisions per particle (not timed).
pub const BENCH_WARMUP_CPP: f64 = 20.0;
/// Timed length of each benchmark case, collisions per particle.
pub const BENCH_TIMED_CPP: f64 = 300.0;
/// Target: collisions per second in the periodic box N = 4096, ν = 0.45.
pub const TARGET_BOX_RATE: f64 = 3.0e6;
/// Target: cost per collision at N = 50 000 over that at N = 500.
pub const TARGET_COST_RATIO: f64 = 1.5;
/// Target: engine bytes per disk (cell grid excluded).
pub const TARGET_BYTES_PER_DISK: f64 = 200.0;

/// A benchmark target and whether it was met.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BenchTarget {
    /// What is measured.
    pub name: String,
    /// Measured value.
    pub value: f64,
    /// `"≥"` or `"≤"` / `"<"`.
    pub relation: String,
    /// Target value.
    pub target: f64,
    /// Whether it was met.
    pub met: bool,
}

/// The three targets of issue 3 from the benchmark rows (matched by N and
/// geometry: the 4096-disk box, the 500- and 50 000-disk boxes, all rows
/// for memory). A missing row gives an unmet target with value 0.
pub fn bench_targets(rows: &[crate::md::bench::BenchRow]) -> Vec<BenchTarget> {
    let boxed = |n: usize| rows.iter().find(|r| r.n == n && r.case.starts_with("box"));
    let rate = boxed(4096).map_or(0.0, |r| r.collisions_per_second);
    let ratio = match (boxed(500), boxed(50_000)) {
        (Some(a), Some(b)) if a.ns_per_collision > 0.0 => b.ns_per_collision / a.ns_per_collision,
        _ => f64::INFINITY,
    };
    let bytes = rows.iter().map(|r| r.bytes_per_disk).fold(0.0, f64::max);
    vec![
        BenchTarget {
            name: "collisions/s, box N=4096 nu=0.45".into(),
            value: rate,
            relation: "≥".into(),
            target: TARGET_BOX_RATE,
            met: rate >= TARGET_BOX_RATE,
        },
        BenchTarget {
            name: "cost per collision N=50000 / N=500".into(),
            value: if ratio.is_finite() { ratio } else { 0.0 },
            relation: "≤".into(),
            target: TARGET_COST_RATIO,
            met: ratio <= TARGET_COST_RATIO,
        },
        BenchTarget {
            name: "bytes per disk (max over cases, grid excluded)".into(),
            value: bytes,
            relation: "<".into(),
            target: TARGET_BYTES_PER_DISK,
            met: bytes > 0.0 && bytes < TARGET_BYTES_PER_DISK,
        },
    ]
}

/// `validate bench md`: [`crate::md::bench::run_bench`] (warm-up
/// [`BENCH_WARMUP_CPP`], timed [`BENCH_TIMED_CPP`] collisions per particle,
/// one core) as a table with the targets of issue 3; writes
/// `bench-md.json` (rows, targets, build profile) into `out_dir` if given,
/// atomically. A benchmark, not a test: exit code 0 whether or not the
/// targets are met (the table and JSON say which).
///
/// # Errors
/// Engine errors; [`Error::Io`] writing the JSON.
pub fn bench(out_dir: Option<&Path>) -> Result<u8, Error> {
    let rows = crate::md::bench::run_bench(BENCH_WARMUP_CPP, BENCH_TIMED_CPP)?;
    let release = !cfg!(debug_assertions);
    println!(
        "bench md ({} build; warm-up {BENCH_WARMUP_CPP} cpp, timed {BENCH_TIMED_CPP} cpp, one core)",
        if release {
            "release"
        } else {
            "debug (use --release for real numbers)"
        }
    );
    println!(
        "{:<48} {:>7} {:>6} {:>12} {:>10} {:>9} {:>11} {:>6}",
        "case", "N", "nu", "coll/s", "ns/coll", "B/disk", "grid B", "tc"
    );
    for r in &rows {
        println!(
            "{:<48} {:>7} {:>6.3} {:>12.4e} {:>10.1} {:>9.1} {:>11} {:>6}",
            r.case,
            r.n,
            r.nu,
            r.collisions_per_second,
            r.ns_per_collision,
            r.bytes_per_disk,
            r.grid_bytes,
            r.tc_elastic_collisions
        );
    }
    let targets = bench_targets(&rows);
    println!(
        "{:<48} {:>12} {:>12} {:>5}",
        "target", "measured", "target", "met"
    );
    for t in &targets {
        println!(
            "{:<48} {:>12.4e} {:>2}{:>10.4e} {:>5}",
            t.name,
            t.value,
            t.relation,
            t.target,
            if t.met { "yes" } else { "NO" }
        );
    }
    if let Some(dir) = out_dir {
        let io = |source| Error::Io {
            path: dir.display().to_string(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(io)?;
        let v = serde_json::json!({
            "release": release,
            "warmup_cpp": BENCH_WARMUP_CPP,
            "timed_cpp": BENCH_TIMED_CPP,
            "rows": rows,
            "targets": targets,
        });
        let text =
            serde_json::to_string_pretty(&v).map_err(|e| io(std::io::Error::other(e)))? + "\n";
        write_atomic(&dir.join("bench-md.json"), text.as_bytes()).map_err(|e| match e {
            RunError::Io { path, source } => Error::Io { path, source },
            other => io(std::io::Error::other(other.to_string())),
        })?;
    }
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    fn args(extra: &[&str]) -> RunArgs {
        let mut a = vec!["validate", "md", "run"];
        a.extend_from_slice(extra);
        match crate::cli::Cli::try_parse_from(a).unwrap().command {
            crate::cli::Command::Md(MdArgs {
                command: MdCommand::Run(r),
            }) => *r,
            _ => unreachable!(),
        }
    }

    #[test]
    fn f_and_nu_flags_give_the_papers_n() {
        // Paper case (b): N = 5267, Ω = 4, R_int = 22 ⇒ f = 0.19999.
        let f = crate::md::config::f_from_n(5267, 22.0, 4.0);
        let (c, _) = settings(&args(&["--f", &f.to_string()])).unwrap();
        assert_eq!(c.n, 5267);
        let nu = crate::md::config::nu_from_f(f);
        let (c, _) = settings(&args(&["--nu", &nu.to_string()])).unwrap();
        assert_eq!(c.n, 5267);
        assert!((c.nu() - nu).abs() < 1e-12);
        // ν and f differ by π/(2√3) ≈ 0.9069: never mixed up.
        assert!((nu / f - std::f64::consts::PI / (2.0 * 3f64.sqrt())).abs() < 1e-12);
    }

    #[test]
    fn box_side_from_n_and_nu_and_settings() {
        let (c, _) = settings(&args(&["--box", "--n", "4096", "--nu", "0.45"])).unwrap();
        assert!((c.nu() - 0.45).abs() < 1e-12);
        let (c, _) = settings(&args(&["--n", "100", "--swapped", "--mu-wall", "0.8"])).unwrap();
        match c.domain {
            Domain::Annulus { inner, outer, .. } => {
                assert_eq!(inner, crate::md::WallKind::Inelastic { mu_wall: 0.8 });
                assert!(matches!(outer, crate::md::WallKind::Thermal { .. }));
            }
            _ => panic!("annulus expected"),
        }
        let (c, _) = settings(&args(&["--n", "100", "--mu-wall", "0.8"])).unwrap();
        match c.domain {
            Domain::Annulus { inner, outer, .. } => {
                assert!(matches!(inner, crate::md::WallKind::Thermal { .. }));
                assert_eq!(outer, crate::md::WallKind::Inelastic { mu_wall: 0.8 });
            }
            _ => panic!("annulus expected"),
        }
    }
}
