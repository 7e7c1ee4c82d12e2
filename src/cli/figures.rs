//! `validate figures [--out DIR] [--golden-dir DIR]`: the reference
//! figures shipped in `golden/figures/`, redrawn in one command without
//! running any MD.
//!
//! What is drawn from what (also written to `DIR/INDEX.md` with each
//! source's provenance lines):
//! * MD figures are drawn from the stored **full-suite golden CSVs**
//!   (`validate bless` of the full scenes; their `# commit:` and `# date:`
//!   lines say which run): Fig. 1 (density profile, MD against
//!   hydrostatics), the P_1 histograms of the inelastic-wall and swapped
//!   variants, and the box equation of state against the hard-disk
//!   references. Nothing is re-simulated. The quench's dispersion
//!   relation (check 11) comes from the golden tables of its full and
//!   long scenes.
//! * Figs. 5, 6, 7 and 10 (snapshots to scale, centre-of-mass and
//!   A_1²/a_0² series, P_1 histograms) from the record-only golden tables
//!   of the paper's MD scenes ([`super::md_figures`]).
//! * Fig. 8, the phase diagram, from the full-suite golden scalars and
//!   classification texts ([`super::fig8`]), and Table I beside the
//!   paper's values ([`super::table_i`]).
//! * The hydrostatic Figs. 2, 3, 4 and 9 are recomputed
//!   ([`crate::sweep::figures::write_all`], seconds; deterministic).
//!
//! Every figure of the paper and Table I are here; the full report
//! (`validate report --suite full --out …`) draws them from new runs.
use crate::Error;
use crate::harness::scene::{Plot, Series};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `validate figures`.
#[derive(Debug, clap::Args)]
pub struct FiguresArgs {
    /// What goes to stderr (from the global `-q` / `-v`).
    #[arg(skip)]
    pub verbosity: super::Verbosity,
    /// Output folder [default: golden/figures of the golden folder found].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Golden-data folder to read (found as for `validate report`).
    #[arg(long)]
    pub golden_dir: Option<PathBuf>,
}

/// A golden CSV: its provenance (key → value, from the sidecar, or the
/// `#` lines of the first dialect) and its columns by name.
pub(super) struct Table {
    meta: BTreeMap<String, String>,
    names: Vec<String>,
    cols: Vec<Vec<f64>>,
}

/// Bad input naming the golden file and what is wrong with it (exit 2).
pub(super) fn bad(path: &Path, why: impl std::fmt::Display) -> Error {
    crate::InvalidParameter::new(
        "--golden-dir",
        path.display(),
        format!("a golden folder with readable full-suite goldens ({why})"),
    )
    .into()
}

/// Read the golden scalar file `name` of `golden` (bad input naming it).
pub(super) fn read_scalar_file(
    golden: &Path,
    name: &str,
) -> Result<crate::harness::golden::ScalarFile, Error> {
    let p = golden.join(name);
    crate::harness::golden::read_scalars(&p).map_err(|e| bad(&p, e))
}

/// `` `name` (scene: …; commit: …; date: …) ``: a golden scalar file's
/// provenance for the index.
pub(super) fn scalar_source(name: &str, f: &crate::harness::golden::ScalarFile) -> String {
    format!(
        "`{name}` (scene: {}; commit: {}; date: {})",
        f.provenance.scene, f.provenance.commit, f.provenance.date
    )
}

/// `` `file` (provenance) ``: a golden CSV's provenance for the index.
pub(super) fn csv_source(p: &Path, t: &Table) -> String {
    format!(
        "`{}` ({})",
        p.file_name().unwrap_or_default().to_string_lossy(),
        t.provenance()
    )
}

/// Read a golden CSV (bad input naming it when unreadable).
pub(super) fn read_table(path: &Path) -> Result<Table, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| bad(path, e))?;
    let mut meta = BTreeMap::new();
    for l in text.lines().take_while(|l| l.starts_with('#')) {
        if let Some((k, v)) = l[1..].split_once(':') {
            meta.insert(k.trim().to_string(), v.trim().to_string());
        }
    }
    let side = crate::table::sidecar_path(path);
    if let Ok(j) = std::fs::read_to_string(&side) {
        let j: serde_json::Value = serde_json::from_str(&j).map_err(|e| bad(&side, e))?;
        for (k, v) in j["meta"].as_object().into_iter().flatten() {
            let v = v.as_str().map_or_else(|| v.to_string(), str::to_string);
            meta.insert(k.clone(), v);
        }
    }
    let mut rd = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let names: Vec<String> = rd
        .headers()
        .map_err(|e| bad(path, e))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut cols = vec![Vec::new(); names.len()];
    for rec in rd.records() {
        let rec = rec.map_err(|e| bad(path, e))?;
        for (c, v) in cols.iter_mut().zip(rec.iter()) {
            c.push(v.trim().parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    Ok(Table { meta, names, cols })
}

impl Table {
    /// Column `name`, with or without its unit (bad input naming it when
    /// absent).
    pub(super) fn col(&self, name: &str, path: &Path) -> Result<Vec<f64>, Error> {
        use crate::harness::golden::column_key;
        self.names
            .iter()
            .position(|h| h == name || column_key(h) == column_key(name))
            .map(|i| self.cols[i].clone())
            .ok_or_else(|| bad(path, format!("no column {name}")))
    }

    fn param(&self, key: &str) -> Option<f64> {
        let p: serde_json::Value = serde_json::from_str(self.meta.get("parameters")?).ok()?;
        p.get(key)?.as_f64()
    }

    /// The provenance lines for the index.
    pub(super) fn provenance(&self) -> String {
        ["scene", "commit", "date", "command"]
            .iter()
            .filter_map(|k| self.meta.get(*k).map(|v| format!("{k}: {v}")))
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// A plot series.
pub(super) fn series(
    label: &str,
    x: Vec<f64>,
    y: Vec<f64>,
    err: Option<Vec<f64>>,
    points: bool,
) -> Series {
    Series {
        label: label.into(),
        x,
        y,
        err,
        points,
        colour: None,
    }
}

/// Run `validate figures`.
///
/// # Errors
/// Bad input (exit 2): no golden folder, a missing or malformed source
/// CSV, an unwritable output; hydrostatic or plot errors (exit 1).
pub fn run(a: FiguresArgs) -> Result<u8, Error> {
    let golden = crate::harness::golden::resolve(a.golden_dir.as_deref())?;
    let out = a.out.clone().unwrap_or_else(|| golden.join("figures"));
    crate::io::check_output_dir("--out", &out)?;
    std::fs::create_dir_all(&out).map_err(|e| crate::harness::HarnessError::io(&out, e))?;
    let mut index = vec![
        "# Reference figures".to_string(),
        String::new(),
        "Written by `validate figures` (src/cli/figures.rs). MD figures are drawn from the stored \
         full-suite golden CSVs named below (the quench's dispersion also from the long suite's) (no MD is re-run; the provenance of each source says \
         which blessed run it holds); the hydrostatic Figs. 2, 3, 4, 9 are recomputed. Each SVG \
         has its data beside it as CSV (`python3 ci/plot.py FILE.csv` redraws it)."
            .to_string(),
        String::new(),
        "| figure | what | drawn from |".to_string(),
        "|---|---|---|".to_string(),
    ];
    let plots = [
        fig1_profile(&golden)?,
        p1_histograms(&golden)?,
        eos_box(&golden)?,
        quench_dispersion(&golden)?,
    ];
    write_figures(&out, &plots, &mut index)?;
    let (md_plots, md_rows) = super::md_figures::figures(&golden, &out)?;
    index.extend(md_rows);
    write_figures(&out, &md_plots, &mut index)?;
    index.push(super::fig8::write(&golden, &out)?);
    index.push(super::table_i::write(&golden, &out)?);
    // The hydrostatic figures, recomputed.
    match crate::sweep::figures::write_all(&out) {
        Ok(w) => {
            // The run times go to stderr only: the folder is byte-stable.
            crate::status!(
                a.verbosity,
                "figures: hydrostatic compute time {}",
                w.timing_line()
            );
            for (n, what) in [
                ("fig2", "Fig. 2"),
                ("fig3", "Fig. 3"),
                ("fig4", "Fig. 4"),
                ("fig9", "Fig. 9"),
            ] {
                index.push(format!(
                    "| [{n}]({n}.svg) | {what} (hydrostatics) | recomputed by `validate sweep --figures` (same code); notes in figures.txt |"
                ));
            }
        }
        Err(e) => {
            eprintln!("error: hydrostatic figures: {e}");
            return Ok(1);
        }
    }
    let pictures = write_pngs(&out)?;
    link_pictures(&mut index, &pictures);
    index.push(String::new());
    index.push(
        "Every figure of the paper (Figs. 1–10) and Table I is here. The full report \
         (`validate report --suite full --out DIR/report.md`, about 45 minutes on 2 cores) \
         draws them again from new runs, with their checks."
            .to_string(),
    );
    let text = index.join("\n") + "\n";
    let idx = out.join("INDEX.md");
    crate::io::write_atomic(&idx, text.as_bytes())
        .map_err(|e| crate::harness::HarnessError::io(&idx, e))?;
    crate::status!(
        a.verbosity,
        "figures: wrote {} figures and INDEX.md into {}",
        std::fs::read_dir(&out)
            .map(|d| d
                .filter_map(Result::ok)
                .filter(|e| e.path().extension().is_some_and(|x| x == "svg"))
                .count())
            .unwrap_or(0),
        out.display()
    );
    Ok(0)
}

/// A figure, what it shows (index text) and what it is drawn from.
pub(super) type Figure = (Plot, String, String);

/// Fig. 1: the density profile, MD (full run) against hydrostatics.
fn fig1_profile(golden: &Path) -> Result<Figure, Error> {
    let p = golden.join("md_profile_fig1_full__profile.csv");
    let t = read_table(&p)?;
    let r_int = t
        .param("r_int")
        .ok_or_else(|| bad(&p, "no r_int parameter"))?;
    let r: Vec<f64> = t.col("r", &p)?.iter().map(|r| r / r_int).collect();
    Ok((
        Plot {
            name: "fig1_density_profile".into(),
            title: format!(
                "Fig. 1: n(r)/n_c, MD (full run) against hydrostatics (Ω = {}, N = {})",
                t.param("omega").unwrap_or(f64::NAN),
                t.param("n").unwrap_or(f64::NAN)
            ),
            x_label: "r / R_int [1]".into(),
            y_label: "n / n_c [1]".into(),
            log_x: false,
            log_y: false,
            series: vec![
                md_series(&t, &p, r.clone(), "density_md")?,
                series(
                    "hydrostatics, centre-accessible mapping",
                    r.clone(),
                    t.col("density_hydro_mapped", &p)?,
                    None,
                    false,
                ),
                series(
                    "hydrostatics, nominal wall-to-wall",
                    r,
                    t.col("density_hydro_nominal", &p)?,
                    None,
                    false,
                ),
            ],
        },
        "Fig. 1 density profile".into(),
        csv_source(&p, &t),
    ))
}

/// The P_1 histograms of the wall variants.
fn p1_histograms(golden: &Path) -> Result<Figure, Error> {
    let mut p1_series = Vec::new();
    let mut p1_src = Vec::new();
    for (file, label) in [
        (
            "md_p1_inelastic_wall_inside_full__p1.csv",
            "inelastic outer wall, inside the k = 1 interval",
        ),
        (
            "md_p1_inelastic_wall_outside_full__p1.csv",
            "inelastic outer wall, outside",
        ),
        (
            "md_p1_swapped_inside_full__p1.csv",
            "swapped setting, inside",
        ),
    ] {
        let p = golden.join(file);
        let t = read_table(&p)?;
        p1_series.push(series(
            label,
            t.col("bin", &p)?,
            t.col("density", &p)?,
            Some(t.col("error", &p)?),
            true,
        ));
        p1_src.push(csv_source(&p, &t));
    }
    Ok((
        Plot {
            name: "p1_histograms".into(),
            title: "P_1(A_1²/a_0²) of the wall variants (full runs)".into(),
            x_label: "A_1²/a_0² [1]".into(),
            y_label: "P_1 (density in A_1²/a_0²) [1]".into(),
            log_x: false,
            log_y: false,
            series: p1_series,
        },
        "P_1 histograms (paper Sec. IV, wall variants)".into(),
        p1_src.join("<br>"),
    ))
}

/// The box equation of state against Henderson.
fn eos_box(golden: &Path) -> Result<Figure, Error> {
    let p = golden.join("md_eos_box_full__z.csv");
    let t = read_table(&p)?;
    let nu = t.col("nu", &p)?;
    // Henderson as a curve (100 steps over the MD range), not joined dots.
    let (lo, hi) = nu
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let fine: Vec<f64> = (0..=100)
        .map(|i| lo + (hi - lo) * i as f64 / 100.0)
        .collect();
    let henderson: Vec<f64> = fine
        .iter()
        .map(|&v| crate::reference::eos::henderson(v))
        .collect::<Result<_, _>>()
        .map_err(|e| bad(&p, e))?;
    Ok((
        Plot {
            name: "eos_box".into(),
            title: "hard-disk Z(ν): MD in the periodic box (full runs) against Henderson".into(),
            x_label: "area fraction ν = n π d²/4 [1]".into(),
            y_label: "Z = p/(nT) [1]".into(),
            log_x: false,
            log_y: false,
            series: vec![
                md_series(&t, &p, nu.clone(), "z_md")?,
                series("Henderson", fine, henderson, None, false),
            ],
        },
        "box equation of state (check 2)".into(),
        csv_source(&p, &t),
    ))
}

/// The golden dispersion tables of the quench scenes (check 11, issue 23):
/// file, and the state it holds for the legend.
const QUENCH_TABLES: [(&str, &str); 4] = [
    (
        "md_quench_full__dispersion_r172.csv",
        "Ω = 1.5, Λ' = 10⁴, R_int = 172",
    ),
    (
        "md_quench_full__dispersion_r244.csv",
        "Ω = 1.5, Λ' = 10⁴, R_int = 244",
    ),
    (
        "md_quench_long__dispersion_r345.csv",
        "Ω = 1.5, Λ' = 10⁴, R_int = 345",
    ),
    (
        "md_quench_hydrodynamic_long__dispersion_r1040.csv",
        "Ω = 1.25, Λ' = 3 × 10⁴, R_int = 1040 (bulk Kn ≤ 0.1)",
    ),
];

/// The dispersion relation after the quench: γ_MD(k) (seed-mean fit,
/// jackknife error) and the ideal-wall γ_hydro(k) of each stored size, in
/// units of that size's largest hydro rate γ_max so the sizes compare.
/// MD points whose error exceeds γ_max are left out, as in the scene's
/// own figure (they are in the tables).
fn quench_dispersion(golden: &Path) -> Result<Figure, Error> {
    let mut lines = Vec::new();
    let mut points = Vec::new();
    let mut sources = Vec::new();
    for (file, state) in QUENCH_TABLES {
        let p = golden.join(file);
        let t = read_table(&p)?;
        let k = t.col("k", &p)?;
        let ideal = t.col("gamma_hydro_ideal", &p)?;
        let g_max = ideal.iter().copied().fold(0.0, f64::max);
        if g_max <= 0.0 {
            return Err(bad(&p, "no growing hydro mode"));
        }
        // a mode without a rate is NaN in the table
        let rates: Vec<Option<(f64, f64)>> = t
            .col("gamma_md", &p)?
            .into_iter()
            .zip(t.col("gamma_md_err", &p)?)
            .map(|(v, e)| v.is_finite().then_some((v, e)))
            .collect();
        let (x, y, e) = crate::scenes::md_quench::dispersion_points(&k, &rates, g_max);
        // the MD points and the hydro curve of one state share a colour
        let colour = Some(points.len());
        points.push(Series {
            colour,
            ..series(&format!("MD, {state}"), x, y, Some(e), true)
        });
        lines.push(Series {
            colour,
            ..series(
                &format!("hydro ideal wall, {state}"),
                k,
                ideal.iter().map(|g| g / g_max).collect(),
                None,
                false,
            )
        });
        sources.push(csv_source(&p, &t));
    }
    points.extend(lines);
    Ok((
        Plot {
            name: "quench_dispersion".into(),
            title: "Growth rate γ(k) after the quench (check 11), over γ_max (hydro, ideal wall, same state): MD (seed-mean fit, jackknife errors; points with σ > γ_max left out) against the linearised hydrodynamics, ideal thermal wall".into(),
            x_label: "azimuthal wavenumber k [1]".into(),
            y_label: "γ/γ_max [1]".into(),
            log_x: false,
            log_y: false,
            series: points,
        },
        "dispersion relation after the quench (check 11): all stored sizes".into(),
        sources.join("<br>"),
    ))
}

/// Every SVG in `out` (sorted by name) rendered beside it as `NAME.png`
/// ([`crate::plot::png`]); the names rendered.
fn write_pngs(out: &Path) -> Result<Vec<String>, Error> {
    let mut names: Vec<String> = std::fs::read_dir(out)
        .map_err(|e| crate::harness::HarnessError::io(out, e))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().to_string()))
        .collect();
    names.sort();
    for n in &names {
        let svg_path = out.join(format!("{n}.svg"));
        let svg = std::fs::read_to_string(&svg_path)
            .map_err(|e| crate::harness::HarnessError::io(&svg_path, e))?;
        let png =
            crate::plot::png::svg_to_png(&svg, crate::plot::png::PNG_WIDTH_PX).map_err(|e| {
                crate::harness::HarnessError::Plot {
                    path: svg_path.display().to_string(),
                    message: e,
                }
            })?;
        let p = out.join(format!("{n}.png"));
        crate::io::write_atomic(&p, &png).map_err(|e| crate::harness::HarnessError::io(&p, e))?;
    }
    Ok(names)
}

/// Each `[NAME](NAME.svg)` link of the index table gains its picture
/// (`[png](NAME.png)`), and a gallery after the table shows every picture
/// under its figure's caption.
fn link_pictures(index: &mut Vec<String>, pictures: &[String]) {
    let mut gallery = vec![String::new(), "## Pictures".to_string(), String::new()];
    gallery.push(format!(
        "PNG renderings of the SVGs ({} px wide: 8.5 cm at 300 dpi; text in the system's \
         sans-serif font, so their bytes depend on the machine that drew them — the SVG is the \
         figure of record).",
        crate::plot::png::PNG_WIDTH_PX
    ));
    for row in index.iter_mut().filter(|r| r.starts_with("| [")) {
        let cells: Vec<&str> = row.split(" | ").collect();
        let caption = cells.get(1).copied().unwrap_or("").to_string();
        let mut first = cells[0].to_string();
        for n in pictures {
            let link = format!("[{n}]({n}.svg)");
            if first.contains(&link) {
                first = first.replace(&link, &format!("{link} ([png]({n}.png))"));
                gallery.push(String::new());
                gallery.push(format!("**{n}**: {caption}"));
                gallery.push(String::new());
                gallery.push(format!("![{n}]({n}.png)"));
            }
        }
        let rest: Vec<&str> = cells[1..].to_vec();
        *row = std::iter::once(first.as_str())
            .chain(rest)
            .collect::<Vec<_>>()
            .join(" | ");
    }
    index.extend(gallery);
}

/// Write each figure as SVG + CSV into `out`; its row of the index.
fn write_figures(out: &Path, plots: &[Figure], index: &mut Vec<String>) -> Result<(), Error> {
    for (pl, what, src) in plots {
        let svg = out.join(format!("{}.svg", pl.name));
        crate::plot::write_svg(pl, &svg)?;
        let meta = [
            ("written by", "validate figures".to_string()),
            ("drawn from", src.replace("<br>", " and ").replace('`', "")),
        ];
        let csv = out.join(format!("{}.csv", pl.name));
        crate::table::write(&csv, &crate::harness::plot::plot_csv(pl, &meta))
            .map_err(|e| crate::harness::HarnessError::io(&csv, e))?;
        index.push(format!("| [{n}]({n}.svg) | {what} | {src} |", n = pl.name));
    }
    Ok(())
}

/// The MD series of column `col` (error bars from `col_err`) against `x`.
fn md_series(t: &Table, p: &Path, x: Vec<f64>, col: &str) -> Result<Series, Error> {
    Ok(series(
        "MD (±1 standard error)",
        x,
        t.col(col, p)?,
        Some(t.col(&format!("{col}_err"), p)?),
        true,
    ))
}
