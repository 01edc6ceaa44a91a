//! Circumnavigation and mapping of an obstacle (III.C pseudo-algorithm, Fig. 3.8; the program's
//! hm_fl 4 with trafic 6-9, srh_ob, chk_tg_po, chk_stob).
//!
//! While the sector sees the obstacle: turn left 50 deg from the bearing of the closest point.
//! Then stop, drive forward one step, turn right 90 deg, and sense again. Back near the start
//! after more than five steps: estimate the diameter from the points sensed on the way, report
//! position and size (TC), classify it operational (diameter >= OO_crt) or not, turn left 90 deg
//! and resume the search.
//!
//! Corrections of the program, each marked below: a known target beside or behind the vehicle
//! does not stop it (the program froze there for the rest of the mission); the left-turn loop is
//! bounded; a move never leaves the lane or enters a rock; a rock against the lane's edge is
//! mapped from the side seen (flagged partial); an unfinished circumnavigation is abandoned
//! after `obstacles.max_mapping_s`.

use crate::common::math;
use crate::common::bits::set_bit;
use crate::common::geometry::{Heading, Turn};
use crate::common::rng::Stream;
use crate::lane::obstacles::Contact;
use crate::lane::rules::Rules;
use crate::lane::sensor::SensorLaw;
use crate::lane::spec::MappingTargetStop;
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::{RockNews, RockOutcome, World};

// The program's 50 deg left turn (0.8727 rad), 90 deg right and left: their sines and cosines
// as math::sin_cos gives them (tested below), so a mapping's second computes none.
const LEFT_50: Turn = Turn { sin: 0.7660671806104175, cos: 0.6427605112260757 };
const RIGHT_90: Turn = Turn { sin: -1.0, cos: 6.123233995736766e-17 };
const LEFT_90: Turn = Turn { sin: 1.0, cos: 6.123233995736766e-17 };

/// What a circumnavigating vehicle is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    /// Stopped after clearing the obstacle to its left; next: one step forward (trafic 6).
    Clear { waited: u32 },
    /// Stepped forward: turn right 90 deg, sense, step (trafic 7).
    Hug,
    /// Classifying (and reporting) a target met on the way (trafic 8).
    Classify { waited: u32, wait: u32 },
    /// Back at the start: reporting position and size (trafic 9).
    Report { waited: u32 },
}

/// One circumnavigation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mapping {
    pub rock: u32,
    /// Where the circumnavigation began (obpo).
    pub start: (f64, f64),
    /// Forward steps so far (ob_turn).
    pub steps: u32,
    /// Second it began.
    pub since: u32,
    pub phase: Phase,
    /// Bounding box of the points of this rock sensed so far: min x, max x, min y, max y.
    pub bbox: [f64; 4],
}

impl Vehicle {
    /// First contact with an unmapped obstacle: claim it, then clear it to the left (srh_ob).
    pub(crate) fn start_mapping(&mut self, c: Contact, w: &mut World, rules: &Rules) {
        w.board.rock_claimed[c.rock as usize] = true;
        w.tell_rock(self.id, c.rock, RockNews::Claimed);
        w.board.circumnavigations += 1;
        let (px, py) = w.obstacles.points[c.point as usize];
        // the point as placed on the vehicle's map: off by its position-fix error (common/navigation.rs)
        let (ex, ey) = self.nav_error();
        let (px, py) = (px + ex, py + ey);
        let mut m = Mapping {
            rock: c.rock,
            start: (self.pose.x, self.pose.y),
            steps: 0,
            since: w.board.now,
            phase: Phase::Clear { waited: 0 },
            bbox: [px, px, py, py],
        };
        self.clear_left(c, &mut m, w, rules);
        self.mode = Mode::Circumnavigate(m);
    }

    /// Turn left 50 deg from the closest point while the sector sees an obstacle; bounded at
    /// eight turns (the program can loop for ever), after which the vehicle backs off.
    fn clear_left(&mut self, first: Contact, m: &mut Mapping, w: &mut World, rules: &Rules) {
        let mut c = first;
        for _ in 0..8 {
            // every point sensed is marked found (srh_ob; counted with obstacles.mapped_counts = "points")
            w.mark_point(c.point);
            m.note(c, w, self.nav_error());
            self.pose.heading = Heading { x: c.dir.0, y: c.dir.1 }.turned(LEFT_50);
            match w.obstacles.sense(self.pose.x, self.pose.y, (self.pose.heading.x, self.pose.heading.y), rules.obstacles.r) {
                None => return,
                Some(next) => c = next,
            }
        }
        std::mem::swap(&mut self.pose.x, &mut self.pose.px);
        std::mem::swap(&mut self.pose.y, &mut self.pose.py);
        self.pose.heading = self.pose.heading.reversed();
    }

    /// One second of circumnavigation.
    pub(crate) fn serve_mapping(&mut self, mut m: Mapping, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        if w.board.now.saturating_sub(m.since) > rules.obstacles.max_mapping_s {
            // corrected: give up, so that others may try (the program has no bound)
            if w.board.rocks[m.rock as usize].mapped_s < 0 {
                w.board.rock_claimed[m.rock as usize] = false;
            }
            w.tell_rock(self.id, m.rock, RockNews::Released);
            self.mode = Mode::PositionCheck { waited: 0 };
            return false;
        }
        match &mut m.phase {
            Phase::Clear { waited } => {
                *waited += 1;
                if *waited <= rules.search.position_check_s {
                    self.mode = Mode::Circumnavigate(m);
                    return false;
                }
                m.steps += 1;
                m.phase = Phase::Hug;
            }
            Phase::Hug => self.pose.heading = self.pose.heading.turned(RIGHT_90),
            Phase::Classify { waited, wait } => {
                *waited += 1;
                if *waited <= *wait {
                    self.mode = Mode::Circumnavigate(m);
                    return false;
                }
                m.phase = Phase::Clear { waited: 0 };
            }
            Phase::Report { waited } => {
                *waited += 1;
                if *waited < rules.sensor.classify_s {
                    self.mode = Mode::Circumnavigate(m);
                    return false;
                }
                // turn left 90 deg and resume the search (trafic 9 -> 1)
                self.pose.heading = self.pose.heading.turned(LEFT_90);
                self.mode = Mode::PositionCheck { waited: 0 };
                return self.step_off(w, rules);
            }
        }
        self.drive_mapping(m, w, rules, rng)
    }

    /// After the report: one move in search mode, then the position check.
    fn step_off(&mut self, w: &mut World, rules: &Rules) -> bool {
        let len = self.pose.speed / rules.motion.substeps as f64;
        if let Some(c) = w.obstacles.sense(self.pose.x, self.pose.y, (self.pose.heading.x, self.pose.heading.y), rules.obstacles.r) {
            w.mark_point(c.point);
            return false;
        }
        let moved = self.try_move(len, w);
        if moved {
            w.field.lane.reflect(self.assignment.zone, self.pose.x, self.pose.y, &mut self.pose.heading);
        }
        moved
    }

    /// Sense and step while circumnavigating.
    fn drive_mapping(&mut self, mut m: Mapping, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        let len = self.pose.speed / rules.motion.substeps as f64;
        let mut moved = false;
        for _ in 0..rules.motion.substeps {
            if let Some(c) = w.obstacles.sense(self.pose.x, self.pose.y, (self.pose.heading.x, self.pose.heading.y), rules.obstacles.r) {
                self.clear_left(c, &mut m, w, rules);
                m.phase = Phase::Clear { waited: 0 };
                break;
            }
            if self.meet_target(&mut m, w, rules, rng) {
                break;
            }
            if !self.try_move(len, w) {
                let (nx, ny) = self.ahead(self.pose.heading, len);
                if w.obstacles.blocks(self.pose.x, self.pose.y, nx, ny) {
                    // corrected: a rock the sector missed is cleared like any obstacle
                    self.pose.heading = self.pose.heading.turned(LEFT_50);
                    m.phase = Phase::Clear { waited: 0 };
                } else {
                    // corrected: a rock against the lane's edge cannot be gone round (the program
                    // drove out of the lane): map it from the side seen, flagged partial
                    self.finish_mapping(&mut m, w, rules, true);
                }
                break;
            }
            moved = true;
            let (sx, sy) = m.start;
            let r = rules.obstacles.r;
            if m.steps > 5 && (self.pose.x - sx).abs() < r && (self.pose.y - sy).abs() < r {
                self.finish_mapping(&mut m, w, rules, false);
                break;
            }
        }
        self.mode = Mode::Circumnavigate(m);
        moved
    }

    /// A target in range while circumnavigating. Its last TO or NTO target: if it is ahead
    /// (+-45 deg), turn left 50 deg from it (chk_tg_po) and stop; if not, drive on (corrected:
    /// the program stopped every second, for ever; `obstacles.mapping_target_stop = "in-range"`
    /// keeps its rule). Any other target is classified as usual.
    fn meet_target(&mut self, m: &mut Mapping, w: &mut World, rules: &Rules, rng: &mut Stream) -> bool {
        // the nearest in range, or a graded law's draw (issue #26): what the search's sensing finds
        let Some(t) = self.candidate(w, rules, None) else {
            return false;
        };
        let tg = &w.field.targets[t as usize];
        let (dx, dy) = (tg.x - self.pose.x, tg.y - self.pose.y);
        let d = math::hypot(dx, dy).max(1e-12);
        let ahead = dx * self.pose.heading.x + dy * self.pose.heading.y >= d * std::f64::consts::FRAC_1_SQRT_2;
        let turn_away = |v: &mut Vehicle| v.pose.heading = Heading { x: dx / d, y: dy / d }.turned(LEFT_50);
        if Some(t) == self.memory.last_to || Some(t) == self.memory.last_nto {
            match rules.obstacles.mapping_target_stop {
                MappingTargetStop::Ahead if !ahead => return false,
                MappingTargetStop::Ahead => turn_away(self),
                // the program: stop wherever it lies; turn only from the last TO target ahead (chk_tg_po)
                MappingTargetStop::InRange if ahead && Some(t) == self.memory.last_to => turn_away(self),
                MappingTargetStop::InRange => {}
            }
            m.phase = Phase::Clear { waited: 0 };
            return true;
        }
        if rules.sensor.law == SensorLaw::Definite && !self.detects(t, rules, rng) {
            return false;
        }
        let (_, wait) = self.classify(t, w, rules, rng);
        if ahead {
            turn_away(self);
        }
        m.phase = Phase::Classify { waited: 0, wait };
        true
    }

    /// Back near the start: estimate the rock from the points sensed, record it (chk_stob).
    fn finish_mapping(&mut self, m: &mut Mapping, w: &mut World, rules: &Rules, partial: bool) {
        let [x0, x1, y0, y1] = m.bbox;
        let est_d = (x1 - x0).max(y1 - y0);
        let rock = m.rock as usize;
        if w.board.rocks[rock].mapped_s < 0 {
            w.board.rocks[rock] = RockOutcome {
                mapped_s: w.board.now as i64,
                by: self.id as i64,
                est_x: (x0 + x1) / 2.0,
                est_y: (y0 + y1) / 2.0,
                est_d,
                operational: est_d >= rules.obstacles.operational_d,
                partial,
                ..RockOutcome::default()
            };
            w.board.mapped_count += 1;
        }
        set_bit(&mut self.memory.mapped, m.rock);
        w.tell_rock(self.id, m.rock, RockNews::Mapped);
        w.mark_box(m.bbox);
        m.phase = Phase::Report { waited: 0 };
    }
}

impl Mapping {
    /// Seconds left only waiting after second `now` (`serve_mapping`'s rules): stopped after
    /// clearing the obstacle, classifying a target met, or reporting; none from the second the
    /// mapping is given up (`now - since > max_mapping_s`).
    #[inline]
    pub fn waits_left(&self, now: u32, rules: &Rules) -> u32 {
        let waits = match self.phase {
            // a stop's second waits while its count after it is <= position_check_s
            Phase::Clear { waited } => rules.search.position_check_s.saturating_sub(waited),
            // ... <= the classification's wait
            Phase::Classify { waited, wait } => wait.saturating_sub(waited),
            // ... < classify_s
            Phase::Report { waited } => rules.sensor.classify_s.saturating_sub(waited + 1),
            Phase::Hug => 0,
        };
        waits.min(self.since.saturating_add(rules.obstacles.max_mapping_s).saturating_sub(now))
    }

    /// `k` of its waiting seconds counted (as `serve_mapping` counts each).
    #[inline]
    pub fn waited(&mut self, k: u32) {
        if let Phase::Clear { waited } | Phase::Classify { waited, .. } | Phase::Report { waited } = &mut self.phase {
            *waited += k;
        }
    }

    /// Add a sensed point of this mapping's rock to the estimate.
    /// `err`: the vehicle's position-fix error, which the mapped point carries.
    fn note(&mut self, c: Contact, w: &World, err: (f64, f64)) {
        if c.rock == self.rock {
            let (px, py) = w.obstacles.points[c.point as usize];
            let (px, py) = (px + err.0, py + err.1);
            self.bbox = [self.bbox[0].min(px), self.bbox[1].max(px), self.bbox[2].min(py), self.bbox[3].max(py)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fixed_turns_are_their_angles_sines_and_cosines() {
        for (t, a) in [(LEFT_50, 0.8727), (RIGHT_90, -std::f64::consts::FRAC_PI_2), (LEFT_90, std::f64::consts::FRAC_PI_2)] {
            let of = Turn::of(a);
            assert!(t.sin.to_bits() == of.sin.to_bits() && t.cos.to_bits() == of.cos.to_bits(), "{a}");
        }
    }
}
