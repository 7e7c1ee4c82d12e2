//! Issue 13: no panic, hang or clobbered file on any input; digests that
//! cover what they claim; byte-stable reports. One test (at least) per
//! numbered item, named after it.
use granular_annulus::Param;
use granular_annulus::cli::{Cli, Command, md as climd};
use granular_annulus::md::config::{self, Domain, MdConfig};
use granular_annulus::md::observables::{PlanSpec, RunPlan};
use granular_annulus::sweep::spec::SweepSpec;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_validate");

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ga-issue13-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run `validate` with a time limit (a hang fails the test instead of
/// blocking the suite); returns the output and the elapsed time.
fn run(args: &[&str], limit_s: u64) -> (Output, Duration) {
    let t = Instant::now();
    let mut child = std::process::Command::new(BIN)
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if t.elapsed() > Duration::from_secs(limit_s) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("validate {args:?} did not finish within {limit_s} s");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let o = child.wait_with_output().unwrap();
    (o, t.elapsed())
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 2 and one stderr line naming `flag`.
fn refused(args: &[&str], flag: &str) -> String {
    let (o, _) = run(args, 20);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: one line: {e}");
    assert!(
        e.contains(&format!("invalid {flag} ")),
        "{args:?} must name {flag}: {e}"
    );
    e
}

/// A small annulus that runs in milliseconds.
const SMALL: &[&str] = &[
    "md",
    "run",
    "--r-int",
    "5",
    "--omega",
    "2.5",
    "--n",
    "200",
    "--mu",
    "0.9",
    "--seed",
    "3",
    "--warmup-cpp",
    "10",
    "--cpp",
    "40",
    "--sample-every-cpp",
    "5",
];

fn small(extra: &[&str]) -> Vec<String> {
    SMALL.iter().chain(extra).map(|s| s.to_string()).collect()
}

fn args_of(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

fn run_args(extra: &[&str]) -> climd::RunArgs {
    let mut a = vec!["validate", "md", "run"];
    a.extend_from_slice(extra);
    match Cli::try_parse_from(a).unwrap().command {
        Command::Md(climd::MdArgs {
            command: climd::MdCommand::Run(r),
        }) => *r,
        _ => unreachable!(),
    }
}

use clap::Parser;

// ------------------------------------------------------------- 1–5

#[test]
fn issue13_item1_huge_r_int_is_refused() {
    let base = ["md", "run", "--omega", "2", "--mu", "0.9", "--n", "10"];
    for r in ["1e9", "1e7", "1e4"] {
        let a = [&base[..], &["--r-int", r]].concat();
        let e = refused(&a, "--r-int");
        assert!(e.contains("R_ext"), "{e}");
    }
    refused(&["md", "run", "--box", "--nu", "1e-9", "--n", "10"], "--nu");
    refused(&["md", "run", "--omega", "1e9", "--n", "10"], "--omega");
    // library: the configuration itself refuses it (naming the limit), so
    // the placement grid is never sized from it
    let e = MdConfig::new(Domain::main_setting(1e9, 2.0, 1.0, None), 10, 0.9, 1).unwrap_err();
    let p = e.invalid_parameter().expect("an input error");
    assert!(p.param == Param::RInt && p.allowed.contains("5000"), "{e}");
    let e = MdConfig::new(Domain::PeriodicBox { side: 1e6 }, 10, 0.9, 1).unwrap_err();
    assert_eq!(
        e.invalid_parameter().map(|p| &p.param),
        Some(&Param::BoxSide)
    );
    // … the same inside a sweep spec (worker threads never see it)
    let spec = TINY_SPEC.replace("r_int = 5.0", "r_int = 1e9");
    let e = SweepSpec::parse(&spec, false).unwrap_err();
    assert_eq!(e.param.name(), "spec.r_int", "{e}");
    // generous: every case the project runs stays allowed
    let ok = [
        MdConfig::new(
            Domain::main_setting(100.0, 10.0, 1.0, None),
            1_000_000,
            0.92,
            1,
        )
        .expect("valid config"),
        MdConfig::new(
            Domain::swapped_setting(100.0, 10.0, 1.0, None),
            50_000,
            0.92,
            1,
        )
        .expect("valid config"),
        MdConfig::new(
            Domain::PeriodicBox {
                side: config::box_side_for_nu(4096, 1e-3).unwrap(),
            },
            4096,
            1.0,
            1,
        )
        .expect("valid config"),
        MdConfig::new(
            Domain::PeriodicBox {
                side: config::box_side_for_nu(1_000_000, 0.45).unwrap(),
            },
            1_000_000,
            1.0,
            1,
        )
        .expect("valid config"),
    ];
    assert_eq!(ok.len(), 4);
}

#[test]
fn issue13_item2_one_disk_is_refused_not_a_hang() {
    let (o, t) = run(
        &args_of(&small(&[]))
            .iter()
            .map(|s| if *s == "200" { "1" } else { s })
            .collect::<Vec<_>>(),
        20,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("invalid --n = 1"), "{}", stderr(&o));
    assert!(t < Duration::from_secs(5));
    // the box too
    refused(&["md", "run", "--box", "--n", "1", "--nu", "0.01"], "--n");
}

#[test]
fn issue13_item3_astronomic_cpp_is_refused() {
    let e = refused(&["md", "run", "--n", "100", "--cpp", "1e300"], "--cpp");
    assert!(e.contains("1e14"), "{e}");
    assert!(e.len() < 400, "no 300-digit numbers: {e}");
    refused(
        &["md", "run", "--n", "100", "--warmup-cpp", "1e300"],
        "--warmup-cpp",
    );
}

#[test]
fn issue13_item4_sample_count_is_bounded() {
    refused(
        &["md", "run", "--n", "100", "--sample-every-time", "1e-300"],
        "--sample-every-time",
    );
    refused(
        &[
            "md",
            "run",
            "--n",
            "100",
            "--cpp",
            "1e6",
            "--sample-every-cpp",
            "1e-3",
        ],
        "--sample-every-cpp",
    );
    // above the a-priori bound but far too many samples for the measured
    // collision rate: stopped early by the run-time guard, not an OOM
    let (o, t) = run(
        &[
            "md",
            "run",
            "--r-int",
            "5",
            "--omega",
            "2.5",
            "--n",
            "200",
            "--warmup-cpp",
            "10",
            "--cpp",
            "3000",
            "--sample-every-time",
            "1e-4",
        ],
        30,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("invalid --sample-every-time "),
        "{}",
        stderr(&o)
    );
    assert!(t < Duration::from_secs(10));
    // a normal fixed-time interval still runs
    let (o, _) = run(
        &[
            "md",
            "run",
            "--r-int",
            "5",
            "--omega",
            "2.5",
            "--n",
            "200",
            "--warmup-cpp",
            "10",
            "--cpp",
            "40",
            "--sample-every-time",
            "0.2",
        ],
        20,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn issue13_item5_profile_points_are_bounded() {
    let d = scratch("item5");
    let csv = d.join("p.csv");
    let (o, t) = run(
        &[
            "hydro",
            "annular",
            "--omega",
            "2",
            "--lambda",
            "81.09",
            "--z-omega",
            "2.351",
            "--profile-points",
            "1000000000000",
            "--profile-csv",
            csv.to_str().unwrap(),
        ],
        20,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("invalid --profile-points"));
    assert!(!csv.exists());
    assert!(t < Duration::from_secs(5));
}

// ------------------------------------------------------------- 6–8

#[test]
fn issue13_item6_devices_fifos_and_symlinks_are_not_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let d = scratch("item6");
    // /dev/null: written through, still a device
    let (o, _) = run(&args_of(&small(&["--json", "/dev/null"])), 20);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    // /dev/full: the write fails (exit 1), the device stays a device
    if Path::new("/dev/full").exists() {
        let (o, _) = run(&args_of(&small(&["--json", "/dev/full"])), 20);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(
            std::fs::metadata("/dev/full")
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }
    // a FIFO: written through to its reader, still a FIFO
    let fifo = d.join("fifo");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let f2 = fifo.clone();
        let reader = std::thread::spawn(move || std::fs::read(&f2).unwrap());
        let (o, _) = run(&args_of(&small(&["--json", fifo.to_str().unwrap()])), 20);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let got = reader.join().unwrap();
        let v: serde_json::Value = serde_json::from_slice(&got).unwrap();
        assert!(v["collisions"].as_u64().unwrap() > 0);
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
    }
    // a symlink: followed, the link stays a link
    let target = d.join("target.json");
    std::fs::write(&target, "old").unwrap();
    let link = d.join("link.json");
    std::os::unix::fs::symlink("target.json", &link).unwrap();
    let ck_link = d.join("ck-link.json");
    std::os::unix::fs::symlink(d.join("ck-target.json"), &ck_link).unwrap();
    let (o, _) = run(
        &args_of(&small(&[
            "--json",
            link.to_str().unwrap(),
            "--checkpoint",
            ck_link.to_str().unwrap(),
        ])),
        20,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::symlink_metadata(&ck_link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&target).unwrap()).unwrap();
    assert!(v["collisions"].as_u64().unwrap() > 0);
    assert!(d.join("ck-target.json").is_file());
    // no temporary files left behind
    let names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains(".tmp-")), "{names:?}");
}

fn inode(p: &Path) -> u64 {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(p).unwrap().ino()
}

#[test]
fn issue13_item7_profile_csv_and_report_are_replaced_atomically() {
    let d = scratch("item7");
    // --profile-csv: a new file is renamed over the old one (the old inode
    // is never truncated in place), and a failing run leaves it untouched
    let csv = d.join("p.csv");
    std::fs::write(&csv, "old").unwrap();
    let before = inode(&csv);
    let hydro = |extra: &[&str]| {
        let mut a = vec![
            "hydro",
            "annular",
            "--omega",
            "2",
            "--lambda",
            "81.09",
            "--profile-points",
            "11",
            "--profile-csv",
            csv.to_str().unwrap(),
        ];
        a.extend_from_slice(extra);
        run(&a, 30).0
    };
    let o = hydro(&["--z-omega", "2.351"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.starts_with("r [R_int],z [1],dz_dr [1/R_int],density [n_c]\n")
            && text.lines().count() == 12
    );
    crate::issue26::assert_csv_dialect(&csv);
    assert_ne!(
        inode(&csv),
        before,
        "written by rename, not truncated in place"
    );
    let o = hydro(&["--z-omega", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), text);
    // report --out and its plots, report --json: same writer
    let md = d.join("r.md");
    std::fs::write(&md, "old").unwrap();
    let before = inode(&md);
    let json = d.join("r.json");
    let (o, _) = run(
        &[
            "report",
            "--scene",
            "ref_eos_hard_disks",
            "--out",
            md.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ],
        120,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_ne!(inode(&md), before);
    assert!(std::fs::read_to_string(&md).unwrap().len() > 100);
    assert!(json.is_file());
    let leftovers: Vec<_> = walk(&d)
        .into_iter()
        .filter(|p| p.to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

fn walk(d: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(d).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn issue13_item8_outputs_are_checked_before_the_run() {
    let d = scratch("item8");
    // A run that would take minutes: refused at once.
    let long = [
        "md",
        "run",
        "--n",
        "5000",
        "--cpp",
        "100000",
        "--warmup-cpp",
        "0",
    ];
    let bad_dir = d.join("a-file");
    std::fs::write(&bad_dir, "x").unwrap();
    let unwritable = bad_dir.join("out.json");
    let u = unwritable.to_str().unwrap();
    for flag in ["--json", "--checkpoint"] {
        let (o, t) = run(&[&long[..], &[flag, u]].concat(), 20);
        assert_eq!(o.status.code(), Some(2), "{flag}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("invalid {flag} ")),
            "{}",
            stderr(&o)
        );
        assert!(t < Duration::from_secs(5), "{flag}: checked before the run");
    }
    let (o, t) = run(
        &[&long[..], &["--observe", "snapshots", "--snapshots", u]].concat(),
        20,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(t < Duration::from_secs(5));
    // report: refused before the suite runs
    let (o, t) = run(&["report", "--suite", "full", "--out", u], 20);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("invalid --out "));
    assert!(t < Duration::from_secs(5));
    // one behaviour for missing folders: created (md run as report)
    let nested = d.join("new/sub/r.json");
    let (o, _) = run(&args_of(&small(&["--json", nested.to_str().unwrap()])), 20);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(nested.is_file());
    // write what can be written: a failing --json does not cost the checkpoint
    if Path::new("/dev/full").exists() {
        let ck = d.join("ck.json");
        let (o, _) = run(
            &args_of(&small(&[
                "--json",
                "/dev/full",
                "--checkpoint",
                ck.to_str().unwrap(),
            ])),
            20,
        );
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(
            ck.is_file(),
            "the checkpoint is written although --json failed"
        );
    }
}

// ------------------------------------------------------------- 9–10

/// The small run with a checkpoint `ck.json` in `d`; its path.
fn checkpointed_small_run(d: &Path) -> PathBuf {
    let ck = d.join("ck.json");
    let (o, _) = run(
        &args_of(&small(&[
            "--checkpoint",
            ck.to_str().unwrap(),
            "--json",
            "/dev/null",
        ])),
        20,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    ck
}

#[test]
fn issue13_item9_checkpoint_digest_covers_observers_and_plan() {
    let d = scratch("item9");
    let ck = checkpointed_small_run(&d);
    let text = std::fs::read_to_string(&ck).unwrap();
    // unmodified: resumes
    let (o, _) = run(
        &["md", "run", "--resume", ck.to_str().unwrap(), "--cpp", "60"],
        20,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // change one number of the observers' section, then one of the plan's
    let first_energy = v["observers"]["energy"]["energy"][0].as_f64().unwrap();
    let edits = [
        (
            "observers",
            format!("{first_energy}"),
            format!("{}", first_energy + 10.0),
        ),
        ("plan", "\"bins\":20".to_string(), "\"bins\":21".to_string()),
    ];
    for (section, from, to) in edits {
        let at = text.find(&format!("\"{section}\"")).unwrap();
        let k = at
            + text[at..]
                .find(&from)
                .unwrap_or_else(|| panic!("{from} in {section}"));
        let edited = format!("{}{to}{}", &text[..k], &text[k + from.len()..]);
        let bad = d.join(format!("{section}.json"));
        std::fs::write(&bad, edited).unwrap();
        let (o, _) = run(
            &[
                "md",
                "run",
                "--resume",
                bad.to_str().unwrap(),
                "--cpp",
                "60",
            ],
            20,
        );
        assert_eq!(o.status.code(), Some(2), "{section}: {}", stderr(&o));
        assert!(stderr(&o).contains("digest"), "{section}: {}", stderr(&o));
    }
}

const TINY_SPEC: &str = r#"
name = "tiny"
mu = 0.9
r_int = 5.0
warmup_cpp = 10.0
cpp = 40.0
sample_every_cpp = 5.0
observables = ["energy"]
seeds = [1]

[axes]
omega = [2.0]
f = [0.1, 0.2]
"#;

#[test]
fn issue13_item10_f_values_rounding_to_one_n_are_refused() {
    SweepSpec::parse(TINY_SPEC, false).unwrap();
    let spec = TINY_SPEC.replace("f = [0.1, 0.2]", "f = [0.1, 0.1004]");
    let e = SweepSpec::parse(&spec, false).unwrap_err();
    assert_eq!(e.param.name(), "spec.axes.f", "{e}");
    assert!(e.value.contains("0.1") && e.value.contains("0.1004"), "{e}");
    assert!(e.allowed.contains("distinct N"), "{e}");
}

// ------------------------------------------------------------- 11–18

#[test]
fn issue13_item11_density_errors_name_the_flag_typed() {
    let e = refused(
        &["md", "run", "--omega", "2", "--r-int", "5", "--f", "2"],
        "--f",
    );
    assert!(!e.contains("--n "), "{e}");
    let e = refused(
        &["md", "run", "--omega", "2", "--r-int", "5", "--nu", "0.95"],
        "--nu",
    );
    assert!(!e.contains("--n "), "{e}");
}

/// The number after `≤` in an advice message, e.g. `… ≤ ν ≤ 0.8 …`.
fn upper_bound(msg: &str) -> String {
    let parts: Vec<&str> = msg.split('≤').collect();
    parts[2].split_whitespace().next().unwrap().to_string()
}

#[test]
fn issue13_item12_advice_is_satisfiable() {
    let (o, _) = run(&["md", "run", "--box", "--nu", "0.95", "--n", "100"], 20);
    let e = stderr(&o);
    assert!(e.contains("invalid --nu "), "{e}");
    let nu = upper_bound(&e);
    climd::settings(&run_args(&["--box", "--nu", &nu, "--n", "100"]))
        .unwrap_or_else(|e| panic!("advice ν ≤ {nu} refused: {e}"));
    // annulus: --f and --nu advice typed back
    for (flag, v) in [("--f", "2"), ("--nu", "0.95")] {
        let (o, _) = run(&["md", "run", "--omega", "2", "--r-int", "5", flag, v], 20);
        let e = stderr(&o);
        let max = upper_bound(&e);
        climd::settings(&run_args(&["--omega", "2", "--r-int", "5", flag, &max]))
            .unwrap_or_else(|e| panic!("advice {flag} ≤ {max} refused: {e}"));
    }
    // annulus --n: N ≤ n_max
    let (o, _) = run(
        &["md", "run", "--omega", "2", "--r-int", "5", "--n", "1000"],
        20,
    );
    let e = stderr(&o);
    let n = e
        .split("N ≤ ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap();
    climd::settings(&run_args(&["--omega", "2", "--r-int", "5", "--n", n]))
        .unwrap_or_else(|e| panic!("advice N ≤ {n} refused: {e}"));
}

#[test]
fn issue13_item13_resume_mismatch_is_named() {
    let d = scratch("item13");
    let ck = checkpointed_small_run(&d);
    // the same flags but N, without repeating the sampling flags
    let (o, _) = run(
        &[
            "md",
            "run",
            "--resume",
            ck.to_str().unwrap(),
            "--r-int",
            "5",
            "--omega",
            "2.5",
            "--n",
            "300",
            "--mu",
            "0.9",
            "--seed",
            "3",
            "--cpp",
            "60",
        ],
        20,
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("N 200 ≠ 300"), "{e}");
    assert!(!e.contains("--sample-every-cpp"), "{e}");
}

#[test]
fn issue13_item14_toml_error_is_one_line_naming_the_key() {
    let d = scratch("item14");
    let spec = d.join("s.toml");
    let text = TINY_SPEC.replace("seeds = [1]", "seeds = [1]\nbogus = 3");
    std::fs::write(&spec, &text).unwrap();
    let line = text.lines().position(|l| l.starts_with("bogus")).unwrap() + 1;
    let e = refused(&["sweep", spec.to_str().unwrap()], "spec.bogus");
    assert!(e.contains(&format!("line {line}")), "{e}");
    let text = TINY_SPEC.replace("omega = [2.0]", "omega = [2.0]\nwrong = 1");
    std::fs::write(&spec, &text).unwrap();
    refused(&["sweep", spec.to_str().unwrap()], "spec.axes.wrong");
    let text = TINY_SPEC.replace("mu = 0.9", "mu = \"x\"");
    std::fs::write(&spec, &text).unwrap();
    refused(&["sweep", spec.to_str().unwrap()], "spec.mu");
}

#[test]
fn issue13_item15_rtol_is_named_as_a_flag() {
    refused(
        &[
            "hydro",
            "annular",
            "--omega",
            "2",
            "--lambda",
            "81.09",
            "--z-omega",
            "2.351",
            "--rtol",
            "1",
        ],
        "--rtol",
    );
}

#[test]
fn issue13_item16_missing_golden_dir_is_refused() {
    let (o, t) = run(
        &[
            "report",
            "--scene",
            "ref_eos_hard_disks",
            "--golden-dir",
            "/nonexistent/golden",
        ],
        20,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("invalid --golden-dir "),
        "{}",
        stderr(&o)
    );
    assert!(t < Duration::from_secs(5));
}

#[test]
fn issue13_item17_empty_observe_stray_snapshots_and_tiny_intervals_are_refused() {
    refused(&args_of(&small(&["--observe", ""])), "--observe");
    refused(&args_of(&small(&["--observe", " , "])), "--observe");
    refused(
        &args_of(&small(&["--snapshots", "/tmp/never.xyz"])),
        "--snapshots",
    );
    // below one collision between samples (N = 200: 1/N = 0.005 cpp)
    refused(
        &[
            "md",
            "run",
            "--r-int",
            "5",
            "--omega",
            "2.5",
            "--n",
            "200",
            "--cpp",
            "40",
            "--sample-every-cpp",
            "0.001",
        ],
        "--sample-every-cpp",
    );
    // library: the plan refuses them too
    let cfg = MdConfig::new(Domain::main_setting(5.0, 2.5, 1.0, None), 200, 0.9, 1)
        .expect("valid config");
    let plan = PlanSpec {
        sample_every_cpp: 0.001,
        ..PlanSpec::default()
    };
    assert_eq!(
        plan.validate_for(&cfg).unwrap_err().param,
        Param::SampleEveryCpp
    );
}

#[test]
fn issue13_item18_audit_prints_its_figures() {
    let d = scratch("item18");
    let json = d.join("a.json");
    let (o, _) = run(
        &args_of(&small(&["--audit", "--json", json.to_str().unwrap()])),
        30,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("md audit:") && e.contains("worst overlap") && e.contains("ledger residual"),
        "{e}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let a = &v["audit"];
    assert!(a["events_audited"].as_u64().unwrap() > 1000, "{a}");
    assert!(a["worst_overlap"].as_f64().unwrap() <= 1e-9, "{a}");
    assert!(
        a["ledger_residual_relative"].as_f64().unwrap() <= 1e-9,
        "{a}"
    );
    assert!(a["min_pair_distance"].as_f64().unwrap() > 0.999, "{a}");
    // no audit, no audit section
    let (o, _) = run(&args_of(&small(&[])), 20);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v.get("audit").is_none());
    // the help says what the code does
    let (o, _) = run(&["md", "run", "--help"], 20);
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(help.contains("max(N, 1000)"), "{help}");
    assert!(!help.contains("energy ledger after every event"), "{help}");
}

// ------------------------------------------------------------------ 19

/// Lines of a stripped report that still carry a wall-clock time or rate
/// (a number followed by ` s`, ` ms` or `collisions/s` outside `<sub>`).
fn bare_times(stripped: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in stripped.lines() {
        let b = line.as_bytes();
        let mut hit = line.contains("collisions/s");
        for (i, _) in line.match_indices(" s") {
            let after = b.get(i + 2).copied();
            let digit_before = i > 0 && b[i - 1].is_ascii_digit();
            if digit_before && matches!(after, None | Some(b',' | b')' | b';' | b' ' | b'.')) {
                hit = true;
            }
        }
        for (i, _) in line.match_indices(" ms") {
            if i > 0 && b[i - 1].is_ascii_digit() {
                hit = true;
            }
        }
        if hit {
            out.push(line.to_string());
        }
    }
    out
}

/// Two reports of the quick suite are byte-identical once exactly what
/// VALIDATION.md allows is stripped (`<sub>…</sub>` and the environment
/// section). To keep `cargo test` fast this runs every quick scene twice
/// except the three most expensive seeded ones (paper_md_quick,
/// paper_fig8_quick: about 37 s of the suite's 60; md_eos_box_quick is run
/// twice by `report_is_identical_for_one_and_two_threads`).
#[test]
fn issue13_item19_quick_report_is_byte_stable() {
    use granular_annulus::harness::{Suite, golden, report};
    let skip = ["paper_md_quick", "paper_fig8_quick", "md_eos_box_quick"];
    let all = granular_annulus::scenes::registry();
    let names: Vec<String> = granular_annulus::scenes::select(&all, Suite::Quick, &[])
        .unwrap()
        .iter()
        .map(|s| s.name().to_string())
        .filter(|n| !skip.contains(&n.as_str()))
        .collect();
    assert!(names.len() >= 14, "{names:?}");
    assert!(names.iter().any(|n| n == "hydro2d_binodal_quick"));
    let g = golden::default_dir();
    let p = granular_annulus::perturb::Perturbation::None;
    let build =
        || granular_annulus::cli::report::build_report(Suite::Quick, &names, &g, None, p).unwrap();
    let (r1, r2) = (build(), build());
    // The gate's verdict: declared findings (hydro_inelastic_wall) allowed.
    assert!(r1.summary.gate_passes(), "{:?}", r1.summary);
    let s1 = report::strip_volatile(&report::render_markdown(&r1, Some("plots")));
    let s2 = report::strip_volatile(&report::render_markdown(&r2, Some("plots")));
    let bare = bare_times(&s1);
    assert!(bare.is_empty(), "times outside <sub>: {bare:#?}");
    if s1 != s2 {
        let diff: Vec<(&str, &str)> = s1
            .lines()
            .zip(s2.lines())
            .filter(|(a, b)| a != b)
            .take(5)
            .collect();
        panic!("reports differ: {diff:#?}");
    }
}

// ------------------------------------------------------ beyond the list

/// `--checkpoint-every`: the run with periodic checkpoints is the same run,
/// and continuing any periodic checkpoint (a killed job) gives the
/// uninterrupted run's result bitwise.
#[test]
fn issue13_beyond_checkpoint_every_resumes_bitwise() {
    use granular_annulus::md::observables::{
        ObservableKind, RunState, run_md_checkpointed, run_md_resumable,
    };
    let mut cfg = MdConfig::new(Domain::main_setting(5.0, 2.5, 1.0, None), 150, 0.9, 7)
        .expect("valid config");
    cfg = cfg.with_progress(false);
    let plan = RunPlan::new(
        PlanSpec {
            warmup_cpp: 20.0,
            cpp: 120.0,
            sample_every_cpp: 5.0,
            observe: ObservableKind::parse_list("energy,spectrum,p1,temperature").unwrap(),
            ..PlanSpec::default()
        },
        &cfg,
    )
    .expect("valid plan");
    let strip = |mut r: granular_annulus::md::observables::MdResult| {
        r.seconds = 0.0;
        r.collisions_per_second = 0.0;
        serde_json::to_string(&r).unwrap()
    };
    let (plain, _) = run_md_resumable(&cfg, &plan, None).unwrap();
    let mut saved: Vec<RunState> = Vec::new();
    let (chunked, _) = run_md_checkpointed(&cfg, &plan, None, Some(33.0), &mut |s| {
        saved.push(s.clone())
    })
    .unwrap();
    assert_eq!(saved.len(), 4, "at 33, 66, 99, 132 cpp");
    let plain = strip(plain);
    assert_eq!(
        strip(chunked),
        plain,
        "periodic checkpoints do not change the run"
    );
    for s in [saved[0].clone(), saved[3].clone()] {
        // through JSON, as the file
        let s: RunState = serde_json::from_slice(&serde_json::to_vec(&s).unwrap()).unwrap();
        let (resumed, _) = run_md_resumable(&cfg, &plan, Some(s)).unwrap();
        assert_eq!(strip(resumed), plain, "resume from a periodic checkpoint");
    }
    // the CLI flag: same JSON as without it, the checkpoint file is final
    let d = scratch("every");
    let (a, b, ck) = (d.join("a.json"), d.join("b.json"), d.join("ck.json"));
    let (o, _) = run(&args_of(&small(&["--json", a.to_str().unwrap()])), 20);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (o, _) = run(
        &args_of(&small(&[
            "--json",
            b.to_str().unwrap(),
            "--checkpoint",
            ck.to_str().unwrap(),
            "--checkpoint-every",
            "7",
        ])),
        20,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let obs = |p: &Path| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
        (
            v["observables"].clone(),
            v["collisions"].clone(),
            v["events"].clone(),
        )
    };
    assert_eq!(obs(&a), obs(&b));
    refused(
        &args_of(&small(&[
            "--checkpoint",
            ck.to_str().unwrap(),
            "--checkpoint-every",
            "0",
        ])),
        "--checkpoint-every",
    );
}

/// Audit stress run (ignored: about 10⁸ events, minutes): main, swapped,
/// inelastic outer wall and a TC-heavy dense inelastic case, each ≥ 2.5·10⁷
/// audited events; every per-event check passes and the summary's worst
/// overlap and final ledger residual stay within 1e-9. Run with
/// `cargo test --release --test suite issue13_beyond_audit_stress -- --ignored --nocapture`;
/// the figures are in VALIDATION.md.
#[test]
#[ignore]
fn issue13_beyond_audit_stress_1e8_events() {
    use granular_annulus::md::observables::run_md;
    let cases = [
        (
            "main, Ω = 4, N = 5267, μ = 0.92",
            Domain::main_setting(22.0, 4.0, 1.0, None),
            5267,
            0.92,
            3000.0,
        ),
        (
            "swapped, Ω = 4, N = 5267, μ = 0.92",
            Domain::swapped_setting(22.0, 4.0, 1.0, None),
            5267,
            0.92,
            4000.0,
        ),
        (
            "main, inelastic outer wall μ_w = 0.9, Ω = 3, N = 3000",
            Domain::main_setting(22.0, 3.0, 1.0, Some(0.9)),
            3000,
            0.92,
            5500.0,
        ),
        (
            "TC-heavy: μ = 0.5, ν = 0.7, Ω = 3, R_int = 5, N = 560",
            Domain::main_setting(5.0, 3.0, 1.0, None),
            560,
            0.5,
            48000.0,
        ),
    ];
    let mut total = 0u64;
    for (name, domain, n, mu, cpp) in cases {
        let mut cfg = MdConfig::new(domain, n, mu, 13).expect("valid config");
        cfg = cfg.with_audit(true);
        cfg = cfg.with_progress(false);
        let plan = RunPlan::new(
            PlanSpec {
                warmup_cpp: 0.0,
                cpp,
                sample_every_cpp: cpp / 20.0,
                ..PlanSpec::default()
            },
            &cfg,
        )
        .expect("valid plan");
        let r = run_md(&cfg, &plan).unwrap_or_else(|e| panic!("{name}: {e}"));
        let a = r.audit.expect("audit summary");
        println!(
            "| {name} | {:.3e} | {} | {:.3e} | {:.3e} | {} | {:.0} s |",
            a.events_audited as f64,
            r.collisions,
            a.worst_overlap,
            a.ledger_residual_relative,
            r.tc_elastic_collisions,
            r.seconds
        );
        assert!(
            a.events_audited >= 25_000_000,
            "{name}: {}",
            a.events_audited
        );
        assert!(a.worst_overlap <= 1e-9, "{name}: {a:?}");
        assert!(a.ledger_residual_relative <= 1e-9, "{name}: {a:?}");
        total += a.events_audited;
    }
    println!("total audited events: {total:.3e}", total = total as f64);
    assert!(total >= 100_000_000);
}

/// Found by hand while probing hostile inputs (not in the issue's list):
/// `--p1-bin-width 1e-300` panicked (capacity overflow), `--t-wall 1e-300`
/// and `1e300` never finished, and a 20-digit `--n` was shown as a float.
#[test]
fn issue13_beyond_more_hostile_inputs() {
    let e = refused(
        &args_of(&small(&["--observe", "p1", "--p1-bin-width", "1e-300"])),
        "--p1-bin-width",
    );
    assert!(!e.contains("panicked"), "{e}");
    refused(&args_of(&small(&["--t-wall", "1e-300"])), "--t-wall");
    refused(&args_of(&small(&["--t-wall", "1e300"])), "--t-wall");
    let e = refused(&["md", "run", "--n", "18446744073709551615"], "--n");
    assert!(e.contains("= 18446744073709551615:"), "{e}");
}

#[test]
fn issue13_item8_sweep_and_merge_outputs_are_checked_first() {
    let d = scratch("item8sweep");
    let spec = d.join("s.toml");
    std::fs::write(&spec, TINY_SPEC).unwrap();
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let f = file.to_str().unwrap();
    refused(&["sweep", spec.to_str().unwrap(), "--out", f], "--out");
    let below = file.join("r.jsonl");
    refused(
        &[
            "merge",
            d.to_str().unwrap(),
            "--out",
            below.to_str().unwrap(),
        ],
        "--out",
    );
    refused(&["sweep", "--figures", f], "--figures");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}
