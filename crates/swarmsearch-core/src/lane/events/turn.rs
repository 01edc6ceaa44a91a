//! The common full second in one pass (issue #24): the last second of a position check in open
//! water. At TBHC 9 s four of five full seconds are this one — the turn, the move, sensing, the
//! boundary check, the next quiet run's plan — and `Vehicle::second` reaches it through the
//! mode machine's dispatch, then `Quiet::plan` through the checks of every other case (a current,
//! obstacles, wrecks, transit, a missed target). Here it is served in one pass that calls the same
//! rule functions in the same order (`turn`, `drive`, `end_second`, vehicle/mod.rs), so results
//! are bit-identical (`tests/stepping.rs` against `Stepping::Plain`, which never comes here).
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
    /// open water (`open` holds), and plan the quiet run after it; returns whether it did (if
    /// not, nothing was touched).
    #[inline]
    pub fn serve_turn(&mut self, v: &mut Vehicle, t: u32, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        self.serve_turn_with::<false, false>(v, t, w, rules, rng)
    }

    /// `serve_turn` in a uniform current (out of line: still water's does not carry it).
    #[inline(never)]
    pub fn serve_turn_in_current(&mut self, v: &mut Vehicle, t: u32, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        self.serve_turn_with::<true, false>(v, t, w, rules, rng)
    }

    /// `serve_turn` in still water among obstacles (out of line, as the current's).
    #[inline(never)]
    pub fn serve_turn_among(&mut self, v: &mut Vehicle, t: u32, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        self.serve_turn_with::<false, true>(v, t, w, rules, rng)
    }

    #[inline(always)]
    fn serve_turn_with<const CURRENT: bool, const AMONG: bool>(&mut self, v: &mut Vehicle, t: u32, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        // (random search: the Lévy walk's and the CRW's seconds go through the mode machine)
        if !v.turns_now(t, rules) || v.dynamics.is_some() || !w.wrecks.is_empty() || v.clock.s < 0 || !matches!(v.assignment.plan, SearchPlan::Random) {
            return false;
        }
        // Vehicle::second for this case: the clock (a searching vehicle's is positive, the
        // failure second is not now: turns_now), no navigation to tick (no dynamics), not queued;
        // serve: not yielding, the position check's last second (its wait count is overwritten
        // by the turn), the pocket check, the turn, the drive; the second's end.
        v.clock.s += 1;
        if v.pocket_check(w, rules) {
            let moved = v.serve(w, rules, rng);
            v.end_second(moved, w, rules);
        } else {
            v.turn(rules, rng);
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

    /// The quiet run after a turn second in open water: with nothing within reach of any heading
    /// (no target's sensor range, no edge band) it lasts to the next heading change, as
    /// `Quiet::plan` finds it by the same bounds; anything else is planned by `Quiet::plan`.
    #[inline]
    fn plan_after_turn<const CURRENT: bool, const AMONG: bool>(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules) {
        if !matches!(v.mode, Mode::Search) || v.memory.missed.is_some() {
            return self.plan(v, t, w, rules);
        }
        if CURRENT {
            return self.plan_after_turn_in_current(v, t, w, rules);
        }
        let (s, h) = (v.pose.speed, v.pose.heading);
        self.run_to_turn::<AMONG>(v, t, w, rules, s, (h.x * s, h.y * s), u32::MAX);
    }

    /// `plan_after_turn` in a uniform current: the same first test at the ground speed, within
    /// the update window (out of line: still water's one-pass second does not carry it).
    #[inline(never)]
    fn plan_after_turn_in_current(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules) {
        let zone = &w.field.lane.zone_areas[v.assignment.zone];
        let h = v.pose.heading;
        let Some(water) = w.water.as_ref() else { return self.plan(v, t, w, rules) };
        // (a polygon zone's test below holds only inside it: Quiet::plan asks)
        if matches!(zone, Area::Poly(_)) {
            return self.plan(v, t, w, rules);
        }
        let (step, s, window) = water.run_step(h.x, h.y, v.pose.speed, v.pose.x, v.pose.y, t + 1);
        self.run_to_turn::<false>(v, t, w, rules, s, step, window);
    }

    /// The run to the next heading change at ground speed `s` and `step` a second, if nothing is
    /// within its reach (Quiet::plan's first test, and its margin: of the obstacles too where
    /// the replication has some, `AMONG`) and it ends within the update window `window`
    /// (u32::MAX: still water); else `Quiet::plan`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn run_to_turn<const AMONG: bool>(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules, s: f64, step: (f64, f64), window: u32) {
        let turn = v.seconds_to_turn(rules);
        let reach = turn as f64 * s + 1e-6;
        let zone = &w.field.lane.zone_areas[v.assignment.zone];
        let nearest = w.field.target_clearance.at(v.pose.x, v.pose.y);
        let obstacles = AMONG && rules.obstacles.may_sense_within(w.obstacles.gap(v.pose.x, v.pose.y), reach);
        if (window != u32::MAX && window - t < turn) || zone.reaches_band(v.pose.x, v.pose.y, reach, w.field.lane.band) || rules.sensor.may_sense_within(nearest, reach) || obstacles {
            return self.plan(v, t, w, rules);
        }
        self.step = step;
        self.moves_until = t + turn;
        self.turns = true;
        self.until = t + turn + rules.search.position_check_s;
    }
}
