//! Searching: sense and move in sub-steps (move_one_sec: srh_ob, srh_tg, the move, chk_bnd_area),
//! detection and classification of a target (II.C, II.D), and what an obstacle met brings (III.C).

use crate::common::bits::{has_bit, set_bit};
use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use crate::lane::area::Edge;
use crate::lane::rules::Rules;
use crate::lane::sensor::{self, Call, Ignore, SensorLaw};
use crate::lane::spec::{Memory, OnDetection};
use crate::lane::world::World;
use super::{Mode, Vehicle};
use crate::lane::motion::current::{self, Ground};
use crate::lane::motion::dynamics::believed;
use crate::lane::policy::SearchPlan;

impl Vehicle {
    /// Sense and move in sub-steps until something stops the vehicle or the second is over:
    /// the obstacle sensor first (srh_ob), then the target sensor (srh_tg), then the move.
    pub(crate) fn drive(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        let len = self.pose.speed / rules.motion.substeps as f64;
        let mut moved = false;
        for _ in 0..rules.motion.substeps {
            if !w.obstacles.is_empty() {
                let f = self.facing();
                if let Some(c) = w.obstacles.sense(self.pose.x, self.pose.y, (f.x, f.y), rules.obstacles.r) {
                    self.meet_obstacle(c, w, rules);
                    return moved;
                }
            }
            if self.meet_wreck(w, rules) {
                return moved;
            }
            if self.sense(w, rules, rng) {
                return moved;
            }
            if let Err((nx, ny)) = self.try_drive(self.move_len(len), w, rules) {
                // a rock the sector did not see (a glancing approach), or the lane's edge
                match w.obstacles.blocker(self.pose.x, self.pose.y, nx, ny) {
                    Some(rock) => self.meet_obstacle(w.obstacles.contact_with(rock, self.pose.x, self.pose.y), w, rules),
                    None => match self.assignment.plan.blocked() {
                        // the lawnmower ends its leg or step-over
                        Some(turn) => {
                            self.follow(turn);
                        }
                        None => {
                            // the lane's edge (a corner can need both components mirrored)
                            let area = &w.field.lane.area;
                            if self.dynamics.is_some() {
                                // with compass error the command may already point inward
                                area.mirror_outward(self.pose.x, self.pose.y, nx, ny, &mut self.pose.heading);
                            } else {
                                area.mirror_off(self.pose.x, self.pose.y, nx, ny, &mut self.pose.heading);
                            }
                            self.mode = Mode::EdgeStop { waited: 0 };
                            self.flight_reflected();
                        }
                    },
                }
                return moved;
            }
            moved = true;
            let (pose, dynamics) = (&self.pose, &self.dynamics);
            let step = (pose.x - pose.px, pose.y - pose.py);
            if let Some(turn) = self.assignment.plan.after_move(|| believed(pose, dynamics), step) {
                // the lawnmower turns at a leg's or a step-over's end, not at the zone's bounds
                if self.follow(turn) {
                    return moved;
                }
                continue;
            }
            if matches!(self.mode, Mode::Disperse) {
                // The program checks no boundary while dispersing; we reflect without stopping.
                w.field.lane.reflect(self.assignment.zone, self.pose.x, self.pose.y, &mut self.pose.heading);
                if self.clock.s >= rules.search.dispersal_s as i64 {
                    self.mode = Mode::PositionCheck { waited: 0 };
                    return moved;
                }
            } else {
                let edge = w.field.lane.reflect(self.assignment.zone, self.pose.x, self.pose.y, &mut self.pose.heading);
                if edge == (Edge::Band { reflected: true }) {
                    self.flight_reflected();
                }
                if edge.stops(rules.boundary.edge_band_stop) {
                    self.mode = Mode::EdgeStop { waited: 0 };
                    return moved;
                }
            }
        }
        moved
    }

    /// `drive` where none of its loop's checks can fire but the boundary's: one sub-step (a
    /// quiet run's), ideal motion, random search, no wreck or current, no obstacle within the
    /// obstacle sensor's range or the move's, no target within sensor range, the move inside
    /// the lane. None: not this case (nothing touched).
    /// (The one-pass turn second's, lane/events/turn.rs: drive itself stays as it was.)
    /// `AMONG`: the replication has obstacles (still water's second, out of line).
    #[inline(always)]
    pub(crate) fn drive_open<const AMONG: bool>(&mut self, w: &World, rules: &Rules) -> Option<bool> {
        if w.water.is_some() || !self.open_second::<AMONG>(w, rules) {
            return None;
        }
        // the sub-step's length, as drive's loop makes it (speed / 1)
        let (nx, ny) = self.ahead(self.pose.heading, self.pose.speed / rules.motion.substeps as f64);
        if w.field.lane.area.beyond(nx, ny, crate::lane::motion::MOVE_EPS) {
            return None;
        }
        Some(self.open_move(nx, ny, w, rules))
    }

    /// `drive_open` in a uniform current: the move `drift_move`'s sum, settled (held at the
    /// lane's edge or not); else `drive` (refused or swept out; nothing touched before).
    /// (Inlined into the current's one-pass second, which still water's does not carry.)
    #[inline(always)]
    pub(crate) fn drive_in_current(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        if let Some(water) = w.water.as_ref().filter(|_| self.open_second::<false>(w, rules)) {
            let len = self.pose.speed / rules.motion.substeps as f64;
            let (x, y, h) = (self.pose.x, self.pose.y, self.pose.heading);
            let cmd = (h.x * len, h.y * len);
            let d = water.uniform_drift(w.board.now);
            let end = (x + (cmd.0 + d.0), y + (cmd.1 + d.1));
            if let Ground::Move(nx, ny) = current::settle(&w.field.lane.area, water, (x + cmd.0, y + cmd.1), end, d, crate::lane::motion::MOVE_EPS) {
                return self.open_move(nx, ny, w, rules);
            }
        }
        self.drive(w, rules, rng)
    }

    /// Whether none of drive's loop's checks can fire but the boundary's, whatever the move (a
    /// still water move's among obstacles, `AMONG`).
    #[inline(always)]
    fn open_second<const AMONG: bool>(&self, w: &World, rules: &Rules) -> bool {
        rules.motion.straight_runs()
            && self.dynamics.is_none()
            && matches!(self.mode, Mode::Search)
            && matches!(self.assignment.plan, SearchPlan::Random)
            && if AMONG { w.obstacles.clear_within(self.pose.x, self.pose.y, rules.obstacles.r.max(self.pose.speed)) } else { w.obstacles.is_empty() }
            && w.wrecks.is_empty()
            && w.field.target_clearance.at(self.pose.x, self.pose.y) > rules.sensor.r + 1e-7
    }

    /// The open second's move to (nx, ny): sensing found nothing in range; the move
    /// (try_move); the boundary check (chk_bnd_area). Returns that it moved.
    #[inline(always)]
    fn open_move(&mut self, nx: f64, ny: f64, w: &World, rules: &Rules) -> bool {
        self.memory.missed = None;
        self.pose.px = self.pose.x;
        self.pose.py = self.pose.y;
        self.pose.x = nx;
        self.pose.y = ny;
        let edge = w.field.lane.reflect(self.assignment.zone, self.pose.x, self.pose.y, &mut self.pose.heading);
        if edge == (Edge::Band { reflected: true }) {
            self.flight_reflected();
        }
        if edge.stops(rules.boundary.edge_band_stop) {
            self.mode = Mode::EdgeStop { waited: 0 };
        }
        true
    }

    /// The zone's edge reflected the heading: a Lévy flight ends, the next begins from here
    /// (lane/policy/levy.rs).
    fn flight_reflected(&mut self) {
        if self.assignment.plan.reflected() {
            self.clock.free_s = 0;
        }
    }

    /// An obstacle in the sector while searching: face it; circumnavigate and map it if it is
    /// unknown, else back off (srh_ob; move_one_sec).
    fn meet_obstacle(&mut self, c: crate::lane::obstacles::Contact, w: &mut World, rules: &Rules) {
        // the point sensed is marked found (srh_ob; counted with obstacles.mapped_counts = "points")
        w.mark_point(c.point);
        self.pose.heading = Heading { x: c.dir.0, y: c.dir.1 };
        if self.knows_rock(c.rock, w, rules) {
            self.mode = Mode::Avoid;
        } else if rules.obstacles.wall_follow_rocks || w.obstacles.shape_of(c.rock).is_some() {
            self.start_follow(c.rock, w);
        } else {
            self.start_mapping(c, w, rules);
        }
    }

    /// Whether the vehicle knows the rock: from the shared map, or from its own.
    pub(crate) fn knows_rock(&self, rock: u32, w: &World, rules: &Rules) -> bool {
        if rules.obstacles.shared_map {
            match w.comms.as_deref() {
                // limited communication: its own view of the shared map (lane/comms)
                Some(net) if net.shares_rocks() => net.knows_rock(self.id, rock),
                _ => w.board.rock_claimed[rock as usize],
            }
        } else {
            has_bit(&self.memory.mapped, rock)
        }
    }

    /// Look for a target; on detection stop and classify it. Returns whether the vehicle stopped.
    fn sense(&mut self, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        // no target within range where the clearance bound says so (O(1); most calls)
        if w.field.target_clearance.at(self.pose.x, self.pose.y) > rules.sensor.r + 1e-7 {
            self.memory.missed = None;
            return false;
        }
        if let Some(m) = self.memory.missed {
            if !sensor::within(w.field, m, self.pose.x, self.pose.y, rules.sensor.r) {
                self.memory.missed = None;
            }
        }
        let passing = match self.mode {
            Mode::Pass { target, .. } => Some(target),
            _ => None,
        };
        let Some(t) = self.candidate(w, rules, passing) else {
            return false;
        };
        if rules.sensor.law == SensorLaw::Definite && !self.detects(t, rules, rng) {
            return false;
        }
        if rules.sensor.on_detection == OnDetection::Count {
            // classify in passing and drive on (idealised sensor): a TO call takes the target out
            // of everyone's search (memory = fleet), an NTO call is ignored until out of range
            if self.classify(t, w, rules, rng).0 == Call::Nto {
                self.memory.missed = Some(t);
            }
            return false;
        }
        let (call, wait) = self.classify(t, w, rules, rng);
        // The boundary check still runs at the stopping point (chk_bnd_area after cl_pr): it may
        // reflect the heading, and an NTO call in the edge band waits one second more (TC + 1).
        let edge = w.field.lane.reflect(self.assignment.zone, self.pose.x, self.pose.y, &mut self.pose.heading);
        let extra = u32::from(call == Call::Nto && edge.stops(rules.boundary.edge_band_stop));
        if edge == (Edge::Band { reflected: true }) {
            self.flight_reflected();
        }
        self.mode = Mode::Classify { target: t, call, waited: 0, wait: wait + extra };
        true
    }

    /// The target the sensor finds now, if any (`passing`: the object it is passing, ignored):
    /// the nearest eligible one in range (the definite sensor, its roll still to come), or a
    /// graded law's draw of this sub-step from the detection stream (lane/sensor/graded.rs).
    pub(crate) fn candidate(&self, w: &mut World, rules: &Rules, passing: Option<u32>) -> Option<u32> {
        // a graded law's stream, out of the world while the memory's view is borrowed from it
        let mut draws = w.detect.take();
        let ig = Ignore { passing, missed: self.memory.missed, known: self.known_targets(w, rules) };
        let found = match &rules.sensor.law {
            SensorLaw::Definite => sensor::nearest(w.field, &w.board, &rules.sensor, self.pose.x, self.pose.y, ig),
            SensorLaw::Graded(law) => {
                let stream = draws.as_mut().expect("a graded sensor's world has its detection stream");
                law.detect(w.field, &w.board, &rules.sensor, (self.pose.x, self.pose.y), ig, stream)
            }
        };
        w.detect = draws;
        found
    }

    /// The targets its memory holds as called TO: its own calls, or its view of the fleet's
    /// (limited communication, lane/comms).
    #[inline]
    pub(crate) fn known_targets<'a>(&'a self, w: &'a World, rules: &Rules) -> &'a [u64] {
        match w.comms.as_deref() {
            Some(net) if rules.sensor.memory == Memory::Linked => net.targets_of(self.id),
            _ => &self.memory.known,
        }
    }

    /// The detection roll for target `t` (detection p per encounter): a miss is remembered, and
    /// the target ignored until it leaves the sensor circle.
    pub(crate) fn detects(&mut self, t: u32, rules: &Rules, rng: &mut Stream) -> bool {
        if !sensor::detected(&rules.sensor, rng) {
            self.memory.missed = Some(t);
            return false;
        }
        true
    }

    /// Classify target `t` (cl_pr), remember the call, and return it with the time it costs.
    pub(crate) fn classify(&mut self, t: u32, w: &mut World, rules: &Rules, rng: &mut Stream) -> (Call, u32) {
        let call = sensor::classify(t, w.field, &mut w.board, &rules.sensor, rng);
        match call {
            Call::To => {
                self.memory.last_to = Some(t);
                w.tell_to(self.id, t);
                self.log_find(t, w, rules);
                if rules.sensor.memory == Memory::Vehicle {
                    set_bit(&mut self.memory.known, t);
                }
                (call, rules.sensor.classify_s + rules.sensor.report_s)
            }
            Call::Nto => {
                self.memory.last_nto = Some(t);
                (call, rules.sensor.classify_s)
            }
        }
    }
}
