//! The common full second of a vehicle with dynamics (navigation error, or the tracked or
//! steered kinematics), in one pass (issue #24). Its every second is a full one (a noisy
//! compass moves its heading, a kinematic model curves its move: no quiet runs), and nearly all
//! are a searching second, a position check's last one or a stop's waiting second, in open
//! water.
//! `Vehicle::second` reaches them through the mode machine's dispatch and `drive`'s checks of
//! every other case; here they are served in one pass that calls the same rule functions in the
//! same order (the tick, `turn`, the controlled move of `try_drive`, the boundary's `reflect`,
//! `end_second`), so results are bit-identical (`tests/stepping.rs` against `Stepping::Plain`,
//! which never comes here; tests/dynamics.rs's digests).
//!
//! Open water is the replication's world without a current or obstacles, in one sub-step; the
//! engine asks `open` once and `serve` for each full second.

use crate::common::rng::Stream;
use crate::lane::policy::SearchPlan;
use crate::lane::rules::Rules;
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::World;

/// Whether a replication's world lets the one-pass second apply (wrecks, which appear as
/// vehicles fail, are checked at each second).
pub fn open(w: &World, rules: &Rules) -> bool {
    rules.motion.dynamic
        && rules.motion.straight_runs()
        && w.water.is_none()
        && w.obstacles.is_empty()
}

/// Serve `v`'s full second in one pass (`open` holds) if it is random search's searching second
/// or a position check's last one, or a stop's waiting second; returns whether it did (if not,
/// nothing was touched).
#[inline]
pub fn serve<const IDEAL: bool>(v: &mut Vehicle, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
    let now = w.board.now;
    // turns_now: the position check's last second, not yielding, not failing now
    let turning = v.turns_now(now, rules);
    let searching = matches!(v.mode, Mode::Search) && !v.clock.yield_next && now < v.clock.fails_at;
    if !(turning || searching) || v.clock.s < 0 || v.dynamics.is_none() || !w.wrecks.is_empty() || !matches!(v.assignment.plan, SearchPlan::Random) {
        return wait(v, w, rules);
    }
    // Vehicle::second for this case: the clock (positive after), not failing now, the
    // navigation's tick, not queued; serve: not yielding, then the mode's work
    v.clock.s += 1;
    v.tick_navigation();
    if turning {
        // the position check's last second: its count, the pocket check, the turn
        if let Mode::PositionCheck { waited } = &mut v.mode {
            *waited += 1;
        }
        if v.pocket_check(w, rules) {
            let moved = v.serve(w, rules, rng);
            v.end_second(moved, w, rules);
            return true;
        }
        v.turn(rules, rng);
    }
    let moved = match drive::<IDEAL>(v, w, rules) {
        Some(moved) => moved,
        None => v.drive(w, rules, rng),
    };
    v.end_second(moved, w, rules);
    true
}

/// A stop's waiting second (a position check's, an edge stop's or a classification's, any plan),
/// as `Vehicle::second` serves it: the clock, the navigation's tick, the wait's count, the
/// second's end. Returns whether it was one (if not, nothing was touched).
#[inline(never)]
fn wait(v: &mut Vehicle, w: &World, rules: &Rules) -> bool {
    let waiting = matches!(v.mode, Mode::PositionCheck { .. } | Mode::EdgeStop { .. } | Mode::Classify { .. }) && v.mode.waits_left(w.board.now, rules) > 0;
    if !waiting || v.clock.s < 0 || v.clock.yield_next || w.board.now >= v.clock.fails_at || v.dynamics.is_none() {
        return false;
    }
    v.clock.s += 1;
    v.tick_navigation();
    if let Mode::PositionCheck { waited } | Mode::EdgeStop { waited } | Mode::Classify { waited, .. } = &mut v.mode {
        *waited += 1;
    }
    v.end_second(false, w, rules);
    true
}

/// `drive` (vehicle/search.rs) where none of its loop's checks can fire but the boundary's: one
/// sub-step of random search in open water, no wreck, no target within sensor range, the move
/// inside the lane. None: not this case (nothing touched but caches: `try_drive_open`).
#[inline(always)]
fn drive<const IDEAL: bool>(v: &mut Vehicle, w: &World, rules: &Rules) -> Option<bool> {
    // sense: nothing in range where the clearance bound says so
    if w.field.target_clearance.at(v.pose.x, v.pose.y) <= rules.sensor.r + 1e-7 {
        return None;
    }
    // the sub-step's length as drive makes it (speed / 1; random search's move_len keeps it)
    if !v.try_drive_open::<IDEAL>(v.pose.speed / rules.motion.substeps as f64, w, &rules.motion.kinematics) {
        return None;
    }
    v.memory.missed = None;
    // random search's after_move turns nothing; the boundary check (chk_bnd_area), whose
    // reflection ends no flight of random search (flight_reflected)
    let edge = w.field.lane.reflect(v.assignment.zone, v.pose.x, v.pose.y, &mut v.pose.heading);
    if edge.stops(rules.boundary.edge_band_stop) {
        v.mode = Mode::EdgeStop { waited: 0 };
    }
    Some(true)
}
