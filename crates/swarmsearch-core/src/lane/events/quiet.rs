//! Quiet runs: most vehicle-seconds are a straight run between events (a turn every TBHC, a
//! boundary, an object coming within sensor range). After each full second, a searching vehicle
//! works out how many following seconds are *certainly* uneventful — no target or obstacle can
//! be within sensor range at their start, no move can reach the edge band or a rock
//! (`Quiet::plan`); a stopped vehicle (position check, edge stop, classification) how many it
//! only waits. The event engine (events/mod.rs) does not visit it in them: `Quiet::catch_up`
//! replays them when someone needs the vehicle's state, with exactly the additions full seconds
//! would make, so results are bit-identical to stepping every second in full (`Stepping::Plain`,
//! the reference, tested against this on many seeds in tests/stepping.rs).
//!
//! This is the engine's own bookkeeping, one `Quiet` per vehicle beside the fleet: the vehicle
//! (lane/vehicle) does not know it exists.

use crate::common::geometry::floor;
use crate::lane::area::{Area, BOUND_EPS as EPS};
use crate::lane::motion::current::run_moves;
use crate::lane::motion::MOVE_EPS;
use crate::lane::rules::Rules;
use crate::lane::sensor::{self, Ignore};
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::World;

/// The longest run the search for eligible targets looks for (its radius grows with it).
const RECHECK_S: f64 = 32.0;

/// A vehicle's quiet-run bookkeeping (no model state: a Plain replication never reads it).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Quiet {
    /// The last second of its current quiet run: its next full second is the one after.
    pub until: u32,
    /// The last second of the run's moves (a searching vehicle's straight run).
    pub moves_until: u32,
    /// The run's last move is the second the heading change falls due: the position check's
    /// waiting seconds follow in the same run.
    pub turns: bool,
    /// The move of each quiet second of the run.
    pub step: (f64, f64),
    /// The last second whose effect the vehicle's state holds (quiet seconds are replayed lazily).
    pub synced: u32,
    /// The vehicle's full second before the run, and where that second left it: the run's
    /// positions without reading the vehicle (`approx_at`).
    pub full: u32,
    pub from: (f64, f64),
}

impl Quiet {
    /// After full second `t` of `v` (its state synced to it): no quiet run yet (`plan` follows).
    #[inline]
    pub fn start(&mut self, v: &Vehicle, t: u32) {
        self.synced = t;
        self.until = t;
        self.moves_until = t;
        self.full = t;
        self.from = (v.pose.x, v.pose.y);
    }

    /// The quiet seconds of `v` up to `t` (within the current run) replayed: for a stopped
    /// vehicle, the clock and its wait counter (all that a full second of a position check, edge
    /// stop, classification or a mapping's stop does before its last second); for a searching or transiting one,
    /// the clock and the straight moves (all that a full second does when nothing is met: drive
    /// with one sub-step, then the TBHC check), in the same additions, one second at a time, as
    /// full seconds would make them; a queued vehicle only counts its clock.
    #[inline]
    pub fn catch_up(&mut self, v: &mut Vehicle, t: u32) {
        let from = self.synced + 1;
        if from > t {
            return;
        }
        debug_assert!(t <= self.until, "replayed past its quiet run");
        let k = t - from + 1;
        self.synced = t;
        v.clock.s += k as i64;
        match &mut v.mode {
            Mode::PositionCheck { waited } | Mode::EdgeStop { waited } | Mode::Classify { waited, .. } => *waited += k,
            Mode::Circumnavigate(m) => m.waited(k),
            Mode::Search | Mode::Transit => {
                let last = t.min(self.moves_until);
                if last < from {
                    return;
                }
                // ahead(heading, speed / 1), planned with the run (a quiet run has one sub-step)
                let (dx, dy) = self.step;
                let (mut x, mut y) = (v.pose.x, v.pose.y);
                for _ in from..last {
                    x += dx;
                    y += dy;
                }
                v.pose.px = x;
                v.pose.py = y;
                v.pose.x = x + dx;
                v.pose.y = y + dy;
                if matches!(v.mode, Mode::Search) {
                    v.clock.free_s += last - from + 1;
                }
                // the heading change fell due with the last move; its waiting seconds follow
                if self.turns && t >= self.moves_until {
                    v.mode = Mode::PositionCheck { waited: t - self.moves_until };
                }
            }
            _ => {}
        }
    }

    /// Where its vehicle is at second `t` of its quiet run, to within rounding (a bound's
    /// reading: `catch_up` gives the exact position): the run's moves from where its full second
    /// left it. Only a searching or transiting vehicle's run has moves (`moves_until` > `full`):
    /// anyone else stays where it is until its next full second.
    #[inline]
    pub fn approx_at(&self, t: u32) -> (f64, f64) {
        // (a run's moves and any reading come after its full second)
        debug_assert!(t >= self.full && self.moves_until >= self.full);
        let m = (t.min(self.moves_until) - self.full) as f64;
        (self.from.0 + m * self.step.0, self.from.1 + m * self.step.1)
    }

    /// Cut the run to end by second `last` (not before the second it was planned at): a
    /// failure second must be a full one (events/failures.rs).
    #[inline]
    pub fn end_by(&mut self, last: u32) {
        if self.until <= last {
            return;
        }
        self.until = last;
        if self.moves_until > last {
            self.moves_until = last;
            self.turns = false;
        }
    }

    /// After a full second `t` of `v`: the last second of the quiet run that follows (t if none).
    pub fn plan(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules) {
        self.until = t;
        self.moves_until = t;
        let waits = v.mode.waits_left(t, rules);
        if waits > 0 {
            self.until = t + waits;
            return;
        }
        if matches!(v.mode, Mode::Transit) {
            return self.plan_transit(v, t, w, rules);
        }
        if !matches!(v.mode, Mode::Search) || !rules.motion.straight_runs() || v.memory.missed.is_some() {
            return;
        }
        let lane = &w.field.lane;
        let zone = &lane.zone_areas[v.assignment.zone];
        // still water: the step is the commanded move; in a (uniform) current, plus its drift,
        // at its ground speed, and the run ends with the current's update window at the latest
        let (s, (dx, dy), window) = match &w.water {
            None => (v.pose.speed, (v.pose.heading.x * v.pose.speed, v.pose.heading.y * v.pose.speed), u32::MAX),
            Some(water) => {
                // a polygon zone's band bounds below measure from inside it: a run starts there
                if matches!(zone, Area::Poly(_)) && !zone.contains(v.pose.x, v.pose.y) {
                    return;
                }
                let (step, g, end) = water.run_step(v.pose.heading.x, v.pose.heading.y, v.pose.speed, t + 1);
                (g, step, end)
            }
        };
        self.step = (dx, dy);
        let b = lane.band;
        let nearest = w.field.target_clearance.at(v.pose.x, v.pose.y);
        // the run ends with the second the heading change falls due, at the latest
        let turn = v.seconds_to_turn(rules);
        let mut j = turn as f64;
        if window - t < turn {
            j = (window - t) as f64;
        }
        // Most runs last until the heading change: checked first with multiplications and a
        // margin (a bound may come out short, never long: a shorter run is only less skipping).
        let reach = j * s + 1e-6;
        let gap = if w.obstacles.is_empty() { f64::INFINITY } else { w.obstacles.gap(v.pose.x, v.pose.y) };
        // failed vehicles left as obstacles are point obstacles to it (lane/obstacles/wrecks.rs)
        let gap = if w.wrecks.is_empty() { gap } else { gap.min(w.wrecks.gap(v.pose.x, v.pose.y)) };
        // Each concern that can end the run gives its own bound: the obstacles, the boundary,
        // the target sensor (a new one adds its own here).
        let open = rules.obstacles.may_sense_within(gap, reach)
            || zone.reaches_band(v.pose.x, v.pose.y, reach, b)
            || rules.sensor.may_sense_within(nearest, reach);
        if open {
            j = self.edge_bound(v, t, w, rules, j);
            // the sensing position of second t + j (after j - 1 moves) is out of range of every target
            j = match &w.water {
                None => j.min(rules.sensor.quiet_s(nearest, s)),
                Some(_) => self.sensor_bound_in_current(v, w, rules, j, s),
            };
            // ... and of every obstacle point, and no move reaches a rock's circle (where the
            // clearance map's bound cuts the run, in still water among rocks: the exact bound)
            if !w.obstacles.is_empty() || !w.wrecks.is_empty() {
                let mut bound = rules.obstacles.quiet_s(gap, s);
                if bound < j && w.water.is_none() && w.wrecks.is_empty() {
                    let h = (v.pose.heading.x, v.pose.heading.y);
                    if let Some(exact) = w.obstacles.quiet_run((v.pose.x, v.pose.y), h, s, rules.obstacles.r, j.min(RECHECK_S)) {
                        bound = bound.max(exact);
                    }
                }
                j = j.min(bound);
            }
        }
        if j >= 1.0 {
            let j = j.min(1e6) as u32;
            self.moves_until = t + j;
            // (a plan without periodic turns, the spiral, gives its leg's quiet seconds as `turn`)
            self.turns = j == turn && v.assignment.plan.turns_periodically();
            self.until = t + j + if self.turns { rules.search.position_check_s } else { 0 };
        }
    }

    /// The boundary's bound of a run of at most `j` moves of `self.step` from `v`'s position after
    /// full second `t`: after each move the boundary check neither reflects nor stops
    /// (chk_bnd_area). Still water: each move's end stays clear of its zone's edge band. In a
    /// (uniform) current, `edge_bound_in_current`.
    #[inline]
    pub(super) fn edge_bound(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules, j: f64) -> f64 {
        if w.water.is_some() {
            return self.edge_bound_in_current(v, t, w, rules, j);
        }
        let lane = &w.field.lane;
        j.min(lane.zone_areas[v.assignment.zone].moves_clear_of_band(v.pose.x, v.pose.y, self.step.0, self.step.1, lane.band))
    }

    /// `edge_bound` in a (uniform) current: near the lane's edge the water may hold a vehicle
    /// there or a move be refused (`run_moves`, which gives the run's step; clear of its zone's
    /// band neither can happen), and a wall's band reflects only a heading pointing out of it.
    #[inline(never)]
    pub(super) fn edge_bound_in_current(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules, j: f64) -> f64 {
        let Some(water) = &w.water else { return j };
        let (x, y, h) = (v.pose.x, v.pose.y, v.pose.heading);
        let lane = &w.field.lane;
        let cmd = (h.x * v.pose.speed, h.y * v.pose.speed);
        let (step, settled) = run_moves(&lane.area, water, (x, y), cmd, water.uniform_drift(t + 1), MOVE_EPS);
        self.step = step;
        let zone = &lane.zone_areas[v.assignment.zone];
        j.min(settled).min(zone.moves_unreflected(x, y, step, lane.band, h, rules.boundary.edge_band_stop))
    }

    /// `plan`'s bound of the target sensor in a (uniform) current, for a run of at most `bound` moves
    /// at ground speed at most `s`: the sensing position of second t + j (after j - 1 moves) is
    /// out of range of every target it may detect (the memory's, and beyond the clearance map's
    /// cap), found within the reach of a run of up to RECHECK_S seconds (vehicles held at the
    /// lane's edge pass known targets for long; in still water this costs more than it saves,
    /// measured).
    #[inline(never)]
    fn sensor_bound_in_current(&self, v: &Vehicle, w: &World, rules: &Rules, bound: f64, s: f64) -> f64 {
        let (x, y) = (v.pose.x, v.pose.y);
        let j = bound.min(rules.sensor.quiet_s(w.field.target_clearance.at(x, y), s));
        if j >= bound {
            return j;
        }
        let radius = rules.sensor.r + (bound.min(RECHECK_S) - 1.0) * s + 2.0 * EPS;
        let ig = Ignore { passing: None, missed: None, known: v.known_targets(w, rules) };
        let d = sensor::eligible_clearance(w.field, &w.board, &rules.sensor, (x, y), ig, radius);
        bound.min(rules.sensor.quiet_s(d, s))
    }

    /// After a full second in transit (II.C: straight up the lane, sensing nothing): the moves
    /// before the one that reaches the zone are quiet, in a rectangular lane, on a transit up the
    /// lane (the step gains y). Among obstacles (still water), those that stay clear of every
    /// obstacle (the clearance map's bound), where the detour keeps the heading
    /// (`Vehicle::transits_on`). In a current without obstacles, the moves that settle alike
    /// (`run_moves`: drifting, or held at the lane's side).
    fn plan_transit(&mut self, v: &Vehicle, t: u32, w: &World, rules: &Rules) {
        let lane = &w.field.lane;
        let among = !w.obstacles.is_empty();
        if !rules.motion.straight_runs() || lane.shaped() || (among && (w.water.is_some() || !v.transits_on())) {
            return;
        }
        let h = v.pose.heading;
        let ((dx, dy), window, settled) = match &w.water {
            None => ((h.x * v.pose.speed, h.y * v.pose.speed), u32::MAX, f64::INFINITY),
            Some(water) => {
                let (x, y) = (v.pose.x, v.pose.y);
                let cmd = (h.x * v.pose.speed, h.y * v.pose.speed);
                let (step, settled) = run_moves(&lane.area, water, (x, y), cmd, water.uniform_drift(t + 1), MOVE_EPS);
                (step, water.window_end(t + 1), settled)
            }
        };
        // still water: straight up the lane only (only y changes)
        if (w.water.is_none() && dx != 0.0) || dy <= 0.0 {
            return;
        }
        // the k-th move stays short of the zone (plan.arrived: y >= its low edge) for k <= j
        let mut j = floor((lane.zone(v.assignment.zone).0 - v.pose.y - EPS) / dy).min((window - t) as f64).min(settled);
        if among {
            // every move's end in the lane (transit_detour's `free`; x stays, y grows) and clear
            // of every obstacle
            let (x, y) = (v.pose.x, v.pose.y);
            if !(lane.area.contains(x, y + dy) && lane.area.contains(x, y + j * dy)) {
                return;
            }
            j = j.min(rules.obstacles.clear_moves(w.obstacles.gap(x, y), dy));
        }
        if j >= 1.0 {
            self.step = (dx, dy);
            self.moves_until = t + j.min(1e6) as u32;
            self.turns = false;
            self.until = self.moves_until;
        }
    }
}
