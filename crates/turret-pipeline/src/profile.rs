//! The profiles a stage runs under: quick (CI), full (the default) and
//! study (a large design meant for a cluster).

use serde::{Deserialize, Serialize};

use crate::error::InputError;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    Quick,
    Full,
    /// A stage's large design, meant for a cluster: run only when named, and
    /// only by a stage that declares `[profiles.study]`.
    Study,
}

impl Profile {
    pub fn as_str(self) -> &'static str {
        match self {
            Profile::Quick => "quick",
            Profile::Full => "full",
            Profile::Study => "study",
        }
    }
}

impl std::str::FromStr for Profile {
    type Err = InputError;
    fn from_str(s: &str) -> Result<Self, InputError> {
        match s {
            "quick" => Ok(Profile::Quick),
            "full" => Ok(Profile::Full),
            "study" => Ok(Profile::Study),
            other => Err(InputError::new(format!(
                "unknown profile `{other}` (expected `quick`, `full` or `study`)"
            ))),
        }
    }
}
