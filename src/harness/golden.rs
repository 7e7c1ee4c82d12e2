//! Golden data: writing (only by `validate bless`), reading, comparing.
//!
//! Layout (documented in VALIDATION.md):
//! * `golden/<scene>.json`: `{"provenance": {...}, "scalars": {name:
//!   {"value", "error", "rule"}}, "texts": {name: text}}` for scalars and
//!   event hashes;
//! * `golden/<scene>__<table>.csv` (or `golden/<scene>.csv` for a table
//!   with an empty name) for curves and profiles, in the dialect of
//!   [`crate::table`]: a header row (`name [unit]`) and the rows, with the
//!   provenance and each column's rule in the sidecar
//!   `golden/<scene>__<table>.csv.json`. Floats are written in Rust's
//!   shortest round-trip form (integral columns as integers), so reading
//!   returns the same bits.
use super::HarnessError;
use super::check::{Check, Reference, Rule, Source, Value};
use super::provenance::Provenance;
use super::scene::{Column, GoldenItem, GoldenRule};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The golden folder of the build tree: `golden/` in the crate root the
/// binary was compiled from (the last place [`resolve`] looks).
pub fn default_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("golden")
}

/// The environment variable naming the golden folder.
pub const GOLDEN_DIR_ENV: &str = "VALIDATE_GOLDEN_DIR";

/// Where the golden folder is looked for, in order: `--golden-dir`, then
/// `$VALIDATE_GOLDEN_DIR`, then `golden/` in the working directory (a
/// checkout, or a copy next to the job script on a cluster), then the
/// build tree ([`default_dir`]). An installed binary (`cargo install`) on
/// a node without the build tree thus finds the data it is given.
pub fn candidates(flag: Option<&Path>) -> Vec<(String, PathBuf)> {
    if let Some(f) = flag {
        return vec![("given".into(), f.to_path_buf())];
    }
    let mut out = Vec::new();
    if let Some(v) = std::env::var_os(GOLDEN_DIR_ENV).filter(|v| !v.is_empty()) {
        return vec![(format!("${GOLDEN_DIR_ENV}"), PathBuf::from(v))];
    }
    out.push(("working directory".into(), PathBuf::from("golden")));
    out.push(("build tree".into(), default_dir()));
    out
}

/// The first existing folder of [`candidates`].
///
/// # Errors
/// [`crate::InvalidParameter`] `--golden-dir` naming every place looked in.
pub fn resolve(flag: Option<&Path>) -> Result<PathBuf, crate::InvalidParameter> {
    let c = candidates(flag);
    if let Some((_, p)) = c.iter().find(|(_, p)| p.is_dir()) {
        return Ok(p.clone());
    }
    let looked: Vec<String> = c
        .iter()
        .map(|(w, p)| format!("{} ({w})", p.display()))
        .collect();
    Err(crate::InvalidParameter::new(
        crate::Param::GoldenDir,
        looked.join(", "),
        format!(
            "an existing golden-data folder: give one, set ${GOLDEN_DIR_ENV}, \
             or run where ./golden exists (a checkout of the repository)"
        ),
    ))
}

/// A stored scalar.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StoredScalar {
    /// Value.
    pub value: f64,
    /// Standard error (0 for deterministic).
    pub error: f64,
    /// The rule it was stored under.
    pub rule: GoldenRule,
}

/// Content of `golden/<scene>.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalarFile {
    /// Where it came from.
    pub provenance: Provenance,
    /// Scalars by name.
    pub scalars: BTreeMap<String, StoredScalar>,
    /// Texts (hashes) by name.
    pub texts: BTreeMap<String, String>,
}

/// A stored table: header names and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredTable {
    /// Column names.
    pub header: Vec<String>,
    /// Columns of values.
    pub columns: Vec<Vec<f64>>,
}

/// File name of a scene's scalar file.
pub fn scalar_path(dir: &Path, scene: &str) -> PathBuf {
    dir.join(format!("{scene}.json"))
}

/// File name of a scene's table.
pub fn table_path(dir: &Path, scene: &str, table: &str) -> PathBuf {
    if table.is_empty() {
        dir.join(format!("{scene}.csv"))
    } else {
        dir.join(format!("{scene}__{table}.csv"))
    }
}

fn rel(dir: &Path, p: &Path) -> String {
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    if dir == default_dir() {
        format!("golden/{name}")
    } else {
        p.display().to_string()
    }
}

/// Read a scalar file.
///
/// # Errors
/// `Io` when missing or unreadable, `CorruptGolden` when unparsable.
pub fn read_scalars(path: &Path) -> Result<ScalarFile, HarnessError> {
    let text = std::fs::read_to_string(path).map_err(|e| HarnessError::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| HarnessError::CorruptGolden {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Read a table: one header row and number rows (the dialect of
/// [`crate::table`]; `#` lines in front, as the first dialect had them,
/// are skipped).
///
/// # Errors
/// `Io` when missing or unreadable, `CorruptGolden` when unparsable.
pub fn read_table(path: &Path) -> Result<StoredTable, HarnessError> {
    let corrupt = |m: String| HarnessError::CorruptGolden {
        path: path.display().to_string(),
        message: m,
    };
    let file = std::fs::File::open(path).map_err(|e| HarnessError::io(path, e))?;
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(file);
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| corrupt(e.to_string()))?
        .iter()
        .map(String::from)
        .collect();
    let mut columns = vec![Vec::new(); header.len()];
    for rec in rdr.records() {
        let rec = rec.map_err(|e| corrupt(e.to_string()))?;
        if rec.len() != header.len() {
            return Err(corrupt(format!(
                "row of {} fields, header has {}",
                rec.len(),
                header.len()
            )));
        }
        for (c, field) in rec.iter().enumerate() {
            columns[c].push(
                field
                    .parse::<f64>()
                    .map_err(|e| corrupt(format!("{field:?}: {e}")))?,
            );
        }
    }
    Ok(StoredTable { header, columns })
}

/// Write a scene's golden items (scalars/texts to JSON, each table to CSV),
/// removing stale files of the scene. Returns the files written.
///
/// # Errors
/// `Io` on any file-system failure.
pub fn write(
    dir: &Path,
    prov: &Provenance,
    items: &[GoldenItem],
) -> Result<Vec<PathBuf>, HarnessError> {
    let scene = &prov.scene;
    for item in items {
        if let GoldenItem::Table { name, columns } = item
            && let Some(c) = columns.iter().find(|c| !crate::table::has_unit(&c.name))
        {
            return Err(HarnessError::ColumnWithoutUnit {
                scene: scene.clone(),
                table: name.clone(),
                column: c.name.clone(),
            });
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| HarnessError::io(dir, e))?;
    let mut written = Vec::new();
    let mut scalars = BTreeMap::new();
    let mut texts = BTreeMap::new();
    for item in items {
        match item {
            GoldenItem::Scalar { name, value, rule } => {
                scalars.insert(
                    name.clone(),
                    StoredScalar {
                        value: value.value,
                        error: value.error,
                        rule: *rule,
                    },
                );
            }
            GoldenItem::Text { name, value } => {
                texts.insert(name.clone(), value.clone());
            }
            GoldenItem::Table { name, columns } => {
                let path = table_path(dir, scene, name);
                write_table(&path, prov, columns)?;
                written.push(crate::table::sidecar_path(&path));
                written.push(path);
            }
        }
    }
    if !scalars.is_empty() || !texts.is_empty() {
        let path = scalar_path(dir, scene);
        let file = ScalarFile {
            provenance: prov.clone(),
            scalars,
            texts,
        };
        let text =
            serde_json::to_string_pretty(&file).map_err(|e| HarnessError::io(&path, e))? + "\n";
        crate::io::write_atomic(&path, text.as_bytes()).map_err(|e| HarnessError::io(&path, e))?;
        written.push(path);
    }
    // Remove files of this scene that were not regenerated.
    for old in scene_files(dir, scene)? {
        if !written.contains(&old) {
            std::fs::remove_file(&old).map_err(|e| HarnessError::io(&old, e))?;
        }
    }
    written.sort();
    Ok(written)
}

/// Existing golden files of `scene` in `dir`, sorted.
///
/// # Errors
/// `Io` when the folder cannot be listed.
pub fn scene_files(dir: &Path, scene: &str) -> Result<Vec<PathBuf>, HarnessError> {
    if !dir.exists() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).map_err(|e| HarnessError::io(dir, e))? {
        let p = e.map_err(|e| HarnessError::io(dir, e))?.path();
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let ours = name == format!("{scene}.json")
            || name == format!("{scene}.csv")
            || name == format!("{scene}.csv.json")
            || (name.starts_with(&format!("{scene}__"))
                && (name.ends_with(".csv") || name.ends_with(".csv.json")));
        if ours {
            out.push(p);
        }
    }
    out.sort();
    Ok(out)
}

fn write_table(path: &Path, prov: &Provenance, columns: &[Column]) -> Result<(), HarnessError> {
    let rules: serde_json::Map<String, serde_json::Value> = columns
        .iter()
        .map(|c| {
            (
                crate::table::ascii_label(&c.name),
                rule_label(c.rule).into(),
            )
        })
        .collect();
    let meta = [
        ("scene", prov.scene.clone()),
        ("parameters", prov.parameters.to_string()),
        (
            "seed",
            prov.seed.map_or("none".to_string(), |x| x.to_string()),
        ),
        ("command", prov.command.clone()),
        ("commit", prov.commit.clone()),
        ("rustc", prov.rustc.clone()),
        ("date", prov.date.clone()),
        ("rules", serde_json::Value::Object(rules).to_string()),
    ];
    let nrows = columns.first().map_or(0, |c| c.values.len());
    let names: Vec<String> = columns.iter().map(|c| c.name.clone()).collect();
    let rows: Vec<Vec<String>> = (0..nrows)
        .map(|r| {
            columns
                .iter()
                .map(|c| {
                    c.values
                        .get(r)
                        .map_or("NaN".to_string(), |v| format!("{v:?}"))
                })
                .collect()
        })
        .collect();
    let t = crate::table::render(&meta, &names, &rows);
    crate::table::write(path, &t).map_err(|e| HarnessError::io(path, e))
}

/// The name of a column without its unit: `gamma_md [1/(d sqrt(m/T_0))]`
/// → `gamma_md`. Stored tables of the first dialect had no units in their
/// names; a column is found under either.
pub fn column_key(name: &str) -> &str {
    name.split_once(" [").map_or(name, |(k, _)| k).trim_end()
}

/// Index of `name` in a stored header: the same name, else a stored name
/// without a unit (first dialect) equal to `name` without its unit. A
/// stored name with another unit does not match.
pub fn find_column(header: &[String], name: &str) -> Option<usize> {
    header.iter().position(|h| h == name).or_else(|| {
        let k = column_key(name);
        header
            .iter()
            .position(|h| !crate::table::has_unit(h) && h == k)
    })
}

/// True if `a` and `b` hold the same values bit for bit (NaN equals NaN).
pub fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(p, q)| p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan()))
}

/// For each golden table of `items` that is stored in `dir`: its name and
/// whether every stored value is bitwise the new one (NaN equals NaN),
/// columns matched by [`find_column`]. What a re-bless that only changes
/// the file layout must show: all true.
pub fn identical_tables(dir: &Path, scene: &str, items: &[GoldenItem]) -> Vec<(String, bool)> {
    let mut out = Vec::new();
    for item in items {
        let GoldenItem::Table { name, columns } = item else {
            continue;
        };
        let Ok(st) = read_table(&table_path(dir, scene, name)) else {
            continue;
        };
        let same = st.header.len() == columns.len()
            && columns.iter().all(|c| {
                find_column(&st.header, &c.name)
                    .is_some_and(|i| same_bits(&st.columns[i], &c.values))
            });
        out.push((name.clone(), same));
    }
    out
}

fn rule_label(r: GoldenRule) -> String {
    match r {
        GoldenRule::Deterministic { rtol } => format!("deterministic(rtol={rtol:e})"),
        GoldenRule::Statistical => "statistical".into(),
        GoldenRule::RecordOnly => "record-only".into(),
    }
}

fn rule_of(r: GoldenRule) -> Option<Rule> {
    match r {
        GoldenRule::Deterministic { rtol } => Some(Rule::SolverRel { rtol }),
        GoldenRule::Statistical => Some(Rule::Sigma {
            k: crate::tol::SIGMA_REGRESSION,
        }),
        GoldenRule::RecordOnly => None,
    }
}

fn missing(name: &str, scene: &str, e: &HarnessError, rule: Rule) -> Check {
    Check::error(
        if name.starts_with("golden ") {
            name.to_string()
        } else {
            format!("golden {name}")
        },
        &format!("{e}; run `validate bless {scene}` and commit golden/"),
        rule,
    )
}

/// The error check of golden scalar or text `name` (`what`: "value",
/// "text") that the scene's golden file `file` does not hold.
fn absent(what: &str, name: &str, file: &Path, scene: &str, rule: Rule) -> Check {
    Check::error(
        format!("golden {name}"),
        &format!(
            "no golden {what} {name:?} in {}; run `validate bless {scene}`",
            file.display()
        ),
        rule,
    )
}

/// Compare a scene's golden items with the stored golden data in `dir`:
/// one check per scalar, text and compared table column. Missing or
/// corrupt golden data is an `Error` check (never a silent pass).
pub fn compare(dir: &Path, scene: &str, items: &[GoldenItem]) -> Vec<Check> {
    let mut checks = Vec::new();
    let spath = scalar_path(dir, scene);
    let needs_scalars = items
        .iter()
        .any(|i| matches!(i, GoldenItem::Scalar { .. } | GoldenItem::Text { .. }));
    let scalars = if needs_scalars {
        Some(read_scalars(&spath))
    } else {
        None
    };
    let src = Source::Golden(rel(dir, &spath));
    for item in items {
        match item {
            GoldenItem::Scalar { name, value, rule } => {
                let Some(r) = rule_of(*rule) else { continue };
                match scalars.as_ref().expect("loaded when needed") {
                    Err(e) => checks.push(missing(name, scene, e, r)),
                    Ok(file) => match file.scalars.get(name) {
                        None => checks.push(absent("value", name, &spath, scene, r)),
                        Some(g) => checks.push(Check::golden(
                            format!("golden {name}"),
                            *value,
                            Reference {
                                value: Value::new(g.value, g.error),
                                source: src.clone(),
                            },
                            r,
                        )),
                    },
                }
            }
            GoldenItem::Text { name, value } => match scalars.as_ref().expect("loaded when needed")
            {
                Err(e) => checks.push(missing(name, scene, e, Rule::Exact)),
                Ok(file) => match file.texts.get(name) {
                    None => checks.push(absent("text", name, &spath, scene, Rule::Exact)),
                    Some(g) => checks.push(Check::golden_text(
                        format!("golden {name}"),
                        value,
                        g,
                        &rel(dir, &spath),
                    )),
                },
            },
            GoldenItem::Table { name, columns } => {
                let tpath = table_path(dir, scene, name);
                let tsrc = Source::Golden(rel(dir, &tpath));
                let stored = read_table(&tpath);
                for col in columns {
                    let Some(r) = rule_of(col.rule) else { continue };
                    // Check names without the unit: the same on every
                    // dialect (findings and reports refer to them).
                    let key = column_key(&col.name);
                    let cname = if name.is_empty() {
                        format!("golden {key}")
                    } else {
                        format!("golden {name}.{key}")
                    };
                    let st = match &stored {
                        Err(e) => {
                            checks.push(missing(&cname, scene, e, r));
                            continue;
                        }
                        Ok(t) => t,
                    };
                    checks.push(compare_column(&cname, col, columns, st, &tsrc, r));
                }
            }
        }
    }
    checks
}

/// Worst-row comparison of one column with its stored counterpart.
fn compare_column(
    cname: &str,
    col: &Column,
    all: &[Column],
    st: &StoredTable,
    src: &Source,
    rule: Rule,
) -> Check {
    let Some(ci) = find_column(&st.header, &col.name) else {
        return Check::error(
            cname,
            &format!("column {:?} not in golden table", col.name),
            rule,
        );
    };
    let old = &st.columns[ci];
    if old.len() != col.values.len() {
        let mut c = Check::golden(
            cname,
            Value::exact(col.values.len() as f64),
            Reference {
                value: Value::exact(old.len() as f64),
                source: src.clone(),
            },
            Rule::Roundoff,
        );
        c.message = Some("number of rows changed".into());
        return c;
    }
    let new_err = col
        .error_column
        .and_then(|e| all.get(e))
        .map(|c| c.values.clone());
    let old_err = col
        .error_column
        .and_then(|e| all.get(e))
        .and_then(|c| find_column(&st.header, &c.name))
        .map(|k| st.columns[k].clone());
    // Pick the row with the largest normalised deviation.
    let mut worst: Option<Check> = None;
    let mut worst_score = -1.0;
    for i in 0..old.len() {
        // No estimate at bless time and none now (e.g. a mode without a
        // linear window, stored as NaN): the same outcome, not compared.
        // A NaN on one side only is compared, and is an ERROR.
        if old[i].is_nan() && col.values[i].is_nan() {
            continue;
        }
        let m = Value::new(col.values[i], new_err.as_ref().map_or(0.0, |e| e[i]));
        let g = Value::new(old[i], old_err.as_ref().map_or(0.0, |e| e[i]));
        let c = Check::golden(
            cname,
            m,
            Reference {
                value: g,
                source: src.clone(),
            },
            rule.clone(),
        );
        let score = match c.deviation {
            _ if c.outcome != super::check::Outcome::Pass => f64::INFINITY,
            Some(super::check::Deviation::Sigma(s)) => s,
            Some(super::check::Deviation::Relative(r)) => r,
            _ => 0.0,
        };
        if score > worst_score || worst.is_none() {
            worst_score = score;
            let mut c = c;
            if c.outcome != super::check::Outcome::Pass {
                c.message = Some(format!("worst of {} rows: row {i}", old.len()));
            }
            worst = Some(c);
        }
        if score.is_infinite() {
            break;
        }
    }
    worst.unwrap_or_else(|| Check::error(cname, &"empty golden table", rule))
}
