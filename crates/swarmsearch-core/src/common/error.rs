//! Errors: a scenario that fails validation lists every problem at once.

use std::fmt;

/// One thing wrong with a scenario: the field's dotted path, the value found and what is allowed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Problem {
    pub path: String,
    pub value: String,
    pub allowed: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: expected {}", self.path, self.value, self.allowed)
    }
}

/// Every problem found in a scenario.
#[derive(Debug, Clone, thiserror::Error)]
pub struct ScenarioError {
    pub problems: Vec<Problem>,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "invalid scenario ({} problem(s)):", self.problems.len())?;
        for p in &self.problems {
            writeln!(f, "  - {p}")?;
        }
        Ok(())
    }
}

impl ScenarioError {
    pub fn single(path: &str, value: impl Into<String>, allowed: impl Into<String>) -> Self {
        ScenarioError {
            problems: vec![Problem { path: path.into(), value: value.into(), allowed: allowed.into() }],
        }
    }
}
