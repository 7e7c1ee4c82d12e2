//! The run driver: a configured engine run with the plan's observers, its
//! recorded parameters and result, the run errors, and resumable or
//! periodically checkpointed runs.
use super::*;

/// Why a run with observables failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// An input outside its allowed range (exit code 2).
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// The engine failed.
    #[error(transparent)]
    Md(#[from] MdError),
    /// An observable cannot be estimated (e.g. fewer than 2 samples).
    #[error(
        "observable {observable}: {source}; run longer or sample more often (a longer measured run or a shorter sampling interval)"
    )]
    Statistics {
        /// The observable's name.
        observable: &'static str,
        /// The underlying statistics error.
        #[source]
        source: StatsError,
    },
    /// The engine did not deliver what an observer needs (a bug, not input).
    #[error("engine-observer contract violated: {0}")]
    Contract(String),
    /// Writing an output file failed.
    #[error("i/o error on {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
}

impl RunError {
    /// True for bad input (exit code 2): an invalid parameter, or an engine
    /// error that is the caller's input.
    pub fn is_invalid_input(&self) -> bool {
        match self {
            RunError::Invalid(_) => true,
            RunError::Md(e) => e.is_invalid_input(),
            _ => false,
        }
    }

    /// The offending input, when the error is one.
    pub fn invalid_parameter(&self) -> Option<&InvalidParameter> {
        match self {
            RunError::Invalid(p) => Some(p),
            RunError::Md(e) => e.invalid_parameter(),
            _ => None,
        }
    }
}

/// Attach an observable name to a statistics error.
pub(crate) fn stat<T>(observable: &'static str, r: Result<T, StatsError>) -> Result<T, RunError> {
    r.map_err(|source| RunError::Statistics { observable, source })
}

/// Parameters of a run as recorded in its JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// The engine configuration (as run, including the virial grid).
    pub config: MdConfig,
    /// The plan.
    pub plan: RunPlan,
    /// Number of disks N.
    pub n: usize,
    /// Covered area fraction ν = N (π/4)/A (A wall to wall, or L²).
    pub nu: f64,
    /// The paper's f = N/(π n_c R_int² (Ω² − 1)) (annulus only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f: Option<f64>,
    /// `"main"`, `"swapped"` or `"box"`.
    pub setting: String,
}

impl Parameters {
    fn of(cfg: &MdConfig, plan: &RunPlan) -> Self {
        let (f, setting) = match cfg.domain() {
            Domain::Annulus {
                r_int,
                omega,
                inner,
                ..
            } => (
                Some(crate::units::f_of_n(cfg.n(), *r_int, *omega)),
                if matches!(inner, crate::md::WallKind::Thermal { .. }) {
                    "main"
                } else {
                    "swapped"
                },
            ),
            Domain::PeriodicBox { .. } => (None, "box"),
        };
        Self {
            config: cfg.clone(),
            plan: plan.clone(),
            n: cfg.n(),
            nu: cfg.nu(),
            f,
            setting: setting.to_string(),
        }
    }
}

/// The result of [`run_md`]: the JSON of `validate md run`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MdResult {
    /// What was run.
    pub parameters: Parameters,
    /// Disk–disk collisions since the start (warm-up included).
    pub collisions: u64,
    /// All events since the start.
    pub events: u64,
    /// Wall-clock seconds of this call (the only non-deterministic field
    /// with `collisions_per_second`).
    pub seconds: f64,
    /// Collisions of this call per wall-clock second.
    pub collisions_per_second: f64,
    /// Collisions made elastic by the TC model since the start.
    pub tc_elastic_collisions: u64,
    /// Samples taken (after the warm-up).
    pub samples: u64,
    /// Simulation time at the end.
    pub time: f64,
    /// True if the engine ran out of events before the requested length
    /// (e.g. a box of inelastic disks that came to rest): the observables
    /// then cover a shorter run than asked.
    pub exhausted: bool,
    /// The requested observables.
    pub observables: Observables,
    /// Audit mode only: what was checked and the worst figures found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub audit: Option<AuditSummary>,
}

/// What audit mode checked in one run, and the worst figures found (the
/// run fails with [`MdError::Audit`] if any check is violated, so these
/// are the margins of a passing run).
///
/// The engine checks, after every disk–disk collision and wall hit, the
/// disks involved against their neighbours (distance ≥ 1 −
/// [`crate::tol::AUDIT_OVERLAP`]) and the walls; every `full_check_every`
/// such events, and at the end, every disk, and the energy ledger
/// (|residual| ≤ [`crate::tol::ENERGY_LEDGER_REL`] × scale).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AuditSummary {
    /// Events processed in this call with audit checks on.
    pub events_audited: u64,
    /// A full check (all disks, energy ledger) every this many audited
    /// events, max(N, 1000), and one at the end.
    pub full_check_every: u64,
    /// Overlap tolerance of the per-event checks.
    pub overlap_tolerance: f64,
    /// Largest overlap 1 − (closest pair distance), ≥ 0, over every sample
    /// and the final state (0: no pair closer than contact).
    pub worst_overlap: f64,
    /// Closest pair distance found at the samples and the end (d = 1).
    pub min_pair_distance: f64,
    /// States measured for `worst_overlap` (samples + the final state).
    pub states_measured: u64,
    /// Final energy-ledger residual KE(t) − KE(0) − (injected − dissipated).
    pub ledger_residual: f64,
    /// The same relative to KE(0) + KE(t) + |injected| + dissipated.
    pub ledger_residual_relative: f64,
    /// Tolerance of the relative ledger residual.
    pub ledger_tolerance: f64,
}

/// Closest centre-to-centre distance among `pos` (minimum image in a box
/// of side `side`), by a hashed grid of unit cells; +∞ for fewer than two.
pub fn min_pair_distance(pos: &[[f64; 2]], periodic: Option<f64>) -> f64 {
    use std::collections::HashMap;
    // cells of side ≥ 1: the box side split into m whole cells
    let (m, side) = match periodic {
        Some(l) => {
            let m = l.floor().max(1.0) as i64;
            (Some(m), l / m as f64)
        }
        None => (None, 1.0),
    };
    let cell = |p: &[f64; 2]| {
        let (a, b) = ((p[0] / side).floor() as i64, (p[1] / side).floor() as i64);
        match m {
            Some(m) => (a.clamp(0, m - 1), b.clamp(0, m - 1)),
            None => (a, b),
        }
    };
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, p) in pos.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i);
    }
    let mut best = f64::INFINITY;
    for (i, p) in pos.iter().enumerate() {
        let (cx, cy) = cell(p);
        let mut seen = Vec::with_capacity(9);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let mut key = (cx + dx, cy + dy);
                if let Some(m) = m {
                    key = (key.0.rem_euclid(m), key.1.rem_euclid(m));
                }
                if seen.contains(&key) {
                    continue;
                }
                seen.push(key);
                let Some(list) = grid.get(&key) else { continue };
                for &j in list {
                    if j <= i {
                        continue;
                    }
                    let (mut ddx, mut ddy) = (p[0] - pos[j][0], p[1] - pos[j][1]);
                    if let Some(l) = periodic {
                        ddx -= l * (ddx / l).round();
                        ddy -= l * (ddy / l).round();
                    }
                    best = best.min((ddx * ddx + ddy * ddy).sqrt());
                }
            }
        }
    }
    best
}

/// A start in a mismatch message: `uniform`, or the radial table's source.
fn start_name(s: &crate::md::Start) -> String {
    match s {
        crate::md::Start::Uniform => "uniform".into(),
        crate::md::Start::Radial(t) => format!("radial ({})", t.source()),
    }
}

/// Why a [`SampleGuard`] stopped a run.
struct TooManySamples(InvalidParameter);

/// Watches a fixed-time sampling schedule: more than [`MAX_SAMPLES`]
/// samples taken, or (after 10⁴ samples) a projection from the measured
/// collisions per sample of more than 10 × [`MAX_SAMPLES`] by the end, stops
/// the run (an unwind with [`TooManySamples`], caught by
/// [`run_md_resumable`]). The a-priori bound of
/// [`PlanSpec::validate_for`] cannot know the collision rate; this one
/// measures it.
struct SampleGuard {
    every_time: f64,
    target_collisions: f64,
    /// Samples of the whole run (a resumed run's earlier ones included).
    samples: u64,
    /// Samples of this call, and the collision count at its first.
    seen: u64,
    first: Option<u64>,
}

impl Observer for SampleGuard {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        self.samples += 1;
        self.seen += 1;
        let first = *self.first.get_or_insert(view.collisions);
        let taken = self.samples as f64;
        let per_sample = (view.collisions - first) as f64 / self.seen as f64;
        // No collision yet between these samples: at most one per `seen`
        // samples, a finite bound (the interval is far below the time
        // between collisions).
        let rate = per_sample.max(1.0 / self.seen as f64);
        let mut projected = taken;
        if self.seen >= 10_000 {
            let left = (self.target_collisions - view.collisions as f64).max(0.0);
            projected = taken + left / rate;
        }
        if taken > MAX_SAMPLES || projected > 10.0 * MAX_SAMPLES {
            let factor = (projected / MAX_SAMPLES).max(taken / MAX_SAMPLES);
            std::panic::resume_unwind(Box::new(TooManySamples(InvalidParameter::new(
                crate::Param::SampleEveryTime,
                self.every_time,
                format!(
                    "an interval giving at most {MAX_SAMPLES:e} samples: this run measured {} collisions per sample and would take about {projected:.3e} samples; try ≥ {:.3e}",
                    if per_sample > 0.0 {
                        format!("{per_sample:.3}")
                    } else {
                        format!("fewer than {rate:.1e}")
                    },
                    1.2 * self.every_time * factor
                ),
            ))));
        }
    }
}

/// The closest pair distance at each sample (audit mode).
struct AuditProbe {
    periodic: Option<f64>,
    min_distance: f64,
    states: u64,
}

impl Observer for AuditProbe {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        self.min_distance = self
            .min_distance
            .min(min_pair_distance(view.positions, self.periodic));
        self.states += 1;
    }
}

/// Everything needed to continue a run: engine checkpoint, observers with
/// their pending samples, and what was asked. Serialisable (the CLI's
/// `--checkpoint` file).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunState {
    /// The engine configuration the run used (virial grid included).
    pub config: MdConfig,
    /// The plan of the run that wrote this state.
    pub plan: RunPlan,
    /// The engine's full state.
    pub engine: crate::md::checkpoint::Checkpoint,
    /// The observers' accumulated samples.
    pub observers: ObserverSet,
    /// Hex SHA-256 of the JSON of everything above (configuration, plan,
    /// engine, observers): everything a resume reads. Set by
    /// [`RunState::seal`], checked by [`RunState::verify`].
    #[serde(default)]
    pub digest: String,
}

impl RunState {
    fn content_digest(&self) -> String {
        use sha2::{Digest, Sha256};
        let text =
            serde_json::to_string(&(&self.config, &self.plan, &self.engine, &self.observers))
                .unwrap_or_default();
        Sha256::digest(text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// Set [`RunState::digest`] from the current content.
    pub fn seal(&mut self) {
        self.digest = self.content_digest();
    }

    /// Check [`RunState::digest`] against the content.
    ///
    /// # Errors
    /// Why the state cannot be trusted (missing digest, or a mismatch: the
    /// file is corrupt or was edited).
    pub fn verify(&self) -> Result<(), String> {
        if self.digest.is_empty() {
            return Err("no digest (not a checkpoint written by this version)".into());
        }
        if self.content_digest() != self.digest {
            return Err(
                "digest mismatch: the configuration, plan, engine or observer sections were changed (file corrupt or edited)"
                    .into(),
            );
        }
        Ok(())
    }

    /// Why this state cannot continue a run of `cfg` (`None` if it can).
    /// The progress flag and audit mode may differ; everything physical
    /// must be equal.
    pub fn mismatch(&self, cfg: &MdConfig) -> Option<String> {
        let a = &self.config;
        // every difference, checkpoint's value first
        let mut why: Vec<String> = Vec::new();
        let mut differ = |what: &str, x: String, y: String| {
            if x != y {
                why.push(format!("{what} {x} ≠ {y}"));
            }
        };
        differ("N", a.n().to_string(), cfg.n().to_string());
        match (a.domain(), cfg.domain()) {
            (
                Domain::Annulus {
                    r_int: r1,
                    omega: o1,
                    inner: i1,
                    outer: u1,
                },
                Domain::Annulus {
                    r_int: r2,
                    omega: o2,
                    inner: i2,
                    outer: u2,
                },
            ) => {
                differ("R_int", r1.to_string(), r2.to_string());
                differ("Ω", o1.to_string(), o2.to_string());
                differ("inner wall", format!("{i1:?}"), format!("{i2:?}"));
                differ("outer wall", format!("{u1:?}"), format!("{u2:?}"));
            }
            (Domain::PeriodicBox { side: l1 }, Domain::PeriodicBox { side: l2 }) => {
                differ("box side", l1.to_string(), l2.to_string());
            }
            (d1, d2) => differ("domain", format!("{d1:?}"), format!("{d2:?}")),
        }
        differ("μ", a.mu().to_string(), cfg.mu().to_string());
        differ("t_c", a.tc().to_string(), cfg.tc().to_string());
        differ(
            "T_0",
            a.initial_temperature().to_string(),
            cfg.initial_temperature().to_string(),
        );
        differ("seed", a.seed().to_string(), cfg.seed().to_string());
        differ("start", start_name(a.start()), start_name(cfg.start()));
        if why.is_empty() && a.domain() != cfg.domain() {
            why.push("domain differs".into());
        }
        (!why.is_empty()).then(|| why.join(", "))
    }

    /// Why this state cannot be continued with `plan` (`None` if it can):
    /// everything but `cpp` (which may grow), the snapshot file and the
    /// snapshot spacing must match.
    pub fn plan_mismatch(&self, plan: &RunPlan) -> Option<String> {
        let a = &self.plan;
        let same = a.warmup_cpp == plan.warmup_cpp
            && a.sample_every_cpp == plan.sample_every_cpp
            && a.sample_every_time == plan.sample_every_time
            && a.observe == plan.observe
            && a.bins == plan.bins
            && a.kmax == plan.kmax
            && a.p1_bin_width == plan.p1_bin_width
            && a.max_velocity_samples == plan.max_velocity_samples;
        if !same {
            return Some(
                "warm-up, sampling interval, observables, bins, kmax or p1 bin width differ".into(),
            );
        }
        if plan.cpp < a.cpp {
            return Some(format!(
                "the measured length cpp = {} is below the checkpoint's {}",
                plan.cpp, a.cpp
            ));
        }
        None
    }
}

/// Run the MD engine with the observables of `plan` and collect their
/// estimates. Deterministic for a given `cfg` (seed included) and `plan`,
/// except the wall-clock fields `seconds` and `collisions_per_second`.
///
/// # Errors
/// [`RunError::Invalid`] / [`RunError::Md`] for bad input or an engine
/// failure; [`RunError::Statistics`] when the run leaves too few samples
/// (fewer than 2; 3 for pressure); [`RunError::Io`] from snapshots.
pub fn run_md(cfg: &MdConfig, plan: &RunPlan) -> Result<MdResult, RunError> {
    // No final state: sealing it (JSON and SHA-256 of the whole engine)
    // costs ≈ 26 k instructions per disk, wasted when nobody continues it.
    let (result, _, snapshot_error) =
        run_md_keeping_outputs(cfg, plan, None, None, &mut |_| {}, false)?;
    match snapshot_error {
        Some(e) => Err(e),
        None => Ok(result),
    }
}

/// [`run_md`], optionally continuing `resume` (to the absolute length
/// `plan.warmup_cpp + plan.cpp`), returning also the final state for a
/// later continuation. A continued run gives the same result as an
/// uninterrupted one of the same total length.
///
/// # Errors
/// As [`run_md`]; [`RunError::Md`] (`MdError::Checkpoint`) if `resume`
/// does not match `cfg` or `plan`.
pub fn run_md_resumable(
    cfg: &MdConfig,
    plan: &RunPlan,
    resume: Option<RunState>,
) -> Result<(MdResult, RunState), RunError> {
    run_md_checkpointed(cfg, plan, resume, None, &mut |_| {})
}

/// Most periodic checkpoints one run may write.
pub const MAX_PERIODIC_CHECKPOINTS: f64 = 1e5;

/// [`run_md_resumable`], handing a sealed [`RunState`] to `on_checkpoint`
/// every `every_cpp` collisions per particle (at the absolute lengths
/// k · `every_cpp` below the end; the final state is returned as usual).
/// The run is the same, bitwise, as without periodic checkpoints, and a
/// resume from any of them gives the uninterrupted run's result.
///
/// # Errors
/// As [`run_md_resumable`]; [`RunError::Invalid`] (`--checkpoint-every`)
/// for an interval that is not finite and > 0 or gives more than
/// [`MAX_PERIODIC_CHECKPOINTS`] checkpoints.
pub fn run_md_checkpointed(
    cfg: &MdConfig,
    plan: &RunPlan,
    resume: Option<RunState>,
    every_cpp: Option<f64>,
    on_checkpoint: &mut dyn FnMut(&RunState),
) -> Result<(MdResult, RunState), RunError> {
    let (result, state, snapshot_error) =
        run_md_keeping_outputs(cfg, plan, resume, every_cpp, on_checkpoint, true)?;
    match (snapshot_error, state) {
        (Some(e), _) => Err(e),
        (None, Some(state)) => Ok((result, state)),
        (None, None) => Err(RunError::Contract("the final state was not kept".into())),
    }
}

/// [`run_md_checkpointed`], but a snapshot file that could not be written
/// does not cost the result: it is returned with the result and the final
/// state (whose `observables.snapshots` is then `None`), so that a caller
/// still writes its other outputs before reporting it. The final state is
/// built and sealed only if `keep_state` (sealing hashes the JSON of the
/// whole engine, ≈ 26 k instructions per disk).
///
/// # Errors
/// As [`run_md_checkpointed`], except the snapshot writer's.
pub fn run_md_keeping_outputs(
    cfg: &MdConfig,
    plan: &RunPlan,
    resume: Option<RunState>,
    every_cpp: Option<f64>,
    on_checkpoint: &mut dyn FnMut(&RunState),
    keep_state: bool,
) -> Result<(MdResult, Option<RunState>, Option<RunError>), RunError> {
    use crate::md::engine::{SampleSchedule, Stop};
    let target = plan.warmup_cpp + plan.cpp;
    check_checkpoint_every(every_cpp, target)?;
    let ecfg = plan.engine_config(cfg)?;
    let (mut engine, mut observers) = start_or_resume(cfg, plan, &ecfg, resume)?;
    observers.describe_snapshots(cfg);
    let schedule = SampleSchedule {
        warmup_cpp: plan.warmup_cpp,
        every_cpp: match plan.sample_every_time {
            Some(_) => None,
            None => Some(plan.sample_every_cpp),
        },
        every_time: plan.sample_every_time,
    };
    let events_before = engine.events();
    let mut probe = AuditProbe {
        periodic: match cfg.domain() {
            Domain::PeriodicBox { side } => Some(*side),
            Domain::Annulus { .. } => None,
        },
        min_distance: f64::INFINITY,
        states: 0,
    };
    let mut guard = plan.sample_every_time.map(|dt| SampleGuard {
        every_time: dt,
        target_collisions: (target * cfg.n() as f64).ceil(),
        samples: observers.samples,
        seen: 0,
        first: None,
    });
    let stops = chunk_ends(
        every_cpp,
        engine.collisions() as f64 / cfg.n() as f64,
        target,
    );
    let collisions_before = engine.collisions();
    // The progress display shows the whole run, not each chunk.
    engine.set_progress_total(Some((target * cfg.n() as f64).ceil() as u64));
    let mut seconds = 0.0;
    let mut summary = None;
    for (k, &stop_cpp) in stops.iter().enumerate() {
        let mut list: Vec<&mut dyn Observer> = vec![&mut observers];
        if ecfg.audit() {
            list.push(&mut probe);
        }
        if let Some(g) = guard.as_mut() {
            list.push(g);
        }
        let s = run_guarded(|| {
            engine.run(
                Stop::CollisionsPerParticle(stop_cpp),
                schedule.clone(),
                &mut list,
            )
        })?;
        drop(list);
        seconds += s.seconds;
        let last = k + 1 == stops.len() || s.exhausted;
        if !last {
            on_checkpoint(&sealed_state(&ecfg, plan, &engine, &observers));
        }
        summary = Some(s);
        if last {
            break;
        }
    }
    let mut summary = summary.expect("at least one chunk (the target)");
    summary.seconds = seconds;
    summary.collisions_this_run = engine.collisions() - collisions_before;
    summary.collisions_per_second = if seconds > 0.0 {
        summary.collisions_this_run as f64 / seconds
    } else {
        0.0
    };
    let state = keep_state.then(|| sealed_state(&ecfg, plan, &engine, &observers));
    let mut snapshots = observers.snapshots.take();
    let snapshot_result = snapshots.as_mut().map(|o| o.finish()).transpose();
    let mut observables = observers.finish()?;
    observers.snapshots = snapshots;
    let snapshot_error = match snapshot_result {
        Ok(r) => {
            observables.snapshots = r;
            None
        }
        Err(e) => Some(e),
    };
    let audit = ecfg
        .audit()
        .then(|| audit_summary(&mut engine, &probe, summary.events - events_before, cfg.n()));
    let result = MdResult {
        parameters: Parameters::of(&ecfg, plan),
        collisions: summary.collisions,
        events: summary.events,
        seconds: summary.seconds,
        collisions_per_second: summary.collisions_per_second,
        tc_elastic_collisions: summary.tc_elastic_collisions,
        samples: observers.samples,
        time: summary.time,
        exhausted: summary.exhausted,
        observables,
        audit,
    };
    Ok((result, state, snapshot_error))
}

/// Refuse a `--checkpoint-every` interval that is not finite and > 0, or
/// that gives more than [`MAX_PERIODIC_CHECKPOINTS`] over `target` cpp.
fn check_checkpoint_every(every_cpp: Option<f64>, target: f64) -> Result<(), RunError> {
    match every_cpp {
        Some(e) if !(e.is_finite() && e > 0.0 && target / e <= MAX_PERIODIC_CHECKPOINTS) => {
            Err(InvalidParameter::new(
                crate::Param::CheckpointEvery,
                e,
                format!(
                    "{:.6e} ≤ interval (finite; at most {MAX_PERIODIC_CHECKPOINTS:e} checkpoints over the warm-up and measured length, {target} collisions per particle)",
                    target / MAX_PERIODIC_CHECKPOINTS
                ),
            )
            .into())
        }
        _ => Ok(()),
    }
}

/// A new engine and observers, or those of `resume` once its digest and its
/// match with this run's configuration and plan are verified.
fn start_or_resume(
    cfg: &MdConfig,
    plan: &RunPlan,
    ecfg: &MdConfig,
    resume: Option<RunState>,
) -> Result<(crate::md::engine::Engine, ObserverSet), RunError> {
    use crate::md::engine::Engine;
    Ok(match resume {
        None => (Engine::new(ecfg)?, ObserverSet::new(plan, cfg.domain())?),
        Some(state) => {
            state.verify().map_err(MdError::Checkpoint)?;
            if let Some(why) = state.mismatch(ecfg).or_else(|| state.plan_mismatch(plan)) {
                return Err(MdError::Checkpoint(format!("does not match this run: {why}")).into());
            }
            let engine = Engine::from_checkpoint(state.engine, ecfg)?;
            let mut observers = state.observers;
            observers.restart_snapshots(plan)?;
            (engine, observers)
        }
    })
}

/// Chunk ends in collisions per particle: the periodic checkpoints
/// `k · every_cpp` still ahead of `done_cpp`, then the `target`.
fn chunk_ends(every_cpp: Option<f64>, done_cpp: f64, target: f64) -> Vec<f64> {
    let mut stops: Vec<f64> = match every_cpp {
        Some(e) => (1..)
            .map(|k| k as f64 * e)
            .skip_while(|&c| c <= done_cpp)
            .take_while(|&c| c < target)
            .collect(),
        None => Vec::new(),
    };
    stops.push(target);
    stops
}

/// Run one engine chunk. A [`SampleGuard`] unwinds (without the panic
/// hook) out of the engine when a fixed-time schedule turns out to need
/// more than `MAX_SAMPLES` samples; the run is then refused naming
/// `--sample-every-time`. Any other panic is resumed.
fn run_guarded<T>(chunk: impl FnOnce() -> Result<T, MdError>) -> Result<T, RunError> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(chunk)) {
        Ok(r) => Ok(r?),
        Err(payload) => match payload.downcast::<TooManySamples>() {
            Ok(t) => Err(RunError::Invalid(t.0)),
            Err(other) => std::panic::resume_unwind(other),
        },
    }
}

/// The run's state now, sealed with its digest (a checkpoint).
fn sealed_state(
    ecfg: &MdConfig,
    plan: &RunPlan,
    engine: &crate::md::engine::Engine,
    observers: &ObserverSet,
) -> RunState {
    let mut state = RunState {
        config: ecfg.clone(),
        plan: plan.clone(),
        engine: engine.checkpoint(),
        observers: observers.clone(),
        digest: String::new(),
    };
    state.seal();
    state
}

/// The audit of a finished run: the closest approach seen (probe and final
/// state) and the energy ledger's residual, relative to the energy scale
/// `KE₀ + KE + |injected| + dissipated`.
fn audit_summary(
    engine: &mut crate::md::engine::Engine,
    probe: &AuditProbe,
    events_audited: u64,
    n: usize,
) -> AuditSummary {
    let residual = engine.energy_ledger_residual();
    let ke0 = engine.initial_kinetic_energy();
    let ke = engine.kinetic_energy();
    let view = engine.view();
    let scale = ke0 + ke + view.acc.energy_injected.abs() + view.acc.energy_dissipated;
    let min_d = probe
        .min_distance
        .min(min_pair_distance(view.positions, probe.periodic));
    AuditSummary {
        events_audited,
        full_check_every: (n as u64).max(1000),
        overlap_tolerance: crate::tol::AUDIT_OVERLAP,
        worst_overlap: (1.0 - min_d).max(0.0),
        min_pair_distance: min_d,
        states_measured: probe.states + 1,
        ledger_residual: residual,
        ledger_residual_relative: if scale > 0.0 {
            residual.abs() / scale
        } else {
            0.0
        },
        ledger_tolerance: crate::tol::ENERGY_LEDGER_REL,
    }
}
