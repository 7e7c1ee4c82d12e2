//! Declared findings: the known disagreements of the suite, as data.
//!
//! Two files in the golden folder (layout documented in VALIDATION.md,
//! "Declared findings"):
//!
//! * `golden/findings.toml`, **written by hand, on purpose**: one
//!   `[[finding]]` table per known disagreement, naming the scene and the
//!   check (unique by name within a scene), the VALIDATION.md paragraph that
//!   explains it (`anchor = "VALIDATION.md#…"`), the commit where it was
//!   established and a short text of its magnitude:
//!
//!   ```toml
//!   [[finding]]
//!   scene = "md_profile_main_dilute_full"
//!   check = "L2 deviation in MD error bars (mapped)"
//!   anchor = "VALIDATION.md#declared-findings"
//!   established = "41f42d8"
//!   known = "L2 = 3.97σ (check 3, dilute profile)"
//!   ```
//!
//! * `golden/findings_pins.json`, **written only by `validate bless
//!   --findings`**: per scene, the provenance of the blessing run and, per
//!   declared check, the measured value (± error, or the text) and the pin
//!   tolerance ([`PinTolerance`]) chosen from the check's rule and error.
//!
//! What the declarations do to a verdict is [`super::declared`].
use super::HarnessError;
use super::check::{Measured, Rule};
use super::provenance::Provenance;
use crate::tol;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// File name of the declarations in the golden folder.
pub const DECLARATIONS_FILE: &str = "findings.toml";
/// File name of the pins in the golden folder.
pub const PINS_FILE: &str = "findings_pins.json";
/// The prefix every anchor must have.
pub const ANCHOR_PREFIX: &str = "VALIDATION.md#";

/// One declared finding: an entry `[[finding]]` of `golden/findings.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Declaration {
    /// The scene (registry name).
    pub scene: String,
    /// The check's name, unique within the scene.
    pub check: String,
    /// The explaining paragraph, `VALIDATION.md#<heading slug or <a id>>`.
    pub anchor: String,
    /// The commit where the finding was established (7–40 hex digits).
    pub established: String,
    /// The magnitude found, in words ("residual 3.5 %").
    pub known: String,
}

impl Declaration {
    /// `finding N (scene S, check C)`: how errors name this entry (1-based).
    fn entry(&self, i: usize) -> String {
        format!(
            "finding {} (scene {:?}, check {:?})",
            i + 1,
            self.scene,
            self.check
        )
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DeclarationsFile {
    #[serde(default)]
    finding: Vec<Declaration>,
}

/// How far a finding's measured value may move from its pin before the
/// verdict is REGRESSION. Chosen by `validate bless --findings` from the
/// check ([`PinTolerance::for_check`]), never by hand.
///
/// JSON: internally tagged, `{"kind": "Sigma", "k": 4.0}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind")]
pub enum PinTolerance {
    /// |m − p| ≤ k √(e_m² + e_p²) (a value with its own standard error;
    /// k = `tol::FINDING_PIN_SIGMA`).
    Sigma {
        /// k.
        k: f64,
    },
    /// |m − p| ≤ rel · max(|m|, |p|) (a deterministic or seeded value
    /// without an error), with the named tolerance it comes from.
    Relative {
        /// The relative tolerance.
        rel: f64,
        /// Which constant of `crate::tol`, and why.
        reason: String,
    },
    /// Texts (statements' details) must be identical.
    Exact,
}

impl PinTolerance {
    /// The tolerance for a check measured as `m` under `rule`:
    /// * a text → [`PinTolerance::Exact`];
    /// * a deterministic solver output (`SolverRel`) → `tol::solver_rel(rtol)`;
    /// * an arithmetic identity (`Roundoff`) → `tol::ROUNDOFF_REL`;
    /// * a value with a standard error → `tol::FINDING_PIN_SIGMA` σ;
    /// * otherwise (seeded values without an error) →
    ///   `tol::FINDING_PIN_SEEDED_REL`.
    pub fn for_check(m: &Measured, rule: &Rule) -> Self {
        match (m, rule) {
            (Measured::Text(_), _) => PinTolerance::Exact,
            (Measured::Number(_), Rule::SolverRel { rtol }) => PinTolerance::Relative {
                rel: tol::solver_rel(*rtol),
                reason: format!("tol::solver_rel({rtol:e}): deterministic solver output"),
            },
            (Measured::Number(_), Rule::Roundoff) => PinTolerance::Relative {
                rel: tol::ROUNDOFF_REL,
                reason: "tol::ROUNDOFF_REL: arithmetic identity".into(),
            },
            (Measured::Number(v), _) if v.error > 0.0 => PinTolerance::Sigma {
                k: tol::FINDING_PIN_SIGMA,
            },
            (Measured::Number(_), _) => PinTolerance::Relative {
                rel: tol::FINDING_PIN_SEEDED_REL,
                reason: "tol::FINDING_PIN_SEEDED_REL: seeded value without an error".into(),
            },
        }
    }

    /// The tolerance as shown in messages.
    pub fn label(&self) -> String {
        match self {
            PinTolerance::Sigma { k } => format!("{k}σ combined"),
            PinTolerance::Relative { rel, .. } => format!("{rel:.0e} rel"),
            PinTolerance::Exact => "exact text".into(),
        }
    }

    /// Whether `m` is within this tolerance of `pin`. Different kinds
    /// (a number against a text) or non-finite numbers never are.
    pub fn holds(&self, m: &Measured, pin: &Measured) -> bool {
        match (self, m, pin) {
            (PinTolerance::Exact, Measured::Text(a), Measured::Text(b)) => a == b,
            (PinTolerance::Exact, Measured::Number(a), Measured::Number(b)) => a == b,
            (PinTolerance::Sigma { k }, Measured::Number(a), Measured::Number(b)) => {
                let s = (a.error * a.error + b.error * b.error).sqrt();
                let d = (a.value - b.value).abs();
                d.is_finite() && s.is_finite() && d <= k * s
            }
            (PinTolerance::Relative { rel, .. }, Measured::Number(a), Measured::Number(b)) => {
                let d = (a.value - b.value).abs();
                d.is_finite() && d <= rel * a.value.abs().max(b.value.abs())
            }
            _ => false,
        }
    }
}

/// A measured value as shown in messages: `1.234567 ± 1.2e-3` or `"text"`.
pub fn measured_label(m: &Measured) -> String {
    match m {
        Measured::Number(v) if v.error > 0.0 => {
            format!("{} ± {:.2e}", super::report::fmt_num(v.value), v.error)
        }
        Measured::Number(v) => super::report::fmt_num(v.value),
        Measured::Text(t) => format!("{t:?}"),
    }
}

/// The pinned value of one declared check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pin {
    /// The value measured by the blessing run.
    pub measured: Measured,
    /// How far it may move.
    pub tolerance: PinTolerance,
}

/// The pins of one scene, with the provenance of the blessing run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenePins {
    /// Where the numbers came from.
    pub provenance: Provenance,
    /// Pins by check name.
    pub checks: BTreeMap<String, Pin>,
}

/// Content of `golden/findings_pins.json`: pins by scene.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PinsFile {
    /// Scenes in name order.
    pub scenes: BTreeMap<String, ScenePins>,
}

/// The declarations and pins of a golden folder, loaded once per run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Findings {
    /// The declarations, in file order.
    pub declarations: Vec<Declaration>,
    /// The pins (empty when the pins file does not exist yet).
    pub pins: PinsFile,
    /// Where the pins live (for messages); None for [`Findings::none`].
    pub pins_path: Option<PathBuf>,
}

impl Findings {
    /// No declarations: every check keeps its own verdict (bless runs,
    /// runs without golden data).
    pub fn none() -> Self {
        Self::default()
    }

    /// The declarations of `scene`, in file order.
    pub fn of_scene<'a>(&'a self, scene: &'a str) -> impl Iterator<Item = &'a Declaration> + 'a {
        self.declarations.iter().filter(move |d| d.scene == scene)
    }

    /// The pin of `check` in `scene`.
    pub fn pin(&self, scene: &str, check: &str) -> Option<(&Pin, &Provenance)> {
        let s = self.pins.scenes.get(scene)?;
        s.checks.get(check).map(|p| (p, &s.provenance))
    }

    /// Names of the scenes with declarations, sorted and unique.
    pub fn scenes(&self) -> Vec<String> {
        let s: BTreeSet<&str> = self.declarations.iter().map(|d| d.scene.as_str()).collect();
        s.into_iter().map(String::from).collect()
    }

    /// Every declaration must name a scene of `registry`.
    ///
    /// # Errors
    /// `BadFindings` naming the first entry with an unknown scene.
    pub fn check_scenes(&self, registry: &[&str]) -> Result<(), HarnessError> {
        for (i, d) in self.declarations.iter().enumerate() {
            if !registry.contains(&d.scene.as_str()) {
                return Err(bad(
                    &self.declarations_path(),
                    d.entry(i),
                    "no such scene in the registry (`validate scenes` lists them)".into(),
                ));
            }
        }
        Ok(())
    }

    fn declarations_path(&self) -> String {
        self.pins_path
            .as_ref()
            .and_then(|p| p.parent())
            .map_or(DECLARATIONS_FILE.into(), |d| {
                d.join(DECLARATIONS_FILE).display().to_string()
            })
    }
}

fn bad(path: &str, entry: impl Into<String>, message: String) -> HarnessError {
    HarnessError::BadFindings {
        path: path.into(),
        entry: entry.into(),
        message,
    }
}

/// Parse and validate the declarations text of `path` (for messages).
/// When `validation_md` is given, every anchor must exist in it.
///
/// # Errors
/// `BadFindings` naming the file and the entry: TOML syntax, unknown keys,
/// an empty field, a scene name outside `[a-z0-9_]+`, a golden comparison
/// declared (`golden …`: those are regressions, never findings), an anchor
/// without the `VALIDATION.md#` prefix or not found in VALIDATION.md, a
/// commit that is not 7–40 hex digits, a duplicate (scene, check).
pub fn parse_declarations(
    path: &str,
    text: &str,
    validation_md: Option<&str>,
) -> Result<Vec<Declaration>, HarnessError> {
    let file: DeclarationsFile =
        toml::from_str(text).map_err(|e| bad(path, "file", e.to_string()))?;
    let anchors = validation_md.map(anchors_of);
    let mut seen = BTreeSet::new();
    for (i, d) in file.finding.iter().enumerate() {
        let fail = |m: String| Err(bad(path, d.entry(i), m));
        for (key, v) in [
            ("scene", &d.scene),
            ("check", &d.check),
            ("anchor", &d.anchor),
            ("established", &d.established),
            ("known", &d.known),
        ] {
            if v.trim().is_empty() {
                return fail(format!("`{key}` is empty"));
            }
        }
        if !d
            .scene
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        {
            return fail("`scene` must be a registry name, [a-z0-9_]+".into());
        }
        if d.check.starts_with("golden ") {
            return fail(
                "a golden comparison cannot be declared a finding: a moved golden value is a \
                 regression; re-bless it on purpose instead"
                    .into(),
            );
        }
        let Some(fragment) = d.anchor.strip_prefix(ANCHOR_PREFIX) else {
            return fail(format!(
                "`anchor` {:?} must start with {ANCHOR_PREFIX:?}",
                d.anchor
            ));
        };
        if fragment.is_empty() {
            return fail("`anchor` has no fragment after '#'".into());
        }
        if let Some(a) = &anchors
            && !a.contains(fragment)
        {
            return fail(format!(
                "`anchor` {:?}: no heading or <a id> with that anchor in VALIDATION.md",
                d.anchor
            ));
        }
        let n = d.established.len();
        if !(7..=40).contains(&n) || !d.established.chars().all(|c| c.is_ascii_hexdigit()) {
            return fail(format!(
                "`established` {:?} must be a commit hash (7–40 hex digits)",
                d.established
            ));
        }
        if !seen.insert((d.scene.as_str(), d.check.as_str())) {
            return fail("declared twice".into());
        }
    }
    Ok(file.finding)
}

/// Load the declarations and pins of golden folder `dir`. A missing
/// declarations file means no declarations; a missing pins file means no
/// pins (every declared failing check is then an ERROR asking for a bless).
/// Anchors are checked against `dir/../VALIDATION.md` when that file
/// exists (a checkout); an installed binary with a copied golden folder
/// skips that check.
///
/// # Errors
/// `BadFindings` for bad declarations ([`parse_declarations`]);
/// `CorruptGolden` for an unparsable pins file; `Io` when a file exists
/// but cannot be read.
pub fn load(dir: &Path) -> Result<Findings, HarnessError> {
    let dpath = dir.join(DECLARATIONS_FILE);
    let ppath = dir.join(PINS_FILE);
    let declarations = if dpath.exists() {
        let text = std::fs::read_to_string(&dpath).map_err(|e| HarnessError::io(&dpath, e))?;
        let vpath = dir.parent().map(|p| p.join("VALIDATION.md"));
        let vmd = match vpath.filter(|p| p.is_file()) {
            Some(p) => Some(std::fs::read_to_string(&p).map_err(|e| HarnessError::io(&p, e))?),
            None => None,
        };
        parse_declarations(&dpath.display().to_string(), &text, vmd.as_deref())?
    } else {
        Vec::new()
    };
    let pins = if ppath.exists() {
        let text = std::fs::read_to_string(&ppath).map_err(|e| HarnessError::io(&ppath, e))?;
        serde_json::from_str(&text).map_err(|e| HarnessError::CorruptGolden {
            path: ppath.display().to_string(),
            message: e.to_string(),
        })?
    } else {
        PinsFile::default()
    };
    Ok(Findings {
        declarations,
        pins,
        pins_path: Some(ppath),
    })
}

/// Write the pins file of `dir` (pretty JSON, sorted keys, trailing newline).
///
/// # Errors
/// `Io` on failure.
pub fn write_pins(dir: &Path, pins: &PinsFile) -> Result<PathBuf, HarnessError> {
    let path = dir.join(PINS_FILE);
    let text = serde_json::to_string_pretty(pins).map_err(|e| HarnessError::io(&path, e))? + "\n";
    crate::io::write_atomic(&path, text.as_bytes()).map_err(|e| HarnessError::io(&path, e))?;
    Ok(path)
}

/// The anchors a markdown text defines: the GitHub slug of every heading
/// (lower case; letters, digits, `-` and `_` kept; spaces to `-`; all else
/// dropped; a repeated slug gets `-1`, `-2`, …) and every `<a id="…">` or
/// `<a name="…">`.
pub fn anchors_of(md: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut in_code = false;
    for line in md.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        let t = line.trim_start();
        if t.starts_with('#') {
            let title = t.trim_start_matches('#');
            if title.starts_with(' ') {
                let base = slug(title.trim());
                let n = counts.entry(base.clone()).or_insert(0);
                out.insert(if *n == 0 {
                    base.clone()
                } else {
                    format!("{base}-{n}")
                });
                *n += 1;
            }
        }
        for key in ["<a id=\"", "<a name=\""] {
            let mut rest = line;
            while let Some(i) = rest.find(key) {
                rest = &rest[i + key.len()..];
                if let Some(j) = rest.find('"') {
                    out.insert(rest[..j].to_string());
                    rest = &rest[j..];
                }
            }
        }
    }
    out
}

/// GitHub's heading slug (see [`anchors_of`]).
pub fn slug(title: &str) -> String {
    title
        .chars()
        .flat_map(char::to_lowercase)
        .filter_map(|c| match c {
            ' ' => Some('-'),
            '-' | '_' => Some(c),
            c if c.is_alphanumeric() => Some(c),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
#[path = "findings_tests.rs"]
mod tests;
