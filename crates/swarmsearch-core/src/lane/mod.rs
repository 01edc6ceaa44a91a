//! The surf-zone approach lane (thesis II.C, III.C, IV, V.A, V.C): vehicles released from the
//! seaward corners transit to their zones and search them at random (or mow them), classify
//! what their sensor meets, and circumnavigate and map obstacles.
//!
//! `spec` reads the scenario (it depends on `common` only); `area` and `zones` are the lane's
//! geometry; `world`, `obstacles`, `sensor` and `avoidance` the replication's shared state and
//! the rules that read it; `policy` the search plans; `vehicle` one vehicle's mode machine;
//! `replication` the main loop; `metrics` and `trace` the output tables; `coverage` the swept-cell maps.

pub mod area;
pub mod avoidance;
pub mod coverage;
pub mod events;
#[allow(clippy::module_inception)] // the Lane type, in the file of its name (lane/lane.rs)
pub mod lane;
pub mod motion;
pub mod metrics;
pub mod obstacles;
pub mod policy;
pub mod replication;
pub mod rules;
pub mod sensor;
pub mod spec;
pub mod trace;
pub mod vehicle;
pub mod world;
