//! Integration tests of `validate md run` flags: `--resume` without repeating
//! the run's flags, and `--sample-every-time`.
use super::md_observables::{scratch, validate};
use std::path::Path;
use std::process::Output;

/// `validate md run` with a small annulus (N = 60, R_int = 5, Ω = 2.5) and
/// the given extra flags; asserts exit code `code`.
fn md_run(extra: &[&str], configured: bool, code: i32) -> Output {
    let mut a: Vec<String> = vec!["md".into(), "run".into()];
    if configured {
        let cfg = [
            "--r-int",
            "5",
            "--omega",
            "2.5",
            "--n",
            "60",
            "--mu",
            "0.9",
            "--seed",
            "11",
            "--warmup-cpp",
            "20",
            "--observe",
            "energy,spectrum",
        ];
        a.extend(cfg.iter().map(|s| s.to_string()));
    }
    a.extend(extra.iter().map(|s| s.to_string()));
    let o = validate(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        o.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn observables(path: &Path) -> serde_json::Value {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    serde_json::json!([
        v["observables"],
        v["collisions"],
        v["events"],
        v["parameters"]
    ])
}

#[test]
fn resume_without_flags_continues_the_checkpoints_own_run() {
    let d = scratch("standalone");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let (full, part, rest, ck) = (
        d.join("full.json"),
        d.join("part.json"),
        d.join("rest.json"),
        d.join("ck.json"),
    );
    let every = ["--sample-every-cpp", "5"];
    md_run(
        &[&every[..], &["--cpp", "200", "--json", &s(&full)]].concat(),
        true,
        0,
    );
    md_run(
        &[
            &every[..],
            &["--cpp", "100", "--json", &s(&part), "--checkpoint", &s(&ck)],
        ]
        .concat(),
        true,
        0,
    );
    // Only the run length and the output: configuration from the checkpoint.
    md_run(
        &["--resume", &s(&ck), "--cpp", "200", "--json", &s(&rest)],
        false,
        0,
    );
    assert_eq!(observables(&full), observables(&rest));
    // A configuration flag that contradicts the checkpoint is refused with
    // exit 2, naming --resume and saying how to continue it instead; the
    // existing output is kept.
    let o = md_run(
        &["--resume", &s(&ck), "--seed", "12", "--json", &s(&rest)],
        false,
        2,
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--resume") && e.contains("omit"), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert_eq!(observables(&full), observables(&rest));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn sampling_by_time_spaces_samples_exactly_and_refuses_bad_intervals() {
    let d = scratch("by-time");
    let out = d.join("t.json");
    let s = out.to_str().unwrap();
    let dt = 0.5;
    md_run(
        &["--cpp", "100", "--sample-every-time", "0.5", "--json", s],
        true,
        0,
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let t: Vec<f64> = v["observables"]["energy"]["time"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(t.len() > 10, "{} samples", t.len());
    assert_eq!(v["samples"].as_u64().unwrap() as usize, t.len());
    for w in t.windows(2) {
        assert!((w[1] - w[0] - dt).abs() < 1e-9 * w[1], "{w:?}");
    }
    // A non-positive interval, or both kinds of interval, is bad input.
    let o = md_run(&["--sample-every-time", "0"], true, 2);
    assert!(String::from_utf8_lossy(&o.stderr).contains("--sample-every-time"));
    let o = md_run(
        &["--sample-every-time", "1", "--sample-every-cpp", "5"],
        true,
        2,
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("--sample-every-time"));
    std::fs::remove_dir_all(&d).unwrap();
}
