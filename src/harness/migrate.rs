//! `validate bless --migrate-dialect`: golden tables of the first CSV
//! dialect (`# key: value` provenance lines, column names without units)
//! rewritten in the dialect of [`crate::table`] without running anything.
//!
//! The values are copied (parsed and written in the shortest round-trip
//! form, so every value keeps its bits; the rewritten file is read back and
//! compared before the next one is touched). Each column gets its unit from
//! [`legacy_unit`], the units the scenes now write; the comparison of a
//! dialect-2 table matches column names exactly, so a unit here that
//! differs from the scene's shows up as an ERROR the next time the scene
//! runs. The provenance of the original blessing (scene, parameters, seed,
//! command with its paths made relative to the repository, commit, date)
//! is kept; a `migrated` entry records the migration.
use super::HarnessError;
use super::golden::{StoredTable, column_key, read_table, same_bits};
use std::path::{Path, PathBuf};

/// The unit of column `name` of golden table file `file` (e.g.
/// `md_profile_fig1_full__profile.csv`) as the scenes write it: length
/// d, time d√(m/T_0), rates √(T_0/m)/d, densities in n_c, pressures in n_c
/// T_w, temperatures in T_0 or T_w, `[1]` for a pure number.
pub fn legacy_unit(file: &str, name: &str) -> &'static str {
    const TIME: &str = "d sqrt(m/T_0)";
    const RATE: &str = "sqrt(T_0/m)/d";
    let md = file.starts_with("md_");
    match name {
        "r" if file.starts_with("hydro_annular") => "R_int",
        "r" | "r_int" | "width" if md => "d",
        "n" if md => "disks",
        "density" | "density_err" if file.starts_with("md_equilibrium") => "n_c",
        "density_md" | "density_md_err" | "density_hydro_mapped" | "density_hydro_nominal" => "n_c",
        "temperature" | "temperature_err" => "T_0",
        "q" | "q_err" if file.starts_with("md_kappa") => "T_0 sqrt(T_0/m)/d",
        "gamma" | "gamma_max" | "gamma_hydro_ideal" | "gamma_hydro_jump" | "gamma_md"
        | "gamma_md_err" => RATE,
        "window_from"
        | "window_to"
        | "hydro_inv_gamma0"
        | "hydro_inv_gamma0_jump"
        | "tau_md"
        | "tau_md_err" => TIME,
        "p_c" => "n_c T_w",
        n if n.starts_with("pressure_") => "n_c T_w",
        "t_gas_wall_md" | "t_gas_wall_md_err" | "t_jump_predicted" => "T_w",
        "value" | "reference" if file.starts_with("hydro_work_precision") => "unit of the quantity",
        "seconds" => "s",
        _ => "1",
    }
}

/// The `# key: value` lines at the top of a first-dialect file.
fn legacy_meta(text: &str) -> Vec<(String, String)> {
    text.lines()
        .take_while(|l| l.starts_with('#'))
        .filter_map(|l| l[1..].split_once(':'))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .collect()
}

/// True if the values of `a` and `b` are the same bits (NaN equals NaN),
/// column by column.
fn same_values(a: &StoredTable, b: &StoredTable) -> bool {
    a.columns.len() == b.columns.len()
        && a.columns
            .iter()
            .zip(&b.columns)
            .all(|(x, y)| same_bits(x, y))
}

/// Rewrite one first-dialect golden table at `path` in place (CSV and
/// sidecar); `migration` is the `migrated` entry. Returns false if the file
/// is already in the new dialect (nothing written).
///
/// # Errors
/// `Io`/`CorruptGolden` when reading or writing fails, `CorruptGolden` if
/// the rewritten file does not read back to the same values.
pub fn migrate_table(path: &Path, migration: &str) -> Result<bool, HarnessError> {
    let text = std::fs::read_to_string(path).map_err(|e| HarnessError::io(path, e))?;
    if !text.starts_with('#') {
        return Ok(false);
    }
    let file = path
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().to_string());
    let old = read_table(path)?;
    let mut meta: Vec<(String, String)> = Vec::new();
    let mut rules = serde_json::Map::new();
    let names: Vec<String> = old
        .header
        .iter()
        .map(|h| {
            if crate::table::has_unit(h) {
                h.clone()
            } else {
                format!("{h} [{}]", legacy_unit(&file, h))
            }
        })
        .collect();
    for (k, v) in legacy_meta(&text) {
        if k == "rules" {
            for r in v.split_whitespace() {
                if let Some((c, rule)) = r.split_once('=') {
                    let new = names
                        .iter()
                        .find(|n| column_key(n) == column_key(c))
                        .cloned()
                        .unwrap_or_else(|| c.to_string());
                    rules.insert(new, rule.into());
                }
            }
        } else if k == "command" {
            // Paths relative to the repository, as new blessings record them.
            let args: Vec<String> = v.split_whitespace().map(String::from).collect();
            let root = Path::new(env!("CARGO_MANIFEST_DIR"));
            meta.push((k, super::provenance::portable_command(&args, root)));
        } else {
            meta.push((k, v));
        }
    }
    meta.push(("rules".into(), serde_json::Value::Object(rules).to_string()));
    meta.push(("migrated".into(), migration.to_string()));
    let rows: Vec<Vec<String>> = (0..old.columns.first().map_or(0, Vec::len))
        .map(|r| old.columns.iter().map(|c| format!("{:?}", c[r])).collect())
        .collect();
    let m: Vec<(&str, String)> = meta.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
    let t = crate::table::render(&m, &names, &rows);
    crate::table::write(path, &t).map_err(|e| HarnessError::io(path, e))?;
    let back = read_table(path)?;
    if !same_values(&old, &back) || back.header != names {
        return Err(HarnessError::CorruptGolden {
            path: path.display().to_string(),
            message: "the rewritten table does not read back to the same values".into(),
        });
    }
    Ok(true)
}

/// Rewrite every first-dialect golden table in `dir`, and make the bless
/// commands of its scalar files portable; the files rewritten.
///
/// # Errors
/// As [`migrate_table`]; the folder cannot be listed.
pub fn migrate_dir(dir: &Path, migration: &str) -> Result<Vec<PathBuf>, HarnessError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| HarnessError::io(dir, e))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    let mut done = Vec::new();
    for p in files {
        if migrate_table(&p, migration)? {
            done.push(p);
        }
    }
    let mut scalars: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| HarnessError::io(dir, e))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            let n = p
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().to_string());
            n.ends_with(".json") && !n.ends_with(".csv.json") && !n.starts_with("findings")
        })
        .collect();
    scalars.sort();
    for p in scalars {
        if portable_scalar_command(&p)? {
            done.push(p);
        }
    }
    Ok(done)
}

/// Make the bless command in the provenance of the golden scalar file at
/// `path` portable (paths relative to the repository); values untouched
/// (read back and compared). Returns true if the file changed.
///
/// # Errors
/// As [`migrate_table`].
pub fn portable_scalar_command(path: &Path) -> Result<bool, HarnessError> {
    let mut f = super::golden::read_scalars(path)?;
    let args: Vec<String> = f
        .provenance
        .command
        .split_whitespace()
        .map(String::from)
        .collect();
    let cmd = super::provenance::portable_command(&args, Path::new(env!("CARGO_MANIFEST_DIR")));
    if cmd == f.provenance.command {
        return Ok(false);
    }
    let before = f.clone();
    f.provenance.command = cmd;
    let text = serde_json::to_string_pretty(&f).map_err(|e| HarnessError::io(path, e))? + "\n";
    crate::io::write_atomic(path, text.as_bytes()).map_err(|e| HarnessError::io(path, e))?;
    let back = super::golden::read_scalars(path)?;
    let same = back.scalars.len() == before.scalars.len()
        && back
            .scalars
            .iter()
            .zip(&before.scalars)
            .all(|((ka, a), (kb, b))| {
                ka == kb
                    && a.value.to_bits() == b.value.to_bits()
                    && a.error.to_bits() == b.error.to_bits()
            })
        && back.texts == before.texts;
    if !same {
        return Err(HarnessError::CorruptGolden {
            path: path.display().to_string(),
            message: "the rewritten scalar file does not read back to the same values".into(),
        });
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_dialect_table_keeps_its_values_and_provenance() {
        let dir = std::env::temp_dir().join(format!("ga-migrate-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("md_quench_full__dispersion_r172.csv");
        let legacy = "# scene: md_quench_full\n# parameters: {\"n\":3}\n# seed: 7\n# command: validate bless x\n# commit: abc\n# rules: k=record-only gamma_md=statistical\nk,gamma_md\n1.0,0.1\n2.0,NaN\n3.0,-2.5e-5\n";
        std::fs::write(&p, legacy).unwrap();
        let before = read_table(&p).unwrap();
        assert!(migrate_table(&p, "by test").unwrap());
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(
            text,
            "k [1],gamma_md [sqrt(T_0/m)/d]\n1,0.1\n2,NaN\n3,-2.5e-5\n"
        );
        let after = read_table(&p).unwrap();
        assert!(same_values(&before, &after));
        let j: serde_json::Value =
            serde_json::from_slice(&std::fs::read(crate::table::sidecar_path(&p)).unwrap())
                .unwrap();
        assert_eq!(j["meta"]["commit"], "abc");
        assert_eq!(j["meta"]["parameters"]["n"], 3);
        assert_eq!(
            j["meta"]["rules"]["gamma_md [sqrt(T_0/m)/d]"],
            "statistical"
        );
        assert_eq!(j["meta"]["migrated"], "by test");
        // A second run finds nothing to do.
        assert!(!migrate_table(&p, "again").unwrap());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
