//! Architecture guards (issue 24): the library names parameters, only the
//! CLI knows flags; the floors import in one direction; no process-global
//! mutable state.
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Every library source file (outside `src/cli` and `src/bin`), with its
/// path relative to the crate root.
fn library_files() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files);
    files
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(root).unwrap().display().to_string();
            (rel, std::fs::read_to_string(&p).unwrap())
        })
        .filter(|(rel, _)| !rel.starts_with("src/cli/") && !rel.starts_with("src/bin/"))
        .collect()
}

/// The code of a line: everything before a `//` comment (good enough for
/// this crate's style, where `//` never appears inside a string literal
/// that matters here).
fn code_of(line: &str) -> &str {
    match line.find("//") {
        Some(i) => &line[..i],
        None => line,
    }
}

/// String literals on a line of code (between unescaped double quotes).
fn string_literals(code: &str) -> Vec<&str> {
    code.split('"').skip(1).step_by(2).collect()
}

#[test]
fn no_cli_flag_name_in_a_library_string() {
    let mut hits = Vec::new();
    for (rel, text) in library_files() {
        for (i, line) in text.lines().enumerate() {
            for lit in string_literals(code_of(line)) {
                let flag = lit.match_indices("--").any(|(k, _)| {
                    lit[k + 2..].starts_with(|c: char| c.is_ascii_lowercase())
                        && (k == 0 || !lit.as_bytes()[k - 1].is_ascii_alphanumeric())
                });
                // `rustc --version` (provenance) is a command line, not advice.
                if flag && !lit.contains("--version") {
                    hits.push(format!("{rel}:{}: {lit}", i + 1));
                }
            }
        }
    }
    assert!(
        hits.is_empty(),
        "CLI flags named in library strings:\n{}",
        hits.join("\n")
    );
}

#[test]
fn the_library_does_not_import_the_cli() {
    let mut hits = Vec::new();
    for (rel, text) in library_files() {
        if rel == "src/lib.rs" {
            continue; // the crate root declares and re-exports every module
        }
        for (i, line) in text.lines().enumerate() {
            let code = code_of(line);
            if code.contains("crate::cli") || code.contains("crate::Error") {
                hits.push(format!("{rel}:{}: {}", i + 1, line.trim()));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "library code that uses the CLI floor:\n{}",
        hits.join("\n")
    );
}

#[test]
fn error_rs_is_the_ground_floor() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/error.rs"))
        .unwrap();
    for line in text.lines().map(code_of) {
        assert!(
            !line.contains("crate::"),
            "src/error.rs imports the crate: {line}"
        );
    }
}

/// The `static` items library code may have, each with its reason; any
/// other `static` (mutable, interior-mutable or not) is refused.
const ALLOWED_STATICS: [(&str, &str, &str); 3] = [
    (
        "src/io.rs",
        "WRITE_GATE",
        "a RwLock<()> with no data: a SIGTERM waits for the write in progress, and signals are process-wide (issue 25)",
    ),
    (
        "src/hydro/closure.rs",
        "P",
        "a OnceLock: the Padé closure, a constant built once",
    ),
    (
        "src/error.rs",
        "COUNTS",
        "thread-local test-only validation counters (#[cfg(test)])",
    ),
];

#[test]
fn no_process_global_mutable_state() {
    // The thread pool is rayon's. Every `static` item of the library is
    // in ALLOWED_STATICS, with its reason; `static mut` never.
    let mut hits = Vec::new();
    for (rel, text) in library_files() {
        for (i, line) in text.lines().enumerate() {
            // A `static` item: the line starts with it (after `pub`).
            let item = code_of(line).trim_start();
            let item = ["pub(crate) ", "pub(super) ", "pub "]
                .iter()
                .fold(item, |s, p| s.strip_prefix(p).unwrap_or(s));
            let Some(rest) = item.strip_prefix("static ") else {
                continue;
            };
            let name: String = rest
                .trim_start_matches("mut ")
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let allowed = ALLOWED_STATICS
                .iter()
                .any(|(f, n, _)| *f == rel && *n == name);
            if rest.starts_with("mut ") || !allowed {
                hits.push(format!("{rel}:{}: {}", i + 1, line.trim()));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "process-global state outside ALLOWED_STATICS:\n{}",
        hits.join("\n")
    );
}
