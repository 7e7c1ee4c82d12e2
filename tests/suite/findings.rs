//! Integration tests: declared findings and the gate (issue 20). Each
//! transition is shown on a test-only scene whose measured value the test
//! sets: FINDING (gate 0), CHANGED, REGRESSION, undeclared FAIL, a stale
//! declaration, a missing pin (gate 1 for all of these).
use granular_annulus::cli::report::gate_exit_code;
use granular_annulus::harness::{
    Check, Family, Outcome, Reference, Report, Rule, Scene, SceneContext, SceneMeta, SceneOutput,
    Source, Suite, Value, declared, findings, provenance::Provenance, report, runner,
};
use granular_annulus::perturb::Perturbation;
use std::path::{Path, PathBuf};

/// A test-only scene: check "residual" measures `value` ± 0.1 against
/// 0 ± 0 under ≤ 3σ (fails beyond 0.3); check "other" passes unless
/// `other_fails`.
struct Knob {
    value: f64,
    other_fails: bool,
}

impl Scene for Knob {
    fn meta(&self) -> SceneMeta {
        SceneMeta {
            name: "test_knob",
            description: "test-only scene with a settable measured value",
            suites: &[Suite::Quick],
            family: Family::Reference,
            expected_seconds: 0.0,
            seed: None,
            parameters: serde_json::json!({ "value": self.value }),
        }
    }
    fn run(&self, _ctx: &SceneContext) -> SceneOutput {
        let r = || Reference {
            value: Value::exact(0.0),
            source: Source::Analytic("zero".into()),
        };
        SceneOutput {
            checks: vec![
                Check::compare(
                    "residual",
                    Value::new(self.value, 0.1),
                    r(),
                    Rule::Sigma { k: 3.0 },
                ),
                Check::compare(
                    "other",
                    Value::new(if self.other_fails { 1.0 } else { 0.0 }, 0.1),
                    r(),
                    Rule::Sigma { k: 3.0 },
                ),
            ],
            ..Default::default()
        }
    }
}

const VALIDATION: &str = "# Validation\n\n## Declared findings\n\n<a id=\"finding-knob\"></a>\nThe knob's residual is 1.0 ± 0.1 (10σ).\n";

fn declaration(check: &str) -> String {
    format!(
        "[[finding]]\nscene = \"test_knob\"\ncheck = {check:?}\nanchor = \"VALIDATION.md#finding-knob\"\nestablished = \"41f42d8\"\nknown = \"residual 10σ\"\n"
    )
}

/// A checkout-like folder: `VALIDATION.md` and `golden/findings.toml`.
fn checkout(tag: &str, declarations: &str) -> PathBuf {
    let root = std::env::temp_dir().join(format!("granular-findings-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("golden")).unwrap();
    std::fs::write(root.join("VALIDATION.md"), VALIDATION).unwrap();
    std::fs::write(
        root.join("golden").join(findings::DECLARATIONS_FILE),
        declarations,
    )
    .unwrap();
    root.join("golden")
}

fn prov(run: &runner::SceneRun) -> Provenance {
    Provenance {
        scene: run.info.name.clone(),
        parameters: run.info.parameters.clone(),
        seed: run.info.seed,
        command: "test".into(),
        commit: "41f42d8000000000000000000000000000000000".into(),
        rustc: "test".into(),
        date: "2026-01-01T00:00:00Z".into(),
    }
}

/// Bless the pins of `golden` from a run of `scene` (as `validate bless
/// --findings` does: a run without declarations, then `bless_pins`).
fn bless(golden: &Path, scene: &Knob) -> Result<Vec<String>, String> {
    let f = findings::load(golden).map_err(|e| e.to_string())?;
    let ctx = SceneContext {
        perturbation: Perturbation::None,
    };
    let run = runner::run_one(scene, &ctx, None, &findings::Findings::none());
    let (pins, log) =
        declared::bless_pins(&f, &[run], &f.pins, &prov).map_err(|e| e.to_string())?;
    findings::write_pins(golden, &pins).map_err(|e| e.to_string())?;
    Ok(log)
}

/// Run `scene` against `golden` as `validate report` does; the report.
fn report_of(golden: &Path, scene: &Knob) -> Report {
    let f = findings::load(golden).unwrap();
    let ctx = SceneContext {
        perturbation: Perturbation::None,
    };
    let run = runner::run_one(scene, &ctx, Some(golden), &f);
    Report::new(None, Perturbation::None, vec![run], 0.0)
}

fn check<'a>(r: &'a Report, name: &str) -> &'a Check {
    r.scenes[0]
        .output
        .checks
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no check {name}: {:?}", r.scenes[0].output.checks))
}

const AT_PIN: Knob = Knob {
    value: 1.0,
    other_fails: false,
};

#[test]
fn declared_finding_still_disagreeing_is_finding_and_the_gate_passes() {
    let g = checkout("finding", &declaration("residual"));
    let log = bless(&g, &AT_PIN).unwrap();
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(
        log[0].starts_with("test_knob: residual: new; pinned 1.000000 ± 1.00e-1"),
        "{log:?}"
    );
    // A noise-level move (0.3 < 4σ·√2·0.1 = 0.57) stays a finding.
    let r = report_of(
        &g,
        &Knob {
            value: 1.3,
            other_fails: false,
        },
    );
    let c = check(&r, "residual");
    assert_eq!(c.outcome, Outcome::Finding, "{c:?}");
    assert!(
        c.message
            .as_deref()
            .unwrap()
            .contains("known: residual 10σ (VALIDATION.md#finding-knob)")
    );
    assert_eq!(r.summary.finding, 1);
    assert_eq!(r.summary.pass, 1);
    assert!(r.summary.gate_passes());
    assert_eq!(gate_exit_code(&r.summary, true), 0);
    let md = report::render_markdown(&r, None);
    assert!(md.contains("**PASSING with findings: PASS 1/2 · FINDING 1 · REGRESSION 0 · FAIL 0 · ERROR 0 · CHANGED 0**"), "{md}");
    assert!(md.contains("## Findings"), "{md}");
    assert!(md.contains("| test_knob | residual | 1.300000 ± 1.00e-1 | 0 (analytic: zero) | 13.00σ | residual 10σ (since 41f42d8) | `VALIDATION.md#finding-knob` | FINDING |"), "{md}");
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["summary"]["finding"], 1);
    assert_eq!(json["summary"]["changed"], 0);
    // Re-blessing the same value reports it unchanged.
    let log = bless(&g, &AT_PIN).unwrap();
    assert!(log[0].contains("unchanged within 4σ combined"), "{log:?}");
}

#[test]
fn disagreement_gone_is_changed_and_fails_the_gate() {
    let g = checkout("changed", &declaration("residual"));
    bless(&g, &AT_PIN).unwrap();
    let r = report_of(
        &g,
        &Knob {
            value: 0.1,
            other_fails: false,
        },
    );
    let c = check(&r, "residual");
    assert_eq!(c.outcome, Outcome::Changed, "{c:?}");
    assert!(
        c.message
            .as_deref()
            .unwrap()
            .contains("no longer disagrees")
    );
    assert_eq!(r.summary.changed, 1);
    assert_eq!(gate_exit_code(&r.summary, true), 1);
    assert_eq!(gate_exit_code(&r.summary, false), 0);
    let md = report::render_markdown(&r, None);
    assert!(
        md.contains(
            "**NOT PASSING: PASS 1/2 · FINDING 0 · REGRESSION 0 · FAIL 0 · ERROR 0 · CHANGED 1**"
        ),
        "{md}"
    );
    assert!(md.contains("| **CHANGED** |"), "{md}");
    // A passing declared check cannot be pinned.
    let e = bless(
        &g,
        &Knob {
            value: 0.1,
            other_fails: false,
        },
    )
    .unwrap_err();
    assert!(
        e.contains("findings.toml: finding (scene \"test_knob\", check \"residual\")")
            && e.contains("PASS at bless time"),
        "{e}"
    );
}

#[test]
fn finding_moved_beyond_its_pin_is_a_regression() {
    let g = checkout("moved", &declaration("residual"));
    bless(&g, &AT_PIN).unwrap();
    // 1.0 → 1.7: still fails its rule, but 0.7 > 4σ·√2·0.1 = 0.57.
    let r = report_of(
        &g,
        &Knob {
            value: 1.7,
            other_fails: false,
        },
    );
    let c = check(&r, "residual");
    assert_eq!(c.outcome, Outcome::Regression, "{c:?}");
    let msg = c.message.as_deref().unwrap();
    assert!(msg.starts_with("finding moved from 1.000000 ± 1.00e-1 (pinned at 41f42d8) to 1.700000 ± 1.00e-1, beyond 4σ combined"), "{msg}");
    assert_eq!(r.summary.regression, 1);
    assert_eq!(gate_exit_code(&r.summary, true), 1);
    // Shrinking beyond noise is a regression too.
    let r = report_of(
        &g,
        &Knob {
            value: 0.35,
            other_fails: false,
        },
    );
    assert_eq!(check(&r, "residual").outcome, Outcome::Regression);
    // The bless log says it moved.
    let log = bless(
        &g,
        &Knob {
            value: 1.7,
            other_fails: false,
        },
    )
    .unwrap();
    assert!(
        log[0].contains("MOVED from 1.000000 ± 1.00e-1 to 1.700000 ± 1.00e-1"),
        "{log:?}"
    );
}

#[test]
fn undeclared_failure_is_a_fail_and_the_gate_fails() {
    let g = checkout("undeclared", &declaration("residual"));
    bless(&g, &AT_PIN).unwrap();
    let r = report_of(
        &g,
        &Knob {
            value: 1.0,
            other_fails: true,
        },
    );
    assert_eq!(check(&r, "residual").outcome, Outcome::Finding);
    let c = check(&r, "other");
    assert_eq!(c.outcome, Outcome::Fail);
    assert!(c.declared.is_none());
    assert_eq!(gate_exit_code(&r.summary, true), 1);
    let md = report::render_markdown(&r, None);
    assert!(md.contains("| **FAIL** |"), "{md}");
}

#[test]
fn stale_declaration_and_missing_pin_are_errors_never_silent() {
    let g = checkout(
        "stale",
        &(declaration("residual") + &declaration("renamed away")),
    );
    // Bless refuses a stale declaration, naming the entry.
    let e = bless(&g, &AT_PIN).unwrap_err();
    assert!(
        e.contains("check \"renamed away\"") && e.contains("stale"),
        "{e}"
    );
    // Without a pin the declared failing check is an ERROR, and the stale
    // declaration adds an ERROR check.
    let r = report_of(&g, &AT_PIN);
    let c = check(&r, "residual");
    assert_eq!(c.outcome, Outcome::Error, "{c:?}");
    assert!(
        c.message
            .as_deref()
            .unwrap()
            .contains("findings bless of scene test_knob")
    );
    let s = check(&r, &declared::stale_name("renamed away"));
    assert_eq!(s.outcome, Outcome::Error);
    assert!(s.message.as_deref().unwrap().contains("stale declaration"));
    assert_eq!(r.summary.error, 2);
    assert_eq!(gate_exit_code(&r.summary, true), 1);
}

#[test]
fn report_without_declarations_keeps_its_headline_and_has_no_findings_table() {
    let g = checkout("none", "");
    let r = report_of(
        &g,
        &Knob {
            value: 0.0,
            other_fails: false,
        },
    );
    assert!(r.summary.all_pass());
    let md = report::render_markdown(&r, None);
    assert!(
        md.contains("**PASS: PASS 2/2 · FAIL 0 · REGRESSION 0 · ERROR 0**"),
        "{md}"
    );
    assert!(!md.contains("## Findings"), "{md}");
    let r = report_of(
        &g,
        &Knob {
            value: 1.0,
            other_fails: false,
        },
    );
    let md = report::render_markdown(&r, None);
    assert!(
        md.contains("**NOT PASSING: PASS 1/2 · FAIL 1 · REGRESSION 0 · ERROR 0**"),
        "{md}"
    );
    let json = serde_json::to_string(&r.scenes[0].output.checks[0]).unwrap();
    assert!(!json.contains("declared"), "{json}");
}

#[test]
fn bad_declarations_are_bad_input_exit_2() {
    let g = checkout("bad", &declaration("residual").replace("41f42d8", "HEAD"));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_validate"))
        .args(["report", "--scene", "ref_eos_hard_disks", "--golden-dir"])
        .arg(&g)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("findings.toml: finding 1 (scene \"test_knob\", check \"residual\")"),
        "{err}"
    );
    // A well-formed declaration of a scene that is not registered.
    let g = checkout("unknown", &declaration("residual"));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_validate"))
        .args(["report", "--scene", "ref_eos_hard_disks", "--golden-dir"])
        .arg(&g)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no such scene"));
}

/// The full-suite scene with declared findings used by the perturbation
/// proof (≈ 16 s on one core): two checks FAIL as declared.
const FULL_FINDING_SCENE: &str = "md_profile_main_dilute_full";

/// Issue 20 item 4, guards: the gate on a full-suite scene with declared
/// findings passes on the committed golden data (FINDING, gate 0) and turns
/// REGRESSION (gate 1) when the golden pin of a finding is perturbed by
/// 1 % — the finding "grew" beyond its pin tolerance.
#[test]
fn full_suite_finding_gate_passes_and_a_perturbed_pin_is_a_regression() {
    let g = granular_annulus::harness::golden::default_dir();
    let decls = findings::load(&g).unwrap();
    let declared: Vec<_> = decls.of_scene(FULL_FINDING_SCENE).collect();
    assert_eq!(declared.len(), 2, "{:?}", decls.declarations);
    let all = granular_annulus::scenes::registry();
    let scene = all.iter().find(|s| s.name() == FULL_FINDING_SCENE).unwrap();
    let ctx = SceneContext {
        perturbation: Perturbation::None,
    };
    // One run; the verdict is then formed as the runner forms it (golden
    // comparison, then the declarations), once per set of pins.
    let raw = runner::run_one(scene.as_ref(), &ctx, Some(&g), &findings::Findings::none());
    let judge = |f: &findings::Findings| {
        let mut run = raw.clone();
        declared::apply(f, FULL_FINDING_SCENE, &mut run.output.checks);
        Report::new(None, Perturbation::None, vec![run], 0.0)
    };
    let clean = judge(&decls);
    for d in &declared {
        assert_eq!(
            check(&clean, &d.check).outcome,
            Outcome::Finding,
            "{:?}",
            check(&clean, &d.check)
        );
    }
    assert_eq!(clean.summary.finding, 2);
    assert_eq!(
        gate_exit_code(&clean.summary, true),
        0,
        "{:?}",
        clean.summary
    );
    let md = report::render_markdown(&clean, None);
    assert!(md.contains("**PASSING with findings: PASS "), "{md}");
    // Perturb the golden pin of the L2 finding by 1 %.
    let l2 = "L2 deviation in MD error bars (mapped)";
    let mut bad = decls.clone();
    let pin = bad
        .pins
        .scenes
        .get_mut(FULL_FINDING_SCENE)
        .and_then(|s| s.checks.get_mut(l2))
        .unwrap();
    let granular_annulus::harness::Measured::Number(v) = &mut pin.measured else {
        panic!("L2 is a number: {pin:?}");
    };
    v.value *= 1.01;
    let perturbed = judge(&bad);
    let c = check(&perturbed, l2);
    assert_eq!(c.outcome, Outcome::Regression, "{c:?}");
    assert!(
        c.message
            .as_deref()
            .unwrap()
            .starts_with("finding moved from "),
        "{c:?}"
    );
    assert_eq!(gate_exit_code(&perturbed.summary, true), 1);
}

/// Issue 20 item 4, guards: a perturbed physics rule (MD restitution
/// μ → μ − 0.02) moves the declared findings of the full-suite scene, so
/// the built binary's gate exits 1 with the declared checks no longer
/// FINDING (REGRESSION or CHANGED).
#[test]
fn full_suite_finding_moves_under_perturbed_restitution() {
    let dir =
        std::env::temp_dir().join(format!("granular-findings-perturb-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("r.json");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_validate"))
        .args([
            "report",
            "--gate",
            "-q",
            "--test-perturb",
            "restitution",
            "--scene",
            FULL_FINDING_SCENE,
            "--json",
        ])
        .arg(&json)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let r: Report = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let declared: Vec<&Check> = r.scenes[0]
        .output
        .checks
        .iter()
        .filter(|c| c.declared.is_some())
        .collect();
    assert_eq!(declared.len(), 2, "{:?}", r.scenes[0].output.checks);
    for c in declared {
        assert!(
            matches!(c.outcome, Outcome::Regression | Outcome::Changed),
            "{c:?}"
        );
    }
    assert_eq!(r.summary.finding, 0, "{:?}", r.summary);
}
