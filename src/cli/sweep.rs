//! `validate sweep` and `validate merge` (issue 5).
//!
//! ```text
//! validate sweep SPEC [--shard I/N | --point I] [--out DIR] [--threads T] [--retry-failed]
//! validate sweep SPEC --list [--shard I/N]        # index, parameters, expected cost
//! validate sweep --figures DIR                    # the paper's hydrostatic Figs. 2, 3, 4, 9
//! validate merge DIR... --out FILE [--phase-diagram DIR]
//! ```
//!
//! `validate sweep` runs the points of SPEC (TOML, or JSON if it ends in
//! `.json`; format in [`crate::sweep::spec`]) owned by shard `I/N`
//! (0-based I; shards balanced by expected cost, [`crate::sweep::balance`];
//! default `0/1`, everything), or the single point `--point I`
//! into DIR (default `sweep-<name>`), on T threads (default: every core).
//! Each finished point is written at once as `DIR/points/pNNNNNN.json`
//! (atomically); running the same command again resumes: finished points
//! are skipped (failed ones too, unless `--retry-failed`). When DIR holds
//! every point, it also writes `DIR/results.jsonl`, `DIR/timing.csv` and
//! (with p1) `DIR/classification.csv`.
//!
//! `validate merge` gathers the shard directories of one sweep and writes
//! FILE (byte-identical to a single run's `results.jsonl`) with
//! `timing.csv` and `classification.csv` beside it; `--phase-diagram DIR`
//! also draws the Ω–f diagram with the hydrostatic k = 1 borders at the
//! spec's Λ (computed on the spec's Ω values and midpoints between them).
//!
//! Exit codes: 0 all done; 1 some point failed, points missing, or an
//! i/o/solver failure; 2 bad input (the message names the spec field or flag).
use crate::Error;
use crate::sweep::{self, Shard, SweepError, SweepSpec};
use std::path::PathBuf;

/// Arguments of `validate sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// What goes to stderr (from the global `-q` / `-v`).
    #[arg(skip)]
    pub verbosity: super::Verbosity,
    /// The sweep spec (TOML, or JSON if it ends in `.json`).
    #[arg(required_unless_present = "figures", conflicts_with = "figures")]
    pub spec: Option<PathBuf>,
    /// Run only shard I of N (0-based I). Shards are balanced by expected
    /// cost (N × collisions per particle), not by index modulo N.
    #[arg(long, conflicts_with = "point")]
    pub shard: Option<String>,
    /// Run only point I (0-based, as `--list` numbers them): one job per
    /// point for workflow engines. The merge is the same as for shards.
    #[arg(long, value_name = "I")]
    pub point: Option<usize>,
    /// Print the points (index, Ω, N, f, seed, expected cost) and exit;
    /// with `--shard I/N`, only that shard's points.
    #[arg(long, conflicts_with_all = ["point", "figures"])]
    pub list: bool,
    /// Output directory (default `sweep-<name>`); reused to resume.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// `--threads`.
    #[command(flatten)]
    pub threads: super::args::ThreadsArgs,
    /// Recompute points whose recorded result is an error.
    #[arg(long)]
    pub retry_failed: bool,
    /// Instead of a sweep: write the paper's hydrostatic figures (2, 3, 4,
    /// 9) as SVG + CSV into this directory.
    #[arg(long)]
    pub figures: Option<PathBuf>,
}

/// Arguments of `validate merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// What goes to stderr (from the global `-q` / `-v`).
    #[arg(skip)]
    pub verbosity: super::Verbosity,
    /// Shard output directories of one sweep.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The merged results file (JSON lines; timing.csv and
    /// classification.csv are written beside it).
    #[arg(long)]
    pub out: PathBuf,
    /// Also draw the Ω–f phase diagram (SVG + CSV) into this directory.
    #[arg(long)]
    pub phase_diagram: Option<PathBuf>,
}

fn finish(e: SweepError) -> Result<u8, Error> {
    if e.is_invalid_input() || matches!(e, SweepError::Io { .. }) {
        return Err(e.into());
    }
    eprintln!("error: {e}");
    Ok(1)
}

/// Run `validate sweep`.
///
/// # Errors
/// [`Error::Invalid`] for bad input (exit 2), [`Error::Io`].
pub fn run_sweep(a: SweepArgs) -> Result<u8, Error> {
    if let Some(dir) = &a.figures {
        return write_figures(dir, a.verbosity);
    }
    let Some(spec_path) = &a.spec else {
        return Err(crate::InvalidParameter::new(
            "SPEC",
            "missing",
            "a sweep spec file or --figures DIR",
        )
        .into());
    };
    let spec = SweepSpec::read(spec_path)?;
    let shard = match &a.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    if a.list {
        return list_points(&spec, shard);
    }
    if let Some(i) = a.point {
        check_point(&spec, i)?;
    }
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("sweep-{}", spec.name)));
    let mut plan = crate::io::OutputPlan::new();
    plan.folder("--out", &dir, crate::io::Shape::Folder)
        .input("SPEC", spec_path, None);
    plan.check()?;
    let progress = |pf: &sweep::PointFile, k: usize, todo: usize| {
        let r = &pf.record;
        let what = match &r.error {
            None => "ok".to_string(),
            Some(e) => format!("ERROR ({}): {}", e.kind, e.message),
        };
        crate::status!(
            a.verbosity,
            "sweep {}: point {} (Ω = {}, N = {}, f = {:.4}, seed {}) {what} in {:.1} s [{k}/{todo}]",
            spec.name,
            r.index,
            r.omega,
            r.n,
            r.f,
            r.seed,
            pf.seconds
        );
    };
    let summary = match a
        .threads
        .install(|| sweep::run_points(&spec, shard, a.point, &dir, a.retry_failed, &progress))?
    {
        Ok(s) => s,
        Err(e) => return finish(e),
    };
    let which = match a.point {
        Some(i) => format!("point {i}"),
        None => format!("shard {}/{}", shard.index, shard.count),
    };
    crate::status!(
        a.verbosity,
        "sweep {}: {which}: {} of {} points owned, {} already finished (skipped), {} run, {} failed; {}",
        spec.name,
        summary.owned,
        summary.total,
        summary.skipped,
        summary.ran,
        summary.failed,
        if summary.complete {
            "directory complete"
        } else {
            "other shards pending"
        }
    );
    if summary.complete
        && let Err(e) = merge_complete(&spec.name, &dir, a.verbosity)
    {
        return finish(e);
    }
    Ok(if summary.failed > 0 { 1 } else { 0 })
}

/// `validate sweep --figures DIR`.
fn write_figures(dir: &std::path::Path, verbosity: super::Verbosity) -> Result<u8, Error> {
    crate::io::check_output_dir("--figures", dir)?;
    match sweep::figures::write_all(dir) {
        Ok(w) => {
            crate::status!(verbosity, "{}", w.notes.trim_end());
            crate::status!(verbosity, "compute time: {}", w.timing_line());
            Ok(0)
        }
        Err(e) => finish(e),
    }
}

/// `--list`: the points of `shard` with their expected cost.
fn list_points(spec: &SweepSpec, shard: Shard) -> Result<u8, Error> {
    spec.validate()?;
    let points = spec.points()?;
    let cpp = spec.warmup_cpp + spec.cpp;
    let mine = shard.owned(&points, cpp);
    println!(
        "# sweep {}: {} points; expected cost in disk-disk collisions, N x (warmup_cpp + cpp)",
        spec.name,
        points.len()
    );
    println!("index\tomega\tN\tf\tseed\texpected_collisions");
    for &i in &mine {
        let p = &points[i];
        println!(
            "{}\t{}\t{}\t{:.6}\t{}\t{:.3e}",
            p.index,
            p.omega,
            p.n,
            p.f,
            p.seed,
            sweep::expected_cost(p, cpp)
        );
    }
    Ok(0)
}

/// `--point I` must number a point of the spec.
fn check_point(spec: &SweepSpec, i: usize) -> Result<(), Error> {
    let total = spec.points()?.len();
    if i >= total {
        return Err(crate::InvalidParameter::new(
            "--point",
            i,
            format!("a point index 0 ≤ I < {total} (see --list)"),
        )
        .into());
    }
    Ok(())
}

/// Merge a complete output directory into its `results.jsonl`.
fn merge_complete(
    name: &str,
    dir: &std::path::Path,
    verbosity: super::Verbosity,
) -> Result<(), SweepError> {
    let merged = sweep::gather(&[dir])?;
    sweep::write_merged(&merged, &dir.join("results.jsonl"))?;
    crate::status!(
        verbosity,
        "sweep {}: wrote {}",
        name,
        dir.join("results.jsonl").display()
    );
    Ok(())
}

/// Run `validate merge`.
///
/// # Errors
/// [`Error::Invalid`] for bad input (exit 2), [`Error::Io`].
pub fn run_merge(a: MergeArgs) -> Result<u8, Error> {
    merge_plan(&a).check()?;
    let dirs: Vec<&std::path::Path> = a.dirs.iter().map(|d| d.as_path()).collect();
    let merged = match sweep::gather(&dirs) {
        Ok(m) => m,
        Err(e) => return finish(e),
    };
    let rows = match sweep::write_merged(&merged, &a.out) {
        Ok(r) => r,
        Err(e) => return finish(e),
    };
    crate::status!(
        a.verbosity,
        "merge: {} points -> {}",
        merged.points.len(),
        a.out.display()
    );
    if let Some(pd) = &a.phase_diagram {
        if rows.is_empty() {
            return Err(crate::InvalidParameter::new(
                "--phase-diagram",
                pd.display(),
                "a sweep that observes p1 (the classification needs it)",
            )
            .into());
        }
        let spec = &merged.header.spec;
        let setting = spec.setting;
        let omegas = border_omegas(&spec.axes.omega);
        match sweep::phase::write_phase_diagram(pd, &rows, spec.lambda(), setting, &omegas) {
            Ok(s) => crate::status!(a.verbosity, "{s}"),
            Err(e) => return finish(e),
        }
    }
    let failed = merged
        .points
        .iter()
        .filter(|p| p.record.status != "ok")
        .count();
    if failed > 0 {
        eprintln!("merge: {failed} point(s) recorded an error");
        return Ok(1);
    }
    Ok(0)
}

/// The output plan of `validate merge`: `--out`, the `timing.csv` and
/// `classification.csv` beside it (and their `.csv.json` sidecars) (not for standard output or a device),
/// `--phase-diagram`; no output may be a shard folder or lie inside one.
fn merge_plan(a: &MergeArgs) -> crate::io::OutputPlan {
    let mut plan = crate::io::OutputPlan::new();
    plan.file("--out", &a.out);
    for side in sweep::merged_side_files(&a.out) {
        plan.file("--out", &crate::table::sidecar_path(&side));
        plan.file("--out", &side);
    }
    if let Some(pd) = &a.phase_diagram {
        plan.folder("--phase-diagram", pd, crate::io::Shape::Folder);
    }
    for d in &a.dirs {
        plan.input("DIR", d, None);
    }
    plan
}

/// The spec's Ω values and the midpoints between consecutive ones (sorted).
pub fn border_omegas(axis: &[f64]) -> Vec<f64> {
    let mut o: Vec<f64> = axis.to_vec();
    o.sort_by(f64::total_cmp);
    let mut out = Vec::with_capacity(2 * o.len());
    for w in o.windows(2) {
        out.push(w[0]);
        out.push(0.5 * (w[0] + w[1]));
    }
    if let Some(&last) = o.last() {
        out.push(last);
    }
    out
}
