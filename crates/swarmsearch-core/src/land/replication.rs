//! `LandModel` (the scenario compiled once) and one replication's main loop; many replications
//! in rayon chunks with the same determinism contract as the lane (`montecarlo`).

use super::field::{Layout, Pile, Square};
use super::scenario::LandScenario;
use super::vehicle::{Rules, TargetState, Vehicle, World};
use crate::rng::Stream;
use rayon::prelude::*;

/// Land streams have their own keys, so they never coincide with the lane's streams.
const LAYOUT_KEY: u64 = 0x4C41_4E44_4C41_594F; // "LANDLAYO"
const MOTION_KEY: u64 = 0x4C41_4E44_4D4F_5645; // "LANDMOVE"

/// Per target in one replication: where it lay and what became of it (-1: never).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetOutcome {
    pub x: f64,
    pub y: f64,
    pub picked_s: i64,
    pub cleared_s: i64,
    pub by: i64,
}

/// One replication's results.
#[derive(Debug, Clone, PartialEq)]
pub struct LandReplication {
    pub replication: u64,
    /// The second the last target was dropped at the pile, or the mission end.
    pub end_s: u32,
    pub cleared: u32,
    pub targets: u32,
    /// Targets picked up (cleared plus those still being carried at the end).
    pub picked: u32,
    pub contacts: u32,
    pub vehicle_steps: u64,
    /// Targets cleared at t = 0, 60, 120, ... s.
    pub curve: Vec<u32>,
    pub outcomes: Vec<TargetOutcome>,
}

impl LandReplication {
    pub fn all_cleared(&self) -> bool {
        self.cleared == self.targets
    }
}

/// Every vehicle's pose and mode, frame by frame, and the replication's points.
#[derive(Debug, Clone, Default)]
pub struct LandTrace {
    pub vehicles: usize,
    pub t: Vec<u32>,
    pub x: Vec<f32>,
    pub y: Vec<f32>,
    pub mode: Vec<u8>,
    pub loaded: Vec<bool>,
    pub cleared: Vec<u32>,
    pub layout: Layout,
    pub result: Option<LandReplication>,
}

/// The scenario compiled once and shared read-only by all replications.
pub struct LandModel {
    pub scenario: LandScenario,
    pub rules: Rules,
    pub square: Square,
    pub pile: Pile,
}

impl LandModel {
    pub fn new(scenario: LandScenario) -> LandModel {
        let rules = Rules::new(&scenario);
        let f = &scenario.field;
        let square = Square { side: f.side_m, fence_range: f.fence_range_m };
        let pile = Pile { x: f.side_m / 2.0, y: f.side_m / 2.0, radius: f.pile_radius_m };
        LandModel { scenario, rules, square, pile }
    }

    pub fn minutes(&self) -> usize {
        self.scenario.minutes()
    }

    /// Replication `rep`'s layout (obstacles, targets, starts), from its own stream.
    pub fn layout(&self, seed: u64, rep: u64) -> Layout {
        Layout::draw(&self.scenario, &self.square, &self.pile, &mut Stream::new(seed ^ LAYOUT_KEY, rep))
    }

    pub fn replicate(&self, seed: u64, rep: u64) -> LandReplication {
        self.replicate_with(seed, rep, &self.layout(seed, rep), |_, _, _| {})
    }

    /// Run one replication on `layout`, calling `watch(t, fleet, world)` after every second.
    pub fn replicate_with(&self, seed: u64, rep: u64, layout: &Layout, mut watch: impl FnMut(u32, &[Vehicle], &World)) -> LandReplication {
        let r = &self.rules;
        let mut rng = Stream::new(seed ^ MOTION_KEY, rep);
        let n = layout.targets.len();
        let mut fleet: Vec<Vehicle> = layout.starts.iter().enumerate().map(|(i, &p)| Vehicle::new(i as u32, p, &self.square, r, &mut rng, n)).collect();
        let mut w = World { square: self.square, pile: self.pile, obstacles: &layout.obstacles, targets: &layout.targets, state: vec![TargetState::Lying; n], cleared: 0, contacts: 0 };
        let duration = self.scenario.mission.duration_s;
        let minutes = self.minutes();
        let mut curve = vec![0u32; minutes + 1];
        let mut t = 0u32;
        let mut steps = 0u64;
        let all = |w: &World| self.scenario.mission.end_when_all_cleared && w.cleared as usize == n;
        while t < duration && !all(&w) {
            t += 1;
            for v in fleet.iter_mut() {
                v.second(&mut w, r, t, &mut rng);
            }
            steps += fleet.len() as u64;
            if t.is_multiple_of(60) && ((t / 60) as usize) <= minutes {
                curve[(t / 60) as usize] = w.cleared;
            }
            watch(t, &fleet, &w);
        }
        // the curve holds at its last value after an early end
        let last = (t / 60) as usize;
        for c in curve.iter_mut().skip(last + 1) {
            *c = w.cleared;
        }
        let outcomes = layout
            .targets
            .iter()
            .zip(&w.state)
            .map(|(&(x, y), s)| match *s {
                TargetState::Lying => TargetOutcome { x, y, picked_s: -1, cleared_s: -1, by: -1 },
                TargetState::Carried { by, since_s } => TargetOutcome { x, y, picked_s: since_s as i64, cleared_s: -1, by: by as i64 },
                TargetState::Cleared { by, picked_s, at_s } => TargetOutcome { x, y, picked_s: picked_s as i64, cleared_s: at_s as i64, by: by as i64 },
            })
            .collect::<Vec<_>>();
        LandReplication {
            replication: rep,
            end_s: t,
            cleared: w.cleared,
            targets: n as u32,
            picked: outcomes.iter().filter(|o| o.picked_s >= 0).count() as u32,
            contacts: w.contacts,
            vehicle_steps: steps,
            curve,
            outcomes,
        }
    }

    /// Replications `first .. first + count` with `threads` threads (0: all cores), in order.
    pub fn run_chunk(&self, seed: u64, first: u64, count: u64, threads: usize) -> Result<Vec<LandReplication>, String> {
        let work = || -> Vec<LandReplication> { (first..first + count).into_par_iter().map(|k| self.replicate(seed, k)).collect() };
        if threads == 0 {
            Ok(work())
        } else {
            Ok(rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?.install(work))
        }
    }

    /// The trace of replication `rep`, a frame every `every` seconds (and the last).
    pub fn trace(&self, seed: u64, rep: u64, every: u32) -> LandTrace {
        let every = every.max(1);
        let layout = self.layout(seed, rep);
        let mut tr = LandTrace { vehicles: layout.starts.len(), ..Default::default() };
        let push = |tr: &mut LandTrace, t: u32, fleet: &[(f64, f64, u8, bool)], cleared: u32| {
            tr.t.push(t);
            for &(x, y, m, l) in fleet {
                tr.x.push(x as f32);
                tr.y.push(y as f32);
                tr.mode.push(m);
                tr.loaded.push(l);
            }
            tr.cleared.push(cleared);
        };
        let start: Vec<(f64, f64, u8, bool)> = layout.starts.iter().map(|&(x, y)| (x, y, 0, false)).collect();
        push(&mut tr, 0, &start, 0);
        let duration = self.scenario.mission.duration_s;
        let n = layout.targets.len() as u32;
        let end_all = self.scenario.mission.end_when_all_cleared;
        let result = self.replicate_with(seed, rep, &layout, |t, fleet, w| {
            if t % every == 0 || t == duration || (end_all && w.cleared == n) {
                let f: Vec<(f64, f64, u8, bool)> = fleet.iter().map(|v| (v.x, v.y, v.acted.code(), v.load.is_some())).collect();
                push(&mut tr, t, &f, w.cleared);
            }
        });
        tr.layout = layout;
        tr.result = Some(result);
        tr
    }
}
