//! Issue 26, item 3 (figures a referee accepts): the pictures the
//! commands write beside their numbers, read back as SVG text; item 2
//! (one CSV dialect): every table they write, read back by
//! [`assert_csv_dialect`] (also used by the growth, hydro, compare-hydro,
//! report and sweep tests).
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_validate");

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ga-issue26-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn validate(args: &[&str]) -> std::process::Output {
    Command::new(BIN)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

/// Every `font-size` of an SVG in nominal px (its viewBox units scaled to
/// its `width`: 1/4 for the plots, drawn at 4× inside their viewBox; d
/// per px for the disk pictures), and its nominal width. A picture with
/// nested `<svg>` panels is refused (their own viewBoxes would scale it).
fn fonts_and_width(svg: &str) -> (Vec<f64>, f64) {
    assert_eq!(svg.matches("<svg").count(), 1, "nested <svg> panels");
    let attr = |name: &str| {
        let t = svg.split(&format!(" {name}=\"")).nth(1).unwrap();
        t[..t.find('"').unwrap()].to_string()
    };
    let width: f64 = attr("width").parse().unwrap();
    let view_width: f64 = attr("viewBox")
        .split_whitespace()
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    let sizes = svg
        .split("font-size=\"")
        .skip(1)
        .map(|t| t[..t.find('"').unwrap()].parse::<f64>().unwrap() * width / view_width)
        .collect();
    (sizes, width)
}

/// Issue 26 item 2: `path` is a table of the crate's one CSV dialect
/// (src/table.rs), as `pandas.read_csv(path)` with no arguments needs it:
/// no `#` line, one header row of distinct ASCII names, rows of its width;
/// a unit (`name [unit]`) in the name of every column whose values are
/// numbers (a long-format table with a `unit` column, such as `md run`'s
/// `scalars.csv`, gives each row's unit there); a column of integral
/// values written as integers (no `3.0`); a `NAME.csv.json` sidecar that
/// parses as JSON, with `meta` and the same `columns`.
pub(crate) fn assert_csv_dialect(path: &Path) {
    let p = path.display();
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{p}: {e}"));
    assert!(
        !text.lines().any(|l| l.starts_with('#')),
        "{p}: a `#` line:\n{text}"
    );
    let mut rdr = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .unwrap_or_else(|e| panic!("{p}: header: {e}"))
        .iter()
        .map(String::from)
        .collect();
    assert!(!header.is_empty(), "{p}: no header");
    for (i, h) in header.iter().enumerate() {
        assert!(
            !h.trim().is_empty() && h.is_ascii(),
            "{p}: column name {h:?}"
        );
        assert!(!header[..i].contains(h), "{p}: column {h:?} twice");
    }
    let rows: Vec<Vec<String>> = rdr
        .records()
        .map(|r| {
            r.unwrap_or_else(|e| panic!("{p}: {e}"))
                .iter()
                .map(String::from)
                .collect()
        })
        .collect();
    let per_row_units = header.iter().any(|h| h == "unit");
    let integer = |f: &str| {
        let d = f.strip_prefix('-').unwrap_or(f);
        !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit())
    };
    for (c, name) in header.iter().enumerate() {
        let fields: Vec<&str> = rows
            .iter()
            .map(|r| r[c].as_str())
            .filter(|f| !f.is_empty())
            .collect();
        if fields.is_empty() || !fields.iter().all(|f| f.parse::<f64>().is_ok()) {
            continue;
        }
        assert!(
            name.contains('[') && name[name.find('[').unwrap()..].contains(']') || per_row_units,
            "{p}: number column {name:?} without a unit"
        );
        let integral = fields
            .iter()
            .all(|f| integer(f) || f.strip_suffix(".0").is_some_and(integer));
        assert!(
            !integral || fields.iter().all(|f| integer(f)),
            "{p}: integral column {name:?} written with `.0`"
        );
    }
    let mut side = path.as_os_str().to_owned();
    side.push(".json");
    let side = PathBuf::from(side);
    let j: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&side).unwrap_or_else(|e| panic!("{}: {e}", side.display())),
    )
    .unwrap_or_else(|e| panic!("{}: not JSON: {e}", side.display()));
    assert!(j["meta"].is_object(), "{}: no meta", side.display());
    assert_eq!(
        j["columns"],
        serde_json::json!(header),
        "{}: columns",
        side.display()
    );
}

/// [`assert_csv_dialect`] of every `*.csv` in `dir`; how many there are.
pub(crate) fn assert_csv_folder(dir: &Path) -> usize {
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "csv") {
            assert_csv_dialect(&p);
            n += 1;
        }
    }
    n
}

/// No text under 7 pt when the picture is printed 8.5 cm wide.
fn readable(path: &Path) {
    let svg = std::fs::read_to_string(path).unwrap();
    let (sizes, width) = fonts_and_width(&svg);
    let min = 7.0 * 2.54 / 72.0 / 8.5 * width;
    assert!(!sizes.is_empty(), "{}", path.display());
    for s in sizes {
        assert!(s >= min, "{}: {s} px < {min} px", path.display());
    }
}

/// `md run --csv DIR` draws its time series, histogram and spectrum
/// beside the CSVs, readable at one column's width, with units.
#[test]
fn md_run_csv_writes_readable_pictures_beside_the_tables() {
    let d = scratch("md-run");
    let dir = d.join("out");
    let mut args = crate::issue25::TINY.to_vec();
    args.extend([
        "--observe",
        "energy,spectrum,p1",
        "--csv",
        dir.to_str().unwrap(),
    ]);
    let o = validate(&args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for name in ["energy_series", "p1_series", "p1_histogram", "spectrum"] {
        let svg = dir.join(format!("{name}.svg"));
        assert!(dir.join(format!("{name}.csv")).is_file(), "{name}.csv");
        readable(&svg);
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(
            text.contains("[1]") || text.contains("[T_0]"),
            "{name}: a unit"
        );
    }
    assert!(assert_csv_folder(&dir) >= 5);
    let _ = std::fs::remove_dir_all(&d);
}

/// `validate figures` draws every figure readable at one column's width.
#[test]
fn reference_figures_are_readable_at_one_column() {
    let d = scratch("figures");
    let o = validate(&["figures", "-q", "--out", d.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let mut n = 0;
    for e in std::fs::read_dir(&d).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "svg") {
            readable(&p);
            n += 1;
        }
    }
    assert!(n >= 9, "{n} figures");
    // Every table beside them (plot data, Fig. 8, Table I) is in the dialect.
    assert!(assert_csv_folder(&d) >= 9);
    // Figs. 3 and 9 have no segment that is not data: the spinodal of the
    // inset is one line that turns at the critical point, not two
    // branches joined at Λ = 1e5.
    let inset = std::fs::read_to_string(d.join("fig3_inset.csv")).unwrap();
    let spin: Vec<(f64, f64)> = inset
        .lines()
        .filter(|l| l.contains("spinodal"))
        .map(|l| {
            let c: Vec<&str> = l.rsplitn(4, ',').collect();
            (c[2].parse().unwrap(), c[1].parse().unwrap())
        })
        .collect();
    let (first, last) = (spin[0], spin[spin.len() - 1]);
    assert!(
        first.0 == last.0 && first.1 > last.1,
        "ends: upper and lower branch at the same Λ"
    );
    for w in spin.windows(2) {
        assert_ne!(w[0].0, w[1].0, "a vertical segment at Λ = {}", w[0].0);
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// `md compare-hydro --csv DIR` draws n(r) and T(r) of MD against every
/// model, one line per model, readable at one column's width.
#[test]
fn compare_hydro_csv_draws_the_profiles_per_model() {
    let d = scratch("compare");
    let o = validate(&[
        "md",
        "compare-hydro",
        "-q",
        "--omega",
        "2",
        "--r-int",
        "8",
        "--n",
        "160",
        "--mu",
        "0.9",
        "--seed",
        "3",
        "--warmup-cpp",
        "20",
        "--cpp",
        "60",
        "--model",
        "paper",
        "--model",
        "jump",
        "--csv",
        d.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for (name, y) in [
        ("compare_density", "n / n_c [1]"),
        ("compare_temperature", "T / T_w [1]"),
    ] {
        let p = d.join(format!("{name}.svg"));
        readable(&p);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(
            text.contains(y) && text.contains("r [d]"),
            "{name}: axis labels with units"
        );
        for m in [
            "hydrostatics: paper",
            "hydrostatics: jump",
            "MD (±1 standard error)",
        ] {
            assert!(text.contains(m), "{name}: legend entry {m}");
        }
    }
    // compare-paper.csv, compare-jump.csv (and the transport tables).
    assert!(assert_csv_folder(&d) >= 2);
    let _ = std::fs::remove_dir_all(&d);
}
