//! Vehicle failures (issue #25, `[failures]`): when a vehicle fails and what it does then.
//!
//! Each vehicle's failure second is drawn once, from its own stream, for its release: it fails
//! at launch with probability `release_p` (the risk concentrates at launch and recovery: Brito &
//! Griffiths, JTECH 35(4), 2018), else after an exponential operating time T of rate
//! `rate_per_h` counted from its release (a constant hazard while operating: Griffiths et al.,
//! Underwater Technology, 2003). It works the whole seconds before T and fails at the start of
//! the next: released at second r, it fails at second r + floor(T), so it has failed by the end
//! of a mission of D s with probability 1 - exp(-rate (D - r + 1)). A failed vehicle does
//! nothing more (`Mode::Failed`): it leaves the water, or stays where it stopped as a point
//! obstacle the others sense and back away from (lane/obstacles/wrecks.rs); either way it
//! leaves vehicle-to-vehicle avoidance. A launch failure never leaves its release point and
//! leaves no wreck. A mapping it had begun and not finished is given up (the rock unclaimed),
//! as an abandoned one is.
//!
//! With `reporting = "on-recovery"`, what a vehicle found reaches the planner only if it is
//! delivered (`delivered`: still working at the mission's end, and with a limited station range
//! reached by the station then, lane/comms `Net::recovered`): the identified count, the
//! per-target identifications, the clearance curve and the false alarms are recounted from the
//! delivered vehicles' own TO calls (`recover`), so that every identification counted is one a
//! delivered vehicle made. During the mission the board still coordinates the fleet as the
//! thesis's does (with `targets.memory = "fleet"` the others skip what a failed vehicle called).

use crate::common::geometry::floor;
use crate::common::math;
use crate::common::rng::Stream;
use crate::lane::rules::{FailureRules, Rules};
use crate::lane::spec::OnFailure;
use crate::lane::world::{Board, Field, World};
use super::{Mode, Vehicle};

/// Key of the failure streams (one per vehicle, forked from the replication's stream without
/// advancing it), so that scenarios without failures draw exactly what they always drew.
const FAILURES: u64 = 0xFA11_ED00_0000_0025;

/// `Clock::fails_at` of a vehicle that does not fail.
pub const NEVER: u32 = u32::MAX;

/// `Mode::Failed`'s code (the last of `MODE_NAMES`).
pub const FAILED_CODE: u8 = 12;

/// A failed vehicle's seconds left only waiting: the rest of any mission (`Mode::waits_left`).
pub const FAILED_WAITS: u32 = u32::MAX / 4;

impl Vehicle {
    /// Whether it has failed.
    #[inline]
    pub fn failed(&self) -> bool {
        matches!(self.mode, Mode::Failed)
    }

    /// Draw its failure second (`clock.fails_at`) from its own stream: a launch failure at its
    /// release second, else release + floor(T), T exponential at the rate (the two uniforms are
    /// drawn whatever the settings, so a study over the rate sees the same unit exponentials).
    pub fn draw_failure(&mut self, f: &FailureRules, rng: &Stream) {
        let mut s = rng.fork(FAILURES ^ self.id as u64);
        let launch = s.uniform();
        let e = -math::ln(1.0 - s.uniform());
        // its first second: the one at which its clock reaches 1 (released, or searching from t = 0)
        let release = (1 - self.clock.s).max(1) as u64;
        self.clock.fails_at = if launch < f.release_p {
            release as u32
        } else if f.rate_per_s > 0.0 {
            let worked = floor(e / f.rate_per_s);
            if worked < (NEVER as u64 - release) as f64 { (release + worked as u64) as u32 } else { NEVER }
        } else {
            NEVER
        };
    }

    /// Fail at the start of this second (`second`'s check of `clock.fails_at`): an unfinished
    /// mapping is given up, a wreck is left where it stopped (obstacle mode, once launched).
    pub(crate) fn fail(&mut self, w: &mut World, rules: &Rules) {
        match self.mode {
            Mode::Failed => return,
            Mode::Circumnavigate(m) if w.board.rocks[m.rock as usize].mapped_s < 0 => w.board.rock_claimed[m.rock as usize] = false,
            Mode::Follow(f) if !f.escape && w.board.rocks[f.ob as usize].mapped_s < 0 => w.board.rock_claimed[f.ob as usize] = false,
            _ => {}
        }
        if rules.failures.on_failure == OnFailure::Obstacle && !matches!(self.mode, Mode::Queued) {
            w.wrecks.add(self.pose.x, self.pose.y);
        }
        self.mode = Mode::Failed;
    }

    /// A wreck in the obstacle sensor's sector (searching, dispersing or passing: where a rock is
    /// met): face it and back away, as from a rock it knows. Returns whether it stopped.
    #[inline]
    pub(super) fn meet_wreck(&mut self, w: &World, rules: &Rules) -> bool {
        if w.wrecks.is_empty() {
            return false;
        }
        let f = self.facing();
        let Some(dir) = w.wrecks.sense(self.pose.x, self.pose.y, (f.x, f.y), rules.obstacles.r) else {
            return false;
        };
        self.pose.heading = crate::common::geometry::Heading { x: dir.0, y: dir.1 };
        self.mode = Mode::Avoid;
        true
    }

    /// Keep a TO call on target `t` for reporting at recovery (only then).
    #[inline]
    pub(super) fn log_find(&mut self, t: u32, w: &World, rules: &Rules) {
        if rules.failures.recovers {
            self.memory.finds.push((t, w.board.now));
        }
    }
}

/// Whether what `v` found reaches the planner under on-recovery reporting: it is still working
/// at the mission's end and the station reaches it then (`reached`: through a chain of links,
/// with a limited station range, lane/comms `Net::recovered`; always, with an unlimited one).
pub fn delivered(v: &Vehicle, reached: bool) -> bool {
    !v.failed() && reached
}

/// Vehicles failed by the mission's end.
pub fn failed_count(fleet: &[Vehicle]) -> u32 {
    fleet.iter().filter(|v| v.failed()).count() as u32
}

/// On-recovery reporting at the mission's end: the board's identifications, identified count
/// and false alarms, and the clearance `curve` (threats identified by each whole minute),
/// recounted from the TO calls of the delivered vehicles only (`reached[i]`: the station
/// reaches vehicle i at recovery); returns each target's first delivered TO call (second;
/// u32::MAX: none), from which [risk]'s corridor counts are recounted.
pub fn recover(fleet: &[Vehicle], reached: &[bool], field: &Field, board: &mut Board, curve: &mut [u32]) -> Vec<u32> {
    let mut first = vec![u32::MAX; board.identified.len()];
    board.false_alarms = 0;
    for v in fleet.iter().zip(reached).filter(|&(v, &r)| delivered(v, r)).map(|(v, _)| v) {
        for &(t, s) in &v.memory.finds {
            if field.targets[t as usize].threat {
                first[t as usize] = first[t as usize].min(s);
            } else {
                board.false_alarms += 1;
            }
        }
    }
    board.identified.iter_mut().zip(&first).for_each(|(id, &s)| *id = s != u32::MAX);
    board.identified_count = board.identified.iter().filter(|&&b| b).count() as u32;
    for (m, c) in curve.iter_mut().enumerate() {
        *c = first.iter().filter(|&&s| (s as u64) <= 60 * m as u64).count() as u32;
    }
    first
}
