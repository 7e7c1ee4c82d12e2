//! Running scenes: in parallel, collected in registry order, with golden
//! comparison, the declared findings applied, and per-scene timing.
use super::check::{Check, Outcome, Rule};
use super::declared;
use super::findings::Findings;
use super::golden;
use super::scene::{Family, Scene, SceneContext, SceneOutput, Suite};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The static description of a scene, as listed by `validate scenes`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneInfo {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Suites.
    pub suites: Vec<Suite>,
    /// Expected cost (s).
    pub expected_seconds: f64,
    /// Family.
    pub family: Family,
    /// Seed.
    pub seed: Option<u64>,
    /// Parameters.
    pub parameters: serde_json::Value,
}

impl SceneInfo {
    /// Describe `s`.
    pub fn of(s: &dyn Scene) -> Self {
        Self {
            name: s.name().into(),
            description: s.description().into(),
            suites: s.suites().to_vec(),
            expected_seconds: s.expected_seconds(),
            family: s.family(),
            seed: s.seed(),
            parameters: s.parameters(),
        }
    }
}

/// One scene's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneRun {
    /// The scene.
    pub info: SceneInfo,
    /// What it returned, with the golden checks appended to `checks`.
    pub output: SceneOutput,
    /// Wall-clock seconds of `Scene::run`.
    pub seconds: f64,
}

impl SceneRun {
    /// Count of checks with this outcome.
    pub fn count(&self, o: Outcome) -> usize {
        self.output.checks.iter().filter(|c| c.outcome == o).count()
    }
}

/// Run one scene, catching panics as an `Error` check; compare its golden
/// items with `golden_dir` when given; then apply the declarations of
/// `findings` to its checks ([`declared::apply`]; [`Findings::none`] keeps
/// every verdict).
pub fn run_one(
    scene: &dyn Scene,
    ctx: &SceneContext,
    golden_dir: Option<&Path>,
    findings: &Findings,
) -> SceneRun {
    let t0 = Instant::now();
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| scene.run(ctx)));
    let seconds = t0.elapsed().as_secs_f64();
    let mut output = match result {
        Ok(o) => o,
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            SceneOutput {
                checks: vec![Check::error(
                    "scene",
                    &format!("scene panicked: {msg}"),
                    Rule::Exact,
                )],
                ..Default::default()
            }
        }
    };
    for c in output.checks.iter_mut() {
        if c.seconds == 0.0 {
            c.seconds = seconds;
        }
    }
    if let Some(dir) = golden_dir {
        let mut g = golden::compare(dir, scene.name(), &output.golden);
        for c in g.iter_mut() {
            c.seconds = seconds;
        }
        output.checks.extend(g);
    }
    declared::apply(findings, scene.name(), &mut output.checks);
    for c in output.checks.iter_mut() {
        if c.seconds == 0.0 {
            c.seconds = seconds;
        }
    }
    SceneRun {
        info: SceneInfo::of(scene),
        output,
        seconds,
    }
}

/// Run `scenes` in parallel on the current rayon pool. Results come back in
/// the order of `scenes` whatever the thread count. Progress lines go to
/// stderr when `progress` is set.
pub fn run_all(
    scenes: &[&dyn Scene],
    ctx: &SceneContext,
    golden_dir: Option<&Path>,
    findings: &Findings,
    progress: bool,
) -> Vec<SceneRun> {
    let done = AtomicUsize::new(0);
    let total = scenes.len();
    scenes
        .par_iter()
        .map(|s| {
            if progress {
                eprintln!(
                    "[harness] start {} (expected ~{:.0} s)",
                    s.name(),
                    s.expected_seconds()
                );
            }
            let r = run_one(*s, ctx, golden_dir, findings);
            if progress {
                let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                let bad = r
                    .output
                    .checks
                    .iter()
                    .filter(|c| !matches!(c.outcome, Outcome::Pass | Outcome::Finding))
                    .count();
                eprintln!(
                    "[harness] {k}/{total} done {} in {:.2} s: {} checks, {} not passing",
                    s.name(),
                    r.seconds,
                    r.output.checks.len(),
                    bad
                );
            }
            r
        })
        .collect()
}
