//! The motion model's data: its rules (speeds, sub-steps, the kinematic model) and a vehicle's
//! continuous state beyond the ideal one. Imports no runtime module: the vehicle holds
//! `Dynamics`, and every layer reads `MotionRules` through `Rules`.

use crate::common::kinematics::{KinModel, Kinematics};
use crate::lane::motion::current::Current;
use crate::lane::spec::{Scenario, Transit};

/// A move may end this far outside the lane (rounding), m.
pub(crate) const MOVE_EPS: f64 = 1e-9;

/// A vehicle's continuous state beyond the ideal model: its true heading and navigation errors.
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// True heading, rad (the vehicle's `heading` is the commanded one).
    pub psi: f64,
    pub nav: crate::common::navigation::Nav,
    /// The end of the move this second, computed ahead with other vehicles' (the engine's
    /// lane/events/ahead.rs), keyed on the move's inputs: no model state.
    pub ahead: crate::common::moves::Ahead,
}

/// How vehicles move: their speeds, sub-steps and kinematic model.
#[derive(Debug, Clone)]
pub struct MotionRules {
    pub transit: Transit,
    pub transit_speed: f64,
    pub search_speed: f64,
    /// Sub-steps per second (set_env: no_subst).
    pub substeps: u32,
    /// Kinematic model constants (common/kinematics.rs).
    pub kinematics: Kinematics,
    /// Non-ideal kinematics or any navigation error: vehicles carry `Dynamics`.
    pub dynamic: bool,
    /// A force acting on every vehicle (current.rs), or none.
    pub force: Force,
}

/// What moves a vehicle besides its own command.
#[derive(Debug, Clone)]
pub enum Force {
    /// Still water (the thesis).
    Still,
    /// A current (issue #25; current.rs).
    Current(Box<Current>),
}

impl MotionRules {
    pub fn new(sc: &Scenario) -> MotionRules {
        MotionRules {
            transit: sc.fleet.transit,
            transit_speed: sc.fleet.transit_speed_mps,
            search_speed: sc.fleet.search_speed_mps,
            substeps: sc.substeps(),
            kinematics: Kinematics::new(&sc.kinematics),
            dynamic: sc.kinematics.model != KinModel::Ideal || sc.navigation.any_error(),
            force: if sc.current.flows() {
                let fastest = sc.fleet.transit_speed_mps.max(sc.fleet.search_speed_mps);
                Force::Current(Box::new(Current::new(&sc.current, sc.lane.length_m, sc.substeps(), fastest)))
            } else {
                Force::Still
            },
        }
    }

    /// Whether a vehicle's motion can be replayed by the event engine (lane/events/quiet.rs):
    /// ideal kinematics and exact navigation, so that its moves go along its commanded heading.
    /// A current keeps a run straight between its updates where it is uniform (current.rs).
    #[inline]
    pub fn coasts(&self) -> bool {
        !self.dynamic && match &self.force {
            Force::Still => true,
            Force::Current(c) => c.uniform(),
        }
    }

    /// The most a vehicle moving at `speed` is displaced in a second (the avoidance sweep's
    /// bound, lane/events/sweep.rs): its speed, and the water's.
    #[inline]
    pub fn reach(&self, speed: f64) -> f64 {
        match &self.force {
            Force::Still => speed,
            Force::Current(c) => speed + c.max_speed(),
        }
    }

    /// Whether a second's motion is one move, so that a quiet run is a straight run of equal
    /// moves (the planner's condition, lane/events/quiet.rs).
    #[inline]
    pub fn straight_runs(&self) -> bool {
        self.substeps == 1
    }
}
