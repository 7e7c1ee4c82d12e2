//! The markdown verdict (and its JSON twin).
//!
//! Byte stability: for the same inputs the markdown is identical apart from
//! the volatile parts, which are marked so that [`strip_volatile`] removes
//! them: every wall-clock time is written inside `<sub>…</sub>` (the last
//! column of the checks table, the total, the error-against-run-time
//! tables), and the environment section follows the line
//! [`VOLATILE_MARKER`]. Floats use fixed formats; scenes and checks are in
//! registry order.
use super::HarnessError;
use super::check::{Check, Deviation, Measured, Outcome};
use super::plot;
use super::provenance::Environment;
use super::runner::SceneRun;
use super::scene::{Artifact, ArtifactKind, Family, Plot, Series, Suite};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The line after which everything is environment (volatile).
pub const VOLATILE_MARKER: &str = "<!-- volatile: environment below -->";

/// Counts of each outcome.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Summary {
    /// Checks passed.
    pub pass: usize,
    /// Checks failed.
    pub fail: usize,
    /// Checks regressed from golden.
    pub regression: usize,
    /// Checks that could not be computed.
    pub error: usize,
    /// Declared findings that disagree as declared (allowed by the gate).
    #[serde(default)]
    pub finding: usize,
    /// Declared findings that no longer disagree (fail the gate).
    #[serde(default)]
    pub changed: usize,
}

impl Summary {
    /// Count one check's outcome.
    pub fn add(&mut self, o: Outcome) {
        match o {
            Outcome::Pass => self.pass += 1,
            Outcome::Fail => self.fail += 1,
            Outcome::Regression => self.regression += 1,
            Outcome::Error => self.error += 1,
            Outcome::Finding => self.finding += 1,
            Outcome::Changed => self.changed += 1,
        }
    }
    /// Total number of checks.
    pub fn total(&self) -> usize {
        self.pass + self.fail + self.regression + self.error + self.finding + self.changed
    }
    /// True when every check passed (and there is at least one).
    pub fn all_pass(&self) -> bool {
        self.total() > 0 && self.pass == self.total()
    }
    /// The gate's verdict: at least one check, and no FAIL, REGRESSION,
    /// ERROR or CHANGED (declared FINDINGs are allowed).
    pub fn gate_passes(&self) -> bool {
        self.total() > 0 && self.pass + self.finding == self.total()
    }
    /// The headline counts: the historical `PASS n/m · FAIL · REGRESSION ·
    /// ERROR` while no check is declared, else every outcome.
    pub fn counts_label(&self) -> String {
        if self.finding == 0 && self.changed == 0 {
            format!(
                "PASS {}/{} · FAIL {} · REGRESSION {} · ERROR {}",
                self.pass,
                self.total(),
                self.fail,
                self.regression,
                self.error
            )
        } else {
            format!(
                "PASS {}/{} · FINDING {} · REGRESSION {} · FAIL {} · ERROR {} · CHANGED {}",
                self.pass,
                self.total(),
                self.finding,
                self.regression,
                self.fail,
                self.error,
                self.changed
            )
        }
    }
    /// The verdict word: PASS, "PASSING with findings" or NOT PASSING.
    pub fn verdict(&self) -> &'static str {
        if self.all_pass() {
            "PASS"
        } else if self.gate_passes() {
            "PASSING with findings"
        } else {
            "NOT PASSING"
        }
    }
}

/// A full report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The suite run, if selected by suite.
    pub suite: Option<Suite>,
    /// The active perturbation ("none" normally).
    pub perturbation: String,
    /// Scene results in registry order.
    pub scenes: Vec<SceneRun>,
    /// Outcome counts.
    pub summary: Summary,
    /// Total wall-clock seconds.
    pub total_seconds: f64,
    /// Machine.
    pub environment: Environment,
}

impl Report {
    /// Assemble from scene results.
    pub fn new(
        suite: Option<Suite>,
        perturbation: crate::perturb::Perturbation,
        scenes: Vec<SceneRun>,
        total_seconds: f64,
    ) -> Self {
        let mut s = Summary::default();
        for c in scenes.iter().flat_map(|r| &r.output.checks) {
            s.add(c.outcome);
        }
        Self {
            suite,
            perturbation: perturbation_label(perturbation).into(),
            scenes,
            summary: s,
            total_seconds,
            environment: Environment::capture(),
        }
    }
}

/// Name of a perturbation as given on the command line.
pub fn perturbation_label(p: crate::perturb::Perturbation) -> &'static str {
    use crate::perturb::Perturbation as P;
    match p {
        P::None => "none",
        P::ConstitutiveG => "constitutive-g",
        P::Restitution => "restitution",
    }
}

/// A wall-clock time, marked volatile.
pub fn fmt_secs(s: f64) -> String {
    format!("<sub>{s:.3} s</sub>")
}

/// A float in a fixed format: `{:.6}` for 0.01 ≤ |x| < 1e4, else `{:.4e}`.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if !x.is_finite() {
        format!("{x}")
    } else if (0.01..1e4).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.4e}")
    }
}

fn fmt_val(v: f64, e: f64) -> String {
    if e > 0.0 {
        format!("{} ± {:.2e}", fmt_num(v), e)
    } else {
        fmt_num(v)
    }
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn measured_cell(c: &Check) -> String {
    match &c.measured {
        None => "—".into(),
        Some(Measured::Number(v)) => fmt_val(v.value, v.error),
        Some(Measured::Text(t)) => format!("`{t}`"),
    }
}

fn reference_cell(c: &Check) -> String {
    let Some(r) = &c.reference else {
        return "—".into();
    };
    let v = match &c.reference_text {
        Some(t) => format!("`{t}`"),
        None => fmt_val(r.value.value, r.value.error),
    };
    format!("{v} ({})", r.source.label())
}

fn deviation_cell(c: &Check) -> String {
    match c.deviation {
        None => "—".into(),
        Some(Deviation::Sigma(s)) => format!("{s:.2}σ"),
        Some(Deviation::Relative(r)) => format!("{r:.1e} rel"),
        Some(Deviation::Margin(m)) => format!("margin {m:+.3e}"),
        Some(Deviation::Absolute(a)) => format!("{a:.1e} abs"),
        Some(Deviation::PValue(p)) => format!("p = {p:.4}"),
    }
}

fn plot_file(scene: &str, plot: &str) -> String {
    format!("{scene}__{plot}.svg")
}

fn plot_data_file(scene: &str, plot: &str) -> String {
    format!("{scene}__{plot}.csv")
}

fn artifact_file(scene: &str, a: &Artifact) -> String {
    format!("{scene}__{}.{}", a.name, a.kind.extension())
}

/// Render the markdown; plots are linked under `plots_rel` (a path relative
/// to the markdown file), or not linked when None.
pub fn render_markdown(r: &Report, plots_rel: Option<&str>) -> String {
    let mut m = String::new();
    let s = r.summary;
    let _ = writeln!(m, "# Validation report\n");
    let _ = writeln!(
        m,
        "**{}: {}** · total run time {}\n",
        s.verdict(),
        s.counts_label(),
        fmt_secs(r.total_seconds)
    );
    let suite = r.suite.map_or("selected scenes".to_string(), |x| {
        format!("suite `{}`", x.label())
    });
    let _ = writeln!(m, "{suite}, {} scenes.", r.scenes.len());
    if r.perturbation != "none" {
        let _ = writeln!(
            m,
            "\n> **TEST PERTURBATION ACTIVE: `{}`.** Physics has been deliberately altered to prove the gate; these results are not valid.",
            r.perturbation
        );
    }
    findings_table(&mut m, r);
    checks_table(&mut m, r);
    let _ = writeln!(m, "\n## Scenes\n");
    for run in &r.scenes {
        scene_section(&mut m, run, plots_rel);
    }
    work_plots(&mut m, r, plots_rel);
    let _ = writeln!(m, "{VOLATILE_MARKER}");
    let e = &r.environment;
    let _ = writeln!(m, "## Environment\n");
    let _ = writeln!(m, "- commit: `{}`", e.commit);
    let _ = writeln!(m, "- rustc: `{}`", e.rustc);
    let _ = writeln!(m, "- CPU: {}", e.cpu);
    let _ = writeln!(m, "- threads: {}", e.threads);
    let _ = writeln!(m, "- build profile: {}", e.profile);
    m
}

/// The header row and separator of a markdown table with `columns`.
fn table_head(m: &mut String, columns: &[&str]) {
    let _ = writeln!(m, "| {} |", columns.join(" | "));
    let _ = writeln!(m, "|{}", "---|".repeat(columns.len()));
}

/// The table of every check.
fn checks_table(m: &mut String, r: &Report) {
    let _ = writeln!(m, "\n## Checks\n");
    let _ = writeln!(
        m,
        "Run times (last column, in small print) are wall-clock and not byte-stable; everything else is.\n"
    );
    table_head(
        m,
        &[
            "scene",
            "check",
            "measured ± error",
            "reference ± error (source)",
            "tolerance rule",
            "deviation",
            "verdict",
            "run time",
        ],
    );
    for run in &r.scenes {
        for c in &run.output.checks {
            let _ = writeln!(
                m,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                run.info.name,
                cell(&c.name),
                cell(&measured_cell(c)),
                cell(&reference_cell(c)),
                cell(&c.rule.label()),
                cell(&deviation_cell(c)),
                if matches!(c.outcome, Outcome::Pass | Outcome::Finding) {
                    c.outcome.label().to_string()
                } else {
                    format!("**{}**", c.outcome.label())
                },
                fmt_secs(c.seconds)
            );
        }
    }
}

/// A scene's section: description, parameters, messages, plots, work.
fn scene_section(m: &mut String, run: &SceneRun, plots_rel: Option<&str>) {
    let i = &run.info;
    let _ = writeln!(m, "### {}\n", i.name);
    let _ = writeln!(m, "{}\n", i.description);
    let suites: Vec<&str> = i.suites.iter().map(|s| s.label()).collect();
    let _ = writeln!(
        m,
        "Family `{}`, suites {}, seed {}, run time {}.\n",
        i.family.label(),
        suites.join("+"),
        i.seed.map_or("none".into(), |x| x.to_string()),
        fmt_secs(run.seconds)
    );
    let _ = writeln!(m, "Parameters: `{}`\n", i.parameters);
    for c in &run.output.checks {
        if let Some(msg) = &c.message {
            let _ = writeln!(
                m,
                "- *{}* ({}): {}",
                c.name,
                c.outcome.label(),
                msg.replace('\n', " ")
            );
        }
    }
    for n in &run.output.notes {
        let _ = writeln!(m, "- {n}");
    }
    if run.output.checks.iter().any(|c| c.message.is_some()) || !run.output.notes.is_empty() {
        let _ = writeln!(m);
    }
    if let Some(rel) = plots_rel {
        scene_links(m, run, rel);
    }
    if !run.output.work.is_empty() {
        let _ = writeln!(m, "Error against run time:\n");
        table_head(m, &["output", "knob", "error", "run time"]);
        for w in &run.output.work {
            let _ = writeln!(
                m,
                "| {} | {} | {:.3e} | {} |",
                cell(&w.series),
                cell(&w.knob),
                w.error,
                fmt_secs(w.seconds)
            );
        }
        let _ = writeln!(m);
    }
}

/// The plots and artifacts of a scene, linked under `rel`.
fn scene_links(m: &mut String, run: &SceneRun, rel: &str) {
    let i = &run.info;
    for p in &run.output.plots {
        let _ = writeln!(
            m,
            "![{}]({rel}/{})\n\n[data (CSV)]({rel}/{})\n",
            p.title,
            plot_file(&i.name, &p.name),
            plot_data_file(&i.name, &p.name)
        );
    }
    for a in &run.output.artifacts {
        let file = artifact_file(&i.name, a);
        if a.kind == ArtifactKind::Svg {
            let _ = writeln!(m, "![{}]({rel}/{file})\n", a.title);
        } else {
            let _ = writeln!(m, "- [{}]({rel}/{file})", a.title);
        }
    }
    if run
        .output
        .artifacts
        .iter()
        .any(|a| a.kind != ArtifactKind::Svg)
    {
        let _ = writeln!(m);
    }
}

/// The error-against-run-time plots, one per family.
fn work_plots(m: &mut String, r: &Report, plots_rel: Option<&str>) {
    let families = families_with_work(r);
    if !families.is_empty() {
        let _ = writeln!(m, "## Error against run time\n");
        let _ = writeln!(
            m,
            "One plot per family (log₁₀ error against log₁₀ wall-clock seconds; the plots are not byte-stable).\n"
        );
        if let Some(rel) = plots_rel {
            for f in families {
                let _ = writeln!(m, "![{}]({rel}/work_{}.svg)\n", f.label(), f.label());
            }
        }
    }
}

/// The findings table: every declared check of the run (FINDING, and the
/// declared checks that turned CHANGED, REGRESSION or ERROR), with its
/// measured value, reference, deviation, the known magnitude and the
/// VALIDATION.md paragraph (as `VALIDATION.md#anchor` of the repository:
/// the report may be written anywhere, so no relative link would hold).
/// Nothing is written when no check is declared,
/// so a report without declarations keeps its bytes.
fn findings_table(m: &mut String, r: &Report) {
    let rows: Vec<(&str, &Check)> = r
        .scenes
        .iter()
        .flat_map(|run| {
            run.output
                .checks
                .iter()
                .map(move |c| (run.info.name.as_str(), c))
        })
        .filter(|(_, c)| c.declared.is_some())
        .collect();
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(m, "\n## Findings\n");
    let _ = writeln!(
        m,
        "Known disagreements with a physics reference, declared in golden/findings.toml, explained in VALIDATION.md and pinned in golden/findings_pins.json (see VALIDATION.md, *Declared findings*). FINDING: disagrees as declared; CHANGED: no longer disagrees; REGRESSION: moved beyond its pin.\n"
    );
    table_head(
        m,
        &[
            "scene",
            "check",
            "measured ± error",
            "reference ± error (source)",
            "deviation",
            "known",
            "explained in",
            "verdict",
        ],
    );
    for (scene, c) in rows {
        let Some(d) = &c.declared else { continue };
        let _ = writeln!(
            m,
            "| {scene} | {} | {} | {} | {} | {} (since {}) | `{}` | {} |",
            cell(&c.name),
            cell(&measured_cell(c)),
            cell(&reference_cell(c)),
            cell(&deviation_cell(c)),
            cell(&d.known),
            cell(&d.established),
            cell(&d.anchor),
            if c.outcome == Outcome::Finding {
                "FINDING".to_string()
            } else {
                format!("**{}**", c.outcome.label())
            }
        );
    }
}

fn families_with_work(r: &Report) -> Vec<Family> {
    let mut f: Vec<Family> = r
        .scenes
        .iter()
        .filter(|s| !s.output.work.is_empty())
        .map(|s| s.info.family)
        .collect();
    f.sort();
    f.dedup();
    f
}

/// Remove the volatile parts of a rendered report: every `<sub>…</sub>`
/// span becomes `<sub>-</sub>` and everything from [`VOLATILE_MARKER`] on
/// is dropped. Two runs on the same inputs give identical stripped text.
pub fn strip_volatile(md: &str) -> String {
    let body = md.split(VOLATILE_MARKER).next().unwrap_or(md);
    let mut out = String::with_capacity(body.len());
    let mut rest = body;
    while let Some(i) = rest.find("<sub>") {
        out += &rest[..i];
        match rest[i..].find("</sub>") {
            Some(j) => {
                out += "<sub>-</sub>";
                rest = &rest[i + j + "</sub>".len()..];
            }
            None => {
                out += &rest[i..];
                rest = "";
            }
        }
    }
    out += rest;
    out
}

/// The provenance lines of a report table of `scene`.
fn table_meta(r: &Report, scene: &str) -> Vec<(&'static str, String)> {
    vec![
        ("scene", scene.to_string()),
        ("written by", "validate report".into()),
        ("commit", r.environment.commit.clone()),
        ("perturbation", r.perturbation.clone()),
    ]
}

/// Write every plot of the report (scene plots and one error-against-run-time
/// plot per family) into `dir`. Returns the files written, sorted.
///
/// # Errors
/// `Io`/`Plot` on failure.
pub fn write_plots(r: &Report, dir: &Path) -> Result<Vec<PathBuf>, HarnessError> {
    std::fs::create_dir_all(dir).map_err(|e| HarnessError::io(dir, e))?;
    let mut files = Vec::new();
    for run in &r.scenes {
        for p in &run.output.plots {
            let path = dir.join(plot_file(&run.info.name, &p.name));
            plot::write_svg(p, &path)?;
            files.push(path);
            let data = dir.join(plot_data_file(&run.info.name, &p.name));
            crate::table::write(&data, &plot::plot_csv(p, &table_meta(r, &run.info.name)))
                .map_err(|e| HarnessError::io(&data, e))?;
            files.push(data);
        }
        for a in &run.output.artifacts {
            let path = dir.join(artifact_file(&run.info.name, a));
            // Tables in the one CSV dialect (crate::table): an ASCII header
            // row, the provenance in the sidecar.
            match a.kind {
                ArtifactKind::Csv => {
                    let mut m = table_meta(r, &run.info.name);
                    m.push(("table", a.title.clone()));
                    crate::table::write(&path, &crate::table::adopt(&m, &a.content))
                }
                _ => crate::io::write_atomic(&path, a.content.as_bytes()),
            }
            .map_err(|e| HarnessError::io(&path, e))?;
            files.push(path);
        }
    }
    for f in families_with_work(r) {
        let mut series: Vec<Series> = Vec::new();
        for run in r.scenes.iter().filter(|s| s.info.family == f) {
            let mut names: Vec<&str> = run.output.work.iter().map(|w| w.series.as_str()).collect();
            names.dedup();
            names.sort();
            names.dedup();
            for n in names {
                let pts: Vec<_> = run.output.work.iter().filter(|w| w.series == n).collect();
                series.push(Series {
                    label: format!("{}: {n}", run.info.name),
                    x: pts.iter().map(|w| w.seconds).collect(),
                    y: pts.iter().map(|w| w.error).collect(),
                    err: None,
                    points: true,
                    colour: None,
                });
            }
        }
        let p = Plot {
            name: format!("work_{}", f.label()),
            title: format!("error against run time: {}", f.label()),
            x_label: "run time [s]".into(),
            y_label: "error (as the scene defines it) [1]".into(),
            log_x: true,
            log_y: true,
            series,
        };
        let path = dir.join(format!("work_{}.svg", f.label()));
        plot::write_svg(&p, &path)?;
        files.push(path);
    }
    files.sort();
    Ok(files)
}
