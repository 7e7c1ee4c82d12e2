//! Integration tests: harness (scenes, report, golden data, the CI gate).
use granular_annulus::harness::{
    Check, Column, GoldenItem, GoldenRule, Outcome, Reference, Rule, Source, Suite, Value, golden,
    provenance::Provenance, report,
};
use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_validate");

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("granular-harness-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Cheap scenes (no long MD) used by the tests below.
const CHEAP: &[&str] = &["hydro_constitutive", "ref_eos_hard_disks"];

/// Guards: the gate must fail (exit 1, REGRESSION) when a constitutive
/// coefficient is perturbed by 1e-3, and pass on the committed golden data
/// without the perturbation.
#[test]
fn gate_reports_regression_and_exits_1_on_perturbed_constitutive_g() {
    let dir = temp_dir("perturb");
    let out = dir.join("r.md");
    let run = |perturb: &str| {
        Command::new(BIN)
            .args(["report", "--gate", "--out"])
            .arg(&out)
            .args(["--test-perturb", perturb, "--scene"])
            .args(CHEAP)
            .output()
            .unwrap()
    };
    let clean = run("none");
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        clean.status.code(),
        Some(0),
        "clean gate must pass on committed golden data:\n{text}"
    );
    assert!(!text.contains("TEST PERTURBATION ACTIVE"));
    // Issue 26 item 2: the report's plot data is in the one CSV dialect.
    let mut plots = 0;
    for e in std::fs::read_dir(dir.join("r_plots")).unwrap() {
        let p = e.unwrap().path();
        let is_plot_data = p.extension().is_some_and(|x| x == "csv")
            && std::fs::read_to_string(&p)
                .unwrap()
                .starts_with("series,style,");
        if is_plot_data {
            crate::issue26::assert_csv_dialect(&p);
            plots += 1;
        }
    }
    assert!(plots >= 1, "no plot data in r_plots");
    let bad = run("constitutive-g");
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(bad.status.code(), Some(1), "{text}");
    assert!(text.contains("| **REGRESSION** |"), "{text}");
    assert!(text.contains("TEST PERTURBATION ACTIVE: `constitutive-g`"));
    let summary = text
        .lines()
        .find(|l| l.starts_with("**NOT PASSING"))
        .unwrap();
    assert!(!summary.contains("REGRESSION 0"), "{summary}");
}

/// Guards: the gate must fail (exit 1, REGRESSION) when the MD restitution
/// rule is perturbed (μ → μ − 0.02): the seeded event hashes change.
#[test]
fn gate_reports_regression_and_exits_1_on_perturbed_restitution() {
    let dir = temp_dir("restitution");
    let out = dir.join("r.md");
    let o = Command::new(BIN)
        .args([
            "report",
            "--gate",
            "--scene",
            "md_event_hashes",
            "--test-perturb",
            "restitution",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("| **REGRESSION** |"), "{text}");
    assert!(text.contains("TEST PERTURBATION ACTIVE: `restitution`"));
}

/// Solver statistics and the event-count summary of tiny seeded runs are
/// stable (they change only when the numerics or the event sequence do).
#[test]
fn solver_statistics_and_event_counts_snapshot() {
    let g = golden::default_dir();
    let r = granular_annulus::cli::report::build_report(
        Suite::Quick,
        &["hydro_annular_fig1".into(), "md_event_hashes".into()],
        &g,
        Some(1),
        granular_annulus::perturb::Perturbation::None,
    )
    .unwrap();
    let notes: Vec<&String> = r
        .scenes
        .iter()
        .flat_map(|s| &s.output.notes)
        .filter(|n| n.contains("solver statistics") || n.contains("collisions,"))
        .collect();
    assert_eq!(notes.len(), 5, "{notes:?}");
    insta::with_settings!({ prepend_module_to_snapshot => false }, {
        insta::assert_json_snapshot!("harness_solver_stats_and_event_counts", notes);
    });
}

#[test]
fn bad_input_exits_2() {
    let o = Command::new(BIN)
        .args(["report", "--scene", "no_such_scene"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown scene"));
    let o = Command::new(BIN)
        .args(["report", "--suite", "medium"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn scenes_lists_every_registered_scene_with_suite_and_cost() {
    let o = Command::new(BIN)
        .args(["scenes", "--json"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let reg = granular_annulus::scenes::registry();
    assert_eq!(names, reg.iter().map(|s| s.name()).collect::<Vec<_>>());
    for s in v.as_array().unwrap() {
        assert!(s["expected_seconds"].as_f64().unwrap() > 0.0);
        assert!(!s["suites"].as_array().unwrap().is_empty());
    }
}

/// Results identical whatever the thread count: 1-thread and 2-thread pools
/// give byte-identical reports once the volatile parts are stripped.
#[test]
fn report_is_identical_for_one_and_two_threads() {
    let g = golden::default_dir();
    let names = granular_annulus::scenes::determinism_selection();
    let p = granular_annulus::perturb::Perturbation::None;
    let r1 =
        granular_annulus::cli::report::build_report(Suite::Quick, &names, &g, Some(1), p).unwrap();
    let r2 =
        granular_annulus::cli::report::build_report(Suite::Quick, &names, &g, Some(2), p).unwrap();
    assert!(r1.summary.all_pass(), "{:?}", r1.summary);
    assert_eq!(r1.scenes.len(), names.len());
    let m1 = report::render_markdown(&r1, Some("plots"));
    let m2 = report::render_markdown(&r2, Some("plots"));
    assert_ne!(
        m1,
        report::strip_volatile(&m1),
        "volatile parts must be marked"
    );
    assert_eq!(report::strip_volatile(&m1), report::strip_volatile(&m2));
    // The stripped text keeps every check row.
    let rows = r1
        .scenes
        .iter()
        .map(|s| s.output.checks.len())
        .sum::<usize>();
    let stripped = report::strip_volatile(&m1);
    assert_eq!(
        stripped
            .lines()
            .filter(
                |l| names.iter().any(|n| l.starts_with(&format!("| {n} | ")))
                    && l.ends_with("| <sub>-</sub> |")
            )
            .count(),
        rows
    );
    assert!(!stripped.contains("## Environment"));
}

/// The report's layout on a tiny deterministic scene (volatile parts stripped).
#[test]
fn report_layout_snapshot() {
    let g = golden::default_dir();
    let r = granular_annulus::cli::report::build_report(
        Suite::Quick,
        &["ref_eos_hard_disks".into()],
        &g,
        Some(1),
        granular_annulus::perturb::Perturbation::None,
    )
    .unwrap();
    let m = report::strip_volatile(&report::render_markdown(&r, Some("plots")));
    insta::with_settings!({ prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!("harness_report_layout", m);
    });
}

fn prov(scene: &str) -> Provenance {
    Provenance {
        scene: scene.into(),
        parameters: serde_json::json!({"a": 1}),
        seed: Some(7),
        command: "test".into(),
        commit: "c".into(),
        rustc: "r".into(),
        date: "d".into(),
    }
}

/// Golden files round-trip bit-exactly; a change beyond the rule's tolerance
/// is a REGRESSION, within it a PASS; a missing golden file is an ERROR.
#[test]
fn golden_round_trip_and_regression_detection() {
    let dir = temp_dir("golden");
    let x = [0.1, 1.0 / 3.0, 2.0_f64.sqrt()];
    let items = |shift: f64, stat_shift: f64| {
        vec![
            GoldenItem::Scalar {
                name: "p".into(),
                value: Value::exact(1.0 / 7.0 + shift),
                rule: GoldenRule::Deterministic { rtol: 1e-8 },
            },
            GoldenItem::Scalar {
                name: "t".into(),
                value: Value::new(1.0 + stat_shift, 0.01),
                rule: GoldenRule::Statistical,
            },
            GoldenItem::Text {
                name: "hash".into(),
                value: "abc".into(),
            },
            GoldenItem::Table {
                name: "curve".into(),
                columns: vec![
                    Column {
                        name: "x [1]".into(),
                        values: x.to_vec(),
                        rule: GoldenRule::RecordOnly,
                        error_column: None,
                    },
                    Column {
                        name: "y [1]".into(),
                        values: x.iter().map(|v| v * v + shift).collect(),
                        rule: GoldenRule::Deterministic { rtol: 1e-8 },
                        error_column: None,
                    },
                ],
            },
        ]
    };
    let missing = golden::compare(&dir, "s", &items(0.0, 0.0));
    assert!(missing.iter().all(|c| c.outcome == Outcome::Error));
    golden::write(&dir, &prov("s"), &items(0.0, 0.0)).unwrap();
    let t = golden::read_table(&golden::table_path(&dir, "s", "curve")).unwrap();
    assert_eq!(
        t.columns[1],
        x.iter().map(|v| v * v).collect::<Vec<_>>(),
        "bit-exact round trip"
    );
    let same = golden::compare(&dir, "s", &items(0.0, 0.0));
    assert_eq!(same.len(), 4);
    assert!(same.iter().all(|c| c.outcome == Outcome::Pass), "{same:?}");
    // 1e-7 relative is beyond solver_rel(1e-8) = 1e-6? No: within. 1e-4 is beyond.
    let small = golden::compare(&dir, "s", &items(1e-9, 0.03));
    assert!(
        small.iter().all(|c| c.outcome == Outcome::Pass),
        "{small:?}"
    );
    let big = golden::compare(&dir, "s", &items(1e-4, 0.1));
    let regressed: Vec<&str> = big
        .iter()
        .filter(|c| c.outcome == Outcome::Regression)
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(regressed, ["golden p", "golden t", "golden curve.y"]);
    // Rewriting removes stale files of the scene.
    golden::write(&dir, &prov("s"), &items(0.0, 0.0)[..1]).unwrap();
    assert_eq!(
        golden::scene_files(&dir, "s").unwrap(),
        vec![golden::scalar_path(&dir, "s")]
    );
}

/// Golden tables name their units: a column without one is refused before
/// anything is written, and a stored column under another unit is not the
/// same column (an ERROR, not a silent match).
#[test]
fn golden_columns_carry_units_and_match_exactly() {
    let dir = temp_dir("golden-units");
    let table = |name: &str| {
        vec![GoldenItem::Table {
            name: "t".into(),
            columns: vec![Column {
                name: name.into(),
                values: vec![1.0, 2.5],
                rule: GoldenRule::Deterministic { rtol: 1e-8 },
                error_column: None,
            }],
        }]
    };
    let e = golden::write(&dir, &prov("s"), &table("r")).unwrap_err();
    assert!(e.to_string().contains("has no unit"), "{e}");
    assert!(golden::scene_files(&dir, "s").unwrap().is_empty());
    golden::write(&dir, &prov("s"), &table("r [d]")).unwrap();
    let csv = std::fs::read_to_string(golden::table_path(&dir, "s", "t")).unwrap();
    assert_eq!(csv, "r [d]\n1.0\n2.5\n");
    let same = golden::compare(&dir, "s", &table("r [d]"));
    assert!(same.iter().all(|c| c.outcome == Outcome::Pass), "{same:?}");
    let other = golden::compare(&dir, "s", &table("r [R_int]"));
    assert!(
        other.iter().all(|c| c.outcome == Outcome::Error),
        "{other:?}"
    );
}

#[test]
fn a_golden_row_without_an_estimate_then_and_now_is_the_same_outcome() {
    let dir = std::env::temp_dir().join(format!("ga-golden-nan-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let table = |y: [f64; 3]| {
        vec![GoldenItem::Table {
            name: "rates".into(),
            columns: vec![
                Column {
                    name: "y [1]".into(),
                    values: y.to_vec(),
                    rule: GoldenRule::Statistical,
                    error_column: Some(1),
                },
                Column {
                    name: "y_err [1]".into(),
                    values: vec![0.1, f64::NAN, 0.1],
                    rule: GoldenRule::RecordOnly,
                    error_column: None,
                },
            ],
        }]
    };
    golden::write(&dir, &prov("s"), &table([1.0, f64::NAN, 2.0])).unwrap();
    let same = golden::compare(&dir, "s", &table([1.05, f64::NAN, 1.95]));
    assert!(same.iter().all(|c| c.outcome == Outcome::Pass), "{same:?}");
    // an estimate that appeared or vanished is compared: an error, not a pass
    let appeared = golden::compare(&dir, "s", &table([1.0, 1.5, 2.0]));
    assert!(
        appeared.iter().all(|c| c.outcome == Outcome::Error),
        "{appeared:?}"
    );
    let vanished = golden::compare(&dir, "s", &table([f64::NAN, f64::NAN, 2.0]));
    assert!(
        vanished.iter().all(|c| c.outcome == Outcome::Error),
        "{vanished:?}"
    );
    // the report JSON writes NaN as null and reads it back as NaN
    let GoldenItem::Table { columns, .. } = &table([1.0, f64::NAN, 2.0])[0] else {
        unreachable!()
    };
    let json = serde_json::to_string(&columns[0]).unwrap();
    assert!(json.contains("null"), "{json}");
    let back: Column = serde_json::from_str(&json).unwrap();
    assert!(back.values[1].is_nan() && back.values[2] == 2.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_non_finite_measurement_is_an_error_not_a_pass() {
    let r = Reference {
        value: Value::exact(1.0),
        source: Source::Analytic("one".into()),
    };
    for rule in [
        Rule::Sigma { k: 3.0 },
        Rule::SolverRel { rtol: 1e-8 },
        Rule::Roundoff,
        Rule::Above,
    ] {
        assert_eq!(
            Check::compare("x", Value::exact(f64::NAN), r.clone(), rule).outcome,
            Outcome::Error
        );
    }
}

/// `validate report --rejudge` judges a finished run's JSON again without
/// running a scene: with the same declarations it gives the same verdict
/// and the same markdown (outside timings).
#[test]
fn rejudging_a_report_reproduces_its_verdict() {
    let dir = temp_dir("rejudge");
    let (md1, json1, md2) = (dir.join("a.md"), dir.join("a.json"), dir.join("b.md"));
    let o = Command::new(BIN)
        .args(["report", "--gate", "--scene", "hydro_constitutive", "--out"])
        .arg(&md1)
        .arg("--json")
        .arg(&json1)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let o = Command::new(BIN)
        .args(["report", "--gate", "--rejudge"])
        .arg(&json1)
        .arg("--out")
        .arg(&md2)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let strip = |p: &std::path::Path| {
        let t = std::fs::read_to_string(p).unwrap();
        let t = t.split("<!-- volatile").next().unwrap().to_string();
        let mut out = String::new();
        let mut rest = t.as_str();
        while let Some(i) = rest.find("<sub>") {
            out.push_str(&rest[..i]);
            rest = &rest[i..];
            let j = rest.find("</sub>").map_or(rest.len(), |j| j + 6);
            rest = &rest[j..];
        }
        out.push_str(rest);
        out.replace("a_plots", "X_plots")
            .replace("b_plots", "X_plots")
    };
    assert_eq!(strip(&md1), strip(&md2));
    // Not a report: bad input naming the flag.
    let o = Command::new(BIN)
        .args(["report", "--rejudge"])
        .arg(&md1)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--rejudge"));
}

/// Golden provenance records the bless command the same on every checkout.
#[test]
fn command_paths_are_recorded_relative_to_the_repository() {
    let args: Vec<String> = [
        "validate",
        "bless",
        "--place",
        "/work/repo/golden",
        "--file=/tmp/b/report.md",
        "md_eos_box_quick",
        "--count",
        "2",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    assert_eq!(
        granular_annulus::harness::provenance::portable_command(
            &args,
            std::path::Path::new("/work/repo")
        ),
        "validate bless --place golden --file=<outside>/report.md md_eos_box_quick --count 2"
    );
}

/// Every golden table is in the crate's CSV dialect (no `#` line, units on
/// number columns, integers as integers, a sidecar: the checks of
/// `issue26::assert_csv_dialect`), and a golden table's sidecar holds its
/// provenance (scene, commit, rules).
#[test]
fn every_golden_table_loads_with_defaults_and_names_its_units() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("golden");
    let seen = crate::issue26::assert_csv_folder(&dir)
        + crate::issue26::assert_csv_folder(&dir.join("figures"));
    assert!(seen >= 70, "golden tables found: {seen}");
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "csv") {
            let side = granular_annulus::table::sidecar_path(&p);
            let j: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
            for k in ["scene", "commit", "rules"] {
                assert!(j["meta"].get(k).is_some(), "{}: no {k}", side.display());
            }
        }
    }
}
