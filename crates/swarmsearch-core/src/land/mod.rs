//! The land UXO field, pick-up-and-carry-away (PUCA; thesis II.B, II.D, III.A, III.B, V.B):
//! a fenced 30 m square, point targets carried to a pile at the centre, point obstacles.
//! Shares the engine's reader, random streams, `Heading` and error types with the lane.

pub mod field;
pub mod replication;
pub mod scenario;
pub mod vehicle;

pub use replication::{LandModel, LandReplication, LandTrace, TargetOutcome};
pub use scenario::LandScenario;

use crate::error::ScenarioError;
use crate::scenario::Scenario;
use serde_json::Value;
use std::path::Path;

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
