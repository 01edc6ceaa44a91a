//! The common full second in one pass (issue #24): the last second of a position check in open
//! water. At TBHC 9 s four of five full seconds are this one — the turn, the move, sensing, the
//! boundary check, the next quiet run's plan — and `Vehicle::second` reaches it through the
//! mode machine's dispatch, then `Quiet::plan` through the checks of every other case (a current,
//! obstacles, wrecks, transit, a missed target). Here it is served in one pass that calls the same
//! rule functions in the same order (`turn`, `drive`, `end_second`, vehicle/mod.rs), so results
//! are bit-identical (`tests/stepping.rs` against `Stepping::Plain`, which never comes here).
//! Outside obstacles the same pass serves the last second of an edge stop and a searching
//! second (a run cut by the edge band or, in a current, by its update): the same rules without
//! the turn. Among obstacles those seconds are mostly near a rock, where the pass would only
//! add its failed tests (measured), so they stay with the mode machine.
//!
//! Open water is the replication's world without wrecks (still, or in a uniform current without
//! obstacles; among obstacles, where none is within reach of the sensor or the move), moved by
//! the ideal kinematics in one sub-step (a quiet run's); the engine asks `open` once and `serve`
//! for each vehicle whose full second is due.

use crate::common::rng::Stream;
use crate::lane::area::Area;
use crate::lane::policy::SearchPlan;
use crate::lane::rules::Rules;
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::World;
use super::quiet::Quiet;

/// Whether a replication's world lets the one-pass second apply (wrecks, which appear as
/// vehicles fail, are checked at each second; among obstacles, in still water, whether none is
/// near: `Vehicle::drive_open`).
pub fn open(w: &World, rules: &Rules) -> bool {
    (w.obstacles.is_empty() || w.water.is_none()) && rules.motion.straight_runs()
}

impl Quiet {
    /// Serve `v`'s full second `t` in one pass if it is the last second of a position check in
    /// open water (`open` holds), or, outside obstacles, an edge stop's last or a searching
    /// second, and plan the quiet run after it; returns whether it did (if not, nothing was
    /// touched). `CURRENT`: in a uniform current; `AMONG`: in still water among obstacles. Each
    /// is inlined into its own copy of the engine's loop (events/mod.rs).
    #[inline(always)]
    pub fn serve_turn<const CURRENT: bool, const AMONG: bool>(&mut self, v: &mut Vehicle, t: u32, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        // turns_now: the position check's last second, not yielding, not failing now; or, as
        // free to serve and outside obstacles, an edge stop's last second or a searching second
        let turning = v.turns_now(t, rules);
        let free = !v.clock.yield_next && t < v.clock.fails_at;
        let edge_end = !AMONG && free && matches!(v.mode, Mode::EdgeStop { .. }) && v.mode.waits_left(t, rules) == 0;
        let searching = !AMONG && free && matches!(v.mode, Mode::Search);
        // (random search: the Lévy walk's and the CRW's seconds go through the mode machine)
        if !(turning || edge_end || searching) || v.dynamics.is_some() || !w.wrecks.is_empty() || v.clock.s < 0 || !matches!(v.assignment.plan, SearchPlan::Random) {
            return false;
        }
        if CURRENT && searching && t > 1 && !rules.failures.on && w.water.as_ref().is_some_and(|water| water.window_end(t - 1) == t - 1) {
            // the current's update after second t - 1 cut its run: the run goes on from there
            // with the new window's step, planned as after a full second (a quiet second left it
            // as a full second where nothing happens would), if that run holds second t; else t
            // is served in full. (Failures are left out: a run planned before a failure second
            // must end by it, events/failures.rs.)
            self.start(v, t - 1);
            self.plan_after_turn::<true, false>(v, t - 1, w, rules);
            if self.until >= t {
                return true;
            }
        }
        // Vehicle::second for this case: the clock (a searching vehicle's is positive, the
        // failure second is not now), no navigation to tick (no dynamics), not queued; serve:
        // not yielding, the stop's last second (its wait count is overwritten by the turn or
        // the search), the pocket check, the turn, the drive; the second's end.
        v.clock.s += 1;
        if edge_end {
            v.mode = Mode::Search;
        }
        if (turning || edge_end) && v.pocket_check(w, rules) {
            let moved = v.serve(w, rules, rng);
            v.end_second(moved, w, rules);
        } else {
            if turning {
                v.turn(rules, rng);
            }
            let moved = match v.drive_open::<AMONG>(w, rules) {
                Some(moved) => moved,
                None if CURRENT => v.drive_in_current(w, rules, rng),
                None => v.drive(w, rules, rng),
            };
            v.end_second(moved, w, rules);
        }
        self.start(v, t);
        self.plan_after_turn::<CURRENT, AMONG>(v, t, w, rules);
        true
    }

    /// The quiet run after a one-pass second in open water: with no target within reach of any
    /// heading it lasts to the next heading change (or the current's update), or the boundary's
    /// bound, as `Quiet::plan` finds it by the same bounds; anything else is planned by
    /// `Quiet::plan`.
    #[inline(always)]
    fn plan_after_turn<const CURRENT: bool, const AMONG: bool>(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules) {
        if !matches!(v.mode, Mode::Search) || v.memory.missed.is_some() {
            return self.plan(v, t, w, rules);
        }
        if CURRENT {
            return self.plan_after_turn_in_current(v, t, w, rules);
        }
        let (s, h) = (v.pose.speed, v.pose.heading);
        self.run_to_turn::<false, AMONG>(v, t, w, rules, s, (h.x * s, h.y * s), u32::MAX);
    }

    /// `plan_after_turn` in a uniform current: the same first test at the ground speed, within
    /// the update window (only the current's copy of the engine's loop carries it).
    #[inline(always)]
    fn plan_after_turn_in_current(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules) {
        let zone = &w.field.lane.zone_areas[v.assignment.zone];
        let h = v.pose.heading;
        let Some(water) = w.water.as_ref() else { return self.plan(v, t, w, rules) };
        // (a polygon zone's test below holds only inside it: Quiet::plan asks)
        if matches!(zone, Area::Poly(_)) {
            return self.plan(v, t, w, rules);
        }
        let (step, s, window) = water.run_step(h.x, h.y, v.pose.speed, t + 1);
        self.run_to_turn::<true, false>(v, t, w, rules, s, step, window);
    }

    /// The run to the next heading change at ground speed `s` and `step` a second, or to the end
    /// of the update window `window` (u32::MAX: still water), if no target (and, where the
    /// replication has obstacles, `AMONG`, no obstacle) is within its reach: `Quiet::plan`'s
    /// first test and its margin. Then only the boundary may end it sooner, by `Quiet::plan`'s
    /// own bound (`edge_bound`) where the edge band is within reach; else `Quiet::plan`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn run_to_turn<const CURRENT: bool, const AMONG: bool>(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules, s: f64, step: (f64, f64), window: u32) {
        let turn = v.seconds_to_turn(rules);
        let reach = turn as f64 * s + 1e-6;
        let nearest = w.field.target_clearance.at(v.pose.x, v.pose.y);
        let obstacles = AMONG && rules.obstacles.may_sense_within(w.obstacles.gap(v.pose.x, v.pose.y), reach);
        if rules.sensor.may_sense_within(nearest, reach) || obstacles {
            return self.plan(v, t, w, rules);
        }
        // (the sensor's and the obstacles' bounds exceed `turn` moves here: they do not bind)
        let mut j = turn.min(window - t) as f64;
        self.step = step;
        // (in a current, where vehicles gather at the lane's side, the band is tested along the
        // run's line too; in still water that costs more than the bounds it saves, measured)
        let zone = &w.field.lane.zone_areas[v.assignment.zone];
        let band = w.field.lane.band;
        let near = if CURRENT { zone.run_reaches_band(v.pose.x, v.pose.y, step, j, reach, band) } else { zone.reaches_band(v.pose.x, v.pose.y, reach, band) };
        if near {
            // (`edge_bound` asks the world which; here the copy knows: still water's loop 0.4 %
            // cheaper, measured)
            j = if CURRENT { self.edge_bound_in_current(v, t, w, rules, j) } else { self.edge_bound(v, t, w, rules, j) };
        }
        self.until = t;
        self.moves_until = t;
        if j >= 1.0 {
            let j = j as u32;
            self.moves_until = t + j;
            self.turns = j == turn;
            self.until = t + j + if self.turns { rules.search.position_check_s } else { 0 };
        }
    }
}
