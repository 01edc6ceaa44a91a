//! One search vehicle and its mode machine (Fig. 2.4; the appendix's move_one_sec).
//!
//! The thesis's program keeps two flags, `hm_fl` (transit / disperse / search) and `trafic`
//! (moving / position check / TO / NTO / boundary / pass); here they are one `Mode`. Each second
//! a vehicle first serves its timed mode (the `trafic` switch), then, if it may move, senses and
//! moves in sub-steps, then checks what the move brought (zone entry, dispersal end, boundary).

use crate::behavior::Rules;
use crate::field::{Corner, Heading};
use crate::rng::Stream;
use crate::scenario::{Memory, NtoPass, TbhcClock, Transit};
use crate::sensor::{self, Call, Ignore};
use crate::world::{Board, Field};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
}

#[derive(Debug, Clone)]
pub struct Vehicle {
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
}

impl Vehicle {
    /// Vehicle `i` of the fleet: released from alternate corners, a pair every `interval` s (init_veh).
    pub fn new(i: usize, zone: usize, interval: u32, start: (f64, f64), corner: Corner, n_targets: usize, rules: &Rules) -> Vehicle {
        Vehicle {
            x: start.0,
            y: start.1,
            px: start.0,
            py: start.1,
            heading: Heading { x: 0.0, y: 1.0 }, // straight up the lane (psi = pi/2)
            speed: rules.transit_speed,
            zone,
            corner,
            mode: Mode::Queued,
            clock: -(interval as i64) * (i as i64 / 2),
            yield_next: false,
            free_s: 0,
            missed: None,
            known: if rules.memory == Memory::Vehicle { vec![0; n_targets.div_ceil(64)] } else { Vec::new() },
        }
    }

    /// Whether the vehicle takes part in vehicle-to-vehicle avoidance (bug_avoid: clock >= 0).
    pub fn present(&self) -> bool {
        self.clock >= 0
    }

    /// One simulated second (move_one_sec followed by the main loop's heading-change check).
    pub fn second(&mut self, field: &Field, board: &mut Board, rules: &Rules, rng: &mut Stream) {
        self.clock += 1;
        if self.clock <= 0 {
            return;
        }
        if self.mode == Mode::Queued {
            self.release(field, rules, rng);
        }
        let moved = self.serve(field, board, rules, rng);
        if moved && matches!(self.mode, Mode::Search | Mode::Pass { .. }) {
            self.free_s += 1;
        }
        // The periodic heading change falls due (II.C: forward for TBHC, stop, turn).
        if self.mode == Mode::Search {
            let due = match rules.tbhc_clock {
                TbhcClock::ZoneEntry => self.clock % rules.tbhc_s as i64 == 0,
                TbhcClock::SinceTurn => self.free_s >= rules.tbhc_s,
            };
            if due {
                self.mode = Mode::PositionCheck { waited: 0 };
            }
        }
    }

    fn release(&mut self, field: &Field, rules: &Rules, rng: &mut Stream) {
        self.mode = Mode::Transit;
        if rules.transit == Transit::RandomHeading {
            // aim at a uniform point of the zone's seaward boundary (II.C text)
            let (lo, _) = field.lane.zone(self.zone);
            let tx = rng.range(0.0, field.lane.width);
            let (dx, dy) = (tx - self.x, lo - self.y);
            if dx != 0.0 || dy != 0.0 {
                self.heading = Heading::from_angle(dy.atan2(dx));
            }
        }
    }

    /// Serve the timed mode, then sense and move if free to; returns whether the vehicle moved.
    fn serve(&mut self, field: &Field, board: &mut Board, rules: &Rules, rng: &mut Stream) -> bool {
        if self.yield_next {
            self.yield_next = false;
            return false;
        }
        match &mut self.mode {
            Mode::Queued | Mode::Transit | Mode::Disperse | Mode::Search => {}
            Mode::PositionCheck { waited } => {
                *waited += 1;
                if *waited <= rules.position_check_s {
                    return false;
                }
                self.heading = rules.random_turn(self.heading, rng);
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
                    // TO: one step back, turn 180 deg, position check, random turn (case 2: swap, psi += pi)
                    Call::To => {
                        std::mem::swap(&mut self.x, &mut self.px);
                        std::mem::swap(&mut self.y, &mut self.py);
                        self.heading = self.heading.reversed();
                        self.mode = Mode::PositionCheck { waited: 0 };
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
                    NtoPass::Clear => !sensor::within(field, *target, self.x, self.y, 2.0 * rules.sensor_r),
                };
                if done {
                    self.mode = Mode::Search;
                }
            }
        }
        self.drive(field, board, rules, rng)
    }

    /// Sense and move in sub-steps until something stops the vehicle or the second is over.
    fn drive(&mut self, field: &Field, board: &mut Board, rules: &Rules, rng: &mut Stream) -> bool {
        let len = self.speed / rules.substeps as f64;
        let mut moved = false;
        for _ in 0..rules.substeps {
            if self.mode != Mode::Transit && self.sense(field, board, rules, rng) {
                return moved;
            }
            self.px = self.x;
            self.py = self.y;
            self.x += self.heading.x * len;
            self.y += self.heading.y * len;
            moved = true;
            match self.mode {
                Mode::Transit => {
                    if self.y >= field.lane.zone(self.zone).0 {
                        self.enter_zone(rules, rng);
                        return moved;
                    }
                }
                Mode::Disperse => {
                    // The program checks no boundary while dispersing; we reflect without stopping.
                    field.lane.reflect(self.zone, self.x, self.y, &mut self.heading);
                    if self.clock >= rules.dispersal_s as i64 {
                        self.mode = Mode::PositionCheck { waited: 0 };
                        return moved;
                    }
                }
                _ => {
                    let edge = field.lane.reflect(self.zone, self.x, self.y, &mut self.heading);
                    if edge.stops(rules.edge_band_stop) {
                        self.mode = Mode::EdgeStop { waited: 0 };
                        return moved;
                    }
                }
            }
        }
        moved
    }

    /// Zone entry: search speed, the dispersal heading, the clock restarted (chk_zone).
    fn enter_zone(&mut self, rules: &Rules, rng: &mut Stream) {
        self.mode = Mode::Disperse;
        self.speed = rules.search_speed;
        self.clock = 1;
        self.heading = rules.dispersal_heading(self.corner, rng);
    }

    /// Look for a target; on detection stop and classify it. Returns whether the vehicle stopped.
    fn sense(&mut self, field: &Field, board: &mut Board, rules: &Rules, rng: &mut Stream) -> bool {
        if let Some(m) = self.missed {
            if !sensor::within(field, m, self.x, self.y, rules.sensor_r) {
                self.missed = None;
            }
        }
        let passing = match self.mode {
            Mode::Pass { target, .. } => Some(target),
            _ => None,
        };
        let ig = Ignore { passing, missed: self.missed, known: &self.known };
        let Some(t) = sensor::nearest(field, board, rules, self.x, self.y, ig) else {
            return false;
        };
        if rules.detection_p < 1.0 && !rng.chance(rules.detection_p) {
            self.missed = Some(t);
            return false;
        }
        let call = sensor::classify(t, field, board, rules, rng);
        if call == Call::To && rules.memory == Memory::Vehicle {
            self.known[(t / 64) as usize] |= 1 << (t % 64);
        }
        let wait = match call {
            Call::To => rules.classify_s + rules.report_s,
            Call::Nto => rules.classify_s,
        };
        // The boundary check still runs at the stopping point (chk_bnd_area after cl_pr): it may
        // reflect the heading, and an NTO call in the edge band waits one second more (TC + 1).
        let edge = field.lane.reflect(self.zone, self.x, self.y, &mut self.heading);
        let extra = u32::from(call == Call::Nto && edge.stops(rules.edge_band_stop));
        self.mode = Mode::Classify { target: t, call, waited: 0, wait: wait + extra };
        true
    }
}
