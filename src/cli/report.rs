//! `validate report`, `validate scenes`, `validate bless`.
//!
//! * `report [--suite quick|full|long] [--scene NAME…] [--out FILE.md] [--json FILE] [--gate]`:
//!   runs the scenes (in parallel), compares with golden data, writes the
//!   markdown verdict to FILE.md (plots as SVG in `FILE_plots/` beside it)
//!   or to stdout (no plots). The declared findings of the golden folder
//!   (`findings.toml`, pinned in `findings_pins.json`) are applied
//!   (`harness::declared`). Exit 0 when all checks pass; with `--gate`,
//!   1 on any FAIL/REGRESSION/ERROR/CHANGED, FINDINGs allowed (without
//!   `--gate`, 0 unless the harness itself fails); 2 on bad input (unknown
//!   scene or suite, bad declarations).
//! * `scenes [--suite S] [--json]`: the registry, with suite and expected cost.
//! * `bless [SCENE…]`: regenerate golden data (the only writer of golden/)
//!   and print a diff summary against the old data.
//! * `bless --findings [SCENE…]`: pin the declared findings of the named
//!   scenes (default: every scene with a declaration) in
//!   `golden/findings_pins.json`, the only writer of that file.
use crate::Error;
use crate::harness::{
    HarnessError, Outcome, Report, SceneContext, Suite, declared, findings, golden,
    provenance::Provenance, report as md, report::Summary, runner,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `validate report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// What goes to stderr (from the global `-q` / `-v`).
    #[arg(skip)]
    pub verbosity: super::Verbosity,
    /// The suite to run (ignored when --scene is given).
    #[arg(long, value_enum, default_value = "quick")]
    pub suite: Suite,
    /// Run only these scenes (repeatable, or several after one flag).
    #[arg(long, num_args = 1..)]
    pub scene: Vec<String>,
    /// Write the markdown here (plots go to `<stem>_plots/` beside it);
    /// default: stdout, without plots.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write the full results as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Exit 1 on any FAIL, REGRESSION, ERROR or CHANGED (the CI gate;
    /// declared FINDINGs are allowed).
    #[arg(long)]
    pub gate: bool,
    /// Golden-data folder [default: $VALIDATE_GOLDEN_DIR, else ./golden,
    /// else golden/ of the build tree; the first that exists].
    #[arg(long)]
    pub golden_dir: Option<PathBuf>,
    /// `--threads`.
    #[command(flatten)]
    pub threads: super::args::ThreadsArgs,
    /// Test only: deliberately perturb one physics rule to prove the gate.
    #[arg(long, value_enum, hide = true, default_value = "none")]
    pub test_perturb: crate::perturb::Perturbation,
    /// Run no scene: judge the results of a finished run (its `--json`)
    /// again under the current declared findings and pins, e.g. after
    /// declaring the findings of a nightly full-suite run. The physics
    /// and golden verdicts are the run's own.
    #[arg(long, conflicts_with_all = ["scene", "test_perturb"])]
    pub rejudge: Option<PathBuf>,
}

/// Arguments of `validate scenes`.
#[derive(Debug, clap::Args)]
pub struct ScenesArgs {
    /// Only the scenes of this suite.
    #[arg(long, value_enum)]
    pub suite: Option<Suite>,
    /// JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `validate bless`.
#[derive(Debug, clap::Args)]
pub struct BlessArgs {
    /// What goes to stderr (from the global `-q` / `-v`).
    #[arg(skip)]
    pub verbosity: super::Verbosity,
    /// Scenes to bless (default: every scene, or those of --suite).
    pub scenes: Vec<String>,
    /// Bless the scenes of this suite (ignored when scenes are named).
    #[arg(long, value_enum)]
    pub suite: Option<Suite>,
    /// Golden-data folder to write [default: $VALIDATE_GOLDEN_DIR, else
    /// golden/ of the build tree].
    #[arg(long)]
    pub golden_dir: Option<PathBuf>,
    /// `--threads`.
    #[command(flatten)]
    pub threads: super::args::ThreadsArgs,
    /// Also write the markdown report of the blessing run (physics checks
    /// only: there is nothing to compare with) to this file.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Also write the blessing run's results as JSON, as `report --json`
    /// does (its commit: the one the run started at). A later `bless
    /// --findings --from-report FILE` pins its findings without running
    /// the scenes again.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Pin the declared findings (golden/findings.toml) of the scenes
    /// (default: every scene with a declaration) in
    /// golden/findings_pins.json; no other golden file is written.
    #[arg(long)]
    pub findings: bool,
    /// With `--findings`: take the measured values from the JSON of a
    /// finished `validate report` run (e.g. the nightly full suite)
    /// instead of running the scenes again. The pins record that run's
    /// commit. Its declared checks count as the FAIL they were before the
    /// declarations were applied (FINDING, or REGRESSION of a moved pin).
    #[arg(long, requires = "findings")]
    pub from_report: Option<PathBuf>,
    /// Rewrite the golden tables still in the first CSV dialect (`#`
    /// provenance lines, names without units) in the current one, values
    /// copied bit for bit and the original provenance kept; runs no scene
    /// and writes nothing else.
    #[arg(long, conflicts_with_all = ["findings", "scenes", "suite"])]
    pub migrate_dialect: bool,
}

/// The report JSON at `path`, judged again under the declarations and pins
/// of `golden_dir` (`validate report --rejudge`).
fn rejudge(path: &Path, golden_dir: &Path) -> Result<Report, Error> {
    let old = read_report(path)?;
    let decls = findings::load(golden_dir)?;
    let all = crate::scenes::registry();
    let registered: Vec<&str> = all.iter().map(|s| s.name()).collect();
    decls.check_scenes(&registered)?;
    let mut runs = old.scenes;
    undeclare(&mut runs);
    for run in runs.iter_mut() {
        declared::apply(&decls, &run.info.name, &mut run.output.checks);
    }
    let mut r = Report::new(
        old.suite,
        crate::perturb::Perturbation::None,
        runs,
        old.total_seconds,
    );
    r.perturbation = old.perturbation;
    r.environment = old.environment;
    Ok(r)
}

/// The report written as JSON at `path` (`--from-report`, `--rejudge`).
fn read_report(path: &Path) -> Result<Report, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        source: e,
    })?;
    Ok(serde_json::from_str(&text).map_err(|e| {
        crate::InvalidParameter::new(
            "--from-report/--rejudge",
            path.display(),
            format!("the JSON of a `validate report` run ({e})"),
        )
    })?)
}

/// Undo the declarations applied to `runs`: each declared finding's
/// outcome goes back to what the physics rule said (FAIL for a FINDING or
/// a moved pin, PASS for a CHANGED), and the stale-declaration checks are
/// dropped.
fn undeclare(runs: &mut [runner::SceneRun]) {
    let stale = declared::stale_name("");
    for s in runs.iter_mut() {
        s.output.checks.retain(|c| !c.name.starts_with(&stale));
    }
    for c in runs.iter_mut().flat_map(|s| s.output.checks.iter_mut()) {
        if c.declared.take().is_some() {
            c.outcome = match c.outcome {
                Outcome::Finding | Outcome::Regression => Outcome::Fail,
                Outcome::Changed => Outcome::Pass,
                o => o,
            };
        }
    }
}

/// The exit code of `validate report`: 1 with `--gate` unless the gate
/// passes ([`Summary::gate_passes`]: no FAIL, REGRESSION, ERROR or
/// CHANGED), else 0.
pub fn gate_exit_code(summary: &Summary, gate: bool) -> u8 {
    u8::from(gate && !summary.gate_passes())
}

/// Write an output file with [`crate::io::write_atomic`] (missing folders
/// created, devices and FIFOs written through, regular files replaced
/// atomically).
fn write_file(path: &Path, text: &str) -> Result<(), Error> {
    crate::io::write_atomic(path, text.as_bytes()).map_err(|e| HarnessError::io(path, e).into())
}

/// The plot folder `<stem>_plots/` beside a markdown output, and its name;
/// `None` when the markdown goes to standard output (`-`), a device or a
/// FIFO (`/dev/null`, `/dev/stdout`, a pipe): no folder is ever created
/// beside a device, and such a report has no plots.
pub fn plots_dir_of(out: &Path, default_stem: &str) -> Option<(PathBuf, String)> {
    if crate::io::is_stdout(out) {
        return None;
    }
    let target = crate::io::resolve(out).unwrap_or_else(|_| out.to_path_buf());
    if crate::io::target_kind(&target) == crate::io::TargetKind::Special {
        return None;
    }
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| default_stem.into());
    let plots_name = format!("{stem}_plots");
    let plots_dir = out
        .parent()
        .map_or_else(|| PathBuf::from(&plots_name), |p| p.join(&plots_name));
    Some((plots_dir, plots_name))
}

/// Plan a markdown output and its plot folder (derived: `<stem>_plots/`).
fn plan_markdown(
    plan: &mut crate::io::OutputPlan,
    flag: crate::Param,
    out: &Path,
    default_stem: &str,
) {
    plan.file(flag.clone(), out);
    if let Some((plots_dir, _)) = plots_dir_of(out, default_stem) {
        plan.folder(flag, &plots_dir, crate::io::Shape::Folder);
    }
}

/// Write the markdown of `r` to `out` and its plots into the plot folder:
/// the markdown is written even when the plots are not; the first failure
/// is returned.
fn write_markdown(r: &Report, out: &Path, default_stem: &str) -> Result<(), Error> {
    match plots_dir_of(out, default_stem) {
        Some((plots_dir, plots_name)) => {
            let plots = md::write_plots(r, &plots_dir).map_err(Error::from);
            let text = write_file(out, &md::render_markdown(r, Some(&plots_name)));
            plots.and(text)
        }
        None => write_file(out, &md::render_markdown(r, None)),
    }
}

/// Run the selected scenes and build the report (library entry of
/// `validate report`), with no progress lines.
///
/// # Errors
/// Unknown scene (invalid input); thread-pool failure.
pub fn build_report(
    suite: Suite,
    names: &[String],
    golden_dir: &Path,
    threads: Option<usize>,
    perturbation: crate::perturb::Perturbation,
) -> Result<Report, Error> {
    run_suite(suite, names, golden_dir, threads, perturbation, false)
}

/// [`build_report`], with a progress line per scene on stderr when `progress`.
fn run_suite(
    suite: Suite,
    names: &[String],
    golden_dir: &Path,
    threads: Option<usize>,
    perturbation: crate::perturb::Perturbation,
    progress: bool,
) -> Result<Report, Error> {
    let all = crate::scenes::registry();
    let selected = crate::scenes::select(&all, suite, names)?;
    let decls = findings::load(golden_dir)?;
    let registered: Vec<&str> = all.iter().map(|s| s.name()).collect();
    decls.check_scenes(&registered)?;
    let ctx = SceneContext { perturbation };
    let t0 = Instant::now();
    let runs = super::args::ThreadsArgs { count: threads }
        .install(|| runner::run_all(&selected, &ctx, Some(golden_dir), &decls, progress))?;
    let total = t0.elapsed().as_secs_f64();
    let mut r = Report::new(
        if names.is_empty() { Some(suite) } else { None },
        perturbation,
        runs,
        total,
    );
    if let Some(n) = threads {
        r.environment.threads = n;
    }
    Ok(r)
}

/// Run `validate report`.
///
/// # Errors
/// Bad input (exit 2) or a harness failure (exit 1).
pub fn run_report(a: ReportArgs) -> Result<u8, Error> {
    // Found at run time (golden::resolve): flag, environment, ./golden,
    // the build tree; missing everywhere is bad input naming each place.
    let gdir = golden::resolve(a.golden_dir.as_deref())?;
    // Outputs are checked before the suite runs (bad path: exit 2).
    let mut plan = crate::io::OutputPlan::new();
    match &a.out {
        Some(out) => plan_markdown(&mut plan, crate::Param::Out, out, "report"),
        None => {
            plan.stdout("--out (none: the markdown on standard output)");
        }
    }
    if let Some(j) = &a.json {
        plan.file("--json", j);
    }
    if let Some(r) = &a.rejudge {
        plan.input("--rejudge", r, None);
    }
    plan.input(
        "--golden-dir",
        &gdir.join(findings::DECLARATIONS_FILE),
        None,
    )
    .input("--golden-dir", &gdir.join(findings::PINS_FILE), None);
    plan.check()?;
    let report = match &a.rejudge {
        Some(path) => rejudge(path, &gdir)?,
        None => run_suite(
            a.suite,
            &a.scene,
            &gdir,
            a.threads.count,
            a.test_perturb,
            a.verbosity.status(),
        )?,
    };
    // Write what can be written (files first, standard output last);
    // report the first failure afterwards.
    let mut first_error: Option<Error> = None;
    if let Some(j) = &a.json {
        let written = serde_json::to_string_pretty(&report)
            .map_err(|e| HarnessError::io(j, e).into())
            .and_then(|text| write_file(j, &(text + "\n")));
        if let Err(e) = written {
            first_error.get_or_insert(e);
        }
    }
    match &a.out {
        Some(out) => {
            if let Err(e) = write_markdown(&report, out, "report") {
                first_error.get_or_insert(e);
            }
        }
        None => {
            if let Err(e) = crate::io::write_stdout(md::render_markdown(&report, None).as_bytes()) {
                first_error.get_or_insert(HarnessError::io(Path::new("standard output"), e).into());
            }
        }
    }
    if let Some(e) = first_error {
        return Err(e);
    }
    let s = report.summary;
    crate::status!(a.verbosity, "[harness] {}", s.counts_label());
    Ok(gate_exit_code(&s, a.gate))
}

/// Run `validate scenes`.
///
/// # Errors
/// None in practice (serialisation of the listing).
pub fn run_scenes(a: ScenesArgs) -> Result<u8, Error> {
    let all = crate::scenes::registry();
    let infos: Vec<runner::SceneInfo> = all
        .iter()
        .filter(|s| a.suite.is_none_or(|x| s.suites().contains(&x)))
        .map(|s| runner::SceneInfo::of(s.as_ref()))
        .collect();
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&infos).map_err(|e| HarnessError::Io {
                path: "stdout".into(),
                message: e.to_string()
            })?
        );
        return Ok(0);
    }
    println!("| scene | suites | expected cost | description |");
    println!("|---|---|---|---|");
    for i in &infos {
        let suites: Vec<&str> = i.suites.iter().map(|s| s.label()).collect();
        println!(
            "| {} | {} | {:.1} s | {} |",
            i.name,
            suites.join("+"),
            i.expected_seconds,
            i.description
        );
    }
    let quick: f64 = infos
        .iter()
        .filter(|i| i.suites.contains(&Suite::Quick))
        .map(|i| i.expected_seconds)
        .sum();
    let full: f64 = infos
        .iter()
        .filter(|i| i.suites.contains(&Suite::Full))
        .map(|i| i.expected_seconds)
        .sum();
    let long: f64 = infos
        .iter()
        .filter(|i| i.suites.contains(&Suite::Long))
        .map(|i| i.expected_seconds)
        .sum();
    // The cost of the suite asked for (all without --suite).
    match a.suite {
        Some(Suite::Quick) => println!("\nexpected single-core cost: quick {quick:.0} s"),
        Some(Suite::Full) => println!("\nexpected single-core cost: full {full:.0} s"),
        Some(Suite::Long) => println!("\nexpected single-core cost: long {long:.0} s"),
        None => println!(
            "\nexpected single-core cost: quick {quick:.0} s, full {full:.0} s, long {long:.0} s"
        ),
    }
    Ok(0)
}

/// Run `validate bless`.
///
/// # Errors
/// Unknown scene (exit 2); file-system failure (exit 1).
pub fn run_bless(a: BlessArgs) -> Result<u8, Error> {
    let gdir = a.golden_dir.clone().unwrap_or_else(|| {
        std::env::var_os(golden::GOLDEN_DIR_ENV)
            .filter(|v| !v.is_empty())
            .map_or_else(golden::default_dir, PathBuf::from)
    });
    let mut plan = crate::io::OutputPlan::new();
    plan.folder("--golden-dir", &gdir, crate::io::Shape::Folder);
    if let Some(path) = &a.report {
        plan_markdown(&mut plan, crate::Param::Report, path, "bless");
    }
    if let Some(j) = &a.json {
        plan.file("--json", j);
    }
    if let Some(r) = &a.from_report {
        plan.input("--from-report", r, None);
    }
    plan.check()?;
    if a.migrate_dialect {
        let note = format!(
            "layout only, values copied bit for bit: validate bless --migrate-dialect at commit {} on {}",
            crate::harness::provenance::commit(),
            crate::harness::provenance::utc_now()
        );
        let done = crate::harness::migrate::migrate_dir(&gdir, &note)?;
        for f in &done {
            println!(
                "migrated {} (values bitwise identical, read back)",
                f.display()
            );
        }
        println!(
            "{} golden tables migrated in {}",
            done.len(),
            gdir.display()
        );
        return Ok(0);
    }
    let all = crate::scenes::registry();
    let decls = findings::load(&gdir)?;
    let registered: Vec<&str> = all.iter().map(|s| s.name()).collect();
    decls.check_scenes(&registered)?;
    let names = a.scenes.clone();
    let names = if a.findings && names.is_empty() {
        let declared = declared_in_suite(&decls, &all, a.suite);
        if declared.is_empty() {
            println!("no declared findings to pin in {}", gdir.display());
            return Ok(0);
        }
        declared
    } else {
        names
    };
    let selected: Vec<_> = match (names.is_empty(), a.suite) {
        (true, None) => all.iter().map(|s| s.as_ref()).collect(),
        (true, Some(s)) => crate::scenes::select(&all, s, &[])?,
        (false, _) => crate::scenes::select(&all, Suite::Full, &names)?,
    };
    let ctx = SceneContext {
        perturbation: crate::perturb::Perturbation::None,
    };
    let t0 = Instant::now();
    // The commit of the code that runs, read before the scenes: a commit
    // made while a long bless runs must not become its provenance.
    let start_commit = crate::harness::provenance::commit();
    let none = findings::Findings::none();
    let (runs, run_commit) = match &a.from_report {
        Some(path) => {
            let wanted: Vec<&str> = selected.iter().map(|s| s.name()).collect();
            let (runs, commit) = runs_from_report(path, &wanted)?;
            (runs, Some(commit))
        }
        None => (
            a.threads
                .install(|| runner::run_all(&selected, &ctx, None, &none, a.verbosity.status()))?,
            None,
        ),
    };
    // The report of the blessing run is written after the golden data
    // (a report that cannot be written never costs them).
    let write_report = || -> Result<(), Error> {
        if a.report.is_none() && a.json.is_none() {
            return Ok(());
        }
        let mut r = Report::new(
            a.suite,
            crate::perturb::Perturbation::None,
            runs.clone(),
            t0.elapsed().as_secs_f64(),
        );
        r.environment.commit = run_commit.clone().unwrap_or_else(|| start_commit.clone());
        let json = a.json.as_ref().map(|j| {
            serde_json::to_string_pretty(&r)
                .map_err(|e| HarnessError::io(j, e).into())
                .and_then(|text| write_file(j, &(text + "\n")))
        });
        let markdown = a
            .report
            .as_ref()
            .map(|path| write_markdown(&r, path, "bless"));
        json.unwrap_or(Ok(())).and(markdown.unwrap_or(Ok(())))
    };
    let command = crate::harness::provenance::portable_command(
        &std::iter::once("validate".to_string())
            .chain(std::env::args().skip(1))
            .collect::<Vec<_>>(),
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")),
    );
    let (commit, rustc, date) = (
        run_commit.clone().unwrap_or_else(|| start_commit.clone()),
        crate::harness::provenance::rustc_version(),
        crate::harness::provenance::utc_now(),
    );
    let prov_of = |run: &runner::SceneRun| Provenance {
        scene: run.info.name.clone(),
        parameters: run.info.parameters.clone(),
        seed: run.info.seed,
        command: command.clone(),
        commit: commit.clone(),
        rustc: rustc.clone(),
        date: date.clone(),
    };
    if a.findings {
        let (pins, log) = declared::bless_pins(&decls, &runs, &decls.pins, &prov_of)?;
        for l in &log {
            println!("{l}");
        }
        let path = findings::write_pins(&gdir, &pins);
        let report = write_report();
        let path = path?;
        println!(
            "wrote {}: pinned the declared findings of {} scenes",
            path.display(),
            runs.len()
        );
        report?;
        return Ok(0);
    }
    let blessed = bless_goldens(&gdir, &runs, &prov_of);
    let report = write_report();
    let not_passing = blessed?;
    note_declared(&decls, &runs);
    println!(
        "blessed {} scenes; {not_passing} physics checks not passing",
        runs.len()
    );
    report?;
    Ok(0)
}

/// The scenes with declared findings, within `suite` if given.
fn declared_in_suite(
    decls: &findings::Findings,
    all: &[Box<dyn crate::harness::Scene>],
    suite: Option<Suite>,
) -> Vec<String> {
    let mut names = decls.scenes();
    let in_suite = |n: &String| {
        suite.is_none_or(|s| all.iter().any(|x| x.name() == n && x.suites().contains(&s)))
    };
    names.retain(in_suite);
    names
}

/// The runs of the `wanted` scenes in the report JSON at `path`
/// (`--from-report`), undeclared, and that run's commit.
fn runs_from_report(
    path: &Path,
    wanted: &[&str],
) -> Result<(Vec<runner::SceneRun>, String), Error> {
    let report = read_report(path)?;
    let commit = report.environment.commit;
    let mut all_runs = report.scenes;
    undeclare(&mut all_runs);
    let runs: Vec<_> = all_runs
        .into_iter()
        .filter(|r| wanted.contains(&r.info.name.as_str()))
        .collect();
    if let Some(missing) = wanted
        .iter()
        .find(|w| !runs.iter().any(|r| r.info.name == **w))
    {
        return Err(crate::InvalidParameter::new(
            "--from-report",
            path.display(),
            format!("a report that ran scene {missing}"),
        )
        .into());
    }
    Ok((runs, commit))
}

/// Write the golden data of each run, printing how it compares with the
/// old; the number of physics checks not passing.
fn bless_goldens(
    gdir: &Path,
    runs: &[runner::SceneRun],
    prov_of: &dyn Fn(&runner::SceneRun) -> Provenance,
) -> Result<usize, Error> {
    let mut not_passing = 0;
    for run in runs {
        let bad: Vec<&str> = run
            .output
            .checks
            .iter()
            .filter(|c| c.outcome != Outcome::Pass)
            .map(|c| c.name.as_str())
            .collect();
        if !bad.is_empty() {
            not_passing += bad.len();
            println!(
                "warning: {}: physics checks not passing at bless time: {}",
                run.info.name,
                bad.join("; ")
            );
        }
        if run.output.golden.is_empty() {
            continue;
        }
        let diff = golden::compare(gdir, &run.info.name, &run.output.golden);
        for c in &diff {
            let state = match c.outcome {
                Outcome::Pass => "unchanged within tolerance".to_string(),
                Outcome::Error => "new (no previous golden value)".to_string(),
                _ => format!("CHANGED beyond tolerance ({})", c.rule.label()),
            };
            let dev = match c.deviation {
                Some(crate::harness::Deviation::Sigma(s)) => format!(", {s:.2}σ"),
                Some(crate::harness::Deviation::Relative(r)) => format!(", {r:.1e} rel"),
                _ => String::new(),
            };
            println!(
                "{}: {}: {state}{dev}",
                run.info.name,
                c.name.trim_start_matches("golden ")
            );
        }
        for (t, same) in golden::identical_tables(gdir, &run.info.name, &run.output.golden) {
            println!(
                "{}: table {t}: {}",
                run.info.name,
                if same {
                    "every value bitwise identical to the stored table"
                } else {
                    "values differ from the stored table"
                }
            );
        }
        for f in golden::write(gdir, &prov_of(run), &run.output.golden)? {
            println!("wrote {}", f.display());
        }
    }
    Ok(not_passing)
}

/// A note for each run with declared findings: their pins stay.
fn note_declared(decls: &findings::Findings, runs: &[runner::SceneRun]) {
    for run in runs {
        if decls.of_scene(&run.info.name).next().is_some() {
            println!(
                "note: {} has declared findings; their pins are not rewritten by this bless: \
                 check them with `validate report --scene {0}` and re-pin on purpose with \
                 `validate bless --findings {0}`",
                run.info.name
            );
        }
    }
}
