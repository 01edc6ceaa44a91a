//! What a replication reports, sums over many replications that keep every figure exact
//! (integers only), whatever the order they are merged in, and the output tables of a chunk:
//! the column schema the Python package reads.

use crate::common::table::{Entry, Matrix, Table};
use crate::lane::obstacles::point_count;
use crate::lane::spec::Rock;
use crate::lane::spec::Target;
use crate::lane::world::Board;

/// One replication's summary, its clearance curve and its per-target counts.
#[derive(Clone, PartialEq)]
pub struct ReplicationSummary {
    pub replication: u64,
    /// Mission end: the second every threat was identified, or the mission time.
    pub end_s: u32,
    pub identified: u32,
    pub threats: u32,
    pub false_alarms: u32,
    pub encounters: u32,
    pub to_classifications: u32,
    pub nto_classifications: u32,
    /// Vehicles x seconds stepped.
    pub vehicle_steps: u64,
    /// Threats identified at t = 0, 60, 120, ... s.
    pub curve: Vec<u32>,
    /// Obstacles mapped at t = 0, 60, 120, ... s.
    pub mapped_curve: Vec<u32>,
    /// This replication's obstacles (their outcomes are in `board.rocks`).
    pub rocks: Vec<Rock>,
    /// Its shaped obstacles, numbered after the rocks (issue #15).
    pub shapes: Vec<crate::lane::spec::shapes::Shape>,
    /// Obstacles mapped: rocks, or point obstacles found (obstacles.mapped_counts = "points").
    pub mapped: u32,
    pub circumnavigations: u32,
    /// Vehicles that stayed in transit, an edge stop, circumnavigation or an escape longer than its bound (lane/stuck.rs).
    pub stuck: u32,
    /// Threats called TO by some vehicle, when communication is limited (lane/comms; with a
    /// limited station range `identified` counts those the station heard of); None otherwise.
    pub identified_onboard: Option<u32>,
    /// Vehicles failed by the mission's end (None: the scenario has no failures).
    pub vehicles_failed: Option<u32>,
    /// Vehicles swept out of the lane by a current (None: still water; motion/current.rs).
    pub swept_out: Option<u32>,
    /// The corridor's threats and those left by each minute ([risk]; lane/risk.rs); None: no corridor.
    pub corridor: Option<crate::lane::risk::CorridorTally>,
    /// Clutter objects called TO (targets.clutter > 0; lane/sensor/clutter.rs); None otherwise.
    pub clutter_false_alarms: Option<u32>,
    pub board: Board,
}

/// As derived, with the fields of an option that is off left out (`identified_onboard`,
/// `vehicles_failed`, `swept_out`: None) and `stuck` (read from the summary table) left out, so
/// that the text of a scenario without them is what it always was (tests/dynamics.rs hashes it).
impl std::fmt::Debug for ReplicationSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut d = f.debug_struct("ReplicationSummary");
        d.field("replication", &self.replication)
            .field("end_s", &self.end_s)
            .field("identified", &self.identified)
            .field("threats", &self.threats)
            .field("false_alarms", &self.false_alarms)
            .field("encounters", &self.encounters)
            .field("to_classifications", &self.to_classifications)
            .field("nto_classifications", &self.nto_classifications)
            .field("vehicle_steps", &self.vehicle_steps)
            .field("curve", &self.curve)
            .field("mapped_curve", &self.mapped_curve)
            .field("rocks", &self.rocks)
            .field("shapes", &self.shapes)
            .field("mapped", &self.mapped)
            .field("circumnavigations", &self.circumnavigations);
        if let Some(n) = &self.identified_onboard {
            d.field("identified_onboard", n);
        }
        if let Some(n) = &self.vehicles_failed {
            d.field("vehicles_failed", n);
        }
        if let Some(n) = &self.swept_out {
            d.field("swept_out", n);
        }
        if let Some(c) = &self.corridor {
            d.field("corridor", &(c.threats, &c.left));
        }
        if let Some(n) = &self.clutter_false_alarms {
            d.field("clutter_false_alarms", n);
        }
        d.field("board", &self.board).finish()
    }
}

impl ReplicationSummary {
    pub fn from_board(replication: u64, end_s: u32, vehicle_steps: u64, threats: u32, curve: Vec<u32>, board: Board) -> Self {
        ReplicationSummary {
            replication,
            end_s,
            identified: board.identified_count,
            threats,
            false_alarms: board.false_alarms,
            encounters: board.encounters.iter().sum(),
            to_classifications: board.to.iter().sum(),
            nto_classifications: board.nto.iter().sum(),
            vehicle_steps,
            mapped: board.mapped_count,
            circumnavigations: board.circumnavigations,
            stuck: 0,
            curve,
            mapped_curve: Vec::new(),
            rocks: Vec::new(),
            shapes: Vec::new(),
            identified_onboard: None,
            vehicles_failed: None,
            swept_out: None,
            corridor: None,
            clutter_false_alarms: None,
            board,
        }
    }

    pub fn all_identified(&self) -> bool {
        self.identified == self.threats
    }
}

/// Per-target sums over replications (the thesis's panTO file divides them by the count).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TargetTotals {
    pub encounters: Vec<u64>,
    pub to: Vec<u64>,
    pub nto: Vec<u64>,
    /// Replications in which the target was identified.
    pub identified: Vec<u64>,
}

impl TargetTotals {
    pub fn new(n: usize) -> Self {
        TargetTotals { encounters: vec![0; n], to: vec![0; n], nto: vec![0; n], identified: vec![0; n] }
    }

    pub fn add(&mut self, b: &Board) {
        for i in 0..self.encounters.len() {
            self.encounters[i] += b.encounters[i] as u64;
            self.to[i] += b.to[i] as u64;
            self.nto[i] += b.nto[i] as u64;
            self.identified[i] += b.identified[i] as u64;
        }
    }
}

/// The replications of one chunk, in replication order, and their per-target sums.
pub struct Chunk {
    pub replications: Vec<ReplicationSummary>,
    pub targets: TargetTotals,
}

impl Chunk {
    /// The chunk's tables: `summary` (one row per replication), the clearance and mapping
    /// `curves` (replications x minutes + 1), `obstacles` (one row per replication and
    /// obstacle), `targets` (one row per target of `rows`, with the sums), `minutes`, `threats`.
    /// With `points`, `obstacles` counts each replication's point obstacles (obstacles.mapped_counts).
    pub fn table(self, rows: &[Target], minutes: usize, threats: u32, points: bool) -> Table {
        let reps = &self.replications;
        let col = |f: &dyn Fn(&ReplicationSummary) -> u32| -> Vec<u32> { reps.iter().map(f).collect() };
        let summary = Table::new()
            .with("replication", reps.iter().map(|r| r.replication).collect::<Vec<u64>>())
            .with("end_s", reps.iter().map(|r| r.end_s as f64).collect::<Vec<f64>>())
            .with("identified", col(&|r| r.identified))
            .with("threats", col(&|r| r.threats))
            .with("all_identified", reps.iter().map(|r| r.all_identified()).collect::<Vec<bool>>())
            .with("false_alarms", col(&|r| r.false_alarms))
            .with("encounters", col(&|r| r.encounters))
            .with("to_classifications", col(&|r| r.to_classifications))
            .with("nto_classifications", col(&|r| r.nto_classifications))
            .with("vehicle_steps", reps.iter().map(|r| r.vehicle_steps).collect::<Vec<u64>>())
            .with("obstacles", col(&|r| if points { point_count(&r.rocks) } else { r.rocks.len() + r.shapes.len() } as u32))
            .with("mapped", col(&|r| r.mapped))
            .with("circumnavigations", col(&|r| r.circumnavigations))
            .with("stuck", col(&|r| r.stuck));
        // with limited communication only (lane/comms): the threats called TO on board
        let summary = match reps.iter().any(|r| r.identified_onboard.is_some()) {
            true => summary.with("identified_onboard", col(&|r| r.identified_onboard.unwrap_or(0))),
            false => summary,
        };
        // with failures on (issue #25)
        let summary = if reps.iter().any(|r| r.vehicles_failed.is_some()) { summary.with("vehicles_failed", col(&|r| r.vehicles_failed.unwrap_or(0))) } else { summary };
        // with a current (issue #25): vehicles carried out of the lane
        let summary = if reps.iter().any(|r| r.swept_out.is_some()) { summary.with("swept_out", col(&|r| r.swept_out.unwrap_or(0))) } else { summary };
        // with [risk] (issue #26): the corridor's threats, and those left by each minute
        let corridor = reps.iter().any(|r| r.corridor.is_some());
        let summary = if corridor { summary.with("corridor_threats", col(&|r| r.corridor.as_ref().map_or(0, |c| c.threats))) } else { summary };
        // with clutter (issue #26): the false alarms on it (counted in false_alarms too)
        let summary = if reps.iter().any(|r| r.clutter_false_alarms.is_some()) { summary.with("clutter_false_alarms", col(&|r| r.clutter_false_alarms.unwrap_or(0))) } else { summary };
        let curve = |f: &dyn Fn(&ReplicationSummary) -> &[u32]| Matrix::from_rows(reps.len(), minutes + 1, reps.iter().flat_map(|r| f(r).iter().copied()).collect());
        let curves = curve(&|r| &r.curve);
        let mapped_curves = curve(&|r| &r.mapped_curve);
        let corridor_curves = curve(&|r| r.corridor.as_ref().map_or(&[][..], |c| &c.left[..]));
        // one row per replication and obstacle: truth, estimate, when and by whom it was mapped
        // (rocks first, then shapes: kind, reference point, size; issue #15)
        let rows_of = || reps.iter().flat_map(|r| truth(r).zip(r.board.rocks.iter()).enumerate().map(move |(i, (k, o))| (r.replication, i, k, o)));
        let hull_wkt = |r: &ReplicationSummary, i: usize| r.board.hulls.get(i).map(|h| wkt_polygon(h)).unwrap_or_default();
        let obstacles = Table::new()
            .with("replication", rows_of().map(|(r, ..)| r).collect::<Vec<u64>>())
            .with("obstacle", rows_of().map(|(_, i, ..)| i as u32).collect::<Vec<u32>>())
            .with("kind", Entry::Names(rows_of().map(|(_, _, k, _)| k.0.to_string()).collect()))
            .with("x_m", rows_of().map(|(_, _, k, _)| k.1).collect::<Vec<f64>>())
            .with("y_m", rows_of().map(|(_, _, k, _)| k.2).collect::<Vec<f64>>())
            .with("diameter_m", rows_of().map(|(_, _, k, _)| k.3).collect::<Vec<f64>>())
            .with("mapped_s", rows_of().map(|(.., o)| o.mapped_s).collect::<Vec<i64>>())
            .with("by_vehicle", rows_of().map(|(.., o)| o.by).collect::<Vec<i64>>())
            .with("est_x_m", rows_of().map(|(.., o)| o.est_x).collect::<Vec<f64>>())
            .with("est_y_m", rows_of().map(|(.., o)| o.est_y).collect::<Vec<f64>>())
            .with("est_diameter_m", rows_of().map(|(.., o)| o.est_d).collect::<Vec<f64>>())
            .with("operational", rows_of().map(|(.., o)| o.operational).collect::<Vec<bool>>())
            .with("partial", rows_of().map(|(.., o)| o.partial).collect::<Vec<bool>>())
            .with("iou", rows_of().map(|(.., o)| o.iou).collect::<Vec<f64>>())
            .with("covered", rows_of().map(|(.., o)| o.covered).collect::<Vec<f64>>())
            .with("est_length_m", rows_of().map(|(.., o)| o.est_len).collect::<Vec<f64>>())
            .with("est_hull_wkt", Entry::Names(reps.iter().flat_map(|r| (0..r.board.rocks.len()).map(move |i| hull_wkt(r, i))).collect()));
        let t = self.targets;
        let targets = target_table(rows).with("encounters", t.encounters).with("to", t.to).with("nto", t.nto).with("identified", t.identified);
        let out = Table::new()
            .with("summary", summary)
            .with("curves", curves)
            .with("mapped_curves", mapped_curves)
            .with("obstacles", obstacles)
            .with("targets", targets)
            .with("minutes", Entry::Int(minutes as i64))
            .with("threats", Entry::Int(threats as i64));
        if corridor { out.with("corridor_curves", corridor_curves) } else { out }
    }
}

/// Each obstacle of a replication: kind, reference point and size (rocks, then shapes).
fn truth(r: &ReplicationSummary) -> impl Iterator<Item = (&'static str, f64, f64, f64)> + '_ {
    let rocks = r.rocks.iter().map(|k| ("rock", k.x, k.y, k.diameter));
    rocks.chain(r.shapes.iter().map(|s| (s.kind.name(), s.centre.0, s.centre.1, s.size)))
}

/// A hull as WKT (`POLYGON ((x y, ...))`, closed); empty for none.
pub fn wkt_polygon(h: &[(f64, f64)]) -> String {
    if h.len() < 3 {
        return String::new();
    }
    let pts: Vec<String> = h.iter().chain(h.first()).map(|p| format!("{} {}", p.0, p.1)).collect();
    format!("POLYGON (({}))", pts.join(", "))
}

/// Targets as a table: x_m, y_m, kind ("threat" or "non-threat").
pub fn target_table(t: &[Target]) -> Table {
    target_table_with_clutter(t, 0)
}

/// As `target_table`, the last `clutter` rows of kind "clutter" (a trace's; lane/sensor/clutter.rs).
pub fn target_table_with_clutter(t: &[Target], clutter: usize) -> Table {
    let first = t.len() - clutter.min(t.len());
    let kind = |(i, t): (usize, &Target)| if i >= first { "clutter" } else if t.threat { "threat" } else { "non-threat" };
    Table::new()
        .with("x_m", t.iter().map(|t| t.x).collect::<Vec<f64>>())
        .with("y_m", t.iter().map(|t| t.y).collect::<Vec<f64>>())
        .with("kind", Entry::Names(t.iter().enumerate().map(|p| kind(p).to_string()).collect()))
}
