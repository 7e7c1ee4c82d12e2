//! Provenance and environment: commit, rustc version, CPU, date.
use serde::{Deserialize, Serialize};
use std::process::Command;

/// Output of a command's first stdout line, or "unknown".
fn command_line(cmd: &str, args: &[&str]) -> String {
    Command::new(cmd)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .and_then(|s| s.lines().next().map(|l| l.trim().to_string()))
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

/// `git rev-parse HEAD` in the crate root, or "unknown".
pub fn commit() -> String {
    command_line("git", &["rev-parse", "HEAD"])
}

/// The command line `args` as provenance records it, the same on every
/// checkout: a path argument inside the repository `root` becomes relative
/// to it (`golden`), one outside it `<outside>/NAME` (`--report
/// /tmp/b/report.md` → `--report <outside>/report.md`); `--flag=PATH`
/// likewise. Other arguments stay as they are.
pub fn portable_command(args: &[String], root: &std::path::Path) -> String {
    let path_arg = |a: &str| -> String {
        let p = std::path::Path::new(a);
        if !p.is_absolute() {
            return a.to_string();
        }
        match p.strip_prefix(root) {
            Ok(r) if r.as_os_str().is_empty() => ".".to_string(),
            Ok(r) => r.display().to_string(),
            Err(_) => format!(
                "<outside>/{}",
                p.file_name()
                    .map_or(String::new(), |n| n.to_string_lossy().to_string())
            ),
        }
    };
    args.iter()
        .map(|a| match a.split_once('=') {
            Some((flag, v)) if flag.starts_with("--") => format!("{flag}={}", path_arg(v)),
            _ => path_arg(a),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// `rustc --version`, or "unknown".
pub fn rustc_version() -> String {
    command_line("rustc", &["--version"])
}

/// The CPU model from /proc/cpuinfo, or "unknown".
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

/// Today's UTC date and time, ISO 8601 (from the system clock).
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The machine a report was produced on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Environment {
    /// Commit hash or "unknown".
    pub commit: String,
    /// rustc version or "unknown".
    pub rustc: String,
    /// CPU model.
    pub cpu: String,
    /// rayon threads used.
    pub threads: usize,
    /// Build profile of the binary.
    pub profile: String,
}

impl Environment {
    /// Capture the current environment.
    pub fn capture() -> Self {
        Self {
            commit: commit(),
            rustc: rustc_version(),
            cpu: cpu_model(),
            threads: rayon::current_num_threads(),
            profile: if cfg!(debug_assertions) {
                "debug".into()
            } else {
                "release".into()
            },
        }
    }
}

/// Where a golden file came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Scene name.
    pub scene: String,
    /// Scene parameters.
    pub parameters: serde_json::Value,
    /// Seed (None if deterministic).
    pub seed: Option<u64>,
    /// The command that wrote it.
    pub command: String,
    /// Commit of the code that produced it.
    pub commit: String,
    /// rustc version.
    pub rustc: String,
    /// UTC date.
    pub date: String,
}

#[cfg(test)]
mod tests {
    #[test]
    fn date_has_iso_shape() {
        let d = super::utc_now();
        assert_eq!(d.len(), 20, "{d}");
        assert!(d.starts_with("20") && d.ends_with('Z'));
    }
}
