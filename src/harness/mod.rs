//! The validation harness: scenes, checks, verdicts, golden data, report.
//!
//! | module | what |
//! |---|---|
//! | [`scene`] | the [`Scene`] trait (extension point), suites, families, what a scene returns |
//! | [`check`] | [`Check`]: measured ± error vs reference ± error from a [`Source`], under a [`Rule`], with an [`Outcome`] |
//! | [`golden`] | golden files with provenance: write (bless only), read, compare |
//! | [`findings`] | declared findings (golden/findings.toml) and their pins (golden/findings_pins.json) |
//! | [`declared`] | what a declaration does to a verdict (FINDING, CHANGED, REGRESSION), blessing pins |
//! | [`runner`] | parallel, order-preserving execution with timing and golden comparison |
//! | [`report`] | markdown verdict, JSON, volatile-part stripping |
//! | [`plot`] | SVG plots (plotters) and their CSV data |
//! | [`provenance`] | commit, rustc, CPU, date |
pub mod check;
pub mod declared;
mod error;
pub mod findings;
pub mod golden;
pub mod migrate;
pub mod plot;
pub mod provenance;
pub mod report;
pub mod runner;
pub mod scene;

pub use check::{Check, Declared, Deviation, Measured, Outcome, Reference, Rule, Source, Value};
pub use error::HarnessError;
pub use report::Report;
pub use runner::{SceneInfo, SceneRun};
pub use scene::{
    Artifact, ArtifactKind, Column, Family, GoldenItem, GoldenRule, Plot, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Suite, WorkPoint,
};
