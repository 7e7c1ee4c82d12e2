//! Unit tests of the declarations loader, the anchors and the pin tolerances.
use super::*;
use crate::harness::check::Value;

const MD: &str = "# Validation\n\n## Declared findings\n\n### 3. Hydrostatic profile agreement (`md_profile_*`)\n\n<a id=\"finding-dilute\"></a>\n```\n# not a heading\n```\n## Declared findings\n";

fn entry(scene: &str, check: &str, anchor: &str, commit: &str) -> String {
    format!(
        "[[finding]]\nscene = {scene:?}\ncheck = {check:?}\nanchor = {anchor:?}\nestablished = {commit:?}\nknown = \"L2 = 3.97σ\"\n"
    )
}

fn err_of(text: &str) -> String {
    parse_declarations("golden/findings.toml", text, Some(MD))
        .unwrap_err()
        .to_string()
}

#[test]
fn anchors_are_github_slugs_with_duplicates_and_explicit_ids() {
    let a = anchors_of(MD);
    assert!(a.contains("declared-findings"), "{a:?}");
    assert!(a.contains("declared-findings-1"), "{a:?}");
    assert!(
        a.contains("3-hydrostatic-profile-agreement-md_profile_"),
        "{a:?}"
    );
    assert!(a.contains("finding-dilute"), "{a:?}");
    assert!(!a.contains("not-a-heading"), "{a:?}");
    assert_eq!(
        slug("Check 3 decided: the limit (Ω = 3)"),
        "check-3-decided-the-limit-ω--3"
    );
}

#[test]
fn good_declarations_parse_and_empty_file_is_no_declarations() {
    let t = entry("s_full", "L2", "VALIDATION.md#finding-dilute", "41f42d8")
        + &entry("s_full", "p", "VALIDATION.md#declared-findings", "41f42d8");
    let d = parse_declarations("f", &t, Some(MD)).unwrap();
    assert_eq!(d.len(), 2);
    assert_eq!(d[0].check, "L2");
    assert!(parse_declarations("f", "", Some(MD)).unwrap().is_empty());
}

#[test]
fn bad_declarations_name_the_file_the_entry_and_the_problem() {
    let ok = entry("s", "c", "VALIDATION.md#finding-dilute", "41f42d8");
    let e = err_of(&(ok.clone() + &entry("s", "c2", "VALIDATION.md#nowhere", "41f42d8")));
    assert!(
        e.starts_with("golden/findings.toml: finding 2 (scene \"s\", check \"c2\")"),
        "{e}"
    );
    assert!(e.contains("no heading or <a id>"), "{e}");
    const A: &str = "VALIDATION.md#finding-dilute";
    // (scene, check, anchor, commit) of one bad entry, and what its error says.
    for (scene, check, anchor, commit, says) in [
        (
            "s",
            "c",
            "#finding-dilute",
            "41f42d8",
            "must start with \"VALIDATION.md#\"",
        ),
        ("s", "c", A, "HEAD", "commit hash"),
        ("S-1", "c", A, "41f42d8", "registry name"),
        (
            "s",
            "golden x",
            A,
            "41f42d8",
            "cannot be declared a finding",
        ),
        ("s", " ", A, "41f42d8", "`check` is empty"),
    ] {
        let e = err_of(&entry(scene, check, anchor, commit));
        assert!(e.contains(says), "{e}");
    }
    let e = err_of(&(ok.clone() + &ok));
    assert!(
        e.contains("finding 2") && e.contains("declared twice"),
        "{e}"
    );
    let e = err_of(&(ok + "colour = \"red\"\n"));
    assert!(
        e.starts_with("golden/findings.toml: file:") && e.contains("colour"),
        "{e}"
    );
    // Without VALIDATION.md (an installed binary) anchors are not looked up.
    let t = entry("s", "c", "VALIDATION.md#nowhere", "41f42d8");
    assert_eq!(parse_declarations("f", &t, None).unwrap().len(), 1);
}

#[test]
fn pin_tolerance_follows_the_rule_and_the_error() {
    let num = |v, e| Measured::Number(Value::new(v, e));
    let sig = PinTolerance::for_check(&num(3.0, 0.1), &Rule::Sigma { k: 3.0 });
    assert_eq!(
        sig,
        PinTolerance::Sigma {
            k: tol::FINDING_PIN_SIGMA
        }
    );
    // 4σ of √(0.1² + 0.1²) = 0.566
    assert!(sig.holds(&num(3.5, 0.1), &num(3.0, 0.1)));
    assert!(!sig.holds(&num(3.6, 0.1), &num(3.0, 0.1)));
    let seeded = PinTolerance::for_check(&num(3.97, 0.0), &Rule::Above);
    assert!(
        matches!(seeded, PinTolerance::Relative { rel, .. } if rel == tol::FINDING_PIN_SEEDED_REL)
    );
    assert!(seeded.holds(&num(3.97, 0.0), &num(3.97, 0.0)));
    assert!(!seeded.holds(&num(3.97 * (1.0 + 1e-8), 0.0), &num(3.97, 0.0)));
    let solver = PinTolerance::for_check(&num(1.0, 0.0), &Rule::SolverRel { rtol: 1e-10 });
    assert!(matches!(solver, PinTolerance::Relative { rel, .. } if rel == tol::solver_rel(1e-10)));
    let text = PinTolerance::for_check(&Measured::Text("2 of 4".into()), &Rule::Exact);
    assert_eq!(text, PinTolerance::Exact);
    assert!(text.holds(
        &Measured::Text("2 of 4".into()),
        &Measured::Text("2 of 4".into())
    ));
    assert!(!text.holds(
        &Measured::Text("3 of 4".into()),
        &Measured::Text("2 of 4".into())
    ));
    assert!(!sig.holds(&num(f64::NAN, 0.1), &num(3.0, 0.1)));
    assert!(!sig.holds(&Measured::Text("x".into()), &num(3.0, 0.1)));
}

#[test]
fn load_reads_both_files_and_tolerates_their_absence() {
    let dir = std::env::temp_dir().join(format!("granular-findings-load-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let f = load(&dir).unwrap();
    assert!(f.declarations.is_empty() && f.pins.scenes.is_empty());
    std::fs::write(
        dir.join(DECLARATIONS_FILE),
        entry("s", "c", "VALIDATION.md#x", "41f42d8"),
    )
    .unwrap();
    std::fs::write(dir.join(PINS_FILE), "{not json").unwrap();
    let e = load(&dir).unwrap_err();
    assert!(matches!(e, HarnessError::CorruptGolden { .. }), "{e}");
    write_pins(&dir, &PinsFile::default()).unwrap();
    let f = load(&dir).unwrap();
    assert_eq!(f.declarations.len(), 1);
    assert_eq!(f.scenes(), vec!["s".to_string()]);
    let e = f.check_scenes(&["other"]).unwrap_err().to_string();
    assert!(
        e.contains("finding 1 (scene \"s\"") && e.contains("no such scene"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The committed declarations parse, and every anchor exists in the
/// repository's VALIDATION.md.
#[test]
fn committed_declarations_point_at_validation_md() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text =
        std::fs::read_to_string(root.join("golden").join(DECLARATIONS_FILE)).unwrap_or_default();
    let md = std::fs::read_to_string(root.join("VALIDATION.md")).unwrap();
    let d = parse_declarations("golden/findings.toml", &text, Some(&md)).unwrap();
    let pins = load(&root.join("golden")).unwrap().pins;
    for x in &d {
        assert!(
            pins.scenes
                .get(&x.scene)
                .is_some_and(|s| s.checks.contains_key(&x.check)),
            "declared finding {x:?} is not pinned: pin it with the findings bless of {}",
            x.scene
        );
    }
}
