//! Running a sweep (or one shard of it) into an output directory, with resume.
//!
//! Layout of an output directory `DIR`:
//! ```text
//! DIR/spec.json              canonical spec (defaults filled in) + its SHA-256 + point count
//! DIR/points/p000042.json    one file per finished point, written atomically (temp + rename)
//! DIR/results.jsonl          when DIR holds every point: the merged results (see merge)
//! DIR/timing.csv             index [1],omega [1],n [disks],seed [1],status,seconds [s] of every point
//!                            (wall clock; not byte-reproducible)
//! DIR/classification.csv     when the spec observes p1: one row per (Ω, N) over its seeds
//! ```
//! The two CSVs are in the crate's dialect ([`crate::table`]), each with
//! its `NAME.csv.json` sidecar (the spec, its digest, the commit).
//! A point file is `{"record": {...}, "seconds": s}`: the deterministic
//! `record` (index, Ω, N, f, seed, status, the typed error if it failed,
//! and the MD result without its two wall-clock fields) and the run time.
//! A failed point records its error and the sweep goes on.
//!
//! Resume: a point whose file exists, parses and carries this spec's
//! digest and its index is finished and is not recomputed (also when it
//! failed, unless `retry_failed`). A directory written by a different spec
//! is refused. Points are run in parallel on the current rayon pool; each
//! is a pure function of its configuration and seed, so the files are
//! identical whatever the thread count or the shard layout.
use super::SweepError;
use super::spec::{Point, Shard, SweepSpec};
use crate::md::observables::{RunError, run_md};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Why a point failed, as recorded in its file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointError {
    /// `invalid`, `engine`, `statistics`, `contract` or `io`.
    pub kind: String,
    /// True when the error is the point's input (it would recur).
    pub invalid_input: bool,
    /// The error's one-line message.
    pub message: String,
}

impl PointError {
    fn of(e: &RunError) -> Self {
        let kind = match e {
            RunError::Invalid(_) => "invalid",
            RunError::Md(_) => "engine",
            RunError::Statistics { .. } => "statistics",
            RunError::Contract(_) => "contract",
            RunError::Io { .. } => "io",
        };
        Self {
            kind: kind.into(),
            invalid_input: e.is_invalid_input(),
            message: e.to_string(),
        }
    }
}

/// The deterministic record of one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointRecord {
    /// Point index.
    pub index: usize,
    /// SHA-256 of the spec this point belongs to.
    pub spec_sha256: String,
    /// Ω.
    pub omega: f64,
    /// N.
    pub n: usize,
    /// The paper's f.
    pub f: f64,
    /// Seed of the run.
    pub seed: u64,
    /// `ok` or `error`.
    pub status: String,
    /// The error of a failed point.
    pub error: Option<PointError>,
    /// The MD result (JSON of `validate md run`) without `seconds` and
    /// `collisions_per_second`; `null` for a failed point.
    pub result: Option<serde_json::Value>,
}

/// A point file: the record and its wall-clock run time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointFile {
    /// The deterministic part.
    pub record: PointRecord,
    /// Wall-clock seconds of the run.
    pub seconds: f64,
}

/// The file of point `index` in `dir`.
pub fn point_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("points").join(format!("p{index:06}.json"))
}

/// Run one point (never fails: an error is recorded).
pub fn run_point(spec: &SweepSpec, digest: &str, point: &Point) -> PointFile {
    let t0 = std::time::Instant::now();
    let outcome = spec
        .plan()
        .and_then(|s| crate::md::observables::RunPlan::new(s, &point.config))
        .map_err(RunError::from)
        .and_then(|plan| run_md(&point.config, &plan))
        .and_then(|r| {
            serde_json::to_value(&r)
                .map_err(|e| RunError::Contract(format!("result not serialisable: {e}")))
        });
    let (status, error, result) = match outcome {
        Ok(mut v) => {
            if let Some(m) = v.as_object_mut() {
                m.remove("seconds");
                m.remove("collisions_per_second");
            }
            ("ok", None, Some(v))
        }
        Err(e) => ("error", Some(PointError::of(&e)), None),
    };
    PointFile {
        record: PointRecord {
            index: point.index,
            spec_sha256: digest.to_string(),
            omega: point.omega,
            n: point.n,
            f: point.f,
            seed: point.seed,
            status: status.into(),
            error,
            result,
        },
        seconds: t0.elapsed().as_secs_f64(),
    }
}

/// Read the point file of `index` if it is a finished point of this sweep.
pub fn read_point(dir: &Path, digest: &str, index: usize) -> Option<PointFile> {
    check_point_file(dir, digest, index).ok().flatten()
}

/// The point file of `index` in `dir`: `Ok(None)` when there is none,
/// `Err(why)` when there is a file but it is not this sweep's record of
/// this point (unreadable, corrupt, of another sweep or point).
///
/// # Errors
/// Why the file that is there is not a point record.
pub fn check_point_file(
    dir: &Path,
    digest: &str,
    index: usize,
) -> Result<Option<PointFile>, String> {
    let path = point_path(dir, index);
    let text = match std::fs::read(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("{}: unreadable ({e})", path.display())),
    };
    let pf: PointFile = serde_json::from_slice(&text)
        .map_err(|e| format!("{}: not a point record ({e})", path.display()))?;
    if pf.record.spec_sha256 != digest || pf.record.index != index {
        return Err(format!(
            "{}: the record of another sweep or point",
            path.display()
        ));
    }
    Ok(Some(pf))
}

/// The `spec.json` of a directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DirHeader {
    /// SHA-256 of the canonical spec.
    pub spec_sha256: String,
    /// Number of points of the whole sweep.
    pub points: usize,
    /// The canonical spec.
    pub spec: SweepSpec,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn atomic(path: &Path, data: &[u8]) -> Result<(), SweepError> {
    super::write_file(path, data)
}

/// Read `DIR/spec.json`.
///
/// # Errors
/// [`SweepError::Io`] if missing or unreadable, [`SweepError::NotASweep`] if malformed.
pub fn read_header(dir: &Path) -> Result<DirHeader, SweepError> {
    let path = dir.join("spec.json");
    let text = std::fs::read(&path).map_err(io(&path))?;
    serde_json::from_slice(&text).map_err(|e| SweepError::NotASweep {
        dir: dir.display().to_string(),
        why: format!("spec.json is malformed ({e})"),
    })
}

/// Prepare `dir` for `spec`: create it, write `spec.json`, or check that
/// an existing one is the same sweep.
///
/// # Errors
/// [`SweepError::Invalid`] (`--out`) if `dir` holds a different sweep;
/// [`SweepError::Io`].
pub fn prepare_dir(dir: &Path, spec: &SweepSpec, total: usize) -> Result<String, SweepError> {
    let digest = spec.digest();
    std::fs::create_dir_all(dir.join("points")).map_err(io(dir))?;
    let path = dir.join("spec.json");
    if path.exists() {
        let h = read_header(dir)?;
        if h.spec_sha256 != digest {
            return Err(crate::InvalidParameter::new(
                crate::Param::Out,
                dir.display(),
                format!(
                    "a new directory or one holding this same sweep (it holds sweep `{}`, spec SHA-256 {}; this spec is {digest})",
                    h.spec.name, h.spec_sha256
                ),
            )
            .into());
        }
    } else {
        let header = DirHeader {
            spec_sha256: digest.clone(),
            points: total,
            spec: spec.clone(),
        };
        let text = serde_json::to_string_pretty(&header).expect("serialisable") + "\n";
        atomic(&path, text.as_bytes())?;
    }
    Ok(digest)
}

/// What a shard run did.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardSummary {
    /// Points of the whole sweep.
    pub total: usize,
    /// Points owned by this shard.
    pub owned: usize,
    /// Owned points already finished before this call (not recomputed).
    pub skipped: usize,
    /// Points run by this call.
    pub ran: usize,
    /// Owned points whose record is an error (old or new).
    pub failed: usize,
    /// Whether the directory now holds every point of the sweep.
    pub complete: bool,
}

/// Run the points of `shard` not yet finished in `dir`, in parallel on the
/// current rayon pool, each written atomically as soon as it finishes.
/// `on_done(file, done, todo)` is called after each point (progress).
///
/// # Errors
/// [`SweepError::Invalid`] for a bad spec or a directory of another sweep;
/// [`SweepError::Io`] if a point file cannot be written (the points
/// already written stay).
pub fn run_shard(
    spec: &SweepSpec,
    shard: Shard,
    dir: &Path,
    retry_failed: bool,
    on_done: &(dyn Fn(&PointFile, usize, usize) + Sync),
) -> Result<ShardSummary, SweepError> {
    run_points(spec, shard, None, dir, retry_failed, on_done)
}

/// As [`run_shard`], but for the single point `only` when given (`--point
/// I`, one job per point for workflow engines); the shard is then ignored.
///
/// # Errors
/// As [`run_shard`]; [`SweepError::Invalid`] `--point` for an index past
/// the last point.
pub fn run_points(
    spec: &SweepSpec,
    shard: Shard,
    only: Option<usize>,
    dir: &Path,
    retry_failed: bool,
    on_done: &(dyn Fn(&PointFile, usize, usize) + Sync),
) -> Result<ShardSummary, SweepError> {
    spec.validate()?;
    let points = spec.points()?;
    let total = points.len();
    let digest = prepare_dir(dir, spec, total)?;
    let mine = match only {
        Some(i) if i >= total => {
            return Err(SweepError::Invalid(crate::InvalidParameter::new(
                crate::Param::Point,
                i,
                format!("a point index 0 ≤ I < {total} (the sweep lists its points)"),
            )));
        }
        Some(i) => vec![i],
        None => shard.owned(&points, spec.warmup_cpp + spec.cpp),
    };
    let owned: Vec<&Point> = mine.iter().map(|&i| &points[i]).collect();
    let mut todo = Vec::new();
    let mut failed_before = 0;
    for p in &owned {
        match read_point(dir, &digest, p.index) {
            Some(pf) if pf.record.status == "ok" || !retry_failed => {
                if pf.record.status != "ok" {
                    failed_before += 1;
                }
            }
            _ => todo.push(*p),
        }
    }
    let skipped = owned.len() - todo.len();
    let n_todo = todo.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<Result<bool, SweepError>> = todo
        .par_iter()
        .map(|p| {
            let pf = run_point(spec, &digest, p);
            let text = serde_json::to_string_pretty(&pf).expect("serialisable") + "\n";
            atomic(&point_path(dir, p.index), text.as_bytes())?;
            let k = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
            on_done(&pf, k, n_todo);
            Ok(pf.record.status != "ok")
        })
        .collect();
    let mut failed = failed_before;
    for r in results {
        if r? {
            failed += 1;
        }
    }
    let complete = (0..total).all(|i| read_point(dir, &digest, i).is_some());
    Ok(ShardSummary {
        total,
        owned: owned.len(),
        skipped,
        ran: n_todo,
        failed,
        complete,
    })
}
