//! swarmsearch-core: the Monte Carlo engine of swarmsearch, a simulator of fleets of small
//! autonomous search vehicles (the "BUGS" of Starr, NPS 1997) that find and classify mines on a
//! surf-zone approach lane. Pure Rust; the Python package drives it through a thin binding.
//!
//! scenario -> Model (compiled rules and field) -> replications (vehicles stepping once a
//! second through their mode machine) -> metrics.

pub mod avoidance;
pub mod behavior;
pub mod coast;
pub mod error;
pub mod field;
pub mod grid;
pub mod kinematics;
pub mod land;
pub mod lawnmower;
pub mod mapping;
pub mod metrics;
pub mod montecarlo;
pub mod navigation;
pub mod obstacles;
pub mod reader;
pub mod replication;
pub mod rng;
pub mod scenario;
pub mod sensor;
pub mod targets;
pub mod trace;
pub mod transit;
pub mod vehicle;
pub mod world;

pub use error::{Problem, ScenarioError};
pub use metrics::Replication;
pub use replication::Model;
pub use scenario::Scenario;
