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
const TINY: &[&str] = &[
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
/// command that reaches it has not refused its input first.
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
    }
    assert!(!Path::new("/dev/null_plots").exists());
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
