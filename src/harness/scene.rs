//! The [`Scene`] trait (the harness's extension point) and what a scene returns.
use super::check::{Check, Rule};
use serde::{Deserialize, Serialize};

/// A suite of scenes.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, clap::ValueEnum,
)]
pub enum Suite {
    /// Under 3 minutes on 2 cores; what CI gates on.
    Quick,
    /// Everything, including long MD runs; under 60 minutes on 2 cores.
    Full,
    /// Larger systems beside full-suite scenes (the trend towards the
    /// hydrodynamic limit), about an hour each on 2 cores: run on purpose
    /// (`report --suite long`), never gated by CI.
    Long,
}

impl Suite {
    /// Lower-case name.
    pub fn label(self) -> &'static str {
        match self {
            Suite::Quick => "quick",
            Suite::Full => "full",
            Suite::Long => "long",
        }
    }
}

/// The family of a scene: groups its error-against-run-time plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Family {
    /// Literature references cross-checked against each other.
    Reference,
    /// Deterministic hydrostatic solvers.
    Hydro,
    /// Event-driven MD.
    Md,
}

impl Family {
    /// Lower-case name.
    pub fn label(self) -> &'static str {
        match self {
            Family::Reference => "reference",
            Family::Hydro => "hydro",
            Family::Md => "md",
        }
    }
}

/// What a running scene may read. Scenes get no shared mutable state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SceneContext {
    /// The active test perturbation (normally `None`).
    pub perturbation: crate::perturb::Perturbation,
}

/// What the harness and the report need to know about a scene before it
/// runs: its identity, cost and parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneMeta {
    /// Unique name (registry key, golden file stem): `[a-z0-9_]+`.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// The suites the scene belongs to.
    pub suites: &'static [Suite],
    /// The family (for the error-against-run-time plots).
    pub family: Family,
    /// Expected cost on one core of this machine, in seconds (release build).
    pub expected_seconds: f64,
    /// The seed of a stochastic scene (None if deterministic).
    pub seed: Option<u64>,
    /// The parameters, for provenance (golden files, report).
    pub parameters: serde_json::Value,
}

impl SceneMeta {
    /// A deterministic scene without parameters; add them with
    /// [`with_parameters`](Self::with_parameters), a seed with [`seeded`](Self::seeded).
    pub fn new(
        name: &'static str,
        description: &'static str,
        suites: &'static [Suite],
        family: Family,
        expected_seconds: f64,
    ) -> Self {
        SceneMeta {
            name,
            description,
            suites,
            family,
            expected_seconds,
            seed: None,
            parameters: serde_json::Value::Null,
        }
    }
    /// The same meta for a stochastic scene with this seed.
    #[must_use]
    pub fn seeded(mut self, seed: u64) -> Self {
        self.seed = Some(seed);
        self
    }
    /// The same meta with these provenance parameters.
    #[must_use]
    pub fn with_parameters(mut self, parameters: serde_json::Value) -> Self {
        self.parameters = parameters;
        self
    }
}

/// A stage of a scene that could not run: reported as one
/// [`Check::error`] with this name, message and rule.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    name: String,
    message: String,
    rule: Rule,
}

impl SceneError {
    /// The error check `name` would report: `error` as its message.
    pub fn new(name: impl Into<String>, error: &dyn std::fmt::Display, rule: Rule) -> Self {
        SceneError {
            name: name.into(),
            message: error.to_string(),
            rule,
        }
    }
    /// The check the report shows.
    pub fn into_check(self) -> Check {
        Check::error(self.name, &self.message, self.rule)
    }
}

/// What a stage of a scene returns.
pub type SceneResult<T> = Result<T, SceneError>;

/// `?` for a scene stage: an error becomes the [`SceneError`] of check `name`.
pub trait OrCheck<T> {
    /// `Err(e)` → `SceneError::new(name, &e, rule)`.
    ///
    /// # Errors
    /// The scene error of check `name` when `self` is an error.
    fn or_check(self, name: impl Into<String>, rule: Rule) -> SceneResult<T>;
}

impl<T, E: std::fmt::Display> OrCheck<T> for Result<T, E> {
    fn or_check(self, name: impl Into<String>, rule: Rule) -> SceneResult<T> {
        self.map_err(|e| SceneError::new(name, &e, rule))
    }
}

/// A named, documented validation case.
///
/// `run` computes only what the scene needs (a hydrostatics scene starts no
/// MD; an MD scene asks only for its observables) and must be a pure
/// function of the scene's parameters and seed: the harness runs scenes in
/// parallel and every result must be identical whatever the thread count.
///
/// A scene implements [`meta`](Scene::meta) and [`run`](Scene::run); the
/// other methods read fields of the meta.
pub trait Scene: Send + Sync {
    /// Identity, cost and parameters.
    fn meta(&self) -> SceneMeta;
    /// Compute and compare.
    fn run(&self, ctx: &SceneContext) -> SceneOutput;
    /// [`SceneMeta::name`].
    fn name(&self) -> &'static str {
        self.meta().name
    }
    /// [`SceneMeta::description`].
    fn description(&self) -> &'static str {
        self.meta().description
    }
    /// [`SceneMeta::suites`].
    fn suites(&self) -> &'static [Suite] {
        self.meta().suites
    }
    /// [`SceneMeta::expected_seconds`].
    fn expected_seconds(&self) -> f64 {
        self.meta().expected_seconds
    }
    /// [`SceneMeta::family`].
    fn family(&self) -> Family {
        self.meta().family
    }
    /// [`SceneMeta::seed`].
    fn seed(&self) -> Option<u64> {
        self.meta().seed
    }
    /// [`SceneMeta::parameters`].
    fn parameters(&self) -> serde_json::Value {
        self.meta().parameters
    }
}

/// One curve of a plot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Standard errors of `y` (error bars), if any.
    pub err: Option<Vec<f64>>,
    /// Draw as points (true) or a line (false).
    pub points: bool,
    /// Palette index of the colour ([`crate::plot::PALETTE`], modulo its
    /// length), so that series of one state share it (MD points and the
    /// model's curve); `None`: by position among the series, like the
    /// marker and the dash, which always go by position.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub colour: Option<usize>,
}

/// A plot of a scene, written as SVG beside the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plot {
    /// File-name part and identifier, `[a-z0-9_]+`.
    pub name: String,
    /// Caption.
    pub title: String,
    /// Axis labels.
    pub x_label: String,
    /// Axis labels.
    pub y_label: String,
    /// Logarithmic axes.
    pub log_x: bool,
    /// Logarithmic axes.
    pub log_y: bool,
    /// The curves.
    pub series: Vec<Series>,
}

/// How a golden quantity is compared on the next run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum GoldenRule {
    /// Deterministic solver output at `rtol`: within `tol::solver_rel(rtol)` relative.
    Deterministic {
        /// Solver tolerance.
        rtol: f64,
    },
    /// MD statistic: within `tol::SIGMA_REGRESSION` combined standard errors.
    Statistical,
    /// Stored for information (e.g. run times); never compared.
    RecordOnly,
}

/// `[1.0, null]` → `[1.0, NaN]`: the JSON form of a column with missing
/// values (serde_json writes a non-finite f64 as `null`).
fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let v: Vec<Option<f64>> = Deserialize::deserialize(d)?;
    Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
}

/// A table column kept in golden data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Header.
    pub name: String,
    /// Values, one per row (NaN: no value, e.g. no estimate; JSON writes
    /// it as `null`, read back as NaN).
    #[serde(deserialize_with = "null_as_nan")]
    pub values: Vec<f64>,
    /// Comparison rule.
    pub rule: GoldenRule,
    /// For `Statistical`: the index of the column holding the standard errors.
    pub error_column: Option<usize>,
}

impl Column {
    /// A column whose standard errors, if any, are column `error_column`.
    pub fn new(
        name: &str,
        values: Vec<f64>,
        rule: GoldenRule,
        error_column: Option<usize>,
    ) -> Self {
        Self {
            name: name.into(),
            values,
            rule,
            error_column,
        }
    }

    /// A column without an error column.
    pub fn plain(name: &str, values: Vec<f64>, rule: GoldenRule) -> Self {
        Self::new(name, values, rule, None)
    }

    /// Append to `columns` the statistical column `name` ("key [unit]")
    /// and right after it its standard errors `errors`, the record-only
    /// column "key_err [unit]" that the first names as its error column.
    pub fn push_with_errors(
        columns: &mut Vec<Column>,
        name: &str,
        values: Vec<f64>,
        errors: Vec<f64>,
    ) {
        let error_column = columns.len() + 1;
        columns.push(Self::new(
            name,
            values,
            GoldenRule::Statistical,
            Some(error_column),
        ));
        columns.push(Self::plain(
            &Self::error_name(name),
            errors,
            GoldenRule::RecordOnly,
        ));
    }

    /// The name of the error column of `name`: "key [unit]" → "key_err [unit]".
    fn error_name(name: &str) -> String {
        match name.split_once(" [") {
            Some((key, unit)) => format!("{key}_err [{unit}"),
            None => format!("{name}_err"),
        }
    }
}

/// A quantity a scene produces and golden data pins.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum GoldenItem {
    /// A scalar, stored in `golden/<scene>.json`.
    Scalar {
        /// Key.
        name: String,
        /// Value ± standard error.
        value: super::check::Value,
        /// Comparison rule.
        rule: GoldenRule,
    },
    /// A text compared exactly (event hash), stored in `golden/<scene>.json`.
    Text {
        /// Key.
        name: String,
        /// The text.
        value: String,
    },
    /// A table (curve/profile), stored in `golden/<scene>__<name>.csv`, or
    /// `golden/<scene>.csv` when `name` is empty.
    Table {
        /// File-name part.
        name: String,
        /// The columns (equal lengths).
        columns: Vec<Column>,
    },
}

/// One point of an error-against-run-time study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorkPoint {
    /// Which output (e.g. "pressure", "f(z_Ω)").
    pub series: String,
    /// The knob (e.g. "rtol=1e-6", "1/4 of run").
    pub knob: String,
    /// The error (vs a tight reference, or the standard error).
    pub error: f64,
    /// Wall-clock seconds to reach it.
    pub seconds: f64,
}

/// What a scene returns.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneOutput {
    /// The checks, in a fixed order.
    pub checks: Vec<Check>,
    /// Plots.
    pub plots: Vec<Plot>,
    /// Quantities pinned by golden data.
    pub golden: Vec<GoldenItem>,
    /// Error against run time.
    pub work: Vec<WorkPoint>,
    /// Notes shown in the scene's section (deterministic text only).
    pub notes: Vec<String>,
    /// Files other than curve plots (disk pictures, XYZ snapshots, tables),
    /// written beside the plots as `{scene}__{name}` and linked from the report.
    #[serde(default)]
    pub artifacts: Vec<Artifact>,
}

impl SceneOutput {
    /// Push the error check of a stage that failed (nothing when it ran).
    pub fn push_stage(&mut self, stage: SceneResult<()>) {
        if let Err(e) = stage {
            self.checks.push(e.into_check());
        }
    }

    /// The value of a stage that ran; `None` after pushing its error
    /// check when it failed.
    pub fn ok<T>(&mut self, stage: SceneResult<T>) -> Option<T> {
        stage.map_err(|e| self.checks.push(e.into_check())).ok()
    }
}

/// What an [`Artifact`] holds; decides its file extension and how the
/// report links it (an SVG is shown as an image, the others as links).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ArtifactKind {
    /// An SVG picture (`.svg`), shown inline.
    Svg,
    /// Extended XYZ (`.xyz`), readable by OVITO and ASE.
    Xyz,
    /// Comma-separated data (`.csv`).
    Csv,
}

impl ArtifactKind {
    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            ArtifactKind::Svg => "svg",
            ArtifactKind::Xyz => "xyz",
            ArtifactKind::Csv => "csv",
        }
    }
}

/// A ready-made file a scene produces (its full text content).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Artifact {
    /// File-safe name, without extension (unique within the scene).
    pub name: String,
    /// Caption in the report.
    pub title: String,
    /// What it is.
    pub kind: ArtifactKind,
    /// The file's text.
    pub content: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A value column and its error column: the error column follows,
    /// named "key_err [unit]", record-only, and the first points at it.
    #[test]
    fn push_with_errors_appends_the_error_column_after_its_values() {
        let mut columns = vec![Column::plain("r [d]", vec![1.0], GoldenRule::RecordOnly)];
        Column::push_with_errors(&mut columns, "q [T_0 sqrt(T_0/m)/d]", vec![2.0], vec![0.5]);
        Column::push_with_errors(&mut columns, "tau", vec![3.0], vec![0.1]);
        let names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "r [d]",
                "q [T_0 sqrt(T_0/m)/d]",
                "q_err [T_0 sqrt(T_0/m)/d]",
                "tau",
                "tau_err"
            ]
        );
        assert_eq!(columns[1].error_column, Some(2));
        assert_eq!(columns[3].error_column, Some(4));
        assert_eq!(columns[1].rule, GoldenRule::Statistical);
        assert_eq!(columns[2].rule, GoldenRule::RecordOnly);
        assert_eq!((columns[2].values[0], columns[2].error_column), (0.5, None));
    }
}
