//! One search vehicle and its mode machine (Fig. 2.4; the appendix's move_one_sec).
//!
//! The thesis's program keeps two flags, `hm_fl` (transit / disperse / search) and `trafic`
//! (moving / position check / TO / NTO / boundary / pass); here they are one `Mode`. Each second
//! a vehicle first serves its timed mode (the `trafic` switch), then, if it may move, senses and
//! moves in sub-steps, then checks what the move brought (zone entry, dispersal end, boundary).
//!
//! This file is the mode machine; the modes' work lives beside it: `transit` (release, transit,
//! zone entry), `search` (sensing and moving in sub-steps, classification), `circumnavigate`
//! (circumnavigation and mapping), `follow` (wall following). How a move is made (kinematics, navigation
//! error) is lane/motion's; what the search plan decides is asked of `plan` (lane/policy).

pub mod follow;
pub mod circumnavigate;
pub mod failure;
pub mod search;
pub mod stint;
pub mod transit;

use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use crate::lane::policy::SearchPlan;
use crate::lane::motion::model::Dynamics;
use crate::lane::policy::Turn;
use crate::lane::rules::Rules;
use crate::lane::sensor::{self, Call};
use crate::lane::spec::{Memory, NtoPass, TbhcClock};
use crate::lane::world::World;
use crate::lane::lane::Corner;
use follow::{Follow, NO_ANCHOR};
use circumnavigate::Mapping;
use stint::Stint;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// At its release corner, waiting for its release time (init_veh: clock < 0).
    Queued,
    /// Driving to its zone at transit speed, sensing nothing (hm_fl 0; chk_zone).
    Transit,
    /// Holding the dispersal heading after zone entry, until `dispersal_s` or first contact (hm_fl 1).
    Disperse,
    /// Random search: forward at search speed (hm_fl 2, trafic 0).
    Search,
    /// Stopped for the position check, then a random turn (trafic 1; ch_dir).
    PositionCheck { waited: u32 },
    /// Stopped after meeting the zone's boundary (trafic 4).
    EdgeStop { waited: u32 },
    /// Stopped on target `target`, classifying (TC) and, after a TO call, reporting (TD) (trafic 2, 3).
    Classify { target: u32, call: Call, waited: u32, wait: u32 },
    /// Driving through an object it classified NTO, not sensing it (trafic 5).
    Pass { target: u32, passed: u32 },
    /// Backing off an obstacle it knows: stopped this second; next, step back and turn 180 deg
    /// (trafic 2 with a 1 s wait; III.C).
    Avoid,
    /// Circumnavigating and mapping an obstacle (hm_fl 4; III.C, Fig. 3.8): see circumnavigate.rs.
    Circumnavigate(Mapping),
    /// Following an obstacle's wall: mapping a shape (or a rock, obstacles.mapping =
    /// "wall-follow"), or escaping a pocket (issue #15): see follow.rs.
    Follow(Follow),
    /// Failed for good (issue #25; failure.rs): it does nothing more, its clock still counting.
    Failed,
    /// Carried out of the lane by a current it cannot beat (issue #25; motion/current.rs): it
    /// searches no more.
    SweptOut,
}

/// Names of the mode codes (`Mode::code`), for traces and viewers. A trace lists "failed" only
/// where vehicles can fail or a current flows, "swept-out" only with a current (trace.rs).
pub const MODE_NAMES: [&str; 14] = [
    "queued", "transit", "disperse", "search", "position-check", "edge-stop", "classify", "pass", "avoid", "circumnavigate",
    "wall-follow", "escape", "failed", "swept-out",
];

impl Mode {
    pub fn code(&self) -> u8 {
        match self {
            Mode::Queued => 0,
            Mode::Transit => 1,
            Mode::Disperse => 2,
            Mode::Search => 3,
            Mode::PositionCheck { .. } => 4,
            Mode::EdgeStop { .. } => 5,
            Mode::Classify { .. } => 6,
            Mode::Pass { .. } => 7,
            Mode::Avoid => 8,
            Mode::Circumnavigate(_) => 9,
            Mode::Follow(f) if !f.escape => 10,
            Mode::Follow(_) => 11,
            Mode::Failed => failure::FAILED_CODE,
            Mode::SweptOut => 13,
        }
    }

    /// Seconds of a stop that are only waiting (before this second's count): the full second
    /// that ends it (turn, back-up, pass, or driving on) comes after them. `serve`'s waiting rule,
    /// which the event engine reads too.
    /// `now`: the second just served (a mapping's are bounded by its give-up second).
    #[inline]
    pub fn waits_left(&self, now: u32, rules: &Rules) -> u32 {
        match *self {
            Mode::PositionCheck { waited } | Mode::EdgeStop { waited } => check_waits_left(waited, rules),
            Mode::Classify { waited, wait, .. } => classify_waits_left(waited, wait),
            Mode::Circumnavigate(ref m) => m.waits_left(now, rules),
            Mode::Failed => failure::FAILED_WAITS,
            _ => 0,
        }
    }
}

/// A position check's or an edge stop's seconds left only waiting, after `waited`: it stops
/// while waited + 1 <= position_check_s.
#[inline]
fn check_waits_left(waited: u32, rules: &Rules) -> u32 {
    rules.search.position_check_s.saturating_sub(waited)
}

/// A classification's seconds left only waiting, after `waited` of `wait`: it stops while
/// waited + 1 < wait.
#[inline]
fn classify_waits_left(waited: u32, wait: u32) -> u32 {
    wait.saturating_sub(waited + 1)
}

/// A vehicle, its state in a few parts (as rapier groups a rigid body's into position,
/// velocities and forces): where it is, what it is doing, what it was given to do, what it
/// remembers, its wall following, its clock, and its dynamics.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Rank in the fleet (bug_avoid: a lower number has priority).
    pub id: u32,
    pub pose: Pose,
    pub mode: Mode,
    pub assignment: Assignment,
    pub memory: Recall,
    pub wall: Wall,
    pub clock: Clock,
    /// True heading and navigation errors (dynamics.rs); None: ideal and exact.
    pub dynamics: Option<Box<Dynamics>>,
}

/// Where a vehicle is and how it moves (its commanded heading and speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    /// Position before the last move, for the step back after a TO (swap).
    pub px: f64,
    pub py: f64,
    pub heading: Heading,
    pub speed: f64,
}

/// What a vehicle was given to do: its zone, its release corner, its way there, its plan in it.
#[derive(Debug, Clone)]
pub struct Assignment {
    pub zone: usize,
    pub corner: Corner,
    /// The heading that takes it to its zone (transit).
    pub transit_heading: Heading,
    /// Its search plan in the zone (lane/policy).
    pub plan: SearchPlan,
}

/// What a vehicle remembers of the targets and rocks it met.
#[derive(Debug, Clone)]
pub struct Recall {
    /// A target in range that this vehicle failed to detect (detection p < 1), ignored until out of range.
    pub missed: Option<u32>,
    /// Bit set of targets this vehicle called TO (memory = "vehicle").
    pub known: Vec<u64>,
    /// Its last TO and NTO calls (to_idx, nto_idx): passed by while circumnavigating.
    pub last_to: Option<u32>,
    pub last_nto: Option<u32>,
    /// Bit set of the rocks it has mapped itself (its own map when obstacles.shared_map = false).
    pub mapped: Vec<u64>,
    /// Its TO calls (target, second), kept for reporting at recovery (failure.rs; else empty).
    pub finds: Vec<(u32, u32)>,
}

/// A vehicle's wall following and its ways out of pockets (follow.rs, transit.rs).
#[derive(Debug, Clone)]
pub struct Wall {
    /// Points sensed on the obstacle it is wall-following (follow.rs).
    pub trail: Vec<(f64, f64)>,
    /// The pocket check's anchor: a point and the second it was set (follow.rs).
    pub anchor: (f64, f64, u32),
    /// In transit, 1 while following a pocket's wall out (transit.rs), else 0.
    pub backout: u8,
    /// Where (along the transit heading) the pocket it is following out stopped it.
    pub transit_hit: f64,
}

/// A vehicle's clock and the seconds it counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Seconds since release, reset to 1 at zone entry (clock); negative while queued.
    pub s: i64,
    /// Seconds of free motion since the last random turn (for tbhc_clock = "since-turn").
    pub free_s: u32,
    /// Wait this second: a higher-ranked vehicle is too close (bug_avoid: bbo).
    pub yield_next: bool,
    /// The mission second at which it fails (failure.rs; `failure::NEVER`: it does not).
    pub fails_at: u32,
    /// Its stint in a watched mode, and whether one outlasted its bound (lane/stuck.rs).
    pub stint: Stint,
}

impl Vehicle {
    /// Vehicle `i` of the fleet: released from alternate corners, a pair every `interval` s (init_veh).
    pub fn new(i: usize, zone: usize, interval: u32, start: (f64, f64), corner: Corner, n_targets: usize, rules: &Rules) -> Vehicle {
        let up = Heading { x: 0.0, y: 1.0 }; // straight up the lane (psi = pi/2)
        Vehicle {
            id: i as u32,
            pose: Pose { x: start.0, y: start.1, px: start.0, py: start.1, heading: up, speed: rules.motion.transit_speed },
            mode: Mode::Queued,
            assignment: Assignment { zone, corner, transit_heading: up, plan: SearchPlan::Random },
            memory: Recall {
                missed: None,
                known: if rules.sensor.memory == Memory::Vehicle { vec![0; n_targets.div_ceil(64)] } else { Vec::new() },
                last_to: None,
                last_nto: None,
                mapped: Vec::new(),
                finds: Vec::new(),
            },
            wall: Wall { trail: Vec::new(), anchor: (start.0, start.1, NO_ANCHOR), backout: 0, transit_hit: 0.0 },
            clock: Clock { s: -(interval as i64) * (i as i64 / 2), free_s: 0, yield_next: false, fails_at: failure::NEVER, stint: Stint::default() },
            dynamics: None,
        }
    }

    /// Vehicle `i` already searching in its zone at t = 0, at `(x, y)` heading `heading`
    /// (`fleet.start = "uniform"`).
    pub fn searching(i: usize, zone: usize, at: (f64, f64), heading: Heading, n_targets: usize, n_rocks: usize, rules: &Rules) -> Vehicle {
        let mut v = Vehicle::new(i, zone, 0, at, Corner::Left, n_targets, rules);
        v.mode = Mode::Search;
        v.pose.speed = rules.motion.search_speed;
        v.pose.heading = heading;
        v.assignment.transit_heading = heading;
        v.clock.s = 0;
        if !rules.obstacles.shared_map {
            v.memory.mapped = vec![0; n_rocks.div_ceil(64)];
        }
        v
    }

    /// Whether the vehicle takes part in vehicle-to-vehicle avoidance (bug_avoid: clock >= 0;
    /// a failed vehicle does not).
    pub fn present(&self) -> bool {
        self.clock.s >= 0 && !self.failed()
    }

    /// Where its radio is, for the exchanges (lane/comms): none once it has failed or been swept
    /// out of the lane (it cannot hear or relay).
    pub fn radio(&self) -> Option<(f64, f64)> {
        (!self.failed() && self.mode != Mode::SweptOut).then_some((self.pose.x, self.pose.y))
    }

    /// One simulated second (move_one_sec followed by the main loop's heading-change check).
    pub fn second(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) {
        self.clock.s += 1;
        if self.clock.s <= 0 {
            return;
        }
        if w.board.now >= self.clock.fails_at {
            return self.fail(w, rules);
        }
        self.tick_navigation();
        if matches!(self.mode, Mode::Queued) {
            self.release(w, rules, rng);
        }
        let moved = self.serve(w, rules, rng);
        self.end_second(moved, w, rules);
    }

    /// What every second ends with, after the vehicle served its mode and moved (`moved`) or not:
    /// the current's sweep, the free-motion count, the periodic heading change, the stuck watch.
    #[inline(always)]
    pub(crate) fn end_second(&mut self, moved: bool, w: &World, rules: &Rules) {
        self.check_swept(w);
        if moved && matches!(self.mode, Mode::Search | Mode::Pass { .. }) {
            self.clock.free_s += 1;
        }
        // The periodic heading change falls due (II.C: forward for TBHC, stop, turn).
        if matches!(self.mode, Mode::Search) && self.assignment.plan.turns_periodically() && self.heading_change_due(rules) {
            self.mode = Mode::PositionCheck { waited: 0 };
        }
        self.clock.stint.after(self.mode.code(), w.board.now, &rules.stuck);
    }

    /// Whether this second is the last of a position check (it turns, then moves), and the
    /// vehicle free to serve it: not yielding, not failing now, searching by a plan.
    #[inline]
    pub(crate) fn turns_now(&self, now: u32, rules: &Rules) -> bool {
        matches!(self.mode, Mode::PositionCheck { waited } if check_waits_left(waited, rules) == 0)
            && !self.clock.yield_next
            && now < self.clock.fails_at
    }

    /// The turn that ends a position check: the plan's heading or its own turn, or a random
    /// turn (II.C: ch_dir).
    #[inline(always)]
    pub(crate) fn turn(&mut self, rules: &Rules, rng: &mut Stream) {
        self.pose.heading = match &mut self.assignment.plan {
            // (random search first: the common case, without the call to the plan's own turn)
            SearchPlan::Random => rules.search.random_turn(self.pose.heading, rng),
            plan => match plan.new_heading(self.pose.heading) {
                Some(h) => h,
                None => rules.search.random_turn(self.pose.heading, rng),
            },
        };
        self.clock.free_s = 0;
        self.mode = Mode::Search;
    }

    /// Whether it stayed in a watched mode longer than its bound (lane/stuck.rs), by the end of
    /// second `end` (the replication's last).
    pub fn stuck(&self, end: u32, rules: &Rules) -> bool {
        let mut s = self.clock.stint;
        s.close(end, &rules.stuck);
        s.stuck
    }

    /// Whether the periodic heading change falls due this second (main loop: clock % tr_head_ch
    /// == 0; or, the text's rule, TBHC seconds of motion since the last turn).
    #[inline]
    pub(crate) fn heading_change_due(&self, rules: &Rules) -> bool {
        if let Some(f) = self.assignment.plan.flight_s() {
            return self.clock.free_s >= f; // a Lévy flight's end (lane/policy/levy.rs)
        }
        match rules.search.tbhc_clock {
            // (a 32-bit remainder: cheaper, and the clock is positive and small whenever searching)
            TbhcClock::ZoneEntry => self.clock.s > 0 && (self.clock.s as u32).is_multiple_of(rules.search.tbhc_s),
            TbhcClock::SinceTurn => self.clock.free_s >= rules.search.tbhc_s,
        }
    }

    /// Seconds of straight search until the periodic heading change falls due (the k-th such
    /// second brings clock + k, free_s + k; `heading_change_due`'s rule).
    #[inline]
    pub fn seconds_to_turn(&self, rules: &Rules) -> u32 {
        if let Some(f) = self.assignment.plan.flight_s() {
            return f.saturating_sub(self.clock.free_s).max(1); // a Lévy flight's end
        }
        if let Some(s) = self.assignment.plan.spiral() {
            // the seconds the spiral's leg certainly has left (no turn falls due: `turns_periodically`)
            return s.quiet_s(self.pose.x, self.pose.y, rules.motion.reach(self.pose.speed));
        }
        let tbhc = rules.search.tbhc_s;
        match rules.search.tbhc_clock {
            // a searching vehicle's clock is positive (heading_change_due's 32-bit remainder)
            TbhcClock::ZoneEntry => tbhc - (self.clock.s as u32) % tbhc,
            TbhcClock::SinceTurn => tbhc.saturating_sub(self.clock.free_s).max(1),
        }
    }

    /// Serve the timed mode, then sense and move if free to; returns whether the vehicle moved.
    pub(crate) fn serve(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        if self.clock.yield_next {
            self.clock.yield_next = false;
            return false;
        }
        match &mut self.mode {
            Mode::Transit => return self.drive_transit(w, rules, rng),
            Mode::Failed | Mode::SweptOut => return false,
            Mode::Queued | Mode::Disperse | Mode::Search => {}
            Mode::Circumnavigate(m) => {
                let m = *m;
                return self.serve_mapping(m, w, rules, rng);
            }
            Mode::Follow(f) => {
                let f = *f;
                return self.serve_follow(f, w, rules);
            }
            Mode::Avoid => {
                self.back_off();
                if let Some(turn) = self.assignment.plan.blocked() {
                    self.follow(turn);
                }
                return false;
            }
            Mode::PositionCheck { waited } => {
                let waiting = check_waits_left(*waited, rules) > 0;
                *waited += 1;
                if waiting {
                    return false;
                }
                // stuck in a pocket: follow a wall out (issue #15)
                if self.pocket_check(w, rules) {
                    return self.serve(w, rules, rng);
                }
                self.turn(rules, rng);
            }
            Mode::EdgeStop { waited } => {
                let waiting = check_waits_left(*waited, rules) > 0;
                *waited += 1;
                if waiting {
                    return false;
                }
                self.mode = Mode::Search;
                if self.pocket_check(w, rules) {
                    return self.serve(w, rules, rng);
                }
            }
            Mode::Classify { target, call, waited, wait } => {
                let waiting = classify_waits_left(*waited, *wait) > 0;
                *waited += 1;
                if waiting {
                    return false;
                }
                match (*call, self.assignment.plan.track_heading()) {
                    // lawnmower: hold the track past the object, whatever the call
                    (_, Some(h)) => {
                        self.mode = Mode::Pass { target: *target, passed: 0 };
                        self.pose.heading = h;
                    }
                    // TO: one step back, turn 180 deg, position check, random turn (case 2: swap, psi += pi)
                    (Call::To, None) => {
                        self.back_off();
                        return false;
                    }
                    // NTO: drive on through the object (case 3 -> trafic 5)
                    (Call::Nto, None) => self.mode = Mode::Pass { target: *target, passed: 0 },
                }
            }
            Mode::Pass { target, passed } => {
                *passed += 1;
                let done = match rules.sensor.nto_pass {
                    NtoPass::Timed => *passed > rules.sensor.nto_pass_s,
                    NtoPass::Clear => !sensor::within(w.field, *target, self.pose.x, self.pose.y, 2.0 * rules.sensor.r),
                };
                if done {
                    self.mode = Mode::Search;
                }
            }
        }
        self.drive(w, rules, rng)
    }

    /// One step back, turn 180 deg, then the position check (case 2: swap, psi += pi).
    pub(crate) fn back_off(&mut self) {
        std::mem::swap(&mut self.pose.x, &mut self.pose.px);
        std::mem::swap(&mut self.pose.y, &mut self.pose.py);
        self.pose.heading = self.pose.heading.reversed();
        self.sync_heading();
        self.mode = Mode::PositionCheck { waited: 0 };
    }

    /// The length of the next move of `len`, as the plan cuts it (lane/policy).
    #[inline]
    pub(crate) fn move_len(&self, len: f64) -> f64 {
        self.assignment.plan.move_len(len, matches!(self.mode, Mode::Transit), || self.belief())
    }

    /// Follow the plan's turn; returns whether the vehicle stops (its plan is done: random
    /// search from here on, after a position check).
    pub(crate) fn follow(&mut self, t: Turn) -> bool {
        match t {
            Turn::Hold => false,
            Turn::Turn(h) => {
                self.pose.heading = h;
                false
            }
            Turn::Done => {
                self.assignment.plan = SearchPlan::Random;
                self.mode = Mode::PositionCheck { waited: 0 };
                true
            }
        }
    }
}
