//! Release and transit (II.C; init_veh, chk_zone): a vehicle leaves its seaward corner at its
//! release time, drives to its zone at transit speed sensing nothing, and enters it.

use crate::common::math;
use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use crate::lane::rules::Rules;
use crate::lane::spec::Transit;
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::World;
use crate::lane::lane::Corner;

impl Vehicle {
    /// Leave the release corner: aim for the zone (the program: straight up the lane's edge).
    pub(crate) fn release(&mut self, w: &World, rules: &Rules, rng: &mut Stream) {
        self.mode = Mode::Transit;
        if rules.motion.transit == Transit::RandomHeading {
            // aim at a uniform point of the zone's seaward boundary (II.C text)
            let (lo, _) = w.field.lane.zone(self.assignment.zone);
            let (x0, x1) = w.field.lane.zone_entry[self.assignment.zone];
            let tx = rng.range(x0, x1);
            let (dx, dy) = (tx - self.pose.x, lo - self.pose.y);
            if dx != 0.0 || dy != 0.0 {
                self.pose.heading = Heading::from_angle(math::atan2(dy, dx));
            }
        }
        self.assignment.transit_heading = self.pose.heading;
        if !rules.obstacles.shared_map {
            self.memory.mapped = vec![0; w.obstacles.count().div_ceil(64)];
        }
    }

    /// Transit to the zone at transit speed, sensing no target. The program drives through
    /// rocks; here the vehicle slides round them (`transit_detour`).
    pub(crate) fn drive_transit(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        let len = self.pose.speed / rules.motion.substeps as f64;
        let mut moved = false;
        for _ in 0..rules.motion.substeps {
            // a polygon's edges are slid along as rocks are (the rectangle's side is straight up)
            if !w.obstacles.is_empty() || w.field.lane.shaped() {
                self.pose.heading = self.transit_detour(len, w);
            }
            if !self.try_move(self.move_len(len), w) {
                return moved;
            }
            moved = true;
            if self.assignment.plan.arrived(self.pose.y, || self.belief().1, w.field.lane.zone(self.assignment.zone).0) {
                self.enter_zone(rules, rng);
                return moved;
            }
        }
        moved
    }

    /// The transit heading if its step is free, else the nearest free heading turning away from
    /// the lane's edge (then toward it) in 15 deg steps, up to 90 deg off: a vehicle slides round
    /// rocks. In a pocket (nothing free within 90 deg: an obstacle against the lane's or a
    /// polygon's edge, a wire's V with the edge) it follows the wall out (issue #27), keeping the
    /// obstacle on its edge's side — each step the first free heading from 90 deg toward that
    /// side of its last one, sweeping away from it — until the transit heading is free again
    /// farther along it than where the pocket stopped it (else it would drive back in).
    fn transit_detour(&mut self, len: f64, w: &World) -> Heading {
        let area = &w.field.lane.area;
        let (x, y) = (self.pose.x, self.pose.y);
        let free = |h: Heading| {
            let (nx, ny) = (x + h.x * len, y + h.y * len);
            area.contains(nx, ny) && !w.obstacles.blocks(x, y, nx, ny)
        };
        let away = self.detour_step();
        let t = self.assignment.transit_heading;
        let progress = x * t.x + y * t.y;
        if self.wall.backout > 0 {
            // out once the transit heading is free beyond where the pocket stopped it
            if progress > self.wall.transit_hit && free(t) {
                self.wall.backout = 0;
                return self.assignment.transit_heading;
            }
            // the wall on the edge's side: from 90 deg toward it, the first free heading away from
            // it; free as the move itself judges it (`try_move`: the lane's edge within MOVE_EPS)
            let follows = |h: Heading| {
                let (nx, ny) = (x + h.x * len, y + h.y * len);
                !area.beyond(nx, ny, crate::lane::motion::MOVE_EPS) && !w.obstacles.blocks(x, y, nx, ny)
            };
            let last = self.pose.heading;
            for k in 0..24 {
                let h = last.rotated(away * (k as f64 - 6.0));
                if follows(h) {
                    return h;
                }
            }
            return self.assignment.transit_heading;
        }
        for k in 0..=12 {
            for dir in [away, -away] {
                let h = self.assignment.transit_heading.rotated(dir * k as f64);
                if free(h) {
                    if k > 6 {
                        // a pocket: follow its wall out from here
                        self.wall.backout = 1;
                        self.wall.transit_hit = progress;
                    }
                    return h;
                }
            }
        }
        self.assignment.transit_heading
    }

    /// The detour's 15 deg step, turning away from the lane's edge the vehicle was released at.
    #[inline]
    fn detour_step(&self) -> f64 {
        match self.assignment.corner {
            Corner::Left => -std::f64::consts::PI / 12.0,
            Corner::Right => std::f64::consts::PI / 12.0,
        }
    }

    /// Whether `transit_detour` leaves the heading as it is for as long as its step is free: no
    /// pocket's wall being followed out, and the heading its first candidate (the transit
    /// heading turned by 0 steps). A quiet run's question (lane/events/quiet.rs).
    pub(crate) fn transits_on(&self) -> bool {
        self.wall.backout == 0 && self.pose.heading == self.assignment.transit_heading.rotated(self.detour_step() * 0.0)
    }

    /// Zone entry: search speed, the dispersal heading, the clock restarted (chk_zone).
    fn enter_zone(&mut self, rules: &Rules, rng: &mut Stream) {
        self.mode = Mode::Disperse;
        self.pose.speed = rules.motion.search_speed;
        self.clock.s = 1;
        let (pose, dynamics) = (&self.pose, &self.dynamics);
        if let Some(h) = self.assignment.plan.enter(|| crate::lane::motion::dynamics::believed(pose, dynamics)) {
            // lawnmower: straight on to the first leg; spiral: to its start; no dispersal
            self.pose.heading = h;
            self.mode = Mode::Search;
            return;
        }
        self.pose.heading = rules.search.dispersal_heading(self.assignment.corner, rng);
    }

}
