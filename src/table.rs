//! The one CSV dialect of every table this crate writes: report plot data,
//! report tables, `md run --csv` and (already so) the golden CSVs.
//!
//! ```text
//! # key: value            provenance, one `#` line each (pandas: comment='#')
//! # units: ...
//! col_a [unit],col_b [unit]   one header row, ASCII only
//! 1.5,0.25                    numbers in Rust's shortest round-trip form
//! ```
//! * Column names are ASCII ([`ascii_label`] turns the plot labels'
//!   `A_1²/a_0²`, `Ω`, `−`, `⟨⟩` into `A_1^2/a_0^2`, `Omega`, `-`, `<>`),
//!   so that `df["n/n_c [1]"]` can be typed on any keyboard.
//! * Units are in the column name (`name [unit]`) or, for report plot
//!   data whose axis label already carries its unit, in the `# x:` / `# y:`
//!   lines.
//! * Empty field = no value (pandas reads NaN).
//!
//! Read with `pandas.read_csv(path, comment="#")`.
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

/// A table in the dialect: `meta` as `# key: value` lines (keys and values
/// made ASCII, one line each), then `columns`, then `rows` (each as many
/// fields as columns; fields are quoted as needed).
///
/// # Panics
/// Never for the data; a row of the wrong width is a programming error and
/// is refused by `debug_assert`.
pub fn render(meta: &[(&str, String)], columns: &[String], rows: &[Vec<String>]) -> Vec<u8> {
    let mut s = String::new();
    for (k, v) in meta {
        let v = ascii_label(v).replace(['\n', '\r'], " ");
        let _ = writeln!(s, "# {}: {v}", ascii_label(k));
    }
    let head: Vec<String> = columns.iter().map(|c| field(&ascii_label(c))).collect();
    s += &head.join(",");
    s.push('\n');
    for r in rows {
        debug_assert_eq!(r.len(), columns.len(), "row width");
        let fields: Vec<String> = r.iter().map(|f| field(f)).collect();
        s += &fields.join(",");
        s.push('\n');
    }
    s.into_bytes()
}

/// A table given by columns of equal length (missing entries: empty).
pub fn render_columns(meta: &[(&str, String)], columns: &[(String, Vec<String>)]) -> Vec<u8> {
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

/// A finished text in another CSV layout brought into the dialect: the
/// `meta` lines are put in front (after any `#` lines it already has) and
/// its header row is made ASCII. Data rows are kept as they are.
pub fn adopt(meta: &[(&str, String)], text: &str) -> Vec<u8> {
    let mut s = String::new();
    let mut lines = text.lines().peekable();
    while let Some(l) = lines.peek().filter(|l| l.starts_with('#')) {
        s += &ascii_label(l);
        s.push('\n');
        lines.next();
    }
    for (k, v) in meta {
        let v = ascii_label(v).replace(['\n', '\r'], " ");
        let _ = writeln!(s, "# {}: {v}", ascii_label(k));
    }
    if let Some(h) = lines.next() {
        s += &ascii_label(h);
        s.push('\n');
    }
    for l in lines {
        s += &ascii_label(l);
        s.push('\n');
    }
    s.into_bytes()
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
    fn render_quotes_and_comments() {
        let t = render(
            &[("scene", "x".into()), ("note", "a\nb".into())],
            &["r [d]".into(), "n/n_c, per bin".into()],
            &[
                vec!["1.5".into(), num(None)],
                vec![num(Some(0.1)), "2".into()],
            ],
        );
        assert_eq!(
            String::from_utf8(t).unwrap(),
            "# scene: x\n# note: a b\nr [d],\"n/n_c, per bin\"\n1.5,\n0.1,2\n"
        );
    }

    #[test]
    fn adopt_keeps_rows_and_prefixes_meta() {
        let t = adopt(&[("scene", "s".into())], "omega,Ω f\n1,2\n");
        assert_eq!(
            String::from_utf8(t).unwrap(),
            "# scene: s\nomega,Omega f\n1,2\n"
        );
    }
}
