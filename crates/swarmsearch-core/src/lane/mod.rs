//! The surf-zone approach lane (thesis II.C, III.C, IV, V.A, V.C): vehicles released from the
//! seaward corners transit to their zones and search them at random (or mow them), classify
//! what their sensor meets, and circumnavigate and map obstacles.
//!
//! Bottom to top: `spec` reads the scenario (it depends on `common` and the sensor's own reader
//! only); `rules` compiles it, one part per concern; `lane` and `area` are the lane's geometry,
//! `world` a replication's shared state. Each concern is one folder or file holding its rules,
//! its work and its bound for the event engine: `sensor` (the target sensor), `obstacles` (rocks,
//! shapes, the obstacle sensor, estimates), `motion` (how a vehicle moves), `policy` (the search
//! plans), `avoidance`. `vehicle` is one vehicle's mode machine over them; `events` the event
//! engine and `replication` the loops; `metrics`, `trace` and `coverage` the output tables.

pub mod area;
pub mod avoidance;
pub mod comms;
pub mod coverage;
pub mod events;
#[allow(clippy::module_inception)] // the Lane type, in the file of its name (lane/lane.rs)
pub mod lane;
pub mod lateral;
pub mod metrics;
pub mod motion;
pub mod obstacles;
pub mod policy;
pub mod replication;
pub mod risk;
pub mod rules;
pub mod sensor;
pub mod spec;
pub mod stuck;
pub mod trace;
pub mod vehicle;
pub mod world;
