//! Integration tests: sweep (shards, resume, merge byte for byte, bad input).
use granular_annulus::sweep::{self, Shard, SweepSpec, merge, run};
use std::path::{Path, PathBuf};

/// A tiny MD sweep: 2 Ω × 2 N × 2 seeds = 8 points of ≤ 60 disks, short runs.
const TINY: &str = r#"
name = "tiny"
mu = 0.9
r_int = 5.0
warmup_cpp = 20.0
cpp = 100.0
sample_every_cpp = 5.0
p1_bin_width = 0.1
observables = ["p1", "spectrum"]
seeds = [11, 12]
[axes]
omega = [2.0, 2.5]
n = [30, 60]
"#;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ga-sweep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn none(_: &run::PointFile, _: usize, _: usize) {}

fn pool(t: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(t)
        .build()
        .unwrap()
}

#[test]
fn shards_merge_to_the_single_run_byte_for_byte_and_resume_skips_finished_points() {
    let spec = SweepSpec::parse(TINY, false).unwrap();
    let total = spec.points().unwrap().len();
    assert_eq!(total, 8);

    // Single machine, two threads.
    let single = tmp("single");
    let s = pool(2)
        .install(|| sweep::run_shard(&spec, Shard::ALL, &single, false, &none))
        .unwrap();
    assert_eq!(
        (s.owned, s.ran, s.skipped, s.failed, s.complete),
        (8, 8, 0, 0, true)
    );
    let m = sweep::gather(&[single.as_path()]).unwrap();
    sweep::write_merged(&m, &single.join("results.jsonl")).unwrap();
    let single_bytes = std::fs::read(single.join("results.jsonl")).unwrap();
    assert_eq!(single_bytes.iter().filter(|&&b| b == b'\n').count(), 8);

    // Two shards, one thread each, in separate directories.
    let (a, b) = (tmp("shard0"), tmp("shard1"));
    let sa = pool(1)
        .install(|| sweep::run_shard(&spec, Shard::parse("0/2").unwrap(), &a, false, &none))
        .unwrap();
    assert_eq!((sa.owned, sa.ran, sa.complete), (4, 4, false));
    // A merge of one shard alone is refused: points are missing.
    let e = sweep::gather(&[a.as_path()]).unwrap_err();
    assert!(
        matches!(
            e,
            sweep::SweepError::Incomplete {
                missing: 4,
                total: 8,
                ..
            }
        ),
        "{e}"
    );
    pool(1)
        .install(|| sweep::run_shard(&spec, Shard::parse("1/2").unwrap(), &b, false, &none))
        .unwrap();
    let out = tmp("merged").join("results.jsonl");
    let mm = sweep::gather(&[b.as_path(), a.as_path()]).unwrap();
    sweep::write_merged(&mm, &out).unwrap();
    let merged_bytes = std::fs::read(&out).unwrap();
    assert!(
        merged_bytes == single_bytes,
        "merge(0/2, 1/2) differs from the single run"
    );
    assert_eq!(
        std::fs::read(out.with_file_name("classification.csv")).unwrap(),
        std::fs::read(single.join("classification.csv")).unwrap()
    );

    // Resume: delete two point files of shard 0, rerun: exactly those two
    // are recomputed, the others are not touched (mtime and bytes kept).
    let keep = run::point_path(&a, 4);
    let before = std::fs::metadata(&keep).unwrap().modified().unwrap();
    let keep_bytes = std::fs::read(&keep).unwrap();
    std::fs::remove_file(run::point_path(&a, 0)).unwrap();
    std::fs::remove_file(run::point_path(&a, 2)).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    let r = pool(2)
        .install(|| sweep::run_shard(&spec, Shard::parse("0/2").unwrap(), &a, false, &none))
        .unwrap();
    assert_eq!((r.owned, r.skipped, r.ran), (4, 2, 2));
    assert_eq!(
        std::fs::metadata(&keep).unwrap().modified().unwrap(),
        before
    );
    assert_eq!(std::fs::read(&keep).unwrap(), keep_bytes);
    // And the recomputed points are the same records as before.
    let again = sweep::gather(&[a.as_path(), b.as_path()]).unwrap();
    assert!(again.results_jsonl() == single_bytes);

    // A directory of another sweep is refused, naming --out.
    let other = SweepSpec::parse(&TINY.replace("seeds = [11, 12]", "seeds = [13]"), false).unwrap();
    let e = sweep::run_shard(&other, Shard::ALL, &a, false, &none).unwrap_err();
    match e {
        sweep::SweepError::Invalid(p) => assert_eq!(p.param, granular_annulus::Param::Out),
        other => panic!("{other}"),
    }
    // Merging directories of two different sweeps is refused.
    let c = tmp("other");
    sweep::run_shard(&other, Shard::parse("0/100").unwrap(), &c, false, &none).unwrap();
    assert!(
        sweep::gather(&[a.as_path(), c.as_path()])
            .unwrap_err()
            .is_invalid_input()
    );

    for d in [&single, &a, &b, &c] {
        let _ = std::fs::remove_dir_all(d);
    }
    let _ = std::fs::remove_dir_all(out.parent().unwrap());
}

#[test]
fn a_failed_point_is_recorded_and_the_sweep_goes_on() {
    // The pressure needs ≥ 3 samples; cpp = sample interval gives at most
    // 2: a typed statistics error for every point, recorded, not aborting.
    let text = TINY
        .replace("cpp = 100.0", "cpp = 5.0")
        .replace(
            "observables = [\"p1\", \"spectrum\"]",
            "observables = [\"pressure\"]",
        )
        .replace("n = [30, 60]", "n = [30]")
        .replace("omega = [2.0, 2.5]", "omega = [2.0]");
    let spec = SweepSpec::parse(&text, false).unwrap();
    let d = tmp("failed");
    let s = sweep::run_shard(&spec, Shard::ALL, &d, false, &none).unwrap();
    assert_eq!((s.ran, s.failed, s.complete), (2, 2, true));
    let m = sweep::gather(&[d.as_path()]).unwrap();
    for r in m.records() {
        assert_eq!(r.status, "error");
        let e = r.error.as_ref().unwrap();
        assert_eq!(e.kind, "statistics", "{}", e.message);
        assert!(!e.invalid_input);
    }
    // Classification of a point without any P_1: failed.
    let rows = merge::classify(&m.records());
    assert_eq!(rows.len(), 1);
    assert_eq!(
        (rows[0].class, rows[0].failed, rows[0].seeds),
        (sweep::Class::Failed, 2, 2)
    );
    // Resume does not rerun failed points unless asked.
    let s = sweep::run_shard(&spec, Shard::ALL, &d, false, &none).unwrap();
    assert_eq!((s.ran, s.skipped, s.failed), (0, 2, 2));
    let s = sweep::run_shard(&spec, Shard::ALL, &d, true, &none).unwrap();
    assert_eq!(s.ran, 2);
    let _ = std::fs::remove_dir_all(&d);
}

fn validate_bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_validate"))
}

fn exit_code(args: &[&str]) -> (i32, String) {
    let o = std::process::Command::new(validate_bin())
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn bad_input_exits_2_naming_the_field() {
    let d = tmp("badinput");
    std::fs::create_dir_all(&d).unwrap();
    let write = |name: &str, text: &str| -> String {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let good = write("good.toml", TINY);
    let out = d.join("out").display().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                good.clone(),
                "--shard".into(),
                "2/2".into(),
                "--out".into(),
                out.clone(),
            ],
            "--shard",
        ),
        (
            vec![
                good.clone(),
                "--shard".into(),
                "x".into(),
                "--out".into(),
                out.clone(),
            ],
            "--shard",
        ),
        (
            vec![
                write("obs.toml", &TINY.replace("\"spectrum\"", "\"entropy\"")),
                "--out".into(),
                out.clone(),
            ],
            "spec.observables",
        ),
        (
            vec![
                write("mal.toml", "name = [unclosed"),
                "--out".into(),
                out.clone(),
            ],
            "SPEC",
        ),
        (
            vec![
                write(
                    "typo.toml",
                    &TINY.replace("cpp = 100.0", "cpp = 100.0\ncpp_typo = 1"),
                ),
                "--out".into(),
                out.clone(),
            ],
            "cpp_typo",
        ),
        (
            vec![
                write("mu.toml", &TINY.replace("mu = 0.9", "mu = 0")),
                "--out".into(),
                out.clone(),
            ],
            "spec.mu",
        ),
        (
            vec![
                write("s.json", "{\"name\": \"x\"}"),
                "--out".into(),
                out.clone(),
            ],
            "SPEC",
        ),
    ];
    for (args, name) in cases {
        let mut a = vec!["sweep"];
        a.extend(args.iter().map(String::as_str));
        let (code, err) = exit_code(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(name), "{a:?}: {err} does not name {name}");
    }
    // Nothing was run by any of them.
    assert!(
        !Path::new(&out).join("points").exists()
            || std::fs::read_dir(Path::new(&out).join("points"))
                .unwrap()
                .next()
                .is_none()
    );
    let (code, err) = exit_code(&["merge", d.join("nowhere").to_str().unwrap(), "--out", &out]);
    assert_ne!(code, 0, "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn merge_writes_the_phase_diagram_svg_and_csv_files() {
    let d = tmp("phase");
    std::fs::create_dir_all(&d).unwrap();
    let spec = d.join("tiny.toml");
    std::fs::write(&spec, TINY).unwrap();
    let out = d.join("out");
    let o = std::process::Command::new(validate_bin())
        .args([
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let pd = d.join("pd");
    let o = std::process::Command::new(validate_bin())
        .args([
            "merge",
            out.to_str().unwrap(),
            "--out",
            d.join("m/results.jsonl").to_str().unwrap(),
            "--phase-diagram",
            pd.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // 2 Ω × 2 N grid points, each classified; the summary is on stderr
    // like every command's (issue 15 item 12), stdout stays empty.
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("4 grid points"), "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    let svg = std::fs::read_to_string(pd.join("phase_diagram.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    // The legend names the classes drawn, and only those.
    for (count, label) in [
        ("phase separated", "MD phase separated"),
        ("annular", "MD annular"),
        ("uncertain", "MD uncertain"),
        ("failed", "MD failed"),
    ] {
        let drawn = !stderr.contains(&format!(" 0 {count}"));
        assert_eq!(svg.contains(label), drawn, "{label}: {stderr}");
    }
    // Borders at the spec's Ω and their midpoint; Λ = 5.2 is far below the
    // k = 1 onset at these Ω, so every interval is empty.
    let borders = std::fs::read_to_string(pd.join("phase_diagram_borders.csv")).unwrap();
    assert_eq!(
        borders,
        "omega [1],f_min [1],f_max [1]\n2.0,,\n2.25,,\n2.5,,\n"
    );
    let binodal = std::fs::read_to_string(pd.join("phase_diagram_binodal.csv")).unwrap();
    assert!(binodal.starts_with("omega [1],f_low [1],f_high [1]\n"));
    // timing.csv, classification.csv and the phase diagram's two tables.
    assert_eq!(crate::issue26::assert_csv_folder(&d.join("m")), 2);
    assert_eq!(crate::issue26::assert_csv_folder(&pd), 2);
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 15 item 11: `--list` numbers the points with their expected cost,
/// and one `--point I` job per listed index (as a workflow engine runs
/// them), merged, gives the single run's results byte for byte; so do
/// cost-balanced shards.
#[test]
fn list_and_point_jobs_merge_to_the_single_run_byte_for_byte() {
    let dir = tmp("listpoint");
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("tiny.toml");
    std::fs::write(&spec, TINY).unwrap();
    let out = std::process::Command::new(validate_bin())
        .args(["sweep", spec.to_str().unwrap(), "--list"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows[0], "index\tomega\tN\tf\tseed\texpected_collisions");
    assert_eq!(rows.len(), 1 + 8);
    // Cost = N (warmup_cpp + cpp) = N · 120.
    assert!(
        rows[1].starts_with("0\t2\t30\t") && rows[1].ends_with("\t3.600e3"),
        "{}",
        rows[1]
    );
    let run = |args: &[&str]| {
        let o = std::process::Command::new(validate_bin())
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let single = dir.join("single");
    run(&[
        "-q",
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        single.to_str().unwrap(),
    ]);
    let single_bytes = std::fs::read(single.join("results.jsonl")).unwrap();
    // One job per point, each in its own folder, then merge.
    let mut dirs = Vec::new();
    for r in &rows[1..] {
        let i = r.split('\t').next().unwrap();
        let d = dir.join(format!("p{i}"));
        run(&[
            "-q",
            "sweep",
            spec.to_str().unwrap(),
            "--point",
            i,
            "--out",
            d.to_str().unwrap(),
        ]);
        dirs.push(d.to_str().unwrap().to_string());
    }
    let merged = dir.join("merged.jsonl");
    let mut args = vec!["merge".to_string()];
    args.extend(dirs.iter().cloned());
    args.extend(["--out".into(), merged.to_str().unwrap().to_string()]);
    let o = std::process::Command::new(validate_bin())
        .args(&args)
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(o.stdout.is_empty(), "merge summary goes to stderr");
    assert_eq!(std::fs::read(&merged).unwrap(), single_bytes);
    // Three cost-balanced shards: listed points partition the sweep, and
    // the merge is the same bytes.
    let mut listed = Vec::new();
    let mut sdirs = Vec::new();
    for s in 0..3 {
        let sh = format!("{s}/3");
        let o = std::process::Command::new(validate_bin())
            .args(["sweep", spec.to_str().unwrap(), "--list", "--shard", &sh])
            .output()
            .unwrap();
        for l in String::from_utf8(o.stdout).unwrap().lines().skip(2) {
            listed.push(l.split('\t').next().unwrap().parse::<usize>().unwrap());
        }
        let d = dir.join(format!("s{s}"));
        run(&[
            "-q",
            "sweep",
            spec.to_str().unwrap(),
            "--shard",
            &sh,
            "--out",
            d.to_str().unwrap(),
        ]);
        sdirs.push(d.to_str().unwrap().to_string());
    }
    listed.sort_unstable();
    assert_eq!(listed, (0..8).collect::<Vec<_>>());
    let merged3 = dir.join("merged3.jsonl");
    let mut args = vec!["merge".to_string()];
    args.extend(sdirs);
    args.extend(["--out".into(), merged3.to_str().unwrap().to_string()]);
    let o = std::process::Command::new(validate_bin())
        .args(&args)
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_eq!(std::fs::read(&merged3).unwrap(), single_bytes);
    // A point past the end is bad input naming --point.
    let (code, err) = exit_code(&["sweep", spec.to_str().unwrap(), "--point", "8"]);
    assert_eq!(code, 2);
    assert!(err.contains("--point"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 15 item 12: clap's typo suggestion survives the one-line usage
/// error, and `--help` shows tolerances as `1e-10`, not `0.0000000001`.
#[test]
fn usage_errors_keep_the_typo_tip_and_help_prints_small_defaults_in_e_notation() {
    let (code, err) = exit_code(&["md", "run", "--omgea", "2"]);
    assert_eq!(code, 2);
    assert!(err.contains("tip:") && err.contains("--omega"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let o = std::process::Command::new(validate_bin())
        .args(["hydro", "annular", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8(o.stdout).unwrap();
    assert!(help.contains("[default: 1e-10]"), "{help}");
    assert!(!help.contains("0.0000000001"));
}

/// Issue 15 item 9: the golden folder is found at run time; missing
/// everywhere, `report` exits 2 naming where it looked.
#[test]
fn report_finds_the_golden_folder_at_run_time_and_names_where_it_looked() {
    let d = tmp("goldenfind");
    std::fs::create_dir_all(&d).unwrap();
    let run = |env: Option<&str>| {
        let mut c = std::process::Command::new(validate_bin());
        c.args(["-q", "report", "--scene", "ref_eos_hard_disks"])
            .current_dir(&d)
            .env_remove("VALIDATE_GOLDEN_DIR");
        if let Some(v) = env {
            c.env("VALIDATE_GOLDEN_DIR", v);
        }
        c.output().unwrap()
    };
    let missing = d.join("no-such-golden");
    let o = run(Some(missing.to_str().unwrap()));
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no-such-golden") && err.contains("$VALIDATE_GOLDEN_DIR"),
        "{err}"
    );
    // The environment variable pointing at the real folder: all checks pass.
    let real = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("golden");
    let o = run(Some(real.to_str().unwrap()));
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("ERROR 0"));
    // No variable, no ./golden here: the build tree's folder.
    let o = run(None);
    assert_eq!(o.status.code(), Some(0));
    let _ = std::fs::remove_dir_all(&d);
}

/// `sweeps/example.toml`, the spec to try the sweep pipeline on: 10 points
/// of at most 2000 disks and ≤ 1e8 collisions in all (a few minutes on 2
/// cores at the ~5e5 collisions/s of a loaded machine), a thousandth of
/// `sweeps/fig8.toml`.
#[test]
fn the_example_spec_is_small() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let cost = |spec: &SweepSpec| -> f64 {
        let cpp = spec.warmup_cpp + spec.cpp;
        spec.points()
            .unwrap()
            .iter()
            .map(|p| sweep::expected_cost(p, cpp))
            .sum()
    };
    let example = SweepSpec::read(&root.join("example.toml")).unwrap();
    let points = example.points().unwrap();
    assert_eq!(points.len(), 10);
    assert!(
        points.iter().all(|p| p.n <= 2000),
        "{:?}",
        points.iter().map(|p| p.n).collect::<Vec<_>>()
    );
    let c = cost(&example);
    assert!(c <= 1e8, "example: {c:.3e} collisions");
    let fig8 = cost(&SweepSpec::read(&root.join("fig8.toml")).unwrap());
    assert!(c * 500.0 < fig8, "example {c:.3e} against fig8 {fig8:.3e}");
}
