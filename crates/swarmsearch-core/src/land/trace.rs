//! The full trace of one land replication: every vehicle's pose, mode and load, frame by frame.

use crate::common::table::{Entry, Matrix, Table};
use super::field::Layout;
use super::metrics::LandReplication;
use super::replication::LandModel;
use super::vehicle::MODE_NAMES;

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

impl LandModel {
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

    /// `trace`'s tables: `t` and frame-major `x`, `y`, `mode`, `loaded` (frames x vehicles), the
    /// mode names, the cleared count per frame, the obstacles, the targets with their events, the
    /// field (side, fence range, pile).
    pub fn trace_table(&self, seed: u64, rep: u64, every: u32) -> Table {
        let tr = self.trace(seed, rep, every);
        let (frames, vehicles) = (tr.t.len(), tr.vehicles);
        let points = |v: &[(f64, f64)]| Table::new().with("x_m", v.iter().map(|q| q.0).collect::<Vec<f64>>()).with("y_m", v.iter().map(|q| q.1).collect::<Vec<f64>>());
        let res = tr.result.expect("a trace has its result");
        let targets = points(&tr.layout.targets)
            .with("picked_s", res.outcomes.iter().map(|o| o.picked_s).collect::<Vec<i64>>())
            .with("cleared_s", res.outcomes.iter().map(|o| o.cleared_s).collect::<Vec<i64>>());
        Table::new()
            .with("vehicles", Entry::Int(vehicles as i64))
            .with("t", tr.t)
            .with("x", Matrix::from_rows(frames, vehicles, tr.x))
            .with("y", Matrix::from_rows(frames, vehicles, tr.y))
            .with("mode", Matrix::from_rows(frames, vehicles, tr.mode))
            .with("loaded", Matrix::from_rows(frames, vehicles, tr.loaded))
            .with("mode_names", Entry::Names(MODE_NAMES.iter().map(|m| m.to_string()).collect()))
            .with("cleared", tr.cleared)
            .with("obstacles", points(&tr.layout.obstacles))
            .with("targets", targets)
            .with("end_s", Entry::Int(res.end_s as i64))
            .with("side_m", Entry::Float(self.square.side))
            .with("fence_range_m", Entry::Float(self.square.fence_range))
            .with("pile", Entry::Tuple(vec![self.pile.x, self.pile.y, self.pile.radius]))
    }
}
