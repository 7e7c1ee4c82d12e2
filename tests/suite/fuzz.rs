//! CLI fuzz (issue 25): random argument vectors built from the real flag
//! grammar (clap's own description of `validate`: every subcommand, its
//! flags and positionals, their possible values), with hostile values
//! (0, −0, nan, inf, ±1e300, subnormals, huge integers, empty strings,
//! non-UTF-8 paths, devices, paths below files and in /dev, long names,
//! `-`). Each case runs the real binary in its own scratch folder (its
//! cwd, `TMPDIR`, `HOME` and `VALIDATE_GOLDEN_DIR`) with a small wall
//! budget; a case still running at its budget gets SIGTERM (it must then
//! end within [`GRACE`]).
//!
//! A case fails when it panics (or exits with any status but 0, 1, 2),
//! hangs past budget + grace, leaves a temporary (partial) file, or
//! writes outside its folder (checked: no new name in /dev, the repo's
//! golden/ unchanged; every path value is inside the case folder or an
//! existing device).
//!
//! `cargo test --release` runs [`DEFAULT_CASES`] cases (well under a
//! minute on 2 cores). The long run of VALIDATION.md:
//! `GA_FUZZ_CASES=100000 cargo test --release --test suite fuzz -- --nocapture`
//! (`GA_FUZZ_SEED` picks another case list; progress every 1000 cases).
use clap::CommandFactory;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_validate");
/// Cases of the default run.
const DEFAULT_CASES: usize = 2000;
/// Wall budget of one case.
const BUDGET: Duration = Duration::from_millis(400);
/// Time a case may take to end after SIGTERM.
const GRACE: Duration = Duration::from_secs(5);

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
}

/// One argument of a leaf command.
#[derive(Clone, Debug)]
struct Arg {
    /// `--long` or `-s`; `None` for a positional.
    flag: Option<String>,
    takes_value: bool,
    possible: Vec<String>,
    path_like: bool,
    scene: bool,
}

/// Every leaf command: its path of subcommand names and its arguments.
fn leaves(cmd: &clap::Command, path: Vec<String>, out: &mut Vec<(Vec<String>, Vec<Arg>)>) {
    let subs: Vec<&clap::Command> = cmd.get_subcommands().collect();
    if !subs.is_empty() {
        for s in subs {
            let mut p = path.clone();
            p.push(s.get_name().to_string());
            leaves(s, p, out);
        }
        return;
    }
    let mut args = Vec::new();
    for a in cmd.get_arguments() {
        let id = a.get_id().as_str().to_string();
        if id == "help" || id == "version" {
            continue;
        }
        let flag = a
            .get_long()
            .map(|l| format!("--{l}"))
            .or_else(|| a.get_short().map(|s| format!("-{s}")));
        let takes_value = a.get_num_args().is_some_and(|n| n.takes_values()) || (flag.is_none());
        let possible: Vec<String> = a
            .get_possible_values()
            .iter()
            .map(|v| v.get_name().to_string())
            .collect();
        let name = flag.clone().unwrap_or(id.clone());
        let path_like = [
            "json",
            "csv",
            "out",
            "checkpoint",
            "snapshots",
            "resume",
            "golden-dir",
            "out-dir",
            "figures",
            "phase-diagram",
            "report",
            "svg",
            "profile-csv",
            "rejudge",
            "from-report",
            "spec",
            "dirs",
        ]
        .iter()
        .any(|p| name.trim_start_matches('-') == *p);
        let scene = name.trim_start_matches('-') == "scene" || id == "scenes";
        args.push(Arg {
            flag,
            takes_value,
            possible,
            path_like,
            scene,
        });
    }
    out.push((path, args));
}

const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "1e-300",
    "5e-324",
    "2.2250738585072014e-308",
    "18446744073709551616",
    "18446744073709551615",
    "9223372036854775807",
    "4294967296",
    "99999999999999999999999",
    "-1",
    "1",
    "2",
    "3",
    "0.5",
    "1.5",
    "4",
    "10",
    "22",
    "100",
    "1000",
    "1e6",
    "1e9",
    "0x10",
    "",
    " ",
    "1/0",
    "0/1",
    "3/2",
    "0/4000000000",
    "1.10001",
    "0.99",
    "1e-6",
];
const WORDS: &[&str] = &[
    "",
    "x",
    "all",
    "paper",
    "jump",
    "cooling",
    "eos",
    "high",
    "low",
    "energy",
    "energy,profile",
    "snapshots",
    "p1,spectrum,com",
    ",,",
    "quick",
    "full",
    "é",
    "\u{202e}",
    "a b",
];
const SCENES: &[&str] = &[
    "hydro_annular_fig1",
    "nope",
    "",
    "hydro_spinodal_contains_marginal_quick",
];

/// A hostile or ordinary path value, relative to the case folder or a
/// device; some non-UTF-8.
fn path_value(r: &mut Rng) -> OsString {
    use std::os::unix::ffi::OsStringExt;
    let long = "n".repeat(250) + ".json";
    let longer = "n".repeat(300);
    let choices: Vec<OsString> = vec![
        "-".into(),
        "/dev/null".into(),
        "/dev/full".into(),
        "/dev/stdout".into(),
        "/dev/ga-fuzz-never".into(),
        "/dev/ga-fuzz-dir/x.json".into(),
        "/proc/version".into(),
        "out.json".into(),
        "out.md".into(),
        "o/sub/deep/x.json".into(),
        "file".into(),
        "file/below".into(),
        "dir".into(),
        "spec.toml".into(),
        "c.json".into(),
        "link".into(),
        "".into(),
        ".".into(),
        long.into(),
        longer.into(),
        OsString::from_vec(b"\xff\xfe.json".to_vec()),
        OsString::from_vec(b"d\xc3/x".to_vec()),
    ];
    r.pick(&choices).clone()
}

fn value(r: &mut Rng, a: &Arg) -> OsString {
    if a.scene && r.chance(60) {
        return (*r.pick(SCENES)).into();
    }
    if a.path_like && r.chance(75) {
        return path_value(r);
    }
    if !a.possible.is_empty() && r.chance(60) {
        return r.pick(&a.possible).clone().into();
    }
    if r.chance(70) {
        (*r.pick(NUMBERS)).into()
    } else {
        (*r.pick(WORDS)).into()
    }
}

/// One random argument vector.
fn case(r: &mut Rng, all: &[(Vec<String>, Vec<Arg>)]) -> Vec<OsString> {
    let (path, args) = r.pick(all);
    let mut v: Vec<OsString> = Vec::new();
    if r.chance(50) {
        v.push("-q".into());
    }
    v.extend(path.iter().map(OsString::from));
    let k = 1 + r.below(6);
    for _ in 0..k {
        if args.is_empty() {
            break;
        }
        let a = r.pick(args).clone();
        if a.flag
            .as_deref()
            .is_some_and(|f| f == "-q" || f == "-v" || f == "--quiet" || f == "--verbose")
        {
            continue;
        }
        if let Some(f) = &a.flag {
            v.push(f.into());
        }
        if a.takes_value {
            v.push(value(r, &a));
        }
    }
    v
}

/// Names below `dir` (recursive), relative.
fn tree(dir: &Path, out: &mut Vec<PathBuf>) {
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let p = e.path();
            out.push(p.clone());
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                tree(&p, out);
            }
        }
    }
}

/// What a case may not change: /dev's names, the repo golden/'s files
/// and their modification times.
fn outside_state() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir("/dev")
        .unwrap()
        .flatten()
        .map(|e| format!("/dev/{}", e.file_name().to_string_lossy()))
        .collect();
    let mut g = Vec::new();
    tree(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("golden"),
        &mut g,
    );
    for p in g {
        let m = std::fs::metadata(&p).and_then(|m| m.modified()).ok();
        v.push(format!("{} {m:?}", p.display()));
    }
    v.sort();
    v
}

/// The case folder's fixtures: a regular file, a folder, a spec, a
/// checkpoint, a link to the file.
fn fixtures(template: &Path) {
    std::fs::create_dir_all(template.join("dir")).unwrap();
    std::fs::write(template.join("file"), b"x").unwrap();
    std::fs::write(
        template.join("spec.toml"),
        "name = \"f\"\nmu = 0.9\nr_int = 4.0\nwarmup_cpp = 2.0\ncpp = 6.0\nsample_every_cpp = 1.0\nobservables = [\"p1\"]\nseeds = [1]\n[axes]\nomega = [2.5]\nn = [20]\n",
    )
    .unwrap();
    let o = Command::new(BIN)
        .current_dir(template)
        .args([
            "md",
            "run",
            "-q",
            "--r-int",
            "4",
            "--omega",
            "2.5",
            "--n",
            "20",
            "--warmup-cpp",
            "2",
            "--cpp",
            "6",
            "--sample-every-cpp",
            "1",
            "--checkpoint",
            "c.json",
            "--json",
            "/dev/null",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn copy_fixtures(template: &Path, to: &Path) {
    std::fs::create_dir_all(to.join("dir")).unwrap();
    std::fs::create_dir_all(to.join("tmp")).unwrap();
    std::fs::create_dir_all(to.join("golden")).unwrap();
    for f in ["file", "spec.toml", "c.json"] {
        std::fs::copy(template.join(f), to.join(f)).unwrap();
    }
    std::os::unix::fs::symlink("file", to.join("link")).unwrap();
}

/// Run one case; `Err` says what went wrong.
fn run_case(argv: &[OsString], dir: &Path) -> Result<(), String> {
    use std::os::unix::process::ExitStatusExt;
    let stdout = std::fs::File::create(dir.with_extension("stdout")).unwrap();
    let stderr = std::fs::File::create(dir.with_extension("stderr")).unwrap();
    let mut child = Command::new(BIN)
        .current_dir(dir)
        .args(argv)
        .env("TMPDIR", dir.join("tmp"))
        .env("HOME", dir)
        .env("VALIDATE_GOLDEN_DIR", dir.join("golden"))
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
        .map_err(|e| format!("spawn: {e}"))?;
    let t = Instant::now();
    let mut termed = false;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        let el = t.elapsed();
        if !termed && el > BUDGET {
            let _ = Command::new("kill")
                .args(["-TERM", &child.id().to_string()])
                .status();
            termed = true;
        }
        if el > BUDGET + GRACE {
            let _ = child.kill();
            let _ = child.wait();
            return Err("hangs past its budget (no end after SIGTERM)".into());
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let err = std::fs::read_to_string(dir.with_extension("stderr")).unwrap_or_default();
    if err.contains("panicked") || err.contains("RUST_BACKTRACE") {
        return Err(format!(
            "panic: {}",
            err.lines().take(3).collect::<Vec<_>>().join(" | ")
        ));
    }
    match (status.code(), status.signal()) {
        (Some(0..=2), _) => {}
        (None, Some(15)) if termed => {}
        other => {
            return Err(format!(
                "status {other:?}: {}",
                err.lines().next().unwrap_or("")
            ));
        }
    }
    let mut names = Vec::new();
    tree(dir, &mut names);
    if let Some(p) = names.iter().find(|p| {
        p.file_name()
            .is_some_and(|n| n.to_string_lossy().contains(".tmp-"))
    }) {
        return Err(format!("partial file left: {}", p.display()));
    }
    Ok(())
}

#[test]
fn cli_fuzz_hostile_argument_vectors() {
    let cases: usize = std::env::var("GA_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES);
    let seed: u64 = std::env::var("GA_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(25);
    let mut all = Vec::new();
    leaves(&granular_annulus::cli::Cli::command(), Vec::new(), &mut all);
    assert!(
        all.len() >= 15,
        "the grammar has its leaf commands: {}",
        all.len()
    );
    let root = std::env::temp_dir().join(format!("ga-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let template = root.join("template");
    fixtures(&template);
    let before = outside_state();
    let t0 = Instant::now();
    let failures = std::sync::Mutex::new(Vec::<String>::new());
    let termed = std::sync::atomic::AtomicUsize::new(0);
    let workers = 2;
    std::thread::scope(|s| {
        for w in 0..workers {
            let (all, root, template, failures, termed) =
                (&all, &root, &template, &failures, &termed);
            s.spawn(move || {
                let mut r = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ (w as u64 + 1));
                for i in (w..cases).step_by(workers) {
                    let argv = case(&mut r, all);
                    let dir = root.join(format!("c{i}"));
                    copy_fixtures(template, &dir);
                    let t = Instant::now();
                    let res = run_case(&argv, &dir);
                    if t.elapsed() > BUDGET {
                        termed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    }
                    match res {
                        Ok(()) => {
                            let _ = std::fs::remove_dir_all(&dir);
                            let _ = std::fs::remove_file(dir.with_extension("stdout"));
                            let _ = std::fs::remove_file(dir.with_extension("stderr"));
                        }
                        Err(why) => {
                            let shown: Vec<String> =
                                argv.iter().map(|a| format!("{a:?}")).collect();
                            failures
                                .lock()
                                .unwrap()
                                .push(format!("case {i}: {why}\n  validate {}", shown.join(" ")));
                        }
                    }
                    if (i + 1) % 1000 == 0 {
                        eprintln!(
                            "fuzz: {} cases, {} failures, {:.0} s",
                            i + 1,
                            failures.lock().unwrap().len(),
                            t0.elapsed().as_secs_f64()
                        );
                    }
                }
            });
        }
    });
    let after = outside_state();
    let failures = failures.into_inner().unwrap();
    eprintln!(
        "fuzz: {cases} cases (seed {seed}) in {:.1} s; {} reached the {} ms budget (SIGTERM); {} failures",
        t0.elapsed().as_secs_f64(),
        termed.into_inner(),
        BUDGET.as_millis(),
        failures.len()
    );
    assert_eq!(
        before, after,
        "a case wrote outside its folder (/dev or golden/)"
    );
    assert!(
        failures.is_empty(),
        "{} of {cases} cases failed:\n{}",
        failures.len(),
        failures
            .iter()
            .take(20)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
    let _ = std::fs::remove_dir_all(&root);
}
