//! Errors of the harness.
use crate::InvalidParameter;

/// Why the harness failed (as opposed to a check failing, which is a verdict).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HarnessError {
    /// An input outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// A scene name that is not in the registry.
    #[error("unknown scene {name:?}: run `validate scenes` for the list")]
    UnknownScene {
        /// The name given.
        name: String,
    },
    /// A file could not be read or written.
    #[error("i/o error on {path}: {message}")]
    Io {
        /// The file involved.
        path: String,
        /// The underlying error's message.
        message: String,
    },
    /// A golden table column without a unit in its name (`name [unit]`):
    /// refused before anything is written.
    #[error(
        "golden table {table:?} of scene {scene}: column {column:?} has no unit; name it `{column} [unit]` (`[1]` for a pure number)"
    )]
    ColumnWithoutUnit {
        /// The scene.
        scene: String,
        /// The table.
        table: String,
        /// The column.
        column: String,
    },
    /// A golden file exists but cannot be parsed.
    #[error("corrupt golden file {path}: {message}")]
    CorruptGolden {
        /// The file involved.
        path: String,
        /// What is wrong with it.
        message: String,
    },
    /// The declarations of known findings (golden/findings.toml) or their
    /// pins are unusable: the file, the entry and what is wrong.
    #[error("{path}: {entry}: {message}")]
    BadFindings {
        /// The declarations or pins file.
        path: String,
        /// Which entry (`finding 2 (scene …, check …)`), or `file`.
        entry: String,
        /// What is wrong with it.
        message: String,
    },
    /// A plot could not be drawn.
    #[error("plot {path}: {message}")]
    Plot {
        /// The SVG file.
        path: String,
        /// The backend's message.
        message: String,
    },
}

impl HarnessError {
    /// True when the error is the caller's input (exit code 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(
            self,
            HarnessError::Invalid(_)
                | HarnessError::UnknownScene { .. }
                | HarnessError::BadFindings { .. }
        )
    }

    /// The offending input, when the error is one.
    pub fn invalid_parameter(&self) -> Option<&InvalidParameter> {
        match self {
            HarnessError::Invalid(p) => Some(p),
            _ => None,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, e: impl std::fmt::Display) -> Self {
        HarnessError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}
