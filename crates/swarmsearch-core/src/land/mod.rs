//! The land UXO field, pick-up-and-carry-away (PUCA; thesis II.B, II.D, III.A, III.B, V.B):
//! a fenced 30 m square, point targets carried to a pile at the centre, point obstacles.
//! Shares the engine's reader, random streams, `Heading` and error types with the lane.

pub mod field;
pub mod metrics;
pub mod replication;
pub mod rules;
pub mod spec;
pub mod trace;
pub mod vehicle;
pub mod world;

pub use metrics::{LandReplication, TargetOutcome};
pub use replication::LandModel;
pub use spec::LandScenario;
pub use trace::LandTrace;
