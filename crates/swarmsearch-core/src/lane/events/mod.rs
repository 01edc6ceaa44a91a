//! The event engine (issue #13): a replication's seconds with a vehicle visited only at its
//! events, its full seconds (the end of a quiet run, quiet.rs, or every second while it is not
//! in one), which come out of a timing wheel of seconds (wheel.rs) in rank order. Between them a
//! vehicle is not touched: its quiet seconds are replayed, with the very additions its full
//! seconds would make, when someone needs its state (a pair within the avoidance distance,
//! sweep.rs; a watcher; its next full second; the mission's end). Results are bit-identical to
//! `Stepping::Plain` (lane/replication.rs), which visits every vehicle every second
//! (tests/stepping.rs).
//!
//! The engine owns its state: one `Quiet` per vehicle, beside the fleet, and the wheel; the
//! vehicles (lane/vehicle) are stepped through `Vehicle::second` as the plain loop steps them.

pub mod ahead;
pub mod failures;
mod columns;
pub mod dynamic;
pub mod quiet;
pub mod sweep;
pub mod turn;
pub mod wheel;

use crate::common::kinematics::KinModel;
use crate::common::lanes::euler::Steps;
use crate::common::rng::Stream;
use crate::lane::replication::{Model, Tally};
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::{Board, World};
use quiet::Quiet;
use sweep::Sweep;
use wheel::{pop, Wheel};

impl Model {
    /// Run the seconds of a replication on the event engine; returns its last second.
    /// `watch`, when `watching`, sees the whole fleet (replayed to the second) after every second.
    pub(crate) fn run_events(
        &self,
        w: &mut World,
        fleet: &mut [Vehicle],
        rng: &mut Stream,
        tally: &mut Tally,
        watching: bool,
        watch: &mut impl FnMut(u32, &[Vehicle], &Board),
    ) -> u32 {
        // which one-pass second (turn.rs), if any: each its own copy of the loop below, the
        // pass inlined into it
        let open = !self.needs_plain() && turn::open(w, &self.rules);
        match (open, w.water.is_some(), w.obstacles.is_empty()) {
            (false, _, _) => self.run_seconds::<NONE>(w, fleet, rng, tally, watching, watch),
            (true, false, true) => self.run_seconds::<BARE>(w, fleet, rng, tally, watching, watch),
            (true, false, false) => self.run_seconds::<AMONG>(w, fleet, rng, tally, watching, watch),
            (true, true, _) => self.run_seconds::<CURRENT>(w, fleet, rng, tally, watching, watch),
        }
    }

    /// `run_events` with one-pass second `PASS`.
    fn run_seconds<const PASS: u8>(
        &self,
        w: &mut World,
        fleet: &mut [Vehicle],
        rng: &mut Stream,
        tally: &mut Tally,
        watching: bool,
        watch: &mut impl FnMut(u32, &[Vehicle], &Board),
    ) -> u32 {
        let rules = &self.rules;
        let coasting = !self.needs_plain();
        let (dynamic, ideal) = (dynamic::open(w, rules), rules.motion.kinematics.model == KinModel::Ideal);
        let mut steps_ahead = ahead::on(rules).then(Box::<Steps>::default);
        let mut full = Wheel::new(fleet.len());
        let mut quiet = vec![Quiet::default(); fleet.len()];
        for (i, (v, q)) in fleet.iter().zip(quiet.iter_mut()).enumerate() {
            // a queued vehicle's seconds until its release only count its clock (clock <= 0)
            q.start(v, 0);
            q.until = if matches!(v.mode, Mode::Queued) { (-v.clock.s) as u32 } else { 0 };
            full.insert(i, q.until + 1, 0);
        }
        let mut sweep = Sweep::new(rules, (w.field.lane.width, w.field.lane.length), w.water.as_ref(), fleet);
        let failures = failures::Failures::new(fleet, rules);
        let duration = self.scenario.mission.duration_s;
        let mut end = duration;
        for t in 1..=duration {
            w.board.now = t;
            if let Some(steps) = steps_ahead.as_mut() {
                ahead::predict(fleet, rules, steps);
            }
            for k in 0..full.words() {
                let mut word = full.take(t, k);
                while let Some(i) = pop(&mut word, k) {
                    let (v, q) = (&mut fleet[i], &mut quiet[i]);
                    if q.until + 1 != t {
                        // parked far ahead, or moved earlier (a wait for avoidance)
                        if q.until >= t {
                            full.insert(i, q.until + 1, t);
                        }
                        continue;
                    }
                    q.catch_up(v, t - 1);
                    // the common full second in one pass (turn.rs), else the mode machine's
                    let served = match PASS {
                        BARE => q.serve_turn::<false, false>(v, t, w, rules, rng),
                        AMONG => q.serve_turn::<false, true>(v, t, w, rules, rng),
                        CURRENT => q.serve_turn::<true, false>(v, t, w, rules, rng),
                        _ => false,
                    };
                    if !served {
                        if !(dynamic && if ideal { dynamic::serve::<true>(v, w, rules, rng) } else { dynamic::serve::<false>(v, w, rules, rng) }) {
                            v.second(w, rules, rng);
                        }
                        q.start(v, t);
                        if coasting {
                            q.plan(v, t, w, rules);
                        }
                    }
                    if coasting {
                        if let Some(f) = failures.as_ref().filter(|_| !v.failed()) {
                            q.end_by(f.last_quiet(v, t));
                        }
                    }
                    full.insert(i, q.until + 1, t);
                }
            }
            if let Some(s) = sweep.as_mut() {
                s.check(t, fleet, &mut quiet, &mut full);
            }
            if w.exchange_due(t) {
                // an exchange reads every position (lane/comms): the quiet seconds replayed first
                catch_up_all(fleet, &mut quiet, t);
                w.exchange(fleet.iter().map(Vehicle::radio));
            }
            if watching {
                catch_up_all(fleet, &mut quiet, t);
                watch(t, fleet, &w.board);
            }
            tally.second(t, w);
            if self.mission_over(t, &w.board) {
                end = t;
                break;
            }
        }
        catch_up_all(fleet, &mut quiet, end);
        end
    }
}

/// The one-pass seconds (turn.rs): none, still open water's, among obstacles, in a current.
const NONE: u8 = 0;
const BARE: u8 = 1;
const AMONG: u8 = 2;
const CURRENT: u8 = 3;

/// Every vehicle's quiet seconds up to `t` replayed.
fn catch_up_all(fleet: &mut [Vehicle], quiet: &mut [Quiet], t: u32) {
    fleet.iter_mut().zip(quiet.iter_mut()).for_each(|(v, q)| q.catch_up(v, t));
}

