//! How a vehicle moves (chapter IV): the moves of a second, ideal (`try_move`: straight along
//! the commanded heading) or controlled through the kinematic model with navigation error
//! (`dynamics.rs`: `Vehicle::try_drive`, the true heading, the position fix); `model.rs` holds
//! their rules and a vehicle's state beyond the ideal, and imports no runtime module. Every displacement
//! of a vehicle is made here; a force acting on every vehicle (a current) would be one more
//! term of these moves, in its own file beside `dynamics.rs`.

pub mod dynamics;
pub mod model;

pub use model::{Dynamics, MotionRules};
pub(crate) use model::MOVE_EPS;

use crate::common::geometry::Heading;
use crate::lane::vehicle::Vehicle;
use crate::lane::world::World;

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
