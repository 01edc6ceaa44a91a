//! What every model shares: geometry primitives, grids, random streams, the scenario reader and
//! its errors, vehicle motion (kinematics, navigation error) as pure functions on plain state,
//! the Monte Carlo chunk runner and the output table type. Nothing here knows a model.

pub mod bits;
pub mod moves;
pub mod csv;
pub mod error;
pub mod geometry;
pub mod grid;
pub mod kind;
pub mod kinematics;
pub mod lanes;
pub mod math;
pub mod montecarlo;
pub mod navigation;
pub mod polygon;
pub mod reader;
pub mod respond;
pub mod rng;
pub mod segment;
pub mod table;
pub mod trig;
