//! swarmsearch-core: the Monte Carlo engine of swarmsearch, a simulator of fleets of small
//! autonomous search vehicles (the "BUGS" of Starr, NPS 1997) that find and classify mines on a
//! surf-zone approach lane (`lane`) or pick up UXO on a fenced land field (`land`). Pure Rust;
//! the Python package drives it through a thin binding.
//!
//! Each model: spec (the scenario, read and validated) -> Model (compiled rules and field) ->
//! replications (vehicles stepping once a second through their mode machine) -> metrics (the
//! output tables). `common` holds what both models share; `kind` picks the model of a document.

pub mod common;
pub mod kind;
pub mod land;
pub mod lane;

pub use common::error::{Problem, ScenarioError};
pub use common::table::Table;
pub use kind::AnyScenario;
pub use lane::metrics::ReplicationSummary;
pub use lane::replication::Model;
pub use lane::spec::Scenario;
