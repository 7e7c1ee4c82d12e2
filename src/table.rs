//! The one CSV dialect of every table this crate writes: golden tables,
//! report plot data and tables, `validate figures`, `md run --csv`, the
//! hydro, growth, compare-hydro and sweep CSVs.
//!
//! ```text
//! NAME.csv        col_a [unit],col_b [unit],label   one header row, ASCII only
//!                 1.5,0.25,main                      data rows, nothing else
//! NAME.csv.json   {"dialect": …, "meta": {provenance, title, axes, rules},
//!                  "columns": [...]}
//! ```
//! * `pandas.read_csv("NAME.csv")` loads it with no arguments.
//! * Column names are ASCII ([`ascii_label`] turns the plot labels'
//!   `A_1²/a_0²`, `Ω`, `−`, `⟨⟩` into `A_1^2/a_0^2`, `Omega`, `-`, `<>`),
//!   so that `df["n/n_c [1]"]` can be typed on any keyboard.
//! * Every number column has its unit in its name (`name [unit]`; `[1]`
//!   for a pure number); text columns (labels, classes) have none.
//! * Numbers in Rust's shortest round-trip form; a column whose values are
//!   all integral is written as integers (`3`, not `3.0`).
//! * Empty field = no value (pandas reads NaN).
use std::fmt::Write as _;

/// `label` with every non-ASCII character replaced by an ASCII spelling
/// (superscripts `^2`, Greek letters by name, `−` → `-`, `⟨⟩` → `<>`,
/// `≤` → `<=`, subscript digits `_0`…); anything unknown becomes `?`.
pub fn ascii_label(label: &str) -> String {
    let mut s = String::with_capacity(label.len());
    for c in label.chars() {
        if c.is_ascii() {
            s.push(c);
            continue;
        }
        let r: &str = match c {
            '²' => "^2",
            '³' => "^3",
            '¹' => "^1",
            '⁰' => "^0",
            '⁻' => "^-",
            '½' => "1/2",
            '−' | '–' | '‐' => "-",
            '—' => "--",
            '×' => "x",
            '·' | '⋅' => "*",
            '≤' => "<=",
            '≥' => ">=",
            '≈' => "~",
            '≠' => "!=",
            '±' => "+/-",
            '⟨' => "<",
            '⟩' => ">",
            '√' => "sqrt",
            '∞' => "inf",
            '∝' => "~",
            '′' => "'",
            'Ω' => "Omega",
            'Λ' => "Lambda",
            'Δ' => "Delta",
            'Γ' => "Gamma",
            'Σ' => "Sigma",
            'Φ' => "Phi",
            'α' => "alpha",
            'β' => "beta",
            'γ' => "gamma",
            'δ' => "delta",
            'ε' => "epsilon",
            'ζ' => "zeta",
            'η' => "eta",
            'θ' => "theta",
            'κ' => "kappa",
            'λ' => "lambda",
            'μ' => "mu",
            'ν' => "nu",
            'ξ' => "xi",
            'π' => "pi",
            'ρ' => "rho",
            'σ' => "sigma",
            'τ' => "tau",
            'φ' => "phi",
            'χ' => "chi",
            'ψ' => "psi",
            'ω' => "omega",
            'é' => "e",
            '₀'..='₉' => {
                let _ = write!(s, "_{}", c as u32 - '₀' as u32);
                continue;
            }
            _ => "?",
        };
        s.push_str(r);
    }
    s
}

/// One CSV field: quoted when it holds a comma, a quote or a line break.
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A number in the dialect: shortest round-trip, empty for `None`, `NaN`
/// and infinities written as Rust does (`NaN`, `inf`).
pub fn num(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:?}"))
}

/// One table of the dialect: the CSV itself and its JSON sidecar.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TableFile {
    /// The CSV: one header row, then the rows; nothing else.
    pub csv: Vec<u8>,
    /// `NAME.csv.json`: the provenance and the column names.
    pub sidecar: Vec<u8>,
}

/// What a sidecar says it is (its `dialect` field).
pub const DIALECT: &str = "granular-annulus table 2: the CSV beside this file has one header row (units in the column names: `name [unit]`, `[1]` for a pure number; text columns have none) and data rows only; its provenance is here";

/// The sidecar's path: `NAME.csv` → `NAME.csv.json`.
pub fn sidecar_path(csv: &std::path::Path) -> std::path::PathBuf {
    let mut s = csv.as_os_str().to_owned();
    s.push(".json");
    std::path::PathBuf::from(s)
}

/// True if a column name carries a unit: a `[...]` in it (`r [d]`,
/// `k [1]`, `gamma/gamma_max [1] (hydro)`).
pub fn has_unit(name: &str) -> bool {
    name.find('[').is_some_and(|i| name[i..].contains(']'))
}

/// The `[unit]` part of a label, ASCII (`Λ [1]` → `[1]`, `γ/γ_max [1]
/// (hydro)` → `[1]`); `None` if it names none.
pub fn unit_of(label: &str) -> Option<String> {
    let l = ascii_label(label);
    let i = l.find('[')?;
    let j = l[i..].find(']')?;
    Some(l[i..=i + j].to_string())
}

/// A `meta` value as JSON: an object or array given as JSON text is
/// embedded as such (golden parameters), anything else is a string.
fn meta_value(v: &str) -> serde_json::Value {
    let t = v.trim_start();
    if (t.starts_with('{') || t.starts_with('['))
        && let Ok(j) = serde_json::from_str(v)
    {
        return j;
    }
    serde_json::Value::String(v.to_string())
}

/// The sidecar of a table with these `meta` pairs and ASCII column names.
fn sidecar(meta: &[(&str, String)], columns: &[String]) -> Vec<u8> {
    let mut m = serde_json::Map::new();
    for (k, v) in meta {
        m.insert((*k).to_string(), meta_value(v));
    }
    let j = serde_json::json!({
        "dialect": DIALECT,
        "meta": m,
        "columns": columns,
    });
    let mut out = serde_json::to_string_pretty(&j).unwrap_or_default();
    out.push('\n');
    out.into_bytes()
}

/// `field` is a number with an integral value written as Rust writes
/// floats (`3.0`, `-12.0`): the column may then be written as integers.
fn integral_float(field: &str) -> bool {
    field.strip_suffix(".0").is_some_and(plain_integer)
}

/// `field` is written as an integer already (`-12`).
fn plain_integer(field: &str) -> bool {
    let d = field.strip_prefix('-').unwrap_or(field);
    !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit())
}

/// Columns whose every non-empty field is an integral float (`3.0`) are
/// written as integers (`3`), so that `pandas.read_csv` gives them an
/// integer type; the value is the same number.
fn integers_as_integers(rows: &mut [Vec<String>], width: usize) {
    for c in 0..width {
        let mut any = false;
        let all = rows.iter().all(|r| {
            let f = r.get(c).map_or("", String::as_str);
            any |= !f.is_empty();
            f.is_empty() || integral_float(f) || plain_integer(f)
        });
        if !(all && any) {
            continue;
        }
        for r in rows.iter_mut() {
            if let Some(f) = r.get_mut(c)
                && let Some(i) = f.strip_suffix(".0")
            {
                *f = i.to_string();
            }
        }
    }
}

/// A table in the dialect: `columns` (made ASCII) as the one header row,
/// then `rows` (each as many fields as columns; quoted as needed;
/// integral number columns as integers); `meta` goes to the sidecar.
///
/// # Panics
/// Never for the data; a row of the wrong width is a programming error and
/// is refused by `debug_assert`.
pub fn render<S: AsRef<str>>(
    meta: &[(&str, String)],
    columns: &[S],
    rows: &[Vec<String>],
) -> TableFile {
    let head: Vec<String> = columns.iter().map(|c| ascii_label(c.as_ref())).collect();
    let mut rows = rows.to_vec();
    integers_as_integers(&mut rows, head.len());
    let mut s = String::new();
    let quoted: Vec<String> = head.iter().map(|c| field(c)).collect();
    s += &quoted.join(",");
    s.push('\n');
    for r in &rows {
        debug_assert_eq!(r.len(), columns.len(), "row width");
        let fields: Vec<String> = r.iter().map(|f| field(f)).collect();
        s += &fields.join(",");
        s.push('\n');
    }
    let meta: Vec<(&str, String)> = meta
        .iter()
        .map(|(k, v)| (*k, ascii_label(v).replace(['\n', '\r'], " ")))
        .collect();
    TableFile {
        csv: s.into_bytes(),
        sidecar: sidecar(&meta, &head),
    }
}

/// [`render`] with `description` as the sidecar's `table` entry, beside
/// `meta`.
pub fn described<S: AsRef<str>>(
    description: &str,
    meta: &[(&str, String)],
    columns: &[S],
    rows: &[Vec<String>],
) -> TableFile {
    let mut m = meta.to_vec();
    m.push(("table", description.to_string()));
    render(&m, columns, rows)
}

/// A table given by columns of equal length (missing entries: empty).
pub fn render_columns(meta: &[(&str, String)], columns: &[(String, Vec<String>)]) -> TableFile {
    let n = columns.iter().map(|c| c.1.len()).max().unwrap_or(0);
    let names: Vec<String> = columns.iter().map(|c| c.0.clone()).collect();
    let rows: Vec<Vec<String>> = (0..n)
        .map(|i| {
            columns
                .iter()
                .map(|c| c.1.get(i).cloned().unwrap_or_default())
                .collect()
        })
        .collect();
    render(meta, &names, &rows)
}

/// A finished CSV text brought into the dialect: its leading `# key:
/// value` lines join `meta` in the sidecar, its header row is made ASCII,
/// and its rows are parsed and rewritten (integral columns as integers).
pub fn adopt(meta: &[(&str, String)], text: &str) -> TableFile {
    let mut own: Vec<(String, String)> = Vec::new();
    let mut lines = text.lines().peekable();
    while let Some(l) = lines.peek().filter(|l| l.starts_with('#')) {
        let (k, v) = l[1..].split_once(':').unwrap_or(("note", &l[1..]));
        own.push((k.trim().to_string(), v.trim().to_string()));
        lines.next();
    }
    let body: String = lines.map(|l| format!("{l}\n")).collect();
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(body.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map(|h| h.iter().map(String::from).collect())
        .unwrap_or_default();
    let rows: Vec<Vec<String>> = rdr
        .records()
        .filter_map(Result::ok)
        .map(|r| {
            let mut v: Vec<String> = r.iter().map(ascii_label).collect();
            v.resize(header.len(), String::new());
            v
        })
        .collect();
    let mut all: Vec<(&str, String)> = own.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
    all.extend(meta.iter().cloned());
    render(&all, &header, &rows)
}

/// Write `t` to `path` and its sidecar beside it (each atomically). To
/// standard output (`-`) only the CSV goes.
///
/// # Errors
/// The I/O error of either file.
pub fn write(path: &std::path::Path, t: &TableFile) -> std::io::Result<()> {
    crate::io::write_atomic(path, &t.csv)?;
    if !crate::io::is_stdout(path) {
        crate::io::write_atomic(&sidecar_path(path), &t.sidecar)?;
    }
    Ok(())
}

/// Write `t` as `name` in folder `dir` (see [`crate::io::write_in_folder`])
/// with its sidecar `name.json`; returns the CSV's path.
///
/// # Errors
/// The I/O error of either file.
pub fn write_in_folder(
    dir: &std::path::Path,
    name: &str,
    t: &TableFile,
) -> std::io::Result<std::path::PathBuf> {
    let p = crate::io::write_in_folder(dir, name, &t.csv)?;
    if !crate::io::is_stdout(dir) {
        crate::io::write_in_folder(dir, &format!("{name}.json"), &t.sidecar)?;
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_become_ascii() {
        assert_eq!(ascii_label("A_1²/a_0²"), "A_1^2/a_0^2");
        assert_eq!(ascii_label("(Z_MD − Z_ref)/Z_ref"), "(Z_MD - Z_ref)/Z_ref");
        assert_eq!(ascii_label("Ω"), "Omega");
        assert_eq!(ascii_label("√Λ"), "sqrtLambda");
        assert_eq!(ascii_label("⟨A₁²⟩"), "<A_1^2>");
        assert_eq!(ascii_label("✓"), "?");
        assert!(ascii_label("ν ≤ ½ ± μ").is_ascii());
    }

    #[test]
    fn render_quotes_and_puts_meta_in_the_sidecar() {
        let t = render(
            &[
                ("scene", "x".into()),
                ("note", "a\nb".into()),
                ("parameters", r#"{"n":3}"#.into()),
            ],
            &["r [d]", "n/n_c, per bin [1]"],
            &[
                vec!["1.5".into(), num(None)],
                vec![num(Some(0.1)), "2".into()],
            ],
        );
        assert_eq!(
            String::from_utf8(t.csv).unwrap(),
            "r [d],\"n/n_c, per bin [1]\"\n1.5,\n0.1,2\n"
        );
        let j: serde_json::Value = serde_json::from_slice(&t.sidecar).unwrap();
        assert_eq!(j["meta"]["note"], "a b");
        assert_eq!(j["meta"]["parameters"]["n"], 3);
        assert_eq!(j["columns"][1], "n/n_c, per bin [1]");
        assert_eq!(j["dialect"], DIALECT);
    }

    #[test]
    fn integral_columns_are_written_as_integers_and_keep_their_values() {
        let rows = vec![
            vec![num(Some(1.0)), num(Some(0.5)), num(Some(-3.0)), "a".into()],
            vec![num(Some(12.0)), num(Some(2.0)), num(None), "b.0".into()],
            vec![
                num(Some(1e20)),
                num(Some(3.0)),
                num(Some(4.0)),
                "7.0".into(),
            ],
        ];
        let t = render(&[], &["k [1]", "x [d]", "m [1]", "label"], &rows);
        let text = String::from_utf8(t.csv).unwrap();
        assert_eq!(
            text,
            "k [1],x [d],m [1],label\n1.0,0.5,-3,a\n12.0,2.0,,b.0\n1e20,3.0,4,7.0\n"
        );
        for (line, row) in text.lines().skip(1).zip(&rows) {
            for (a, b) in line.split(',').zip(row).take(3) {
                assert_eq!(a.parse::<f64>().ok(), b.parse::<f64>().ok());
            }
        }
    }

    #[test]
    fn units_are_recognised() {
        assert!(has_unit("r [d]"));
        assert!(has_unit("gamma/gamma_max [1] (hydro)"));
        assert!(!has_unit("omega"));
        assert!(!has_unit("a ] b ["));
    }

    #[test]
    fn adopt_moves_comment_lines_to_the_sidecar() {
        let t = adopt(
            &[("scene", "s".into())],
            "# title: T, a\nomega [1],Ω f [1]\n1.0,2\n",
        );
        assert_eq!(
            String::from_utf8(t.csv).unwrap(),
            "omega [1],Omega f [1]\n1,2\n"
        );
        let j: serde_json::Value = serde_json::from_slice(&t.sidecar).unwrap();
        assert_eq!(j["meta"]["title"], "T, a");
        assert_eq!(j["meta"]["scene"], "s");
    }

    #[test]
    fn sidecar_is_beside_the_csv() {
        assert_eq!(
            sidecar_path(std::path::Path::new("a/b.csv")),
            std::path::PathBuf::from("a/b.csv.json")
        );
    }
}
