//! `validate bench md --against BIN`: the MD engine against other builds
//! of `validate` (another commit), A/B in the same sitting (issue 27).
//!
//! Each case is one `md run` command line ([`AB_CASES`]: the dense boxes
//! N = 529 and 4096 and the large box N = 50 176 at ν = 0.45, and the
//! paper's five annulus states). For each case every binary — this one
//! first, then each `--against` in the order given — runs it as a child
//! process, and the round is repeated `--repetitions` times, so that the
//! builds alternate and a slow spell of a shared machine hits them alike.
//! A run's time is the CPU time of the whole child (user + system, from
//! `getrusage(RUSAGE_CHILDREN)`, in microseconds; until session 21 the
//! `cutime`/`cstime` fields of `/proc/self/stat`, whose unit USER_HZ =
//! 1/100 s was 2–3 % of the shortest runs; the wall clock where it fails,
//! flagged in the row); a build's time is
//! its fastest repetition. The ratio is the other build's time over this
//! one's, so > 1 means this build is faster. Every case stops at a fixed
//! number of collisions per particle, so both builds do the same number of
//! collisions of the same state; the row says whether they also follow the
//! same trajectory ([`AbPhysics`]: a build before ee392f0, which moved the
//! transcendental functions to libm, follows another trajectory of the
//! same state, and its speed-up is then per collision of that trajectory).
//!
//! Targets (issue 27), for each `--against` build: dense boxes ≥ 1.2×,
//! the N = 50 176 box ≥ 1.6×, each paper case ≥ 1.3×.
use crate::Error;
use crate::InvalidParameter;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// One A/B case: name, the `md run` arguments (split at spaces), the
/// issue-27 speed-up target over an older build.
pub type AbCase = (&'static str, &'static str, f64);

/// The A/B cases of issue 27, each about one second of this build's CPU
/// time on the developer machine (warm-up included: the children run the
/// whole command). Every flag exists in `md run` since issue 3, so older
/// builds run them unchanged.
pub const AB_CASES: [AbCase; 8] = [
    (
        "box N=529 nu=0.45",
        "--box --n 529 --nu 0.45 --mu 1 --warmup-cpp 0 --cpp 4000 --sample-every-cpp 4000",
        1.2,
    ),
    (
        "box N=4096 nu=0.45",
        "--box --n 4096 --nu 0.45 --mu 1 --warmup-cpp 0 --cpp 600 --sample-every-cpp 600",
        1.2,
    ),
    (
        "box N=50176 nu=0.45",
        "--box --n 50176 --nu 0.45 --mu 1 --warmup-cpp 0 --cpp 30 --sample-every-cpp 30",
        1.6,
    ),
    (
        "paper N=527 Omega=5",
        "--omega 5 --n 527 --warmup-cpp 300 --cpp 600",
        1.3,
    ),
    (
        "paper N=1250 Omega=6",
        "--omega 6 --n 1250 --warmup-cpp 300 --cpp 300",
        1.3,
    ),
    (
        "paper N=562 Omega=3",
        "--omega 3 --n 562 --warmup-cpp 300 --cpp 900",
        1.3,
    ),
    (
        "paper N=3000 Omega=5",
        "--omega 5 --n 3000 --warmup-cpp 300 --cpp 300",
        1.3,
    ),
    (
        "paper N=5267 Omega=4",
        "--omega 4 --n 5267 --warmup-cpp 300 --cpp 300",
        1.3,
    ),
];

/// Default number of alternated rounds per case.
pub const AB_REPETITIONS: usize = 3;

/// One case of the A/B benchmark: this build's time and each other
/// build's.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AbRow {
    /// Case name.
    pub case: String,
    /// The `md run` arguments.
    pub args: Vec<String>,
    /// Disk–disk collisions of the run (this build).
    pub collisions: u64,
    /// This build's fastest run, seconds.
    pub seconds: f64,
    /// This build's run times in round order, seconds.
    pub seconds_runs: Vec<f64>,
    /// One entry per `--against` build.
    pub against: Vec<AbOther>,
    /// True if every time is child CPU time (false: wall clock fallback).
    pub cpu_time: bool,
}

/// Another build on one case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AbOther {
    /// The binary, as given to `--against`.
    pub binary: String,
    /// Its fastest run, seconds.
    pub seconds: f64,
    /// Its run times in round order, seconds.
    pub seconds_runs: Vec<f64>,
    /// Its time over this build's (> 1: this build is faster).
    pub speedup: f64,
    /// The issue-27 target of the speed-up.
    pub target: f64,
    /// How its physics compares with this build's.
    pub physics: AbPhysics,
    /// Why the build could not run the case (then no time and no speed-up).
    pub error: Option<String>,
}

/// Children's CPU time so far (user + system of the waited-for children,
/// seconds), from `getrusage(RUSAGE_CHILDREN)` (POSIX; microseconds);
/// `None` where it fails or off Unix.
fn children_cpu_seconds() -> Option<f64> {
    #[cfg(unix)]
    {
        // SAFETY: getrusage only writes the struct it is given, which is
        // plain data (all-zero is a valid value).
        let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
        if unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut ru) } != 0 {
            return None;
        }
        let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
        Some(seconds(ru.ru_utime) + seconds(ru.ru_stime))
    }
    #[cfg(not(unix))]
    None
}

/// How another build's `md run` of a case compares with this build's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AbPhysics {
    /// Collisions, events, simulated time and observables all equal.
    Same,
    /// The same number of collisions, on another trajectory of the same
    /// state (events, time or observables differ, e.g. other libm calls):
    /// the speed-up compares equal work.
    OtherTrajectory,
    /// Another number of collisions (or no result): the times are not
    /// comparable, and the target is not judged.
    Differs,
}

impl AbPhysics {
    /// Compare two `md run` JSON results.
    fn of(other: &serde_json::Value, mine: &serde_json::Value) -> Self {
        let physics = |v: &serde_json::Value| {
            serde_json::json!([v["collisions"], v["events"], v["time"], v["observables"]])
        };
        if other["collisions"].is_null() || other["collisions"] != mine["collisions"] {
            Self::Differs
        } else if physics(other) == physics(mine) {
            Self::Same
        } else {
            Self::OtherTrajectory
        }
    }

    /// The table's word for it.
    fn label(self) -> &'static str {
        match self {
            Self::Same => "same",
            Self::OtherTrajectory => "traject.",
            Self::Differs => "DIFFERS",
        }
    }
}

/// Run `bin md run ARGS` (stderr captured and dropped: older builds have
/// no `-q`); the parsed JSON, the seconds and whether they are CPU time.
fn run_child(bin: &Path, args: &[&str]) -> Result<(serde_json::Value, f64, bool), Error> {
    let fail = |why: String| Error::Io {
        path: bin.display().to_string(),
        source: std::io::Error::other(why),
    };
    let c0 = children_cpu_seconds();
    let wall = std::time::Instant::now();
    let out = Command::new(bin)
        .args(["md", "run"])
        .args(args)
        .stdin(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| fail(format!("could not start it: {e}")))?;
    let wall = wall.elapsed().as_secs_f64();
    let (secs, cpu) = match (c0, children_cpu_seconds()) {
        (Some(a), Some(b)) => (b - a, true),
        _ => (wall, false),
    };
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        return Err(fail(format!(
            "`md run {}` failed ({}): {}",
            args.join(" "),
            out.status,
            err.trim()
        )));
    }
    let v: serde_json::Value = serde_json::from_slice(&out.stdout)
        .map_err(|e| fail(format!("`md run` printed no JSON result: {e}")))?;
    Ok((v, secs, cpu))
}

/// Check that every `--against` path is a `validate` binary that runs
/// (`BIN --version` succeeds and names it); bad input otherwise, before
/// anything is timed.
///
/// # Errors
/// [`InvalidParameter`] naming `--against`.
pub fn check_binaries(bins: &[PathBuf]) -> Result<(), Error> {
    for b in bins {
        let bad = |why: &str| {
            InvalidParameter::new(
                "--against",
                b.display(),
                format!("an executable `validate` binary, e.g. built at another commit ({why})"),
            )
        };
        let out = Command::new(b)
            .arg("--version")
            .stdin(Stdio::null())
            .output()
            .map_err(|e| bad(&format!("cannot run it: {e}")))?;
        let text = String::from_utf8_lossy(&out.stdout);
        if !out.status.success() || !text.starts_with("validate") {
            return Err(bad("`--version` does not answer `validate …`").into());
        }
    }
    Ok(())
}

/// `--repetitions` must be at least 1 (each build needs one timed round).
///
/// # Errors
/// [`InvalidParameter`] naming `--repetitions`.
pub fn check_repetitions(reps: usize) -> Result<(), InvalidParameter> {
    if reps == 0 {
        return Err(InvalidParameter::new("--repetitions", reps, "≥ 1"));
    }
    Ok(())
}

/// Run the A/B cases: this binary (`me`) and `others`, `reps` alternated
/// rounds each; progress on stderr.
///
/// # Errors
/// [`InvalidParameter`] for `reps` = 0; [`Error::Io`] if a child fails.
pub fn run_ab(
    me: &Path,
    others: &[PathBuf],
    reps: usize,
    progress: bool,
) -> Result<Vec<AbRow>, Error> {
    check_repetitions(reps)?;
    let bins: Vec<&Path> = std::iter::once(me)
        .chain(others.iter().map(PathBuf::as_path))
        .collect();
    let mut rows = Vec::new();
    for (name, args, target) in AB_CASES {
        let args: Vec<&str> = args.split_whitespace().collect();
        let mut times = vec![Vec::new(); bins.len()];
        let mut results = vec![serde_json::Value::Null; bins.len()];
        let mut errors: Vec<Option<String>> = vec![None; bins.len()];
        let mut cpu_time = true;
        for round in 1..=reps {
            if progress {
                eprintln!("bench md --against: {name}, round {round}/{reps}");
            }
            for (k, bin) in bins.iter().enumerate() {
                if errors[k].is_some() {
                    continue;
                }
                match run_child(bin, &args) {
                    Ok((v, secs, cpu)) => {
                        cpu_time &= cpu;
                        times[k].push(secs);
                        results[k] = v;
                    }
                    // this build must run every case; another build that
                    // cannot (an option it lacks) loses that row only
                    Err(e) if k > 0 => errors[k] = Some(e.to_string()),
                    Err(e) => return Err(e),
                }
            }
        }
        let fastest = |t: &[f64]| t.iter().copied().fold(f64::INFINITY, f64::min);
        let mine = fastest(&times[0]);
        let against = others
            .iter()
            .enumerate()
            .map(|(k, b)| {
                let failed = errors[k + 1].is_some();
                let theirs = if failed { 0.0 } else { fastest(&times[k + 1]) };
                AbOther {
                    binary: b.display().to_string(),
                    seconds: theirs,
                    seconds_runs: times[k + 1].clone(),
                    speedup: theirs / mine,
                    target,
                    physics: AbPhysics::of(&results[k + 1], &results[0]),
                    error: errors[k + 1].clone(),
                }
            })
            .collect();
        rows.push(AbRow {
            case: name.to_string(),
            args: args.iter().map(|s| s.to_string()).collect(),
            collisions: results[0]["collisions"].as_u64().unwrap_or(0),
            seconds: mine,
            seconds_runs: times[0].clone(),
            against,
            cpu_time,
        });
    }
    Ok(rows)
}

/// The rows as a table: one line per case and other build.
pub fn table(rows: &[AbRow]) -> String {
    let mut out = format!(
        "{:<22} {:>10} {:>9} {:>9} {:>8} {:>7} {:>4} {:>8}  {}\n",
        "case", "coll", "this s", "other s", "speedup", "target", "met", "physics", "other build"
    );
    let mut legend = false;
    for r in rows {
        for o in &r.against {
            legend |= o.physics != AbPhysics::Same;
            if let Some(e) = &o.error {
                out += &format!(
                    "{:<22} {:>10} {:>9.3} {:>9} {:>8} {:>6.2}× {:>4} {:>8}  {}: {}\n",
                    r.case, r.collisions, r.seconds, "-", "-", o.target, "NO", "-", o.binary, e
                );
                continue;
            }
            let met = match o.physics {
                AbPhysics::Differs => "-",
                _ if o.speedup >= o.target => "yes",
                _ => "NO",
            };
            out += &format!(
                "{:<22} {:>10} {:>9.3} {:>9.3} {:>8.3} {:>6.2}× {:>4} {:>8}  {}{}\n",
                r.case,
                r.collisions,
                r.seconds,
                o.seconds,
                o.speedup,
                o.target,
                met,
                o.physics.label(),
                o.binary,
                if r.cpu_time { "" } else { " (wall clock)" }
            );
        }
    }
    if legend {
        out += "physics: same = equal collisions, events, time and observables; traject. = the same \
                collisions on another trajectory of the same state (e.g. a build before ee392f0's \
                libm change; the speed-up compares equal work); DIFFERS = another collision count, \
                times not comparable, target not judged\n";
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cases_parse_as_md_run_command_lines() {
        use clap::Parser;
        for (name, args, target) in AB_CASES {
            let mut line = vec!["validate", "md", "run"];
            line.extend(args.split_whitespace());
            assert!(
                crate::cli::Cli::try_parse_from(line).is_ok(),
                "{name}: {args:?}"
            );
            assert!(target > 1.0);
        }
    }

    #[test]
    fn children_cpu_time_is_read_and_never_decreases() {
        let a = children_cpu_seconds().expect("getrusage on Unix");
        let _ = Command::new("true").status();
        let b = children_cpu_seconds().expect("getrusage on Unix");
        assert!(a >= 0.0 && b >= a, "{a} then {b}");
        // a child that spins for a while is counted
        let _ = Command::new("sh")
            .args(["-c", "i=0; while [ $i -lt 200000 ]; do i=$((i+1)); done"])
            .status();
        let c = children_cpu_seconds().expect("getrusage on Unix");
        assert!(c > b, "{b} then {c}");
    }

    #[test]
    fn a_path_that_is_not_validate_is_bad_input() {
        let e = check_binaries(&[PathBuf::from("/nonexistent/validate")]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.render().contains("--against"), "{}", e.render());
        // a program that runs but is not validate
        let e = check_binaries(&[PathBuf::from("/bin/echo")]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn the_command_refuses_bad_against_before_any_benchmark() {
        use clap::Parser;
        let run = |line: &[&str]| {
            let cli = crate::cli::Cli::try_parse_from(line).expect("parses");
            crate::cli::run(cli).map_err(|e| (e.exit_code(), e.render()))
        };
        // each returns at once (nothing is timed): a wrong path, the hydro
        // bench (no MD runs to compare), no rounds
        let (code, msg) =
            run(&["validate", "bench", "md", "--against", "/nonexistent"]).unwrap_err();
        assert_eq!(code, 2, "{msg}");
        assert!(
            msg.contains("--against") && msg.contains("/nonexistent"),
            "{msg}"
        );
        let (code, msg) =
            run(&["validate", "bench", "hydro", "--against", "/bin/true"]).unwrap_err();
        assert_eq!(code, 2, "{msg}");
        assert!(msg.contains("bench md"), "{msg}");
        let (code, msg) = run(&["validate", "bench", "md", "--repetitions", "0"]).unwrap_err();
        assert_eq!(code, 2, "{msg}");
        assert!(msg.contains("--repetitions"), "{msg}");
    }

    #[test]
    fn physics_is_same_other_trajectory_or_different_work() {
        let run = |coll: u64, time: f64| {
            serde_json::json!({"collisions": coll, "events": 7, "time": time,
                "observables": {"energy": [1.0]}, "seconds": 0.5})
        };
        let mine = run(100, 3.0);
        assert_eq!(AbPhysics::of(&run(100, 3.0), &mine), AbPhysics::Same);
        assert_eq!(
            AbPhysics::of(&run(100, 3.1), &mine),
            AbPhysics::OtherTrajectory
        );
        assert_eq!(AbPhysics::of(&run(99, 3.0), &mine), AbPhysics::Differs);
        // a build that produced no result
        assert_eq!(
            AbPhysics::of(&serde_json::Value::Null, &mine),
            AbPhysics::Differs
        );
    }

    #[test]
    fn no_repetitions_is_bad_input() {
        let e = run_ab(Path::new("/bin/true"), &[], 0, false).unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn the_table_flags_unmet_targets_and_different_physics() {
        let row = AbRow {
            case: "box N=529 nu=0.45".into(),
            args: vec![],
            collisions: 10,
            seconds: 1.0,
            seconds_runs: vec![1.0],
            against: vec![AbOther {
                binary: "/old/validate".into(),
                seconds: 1.1,
                seconds_runs: vec![1.1],
                speedup: 1.1,
                target: 1.2,
                physics: AbPhysics::OtherTrajectory,
                error: None,
            }],
            cpu_time: true,
        };
        let t = table(std::slice::from_ref(&row));
        assert!(t.contains(" NO ") && t.contains("traject."), "{t}");
        assert!(t.contains("another trajectory"), "the legend: {t}");
        // another collision count: not comparable, the target not judged
        let mut other_work = row.clone();
        other_work.against[0].physics = AbPhysics::Differs;
        other_work.against[0].speedup = 2.0;
        let t = table(std::slice::from_ref(&other_work));
        assert!(t.contains("DIFFERS") && !t.contains(" yes "), "{t}");
        assert!(!crate::cli::md::ab_targets(&[other_work])[0].met);
        // all the same: no legend
        let mut same = row.clone();
        same.against[0].physics = AbPhysics::Same;
        assert!(!table(&[same]).contains("physics:"));
        let mut failed = row;
        failed.against[0].error = Some("unexpected argument".into());
        let t = table(&[failed]);
        assert!(
            t.contains("unexpected argument") && t.contains(" NO "),
            "{t}"
        );
    }
}
