//! Search policies.

pub mod lawnmower;
