//! `validate md run` and `validate bench md`.
//!
//! Raw flags become a validated [`MdConfig`] + [`RunPlan`], then the library
//! call [`crate::md::observables::run_md_resumable`]; the JSON result goes
//! to `--json FILE` (written atomically: temp file + rename, so an existing
//! output is never lost or half-written) or to stdout.
//!
//! Geometry and walls:
//! * main setting (default): thermal inner wall at T_w, outer wall elastic,
//!   or inelastic with `--mu-wall`;
//! * `--swapped`: thermal **outer** wall, and the other (inner) wall elastic,
//!   or inelastic with `--mu-wall` — `--mu-wall` always applies to the
//!   non-thermal wall;
//! * `--box`: periodic square box, side from `--n` and `--nu`
//!   (L = √(N π / (4 ν))).
//!
//! Density: exactly one of `--n` (number of disks), `--f` (the paper's
//! f = N/(π n_c R_int² (Ω² − 1)), n_c = 2/√3) or `--nu` (covered area
//! fraction ν = (π/(2√3)) f); in the box `--n` and `--nu` both.
//!
//! Run length: `--warmup-cpp` (default 1000 collisions per particle, no
//! samples), then `--cpp` measured (default 3000) with a sample every
//! `--sample-every-cpp` (default 150, as in the paper).
//!
//! `--checkpoint FILE` writes the full state (engine, observers, plan) at
//! the end; `--resume FILE` continues such a state up to the (possibly
//! larger) `--cpp`. Without configuration flags the checkpoint's own
//! configuration and plan are used; configuration flags that are given
//! must all match the checkpoint (else exit 2).
//!
//! Exit codes: 0 ok; 2 bad input (one line naming the flag and range);
//! 1 anything else (engine failure, too few samples, i/o).
use super::args::{
    AuditArgs, BinningArgs, OutputArgs, RunLengthArgs, SamplingArgs, SystemArgs, plan_spec,
};
use crate::Error;
use crate::InvalidParameter;
use crate::md::MdConfig;
use crate::md::observables::snapshots::write_atomic;
use crate::md::observables::{
    MdResult, ObservableKind, RunError, RunPlan, RunState, run_md_keeping_outputs,
};
use std::path::{Path, PathBuf};

/// Arguments of `validate md`.
#[derive(Debug, clap::Args)]
pub struct MdArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: MdCommand,
}

/// `validate md` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum MdCommand {
    /// One event-driven MD run with the requested observables.
    Run(Box<RunArgs>),
    /// One MD run against the matching hydrostatic state of each model
    /// (`--model`, repeatable): density L2, pressure ratio, wall T.
    CompareHydro(Box<super::compare_hydro::CompareArgs>),
}

/// Flags of `validate md run`. Negative numbers are accepted as values so
/// that they reach the range checks (one-line error naming the flag).
#[derive(Debug, Clone, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct RunArgs {
    /// What goes to stderr (from the global `-q` / `-v`).
    #[arg(skip)]
    pub verbosity: super::Verbosity,
    /// The annulus, its disks and walls, the seed.
    #[command(flatten)]
    pub system: SystemArgs,
    /// Periodic square box instead of the annulus (needs --n and --nu).
    // Listed between `--swapped` and `--t-wall` (the place it had before
    // the flag sets were shared).
    #[arg(long = "box", display_order = 8)]
    pub periodic_box: bool,
    /// Warm-up and measured length.
    #[command(flatten)]
    pub length: RunLengthArgs,
    /// `--sample-every-cpp`, `--sample-every-time`.
    #[command(flatten)]
    pub sampling: SamplingArgs,
    /// Comma-separated observables: energy, profile, temperature, pressure,
    /// spectrum, p1, com, mode, snapshots [default: energy].
    #[arg(long)]
    pub observe: Option<String>,
    /// Initial state: `uniform` (the paper's: uniform random disks,
    /// Maxwellian at T_0) or `annular` (drawn from the hydrostatic annular
    /// state of --start-model: centres with density ∝ n(r), uniform in θ,
    /// velocities Maxwellian at the local T(r); annulus only) [default:
    /// uniform].
    #[arg(long, value_enum)]
    pub start: Option<StartKind>,
    /// Hydrostatic model of `--start annular` (paper, jump, cooling, eos,
    /// all or a '+'-combination; not kappa-md) [default: jump].
    #[arg(long = "start-model", requires = "start")]
    pub start_model: Option<String>,
    /// TC-model duration t_c (0 switches it off) [default: 1e-5].
    #[arg(long)]
    pub tc: Option<f64>,
    /// Write the final state here (engine, observers, plan).
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Also write the --checkpoint file every this many collisions per
    /// particle (counted from the start, warm-up included), atomically
    /// replaced: a killed run loses at most one interval, and resuming from
    /// it gives the uninterrupted run's result bitwise.
    #[arg(long = "checkpoint-every", requires = "checkpoint")]
    pub checkpoint_every: Option<f64>,
    /// Continue the state in this checkpoint. Without configuration flags
    /// the run continues with the checkpoint's own configuration and plan
    /// (only `--cpp`, outputs, `--snapshots`/`--snapshot-every` and `--audit`
    /// apply); configuration flags that are given must match it.
    #[arg(long)]
    pub resume: Option<PathBuf>,
    /// `--json`, `--csv`.
    #[command(flatten)]
    pub outputs: OutputArgs,
    /// Extended-XYZ file for the `snapshots` observable.
    #[arg(long)]
    pub snapshots: Option<PathBuf>,
    /// Write a snapshot frame every this many samples [default: 1; with
    /// --resume: the checkpoint's].
    #[arg(long = "snapshot-every")]
    pub snapshot_every: Option<usize>,
    /// `--bins`, `--kmax`, `--p1-bin-width`.
    #[command(flatten)]
    pub binning: BinningArgs,
    /// `--audit`.
    #[command(flatten)]
    pub audit: AuditArgs,
}

/// `--start`: which initial state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StartKind {
    /// Uniform random disks, Maxwellian at T_0 (paper Sec. III).
    Uniform,
    /// Drawn from the hydrostatic annular state (`--start-model`).
    Annular,
}

/// Model of `--start annular` when `--start-model` is not given: the jump
/// model, the one closest to MD among those the growth operator
/// linearises about (VALIDATION.md, check 3).
pub const DEFAULT_START_MODEL: &str = "jump";

/// Run `validate md`.
///
/// # Errors
/// [`Error::Invalid`] / [`Error::Md`] for bad input (exit 2); other
/// failures are printed as one `error:` line and give exit code 1.
pub fn run(a: MdArgs) -> Result<u8, Error> {
    match a.command {
        MdCommand::Run(r) => run_one(&r),
        MdCommand::CompareHydro(c) => super::compare_hydro::run(&c),
    }
}

fn run_one(a: &RunArgs) -> Result<u8, Error> {
    // Outputs are checked before the run: an unwritable path is bad input
    // (exit 2), not a lost run.
    check_outputs(a)?;
    let (mut cfg, plan, resume) = start(a)?;
    if !a.verbosity.status() {
        cfg = cfg.with_progress(false); // -q: no progress bar or lines
    }
    if resume.is_none() {
        wall_event_warning(&cfg, &plan);
    }
    let mut periodic = |state: &RunState| {
        // A failed periodic write is reported and the run goes on (the
        // final write reports its own failure).
        if let Some(path) = &a.checkpoint {
            let written = serde_json::to_vec(state)
                .map_err(|e| RunError::Contract(format!("checkpoint not serialisable: {e}")))
                .and_then(|text| write_atomic(path, &text));
            if let Err(e) = written {
                eprintln!("warning: periodic checkpoint not written: {e}");
            }
        }
    };
    crate::detail!(
        a.verbosity,
        "md run: N = {}, ν = {:.6}, μ = {}, seed {}, t_c = {:e}; warm-up {} + {} collisions per disk, sampling every {}",
        cfg.n(),
        cfg.nu(),
        cfg.mu(),
        cfg.seed(),
        cfg.tc(),
        plan.warmup_cpp,
        plan.cpp,
        plan.sample_every_time
            .map_or(format!("{} cpp", plan.sample_every_cpp), |t| format!(
                "{t} time units"
            ))
    );
    // A snapshot file that failed does not cost the other outputs: they
    // are written, then its error is reported.
    let (result, state, snapshot_error) = run_md_keeping_outputs(
        &cfg,
        &plan,
        resume,
        a.checkpoint_every,
        &mut periodic,
        a.checkpoint.is_some(),
    )?;
    let written = write_outputs(a, &result, state.as_ref());
    print_summary(a, &result);
    match snapshot_error {
        Some(e) => Err(e.into()),
        None => written,
    }
}

/// Events of the probe of the slow-run warning (`wall_event_warning`).
pub const PROBE_EVENTS: u64 = 200_000;

/// Runs estimated to take longer than this (seconds) get a warning.
pub const SLOW_RUN_SECONDS: f64 = 600.0;

/// The estimate of the slow-run warning (`wall_event_warning`): events
/// per collision (a lower bound when the probe saw no collision), the
/// events the run needs and the seconds that takes at the probe's rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventEstimate {
    /// Events per disk–disk collision.
    pub events_per_collision: f64,
    /// True when the probe saw no collision (then a lower bound).
    pub lower_bound: bool,
    /// Events of the whole run.
    pub events: f64,
    /// Seconds at the probe's rate.
    pub seconds: f64,
}

/// Probe a geometry where wall events may swamp collisions (a radial room
/// R_ext − R_int − 1 below one diameter, or a wall restitution μ_w < ½):
/// [`PROBE_EVENTS`] events on a separate engine (the run itself is not
/// touched, so its result is unchanged), extrapolated to the run's length.
/// `None` for other geometries and the periodic box.
pub fn estimate_events(cfg: &MdConfig, plan: &RunPlan) -> Option<EventEstimate> {
    use crate::md::engine::{Engine, SampleSchedule, Stop};
    use crate::md::{Domain, WallKind};
    let Domain::Annulus {
        r_int,
        omega,
        inner,
        outer,
    } = cfg.domain()
    else {
        return None;
    };
    let room = r_int * (omega - 1.0) - 1.0;
    let low_mu = [inner, outer]
        .iter()
        .any(|w| matches!(w, WallKind::Inelastic { mu_wall } if *mu_wall < 0.5));
    if room >= 1.0 && !low_mu {
        return None;
    }
    let ecfg = plan
        .engine_config(cfg)
        .ok()?
        .with_progress(false)
        .with_audit(false);
    let mut e = Engine::new(&ecfg).ok()?;
    let schedule = SampleSchedule {
        warmup_cpp: f64::MAX,
        every_cpp: None,
        every_time: None,
    };
    let t = std::time::Instant::now();
    let s = e.run(Stop::Events(PROBE_EVENTS), schedule, &mut []).ok()?;
    let seconds = t.elapsed().as_secs_f64().max(1e-9);
    let lower_bound = s.collisions == 0;
    let per = s.events as f64 / (s.collisions.max(1) as f64);
    let events = per * cfg.n() as f64 * (plan.warmup_cpp + plan.cpp);
    Some(EventEstimate {
        events_per_collision: per,
        lower_bound,
        events,
        seconds: events * seconds / (s.events.max(1) as f64),
    })
}

/// A warning on stderr (also under `-q`) when [`estimate_events`] expects
/// the run to take longer than [`SLOW_RUN_SECONDS`]: how many events per
/// collision, how many events in all, and how long.
fn wall_event_warning(cfg: &MdConfig, plan: &RunPlan) {
    if let Some(e) = estimate_events(cfg, plan)
        && e.seconds > SLOW_RUN_SECONDS
    {
        eprintln!(
            "warning: this geometry makes {}{:.3e} events per disk–disk collision (wall events: a narrow annulus or an almost sticking wall); the run needs about {:.2e} events, {} at this machine's rate (a probe of {PROBE_EVENTS} events; shorten --cpp/--warmup-cpp, widen the annulus or raise --mu-wall)",
            if e.lower_bound { "more than " } else { "" },
            e.events_per_collision,
            e.events,
            crate::md::engine::progress::estimated_duration(e.seconds)
        );
    }
}

/// The configuration, plan and (with `--resume`) the checkpoint to start from.
fn start(a: &RunArgs) -> Result<(MdConfig, RunPlan, Option<RunState>), Error> {
    Ok(match &a.resume {
        None => {
            let (cfg, plan) = settings(a)?;
            (cfg, plan, None)
        }
        Some(path) => {
            let state = read_checkpoint(path)?;
            let (cfg, plan) = if names_configuration(a) {
                resumed_with_flags(a, path, &state)?
            } else {
                resumed_settings(a, &state)?
            };
            (cfg, plan, Some(state))
        }
    })
}

/// Write the JSON (or print it), the CSVs and the checkpoint: every output
/// that can be written, then the first failure (a bad checkpoint path
/// does not cost the JSON); `Ok(0)` when all were written.
fn write_outputs(a: &RunArgs, result: &MdResult, state: Option<&RunState>) -> Result<u8, Error> {
    let mut first_error: Option<Error> = None;
    let mut keep = |r: Result<(), Error>| {
        if let Err(e) = r {
            first_error.get_or_insert(e);
        }
    };
    // The JSON says the unit of each value (`units`, see md_csv).
    let json_value = serde_json::to_value(result).map(|mut v| {
        strip_progress(&mut v["parameters"]);
        if let Some(m) = v.as_object_mut() {
            m.insert("units".into(), super::md_csv::units_json());
        }
        v
    });
    let json_text = json_value
        .map_err(|e| e.to_string())
        .and_then(|v| serde_json::to_string_pretty(&v).map_err(|e| e.to_string()))
        .map_err(|e| -> Error {
            RunError::Contract(format!("result not serialisable: {e}")).into()
        });
    if let Some(dir) = &a.outputs.csv {
        let meta = [
            ("written by", "validate md run".to_string()),
            ("command", std::env::args().collect::<Vec<_>>().join(" ")),
            ("commit", crate::harness::provenance::commit()),
            (
                "parameters",
                serde_json::to_value(&result.parameters)
                    .map(|mut v| {
                        strip_progress(&mut v);
                        strip_start_table(&mut v);
                        v.to_string()
                    })
                    .unwrap_or_default(),
            ),
            (
                "units",
                "m = d = T_0 = 1; columns name [unit]; errors: one standard error (block averages)"
                    .to_string(),
            ),
        ];
        keep(
            super::md_csv::write(dir, result, &meta)
                .map(|files| {
                    for f in files {
                        crate::detail!(a.verbosity, "md run: wrote {}", f.display());
                    }
                })
                .map_err(Into::into),
        );
        // The pictures beside them (not into a stdout stream).
        if !crate::io::is_stdout(dir) {
            let pr = &result.parameters;
            let head = format!("N = {}, ν = {:.4}", pr.n, pr.nu);
            for p in super::md_plots::plots(result, &head) {
                let name = format!("{}.svg", p.name);
                let io = |source: std::io::Error| -> Error {
                    RunError::Io {
                        path: dir.join(&name).display().to_string(),
                        source,
                    }
                    .into()
                };
                keep(
                    crate::plot::render_svg(&p)
                        .map_err(|e| io(std::io::Error::other(e)))
                        .and_then(|svg| {
                            crate::io::write_in_folder(dir, &name, svg.as_bytes())
                                .map(|f| {
                                    crate::detail!(a.verbosity, "md run: wrote {}", f.display())
                                })
                                .map_err(io)
                        }),
                );
            }
        }
    }
    if let Some(path) = &a.checkpoint {
        keep(
            state
                .ok_or_else(|| RunError::Contract("no final state to write".into()))
                .and_then(|st| {
                    serde_json::to_vec(st).map_err(|e| {
                        RunError::Contract(format!("checkpoint not serialisable: {e}"))
                    })
                })
                .map_err(Into::into)
                .and_then(|text| Ok(write_atomic(path, &text)?)),
        );
    }
    // The JSON last: files first, so that a closed standard output
    // (SIGPIPE) cannot cost the checkpoint or the CSVs.
    let json_path = a
        .outputs
        .json
        .clone()
        .unwrap_or_else(|| PathBuf::from(crate::io::STDOUT));
    keep(json_text.and_then(|json| {
        let text = if crate::io::is_stdout(&json_path) {
            json + "\n"
        } else {
            json
        };
        Ok(write_atomic(&json_path, text.as_bytes())?)
    }));
    match first_error {
        Some(e) => Err(e),
        None => Ok(0),
    }
}

/// Drop `config.progress` from the JSON of a run's parameters: whether a
/// progress was shown (`-q`, a terminal or not) is no parameter of the run, and the
/// result's bytes must not depend on it.
fn strip_progress(parameters: &mut serde_json::Value) {
    if let Some(c) = parameters
        .get_mut("config")
        .and_then(serde_json::Value::as_object_mut)
    {
        c.remove("progress");
    }
}

/// A radial start's table stays in the JSON; in the CSV provenance line
/// its `source` says what it is.
fn strip_start_table(parameters: &mut serde_json::Value) {
    if let Some(t) = parameters
        .pointer_mut("/config/start")
        .and_then(serde_json::Value::as_object_mut)
    {
        for column in ["r", "density", "temperature"] {
            t.remove(column);
        }
    }
}

/// The summary line on stderr, and the audit's with `--audit`.
fn print_summary(a: &RunArgs, result: &MdResult) {
    crate::status!(
        a.verbosity,
        "md run: {} collisions in {:.2} s ({}), {} samples, t_c elastic {}",
        result.collisions,
        result.seconds,
        super::rate(result.collisions_per_second, "coll"),
        result.samples,
        result.tc_elastic_collisions
    );
    if let Some(au) = &result.audit {
        eprintln!(
            "md audit: {} events audited (all disks and the energy ledger every {} events and at the end), worst overlap {:.3e} (closest pair {:.12}, {} states measured; tolerance {:e}), ledger residual {:.3e} ({:.3e} relative; tolerance {:e})",
            au.events_audited,
            au.full_check_every,
            au.worst_overlap,
            au.min_pair_distance,
            au.states_measured,
            au.overlap_tolerance,
            au.ledger_residual,
            au.ledger_residual_relative,
            au.ledger_tolerance
        );
    }
}

/// The output plan of `md run` ([`crate::io::OutputPlan`]): the JSON (or
/// standard output), the checkpoint, the snapshots and the CSV folder,
/// against each other and against the `--resume` input (which only
/// `--checkpoint` may name: a checkpoint continued in place).
pub fn output_plan(a: &RunArgs) -> crate::io::OutputPlan {
    let mut plan = crate::io::OutputPlan::new();
    match &a.outputs.json {
        Some(p) => plan.file("--json", p),
        None => plan.stdout("--json (none: the result on standard output)"),
    };
    if let Some(p) = &a.checkpoint {
        plan.file("--checkpoint", p);
    }
    if let Some(p) = &a.snapshots {
        plan.file("--snapshots", p);
    }
    if let Some(d) = &a.outputs.csv {
        plan.folder("--csv", d, crate::io::Shape::FolderOrStdout);
    }
    if let Some(r) = &a.resume {
        plan.input("--resume", r, Some("--checkpoint".into()));
    }
    plan
}

/// Check every output path before the run ([`output_plan`]).
///
/// # Errors
/// [`Error::Invalid`] naming the flag.
fn check_outputs(a: &RunArgs) -> Result<(), Error> {
    Ok(output_plan(a).check()?)
}

/// Resume with configuration flags: they must repeat the checkpoint's
/// configuration. The configuration is compared first, so that a mismatch
/// is reported as such (`N 200 ≠ 300`) rather than as a complaint about a
/// sampling flag whose default does not fit.
///
/// # Errors
/// [`Error::Invalid`] naming `--resume`.
fn resumed_with_flags(
    a: &RunArgs,
    path: &Path,
    state: &RunState,
) -> Result<(MdConfig, RunPlan), Error> {
    let resume_err =
        |why: String| -> Error { InvalidParameter::new("--resume", path.display(), why).into() };
    let cfg = config_from(a).map_err(|e| {
        let given = a.system.given();
        let given = if given.is_empty() {
            "the sampling flags given".to_string()
        } else {
            given.join(" ")
        };
        resume_err(format!(
            "configuration flags that repeat the checkpoint's whole configuration, or none \
             (omit them to continue the checkpoint's own); {given} alone do not make a whole \
             configuration: {}",
            e.render()
        ))
    })?;
    if let Some(why) = state.mismatch(&cfg) {
        return Err(resume_err(format!(
            "a checkpoint of the same configuration ({why}; omit the configuration flags to \
             continue the checkpoint's own)"
        )));
    }
    let plan = plan_from(a, &cfg).map_err(|e| {
        resume_err(format!(
            "sampling flags that repeat the checkpoint's plan, or none; the flags given: {e}"
        ))
    })?;
    if let Some(why) = state.plan_mismatch(&plan) {
        return Err(resume_err(format!(
            "a checkpoint of the same plan ({why}; omit the configuration flags to continue the \
             checkpoint's own)"
        )));
    }
    Ok((cfg, plan))
}

/// Default of `--sample-every-cpp` (the paper's 150).
pub const DEFAULT_SAMPLE_EVERY_CPP: f64 = 150.0;
/// Default of `--observe`.
pub const DEFAULT_OBSERVE: &str = "energy";

/// True when any flag that defines the configuration or the sampling plan
/// is given (then a resumed checkpoint must match them all).
fn names_configuration(a: &RunArgs) -> bool {
    a.system.any_given()
        || a.periodic_box
        || a.length.warmup_cpp.is_some()
        || a.sampling.any_given()
        || a.observe.is_some()
        || a.start.is_some()
        || a.tc.is_some()
        || a.binning.any_given()
}

/// The configuration and plan of a checkpoint, continued: only the run
/// length (`--cpp`, default the checkpoint's), the snapshot output and
/// audit mode come from the flags.
///
/// # Errors
/// [`Error::Invalid`] from the plan's validation.
fn resumed_settings(a: &RunArgs, state: &RunState) -> Result<(MdConfig, RunPlan), Error> {
    let cfg = state.config.clone().with_audit(a.audit.on);
    let mut spec = state.plan.clone().into_spec();
    if let Some(cpp) = a.length.cpp {
        spec.cpp = cpp;
    }
    spec.snapshots = a.snapshots.clone();
    // The checkpoint's spacing unless given: a resumed snapshot file goes
    // on with the frames the uninterrupted run would write.
    spec.snapshot_every = a.snapshot_every.unwrap_or(spec.snapshot_every);
    let plan = RunPlan::new(spec, &cfg)?;
    Ok((cfg, plan))
}

/// Validated engine configuration and run plan from the flags.
///
/// # Errors
/// [`Error::Invalid`] / [`Error::Md`] naming the flag and range.
pub fn settings(a: &RunArgs) -> Result<(MdConfig, RunPlan), Error> {
    let cfg = config_from(a)?;
    let plan = plan_from(a, &cfg)?;
    Ok((cfg, plan))
}

/// The observables of `--observe` (default [`DEFAULT_OBSERVE`]); an empty
/// list is refused.
///
/// # Errors
/// [`Error::Invalid`] naming `--observe`.
fn observables(a: &RunArgs) -> Result<std::collections::BTreeSet<ObservableKind>, Error> {
    let list = a.observe.as_deref().unwrap_or(DEFAULT_OBSERVE);
    let observe = ObservableKind::parse_list(list)?;
    if observe.is_empty() {
        return Err(InvalidParameter::new(
            "--observe",
            format!("'{list}'"),
            "at least one of energy, profile, temperature, pressure, spectrum, p1, com, mode, snapshots",
        )
        .into());
    }
    Ok(observe)
}

/// The validated engine configuration from the flags.
///
/// # Errors
/// [`Error::Invalid`] / [`Error::Md`] naming the flag and range.
fn config_from(a: &RunArgs) -> Result<MdConfig, Error> {
    let cfg = a.system.run_config(a.periodic_box, a.tc, a.audit.on)?;
    if a.start != Some(StartKind::Annular) {
        return Ok(cfg);
    }
    // The library names the model `model`; here it is --start-model.
    let as_start_model =
        |e: &InvalidParameter| InvalidParameter::new("--start-model", &e.value, &e.allowed);
    let model = crate::hydro::model::HydroModel::parse(
        a.start_model.as_deref().unwrap_or(DEFAULT_START_MODEL),
    )
    .map_err(|e| as_start_model(&e))?;
    let table = crate::compare::start::annular_start(&cfg, model).map_err(|e| {
        match e.invalid_parameter() {
            Some(p) if p.param == crate::Param::Model => Error::from(as_start_model(p)),
            _ => Error::from(e),
        }
    })?;
    Ok(cfg.with_start(crate::md::Start::Radial(table))?)
}

/// The validated run plan from the flags, for `cfg`.
///
/// # Errors
/// [`Error::Invalid`] naming the flag and range.
fn plan_from(a: &RunArgs, cfg: &MdConfig) -> Result<RunPlan, Error> {
    let every = a.sampling.every(DEFAULT_SAMPLE_EVERY_CPP);
    let mut plan = plan_spec(&a.length, every, observables(a)?, &a.binning);
    plan.snapshots = a.snapshots.clone();
    plan.snapshot_every = a.snapshot_every.unwrap_or(1);
    Ok(RunPlan::new(plan, cfg)?)
}

/// `text` cut to 160 characters (a parser's message can quote a long line).
fn brief_text(text: &str) -> String {
    const MAX: usize = 160;
    match text.char_indices().nth(MAX) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_string(),
    }
}

/// Read a checkpoint written by `--checkpoint`.
///
/// # Errors
/// [`Error::Invalid`] naming `--resume` for a missing or corrupt file.
fn read_checkpoint(path: &Path) -> Result<RunState, Error> {
    let bad =
        |why: String| -> Error { InvalidParameter::new("--resume", path.display(), why).into() };
    let text = std::fs::read(path).map_err(|e| bad(format!("a readable checkpoint file ({e})")))?;
    let state: RunState = serde_json::from_slice(&text).map_err(|e| {
        // A JSON object with an engine format other than this build's is a
        // checkpoint of another version: say so, not which field it lacks.
        let format = serde_json::from_slice::<serde_json::Value>(&text)
            .ok()
            .and_then(|v| v.get("engine").and_then(|g| g.get("format")).and_then(|f| f.as_u64()));
        let this = crate::md::checkpoint::CHECKPOINT_FORMAT;
        match format {
            Some(f) if f != u64::from(this) => bad(format!(
                "a checkpoint of format {this}, the one this version of validate writes and reads (this file is format {f}, from another version: rerun it with this version)"
            )),
            _ => bad(format!(
                "a checkpoint of format {this} written by --checkpoint of this version (corrupt or from another version: {})",
                brief_text(&e.to_string())
            )),
        }
    })?;
    state.verify().map_err(|why| {
        bad(format!(
            "an unmodified checkpoint written by --checkpoint ({why})"
        ))
    })?;
    Ok(state)
}

/// Warm-up of each benchmark case, collisions per particle (not timed).
pub const BENCH_WARMUP_CPP: f64 = 20.0;
/// Timed length of each benchmark case, collisions per particle.
pub const BENCH_TIMED_CPP: f64 = 300.0;
/// Target: cost per collision at N = 50 176 over that at N = 4096, dense
/// box (issue 27).
pub const TARGET_COST_RATIO: f64 = 2.0;
/// Target: engine bytes per disk, cell grid included (issue 27).
pub const TARGET_BYTES_PER_DISK: f64 = 250.0;
/// Target: collisions per second of every paper case over the dense box
/// N = 4096 (issue 27).
pub const TARGET_PAPER_RATE_RATIO: f64 = 0.5;

/// A benchmark target and whether it was met.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BenchTarget {
    /// What is measured.
    pub name: String,
    /// Measured value.
    pub value: f64,
    /// `"≥"` or `"≤"` / `"<"`.
    pub relation: String,
    /// Target value.
    pub target: f64,
    /// Whether it was met.
    pub met: bool,
}

/// The in-run targets of issue 27 from the benchmark rows (matched by N
/// and geometry: the 4096- and 50 176-disk dense boxes, each paper
/// annulus row, all rows for memory). A missing row gives an unmet target
/// with value 0. The speed-ups over older builds are the targets of
/// `--against` ([`super::bench_ab`]).
pub fn bench_targets(rows: &[crate::md::bench::BenchRow]) -> Vec<BenchTarget> {
    let boxed = |n: usize| {
        rows.iter()
            .find(|r| r.n == n && r.case.starts_with("box") && r.nu > 0.4)
    };
    // the dense box N = 4096 is the rows' reference: the cost ratio is the
    // inverse of the large box's rate over it (median over rounds of the
    // ratio within a round)
    let ratio = match (boxed(4096), boxed(50_176)) {
        (Some(_), Some(b)) if b.rate_over_dense_box > 0.0 => 1.0 / b.rate_over_dense_box,
        _ => f64::INFINITY,
    };
    let with_grid =
        |r: &crate::md::bench::BenchRow| r.bytes_per_disk + r.grid_bytes as f64 / r.n as f64;
    let bytes = rows.iter().map(with_grid).fold(0.0, f64::max);
    let mut out = vec![
        BenchTarget {
            name: "cost per collision N=50176 / N=4096".into(),
            value: if ratio.is_finite() { ratio } else { 0.0 },
            relation: "≤".into(),
            target: TARGET_COST_RATIO,
            met: ratio <= TARGET_COST_RATIO,
        },
        BenchTarget {
            name: "bytes per disk incl. grid at its largest (max over cases)".into(),
            value: bytes,
            relation: "≤".into(),
            target: TARGET_BYTES_PER_DISK,
            met: bytes > 0.0 && bytes <= TARGET_BYTES_PER_DISK,
        },
    ];
    for (omega, n) in crate::md::bench::PAPER_CASES {
        let row = rows.iter().find(|r| {
            r.n == n && r.case.starts_with("paper") && r.case.contains(&format!("Omega={omega} "))
        });
        let rr = row.map_or(0.0, |r| r.rate_over_dense_box);
        out.push(BenchTarget {
            name: format!("rate / dense box, paper N={n} Omega={omega}"),
            value: rr,
            relation: "≥".into(),
            target: TARGET_PAPER_RATE_RATIO,
            met: rr >= TARGET_PAPER_RATE_RATIO,
        });
    }
    out
}

/// The speed-up targets of the `--against` rows, one per case and build.
pub fn ab_targets(rows: &[super::bench_ab::AbRow]) -> Vec<BenchTarget> {
    rows.iter()
        .flat_map(|r| {
            r.against.iter().map(|o| BenchTarget {
                name: format!("speed-up over {}, {}", o.binary, r.case),
                value: o.speedup,
                relation: "≥".into(),
                target: o.target,
                met: o.error.is_none()
                    && o.physics != super::bench_ab::AbPhysics::Differs
                    && o.speedup >= o.target,
            })
        })
        .collect()
}

/// Issue 21: the transport tallies may cost the hydro-limit comparison
/// run less than this fraction of extra MD time.
pub const TARGET_TRANSPORT_COST: f64 = 0.15;

/// Alternating repetitions of each transport-cost run (the faster counts).
pub const COST_REPETITIONS: usize = 3;

/// The file `validate bench md` writes into `--out-dir`.
pub const BENCH_MD_JSON: &str = "bench-md.json";

/// What `validate bench md --against` adds: the other builds, the
/// alternated rounds per case, whether to show progress.
#[derive(Debug, Clone, Copy)]
pub struct AbPlan<'a> {
    /// Other `validate` binaries (none: no A/B part).
    pub against: &'a [PathBuf],
    /// Alternated rounds per case.
    pub repetitions: usize,
    /// Progress lines on stderr.
    pub progress: bool,
}

/// `validate bench md`: [`crate::md::bench::run_bench`] (warm-up
/// [`BENCH_WARMUP_CPP`], timed [`BENCH_TIMED_CPP`] collisions per particle,
/// one core) as a table, then, with `--against`, the A/B cases of
/// [`super::bench_ab`] against the other builds, and the targets of issue
/// 27; writes `bench-md.json` (rows, A/B rows, targets, build profile)
/// into `out_dir` if given, atomically. A benchmark, not a test: exit
/// code 0 whether or not the targets are met (the table and JSON say
/// which).
///
/// # Errors
/// Engine errors; [`Error::Io`] writing the JSON or if another build's
/// run fails.
pub fn bench(out_dir: Option<&Path>, ab: &AbPlan<'_>) -> Result<u8, Error> {
    let rows = crate::md::bench::run_bench(
        BENCH_WARMUP_CPP,
        BENCH_TIMED_CPP,
        ab.repetitions,
        ab.progress,
    )?;
    let release = !cfg!(debug_assertions);
    println!(
        "bench md ({} build; warm-up {BENCH_WARMUP_CPP} cpp, timed {BENCH_TIMED_CPP} cpp, one core; thread CPU time, {} alternated rounds, ns/coll of the fastest, /box the median of the ratios within a round)",
        if release {
            "release"
        } else {
            "debug (use --release for real numbers)"
        },
        ab.repetitions
    );
    print!("{}", crate::md::bench::table(&rows));
    let cost = crate::compare::cost::transport_cost(COST_REPETITIONS)?;
    print!("{}", crate::compare::cost::table(&cost));
    let mut targets = bench_targets(&rows);
    let worst = cost
        .iter()
        .map(|r| r.cost)
        .fold(f64::NEG_INFINITY, f64::max);
    targets.push(BenchTarget {
        name: "transport tallies, extra MD time (max)".into(),
        value: worst,
        relation: "<".into(),
        target: TARGET_TRANSPORT_COST,
        met: worst < TARGET_TRANSPORT_COST,
    });
    let ab_rows = if ab.against.is_empty() {
        Vec::new()
    } else {
        let me = std::env::current_exe().map_err(|source| Error::Io {
            path: "the running validate binary".into(),
            source,
        })?;
        let rows = super::bench_ab::run_ab(&me, ab.against, ab.repetitions, ab.progress)?;
        println!(
            "bench md --against ({} alternated rounds per case; whole `md run` child, CPU time, the fastest round; speedup = other / this)",
            ab.repetitions
        );
        print!("{}", super::bench_ab::table(&rows));
        targets.extend(ab_targets(&rows));
        rows
    };
    println!(
        "{:<64} {:>12} {:>12} {:>5}",
        "target", "measured", "target", "met"
    );
    for t in &targets {
        println!(
            "{:<64} {:>12.4e} {:>2}{:>10.4e} {:>5}",
            t.name,
            t.value,
            t.relation,
            t.target,
            if t.met { "yes" } else { "NO" }
        );
    }
    if let Some(dir) = out_dir {
        let io = |source| Error::Io {
            path: dir.display().to_string(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(io)?;
        let v = serde_json::json!({
            "release": release,
            "warmup_cpp": BENCH_WARMUP_CPP,
            "timed_cpp": BENCH_TIMED_CPP,
            "rows": rows,
            "transport_cost": cost,
            "against": ab_rows,
            "targets": targets,
        });
        let text =
            serde_json::to_string_pretty(&v).map_err(|e| io(std::io::Error::other(e)))? + "\n";
        write_atomic(&dir.join(BENCH_MD_JSON), text.as_bytes())?;
    }
    Ok(0)
}

#[cfg(test)]
#[path = "md_tests.rs"]
mod tests;
