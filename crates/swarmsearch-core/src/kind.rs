//! The scenario kinds: a document's top-level `kind` key picks the model that reads and runs it.

use crate::common::error::ScenarioError;
use crate::land::spec::LandScenario;
use crate::lane::spec::Scenario;
use serde_json::Value;
use std::path::Path;

pub use crate::common::kind::KINDS;

/// A scenario of either kind, chosen by the top-level `kind` key (absent: the lane).
#[derive(Debug, Clone)]
pub enum AnyScenario {
    Lane(Box<Scenario>),
    Land(Box<LandScenario>),
}

impl AnyScenario {
    pub fn from_value(doc: &Value, base_dir: &Path) -> Result<AnyScenario, ScenarioError> {
        if doc.get("kind").and_then(Value::as_str) == Some("land-puca") {
            LandScenario::from_value(doc).map(|s| AnyScenario::Land(Box::new(s)))
        } else {
            // the lane's reader accepts kind = "lane" and reports any other kind
            Scenario::from_value(doc, base_dir).map(|s| AnyScenario::Lane(Box::new(s)))
        }
    }

    pub fn from_json_str(text: &str, base_dir: &Path) -> Result<AnyScenario, ScenarioError> {
        let v: Value = serde_json::from_str(text).map_err(|e| ScenarioError::single("(document)", e.to_string(), "valid JSON"))?;
        AnyScenario::from_value(&v, base_dir)
    }

    pub fn to_json_value(&self) -> Value {
        match self {
            AnyScenario::Lane(s) => s.to_json_value(),
            AnyScenario::Land(s) => s.to_json_value(),
        }
    }
}
