//! The full trace of one replication: every vehicle's pose and mode, second by second (or every
//! `every` seconds), and when each target was first met and identified — for plots and replays.

use crate::common::table::{Entry, Matrix, Table};
use crate::lane::metrics::{target_table_with_clutter, wkt_polygon};
use crate::lane::replication::Model;
use crate::lane::vehicle::failure::FAILED_CODE;
use crate::lane::vehicle::MODE_NAMES;

#[derive(Debug, Clone, Default)]
pub struct Trace {
    pub vehicles: usize,
    /// Time of each frame, s.
    pub t: Vec<u32>,
    /// Frame-major: frame f, vehicle v at index f * vehicles + v.
    pub x: Vec<f32>,
    pub y: Vec<f32>,
    pub heading: Vec<f32>,
    pub mode: Vec<u8>,
    /// Threats identified at each frame.
    pub identified: Vec<u32>,
    /// Per target: second of the first classification and of identification; -1 if never.
    pub first_encounter_s: Vec<i64>,
    pub identified_s: Vec<i64>,
    /// The replication's targets (placed anew per replication with `targets.layout = "uniform"`).
    pub targets: Vec<crate::lane::spec::targets::Target>,
    pub end_s: u32,
    /// The replication's obstacles and what became of them.
    pub rocks: Vec<crate::lane::spec::Rock>,
    pub rock_outcomes: Vec<crate::lane::world::RockOutcome>,
    /// Obstacles mapped at each frame.
    pub mapped: Vec<u32>,
    /// The replication's shapes (numbered after the rocks) and every obstacle's estimated hull.
    pub shapes: Vec<crate::lane::spec::shapes::Shape>,
    pub hulls: Vec<Vec<(f64, f64)>>,
}

impl Model {
    /// Trace replication `rep` of stream `seed`, keeping a frame every `every` seconds (and the last).
    pub fn trace(&self, seed: u64, rep: u64, every: u32) -> Trace {
        let every = every.max(1);
        let targets = self.field_of(seed, rep).targets.clone();
        let n_t = targets.len();
        let fleet = self.fleet(seed, rep, 0);
        let mut tr = Trace { vehicles: fleet.len(), first_encounter_s: vec![-1; n_t], identified_s: vec![-1; n_t], targets, ..Default::default() };
        let push = |tr: &mut Trace, t: u32, fleet: &[crate::lane::vehicle::Vehicle], identified: u32, mapped: u32| {
            tr.t.push(t);
            for v in fleet {
                tr.x.push(v.pose.x as f32);
                tr.y.push(v.pose.y as f32);
                tr.heading.push(v.pose.heading.angle() as f32);
                tr.mode.push(v.mode.code());
            }
            tr.identified.push(identified);
            tr.mapped.push(mapped);
        };
        push(&mut tr, 0, &fleet, 0, 0);
        let rep_result = self.replicate_with(seed, rep, |t, fleet, board| {
            for i in 0..n_t {
                if tr.first_encounter_s[i] < 0 && board.encounters[i] > 0 {
                    tr.first_encounter_s[i] = t as i64;
                }
                if tr.identified_s[i] < 0 && board.identified[i] {
                    tr.identified_s[i] = t as i64;
                }
            }
            // the last second is always a frame
            if t % every == 0 || self.mission_over(t, board) {
                push(&mut tr, t, fleet, board.identified_count, board.mapped_count);
            }
        });
        tr.end_s = rep_result.end_s;
        tr.rocks = rep_result.rocks.clone();
        tr.rock_outcomes = rep_result.board.rocks.clone();
        tr.shapes = rep_result.shapes.clone();
        tr.hulls = rep_result.board.hulls.clone();
        tr
    }

    /// `trace`'s tables: `t` and frame-major `x`, `y`, `heading`, `mode` (frames x vehicles),
    /// the mode names, the counts per frame, the rocks and targets with their events, the lane.
    pub fn trace_table(&self, seed: u64, rep: u64, every: u32) -> Table {
        let tr = self.trace(seed, rep, every);
        let (frames, vehicles) = (tr.t.len(), tr.vehicles);
        let rocks = Table::new()
            .with("x_m", tr.rocks.iter().map(|k| k.x).collect::<Vec<f64>>())
            .with("y_m", tr.rocks.iter().map(|k| k.y).collect::<Vec<f64>>())
            .with("diameter_m", tr.rocks.iter().map(|k| k.diameter).collect::<Vec<f64>>())
            .with("mapped_s", tr.rock_outcomes.iter().map(|o| o.mapped_s).collect::<Vec<i64>>())
            .with("est_x_m", tr.rock_outcomes.iter().map(|o| o.est_x).collect::<Vec<f64>>())
            .with("est_y_m", tr.rock_outcomes.iter().map(|o| o.est_y).collect::<Vec<f64>>())
            .with("est_diameter_m", tr.rock_outcomes.iter().map(|o| o.est_d).collect::<Vec<f64>>());
        // shapes (issue #15): kind, the true footprint as WKT lines (widened by half_width_m) or
        // polygon, when mapped and the estimated hull as WKT
        let nr = tr.rocks.len();
        let outcome = |i: usize| tr.rock_outcomes.get(nr + i).copied().unwrap_or_default();
        let shapes = Table::new()
            .with("kind", Entry::Names(tr.shapes.iter().map(|s| s.kind.name().to_string()).collect()))
            .with("wkt", Entry::Names(tr.shapes.iter().map(shape_wkt).collect()))
            .with("half_width_m", tr.shapes.iter().map(|s| s.half_width).collect::<Vec<f64>>())
            .with("mapped_s", (0..tr.shapes.len()).map(|i| outcome(i).mapped_s).collect::<Vec<i64>>())
            .with("iou", (0..tr.shapes.len()).map(|i| outcome(i).iou).collect::<Vec<f64>>())
            .with("est_hull_wkt", Entry::Names((0..tr.shapes.len()).map(|i| tr.hulls.get(nr + i).map(|h| wkt_polygon(h)).unwrap_or_default()).collect()));
        // clutter, after the targets, by its kind (lane/sensor/clutter.rs)
        let targets = target_table_with_clutter(&tr.targets, self.scenario.targets.clutter as usize).with("first_encounter_s", tr.first_encounter_s).with("identified_s", tr.identified_s);
        let lane = &self.field.lane;
        let lane = Table::new()
            .with("width_m", Entry::Float(lane.width))
            .with("length_m", Entry::Float(lane.length))
            .with("zone_bounds_m", Entry::Floats(lane.zone_bounds.clone()));
        let lane = match self.current_trace(seed, rep, &tr.t) {
            Some(c) => lane.with("current", c),
            None => lane,
        };
        Table::new()
            .with("vehicles", Entry::Int(vehicles as i64))
            .with("t", tr.t)
            .with("x", Matrix::from_rows(frames, vehicles, tr.x))
            .with("y", Matrix::from_rows(frames, vehicles, tr.y))
            .with("heading", Matrix::from_rows(frames, vehicles, tr.heading))
            .with("mode", Matrix::from_rows(frames, vehicles, tr.mode))
            .with("mode_names", Entry::Names(self.mode_names().iter().map(|m| m.to_string()).collect()))
            .with("identified", tr.identified)
            .with("mapped", tr.mapped)
            .with("rocks", rocks)
            .with("shapes", shapes)
            .with("end_s", Entry::Int(tr.end_s as i64))
            .with("threats", Entry::Int(self.field.threats as i64))
            .with("targets", targets)
            .with("lane", lane)
    }
}

impl Model {
    /// With a current (issue #25): the water's velocity at each frame (`u_mps`, `v_mps`; the
    /// replication's own, drawn again from its stream), the rips' centres, their width and
    /// speed, and the band, for the replay's arrow; None in still water.
    fn current_trace(&self, seed: u64, rep: u64, t: &[u32]) -> Option<Table> {
        let crate::lane::motion::model::Force::Current(c) = &self.rules.motion.force else { return None };
        let water = c.water(&crate::common::rng::Stream::new(seed, rep), self.field.lane.width, self.scenario.mission.duration_s);
        let flow: Vec<(f64, f64)> = t.iter().map(|&s| water.flow(s.max(1))).collect();
        let band = c.spec.band_m.unwrap_or([0.0, self.field.lane.length]);
        Some(
            Table::new()
                .with("u_mps", Entry::Floats(flow.iter().map(|f| f.0).collect()))
                .with("v_mps", Entry::Floats(flow.iter().map(|f| f.1).collect()))
                .with("rip_x_m", Entry::Floats(water.rips().to_vec()))
                .with("rip_width_m", Entry::Float(c.spec.rip_width_m))
                .with("rip_speed_mps", Entry::Float(c.spec.rip_speed_mps))
                .with("band_m", Entry::Floats(band.to_vec())),
        )
    }

    /// The mode names a trace can show, indexed by code: "failed" where vehicles can fail (or a
    /// current flows: "swept-out" comes after it), "swept-out" only with a current, so that a
    /// trace without either is as before issue #25.
    fn mode_names(&self) -> &'static [&'static str] {
        let current = !matches!(self.rules.motion.force, crate::lane::motion::model::Force::Still);
        let n = if current { MODE_NAMES.len() } else if self.rules.failures.on { FAILED_CODE as usize + 1 } else { FAILED_CODE as usize };
        &MODE_NAMES[..n]
    }
}

/// A shape's true footprint as WKT: a polygon's ring, else its segments as lines.
fn shape_wkt(s: &crate::lane::spec::shapes::Shape) -> String {
    if !s.ring.is_empty() {
        return wkt_polygon(&s.ring);
    }
    let lines: Vec<String> = s.segs.iter().map(|(a, b)| format!("({} {}, {} {})", a.0, a.1, b.0, b.1)).collect();
    format!("MULTILINESTRING ({})", lines.join(", "))
}
