//! What a declared finding does to a verdict, and how its pins are blessed.
//!
//! After a scene's checks (and its golden comparison) are computed, each
//! declaration of the scene ([`super::findings::Declaration`]) is applied
//! to the check of its name. The physics rule is evaluated exactly as
//! before; only the verdict of a declared check is translated:
//!
//! | the check (its own rule) | its value against the pin | outcome |
//! |---|---|---|
//! | FAIL | within the pin tolerance | FINDING (the gate allows it) |
//! | FAIL | beyond the pin tolerance | REGRESSION ("finding moved from X to Y") |
//! | FAIL | no pin blessed | ERROR (run `validate bless --findings SCENE`) |
//! | PASS | — | CHANGED (a known disagreement vanished) |
//! | ERROR, REGRESSION | — | unchanged |
//! | absent from the scene | — | ERROR (a stale declaration, never silent) |
//!
//! A check without a declaration keeps its verdict.
use super::HarnessError;
use super::check::{Check, Declared, Outcome, Rule};
use super::findings::{Findings, Pin, PinTolerance, PinsFile, ScenePins, measured_label};
use super::provenance::Provenance;
use super::runner::SceneRun;

/// The name of the ERROR check a stale declaration of `check` becomes.
pub fn stale_name(check: &str) -> String {
    format!("declared finding: {check}")
}

/// Apply the declarations of `scene` to its `checks` (see the module
/// table). Appends one ERROR check per stale declaration.
pub fn apply(findings: &Findings, scene: &str, checks: &mut Vec<Check>) {
    let mut stale = Vec::new();
    for d in findings.of_scene(scene) {
        let Some(c) = checks.iter_mut().find(|c| c.name == d.check) else {
            stale.push(Check::error(
                stale_name(&d.check),
                &format!(
                    "stale declaration in golden/findings.toml: scene {scene} has no check {:?} \
                     (renamed or removed?); update the entry and its VALIDATION.md paragraph ({})",
                    d.check, d.anchor
                ),
                Rule::Exact,
            ));
            continue;
        };
        let known = format!("known: {} ({})", d.known, d.anchor);
        c.declared = Some(Declared {
            known: d.known.clone(),
            anchor: d.anchor.clone(),
            established: d.established.clone(),
        });
        match c.outcome {
            Outcome::Pass => {
                c.outcome = Outcome::Changed;
                set_message(
                    c,
                    format!(
                        "declared finding no longer disagrees ({known}): update \
                         golden/findings.toml and VALIDATION.md on purpose"
                    ),
                );
            }
            Outcome::Fail => judge_against_pin(findings, scene, c, &known),
            Outcome::Error | Outcome::Regression | Outcome::Finding | Outcome::Changed => {}
        }
    }
    checks.extend(stale);
}

/// A declared check that fails its rule: FINDING when within its pin,
/// REGRESSION when it moved, ERROR when nothing is pinned.
fn judge_against_pin(findings: &Findings, scene: &str, c: &mut Check, known: &str) {
    let Some(m) = c.measured.clone() else {
        return;
    };
    let (outcome, text) = match findings.pin(scene, &c.name) {
        None => (
            Outcome::Error,
            format!(
                "declared finding has no pinned value in golden/findings_pins.json: pin it \
                 with the findings bless of scene {scene} and commit golden/ ({known})"
            ),
        ),
        Some((pin, prov)) if pin.tolerance.holds(&m, &pin.measured) => (
            Outcome::Finding,
            format!(
                "{known}; pinned {} at {} within {}",
                measured_label(&pin.measured),
                short(&prov.commit),
                pin.tolerance.label()
            ),
        ),
        Some((pin, prov)) => (
            Outcome::Regression,
            format!(
                "finding moved from {} (pinned at {}) to {}, beyond {}; {known}",
                measured_label(&pin.measured),
                short(&prov.commit),
                measured_label(&m),
                pin.tolerance.label()
            ),
        ),
    };
    c.outcome = outcome;
    set_message(c, text);
}

fn short(commit: &str) -> &str {
    commit.get(..7).unwrap_or(commit)
}

/// Put `text` first in the check's message, keeping the scene's own note.
fn set_message(c: &mut Check, text: String) {
    c.message = Some(match c.message.take() {
        Some(old) => format!("{text}. {old}"),
        None => text,
    });
}

/// The new pins of the declared checks of `runs` (runs of a bless, made
/// without declarations), merged into `old`: the pins of every scene that
/// ran are replaced by its new ones (with `prov_of` the run's provenance),
/// the others are kept, and pins without a declaration are dropped.
/// Returns the new file and one line per pin for the log
/// (`scene: check: new | unchanged … | MOVED …`).
///
/// # Errors
/// `BadFindings`, naming the entry: a declared check that is not in its
/// scene (stale), that passes at bless time (the disagreement vanished:
/// remove the declaration instead), that is not a failure of its physics
/// rule (ERROR, REGRESSION) or has no measured value.
pub fn bless_pins(
    findings: &Findings,
    runs: &[SceneRun],
    old: &PinsFile,
    prov_of: &dyn Fn(&SceneRun) -> Provenance,
) -> Result<(PinsFile, Vec<String>), HarnessError> {
    let path = findings.pins_path.as_ref().and_then(|p| p.parent()).map_or(
        "golden/findings.toml".to_string(),
        |d| {
            d.join(super::findings::DECLARATIONS_FILE)
                .display()
                .to_string()
        },
    );
    let mut out = old.clone();
    let mut log = Vec::new();
    for run in runs {
        let scene = run.info.name.as_str();
        let mut checks = std::collections::BTreeMap::new();
        for d in findings.of_scene(scene) {
            let entry = format!("finding (scene {scene:?}, check {:?})", d.check);
            let bad = |m: String| HarnessError::BadFindings {
                path: path.clone(),
                entry: entry.clone(),
                message: m,
            };
            let c = run
                .output
                .checks
                .iter()
                .find(|c| c.name == d.check)
                .ok_or_else(|| bad("stale: the scene has no check of that name".into()))?;
            if c.outcome != Outcome::Fail {
                return Err(bad(format!(
                    "the check is {} at bless time, not FAIL: a finding is pinned only while \
                     it disagrees (remove or fix the declaration and VALIDATION.md)",
                    c.outcome.label()
                )));
            }
            let m = c
                .measured
                .clone()
                .ok_or_else(|| bad("the check has no measured value".into()))?;
            let tolerance = PinTolerance::for_check(&m, &c.rule);
            let state = match old.scenes.get(scene).and_then(|s| s.checks.get(&d.check)) {
                None => "new".to_string(),
                Some(p) if p.tolerance.holds(&m, &p.measured) => {
                    format!("unchanged within {}", p.tolerance.label())
                }
                Some(p) => format!(
                    "MOVED from {} to {} (beyond {})",
                    measured_label(&p.measured),
                    measured_label(&m),
                    p.tolerance.label()
                ),
            };
            log.push(format!(
                "{scene}: {}: {state}; pinned {} within {}",
                d.check,
                measured_label(&m),
                tolerance.label()
            ));
            checks.insert(
                d.check.clone(),
                Pin {
                    measured: m,
                    tolerance,
                },
            );
        }
        if checks.is_empty() {
            out.scenes.remove(scene);
        } else {
            out.scenes.insert(
                scene.to_string(),
                ScenePins {
                    provenance: prov_of(run),
                    checks,
                },
            );
        }
    }
    // Drop pins whose declaration is gone.
    for (scene, sp) in out.scenes.iter_mut() {
        sp.checks.retain(|check, _| {
            let keep = findings.of_scene(scene).any(|d| &d.check == check);
            if !keep {
                log.push(format!("{scene}: {check}: pin dropped (no declaration)"));
            }
            keep
        });
    }
    out.scenes.retain(|_, sp| !sp.checks.is_empty());
    Ok((out, log))
}
