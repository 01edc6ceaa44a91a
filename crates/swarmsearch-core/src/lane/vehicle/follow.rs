//! Wall following (issue #15): mapping any obstacle's shape, and escape from pockets.
//!
//! In the spirit of the thesis's circumnavigation (III.C, Fig. 3.8: turn left off the obstacle,
//! then right toward it, so that it stays on the right), the vehicle keeps the obstacle's nearest
//! point within the +-45 deg sector about its right-hand side: it heads along the tangent,
//! turned up to 45 deg toward the obstacle when farther than half the obstacle sensor's radius
//! and away when nearer; a blocked step turns it left 30 deg. The points sensed on the way are
//! the estimate (lane/obstacles/estimate.rs). Mapping ends when the heading has turned a full loop (back
//! near the start), or partly mapped at the lane's edge, or abandoned after
//! `obstacles.max_mapping_s`.
//!
//! Escape (Bug2-like): a searching vehicle that has made no net progress (within
//! `escape_radius_m` of one point for `escape_after_s`) follows the nearest obstacle's wall until
//! it is twice that radius from where it began, or for `escape_after_s` at most.

use crate::common::math;
use crate::common::geometry::Heading;
use crate::common::segment::d2;
use crate::lane::obstacles::estimate::estimate;
use crate::lane::rules::Rules;
use crate::lane::motion::model::MOVE_EPS;
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::{RockNews, RockOutcome, World};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

/// Sensed points kept per mapping (they are at least 0.1 m apart).
const MAX_TRAIL: usize = 4096;
/// A blocked step turns the vehicle left by this, rad.
const BLOCKED_TURN: f64 = PI / 6.0;
/// The anchor of the pocket check is unset (set at the next check).
pub const NO_ANCHOR: u32 = u32::MAX;

/// One wall following: the obstacle, why, and how far round.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Follow {
    pub ob: u32,
    /// Escaping a pocket (not mapping).
    pub escape: bool,
    pub start: (f64, f64),
    pub since: u32,
    /// Net heading change so far, rad (clockwise negative: the obstacle is on the right).
    pub turned: f64,
    /// Seconds reporting after the loop closed (TC); 0 while following.
    pub report: u32,
}

fn wrap(a: f64) -> f64 {
    let a = a.rem_euclid(TAU);
    if a > PI { a - TAU } else { a }
}

impl Vehicle {
    /// First contact with an unmapped obstacle to be wall-followed: claim it and follow.
    pub(crate) fn start_follow(&mut self, ob: u32, w: &mut World) {
        w.board.rock_claimed[ob as usize] = true;
        w.tell_rock(self.id, ob, RockNews::Claimed);
        w.board.circumnavigations += 1;
        self.wall.trail.clear();
        self.mode = Mode::Follow(Follow { ob, escape: false, start: (self.pose.x, self.pose.y), since: w.board.now, turned: 0.0, report: 0 });
    }

    /// The pocket check, at the end of each stop while searching (a position check or an edge
    /// stop): returns whether an escape began.
    #[inline]
    pub(crate) fn pocket_check(&mut self, w: &World, rules: &Rules) -> bool {
        rules.obstacles.escape && self.pocket_escape(w, rules)
    }

    /// `pocket_check` where escapes are on (out of line: most scenarios have them off).
    fn pocket_escape(&mut self, w: &World, rules: &Rules) -> bool {
        let now = w.board.now;
        let (ax, ay, at) = self.wall.anchor;
        if at == NO_ANCHOR || d2((self.pose.x, self.pose.y), (ax, ay)) > rules.obstacles.escape_r * rules.obstacles.escape_r {
            self.wall.anchor = (self.pose.x, self.pose.y, now);
            return false;
        }
        if now - at < rules.obstacles.escape_s {
            return false;
        }
        self.wall.anchor = (self.pose.x, self.pose.y, NO_ANCHOR);
        match w.obstacles.nearest_obstacle(self.pose.x, self.pose.y, 3.0 * rules.obstacles.r) {
            Some(ob) => {
                self.mode = Mode::Follow(Follow { ob, escape: true, start: (self.pose.x, self.pose.y), since: now, turned: 0.0, report: 0 });
                true
            }
            None => {
                // no obstacle near: a pocket of the lane's edges; head for the zone's middle
                let (lo, hi) = w.field.lane.zone(self.assignment.zone);
                let (dx, dy) = (w.field.lane.width / 2.0 - self.pose.x, (lo + hi) / 2.0 - self.pose.y);
                if dx != 0.0 || dy != 0.0 {
                    self.pose.heading = Heading::from_angle(math::atan2(dy, dx));
                    self.sync_heading();
                }
                false
            }
        }
    }

    /// One second of wall following.
    pub(crate) fn serve_follow(&mut self, mut f: Follow, w: &mut World, rules: &Rules) -> bool {
        let now = w.board.now;
        if f.report > 0 {
            f.report += 1;
            if f.report <= rules.sensor.classify_s {
                self.mode = Mode::Follow(f);
                return false;
            }
            self.pose.heading = self.pose.heading.rotated(FRAC_PI_2);
            self.sync_heading();
            self.mode = Mode::PositionCheck { waited: 0 };
            return false;
        }
        let limit = if f.escape { rules.obstacles.escape_s } else { rules.obstacles.max_mapping_s };
        if now.saturating_sub(f.since) > limit {
            if !f.escape && w.board.rocks[f.ob as usize].mapped_s < 0 {
                w.board.rock_claimed[f.ob as usize] = false;
            }
            if !f.escape {
                w.tell_rock(self.id, f.ob, RockNews::Released);
            }
            self.mode = Mode::PositionCheck { waited: 0 };
            return false;
        }
        let len = self.pose.speed / rules.motion.substeps as f64;
        let mut moved = false;
        for _ in 0..rules.motion.substeps {
            match self.follow_step(&mut f, len, w, rules) {
                Step::Moved => moved = true,
                Step::Stuck => break,
                Step::Edge => {
                    if !f.escape {
                        self.finish_follow(&mut f, w, rules, true);
                        break;
                    }
                }
            }
            if f.escape && d2((self.pose.x, self.pose.y), f.start) >= 4.0 * rules.obstacles.escape_r * rules.obstacles.escape_r {
                self.mode = Mode::PositionCheck { waited: 0 };
                return moved;
            }
            if !f.escape && f.turned <= -(TAU + 0.1) {
                self.finish_follow(&mut f, w, rules, false);
                break;
            }
        }
        self.mode = Mode::Follow(f);
        moved
    }

    /// Sense the obstacle's nearest point, steer, and step (turning left while blocked).
    fn follow_step(&mut self, f: &mut Follow, len: f64, w: &mut World, rules: &Rules) -> Step {
        let r = rules.obstacles.r;
        let (q, d) = w.obstacles.nearest_on(f.ob, self.pose.x, self.pose.y);
        if !f.escape && d <= r && self.wall.trail.len() < MAX_TRAIL {
            let (ex, ey) = self.nav_error();
            let p = (q.0 + ex, q.1 + ey);
            if self.wall.trail.last().is_none_or(|&l| d2(l, p) >= 0.01) {
                self.wall.trail.push(p);
            }
        }
        let old = self.pose.heading;
        self.pose.heading = if d > 1.5 * r || d <= 0.0 {
            // lost it (round a corner): arc right, back toward it
            self.pose.heading.rotated(-PI / 9.0)
        } else {
            // the tangent with the obstacle on the right, turned toward it when far, away when near
            let n = Heading { x: (q.0 - self.pose.x) / (d.max(1e-12)), y: (q.1 - self.pose.y) / (d.max(1e-12)) };
            let k = (n.x * n.x + n.y * n.y).sqrt();
            let n = Heading { x: n.x / k, y: n.y / k };
            let d0 = 0.5 * r;
            n.rotated(FRAC_PI_2 - ((d - d0) / d0).clamp(-1.0, 1.0) * FRAC_PI_4)
        };
        f.turned += wrap(self.pose.heading.angle() - old.angle());
        for _ in 0..12 {
            let (nx, ny) = self.ahead(self.pose.heading, len);
            if self.try_move(len, w) {
                return Step::Moved;
            }
            if w.field.lane.area.beyond(nx, ny, MOVE_EPS) && !f.escape {
                return Step::Edge;
            }
            let old = self.pose.heading;
            self.pose.heading = self.pose.heading.rotated(BLOCKED_TURN);
            f.turned += wrap(self.pose.heading.angle() - old.angle());
        }
        self.sync_heading();
        Step::Stuck
    }

    /// The loop closed (or the lane's edge was met): estimate the obstacle from the points
    /// sensed and record it (as chk_stob does for a rock), then report for TC seconds.
    fn finish_follow(&mut self, f: &mut Follow, w: &mut World, rules: &Rules, partial: bool) {
        let ob = f.ob as usize;
        if w.board.rocks[ob].mapped_s < 0 && !self.wall.trail.is_empty() {
            let e = estimate(w.obstacles, f.ob, &self.wall.trail);
            w.board.rocks[ob] = RockOutcome {
                mapped_s: w.board.now as i64,
                by: self.id as i64,
                est_x: e.centre.0,
                est_y: e.centre.1,
                est_d: e.size,
                operational: e.size >= rules.obstacles.operational_d,
                partial,
                iou: e.iou,
                covered: e.covered,
                est_len: e.length,
            };
            w.board.hulls[ob] = e.hull;
            w.board.mapped_count += 1;
        }
        crate::common::bits::set_bit(&mut self.memory.mapped, f.ob);
        w.tell_rock(self.id, f.ob, RockNews::Mapped);
        self.wall.anchor.2 = NO_ANCHOR;
        f.report = 1;
    }
}

/// What one step of wall following did.
enum Step {
    Moved,
    /// Blocked all round.
    Stuck,
    /// The lane's edge ahead.
    Edge,
}
