//! Quiet runs: most vehicle-seconds are a straight run between events (a turn every TBHC, a
//! boundary, an object coming within sensor range). After each full second, a searching vehicle
//! works out how many following seconds are *certainly* uneventful — no target or obstacle can
//! be within sensor range at their start, no move can reach the edge band or a rock
//! (`plan_quiet`); a stopped vehicle (position check, edge stop, classification) how many it
//! only waits. The event engine (lane/events.rs) does not visit it in them: `catch_up` replays
//! them when someone needs the vehicle's state, with exactly the additions full seconds would
//! make, so results are bit-identical to stepping every second in full (`Stepping::Plain`, the
//! reference, tested against this on many seeds in tests/stepping.rs).

use crate::common::geometry::floor;
use crate::lane::area::BOUND_EPS as EPS;
use crate::lane::rules::Rules;
use crate::lane::spec::TbhcClock;
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::World;

/// How the replication loop steps vehicles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stepping {
    /// Every check every second: the reference.
    Plain,
    /// The event engine (lane/events.rs): a vehicle is visited only at its full seconds, its
    /// quiet seconds replayed when someone needs its position.
    Events,
}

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
}

impl Vehicle {
    /// The quiet seconds up to `t` (within the current run) replayed: for a stopped vehicle, the
    /// clock and its wait counter (all that a full second of a position check, edge stop or
    /// classification does before its last second); for a searching or transiting one, the clock
    /// and the straight moves (all that a full second does when nothing is met: drive with one
    /// sub-step, then the TBHC check), in the same additions, one second at a time, as full
    /// seconds would make them; a queued vehicle only counts its clock.
    #[inline]
    pub fn catch_up(&mut self, t: u32) {
        let from = self.quiet.synced + 1;
        if from > t {
            return;
        }
        debug_assert!(t <= self.quiet.until, "replayed past its quiet run");
        let k = t - from + 1;
        self.quiet.synced = t;
        self.clock += k as i64;
        match &mut self.mode {
            Mode::PositionCheck { waited } | Mode::EdgeStop { waited } | Mode::Classify { waited, .. } => *waited += k,
            Mode::Search | Mode::Transit => {
                let last = t.min(self.quiet.moves_until);
                if last < from {
                    return;
                }
                // ahead(heading, speed / 1), planned with the run (a quiet run has one sub-step)
                let (dx, dy) = self.quiet.step;
                let (mut x, mut y) = (self.x, self.y);
                for _ in from..last {
                    x += dx;
                    y += dy;
                }
                self.px = x;
                self.py = y;
                self.x = x + dx;
                self.y = y + dy;
                if matches!(self.mode, Mode::Search) {
                    self.free_s += last - from + 1;
                }
                // the heading change fell due with the last move; its waiting seconds follow
                if self.quiet.turns && t >= self.quiet.moves_until {
                    self.mode = Mode::PositionCheck { waited: t - self.quiet.moves_until };
                }
            }
            _ => {}
        }
    }

    /// Where the vehicle is at second `t` of its quiet run, to within rounding (a bound's
    /// reading: `catch_up` gives the exact position). Only a searching or transiting vehicle's
    /// run has moves left (`moves_until` > `synced`): anyone else stays where it is until its
    /// next full second.
    #[inline]
    pub fn approx_at(&self, t: u32) -> (f64, f64) {
        let q = &self.quiet;
        let m = t.min(q.moves_until).saturating_sub(q.synced) as f64;
        (self.x + m * q.step.0, self.y + m * q.step.1)
    }

    /// Seconds of a stop that are only waiting: the full second that ends it (turn, back-up,
    /// pass, or driving on) comes after them.
    #[inline]
    fn waits_left(&self, rules: &Rules) -> u32 {
        match self.mode {
            // serve: waited += 1; stopped while waited <= position_check_s
            Mode::PositionCheck { waited } | Mode::EdgeStop { waited } => rules.position_check_s.saturating_sub(waited),
            // serve: waited += 1; stopped while waited < wait
            Mode::Classify { waited, wait, .. } => wait.saturating_sub(waited + 1),
            _ => 0,
        }
    }

    /// Coasting seconds until the periodic heading change falls due (the k-th coast second
    /// brings clock + k, free_s + k; heading_change_due's rule).
    #[inline]
    fn seconds_to_turn(&self, rules: &Rules) -> u32 {
        let tbhc = rules.tbhc_s;
        match rules.tbhc_clock {
            // a searching vehicle's clock is positive (heading_change_due's 32-bit remainder)
            TbhcClock::ZoneEntry => tbhc - (self.clock as u32) % tbhc,
            TbhcClock::SinceTurn => tbhc.saturating_sub(self.free_s).max(1),
        }
    }

    /// After a full second `t`: the last second of the quiet run that follows (t if none).
    pub fn plan_quiet(&mut self, t: u32, w: &World, rules: &Rules) {
        self.quiet.until = t;
        self.quiet.moves_until = t;
        let waits = self.waits_left(rules);
        if waits > 0 {
            self.quiet.until = t + waits;
            return;
        }
        if matches!(self.mode, Mode::Transit) {
            return self.plan_transit(t, w, rules);
        }
        if !matches!(self.mode, Mode::Search) || rules.substeps != 1 || self.missed.is_some() {
            return;
        }
        let v = self.speed;
        let (dx, dy) = (self.heading.x * v, self.heading.y * v);
        self.quiet.step = (dx, dy);
        let lane = &w.field.lane;
        let zone = &lane.zone_areas[self.zone];
        let b = lane.band;
        let nearest = w.field.target_clearance.at(self.x, self.y);
        // the run ends with the second the heading change falls due, at the latest
        let turn = self.seconds_to_turn(rules);
        let mut j = turn as f64;
        // Most runs last until the heading change: checked first with multiplications and a
        // margin (a bound may come out short, never long: a shorter run is only less skipping).
        let reach = j * v + 1e-6;
        let gap = if w.obstacles.is_empty() { f64::INFINITY } else { w.obstacles.gap(self.x, self.y) };
        let open = gap - rules.obstacle_r <= reach
            || zone.reaches_band(self.x, self.y, reach, b)
            || nearest - rules.sensor_r <= reach;
        if open {
            // the post-move position after j moves stays clear of the edge band (chk_bnd_area)
            j = j.min(zone.moves_clear_of_band(self.x, self.y, dx, dy, b));
            // the sensing position of second t + j (after j - 1 moves) is out of range of every target
            j = j.min(1.0 + floor((nearest - rules.sensor_r - EPS) / v));
            // ... and of every obstacle point (the sector ignored), and no move reaches a rock's circle
            if !w.obstacles.is_empty() {
                j = j.min(1.0 + floor((gap - rules.obstacle_r - EPS) / v)).min(floor((gap - EPS) / v));
            }
        }
        if j >= 1.0 {
            let j = j.min(1e6) as u32;
            self.quiet.moves_until = t + j;
            self.quiet.turns = j == turn;
            self.quiet.until = t + j + if j == turn { rules.position_check_s } else { 0 };
        }
    }

    /// After a full second in transit (II.C: straight up the lane, sensing nothing): the moves
    /// before the one that reaches the zone are quiet, in a rectangular lane without obstacles
    /// (where transit slides round nothing) and on the straight transit (only y changes).
    fn plan_transit(&mut self, t: u32, w: &World, rules: &Rules) {
        let lane = &w.field.lane;
        let (dx, dy) = (self.heading.x * self.speed, self.heading.y * self.speed);
        if rules.substeps != 1 || !w.obstacles.is_empty() || lane.shaped() || dx != 0.0 || dy <= 0.0 {
            return;
        }
        // the k-th move stays short of the zone (plan.arrived: y >= its low edge) for k <= j
        let j = floor((lane.zone(self.zone).0 - self.y - EPS) / dy);
        if j >= 1.0 {
            self.quiet.step = (dx, dy);
            self.quiet.moves_until = t + j.min(1e6) as u32;
            self.quiet.turns = false;
            self.quiet.until = self.quiet.moves_until;
        }
    }
}
