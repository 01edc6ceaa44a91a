//! The land scenario compiled into the constants a vehicle's second reads.

use crate::common::math;
use super::spec::{AvoidancePolicy, BiasReset, BoundaryPolicy, LandScenario};

/// The scenario compiled into step constants (radians, metres per second).
#[derive(Debug, Clone)]
pub struct Rules {
    pub step: f64,
    /// Metres per second while carrying (IV.B: transit speed).
    pub carry_step: f64,
    pub pickup_s: u32,
    pub drop_s: u32,
    pub vehicle_radius: f64,
    pub turn_range: f64,
    pub tbhc: u32,
    pub target_radius: f64,
    pub detection_p: f64,
    pub obstacle_radius: f64,
    pub sector_cos: f64,
    pub boundary: BoundaryPolicy,
    pub fence_back_up: f64,
    pub fence_turn: f64,
    pub fence_forward: f64,
    pub fence_reset_bias: bool,
    pub bias_reset: BiasReset,
    pub avoidance: AvoidancePolicy,
    pub avoid_turn: f64,
    pub avoid_forward: f64,
    pub avoid_back_up: f64,
    pub rotate: f64,
}

impl Rules {
    pub fn new(sc: &LandScenario) -> Rules {
        Rules {
            step: sc.fleet.speed_mps,
            carry_step: sc.fleet.speed_mps * sc.fleet.carry_speed_ratio,
            pickup_s: sc.fleet.pickup_s,
            drop_s: sc.fleet.drop_s,
            vehicle_radius: sc.fleet.vehicle_radius_m,
            turn_range: sc.search.turn_range_deg.to_radians(),
            tbhc: sc.search.tbhc_s,
            target_radius: sc.sensor.target_radius_m,
            detection_p: sc.sensor.detection_p,
            obstacle_radius: sc.sensor.obstacle_radius_m,
            sector_cos: math::cos(sc.sensor.obstacle_sector_deg.to_radians()),
            boundary: sc.boundary.policy,
            fence_back_up: sc.boundary.back_up_m,
            fence_turn: sc.boundary.turn_deg.to_radians(),
            fence_forward: sc.boundary.forward_m,
            fence_reset_bias: sc.boundary.reset_bias,
            bias_reset: sc.boundary.bias_reset,
            avoidance: sc.avoidance.policy,
            avoid_turn: sc.avoidance.turn_deg.to_radians(),
            avoid_forward: sc.avoidance.forward_m,
            avoid_back_up: sc.avoidance.back_up_m,
            rotate: sc.avoidance.rotate_deg.to_radians(),
        }
    }
}
