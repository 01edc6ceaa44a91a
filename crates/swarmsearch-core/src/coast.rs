//! Quiet seconds: most vehicle-seconds are a straight run between events (a turn every TBHC, a
//! boundary, an object coming within sensor range). After each full step, a searching vehicle
//! works out how many following seconds are *certainly* uneventful — no target or obstacle can
//! be within sensor range at their start, no move can reach the edge band or a rock — and in
//! those seconds it only moves ("coasts"). The arithmetic of a coasting second is exactly that of
//! a full one (the same additions in the same order), so results are bit-identical to stepping
//! every second in full (`Stepping::Plain`, the reference, tested against this on many seeds).

use crate::behavior::Rules;
use crate::vehicle::{Mode, Vehicle};
use crate::world::World;

/// How the replication loop steps vehicles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stepping {
    /// Every check every second: the reference.
    Plain,
    /// Skip the checks in seconds proven quiet.
    Quiet,
}

/// Safety margin against rounding in the bounds, m.
const EPS: f64 = 1e-7;

/// Moves j = 1, 2, ... along `d` (per move) from `x` that stay strictly inside (lo, hi).
#[inline]
fn moves_inside(x: f64, d: f64, lo: f64, hi: f64) -> f64 {
    if d > 0.0 {
        ((hi - EPS - x) / d).floor()
    } else if d < 0.0 {
        ((x - lo - EPS) / -d).floor()
    } else {
        f64::INFINITY
    }
}

impl Vehicle {
    /// Whether second `t` is a quiet second for this vehicle.
    #[inline]
    pub fn quiet_at(&self, t: u32) -> bool {
        t <= self.quiet_until && !self.yield_next
    }

    /// A quiet second: the clock, one straight move and the heading-change check — all that a full
    /// second does when nothing is met (drive with one sub-step, then the TBHC check).
    #[inline]
    pub fn coast(&mut self, rules: &Rules) {
        self.clock += 1;
        let (nx, ny) = self.ahead(self.heading, self.speed / rules.substeps as f64);
        self.px = self.x;
        self.py = self.y;
        self.x = nx;
        self.y = ny;
        self.free_s += 1;
        if self.heading_change_due(rules) {
            self.mode = Mode::PositionCheck { waited: 0 };
            self.quiet_until = 0;
        }
    }

    /// After a full second `t`: the last second of the quiet run that follows (t if none).
    pub fn plan_quiet(&mut self, t: u32, w: &World, rules: &Rules) {
        self.quiet_until = t;
        if !matches!(self.mode, Mode::Search) || rules.substeps != 1 || self.missed.is_some() {
            return;
        }
        let v = self.speed;
        let (dx, dy) = (self.heading.x * v, self.heading.y * v);
        // the post-move position after j moves stays clear of the edge band (chk_bnd_area)
        let lane = &w.field.lane;
        let (lo, hi) = lane.zone(self.zone);
        let b = lane.band;
        let mut j = moves_inside(self.x, dx, b, lane.width - b).min(moves_inside(self.y, dy, lo + b, hi - b));
        // the sensing position of second t + j (after j - 1 moves) is out of range of every target
        let nearest = w.field.target_clearance.at(self.x, self.y);
        j = j.min(1.0 + ((nearest - rules.sensor_r - EPS) / v).floor());
        // ... and of every obstacle point (the sector ignored), and no move reaches a rock's circle
        if !w.obstacles.is_empty() {
            let gap = w.obstacles.clearance.at(self.x, self.y);
            j = j.min(1.0 + ((gap - rules.obstacle_r - EPS) / v).floor()).min(((gap - EPS) / v).floor());
        }
        if j >= 1.0 {
            self.quiet_until = t + j.min(1e6) as u32;
        }
    }
}
