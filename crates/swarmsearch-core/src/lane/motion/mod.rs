//! How a vehicle moves (chapter IV): the moves of a second, ideal (`try_move`: straight along
//! the commanded heading) or controlled through the kinematic model with navigation error
//! (`dynamics.rs`: `Vehicle::try_drive`, the true heading, the position fix). Every displacement
//! of a vehicle is made here; a force acting on every vehicle (a current) would be one more
//! term of these moves, in its own file beside `dynamics.rs`.

pub mod dynamics;

use crate::common::geometry::Heading;
use crate::common::kinematics::{KinModel, Kinematics};
use crate::lane::spec::{Scenario, Transit};
use crate::lane::vehicle::Vehicle;
use crate::lane::world::World;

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
        }
    }

    /// Whether a vehicle's motion can be replayed by the event engine (lane/events/quiet.rs):
    /// ideal kinematics and exact navigation, so that its moves go along its commanded heading.
    /// A force acting on vehicles would say here whether it keeps a run straight.
    #[inline]
    pub fn coasts(&self) -> bool {
        !self.dynamic
    }

    /// Whether a second's motion is one move, so that a quiet run is a straight run of equal
    /// moves (the planner's condition, lane/events/quiet.rs).
    #[inline]
    pub fn straight_runs(&self) -> bool {
        self.substeps == 1
    }
}

/// A move may end this far outside the lane (rounding), m.
pub(crate) const MOVE_EPS: f64 = 1e-9;

impl Vehicle {
    /// Where a step of `len` along `h` would take the vehicle.
    #[inline]
    pub(crate) fn ahead(&self, h: Heading, len: f64) -> (f64, f64) {
        (self.pose.x + h.x * len, self.pose.y + h.y * len)
    }

    /// Move `len` along the heading unless that leaves the lane or enters a rock's circle
    /// (the program lets vehicles do both); returns whether it moved.
    pub(crate) fn try_move(&mut self, len: f64, w: &World) -> bool {
        let (nx, ny) = self.ahead(self.pose.heading, len);
        if w.field.lane.area.beyond(nx, ny, MOVE_EPS) || w.obstacles.blocks(self.pose.x, self.pose.y, nx, ny) {
            return false;
        }
        self.pose.px = self.pose.x;
        self.pose.py = self.pose.y;
        self.pose.x = nx;
        self.pose.y = ny;
        self.sync_heading();
        true
    }
}
