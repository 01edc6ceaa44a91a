//! One replication of a mission: release the fleet, step every vehicle once a second, record
//! what was identified, end at the mission time or when every threat is identified (main loop).

use crate::common::geometry::Heading;
use crate::common::montecarlo;
use crate::common::rng::Stream;
use crate::common::table::Table;
use crate::lane::avoidance::Crowd;
use crate::lane::comms::Net;
use crate::lane::metrics::{Chunk, ReplicationSummary, TargetTotals};
use crate::lane::obstacles::Obstacles;
use crate::lane::policy;
use crate::lane::rules::Rules;
use crate::lane::sensor;
use crate::lane::spec::{Layout, MappedCounts, ObstacleLayout, Scenario, Start};
use crate::lane::motion::model::Force;
use crate::lane::vehicle::{failure, Mode, Vehicle};
use crate::lane::world::{Board, Field, World};
use crate::lane::lane::{zone_assignment, Corner};
use std::borrow::Cow;
use std::sync::Mutex;

/// Key of the obstacle-layout stream: rocks are drawn from their own stream, so the same
/// (seed, replication) gives the same rocks whatever the vehicles do (common random numbers).
const ROCKS: u64 = 0x005E_ED0F_0B57_AC1E;
/// Keys of the streams of uniform target placement and uniform starts (their own, likewise).
const TARGETS: u64 = 0x7A26_E75E_ED00_0001;
const STARTS: u64 = 0x57A2_75EE_D000_0002;
/// Key of the shapes' stream (hedgehogs and wire, issue #15): their own, so rocks stay as drawn.
const SHAPES: u64 = 0x5A4E_5000_0000_0015;

/// The start of an error message that is a scenario problem (`Model::placement_problem`).
pub const PROBLEM: &str = "scenario problem: ";

/// Key of the navigation-error streams (one per vehicle, forked from the replication's stream
/// without advancing it), so that error-free scenarios draw exactly what they always drew.
const NAV: u64 = 0x0000_4E41_5645_5252;

/// How the replication loop steps vehicles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stepping {
    /// Every check every second: the reference (`Model::run_plain`).
    Plain,
    /// The event engine (lane/events): a vehicle is visited only at its full seconds, its
    /// quiet seconds replayed when someone needs its position.
    Events,
}

/// A scenario compiled once and shared read-only by every replication.
pub struct Model {
    pub scenario: Scenario,
    pub rules: Rules,
    pub field: Field,
    /// The event engine (the default) or every check every second (the reference).
    pub stepping: Stepping,
}

impl Model {
    pub fn new(scenario: Scenario) -> Model {
        let rules = Rules::new(&scenario);
        let lane = crate::lane::lane::Lane::of(&scenario);
        // the clearance map's cap (lane/world.rs): r + 2 m in still water; in a current, a run's
        // reach to the next heading change at the fastest drift, plus 1 m (measured cheaper,
        // docs/performance.md)
        let r = rules.sensor.r;
        let cap = match &rules.motion.force {
            Force::Still => r + 2.0,
            Force::Current(_) => (r + 2.0).max(r + 1.0 + rules.search.tbhc_s as f64 * rules.motion.reach(rules.motion.search_speed)),
        };
        let mut field = Field::with_cap(lane, scenario.target_list.clone(), r, cap);
        // uniform targets are placed per replication (`field_of`); the count is known
        field.threats = scenario.threat_count();
        Model { scenario, rules, field, stepping: Stepping::Events }
    }

    /// Minute columns of the clearance curve: 0 ..= ceil(duration / 60).
    pub fn minutes(&self) -> usize {
        (self.scenario.mission.duration_s as usize).div_ceil(60)
    }

    /// The fleet of replication `rep` at t = 0: at its release corners (init_veh), or searching
    /// from uniform points of its zones (`fleet.start = "uniform"`, from its own stream).
    pub fn fleet(&self, seed: u64, rep: u64, n_rocks: usize) -> Vec<Vehicle> {
        let sc = &self.scenario;
        let zones = zone_assignment(sc.fleet.vehicles, sc.lane.zones);
        let lane = &self.field.lane;
        // the targets and the clutter (lane/sensor/clutter.rs) a vehicle's memory can hold
        let n_targets = self.target_slots() + sc.targets.clutter as usize;
        let mut rng = Stream::new(seed ^ STARTS, rep);
        zones
            .iter()
            .enumerate()
            .map(|(i, &z)| match sc.fleet.start {
                Start::Corners => {
                    let (start, corner) = lane.release_of(i);
                    Vehicle::new(i, z, sc.fleet.release_interval_s, start, corner, n_targets, &self.rules)
                }
                Start::Uniform => {
                    let (lo, hi) = lane.zone(z);
                    // a polygon's zone: drawn again until inside (the rectangle's first draw is)
                    let at = loop {
                        let at = (rng.range(0.0, lane.width), rng.range(lo, hi));
                        if lane.zone_areas[z].contains(at.0, at.1) {
                            break at;
                        }
                    };
                    let heading = Heading::from_angle(rng.range(-std::f64::consts::PI, std::f64::consts::PI));
                    Vehicle::searching(i, z, at, heading, n_targets, n_rocks, &self.rules)
                }
            })
            .collect()
    }

    /// Targets per replication (the per-target tables' rows).
    pub fn target_slots(&self) -> usize {
        match self.scenario.targets.layout {
            Layout::Uniform => self.scenario.targets.count as usize,
            _ => self.field.targets.len(),
        }
    }

    /// The rows of the per-target tables: the scenario's targets, or for uniform placement one
    /// row per target slot with no fixed position (NaN).
    pub fn target_rows(&self) -> Vec<crate::lane::spec::targets::Target> {
        match self.scenario.targets.layout {
            Layout::Uniform => vec![crate::lane::spec::targets::Target { x: f64::NAN, y: f64::NAN, threat: true }; self.target_slots()],
            _ => self.field.targets.clone(),
        }
    }

    /// The field of replication `rep`: the scenario's, or one with targets placed anew
    /// (`targets.layout = "uniform"`, from its own stream).
    pub fn field_of(&self, seed: u64, rep: u64) -> Cow<'_, Field> {
        let clutter = self.scenario.targets.clutter;
        if self.scenario.targets.layout != Layout::Uniform {
            return match clutter {
                0 => Cow::Borrowed(&self.field),
                n => Cow::Owned(sensor::clutter::field_with(&self.field, self.field.targets.clone(), n, seed, rep, self.rules.sensor.r)),
            };
        }
        let mut rng = Stream::new(seed ^ TARGETS, rep);
        let lane = &self.field.lane;
        let inside = |x: f64, y: f64| lane.area.contains(x, y);
        let targets = crate::lane::spec::targets::uniform(lane.width, lane.length, self.scenario.targets.count, &inside, &mut rng);
        match clutter {
            0 => Cow::Owned(Field::with_cap(lane.clone(), targets, self.rules.sensor.r, self.field.cap)),
            n => Cow::Owned(sensor::clutter::field_with(&self.field, targets, n, seed, rep, self.rules.sensor.r)),
        }
    }

    /// Whether the mission ends with second `t`: the mission time, or every threat identified
    /// (main loop: no_cleared == no_target).
    pub fn mission_over(&self, t: u32, board: &Board) -> bool {
        let (mission, threats) = (&self.scenario.mission, self.field.threats);
        t >= mission.duration_s || (mission.end_when_all_identified && threats > 0 && board.identified_count == threats)
    }

    /// The obstacles of replication `rep` on `field`: the scenario's own, or rocks drawn anew (init_ob).
    pub fn obstacles(&self, field: &Field, seed: u64, rep: u64) -> Obstacles {
        let o = &self.scenario.obstacles;
        let lane = &self.field.lane;
        let corners: Vec<(f64, f64)> = lane.release.iter().map(|r| r.0).collect();
        let rocks = match o.layout {
            ObstacleLayout::File => Obstacles::from_rocks(lane.width, lane.length, o.fixed.clone()),
            ObstacleLayout::Random if o.count == 0 => Obstacles::none(lane.width, lane.length),
            ObstacleLayout::Random => {
                let mut rng = Stream::new(seed ^ ROCKS, rep);
                let inside = |x: f64, y: f64| lane.area.contains(x, y);
                Obstacles::random(lane.width, lane.length, o.count, o.diameter_range_m, field.real_targets(), &corners, &inside, &mut rng)
            }
        };
        if !o.has_shapes() {
            return rocks;
        }
        let mut shapes = o.fixed_shapes.clone();
        // a shape refused its place is left out (run_chunk refuses such a scenario first: `placement_problem`)
        shapes.extend(self.random_shapes(field, seed, rep).unwrap_or_else(|(placed, _)| placed));
        Obstacles::with_shapes(lane.width, lane.length, rocks.rocks, shapes)
    }

    /// The random hedgehogs and wire runs of replication `rep` on `field` (spec/shapes.rs
    /// `random`); Err: one found no place (the ones placed before it, and the problem).
    #[allow(clippy::type_complexity)]
    fn random_shapes(&self, field: &Field, seed: u64, rep: u64) -> Result<Vec<crate::lane::spec::shapes::Shape>, (Vec<crate::lane::spec::shapes::Shape>, [String; 3])> {
        let o = &self.scenario.obstacles;
        if o.hedgehogs + o.wires == 0 {
            return Ok(Vec::new());
        }
        let lane = &self.field.lane;
        let corners: Vec<(f64, f64)> = lane.release.iter().map(|r| r.0).collect();
        let mut rng = Stream::new(seed ^ SHAPES, rep);
        let inside = |x: f64, y: f64| lane.area.contains(x, y);
        crate::lane::spec::shapes::random(lane.width, lane.length, o.hedgehogs, o.hedgehog_size_m, o.wires, o.wire_length_m, field.real_targets(), &corners, &inside, &mut rng)
    }

    /// The first replication of `first .. first + count` whose random shapes find no place
    /// (issue #27: refused, never placed anyway), as a scenario problem: "scenario problem: "
    /// and a JSON object {path, value, allowed} (the package raises its ScenarioError from it).
    pub fn placement_problem(&self, seed: u64, first: u64, count: u64) -> Option<String> {
        let o = &self.scenario.obstacles;
        if o.hedgehogs + o.wires == 0 {
            return None;
        }
        (first..first + count).find_map(|rep| {
            let [path, value, allowed] = self.random_shapes(&self.field_of(seed, rep), seed, rep).err()?.1;
            let value = format!("{value} in replication {rep} (seed {seed})");
            Some(format!("{PROBLEM}{}", serde_json::json!({"path": path, "value": value, "allowed": allowed})))
        })
    }

    /// Run replication `rep` of the stream `seed`; `watch` sees the fleet after every second.
    pub fn replicate_with(&self, seed: u64, rep: u64, watch: impl FnMut(u32, &[Vehicle], &Board)) -> ReplicationSummary {
        self.replicate_on(&self.field_of(seed, rep), seed, rep, watch)
    }

    /// As `replicate_with`, on `field`, which must be `field_of(seed, rep)` (a caller that needs
    /// the field too builds it once).
    pub fn replicate_on(&self, field: &Field, seed: u64, rep: u64, mut watch: impl FnMut(u32, &[Vehicle], &Board)) -> ReplicationSummary {
        self.replicate_watched(field, seed, rep, true, &mut watch)
    }

    fn replicate_watched(&self, field: &Field, seed: u64, rep: u64, watching: bool, watch: &mut impl FnMut(u32, &[Vehicle], &Board)) -> ReplicationSummary {
        let mut rng = Stream::new(seed, rep);
        let obstacles = self.obstacles(field, seed, rep);
        let fleet = self.fleet(seed, rep, obstacles.count());
        self.replicate_in(field, &obstacles, fleet, &mut rng, rep, watching, watch)
    }

    /// Run one replication of `fleet` on `field` among the given obstacles; `watch`, when
    /// `watching`, sees the fleet after every second.
    #[allow(clippy::too_many_arguments)]
    pub fn replicate_in(
        &self,
        field: &Field,
        obstacles: &Obstacles,
        mut fleet: Vec<Vehicle>,
        rng: &mut Stream,
        rep: u64,
        watching: bool,
        watch: &mut impl FnMut(u32, &[Vehicle], &Board),
    ) -> ReplicationSummary {
        self.equip(&mut fleet, rng);
        let mut w = World::new(field, obstacles);
        w.detect = sensor::detection_stream(&self.rules.sensor, rng);
        if self.rules.obstacles.mapped_counts == MappedCounts::Points {
            w.count_points();
        }
        if let Some(c) = &self.rules.comms {
            let threat: Vec<bool> = field.targets.iter().map(|t| t.threat).collect();
            w.comms = Some(Box::new(Net::new(c, fleet.len(), &threat, obstacles.count(), rng)));
            if c.station_range.is_finite() {
                w.board.onboard = Some((vec![false; field.targets.len()], 0));
            }
            // the links as the fleet starts (who hears the first news)
            w.exchange(fleet.iter().map(Vehicle::radio));
        }
        if let Force::Current(c) = &self.rules.motion.force {
            w.water = Some(c.water(rng, field.lane.width, self.scenario.mission.duration_s));
        }
        let mut tally = Tally::new(self.minutes());
        tally.corridor = self.rules.risk.as_ref().map(|c| c.tally(&field.targets, self.minutes()));
        let end = match self.stepping {
            Stepping::Events => self.run_events(&mut w, &mut fleet, rng, &mut tally, watching, watch),
            Stepping::Plain => self.run_plain(&mut w, &mut fleet, rng, &mut tally, watch),
        };
        let units = w.mapped_units();
        let (mut curve, mapped, mut corridor) = tally.finish(end, &w);
        if self.rules.failures.recovers {
            let reached = w.recovered(fleet.iter().map(Vehicle::radio));
            let first = failure::recover(&fleet, &reached, field, &mut w.board, &mut curve);
            corridor.iter_mut().for_each(|c| c.from_first(&first));
        }
        let mut r = ReplicationSummary::from_board(rep, end, fleet.len() as u64 * end as u64, field.threats, curve, w.board);
        r.vehicles_failed = self.rules.failures.on.then(|| failure::failed_count(&fleet));
        r.mapped = units;
        r.mapped_curve = mapped;
        if self.rules.comms.is_some() {
            r.identified_onboard = Some(r.board.onboard.as_ref().map_or(r.identified, |o| o.1));
        }
        r.rocks = obstacles.rocks.clone();
        r.shapes = obstacles.shapes.shapes.clone();
        if w.water.is_some() {
            r.swept_out = Some(fleet.iter().filter(|v| v.mode == Mode::SweptOut).count() as u32);
        }
        r.stuck = fleet.iter().filter(|v| v.stuck(end, &self.rules)).count() as u32;
        r.corridor = corridor;
        r.clutter_false_alarms = (field.clutter > 0).then(|| sensor::clutter::to_calls(field, &r.board.to));
        r
    }

    /// The reference loop: every vehicle's full second every second, then avoidance's sweep
    /// (main loop: move_one_sec for each vehicle, bug_avoid); returns the last second.
    fn run_plain(&self, w: &mut World, fleet: &mut [Vehicle], rng: &mut Stream, tally: &mut Tally, watch: &mut impl FnMut(u32, &[Vehicle], &Board)) -> u32 {
        let mut crowd = Crowd::new(self.rules.avoidance.distance, fleet.len());
        let duration = self.scenario.mission.duration_s;
        for t in 1..=duration {
            w.board.now = t;
            for v in fleet.iter_mut() {
                v.second(w, &self.rules, rng);
            }
            crowd.apply(fleet);
            if w.exchange_due(t) {
                w.exchange(fleet.iter().map(Vehicle::radio));
            }
            watch(t, fleet, &w.board);
            tally.second(t, w);
            if self.mission_over(t, &w.board) {
                return t;
            }
        }
        duration
    }

    /// Whether quiet-second skipping would be inexact: coasting assumes straight motion along the
    /// commanded heading at constant speed (lane/motion), random-search turns (lane/policy) and
    /// exact navigation.
    pub fn needs_plain(&self) -> bool {
        !self.rules.motion.coasts() || !policy::coasts(self.rules.search.policy)
    }

    /// Fit the fleet with what the scenario's kinematics, navigation, policy and failures need.
    pub fn equip(&self, fleet: &mut [Vehicle], rng: &Stream) {
        if self.rules.motion.dynamic {
            for v in fleet.iter_mut() {
                let nav = crate::common::navigation::Nav::new(&self.scenario.navigation, rng.fork(NAV ^ v.id as u64));
                v.dynamics = Some(Box::new(crate::lane::motion::model::Dynamics { psi: v.pose.heading.angle(), nav, ahead: Default::default() }));
            }
        }
        if self.rules.failures.on {
            fleet.iter_mut().for_each(|v| v.draw_failure(&self.rules.failures, rng));
        }
        let zones: Vec<usize> = fleet.iter().map(|v| v.assignment.zone).collect();
        let left: Vec<bool> = fleet.iter().map(|v| v.assignment.corner == Corner::Left).collect();
        let plans = policy::for_fleet(&self.rules.search, &self.field.lane, &zones, &left, self.scenario.search.track_spacing_m, rng);
        for (v, p) in fleet.iter_mut().zip(plans) {
            v.assignment.plan = p;
        }
    }

    pub fn replicate(&self, seed: u64, rep: u64) -> ReplicationSummary {
        self.replicate_watched(&self.field_of(seed, rep), seed, rep, false, &mut |_, _, _| {})
    }

    /// Run replications `first .. first + count` with `threads` threads (0: all cores).
    pub fn run_chunk(&self, seed: u64, first: u64, count: u64, threads: usize) -> Result<Chunk, String> {
        if let Some(p) = self.placement_problem(seed, first, count) {
            return Err(p);
        }
        let totals = Mutex::new(TargetTotals::new(self.target_slots()));
        let replications = montecarlo::run_chunk(first, count, threads, |r| self.summed(self.replicate(seed, r), &totals))?;
        Ok(Chunk { replications, targets: totals.into_inner().expect("no thread panicked while adding") })
    }

    /// A finished replication's per-target counts added to `totals` (whole-number sums: the
    /// same whatever the order) and its row kept light (its rock outcomes and shape hulls stay),
    /// so that a chunk holds one board per running thread, not one per replication (issue #18).
    pub fn summed(&self, mut rep: ReplicationSummary, totals: &Mutex<TargetTotals>) -> ReplicationSummary {
        totals.lock().expect("no thread panicked while adding").add(&rep.board);
        let rocks = std::mem::take(&mut rep.board.rocks);
        let hulls = std::mem::take(&mut rep.board.hulls);
        rep.board = Board::new(0);
        rep.board.rocks = rocks;
        rep.board.hulls = hulls;
        rep
    }

    /// `run_chunk`'s output tables (metrics.rs).
    pub fn chunk_table(&self, seed: u64, first: u64, count: u64, threads: usize) -> Result<Table, String> {
        let chunk = self.run_chunk(seed, first, count, threads)?;
        let points = self.rules.obstacles.mapped_counts == MappedCounts::Points;
        Ok(chunk.table(&self.target_rows(), self.minutes(), self.field.threats, points))
    }
}

/// The clearance and mapping curves of a replication, read at every whole minute.
pub(crate) struct Tally {
    curve: Vec<u32>,
    mapped: Vec<u32>,
    /// The corridor's threats left by each minute ([risk]; lane/risk.rs).
    corridor: Option<crate::lane::risk::CorridorTally>,
}

impl Tally {
    fn new(minutes: usize) -> Tally {
        Tally { curve: vec![0; minutes + 1], mapped: vec![0; minutes + 1], corridor: None }
    }

    /// After second `t`.
    #[inline]
    pub(crate) fn second(&mut self, t: u32, w: &World) {
        if t.is_multiple_of(60) {
            self.curve[(t / 60) as usize] = w.board.identified_count;
            self.mapped[(t / 60) as usize] = w.mapped_units();
            if let Some(c) = &mut self.corridor {
                c.read((t / 60) as usize, &w.board.identified);
            }
        }
    }

    /// The final counts carried over the rest of the mission, the last partial minute included.
    fn finish(mut self, end: u32, w: &World) -> (Vec<u32>, Vec<u32>, Option<crate::lane::risk::CorridorTally>) {
        for m in (end as usize / 60) + 1..self.curve.len() {
            self.curve[m] = w.board.identified_count;
            self.mapped[m] = w.mapped_units();
            if let Some(c) = &mut self.corridor {
                c.read(m, &w.board.identified);
            }
        }
        (self.curve, self.mapped, self.corridor)
    }
}
