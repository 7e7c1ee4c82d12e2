//! A check: a measured value ± uncertainty against a reference ± uncertainty
//! from a stated source, under a stated tolerance rule, with its verdict.
use crate::tol;
use serde::{Deserialize, Serialize};

/// Where a reference value comes from.
///
/// JSON: `{"kind": "Analytic", "text": "..."}` (flat under
/// `pandas.json_normalize`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "text")]
pub enum Source {
    /// A closed formula (given in words).
    Analytic(String),
    /// A published value, with its citation.
    Literature(String),
    /// A golden file of this project (path relative to the crate root).
    Golden(String),
    /// Another engine of this project (e.g. "hydrostatics").
    Engine(String),
}

impl Source {
    /// Short label for tables.
    pub fn label(&self) -> String {
        match self {
            Source::Analytic(s) => format!("analytic: {s}"),
            Source::Literature(s) => format!("lit.: {s}"),
            Source::Golden(s) => format!("golden: {s}"),
            Source::Engine(s) => format!("engine: {s}"),
        }
    }
}

/// A number with its standard error (0 for deterministic values).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Value {
    /// The value.
    #[serde(deserialize_with = "f64_or_nan")]
    pub value: f64,
    /// Its standard error (≥ 0); 0 when exact or deterministic.
    #[serde(deserialize_with = "f64_or_nan")]
    pub error: f64,
}

/// A JSON number, or NaN for `null` (how serde_json writes a non-finite
/// f64), so that a report's JSON reads back (`validate report --rejudge`).
pub fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// An MD average as a harness value: mean ± its block-averaged standard
/// error (the meaning of every ± in a report).
impl From<&crate::md::observables::Scalar> for Value {
    fn from(s: &crate::md::observables::Scalar) -> Self {
        Value::new(s.value, s.error)
    }
}

/// A statistics estimate as a harness value: mean ± standard error.
impl From<&crate::stats::Estimate> for Value {
    fn from(e: &crate::stats::Estimate) -> Self {
        Value::new(e.mean, e.error)
    }
}

impl Value {
    /// A value with standard error.
    pub fn new(value: f64, error: f64) -> Self {
        Self { value, error }
    }
    /// A deterministic value (error 0).
    pub fn exact(value: f64) -> Self {
        Self { value, error: 0.0 }
    }
}

/// A reference: a value ± error and its source.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// The reference value (JSON: flattened, `reference.value`,
    /// `reference.error`).
    #[serde(flatten)]
    pub value: Value,
    /// Where it comes from.
    pub source: Source,
}

/// How a measured value is compared with its reference. Never a bare
/// percentage: each rule names the tolerance of `crate::tol` it uses.
///
/// JSON: internally tagged, `{"kind": "Sigma", "k": 3.0}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind")]
pub enum Rule {
    /// Stochastic: |m − r| ≤ k √(e_m² + e_r²).
    Sigma {
        /// k, e.g. `tol::SIGMA_PASS`.
        k: f64,
    },
    /// Deterministic solver output at tolerance `rtol`:
    /// |m − r| ≤ tol::solver_rel(rtol) · max(|m|, |r|) + e_m + e_r.
    SolverRel {
        /// The solver tolerance the outputs were computed with.
        rtol: f64,
    },
    /// Arithmetic identity: |m − r| ≤ tol::ROUNDOFF_REL · max(|m|, |r|).
    Roundoff,
    /// Truncation of a series or approximation: |m − r| ≤ bound + e_m + e_r,
    /// with the bound's derivation in words.
    Truncation {
        /// The bound.
        bound: f64,
        /// Where it comes from.
        reason: String,
    },
    /// Ordering: m > r + e_m + e_r (measured strictly above the reference,
    /// beyond both uncertainties).
    Above,
    /// Ordering: m < r − e_m − e_r.
    Below,
    /// A distribution test: the measured value is a p-value; pass when
    /// p ≥ α (`tol::SIGNIFICANCE`).
    Significance {
        /// The significance level α.
        alpha: f64,
    },
    /// Exact equality of texts (event hashes).
    Exact,
}

impl Rule {
    /// The rule as shown in the report.
    pub fn label(&self) -> String {
        match self {
            Rule::Sigma { k } => format!("≤ {k}σ combined"),
            Rule::SolverRel { rtol } => format!(
                "solver_rel({rtol:.0e}) = {:.0e} rel",
                tol::solver_rel(*rtol)
            ),
            Rule::Roundoff => format!("round-off {:.1e} rel", tol::ROUNDOFF_REL),
            Rule::Truncation { bound, reason } => format!("≤ {bound:.2e} ({reason})"),
            Rule::Above => "measured > reference (beyond errors)".into(),
            Rule::Below => "measured < reference (beyond errors)".into(),
            Rule::Significance { alpha } => format!("p ≥ α = {alpha:.0e}"),
            Rule::Exact => "exact".into(),
        }
    }
}

/// The verdict of a check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Outcome {
    /// Within tolerance.
    Pass,
    /// Outside tolerance of a physics reference.
    Fail,
    /// Differs from golden data beyond tolerance.
    Regression,
    /// Could not be computed (the typed error's message is kept).
    Error,
    /// Fails its physics rule as declared in golden/findings.toml, and its
    /// value is within the pin tolerance of the blessed one: a known
    /// disagreement, allowed by the gate (see `harness::declared`).
    Finding,
    /// Declared as a finding but passes its physics rule: the known
    /// disagreement vanished. Fails the gate until the declaration and
    /// VALIDATION.md are updated on purpose.
    Changed,
}

impl Outcome {
    /// Upper-case label.
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Pass => "PASS",
            Outcome::Fail => "FAIL",
            Outcome::Regression => "REGRESSION",
            Outcome::Error => "ERROR",
            Outcome::Finding => "FINDING",
            Outcome::Changed => "CHANGED",
        }
    }
}

/// How far the measurement is from the reference, in the rule's units.
///
/// JSON: `{"kind": "Sigma", "value": 1.2}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "value")]
pub enum Deviation {
    /// In combined standard errors.
    Sigma(f64),
    /// Relative, |m − r| / max(|m|, |r|).
    Relative(f64),
    /// Signed margin m − r (ordering rules).
    Margin(f64),
    /// Absolute |m − r|.
    Absolute(f64),
    /// For significance tests: the p-value itself.
    PValue(f64),
}

/// What was measured: a number or a text (event hash).
///
/// JSON: internally tagged and flat, `{"kind": "Number", "value": 1.0,
/// "error": 0.1}` or `{"kind": "Text", "text": "..."}`, so that
/// `pandas.json_normalize` gives `measured.value`, not
/// `measured.Number.value`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "MeasuredJson", from = "MeasuredJson")]
pub enum Measured {
    /// A number ± error.
    Number(Value),
    /// A text compared exactly.
    Text(String),
}

/// The JSON form of [`Measured`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind")]
enum MeasuredJson {
    Number {
        #[serde(deserialize_with = "f64_or_nan")]
        value: f64,
        #[serde(deserialize_with = "f64_or_nan")]
        error: f64,
    },
    Text {
        text: String,
    },
}

impl From<Measured> for MeasuredJson {
    fn from(m: Measured) -> Self {
        match m {
            Measured::Number(v) => MeasuredJson::Number {
                value: v.value,
                error: v.error,
            },
            Measured::Text(text) => MeasuredJson::Text { text },
        }
    }
}

impl From<MeasuredJson> for Measured {
    fn from(m: MeasuredJson) -> Self {
        match m {
            MeasuredJson::Number { value, error } => Measured::Number(Value { value, error }),
            MeasuredJson::Text { text } => Measured::Text(text),
        }
    }
}

/// One comparison with its verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Short name, unique within its scene.
    pub name: String,
    /// The measured quantity (None when it could not be computed).
    pub measured: Option<Measured>,
    /// The reference (value and source); for `Exact`, the text is in `reference_text`.
    pub reference: Option<Reference>,
    /// Reference text for exact comparisons.
    pub reference_text: Option<String>,
    /// The tolerance rule.
    pub rule: Rule,
    /// How far off.
    pub deviation: Option<Deviation>,
    /// The verdict.
    pub outcome: Outcome,
    /// The error message when `outcome` is `Error`, or a note.
    pub message: Option<String>,
    /// Wall-clock seconds spent computing what this check compares.
    pub seconds: f64,
    /// The declaration of golden/findings.toml this check is under, if any
    /// (set by `harness::declared::apply`; absent from the JSON otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub declared: Option<Declared>,
}

/// What the report shows of a declared finding: the magnitude text, the
/// VALIDATION.md paragraph that explains it, and the commit where it was
/// established.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Declared {
    /// The magnitude found, in words ("residual 3.5 %").
    pub known: String,
    /// The explaining paragraph, `VALIDATION.md#anchor`.
    pub anchor: String,
    /// The commit where the finding was established.
    pub established: String,
}

impl Check {
    /// Compare `measured` against `reference` under `rule`. A non-finite
    /// measured or reference value is an `Error`, never a pass.
    /// `is_golden` turns a failure into `Regression`.
    pub fn compare(
        name: impl Into<String>,
        measured: Value,
        reference: Reference,
        rule: Rule,
    ) -> Self {
        Self::compare_inner(name.into(), measured, reference, rule, false)
    }

    /// Compare against golden data: a failure is a `Regression`.
    pub fn golden(
        name: impl Into<String>,
        measured: Value,
        reference: Reference,
        rule: Rule,
    ) -> Self {
        Self::compare_inner(name.into(), measured, reference, rule, true)
    }

    fn compare_inner(
        name: String,
        m: Value,
        reference: Reference,
        rule: Rule,
        is_golden: bool,
    ) -> Self {
        let r = reference.value;
        let mut check = Check {
            name,
            measured: Some(Measured::Number(m)),
            reference: Some(reference),
            reference_text: None,
            rule: rule.clone(),
            deviation: None,
            outcome: Outcome::Error,
            message: None,
            seconds: 0.0,
            declared: None,
        };
        let finite = [m.value, m.error, r.value, r.error]
            .iter()
            .all(|x| x.is_finite());
        if !finite {
            check.message = Some("non-finite measured or reference value".into());
            return check;
        }
        let diff = (m.value - r.value).abs();
        let scale = m.value.abs().max(r.value.abs());
        let rel = if scale > 0.0 { diff / scale } else { 0.0 };
        let (ok, dev) = match rule {
            Rule::Sigma { k } => {
                let s = (m.error * m.error + r.error * r.error).sqrt();
                if s > 0.0 {
                    (diff <= k * s, Deviation::Sigma(diff / s))
                } else {
                    (
                        diff == 0.0,
                        Deviation::Sigma(if diff == 0.0 { 0.0 } else { f64::INFINITY }),
                    )
                }
            }
            Rule::SolverRel { rtol } => (
                diff <= tol::solver_rel(rtol) * scale + m.error + r.error,
                Deviation::Relative(rel),
            ),
            Rule::Roundoff => (diff <= tol::ROUNDOFF_REL * scale, Deviation::Relative(rel)),
            Rule::Truncation { bound, .. } => {
                (diff <= bound + m.error + r.error, Deviation::Absolute(diff))
            }
            Rule::Above => (
                m.value - r.value > m.error + r.error,
                Deviation::Margin(m.value - r.value),
            ),
            Rule::Below => (
                r.value - m.value > m.error + r.error,
                Deviation::Margin(m.value - r.value),
            ),
            Rule::Significance { alpha } => (m.value >= alpha, Deviation::PValue(m.value)),
            Rule::Exact => (m.value == r.value, Deviation::Absolute(diff)),
        };
        check.deviation = Some(dev);
        check.outcome = match (ok, is_golden) {
            (true, _) => Outcome::Pass,
            (false, false) => Outcome::Fail,
            (false, true) => Outcome::Regression,
        };
        check
    }

    /// A true/false physics statement (e.g. "f₁ < f_min < f_max < f₂"),
    /// with the measured numbers in `detail`.
    pub fn statement(
        name: impl Into<String>,
        holds: bool,
        detail: impl Into<String>,
        source: Source,
    ) -> Self {
        Check {
            name: name.into(),
            measured: Some(Measured::Text(detail.into())),
            reference: Some(Reference {
                value: Value::exact(f64::NAN),
                source,
            }),
            reference_text: Some("holds".into()),
            rule: Rule::Exact,
            deviation: None,
            outcome: if holds { Outcome::Pass } else { Outcome::Fail },
            message: None,
            seconds: 0.0,
            declared: None,
        }
    }

    /// An exact text comparison (event hashes) against golden data.
    pub fn golden_text(name: impl Into<String>, measured: &str, golden: &str, file: &str) -> Self {
        Check {
            name: name.into(),
            measured: Some(Measured::Text(measured.into())),
            reference: Some(Reference {
                value: Value::exact(f64::NAN),
                source: Source::Golden(file.into()),
            }),
            reference_text: Some(golden.into()),
            rule: Rule::Exact,
            deviation: None,
            outcome: if measured == golden {
                Outcome::Pass
            } else {
                Outcome::Regression
            },
            message: None,
            seconds: 0.0,
            declared: None,
        }
    }

    /// A check that could not be computed; `error` is the typed error.
    pub fn error(name: impl Into<String>, error: &dyn std::fmt::Display, rule: Rule) -> Self {
        Check {
            name: name.into(),
            measured: None,
            reference: None,
            reference_text: None,
            rule,
            deviation: None,
            outcome: Outcome::Error,
            message: Some(error.to_string()),
            seconds: 0.0,
            declared: None,
        }
    }

    /// Record the run time of what this check compares.
    pub fn timed(mut self, seconds: f64) -> Self {
        self.seconds = seconds;
        self
    }

    /// Attach a note (shown under the scene's table).
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.message = Some(note.into());
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refr(v: f64, e: f64) -> Reference {
        Reference {
            value: Value::new(v, e),
            source: Source::Analytic("x".into()),
        }
    }

    #[test]
    fn sigma_rule_combines_errors() {
        // |1.0 − 0| = 2 √(0.3² + 0.4²): on the border; 1.1 beyond it.
        let at = |v: f64| {
            Check::compare(
                "a",
                Value::new(v, 0.3),
                refr(0.0, 0.4),
                Rule::Sigma { k: 2.0 },
            )
        };
        let c = at(1.0);
        assert_eq!(c.outcome, Outcome::Pass);
        assert_eq!(c.deviation, Some(Deviation::Sigma(2.0)));
        assert_eq!(at(1.1).outcome, Outcome::Fail);
    }

    #[test]
    fn golden_failure_is_a_regression_and_nan_is_an_error() {
        let c = Check::golden(
            "a",
            Value::exact(1.0),
            refr(1.1, 0.0),
            Rule::SolverRel { rtol: 1e-8 },
        );
        assert_eq!(c.outcome, Outcome::Regression);
        let c = Check::compare("a", Value::exact(f64::NAN), refr(1.0, 0.0), Rule::Roundoff);
        assert_eq!(c.outcome, Outcome::Error);
    }

    #[test]
    fn ordering_rules_need_a_margin_beyond_errors() {
        let c = Check::compare("a", Value::new(1.0, 0.1), refr(0.85, 0.1), Rule::Above);
        assert_eq!(c.outcome, Outcome::Fail);
        let c = Check::compare("a", Value::new(1.0, 0.01), refr(0.85, 0.01), Rule::Above);
        assert_eq!(c.outcome, Outcome::Pass);
    }
}
