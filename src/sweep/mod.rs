//! Parameter sweeps of MD runs: a TOML/JSON spec, deterministic shards,
//! resume, and a merge that reproduces the single-machine output byte for
//! byte (issue 5).
//!
//! | module | what |
//! |---|---|
//! | [`spec`] | the spec file, its validation, the enumeration of points, shards |
//! | [`run`] | running a shard into a directory, one atomic file per point, resume |
//! | [`merge`] | gathering shard directories, `results.jsonl`, P_1 classification |
//! | [`phase`] | the Ω–f phase-diagram SVG with the hydrostatic instability borders |
//! | [`figures`] | the paper's hydrostatic figures 2, 3, 4, 9 as SVG + CSV |
//!
//! Byte-identity contract: `results.jsonl` (and `classification.csv`)
//! depend only on the spec; run times are kept apart in `timing.csv`.
pub mod figures;
pub mod merge;
pub mod phase;
pub mod run;
pub mod spec;

pub use merge::{Class, Classified, Merged, classify, gather};
pub use run::{PointFile, PointRecord, ShardSummary, run_points, run_shard};
pub use spec::{Point, Shard, SweepSpec, balance, expected_cost};

use std::path::{Path, PathBuf};

/// Why a sweep, merge or figure failed.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// Bad input (exit code 2).
    #[error(transparent)]
    Invalid(#[from] crate::InvalidParameter),
    /// File-system error.
    #[error("i/o error on {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// A directory that is not a sweep output.
    #[error("{dir} is not a sweep output directory: {why}")]
    NotASweep {
        /// The directory.
        dir: String,
        /// What is wrong.
        why: String,
    },
    /// Two directories hold different records for one point.
    #[error(
        "point {index}: {dir} holds a record different from an earlier directory's (same spec, different result: not reproducible?)"
    )]
    Conflict {
        /// Point index.
        index: usize,
        /// The second directory.
        dir: String,
    },
    /// Points missing from every directory.
    #[error(
        "{missing} of {total} points are missing (first: {first}); run the remaining shards or resume"
    )]
    Incomplete {
        /// How many.
        missing: usize,
        /// Of how many.
        total: usize,
        /// The first few indices.
        first: String,
    },
    /// A hydrostatic computation of a figure failed.
    #[error(transparent)]
    Hydro(#[from] crate::hydro::HydroError),
    /// Drawing an SVG failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The file.
        path: String,
        /// The backend's message.
        message: String,
    },
}

impl SweepError {
    /// True for bad input (exit code 2).
    pub fn is_invalid_input(&self) -> bool {
        match self {
            SweepError::Invalid(_) => true,
            SweepError::Hydro(e) => e.is_invalid_input(),
            _ => false,
        }
    }

    /// The offending input, when the error is one.
    pub fn invalid_parameter(&self) -> Option<&crate::InvalidParameter> {
        match self {
            SweepError::Invalid(p) => Some(p),
            SweepError::Hydro(e) => e.invalid_parameter(),
            _ => None,
        }
    }
}

/// Write `data` to `path` atomically (temp + rename).
///
/// # Errors
/// [`SweepError::Io`].
pub fn write_file(path: &Path, data: &[u8]) -> Result<(), SweepError> {
    crate::io::write_atomic(path, data).map_err(|source| SweepError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Write a table of the crate's dialect and its sidecar (atomically).
///
/// # Errors
/// [`SweepError::Io`] naming the file.
pub fn write_table(path: &Path, t: &crate::table::TableFile) -> Result<(), SweepError> {
    crate::table::write(path, t).map_err(|source| SweepError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Write the merged outputs of a complete sweep: `out` (results.jsonl
/// bytes), `timing.csv` and, if the spec observes `p1`,
/// `classification.csv`, the last two beside `out`. Returns the
/// classification (empty without `p1`).
///
/// # Errors
/// [`SweepError::Io`].
pub fn write_merged(m: &Merged, out: &Path) -> Result<Vec<Classified>, SweepError> {
    let side = merged_side_files(out);
    let has_p1 = m.header.spec.observables.iter().any(|o| o == "p1");
    let rows = if has_p1 {
        classify(&m.records())
    } else {
        Vec::new()
    };
    // Every file is attempted; the first failure is returned.
    let mut result = write_file(out, &m.results_jsonl());
    if let [timing, classification] = side.as_slice() {
        let meta = [("commit", crate::harness::provenance::commit())];
        result = result.and(write_table(timing, &m.timing_table(&meta)));
        if has_p1 {
            let mut cm = m.meta();
            cm.extend(meta.iter().cloned());
            result = result.and(write_table(
                classification,
                &merge::classification_table(&rows, &cm),
            ));
        }
    }
    result.map(|()| rows)
}

/// The files written beside a merged `out`: `timing.csv` and
/// `classification.csv` in its folder (each with its `NAME.csv.json`
/// sidecar, [`crate::table::sidecar_path`]); none when `out` is standard output
/// (`-`) or a device or FIFO (no file is created beside a device).
pub fn merged_side_files(out: &Path) -> Vec<PathBuf> {
    if crate::io::is_stdout(out) {
        return Vec::new();
    }
    let target = crate::io::resolve(out).unwrap_or_else(|_| out.to_path_buf());
    if crate::io::target_kind(&target) == crate::io::TargetKind::Special {
        return Vec::new();
    }
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    vec![dir.join("timing.csv"), dir.join("classification.csv")]
}
