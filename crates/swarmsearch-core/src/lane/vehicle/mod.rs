//! One search vehicle and its mode machine (Fig. 2.4; the appendix's move_one_sec).
//!
//! The thesis's program keeps two flags, `hm_fl` (transit / disperse / search) and `trafic`
//! (moving / position check / TO / NTO / boundary / pass); here they are one `Mode`. Each second
//! a vehicle first serves its timed mode (the `trafic` switch), then, if it may move, senses and
//! moves in sub-steps, then checks what the move brought (zone entry, dispersal end, boundary).

pub mod coast;
pub mod dynamics;
pub mod mapping;
pub mod transit;

use crate::common::bits::{has_bit, set_bit};
use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use crate::lane::rules::Rules;
use crate::lane::sensor::{self, Call, Ignore};
use crate::lane::spec::{Memory, NtoPass, OnDetection, TbhcClock};
use crate::lane::vehicle::mapping::Mapping;
use crate::lane::world::World;
use crate::lane::zones::Corner;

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
    /// Circumnavigating and mapping an obstacle (hm_fl 4; III.C, Fig. 3.8): see mapping.rs.
    Circumnavigate(Mapping),
}

/// Names of the mode codes (`Mode::code`), for traces and viewers.
pub const MODE_NAMES: [&str; 10] =
    ["queued", "transit", "disperse", "search", "position-check", "edge-stop", "classify", "pass", "avoid", "circumnavigate"];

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
        }
    }
}

#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Rank in the fleet (bug_avoid: a lower number has priority).
    pub id: u32,
    pub x: f64,
    pub y: f64,
    /// Position before the last move, for the step back after a TO (swap).
    pub px: f64,
    pub py: f64,
    pub heading: Heading,
    pub speed: f64,
    pub zone: usize,
    pub corner: Corner,
    pub mode: Mode,
    /// Seconds since release, reset to 1 at zone entry (clock); negative while queued.
    pub clock: i64,
    /// Wait this second: a higher-ranked vehicle is too close (bug_avoid: bbo).
    pub yield_next: bool,
    /// Seconds of free motion since the last random turn (for tbhc_clock = "since-turn").
    pub free_s: u32,
    /// A target in range that this vehicle failed to detect (detection p < 1), ignored until out of range.
    pub missed: Option<u32>,
    /// Bit set of targets this vehicle called TO (memory = "vehicle").
    pub known: Vec<u64>,
    /// The heading that takes it to its zone (transit).
    pub transit_heading: Heading,
    /// Its last TO and NTO calls (to_idx, nto_idx): passed by while circumnavigating.
    pub last_to: Option<u32>,
    pub last_nto: Option<u32>,
    /// Bit set of the rocks it has mapped itself (its own map when obstacles.shared_map = false).
    pub mapped: Vec<u64>,
    /// In transit, steps left of backing out of a pocket between rocks.
    pub backout: u8,
    /// The last second of its current quiet run (coast.rs).
    pub quiet_until: u32,
    /// The second in which the heading change falls due, if within the quiet run (coast.rs).
    pub turn_at: u32,
    /// The move of each quiet second of the run (coast.rs).
    pub coast_step: (f64, f64),
    /// True heading and navigation errors (kinematics.rs, navigation.rs); None: ideal and exact.
    pub dynamics: Option<Box<dynamics::Dynamics>>,
    /// Its lawnmower plan (lawnmower.rs); None: random search.
    pub lawn: Option<crate::lane::policy::lawnmower::Lawn>,
}

impl Vehicle {
    /// Vehicle `i` of the fleet: released from alternate corners, a pair every `interval` s (init_veh).
    pub fn new(i: usize, zone: usize, interval: u32, start: (f64, f64), corner: Corner, n_targets: usize, rules: &Rules) -> Vehicle {
        let up = Heading { x: 0.0, y: 1.0 }; // straight up the lane (psi = pi/2)
        Vehicle {
            id: i as u32,
            x: start.0,
            y: start.1,
            px: start.0,
            py: start.1,
            heading: up,
            speed: rules.transit_speed,
            zone,
            corner,
            mode: Mode::Queued,
            clock: -(interval as i64) * (i as i64 / 2),
            yield_next: false,
            free_s: 0,
            missed: None,
            known: if rules.memory == Memory::Vehicle { vec![0; n_targets.div_ceil(64)] } else { Vec::new() },
            transit_heading: up,
            last_to: None,
            last_nto: None,
            mapped: Vec::new(),
            backout: 0,
            quiet_until: 0,
            turn_at: 0,
            coast_step: (0.0, 0.0),
            dynamics: None,
            lawn: None,
        }
    }

    /// Vehicle `i` already searching in its zone at t = 0, at `(x, y)` heading `heading`
    /// (`fleet.start = "uniform"`).
    pub fn searching(i: usize, zone: usize, at: (f64, f64), heading: Heading, n_targets: usize, n_rocks: usize, rules: &Rules) -> Vehicle {
        let mut v = Vehicle::new(i, zone, 0, at, Corner::Left, n_targets, rules);
        v.mode = Mode::Search;
        v.speed = rules.search_speed;
        v.heading = heading;
        v.transit_heading = heading;
        v.clock = 0;
        if !rules.shared_map {
            v.mapped = vec![0; n_rocks.div_ceil(64)];
        }
        v
    }

    /// Whether the vehicle takes part in vehicle-to-vehicle avoidance (bug_avoid: clock >= 0).
    pub fn present(&self) -> bool {
        self.clock >= 0
    }

    /// One simulated second (move_one_sec followed by the main loop's heading-change check).
    pub fn second(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) {
        self.clock += 1;
        if self.clock <= 0 {
            return;
        }
        self.tick_navigation();
        if matches!(self.mode, Mode::Queued) {
            self.release(w, rules, rng);
        }
        let moved = self.serve(w, rules, rng);
        if moved && matches!(self.mode, Mode::Search | Mode::Pass { .. }) {
            self.free_s += 1;
        }
        // The periodic heading change falls due (II.C: forward for TBHC, stop, turn).
        if matches!(self.mode, Mode::Search) && self.lawn.is_none() && self.heading_change_due(rules) {
            self.mode = Mode::PositionCheck { waited: 0 };
        }
    }

    /// Whether the periodic heading change falls due this second (main loop: clock % tr_head_ch
    /// == 0; or, the text's rule, TBHC seconds of motion since the last turn).
    #[inline]
    pub(crate) fn heading_change_due(&self, rules: &Rules) -> bool {
        match rules.tbhc_clock {
            // (a 32-bit remainder: cheaper, and the clock is positive and small whenever searching)
            TbhcClock::ZoneEntry => self.clock > 0 && (self.clock as u32).is_multiple_of(rules.tbhc_s),
            TbhcClock::SinceTurn => self.free_s >= rules.tbhc_s,
        }
    }

    /// Serve the timed mode, then sense and move if free to; returns whether the vehicle moved.
    fn serve(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        if self.yield_next {
            self.yield_next = false;
            return false;
        }
        match &mut self.mode {
            Mode::Transit => return self.drive_transit(w, rules, rng),
            Mode::Queued | Mode::Disperse | Mode::Search => {}
            Mode::Circumnavigate(m) => {
                let m = *m;
                return self.serve_mapping(m, w, rules, rng);
            }
            Mode::Avoid => {
                self.back_off();
                self.lawn_blocked();
                return false;
            }
            Mode::PositionCheck { waited } => {
                *waited += 1;
                if *waited <= rules.position_check_s {
                    return false;
                }
                self.heading = match &self.lawn {
                    Some(l) => l.heading(),
                    None => rules.random_turn(self.heading, rng),
                };
                self.free_s = 0;
                self.mode = Mode::Search;
            }
            Mode::EdgeStop { waited } => {
                *waited += 1;
                if *waited <= rules.position_check_s {
                    return false;
                }
                self.mode = Mode::Search;
            }
            Mode::Classify { target, call, waited, wait } => {
                *waited += 1;
                if *waited < *wait {
                    return false;
                }
                match *call {
                    // lawnmower: hold the track past the object, whatever the call
                    _ if self.lawn.is_some() => {
                        self.mode = Mode::Pass { target: *target, passed: 0 };
                        self.heading = self.lawn.as_ref().map_or(self.heading, |l| l.heading());
                    }
                    // TO: one step back, turn 180 deg, position check, random turn (case 2: swap, psi += pi)
                    Call::To => {
                        self.back_off();
                        return false;
                    }
                    // NTO: drive on through the object (case 3 -> trafic 5)
                    Call::Nto => self.mode = Mode::Pass { target: *target, passed: 0 },
                }
            }
            Mode::Pass { target, passed } => {
                *passed += 1;
                let done = match rules.nto_pass {
                    NtoPass::Timed => *passed > rules.nto_pass_s,
                    NtoPass::Clear => !sensor::within(w.field, *target, self.x, self.y, 2.0 * rules.sensor_r),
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
        std::mem::swap(&mut self.x, &mut self.px);
        std::mem::swap(&mut self.y, &mut self.py);
        self.heading = self.heading.reversed();
        self.sync_heading();
        self.mode = Mode::PositionCheck { waited: 0 };
    }

    /// Where a step of `len` along `h` would take the vehicle.
    #[inline]
    pub(crate) fn ahead(&self, h: Heading, len: f64) -> (f64, f64) {
        (self.x + h.x * len, self.y + h.y * len)
    }

    /// Move `len` along the heading unless that leaves the lane or enters a rock's circle
    /// (the program lets vehicles do both); returns whether it moved.
    pub(crate) fn try_move(&mut self, len: f64, w: &World) -> bool {
        let (nx, ny) = self.ahead(self.heading, len);
        let lane = &w.field.lane;
        const EPS: f64 = 1e-9;
        if nx < -EPS || ny < -EPS || nx > lane.width + EPS || ny > lane.length + EPS || w.obstacles.inside(nx, ny) {
            return false;
        }
        self.px = self.x;
        self.py = self.y;
        self.x = nx;
        self.y = ny;
        self.sync_heading();
        true
    }

    /// Sense and move in sub-steps until something stops the vehicle or the second is over:
    /// the obstacle sensor first (srh_ob), then the target sensor (srh_tg), then the move.
    fn drive(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        let len = self.speed / rules.substeps as f64;
        let mut moved = false;
        for _ in 0..rules.substeps {
            if !w.obstacles.is_empty() {
                let f = self.facing();
                if let Some(c) = w.obstacles.sense(self.x, self.y, (f.x, f.y), rules.obstacle_r) {
                    self.meet_obstacle(c, w, rules);
                    return moved;
                }
            }
            if self.sense(w, rules, rng) {
                return moved;
            }
            if let Err((nx, ny)) = self.try_drive(self.lawn_len(len), w, rules) {
                // a rock the sector did not see (a glancing approach), or the lane's edge
                match w.obstacles.rock_at(nx, ny) {
                    Some(rock) => self.meet_obstacle(w.obstacles.contact_with(rock, self.x, self.y), w, rules),
                    None if self.lawn.is_some() => self.lawn_blocked(),
                    None => {
                        // the lane's edge (a corner can need both components mirrored)
                        let lane = &w.field.lane;
                        if self.dynamics.is_some() {
                            // with compass error the command may already point inward
                            self.mirror_outward(nx, ny, lane);
                        } else {
                            if nx < 0.0 || nx > lane.width {
                                self.heading.x = -self.heading.x;
                            }
                            if ny < 0.0 || ny > lane.length {
                                self.heading.y = -self.heading.y;
                            }
                        }
                        self.mode = Mode::EdgeStop { waited: 0 };
                    }
                }
                return moved;
            }
            moved = true;
            if self.lawn.is_some() {
                if self.lawn_moved() {
                    return moved;
                }
                continue;
            }
            if matches!(self.mode, Mode::Disperse) {
                // The program checks no boundary while dispersing; we reflect without stopping.
                w.field.lane.reflect(self.zone, self.x, self.y, &mut self.heading);
                if self.clock >= rules.dispersal_s as i64 {
                    self.mode = Mode::PositionCheck { waited: 0 };
                    return moved;
                }
            } else {
                let edge = w.field.lane.reflect(self.zone, self.x, self.y, &mut self.heading);
                if edge.stops(rules.edge_band_stop) {
                    self.mode = Mode::EdgeStop { waited: 0 };
                    return moved;
                }
            }
        }
        moved
    }

    /// An obstacle in the sector while searching: face it; circumnavigate and map it if it is
    /// unknown, else back off (srh_ob; move_one_sec).
    fn meet_obstacle(&mut self, c: crate::lane::obstacles::Contact, w: &mut World, rules: &Rules) {
        self.heading = Heading { x: c.dir.0, y: c.dir.1 };
        if self.knows_rock(c.rock, w, rules) {
            self.mode = Mode::Avoid;
        } else {
            self.start_mapping(c, w, rules);
        }
    }

    /// Whether the vehicle knows the rock: from the shared map, or from its own.
    pub(crate) fn knows_rock(&self, rock: u32, w: &World, rules: &Rules) -> bool {
        if rules.shared_map {
            w.board.rock_claimed[rock as usize]
        } else {
            has_bit(&self.mapped, rock)
        }
    }

    /// Look for a target; on detection stop and classify it. Returns whether the vehicle stopped.
    fn sense(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        // no target within range where the clearance bound says so (O(1); most calls)
        if w.field.target_clearance.at(self.x, self.y) > rules.sensor_r + 1e-7 {
            self.missed = None;
            return false;
        }
        if let Some(m) = self.missed {
            if !sensor::within(w.field, m, self.x, self.y, rules.sensor_r) {
                self.missed = None;
            }
        }
        let passing = match self.mode {
            Mode::Pass { target, .. } => Some(target),
            _ => None,
        };
        let ig = Ignore { passing, missed: self.missed, known: &self.known };
        let Some(t) = sensor::nearest(w.field, &w.board, rules, self.x, self.y, ig) else {
            return false;
        };
        if !self.detects(t, rules, rng) {
            return false;
        }
        if rules.on_detection == OnDetection::Count {
            // classify in passing and drive on (idealised sensor): a TO call takes the target out
            // of everyone's search (memory = fleet), an NTO call is ignored until out of range
            if self.classify(t, w, rules, rng).0 == Call::Nto {
                self.missed = Some(t);
            }
            return false;
        }
        let (call, wait) = self.classify(t, w, rules, rng);
        // The boundary check still runs at the stopping point (chk_bnd_area after cl_pr): it may
        // reflect the heading, and an NTO call in the edge band waits one second more (TC + 1).
        let edge = w.field.lane.reflect(self.zone, self.x, self.y, &mut self.heading);
        let extra = u32::from(call == Call::Nto && edge.stops(rules.edge_band_stop));
        self.mode = Mode::Classify { target: t, call, waited: 0, wait: wait + extra };
        true
    }

    /// The detection roll for target `t` (detection p per encounter): a miss is remembered, and
    /// the target ignored until it leaves the sensor circle.
    pub(crate) fn detects(&mut self, t: u32, rules: &Rules, rng: &mut Stream) -> bool {
        if rules.detection_p < 1.0 && !rng.chance(rules.detection_p) {
            self.missed = Some(t);
            return false;
        }
        true
    }

    /// Classify target `t` (cl_pr), remember the call, and return it with the time it costs.
    pub(crate) fn classify(&mut self, t: u32, w: &mut World, rules: &Rules, rng: &mut Stream) -> (Call, u32) {
        let call = sensor::classify(t, w.field, &mut w.board, rules, rng);
        match call {
            Call::To => {
                self.last_to = Some(t);
                if rules.memory == Memory::Vehicle {
                    set_bit(&mut self.known, t);
                }
                (call, rules.classify_s + rules.report_s)
            }
            Call::Nto => {
                self.last_nto = Some(t);
                (call, rules.classify_s)
            }
        }
    }
}
