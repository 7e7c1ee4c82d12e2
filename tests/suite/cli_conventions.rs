//! The command line's conventions: `--version` on every subcommand, shell
//! completions, global flags last in help, scene descriptions in physics
//! words, progress lines in a batch log, byte-stable `validate figures`.
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_validate");

fn validate(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("validate runs")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ga-conventions-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn every_subcommand_prints_the_version() {
    let version = env!("CARGO_PKG_VERSION");
    for args in [
        &["--version"][..],
        &["md", "--version"],
        &["md", "run", "--version"],
        &["md", "compare-hydro", "--version"],
        &["hydro", "--version"],
        &["report", "--version"],
        &["bless", "--version"],
        &["sweep", "--version"],
        &["figures", "--version"],
        &["completions", "--version"],
    ] {
        let o = validate(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
        let out = text(&o.stdout);
        assert!(out.contains(version), "{args:?}: {out}");
        assert!(!text(&o.stderr).contains("--verbose"), "{args:?}");
    }
}

#[test]
fn completions_name_the_subcommands_in_each_shell() {
    for shell in ["bash", "zsh", "fish"] {
        let o = validate(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{shell}: {}", text(&o.stderr));
        let script = text(&o.stdout);
        assert!(script.len() > 1000, "{shell}: {} bytes", script.len());
        for word in ["validate", "compare-hydro", "figures", "omega"] {
            assert!(script.contains(word), "{shell} script lacks {word}");
        }
    }
    // The bash script parses (bash is on every machine this runs on).
    let d = scratch("completions");
    let f = d.join("validate.bash");
    std::fs::write(&f, validate(&["completions", "bash"]).stdout).unwrap();
    if let Ok(s) = Command::new("bash").arg("-n").arg(&f).status() {
        assert!(s.success(), "bash -n refuses the script");
    }
    let _ = std::fs::remove_dir_all(&d);
    let o = validate(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
}

/// The global flags come last, under their own heading, in every help.
#[test]
fn global_flags_are_listed_last_in_help() {
    for args in [
        &["--help"][..],
        &["md", "run", "--help"],
        &["report", "--help"],
    ] {
        let o = validate(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        let help = text(&o.stdout);
        let heading = help
            .find("Global options:")
            .unwrap_or_else(|| panic!("{args:?}: no heading:\n{help}"));
        let own = help.find("Options:").expect("an Options section");
        assert!(own < heading, "{args:?}: own options after the global ones");
        let tail = &help[heading..];
        assert!(
            tail.contains("--quiet") && tail.contains("--verbose"),
            "{tail}"
        );
        let flags_after = tail
            .lines()
            .filter(|l| l.trim_start().starts_with('-'))
            .count();
        assert_eq!(
            flags_after, 2,
            "{args:?}: only -q and -v after the heading:\n{tail}"
        );
        assert!(!help[..heading].contains("--quiet"), "{args:?}");
    }
}

/// `issue 16`, `Issue 6`, `issue16` … (the test regex /issue\s*\d/i).
fn names_an_issue(s: &str) -> bool {
    let l = s.to_lowercase();
    l.match_indices("issue").any(|(i, w)| {
        l[i + w.len()..]
            .trim_start()
            .starts_with(|c: char| c.is_ascii_digit())
    })
}

#[test]
fn scene_descriptions_say_physics_not_issue_numbers() {
    assert!(names_an_issue("Issue 16: growth"));
    assert!(names_an_issue("the binodal (issue6)"));
    assert!(!names_an_issue("an issue of taste, 6 cases"));
    let bad: Vec<String> = granular_annulus::scenes::registry()
        .iter()
        .filter(|s| names_an_issue(s.description()))
        .map(|s| format!("{}: {}", s.name(), s.description()))
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// A run of ~0.3 M collisions (≥ 65 536 events, where the engine first
/// looks at its progress).
const SMALL_RUN: &[&str] = &[
    "md",
    "run",
    "--r-int",
    "8",
    "--omega",
    "2",
    "--n",
    "150",
    "--mu",
    "0.9",
    "--seed",
    "3",
    "--warmup-cpp",
    "100",
    "--cpp",
    "2000",
    "--observe",
    "energy,spectrum",
];

/// `validate ARGS` with stderr into a file (not a terminal); its stderr.
fn run_logged(args: &[&str], log: &Path) -> String {
    let o = Command::new(BIN)
        .args(args)
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(log).unwrap())
        .status()
        .unwrap();
    let err = std::fs::read_to_string(log).unwrap();
    assert_eq!(o.code(), Some(0), "{args:?}: {err}");
    err
}

fn progress_lines(log: &str) -> Vec<&str> {
    log.lines()
        .filter(|l| l.starts_with("md progress: "))
        .collect()
}

/// The result without its run times (`seconds`, `collisions_per_second`).
fn physics_of(json: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    let m = v.as_object_mut().unwrap();
    m.remove("seconds");
    m.remove("collisions_per_second");
    v
}

#[test]
fn a_logged_run_writes_progress_lines_and_q_silences_them() {
    let d = scratch("progress");
    let (j1, j2) = (d.join("a.json"), d.join("b.json"));
    let mut args = SMALL_RUN.to_vec();
    args.extend(["--json", j1.to_str().unwrap()]);
    let log = run_logged(&args, &d.join("a.log"));
    let lines = progress_lines(&log);
    assert!(!lines.is_empty(), "no progress line in:\n{log}");
    let l = lines[0];
    for part in ["/", " coll (", " %), ", " coll/s, ETA "] {
        assert!(l.contains(part), "{l}");
    }
    assert!(l.contains("warm-up") || l.contains("measuring"), "{l}");
    let mut quiet = SMALL_RUN.to_vec();
    quiet.extend(["--json", j2.to_str().unwrap(), "-q"]);
    let log = run_logged(&quiet, &d.join("b.log"));
    assert!(progress_lines(&log).is_empty(), "-q:\n{log}");
    // The result does not depend on -q (nor on progress being shown).
    assert_eq!(physics_of(&j1), physics_of(&j2));
    let _ = std::fs::remove_dir_all(&d);
}

/// The issue's "done means": a long `md run 2>log` shows progress in the
/// log while it runs (the run is stopped once a line is seen).
#[test]
fn a_long_run_shows_progress_in_its_log_while_it_runs() {
    let d = scratch("long");
    let log = d.join("run.log");
    let mut args = SMALL_RUN.to_vec();
    args[15] = "100000"; // --cpp: 1.5e7 collisions, seconds to minutes
    let mut child = Command::new(BIN)
        .args(&args)
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let seen = loop {
        let text = std::fs::read_to_string(&log).unwrap_or_default();
        if !progress_lines(&text).is_empty() {
            break Some(text);
        }
        if child.try_wait().unwrap().is_some() || t0.elapsed() > Duration::from_secs(300) {
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let running = child.try_wait().unwrap().is_none();
    let _ = child.kill();
    let _ = child.wait();
    let text = seen.expect("a progress line before the run ended");
    assert!(running, "the run had ended:\n{text}");
    let _ = std::fs::remove_dir_all(&d);
}

/// Every file of `dir`, by name, with its bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn figures_are_byte_stable_and_hold_no_run_time() {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("golden");
    let d = scratch("figures");
    let (a, b) = (d.join("a"), d.join("b"));
    for out in [&a, &b] {
        let o = validate(&[
            "figures",
            "--golden-dir",
            golden.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        assert!(text(&o.stderr).contains("compute time"), "timing on stderr");
    }
    let (fa, fb) = (files(&a), files(&b));
    assert!(fa.len() > 10, "{} files", fa.len());
    assert_eq!(fa.len(), fb.len());
    for ((na, ba), (nb, bb)) in fa.iter().zip(&fb) {
        assert_eq!(na, nb);
        assert!(ba == bb, "{na} differs between two runs");
    }
    let notes = std::fs::read_to_string(a.join("figures.txt")).unwrap();
    assert!(
        !notes.lines().any(|l| l.ends_with(" s")),
        "a run time in figures.txt:\n{notes}"
    );
    // The stored folder is what the command writes.
    assert_eq!(
        std::fs::read_to_string(golden.join("figures/figures.txt")).unwrap(),
        notes,
        "golden/figures/figures.txt is stale: regenerate it with `validate figures`"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// `validate figures` draws Fig. 8 from the full-suite goldens alone: every
/// MD point of the classification text and the dense-border scene, the
/// hydrostatic lines as the golden scalars give them, and the dilute MD
/// border at the midpoint of the refined bracket; Table I with every
/// case's stored value beside the paper's; the stored folder is what the
/// command writes.
#[test]
fn figures_draw_fig8_and_table_i_from_the_goldens() {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("golden");
    let d = scratch("figures-fig8");
    let o = validate(&[
        "figures",
        "--golden-dir",
        golden.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let json = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(golden.join(name)).unwrap()).unwrap()
    };
    let fig8 = json("paper_fig8_phase_diagram.json");
    let dense = json("paper_md_dense_border_full.json");
    let dilute = json("paper_md_dilute_border_full.json");
    let points = std::fs::read_to_string(d.join("fig8_points.csv")).unwrap();
    let n_class = fig8["texts"]["classification"]
        .as_str()
        .unwrap()
        .split(';')
        .filter(|e| !e.trim().is_empty())
        .count();
    let n_dense = dense["texts"].as_object().unwrap().len();
    assert_eq!(points.lines().count(), 1 + n_class + n_dense, "{points}");
    let lines = std::fs::read_to_string(d.join("fig8_lines.csv")).unwrap();
    let m3 = fig8["scalars"]["marginal_low_omega3"]["value"]
        .as_f64()
        .unwrap();
    assert!(
        lines.lines().any(|l| {
            let f: Vec<&str> = l.split(',').collect();
            f[0] == "marginal"
                && f[1].parse::<f64>().ok() == Some(3.0)
                && f[2].parse::<f64>().ok() == Some(m3)
        }),
        "{lines}"
    );
    let bracket = dilute["texts"]["dilute_border_omega4"].as_str().unwrap();
    let (a, b) = bracket
        .trim_matches(|c| c == '(' || c == ')')
        .split_once(',')
        .unwrap();
    let mid = 0.5 * (a.trim().parse::<f64>().unwrap() + b.trim().parse::<f64>().unwrap());
    let binodal = std::fs::read_to_string(d.join("fig8_binodal.csv")).unwrap();
    let low4: f64 = binodal
        .lines()
        .find(|l| l.split(',').next().and_then(|o| o.parse::<f64>().ok()) == Some(4.0))
        .and_then(|l| l.split(',').nth(1))
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(low4, mid, "{binodal}");
    assert!(
        std::fs::read_to_string(d.join("fig8.svg"))
            .unwrap()
            .contains("<svg")
    );
    let main = json("paper_md_main_full.json");
    let table = std::fs::read_to_string(d.join("table_i.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 4 * 3, "{table}");
    let b1 = main["scalars"]["table_i_b_k1"]["value"].as_f64().unwrap();
    let row = table
        .lines()
        .find(|l| {
            let f: Vec<&str> = l.split(',').collect();
            f[0] == "b" && f[1].parse::<f64>().ok() == Some(4.0) && f[2..4] == ["5267", "1"]
        })
        .unwrap();
    assert_eq!(
        row.split(',').nth(6).unwrap().parse::<f64>().unwrap(),
        b1,
        "{row}"
    );
    assert!(row.contains(",0.39,0.04,"), "the paper's (b) k = 1: {row}");
    for f in [
        "fig8_points.csv",
        "fig8_lines.csv",
        "fig8_binodal.csv",
        "table_i.csv",
        "fig8_points.csv.json",
        "fig8_lines.csv.json",
        "fig8_binodal.csv.json",
        "table_i.csv.json",
        "table_i.md",
        "INDEX.md",
    ] {
        assert_eq!(
            std::fs::read(golden.join("figures").join(f)).ok(),
            std::fs::read(d.join(f)).ok(),
            "golden/figures/{f} is stale: regenerate it with `validate figures`"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}
