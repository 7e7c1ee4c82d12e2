//! Merging shard directories into the single-machine output, and the
//! P_1-maximum classification of each grid point.
//!
//! The merged output (`results.jsonl`) is one line per point, sorted by
//! point index, each line the compact JSON of the point's deterministic
//! record (run times excluded; they go to a separate `timing.csv`). A
//! single-machine run writes the same file through the same function, so
//! merge(shards) and the single run agree byte for byte.
use super::SweepError;
use super::run::{DirHeader, PointFile, PointRecord, read_header};
use std::path::Path;

/// Every point of a sweep gathered from one or more directories.
#[derive(Debug, Clone)]
pub struct Merged {
    /// The common header.
    pub header: DirHeader,
    /// One file per point, by index.
    pub points: Vec<PointFile>,
}

/// Gather the points of `dirs` (shard outputs of one sweep).
///
/// # Errors
/// [`SweepError::Invalid`] (`DIR`) for no directories or directories of
/// different sweeps; [`SweepError::Conflict`] when two directories hold
/// different records for one point; [`SweepError::Incomplete`] when some
/// points are in none of them; [`SweepError::Io`] / [`SweepError::NotASweep`].
pub fn gather(dirs: &[&Path]) -> Result<Merged, SweepError> {
    let Some(first) = dirs.first() else {
        return Err(crate::InvalidParameter::new(
            "DIR",
            "none",
            "at least one sweep output directory",
        )
        .into());
    };
    if let Some(d) = dirs.iter().find(|d| !d.is_dir()) {
        return Err(crate::InvalidParameter::new(
            "DIR",
            d.display(),
            "an existing sweep output folder (written by `validate sweep`)",
        )
        .into());
    }
    let header = read_header(first)?;
    if header.points > super::spec::MAX_POINTS {
        return Err(crate::InvalidParameter::new(
            "DIR",
            first.display(),
            format!(
                "a sweep folder whose header counts at most {} points (it says {})",
                super::spec::MAX_POINTS,
                header.points
            ),
        )
        .into());
    }
    for d in &dirs[1..] {
        let h = read_header(d)?;
        if h.spec_sha256 != header.spec_sha256 {
            return Err(crate::InvalidParameter::new(
                "DIR",
                d.display(),
                format!(
                    "directories of one sweep (spec SHA-256 {} ≠ {} of {})",
                    h.spec_sha256,
                    header.spec_sha256,
                    first.display()
                ),
            )
            .into());
        }
    }
    let mut points = Vec::with_capacity(header.points);
    let mut missing = Vec::new();
    let mut corrupt: Option<String> = None;
    for i in 0..header.points {
        let mut found: Option<PointFile> = None;
        for d in dirs {
            let pf = match super::run::check_point_file(d, &header.spec_sha256, i) {
                Ok(pf) => pf,
                Err(why) => {
                    corrupt.get_or_insert(why);
                    None
                }
            };
            if let Some(pf) = pf {
                match &found {
                    Some(prev) if prev.record != pf.record => {
                        return Err(SweepError::Conflict {
                            index: i,
                            dir: d.display().to_string(),
                        });
                    }
                    Some(_) => {}
                    None => found = Some(pf),
                }
            }
        }
        match found {
            Some(pf) => points.push(pf),
            None => missing.push(i),
        }
    }
    if let Some(why) = corrupt.filter(|_| !missing.is_empty()) {
        // A point with a damaged file and no good copy: say so, not
        // "missing".
        return Err(crate::InvalidParameter::new(
            "DIR",
            why,
            format!(
                "point files that parse ({} of {} points have no valid file; rerun them with `validate sweep` on that folder)",
                missing.len(),
                header.points
            ),
        )
        .into());
    }
    if !missing.is_empty() {
        return Err(SweepError::Incomplete {
            missing: missing.len(),
            total: header.points,
            first: missing
                .iter()
                .take(10)
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    Ok(Merged { header, points })
}

impl Merged {
    /// The bytes of `results.jsonl`: one compact JSON record per line, by index.
    pub fn results_jsonl(&self) -> Vec<u8> {
        let mut s = String::new();
        for p in &self.points {
            s.push_str(&serde_json::to_string(&p.record).expect("serialisable"));
            s.push('\n');
        }
        s.into_bytes()
    }

    /// `timing.csv` in the crate's dialect ([`crate::table`]):
    /// `index [1],omega [1],n [disks],seed [1],status,seconds [s]`, the
    /// spec's name, SHA-256 and `meta` in the sidecar.
    pub fn timing_table(&self, meta: &[(&str, String)]) -> crate::table::TableFile {
        use crate::table::num;
        let rows: Vec<Vec<String>> = self
            .points
            .iter()
            .map(|p| {
                let r = &p.record;
                vec![
                    r.index.to_string(),
                    num(Some(r.omega)),
                    r.n.to_string(),
                    r.seed.to_string(),
                    r.status.clone(),
                    format!("{:.3}", p.seconds),
                ]
            })
            .collect();
        let mut m: Vec<(&str, String)> = self.meta();
        m.extend(meta.iter().cloned());
        crate::table::described(
            "wall-clock seconds of every point (not byte-reproducible)",
            &m,
            &[
                "index [1]",
                "omega [1]",
                "n [disks]",
                "seed [1]",
                "status",
                "seconds [s]",
            ],
            &rows,
        )
    }

    /// The sidecar entries every merged table carries: the sweep's name,
    /// the SHA-256 of its canonical spec and the spec itself.
    pub fn meta(&self) -> Vec<(&'static str, String)> {
        vec![
            ("sweep", self.header.spec.name.clone()),
            ("spec_sha256", self.header.spec_sha256.clone()),
            (
                "spec",
                serde_json::to_string(&self.header.spec).unwrap_or_default(),
            ),
        ]
    }

    /// The records, by index.
    pub fn records(&self) -> Vec<&PointRecord> {
        self.points.iter().map(|p| &p.record).collect()
    }
}

/// The class of a grid point from its seeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// Every successful seed has its P_1 maximum at zero.
    Annular,
    /// Every successful seed has its P_1 maximum away from zero.
    PhaseSeparated,
    /// The seeds disagree.
    Uncertain,
    /// No seed gave a P_1.
    Failed,
}

impl Class {
    /// Name in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Class::Annular => "annular",
            Class::PhaseSeparated => "phase_separated",
            Class::Uncertain => "uncertain",
            Class::Failed => "failed",
        }
    }
}

/// One grid point (Ω, N) over its seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Classified {
    /// Ω.
    pub omega: f64,
    /// N.
    pub n: usize,
    /// f.
    pub f: f64,
    /// Seeds run.
    pub seeds: usize,
    /// Seeds with the maximum at zero.
    pub annular: usize,
    /// Seeds with the maximum away from zero.
    pub phase_separated: usize,
    /// Seeds without a P_1 (failed run or no `p1` result).
    pub failed: usize,
    /// The verdict.
    pub class: Class,
    /// Mean over seeds of the P_1 maximum location.
    pub max_location: f64,
    /// Mean over seeds of the width at half maximum.
    pub width_half_max: f64,
    /// Mean over seeds of ⟨A_1²⟩/a_0².
    pub a1_mean: f64,
    /// Whether every seed's bin width resolves an annular state (w ≥ 8/N).
    pub resolved: bool,
}

/// Classify every (Ω, N) by the P_1-maximum criterion (paper Sec. III:
/// maximum at zero → annular, away from zero → phase separated; seeds that
/// disagree → uncertain), in order of first appearance (point index order).
pub fn classify(records: &[&PointRecord]) -> Vec<Classified> {
    let mut out: Vec<Classified> = Vec::new();
    let mut sums: Vec<[f64; 3]> = Vec::new();
    for r in records {
        let pos = match out.iter().position(|c| c.omega == r.omega && c.n == r.n) {
            Some(i) => i,
            None => {
                out.push(Classified {
                    omega: r.omega,
                    n: r.n,
                    f: r.f,
                    seeds: 0,
                    annular: 0,
                    phase_separated: 0,
                    failed: 0,
                    class: Class::Failed,
                    max_location: f64::NAN,
                    width_half_max: f64::NAN,
                    a1_mean: f64::NAN,
                    resolved: true,
                });
                sums.push([0.0; 3]);
                out.len() - 1
            }
        };
        let c = &mut out[pos];
        c.seeds += 1;
        let p1 = r.result.as_ref().and_then(|v| v.pointer("/observables/p1"));
        let fields = p1.and_then(|p| {
            Some((
                p.get("max_at_zero")?.as_bool()?,
                p.get("max_location")?.as_f64()?,
                p.get("width_half_max")?.as_f64()?,
                p.pointer("/mean/value")?.as_f64()?,
                p.get("bin_width_resolves_annular")?.as_bool()?,
            ))
        });
        match fields {
            Some((at_zero, loc, width, mean, resolved)) => {
                if at_zero {
                    c.annular += 1;
                } else {
                    c.phase_separated += 1;
                }
                c.resolved &= resolved;
                let s = &mut sums[pos];
                s[0] += loc;
                s[1] += width;
                s[2] += mean;
            }
            None => c.failed += 1,
        }
    }
    for (c, s) in out.iter_mut().zip(&sums) {
        let ok = (c.annular + c.phase_separated) as f64;
        c.class = match (c.annular, c.phase_separated) {
            (0, 0) => Class::Failed,
            (_, 0) => Class::Annular,
            (0, _) => Class::PhaseSeparated,
            _ => Class::Uncertain,
        };
        if ok > 0.0 {
            c.max_location = s[0] / ok;
            c.width_half_max = s[1] / ok;
            c.a1_mean = s[2] / ok;
        }
    }
    out
}

/// The column names of the classification table (`classification.csv`,
/// `fig8_points.csv`).
pub const CLASSIFICATION_COLUMNS: [&str; 12] = [
    "omega [1]",
    "n [disks]",
    "f [1]",
    "seeds [1]",
    "annular [1]",
    "phase_separated [1]",
    "failed [1]",
    "classification",
    "p1_max_location [1]",
    "p1_width_half_max [1]",
    "a1sq_mean [1]",
    "bin_width_resolves_annular",
];

/// The classification in the crate's dialect ([`crate::table`]; columns
/// [`CLASSIFICATION_COLUMNS`], `meta` in the sidecar).
pub fn classification_table(
    rows: &[Classified],
    meta: &[(&str, String)],
) -> crate::table::TableFile {
    use crate::table::num;
    let rows: Vec<Vec<String>> = rows
        .iter()
        .map(|c| {
            vec![
                num(Some(c.omega)),
                c.n.to_string(),
                num(Some(c.f)),
                c.seeds.to_string(),
                c.annular.to_string(),
                c.phase_separated.to_string(),
                c.failed.to_string(),
                c.class.name().to_string(),
                num(Some(c.max_location)),
                num(Some(c.width_half_max)),
                num(Some(c.a1_mean)),
                c.resolved.to_string(),
            ]
        })
        .collect();
    crate::table::described(
        "P_1 classification of every grid point (Omega, N) over its seeds: annular = maximum of P_1 at zero; p1_* and a1sq_mean are means over the seeds with a P_1 (NaN: none)",
        meta,
        &CLASSIFICATION_COLUMNS,
        &rows,
    )
}

/// The classification as CSV bytes (the CSV of [`classification_table`]
/// without provenance).
pub fn classification_csv(rows: &[Classified]) -> Vec<u8> {
    classification_table(rows, &[]).csv
}
