//! The world of one replication: the lane, the targets with their spatial grid, and what the
//! fleet has learnt of them so far.

use crate::common::grid::{Clearance, Grid};
use crate::lane::comms::Net;
use crate::lane::obstacles::Obstacles;
use crate::lane::spec::targets::Target;
use crate::lane::lane::Lane;

/// What became of one obstacle in a replication (a new output: the thesis had none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockOutcome {
    /// Second its circumnavigation was completed; -1 if never mapped.
    pub mapped_s: i64,
    /// The vehicle that mapped it; -1 if none.
    pub by: i64,
    /// Estimated centre and diameter (from the points sensed while circumnavigating).
    pub est_x: f64,
    pub est_y: f64,
    pub est_d: f64,
    /// Classified an operational obstacle: estimated diameter >= OO_crt.
    pub operational: bool,
    /// Mapped from one side only: the rock lies against the lane's edge.
    pub partial: bool,
    /// Wall-followed obstacles (issue #15): the estimate's area overlap with the truth, the
    /// fraction of the true outline sensed, and a wire's estimated length (NaN otherwise).
    pub iou: f64,
    pub covered: f64,
    pub est_len: f64,
}

impl Default for RockOutcome {
    fn default() -> Self {
        RockOutcome { mapped_s: -1, by: -1, est_x: f64::NAN, est_y: f64::NAN, est_d: f64::NAN, operational: false, partial: false, iou: f64::NAN, covered: f64::NAN, est_len: f64::NAN }
    }
}

/// Per-target state and counts for one replication (the thesis's struct target).
#[derive(Debug, Clone, PartialEq)]
pub struct Board {
    /// A threat has been classified TO at least once (sch_flg).
    pub identified: Vec<bool>,
    /// Any vehicle has reported the object as a TO (true or false): what a shared map would hold.
    pub reported: Vec<bool>,
    /// Classifications started (no_enc), TO and NTO outcomes (no_to, no_nto).
    pub encounters: Vec<u32>,
    pub to: Vec<u32>,
    pub nto: Vec<u32>,
    pub identified_count: u32,
    pub false_alarms: u32,
    /// A vehicle is circumnavigating the rock, or has (what a shared map would tell others).
    pub rock_claimed: Vec<bool>,
    pub rocks: Vec<RockOutcome>,
    /// The estimated hull of each wall-followed obstacle (empty otherwise).
    pub hulls: Vec<Vec<(f64, f64)>>,
    pub mapped_count: u32,
    /// Circumnavigations begun (a rock may be circumnavigated more than once without a shared map).
    pub circumnavigations: u32,
    /// The current second of the mission.
    pub now: u32,
    /// With a limited station range (lane/comms): the threats called TO by some vehicle, and how
    /// many, while `identified` holds those the station has heard of. None: a call identifies.
    pub onboard: Option<(Vec<bool>, u32)>,
}

impl Board {
    pub fn new(n: usize) -> Board {
        Board::with_rocks(n, 0)
    }

    pub fn with_rocks(n: usize, rocks: usize) -> Board {
        Board {
            rock_claimed: vec![false; rocks],
            rocks: vec![RockOutcome::default(); rocks],
            hulls: vec![Vec::new(); rocks],
            mapped_count: 0,
            circumnavigations: 0,
            now: 0,
            identified: vec![false; n],
            reported: vec![false; n],
            encounters: vec![0; n],
            to: vec![0; n],
            nto: vec![0; n],
            identified_count: 0,
            false_alarms: 0,
            onboard: None,
        }
    }

    /// A threat's first TO call by a vehicle: identified, or with a limited station range
    /// known on board until the station hears of it (`credit`).
    #[inline]
    pub fn identify(&mut self, i: usize) {
        match &mut self.onboard {
            None => self.credit(i),
            Some((called, count)) => {
                if !called[i] {
                    called[i] = true;
                    *count += 1;
                }
            }
        }
    }

    /// Threat `i` counts as identified.
    #[inline]
    pub fn credit(&mut self, i: usize) {
        if !self.identified[i] {
            self.identified[i] = true;
            self.identified_count += 1;
        }
    }
}

/// The fixed parts of a scenario's world, shared by all replications.
#[derive(Debug, Clone)]
pub struct Field {
    pub lane: Lane,
    pub targets: Vec<Target>,
    pub target_grid: Grid,
    /// The same targets in cells of `COARSE_CELL_M` at least: a quiet run's look for the
    /// nearest target it may detect reaches metres, not a sensor radius (lane/events/quiet.rs).
    pub coarse_grid: Grid,
    /// Lower bounds on the distance to the nearest target (for quiet runs, lane/events/quiet.rs).
    pub target_clearance: Clearance,
    /// The clearance map's cap, m (kept for the per-replication fields made from this one).
    pub cap: f64,
    pub threats: u32,
    /// How many of `targets`, at their end, are clutter (targets.clutter; lane/sensor/clutter.rs).
    pub clutter: u32,
}

/// The coarse target grid's cell side, m.
const COARSE_CELL_M: f64 = 2.0;

impl Field {
    pub fn new(lane: Lane, targets: Vec<Target>, sensor_r: f64) -> Field {
        Field::with_cap(lane, targets, sensor_r, sensor_r + 2.0)
    }

    /// The field with its clearance map capped at `cap` (at least 3 m, at most 30: a graded
    /// law's range can be long; past 28 m it has no quiet runs, each target stamping (120
    /// cells)^2 at most). The cap only decides how often a quiet run's planner looks further
    /// (lane/events/quiet.rs), never what happens.
    pub fn with_cap(lane: Lane, targets: Vec<Target>, sensor_r: f64, cap: f64) -> Field {
        let pts: Vec<(f64, f64)> = targets.iter().map(|t| (t.x, t.y)).collect();
        let target_grid = Grid::new(lane.width, lane.length, sensor_r.max(0.25), &pts);
        let coarse_grid = Grid::new(lane.width, lane.length, COARSE_CELL_M.max(sensor_r), &pts);
        let threats = targets.iter().filter(|t| t.threat).count() as u32;
        let points: Vec<(f64, f64, f64)> = targets.iter().map(|t| (t.x, t.y, 0.0)).collect();
        let cap = cap.clamp(3.0, 30.0);
        let target_clearance = Clearance::around(lane.width, lane.length, 0.5, cap, &points);
        Field { lane, targets, target_grid, coarse_grid, target_clearance, cap, threats, clutter: 0 }
    }

    /// The targets without the clutter (the rocks and shapes are placed clear of these only, so
    /// that clutter leaves them where they were).
    pub fn real_targets(&self) -> &[Target] {
        &self.targets[..self.targets.len() - self.clutter as usize]
    }

    /// Whether object `t` is clutter, not a target.
    #[inline]
    pub fn is_clutter(&self, t: u32) -> bool {
        (t as usize) >= self.targets.len() - self.clutter as usize
    }
}

/// A vehicle's news of a rock (`World::tell_rock`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RockNews {
    Claimed,
    Released,
    Mapped,
}

/// One replication's world as a vehicle sees it: the fixed field, this replication's
/// obstacles, and the board it writes to.
pub struct World<'a> {
    pub field: &'a Field,
    pub obstacles: &'a Obstacles,
    pub board: Board,
    /// Point obstacles marked found (obstacles.mapped_counts = "points"; empty otherwise), and how many.
    pub point_found: Vec<bool>,
    pub points_found: u32,
    /// The vehicles' views when communication is limited (lane/comms; None: the board is shared).
    pub comms: Option<Box<Net>>,
    /// Failed vehicles left as obstacles (failures.on_failure = "obstacle"; empty otherwise).
    pub wrecks: crate::lane::obstacles::wrecks::Wrecks,
    /// This replication's current (lane/motion/current.rs); None: still water.
    pub water: Option<crate::lane::motion::current::Water>,
    /// The graded sensor's detection draws (lane/sensor/graded.rs); None: the definite sensor.
    pub detect: Option<crate::common::rng::Stream>,
}

impl<'a> World<'a> {
    pub fn new(field: &'a Field, obstacles: &'a Obstacles) -> World<'a> {
        let board = Board::with_rocks(field.targets.len(), obstacles.count());
        World { field, obstacles, board, point_found: Vec::new(), points_found: 0, comms: None, wrecks: Default::default(), water: None, detect: None }
    }

    /// Vehicle `id` called target `t` TO: its view learns it (a no-op on the shared board).
    pub fn tell_to(&mut self, id: u32, t: u32) {
        if let Some(net) = self.comms.as_deref_mut() {
            let board = &mut self.board;
            net.call_to(id, t, &mut |i| board.credit(i as usize));
        }
    }

    /// Vehicle `id`'s news of rock `rock`: claimed (it began to map it), released (it gave up),
    /// or mapped; its view learns it (a no-op on the shared board, which the caller writes).
    pub fn tell_rock(&mut self, id: u32, rock: u32, news: RockNews) {
        if let Some(net) = self.comms.as_deref_mut() {
            match news {
                RockNews::Claimed => net.claim(id, rock),
                RockNews::Released => net.release(id, rock),
                RockNews::Mapped => net.mapped(id, rock),
            }
        }
    }

    /// Whether an exchange ends second `t` (lane/comms): the engines then hand the fleet's
    /// positions to `exchange`.
    #[inline]
    pub fn exchange_due(&self, t: u32) -> bool {
        self.comms.as_deref().is_some_and(|net| net.rules().due(t))
    }

    /// The exchange that ends a second, the fleet's radios at `pos` (lane/comms): None for a
    /// vehicle that cannot talk (failed, or swept out of the lane), which is put out of every
    /// range (farther than the longest range allowed from everything and each other).
    pub fn exchange(&mut self, pos: impl Iterator<Item = Option<(f64, f64)>>) {
        if let Some(net) = self.comms.as_deref_mut() {
            let board = &mut self.board;
            let pos = pos.enumerate().map(|(i, p)| p.unwrap_or_else(|| crate::lane::comms::out_of_range(i)));
            net.exchange(pos, &mut |i| board.credit(i as usize));
        }
    }

    /// Recovery at the mission's end, the fleet's radios at `pos` (on-recovery reporting): the
    /// vehicles the station reaches (lane/comms `Net::recovered`); every one with an unlimited
    /// station or no communication limits.
    pub fn recovered(&mut self, pos: impl ExactSizeIterator<Item = Option<(f64, f64)>>) -> Vec<bool> {
        match self.comms.as_deref_mut() {
            Some(net) => net.recovered(pos.enumerate().map(|(i, p)| p.unwrap_or_else(|| crate::lane::comms::out_of_range(i)))),
            None => vec![true; pos.len()],
        }
    }

    /// Count point obstacles found rather than rocks mapped (obstacles.mapped_counts = "points").
    pub fn count_points(&mut self) {
        self.point_found = vec![false; self.obstacles.points.len()];
    }

    /// Mark point obstacle `p` found (a no-op unless points are counted).
    pub fn mark_point(&mut self, p: u32) {
        if let Some(f) = self.point_found.get_mut(p as usize) {
            if !*f {
                *f = true;
                self.points_found += 1;
            }
        }
    }

    /// The mapped count: rocks mapped, or point obstacles found (obstacles.mapped_counts).
    pub fn mapped_units(&self) -> u32 {
        if self.point_found.is_empty() { self.board.mapped_count } else { self.points_found }
    }

    /// The program's chk_stob: every point obstacle inside the box of a completed
    /// circumnavigation, widened by 0.15 m, is marked found (counted with "points").
    pub fn mark_box(&mut self, [x0, x1, y0, y1]: [f64; 4]) {
        if self.point_found.is_empty() {
            return;
        }
        const WIDEN: f64 = 0.15;
        let mut inside = Vec::new();
        self.obstacles.for_points_in([x0 - WIDEN, x1 + WIDEN, y0 - WIDEN, y1 + WIDEN], |p| inside.push(p));
        for p in inside {
            self.mark_point(p);
        }
    }
}
