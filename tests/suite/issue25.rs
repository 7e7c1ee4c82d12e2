//! Issue 25, "Reliability, second round": one regression test per
//! numbered defect (`itemN_…`), each failing on 41f42d8. Every path is in a
//! scratch folder; nothing is ever created in /dev (the tests that name
//! /dev/null or /dev/full check that no name appears beside them).
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_validate");

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ga-issue25-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn validate_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

fn s(p: &Path) -> String {
    p.to_str().unwrap().to_string()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A tiny, fast annulus run (N = 40, R_int = 4, Ω = 2.5, 5 + 20 cpp).
pub(crate) const TINY: &[&str] = &[
    "md",
    "run",
    "-q",
    "--r-int",
    "4",
    "--omega",
    "2.5",
    "--n",
    "40",
    "--seed",
    "3",
    "--warmup-cpp",
    "5",
    "--cpp",
    "20",
    "--sample-every-cpp",
    "2",
];

/// The same annulus, but a run far too long to finish in a test: a
/// command that reaches it has not refused its input first. (A valid run
/// on 41f42d8 too, so that a refusal there is not for its length.)
const LONG: &[&str] = &[
    "md",
    "run",
    "--r-int",
    "4",
    "--omega",
    "2.5",
    "--n",
    "40",
    "--warmup-cpp",
    "1e9",
    "--cpp",
    "1e9",
    "--sample-every-cpp",
    "1000",
];

fn tiny(extra: &[&str]) -> Vec<String> {
    TINY.iter().chain(extra).map(|x| x.to_string()).collect()
}

fn long(extra: &[&str]) -> Vec<String> {
    LONG.iter().chain(extra).map(|x| x.to_string()).collect()
}

fn run_in(dir: &Path, args: &[String]) -> Output {
    validate_in(dir, &args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// Assert bad input: exit 2, one line naming `flag`.
fn refused(o: &Output, flag: &str) {
    let e = err(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains(flag), "names {flag}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "one line: {e}");
}

// ---- item 5: pipes -------------------------------------------------------

#[test]
fn item5_scenes_into_a_closed_pipe_ends_quietly_by_sigpipe() {
    use std::os::unix::process::ExitStatusExt;
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader); // closed before the first write
    let o = Command::new(BIN)
        .arg("scenes")
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let e = err(&o);
    assert!(!e.contains("panicked") && !e.contains("Broken pipe"), "{e}");
    assert_eq!(
        o.status.signal(),
        Some(libc_sigpipe()),
        "{:?} {e}",
        o.status
    );
}

fn libc_sigpipe() -> i32 {
    13
}

#[test]
fn item5_dash_means_stdout_for_json_and_csv() {
    let d = scratch("dash");
    let o = run_in(&d, &tiny(&["--json", "-"]));
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    assert!(v["collisions"].as_u64().unwrap() > 0);
    let o = run_in(
        &d,
        &tiny(&[
            "--observe",
            "energy,profile",
            "--json",
            "r.json",
            "--csv",
            "-",
        ]),
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("# file: density_profile.csv"), "{out}");
    assert!(d.join("r.json").is_file());
    assert!(!d.join("-").exists(), "no file or folder named '-'");
    // The CSVs and the result on one stream would be mixed: refused.
    let o = run_in(&d, &tiny(&["--csv", "-"]));
    refused(&o, "--csv");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item5_dev_stdout_and_fd_links_to_a_pipe_are_written_through() {
    let d = scratch("devstdout");
    // `output()` gives the child a pipe as stdout.
    for path in ["/dev/stdout", "/proc/self/fd/1", "/dev/fd/1"] {
        let o = run_in(&d, &tiny(&["--json", path]));
        assert_eq!(o.status.code(), Some(0), "{path}: {}", err(&o));
        let v: serde_json::Value =
            serde_json::from_slice(&o.stdout).expect("JSON through the pipe");
        assert!(v["events"].as_u64().unwrap() > 0);
    }
    let _ = std::fs::remove_dir_all(&d);
}

// ---- item 1 and the output-path plan -------------------------------------

#[test]
fn item1_report_out_dev_null_writes_no_plot_folder() {
    let d = scratch("devnull");
    for out in ["/dev/null", "/dev/stdout", "-"] {
        let o = validate_in(
            &d,
            &[
                "-q",
                "report",
                "--scene",
                "hydro_annular_fig1",
                "--out",
                out,
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{out}: {}", err(&o));
        assert!(!Path::new("/dev/null_plots").exists(), "after {out}");
    }
    assert!(!Path::new("/dev/stdout_plots").exists());
    assert!(!d.join("-_plots").exists() && !d.join("-").exists());
    // bless: the same rule for --report.
    let g = d.join("g");
    let o = validate_in(
        &d,
        &[
            "-q",
            "bless",
            "hydro_annular_fig1",
            "--golden-dir",
            &s(&g),
            "--report",
            "/dev/null",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(
        g.join("hydro_annular_fig1.json").exists() || std::fs::read_dir(&g).unwrap().count() > 0
    );
    assert!(!Path::new("/dev/null_plots").exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item1_no_new_name_below_a_device_folder() {
    let d = scratch("devname");
    let name = format!("/dev/ga-issue25-{}.json", std::process::id());
    let o = run_in(&d, &long(&["--json", &name]));
    refused(&o, "--json");
    assert!(!Path::new(&name).exists());
    let o = run_in(
        &d,
        &long(&["--csv", &format!("/dev/ga-issue25-{}", std::process::id())]),
    );
    refused(&o, "--csv");
    let o = validate_in(
        &d,
        &[
            "report",
            "--scene",
            "hydro_annular_fig1",
            "--out",
            "/dev/shm-not-there/x/r.md",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    let _ = std::fs::remove_dir_all(&d);
}

// ---- item 3: two outputs on one path --------------------------------------

#[test]
fn item3_two_outputs_on_one_path_are_refused_before_the_run() {
    let d = scratch("collide");
    let x = s(&d.join("x.json"));
    refused(
        &run_in(&d, &long(&["--checkpoint", &x, "--json", &x])),
        "--json",
    );
    std::os::unix::fs::symlink(d.join("x.json"), d.join("link.json")).unwrap();
    let l = s(&d.join("link.json"));
    refused(
        &run_in(&d, &long(&["--checkpoint", &x, "--json", &l])),
        "--json",
    );
    refused(
        &run_in(
            &d,
            &long(&["--observe", "snapshots", "--snapshots", &x, "--json", &x]),
        ),
        "--snapshots",
    );
    // The checkpoint given to --resume is an input: only --checkpoint may
    // name it again (a checkpoint continued in place).
    std::fs::write(d.join("c.json"), b"{}").unwrap();
    let c = s(&d.join("c.json"));
    let o = run_in(
        &d,
        &[
            "md".into(),
            "run".into(),
            "--resume".into(),
            c.clone(),
            "--cpp".into(),
            "40".into(),
            "--json".into(),
            c.clone(),
        ],
    );
    refused(&o, "--json");
    assert_eq!(
        std::fs::read(d.join("c.json")).unwrap(),
        b"{}",
        "the input is untouched"
    );
    let r = s(&d.join("r.md"));
    refused(
        &validate_in(
            &d,
            &[
                "report",
                "--scene",
                "hydro_annular_fig1",
                "--out",
                &r,
                "--json",
                &r,
            ],
        ),
        "--json",
    );
    // merge: an output inside a shard folder is refused.
    for sh in ["sh0", "sh1"] {
        std::fs::create_dir_all(d.join(sh).join("points")).unwrap();
    }
    let o = validate_in(
        &d,
        &["merge", "sh0", "sh1", "--out", "sh1/points/p000000.json"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("--out"), "{}", err(&o));
    assert!(!d.join("sh1/points/p000000.json").exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item3_a_checkpoint_continued_in_place_is_still_allowed() {
    let d = scratch("inplace");
    let c = s(&d.join("c.json"));
    let o = run_in(
        &d,
        &tiny(&["--checkpoint", &c, "--json", &s(&d.join("a.json"))]),
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let o = run_in(
        &d,
        &[
            "md",
            "run",
            "-q",
            "--resume",
            &c,
            "--cpp",
            "30",
            "--checkpoint",
            &c,
            "--json",
            &s(&d.join("b.json")),
        ]
        .map(String::from),
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let _ = std::fs::remove_dir_all(&d);
}

// ---- item 4: checks before the run; other outputs survive ---------------

#[test]
fn item4_paths_are_checked_before_the_run() {
    let d = scratch("before");
    std::fs::write(d.join("file"), b"x").unwrap();
    let below = s(&d.join("file/sub"));
    // `LONG` would run for hours: each of these must be refused first.
    refused(&run_in(&d, &long(&["--csv", &below])), "--csv");
    refused(&run_in(&d, &long(&["--csv", &s(&d.join("file"))])), "--csv");
    let o = validate_in(&d, &["bench", "hydro", "--out-dir", &s(&d.join("file"))]);
    refused(&o, "--out-dir");
    assert!(o.stdout.is_empty(), "no benchmark ran");
    // The plot folder is part of the plan: a file in its place is refused
    // before the suite runs.
    std::fs::write(d.join("r_plots"), b"x").unwrap();
    let o = validate_in(
        &d,
        &[
            "report",
            "--scene",
            "hydro_annular_fig1",
            "--out",
            &s(&d.join("r.md")),
        ],
    );
    refused(&o, "r_plots");
    // A legal 255-byte name is written (its temporary name is shortened);
    // a 256-byte one is refused before the run.
    let ok = "a".repeat(250) + ".json";
    assert_eq!(ok.len(), 255);
    let o = run_in(&d, &tiny(&["--json", &s(&d.join(&ok))]));
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert!(d.join(&ok).is_file());
    let bad = "b".repeat(251) + ".json";
    refused(&run_in(&d, &long(&["--json", &s(&d.join(&bad))])), "--json");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item4_a_failed_output_does_not_cost_the_others() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let d = scratch("full");
    let j = d.join("j.json");
    let o = run_in(
        &d,
        &tiny(&[
            "--observe",
            "energy,snapshots",
            "--snapshots",
            "/dev/full",
            "--json",
            &s(&j),
        ]),
    );
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    assert!(err(&o).contains("/dev/full"), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    assert!(v["collisions"].as_u64().unwrap() > 0, "the JSON is written");
    // bless: a report that cannot be written does not cost the goldens.
    let g = d.join("g");
    let o = validate_in(
        &d,
        &[
            "-q",
            "bless",
            "hydro_annular_fig1",
            "--golden-dir",
            &s(&g),
            "--report",
            "/dev/full",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    assert!(
        std::fs::read_dir(&g).unwrap().count() > 0,
        "golden data written"
    );
    assert!(!Path::new("/dev/full_plots").exists());
    let _ = std::fs::remove_dir_all(&d);
}

// ---- item 2: bounds --------------------------------------------------------

const SPEC: &str = r#"
name = "b"
mu = 0.9
r_int = 5.0
warmup_cpp = 10.0
cpp = 40.0
sample_every_cpp = 5.0
observables = ["p1"]
seeds = [1, 2]
[axes]
omega = [2.0, 3.0]
n = [20, 30]
"#;

#[test]
fn item2_shard_point_and_thread_counts_are_bounded() {
    let d = scratch("bounds");
    std::fs::write(d.join("s.toml"), SPEC).unwrap();
    for shard in ["0/4000000000", "0/300000000", "0/18446744073709551615"] {
        let o = validate_in(&d, &["sweep", "s.toml", "--list", "--shard", shard]);
        refused(&o, "--shard");
    }
    // The bound itself is fine (shards beyond the points are empty).
    let o = validate_in(
        &d,
        &["sweep", "s.toml", "--list", "--shard", "99999/100000"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    for t in ["100000", "0"] {
        let o = validate_in(&d, &["sweep", "s.toml", "--threads", t, "--out", "o"]);
        refused(&o, "--threads");
    }
    // 10⁴ Ω × 10⁴ N × 10⁴ seeds: refused from the lengths, nothing built.
    let list = |n: usize, f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>().join(", ");
    let big = format!(
        "name = \"huge\"\nmu = 0.9\nr_int = 5.0\nwarmup_cpp = 1.0\ncpp = 2.0\nsample_every_cpp = 1.0\nobservables = [\"p1\"]\nseeds = [{}]\n[axes]\nomega = [{}]\nn = [{}]\n",
        list(10_000, &|i| (i + 1).to_string()),
        list(10_000, &|i| format!("{}", 1.5 + i as f64 * 1e-4)),
        list(10_000, &|i| (i + 2).to_string()),
    );
    std::fs::write(d.join("big.toml"), big).unwrap();
    for extra in [&["--list"][..], &["--point", "0"][..]] {
        let mut a = vec!["sweep", "big.toml"];
        a.extend_from_slice(extra);
        let o = validate_in(&d, &a);
        assert_eq!(o.status.code(), Some(2), "{}", err(&o));
        assert!(err(&o).contains("at most 100000 points"), "{}", err(&o));
        assert!(err(&o).len() < 400, "a short message: {}", err(&o));
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A 2-D branch on a 2048 × 2048 grid: beyond the memory bound.
const HUGE_2D_GRID: [&str; 14] = [
    "hydro",
    "branch",
    "--omega",
    "4",
    "--lambda",
    "81.09",
    "--border",
    "high",
    "--nr",
    "2048",
    "--ntheta",
    "2048",
    "--max-steps",
    "1",
];

#[test]
fn item2_grid_sizes_are_bounded_by_memory() {
    let d = scratch("grid");
    let o = validate_in(&d, &HUGE_2D_GRID);
    refused(&o, "--nr/--ntheta");
    assert!(!err(&o).contains("OutOfMemory"), "{}", err(&o));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item2_balance_is_the_linear_scan_for_any_shard_count() {
    // The reference: the linear-scan LPT of 41f42d8.
    fn linear(costs: &[f64], count: usize) -> Vec<usize> {
        let count = count.max(1);
        let mut order: Vec<usize> = (0..costs.len()).collect();
        order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
        let mut load = vec![0.0_f64; count];
        let mut out = vec![0usize; costs.len()];
        for i in order {
            let mut best = 0;
            for s in 1..count {
                if load[s] < load[best] {
                    best = s;
                }
            }
            load[best] += costs[i];
            out[i] = best;
        }
        out
    }
    let mut x = 12345u64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    for case in 0..200 {
        let n = (next() % 60) as usize;
        // Many ties (small integer costs) and some large spreads.
        let costs: Vec<f64> = (0..n)
            .map(|_| {
                if case % 2 == 0 {
                    (next() % 5) as f64
                } else {
                    (next() % 1000) as f64 * 37.5
                }
            })
            .collect();
        let count = 1 + (next() % 80) as usize;
        assert_eq!(
            granular_annulus::sweep::balance(&costs, count),
            linear(&costs, count),
            "costs {costs:?}, {count} shards"
        );
    }
    // And a huge count costs nothing.
    assert_eq!(
        granular_annulus::sweep::balance(&[3.0, 1.0], usize::MAX),
        vec![0, 1]
    );
}

// ---- item 8: messages ------------------------------------------------------

#[test]
fn item8_messages_name_the_right_flag_and_stay_short() {
    let d = scratch("msg");
    let o = validate_in(&d, &["md", "compare-hydro", "--mu", "1", "--n", "100"]);
    refused(&o, "--mu");
    assert!(!err(&o).contains("--lambda"), "{}", err(&o));
    for n in ["0", "1"] {
        let o = validate_in(&d, &["md", "run", "--n", n]);
        refused(&o, "2 ≤ N");
    }
    let o = validate_in(&d, &["md", "run", "--n", "10", "--cpp", "1e-300"]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).len() < 300, "no 300-digit number: {}", err(&o));
    // A resume with part of a configuration says what is missing, not
    // "--n/--f/--nu = 0 given".
    let c = s(&d.join("c.json"));
    let o = run_in(
        &d,
        &tiny(&["--checkpoint", &c, "--json", &s(&d.join("a.json"))]),
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let o = validate_in(&d, &["md", "run", "--resume", &c, "--omega", "4"]);
    refused(&o, "--resume");
    assert!(!err(&o).contains("= 0 given"), "{}", err(&o));
    assert!(err(&o).contains("--omega alone"), "{}", err(&o));
    // A checkpoint of another format is named as such.
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&c).unwrap()).unwrap();
    v["engine"]["format"] = serde_json::json!(1);
    v["engine"].as_object_mut().unwrap().remove("state");
    std::fs::write(d.join("old.json"), v.to_string()).unwrap();
    let o = validate_in(&d, &["md", "run", "--resume", &s(&d.join("old.json"))]);
    refused(&o, "--resume");
    assert!(
        err(&o).contains("format 1") && err(&o).contains("format 2"),
        "{}",
        err(&o)
    );
    // No temporary file for a device: TMPDIR does not matter.
    let o = Command::new(BIN)
        .current_dir(&d)
        .env("TMPDIR", "/nonexistent")
        .args(tiny(&[
            "--observe",
            "energy,snapshots",
            "--snapshots",
            "/dev/null",
            "--json",
            "/dev/null",
        ]))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    // A fixed-time interval far below the collision time: a finite estimate.
    let o = validate_in(
        &d,
        &[
            "md",
            "run",
            "-q",
            "--n",
            "20",
            "--sample-every-time",
            "1e-6",
            "--cpp",
            "100",
        ],
    );
    refused(&o, "--sample-every-time");
    assert!(!err(&o).contains("inf"), "{}", err(&o));
    // A duplicate in a long list: the value, not the list.
    let seeds: Vec<String> = (0..5000)
        .map(|i| i.to_string())
        .chain(["7".into()])
        .collect();
    let spec = SPEC.replace("seeds = [1, 2]", &format!("seeds = [{}]", seeds.join(", ")));
    std::fs::write(d.join("dup.toml"), spec).unwrap();
    let o = validate_in(&d, &["sweep", "dup.toml", "--list"]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).len() < 300 && err(&o).contains("7 (repeated"),
        "{}",
        err(&o)
    );
    // compare-hydro --help lists no flag it always refuses (--mu-wall is
    // taken since the hydrostatics has the inelastic wall, issue 22).
    let o = validate_in(&d, &["md", "compare-hydro", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        help.contains("[default: 10]") && help.contains("--mu-wall <"),
        "{help}"
    );
    for f in ["--box", "--observe", "--snapshots", "--checkpoint"] {
        assert!(!help.contains(&format!("{f} ")), "{f} in {help}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

// ---- item 9: minor -----------------------------------------------------------

#[test]
fn item9_box_refuses_annulus_flags_and_merge_names_its_inputs() {
    let d = scratch("minor");
    for f in [
        &["--omega", "3"][..],
        &["--r-int", "10"][..],
        &["--t-wall", "2"][..],
    ] {
        let mut a = vec!["md", "run", "--box", "--n", "100", "--nu", "0.3"];
        a.extend_from_slice(f);
        let o = validate_in(&d, &a);
        refused(&o, "--box");
        assert!(err(&o).contains(f[0]), "{}", err(&o));
    }
    let o = validate_in(&d, &["merge", "nowhere", "--out", "m.jsonl"]);
    refused(&o, "nowhere");
    // A corrupt point file is reported as corrupt, not missing.
    std::fs::write(d.join("s.toml"), SPEC).unwrap();
    let o = validate_in(
        &d,
        &["-q", "sweep", "s.toml", "--out", "sw", "--threads", "2"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    std::fs::write(d.join("sw/points/p000001.json"), b"{ not json").unwrap();
    let o = validate_in(&d, &["merge", "sw", "--out", "m.jsonl"]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains("p000001.json") && err(&o).contains("not a point record"),
        "{}",
        err(&o)
    );
    // The result's bytes do not depend on -q.
    let q = run_in(&d, &tiny(&["--json", "q.json"]));
    let mut loud = tiny(&["--json", "l.json"]);
    loud.retain(|x| x != "-q");
    let l = run_in(&d, &loud);
    assert_eq!(q.status.code(), Some(0));
    assert_eq!(l.status.code(), Some(0));
    let strip = |p: &str| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join(p)).unwrap()).unwrap();
        for k in ["seconds", "collisions_per_second"] {
            v.as_object_mut().unwrap().remove(k);
        }
        v
    };
    assert_eq!(strip("q.json"), strip("l.json"));
    assert!(
        !std::fs::read_to_string(d.join("q.json"))
            .unwrap()
            .contains("progress")
    );
    // scenes --suite full prints the full suite's cost.
    let o = validate_in(&d, &["scenes", "--suite", "full"]);
    let last = String::from_utf8_lossy(&o.stdout)
        .trim()
        .lines()
        .last()
        .unwrap()
        .to_string();
    assert!(last.contains("full") && !last.contains("quick"), "{last}");
    let _ = std::fs::remove_dir_all(&d);
}

// ---- item 6: trajectories on SIGTERM and resume -------------------------------

/// Whole frames of an extended-XYZ file of `n` disks: the frame count,
/// or a panic naming the first incomplete one.
fn whole_frames(text: &str, n: usize) -> usize {
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        text.is_empty() || text.ends_with('\n'),
        "ends with a full line"
    );
    assert_eq!(
        lines.len() % (n + 2),
        0,
        "{} lines: not whole frames of {n}",
        lines.len()
    );
    for (k, f) in lines.chunks(n + 2).enumerate() {
        assert_eq!(f[0], n.to_string(), "frame {k} header");
        assert!(f[1].starts_with("Lattice="), "frame {k} comment line");
        for l in &f[2..] {
            assert_eq!(l.split_whitespace().count(), 13, "frame {k}: {l}");
        }
    }
    lines.len() / (n + 2)
}

#[test]
fn item6_resume_appends_snapshot_frames() {
    let d = scratch("append");
    let base = ["--observe", "energy,snapshots", "--snapshot-every", "3"];
    let mut full = tiny(&base);
    full.extend(["--snapshots", "full.xyz", "--json", "full.json"].map(String::from));
    full.iter_mut().for_each(|x| {
        if x == "20" {
            *x = "40".into();
        }
    });
    let o = run_in(&d, &full);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let mut part = tiny(&base);
    part.extend(
        [
            "--snapshots",
            "k.xyz",
            "--checkpoint",
            "c.json",
            "--json",
            "a.json",
        ]
        .map(String::from),
    );
    let o = run_in(&d, &part);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let first = whole_frames(&std::fs::read_to_string(d.join("k.xyz")).unwrap(), 40);
    assert!(first > 0);
    let o = validate_in(
        &d,
        &[
            "md",
            "run",
            "-q",
            "--resume",
            "c.json",
            "--cpp",
            "40",
            "--snapshots",
            "k.xyz",
            "--json",
            "b.json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let k = std::fs::read_to_string(d.join("k.xyz")).unwrap();
    assert!(whole_frames(&k, 40) > first, "frames appended");
    assert_eq!(
        k,
        std::fs::read_to_string(d.join("full.xyz")).unwrap(),
        "the uninterrupted run's file"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item6_sigterm_leaves_whole_frames_and_the_last_checkpoint() {
    let d = scratch("sigterm");
    let run = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = [
            "md",
            "run",
            "-q",
            "--r-int",
            "4",
            "--omega",
            "2.5",
            "--n",
            "40",
            "--seed",
            "5",
            "--warmup-cpp",
            "5",
            "--cpp",
            "100000",
            "--sample-every-cpp",
            "2",
            "--observe",
            "energy,snapshots",
            "--snapshot-every",
            "2000",
        ]
        .map(String::from)
        .to_vec();
        a.extend(extra.iter().map(|x| x.to_string()));
        a
    };
    let mut child = Command::new(BIN)
        .current_dir(&d)
        .args(run(&[
            "--snapshots",
            "k.xyz",
            "--checkpoint",
            "c.json",
            "--checkpoint-every",
            "10000",
            "--json",
            "a.json",
        ]))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait (hang guard only, not a timing assertion) for a checkpoint and
    // a few frames, then stop the run as a batch system would.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let mut finished = false;
    loop {
        if d.join("c.json").exists()
            && std::fs::metadata(d.join("k.xyz")).is_ok_and(|m| m.len() > 0)
        {
            break;
        }
        if child.try_wait().unwrap().is_some() {
            finished = true;
            break;
        }
        assert!(
            std::time::Instant::now() < deadline,
            "no checkpoint written"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    if !finished {
        let _ = Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status();
    }
    let status = child.wait().unwrap();
    {
        use std::os::unix::process::ExitStatusExt;
        assert!(
            status.signal() == Some(15) || status.success(),
            "{status:?}"
        );
    }
    // Only complete outputs: whole frames, no temporary file.
    whole_frames(&std::fs::read_to_string(d.join("k.xyz")).unwrap(), 40);
    let leftovers: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // The checkpoint is a complete one: resuming it into the same snapshot
    // file gives the uninterrupted run's file and result.
    let o = validate_in(
        &d,
        &[
            "md",
            "run",
            "-q",
            "--resume",
            "c.json",
            "--snapshots",
            "k.xyz",
            "--json",
            "b.json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let o = run_in(&d, &run(&["--snapshots", "u.xyz", "--json", "u.json"]));
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let (k, u) = (
        std::fs::read(d.join("k.xyz")).unwrap(),
        std::fs::read(d.join("u.xyz")).unwrap(),
    );
    assert!(
        k == u,
        "resumed snapshot file ({} bytes) = uninterrupted ({} bytes)",
        k.len(),
        u.len()
    );
    let obs = |p: &str| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join(p)).unwrap()).unwrap();
        (v["events"].clone(), v["observables"]["energy"].clone())
    };
    assert_eq!(obs("b.json"), obs("u.json"));
    let _ = std::fs::remove_dir_all(&d);
}

// ---- item 7: extreme wall-event rates -------------------------------------------

#[test]
fn item7_a_near_degenerate_annulus_gets_an_estimate_and_a_warning() {
    use clap::Parser;
    use granular_annulus::cli::{Cli, Command as C, md};
    let settings = |args: &[&str]| {
        let mut v = vec!["validate", "md", "run", "--sample-every-cpp", "1"];
        v.extend_from_slice(args);
        let C::Md(m) = Cli::try_parse_from(v).unwrap().command else {
            unreachable!()
        };
        let md::MdCommand::Run(r) = m.command else {
            unreachable!()
        };
        md::settings(&r).unwrap()
    };
    // The reproducer of the issue: 1e-4 d of radial room.
    let (cfg, plan) = settings(&[
        "--omega",
        "1.10001",
        "--r-int",
        "10",
        "--n",
        "10",
        "--warmup-cpp",
        "1",
        "--cpp",
        "2",
    ]);
    let e = md::estimate_events(&cfg, &plan).expect("a narrow annulus is probed");
    assert!(e.events_per_collision > 1e4, "{e:?}");
    assert!(e.events > 1e5 && e.seconds.is_finite(), "{e:?}");
    // An almost sticking wall is probed too; an ordinary annulus is not.
    let (cfg, plan) = settings(&[
        "--n",
        "100",
        "--mu-wall",
        "1e-300",
        "--warmup-cpp",
        "1",
        "--cpp",
        "2",
    ]);
    assert!(md::estimate_events(&cfg, &plan).is_some());
    let (cfg, plan) = settings(&["--n", "100", "--cpp", "2"]);
    assert!(md::estimate_events(&cfg, &plan).is_none());
    // The CLI warns before the run (the default length: hours); the test
    // stops it once the warning is read.
    let mut child = Command::new(BIN)
        .args([
            "md", "run", "-q", "--omega", "1.10001", "--r-int", "10", "--n", "10",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(child.stderr.take().unwrap()),
        &mut line,
    )
    .unwrap();
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        line.starts_with("warning:") && line.contains("events per disk–disk collision"),
        "{line}"
    );
}

// ---- item 8: the Ω range said is the Ω range taken --------------------------

/// The least Ω a refusal of `md run --r-int 10 --omega OMEGA` states.
fn stated_omega_min(omega: &str) -> f64 {
    let o = validate_in(
        Path::new("."),
        &["md", "run", "--r-int", "10", "--omega", omega, "--n", "10"],
    );
    refused(&o, "--omega");
    let e = err(&o);
    let at = e
        .find("Ω ≥ ")
        .unwrap_or_else(|| panic!("states a least Ω: {e}"))
        + "Ω ≥ ".len();
    let num: String = e[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | '-'))
        .collect();
    num.parse()
        .unwrap_or_else(|_| panic!("a number after Ω ≥: {e}"))
}

#[test]
fn item8_the_stated_omega_range_is_the_one_accepted() {
    // Every refusal states the same least Ω: Ω ≤ 1 as well as a gap too
    // narrow for a disk.
    let lo = stated_omega_min("1.05");
    assert!(lo > 1.1 && lo < 1.1001, "Ω_min at R_int = 10: {lo}");
    assert_eq!(stated_omega_min("1"), lo);
    // Ω = 1.1 exactly (a gap of one diameter, no room for a centre) is
    // below it, so refused with the range, not by the placement later.
    assert_eq!(stated_omega_min("1.1"), lo);
    // At the stated bound the disks are placed and the run starts: the
    // first line is the slow-geometry warning (after a probe run of the
    // real start), not an error. The test stops the run there.
    let mut child = Command::new(BIN)
        .args([
            "md",
            "run",
            "-q",
            "--r-int",
            "10",
            "--omega",
            &lo.to_string(),
            "--n",
            "10",
            "--json",
            "/dev/null",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(child.stderr.take().unwrap()),
        &mut line,
    )
    .unwrap();
    let _ = child.kill();
    let _ = child.wait();
    assert!(line.starts_with("warning:"), "Ω = {lo}: {line}");
}

// ---- item 8: a 2-D grid beyond memory; tolerances as typed ------------------

#[test]
fn item8_a_huge_2d_grid_is_refused_with_its_range_and_no_rtol_0() {
    let d = scratch("grid8");
    let o = validate_in(&d, &HUGE_2D_GRID);
    refused(&o, "--nr/--ntheta");
    let e = err(&o);
    assert!(
        e.contains("4 ≤ nr, ntheta ≤ 2048") && e.contains("nr × ntheta ≤ 262144"),
        "the whole range: {e}"
    );
    assert!(!e.contains("0e0") && !e.contains("OutOfMemory"), "{e}");
    // A convergence failure prints its tolerance as one would type it.
    let m = granular_annulus::hydro::HydroError::NoConvergence {
        what: "x".into(),
        rtol: 1.0000000000000001e-11,
        reason: "r".into(),
    }
    .to_string();
    assert!(m.contains("to rtol 1e-11:"), "{m}");
    // And no failure without a tolerance claims one of 0 (a factorisation
    // or an eigen-solver that fails has no rtol).
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    for sub in ["hydro", "hydro2d"] {
        for e in walk(&root.join(sub)) {
            let text = std::fs::read_to_string(&e).unwrap();
            assert!(!text.contains("rtol: 0.0,"), "{}", e.display());
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out
}

// ---- items 1, 3, 4 for the hydro commands: the output-path plan -------------

const BRANCH: &[&str] = &[
    "hydro", "branch", "--omega", "4", "--lambda", "81.09", "--border", "high",
];

fn with(base: &[&str], extra: &[&str]) -> Vec<String> {
    base.iter().chain(extra).map(|x| x.to_string()).collect()
}

/// Refused before any work: exit 2 naming `flag`, nothing on stdout.
fn refused_first(o: &Output, flag: &str) {
    refused(o, flag);
    assert!(
        o.stdout.is_empty(),
        "no result printed: {}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn item3_hydro_outputs_on_the_result_stream_are_refused_before_the_work() {
    let d = scratch("hydro-collide");
    let annular = [
        "hydro", "annular", "--omega", "2", "--lambda", "81", "--f", "0.05",
    ];
    // The result goes to standard output (a pipe here): a file output on
    // the same stream, by `-` or through /dev/stdout, would be mixed in.
    for out in ["-", "/dev/stdout"] {
        refused_first(
            &run_in(&d, &with(&annular, &["--profile-csv", out])),
            "--profile-csv",
        );
        refused_first(&run_in(&d, &with(BRANCH, &["--csv", out])), "--csv");
        refused_first(
            &validate_in(&d, &["hydro", "work-precision", "--csv", out]),
            "--csv",
        );
    }
    // A CSV that is the only output may go to standard output.
    let o = validate_in(
        &d,
        &[
            "hydro", "curves", "--omega", "2", "--lambda", "81", "--points", "3", "--csv", "-",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.starts_with("z_omega [1],f [1],pressure [n_c T_0],k [1]\n"),
        "{out}"
    );
    assert_eq!(out.lines().count(), 4, "the CSV alone on stdout: {out}");
    // bench: its JSON files are part of the plan, checked before it runs.
    std::fs::create_dir_all(d.join("b/bench-hydro.json")).unwrap();
    refused_first(
        &validate_in(&d, &["bench", "hydro", "--out-dir", &s(&d.join("b"))]),
        "--out-dir",
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item1_hydro_outputs_below_dev_are_refused_before_the_work() {
    let d = scratch("hydro-dev");
    let name = format!("/dev/ga-issue25-hydro-{}", std::process::id());
    let csv = format!("{name}.csv");
    let cases = [
        with(BRANCH, &["--csv", &csv]),
        with(
            &["hydro", "curves", "--omega", "2", "--lambda", "81"],
            &["--csv", &csv],
        ),
        with(
            &["hydro", "dispersion", "--omega", "3", "--lambda", "81.09"],
            &["--f", "0.1", "--csv", &csv],
        ),
        with(
            &["hydro", "annular", "--omega", "2", "--lambda", "81"],
            &["--f", "0.05", "--profile-csv", &csv],
        ),
        with(&["bench", "hydro"], &["--out-dir", &name]),
    ];
    for args in &cases {
        let o = run_in(&d, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", err(&o));
        assert!(o.stdout.is_empty(), "{args:?}: nothing computed");
    }
    assert!(!Path::new(&csv).exists() && !Path::new(&name).exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item4_a_failed_hydro_write_does_not_cost_the_result() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let d = scratch("hydro-full");
    let o = validate_in(
        &d,
        &[
            "hydro",
            "annular",
            "--omega",
            "2",
            "--lambda",
            "81",
            "--f",
            "0.05",
            "--profile-csv",
            "/dev/full",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    assert!(err(&o).contains("/dev/full"), "{}", err(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("annular state"),
        "the result is still printed"
    );
    let o = run_in(
        &d,
        &with(
            BRANCH,
            &["--max-steps", "3", "--csv", "/dev/full", "--json"],
        ),
    );
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("the JSON is printed");
    assert!(v["bifurcation_f"].as_f64().is_some(), "{v}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn item8_hydro_failures_carry_no_300_digit_numbers() {
    let o = validate_in(
        Path::new("."),
        &[
            "hydro", "annular", "--omega", "1e300", "--lambda", "81", "--f", "0.05",
        ],
    );
    let e = err(&o);
    assert_ne!(o.status.code(), Some(0), "{e}");
    assert!(e.len() < 300 && !e.contains("000000000000"), "{e}");
    assert!(!e.contains("1.0000000000000001e-11"), "rtol as typed: {e}");
}
