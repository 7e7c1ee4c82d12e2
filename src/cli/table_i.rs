//! Table I of `validate figures`, from the stored full-suite goldens only
//! (no MD): ⟨A_k²⟩/a_0², k = 1, 2, 3, of the paper's cases (a)–(d)
//! ([`crate::paper::TABLE_I`]) beside ours: the single run of
//! `paper_md_main_full` (`table_i_{a..d}_k{k}`) and, for (a) and (b), the
//! 16-seed ensemble of `paper_md_table_i_long_full`
//! (`table_i_{a,b}_long_k{k}`), each with its standard error and its
//! deviation from the paper's in combined σ, √(σ_ours² + σ_paper²).
use super::figures::{bad, read_scalar_file, scalar_source};
use crate::Error;
use crate::harness::golden::ScalarFile;
use std::fmt::Write as _;
use std::path::Path;

const MAIN: &str = "paper_md_main_full.json";
const LONG: &str = "paper_md_table_i_long_full.json";

/// One row: case, Ω, N, k, the paper's value and error, then ours
/// (main run, long ensemble) as `(value, error)` where stored.
pub struct Row {
    /// Case letter.
    pub case: &'static str,
    /// Ω.
    pub omega: f64,
    /// N.
    pub n: usize,
    /// Mode k.
    pub k: usize,
    /// The paper's ⟨A_k²⟩/a_0² and error.
    pub paper: (f64, f64),
    /// `paper_md_main_full`.
    pub main: (f64, f64),
    /// `paper_md_table_i_long_full` (cases a, b).
    pub long: Option<(f64, f64)>,
}

/// The rows of Table I from the goldens `main`
/// (`paper_md_main_full.json`) and `long`
/// (`paper_md_table_i_long_full.json`) of the folder `golden`.
///
/// # Errors
/// Bad input (exit 2) when `main` lacks a case's value.
pub fn rows(golden: &Path, main: &ScalarFile, long: &ScalarFile) -> Result<Vec<Row>, Error> {
    let get = |f: &ScalarFile, k: String| f.scalars.get(&k).map(|s| (s.value, s.error));
    let mut out = Vec::new();
    for (case, omega, n, paper) in crate::paper::TABLE_I {
        for (i, &p) in paper.iter().enumerate() {
            let k = i + 1;
            let m = get(main, format!("table_i_{case}_k{k}"))
                .ok_or_else(|| bad(&golden.join(MAIN), format!("no table_i_{case}_k{k}")))?;
            out.push(Row {
                case,
                omega,
                n,
                k,
                paper: p,
                main: m,
                long: get(long, format!("table_i_{case}_long_k{k}")),
            });
        }
    }
    Ok(out)
}

/// `(ours − paper)/√(σ² + σ_p²)`.
fn sigma(ours: (f64, f64), paper: (f64, f64)) -> f64 {
    (ours.0 - paper.0) / ours.1.hypot(paper.1)
}

/// Write `table_i.md` and `table_i.csv` into `out`; the row of the index.
///
/// # Errors
/// Bad input as [`rows`]; i/o (exit 1).
pub fn write(golden: &Path, out: &Path) -> Result<String, Error> {
    let (main, long) = (
        read_scalar_file(golden, MAIN)?,
        read_scalar_file(golden, LONG)?,
    );
    let rows = rows(golden, &main, &long)?;
    let cell = |x: Option<(f64, f64)>, p: (f64, f64)| {
        x.map_or("—".to_string(), |v| {
            format!("{:.3} ± {:.3} ({:+.1}σ)", v.0, v.1, sigma(v, p))
        })
    };
    let mut md = String::from(
        "# Table I: ⟨A_k²⟩/a_0², the paper against this code\n\n\
         Written by `validate figures` from the stored full-suite goldens (no MD). \
         Ours: one run (`paper_md_main_full`) and, for (a) and (b), 16 seeds \
         (`paper_md_table_i_long_full`), ± the standard error; in brackets the \
         deviation from the paper's in combined σ. μ = 0.92, R_int = 22.\n\n\
         | case | Ω | N | k | paper | ours, one run | ours, 16 seeds |\n|---|---|---|---|---|---|---|\n",
    );
    let o = crate::table::num;
    let mut csv: Vec<Vec<String>> = Vec::new();
    for r in &rows {
        let _ = writeln!(
            md,
            "| ({}) | {} | {} | {} | {:.2} ± {:.2} | {} | {} |",
            r.case,
            r.omega,
            r.n,
            r.k,
            r.paper.0,
            r.paper.1,
            cell(Some(r.main), r.paper),
            cell(r.long, r.paper)
        );
        csv.push(vec![
            r.case.to_string(),
            o(Some(r.omega)),
            r.n.to_string(),
            r.k.to_string(),
            o(Some(r.paper.0)),
            o(Some(r.paper.1)),
            o(Some(r.main.0)),
            o(Some(r.main.1)),
            o(Some(sigma(r.main, r.paper))),
            o(r.long.map(|v| v.0)),
            o(r.long.map(|v| v.1)),
            o(r.long.map(|v| sigma(v, r.paper))),
        ]);
    }
    let p = out.join("table_i.md");
    crate::io::write_atomic(&p, md.as_bytes())
        .map_err(|e| crate::harness::HarnessError::io(&p, e))?;
    let meta = [
        ("written by", "validate figures".to_string()),
        (
            "table",
            "Table I: <A_k^2>/a_0^2, the paper against this code: paper (its value, its error), main (one run), long (16 seeds), each +/- one standard error; *_sigma = (ours - paper)/sqrt(err^2 + paper_err^2); empty: not run".to_string(),
        ),
        (
            "drawn from",
            format!("{} and {}", scalar_source(MAIN, &main), scalar_source(LONG, &long)).replace('`', ""),
        ),
    ];
    let columns: Vec<String> = [
        "case",
        "omega [1]",
        "n [disks]",
        "k [1]",
        "paper [1]",
        "paper_err [1]",
        "main [1]",
        "main_err [1]",
        "main_sigma [1]",
        "long [1]",
        "long_err [1]",
        "long_sigma [1]",
    ]
    .map(String::from)
    .to_vec();
    let p = out.join("table_i.csv");
    crate::table::write(&p, &crate::table::render(&meta, &columns, &csv))
        .map_err(|e| crate::harness::HarnessError::io(&p, e))?;
    Ok(format!(
        "| [table_i](table_i.md) | Table I beside the paper's values (`table_i.csv`) | {}<br>{} |",
        scalar_source(MAIN, &main),
        scalar_source(LONG, &long)
    ))
}
