//! The two ways a run can go wrong, and the exit code each maps to.
//!
//! Bad input (a malformed or invalid TOML, an unknown stage, an unwritable out
//! dir) is the user's to fix and exits 2 before anything is written; a stage
//! that fails while computing exits 1 and leaves previous results in place.

use std::fmt;
use std::path::PathBuf;

/// One precise complaint about the input: which file, which field, which rule.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError {
    pub file: Option<PathBuf>,
    pub field: Option<String>,
    pub rule: String,
}

impl InputError {
    pub fn new(rule: impl Into<String>) -> Self {
        Self {
            file: None,
            field: None,
            rule: rule.into(),
        }
    }
    pub fn in_file(
        file: impl Into<PathBuf>,
        field: Option<String>,
        rule: impl Into<String>,
    ) -> Self {
        Self {
            file: Some(file.into()),
            field,
            rule: rule.into(),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}: ", file.display())?;
        }
        if let Some(field) = &self.field {
            write!(f, "field `{field}`: ")?;
        }
        write!(f, "{}", self.rule)
    }
}

impl std::error::Error for InputError {}

/// Any error of a pipeline command.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    #[error("{0}")]
    Input(#[from] InputError),
    #[error("{0:#}")]
    Failed(#[from] anyhow::Error),
}

impl PipelineError {
    /// 2 for input the user must fix, 1 for a failed computation.
    pub fn exit_code(&self) -> i32 {
        match self {
            PipelineError::Input(_) => 2,
            PipelineError::Failed(_) => 1,
        }
    }
}
