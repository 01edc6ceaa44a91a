//! Coverage (issue #16): which cells of a grid the target sensor's footprint swept, per
//! replication, and when; summed over replications into per-cell counts at chosen times.
//!
//! The footprint of a vehicle in one second is the capsule of radius `sensor.target_radius_m`
//! around the segment from its position one second before to its position now (the disc at a
//! stopped vehicle), in every second it is in its zone's search: dispersal, search, position
//! check, edge stop, classification, NTO pass, backing off, circumnavigation (II.C, II.D: the
//! sensor is live from zone entry; never queued or in transit). A cell is swept when its centre
//! (the centre of the cell clipped to the lane's bounding box) lies in a footprint; only cells
//! whose centre lies inside the lane are counted. The sweep reads the fleet after each second
//! (`Model::replicate_with`: every vehicle replayed to the second, as full seconds would move
//! it), so it is exact and the replication's own results are those of a run without coverage.

use crate::common::montecarlo;
use crate::common::table::{Entry, Matrix, Table};
use crate::lane::metrics::{Chunk, ReplicationSummary, TargetTotals};
use crate::lane::replication::Model;
use crate::lane::spec::Layout;
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::lane::Lane;
use std::sync::Mutex;

/// Never swept / never identified.
const NEVER: u32 = u32::MAX;
/// The first-swept second of a cell that is not counted (its centre outside the lane): never
/// swept, and later than any time asked for.
const OUTSIDE: u32 = u32::MAX - 1;
/// Replications run at once in a coverage chunk: at most 64, and at most BATCH_BYTES of
/// per-replication grids held (4 B a cell).
const BATCH: u64 = 64;
const BATCH_BYTES: usize = 128 << 20;
/// Most cells a coverage grid may have, and most map values (times x cells) a chunk returns.
pub const MAX_CELLS: usize = 1_000_000;
pub const MAX_VALUES: usize = 20_000_000;

/// What to record: the cell size and the times (s) at which the per-cell fractions are taken.
#[derive(Debug, Clone, PartialEq)]
pub struct CoverageSpec {
    pub cell_m: f64,
    pub times_s: Vec<u32>,
}

impl CoverageSpec {
    /// The problem with this spec for `model`, naming the option, if any.
    pub fn problem(&self, model: &Model) -> Option<String> {
        let lane = &model.field.lane;
        if !(self.cell_m.is_finite() && self.cell_m > 0.0) {
            return Some(format!("coverage cell: must be a length > 0 m, not {}", self.cell_m));
        }
        let (nx, ny) = ((lane.width / self.cell_m).ceil(), (lane.length / self.cell_m).ceil());
        if nx * ny > MAX_CELLS as f64 {
            return Some(format!(
                "coverage cell: {} m gives {nx} x {ny} cells over the lane, more than {MAX_CELLS}; use a larger cell",
                self.cell_m
            ));
        }
        if self.times_s.len() as f64 * nx * ny > MAX_VALUES as f64 {
            return Some(format!(
                "coverage times: {} times x {} cells is more than {MAX_VALUES} map values; ask for fewer times or larger cells",
                self.times_s.len(),
                nx * ny
            ));
        }
        let duration = model.scenario.mission.duration_s;
        if self.times_s.is_empty() {
            return Some("coverage times: at least one time is needed".into());
        }
        if self.times_s.windows(2).any(|w| w[0] >= w[1]) {
            return Some("coverage times: must be increasing".into());
        }
        if let Some(t) = self.times_s.iter().find(|&&t| t > duration) {
            return Some(format!("coverage times: {t} s is after the mission's end ({duration} s)"));
        }
        None
    }
}

/// The grid of cells over the lane's bounding box.
#[derive(Debug, Clone)]
pub struct CellGrid {
    pub cell: f64,
    pub nx: usize,
    pub ny: usize,
    /// Centre of each cell (row-major, x fastest), clipped to the bounding box.
    pub centres: Vec<(f64, f64)>,
    /// Whether the centre lies inside the lane (only those cells count).
    pub inside: Vec<bool>,
    pub inside_count: u32,
    /// 1 / cell.
    pub per_m: f64,
}

impl CellGrid {
    pub fn new(lane: &Lane, cell: f64) -> CellGrid {
        let nx = ((lane.width / cell).ceil() as usize).max(1);
        let ny = ((lane.length / cell).ceil() as usize).max(1);
        let mid = |i: usize, size: f64| 0.5 * (i as f64 * cell + ((i + 1) as f64 * cell).min(size));
        let centres: Vec<(f64, f64)> = (0..ny).flat_map(|j| (0..nx).map(move |i| (mid(i, lane.width), mid(j, lane.length)))).collect();
        let inside: Vec<bool> = centres.iter().map(|&(x, y)| lane.area.contains(x, y)).collect();
        let inside_count = inside.iter().filter(|&&b| b).count() as u32;
        CellGrid { cell, nx, ny, centres, inside, inside_count, per_m: 1.0 / cell }
    }

    /// The cell holding (x, y) (clamped to the grid).
    pub fn cell_of(&self, x: f64, y: f64) -> usize {
        let i = ((x / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let j = ((y / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        j * self.nx + i
    }
}

/// Whether a vehicle in this mode sweeps with its target sensor (from zone entry on).
pub fn sweeping(mode: &Mode) -> bool {
    !matches!(mode, Mode::Queued | Mode::Transit)
}

/// One replication's sweep: the second each cell was first swept, the swept count by minute,
/// the second each target slot was identified.
#[derive(Debug, Clone)]
pub struct RepCoverage {
    pub first_s: Vec<u32>,
    pub swept: u32,
    pub curve: Vec<u32>,
    pub identified_s: Vec<u32>,
    /// The cell of each threat slot this replication (NEVER: not a threat, or its cell is not counted).
    pub threat_cell: Vec<u32>,
}

impl RepCoverage {
    fn new(grid: &CellGrid, minutes: usize, targets: usize) -> Self {
        let first_s = grid.inside.iter().map(|&inside| if inside { NEVER } else { OUTSIDE }).collect();
        RepCoverage { first_s, swept: 0, curve: vec![0; minutes + 1], identified_s: vec![NEVER; targets], threat_cell: Vec::new() }
    }

    /// Mark at second `t` every counted cell whose centre is within `r` of the segment a-b.
    #[inline]
    pub fn sweep(&mut self, grid: &CellGrid, a: (f64, f64), b: (f64, f64), r: f64, t: u32) {
        // the cells of the capsule's bounding box (truncation of a value >= 0 is its floor)
        let idx = |v: f64, n: usize| ((v * grid.per_m).max(0.0) as usize).min(n - 1);
        let (i0, i1) = (idx(a.0.min(b.0) - r, grid.nx), idx(a.0.max(b.0) + r, grid.nx));
        let (j0, j1) = (idx(a.1.min(b.1) - r, grid.ny), idx(a.1.max(b.1) + r, grid.ny));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        let inv = if len2 > 0.0 { 1.0 / len2 } else { 0.0 };
        let r2 = r * r;
        for j in j0..=j1 {
            let row = j * grid.nx;
            let cells = self.first_s[row + i0..=row + i1].iter_mut().zip(&grid.centres[row + i0..=row + i1]);
            for (first, &(px, py)) in cells {
                // unswept cells only (a cell outside the lane is never NEVER)
                if *first != NEVER {
                    continue;
                }
                // the distance from the centre to the segment (its nearest point)
                let s = (((px - a.0) * dx + (py - a.1) * dy) * inv).clamp(0.0, 1.0);
                let (qx, qy) = (a.0 + s * dx - px, a.1 + s * dy - py);
                if qx * qx + qy * qy <= r2 {
                    *first = t;
                    self.swept += 1;
                }
            }
        }
    }
}

/// A coverage chunk's sums over replications (integers: exact in any order).
#[derive(Debug, Clone, PartialEq)]
pub struct CoverageTotals {
    /// Per cell and time k (cell-major): replications that first swept the cell after time k - 1
    /// and by time k (`cumulative` turns them into "by time k").
    pub swept: Vec<u64>,
    /// Per cell: threats that lay in it; per cell and time k: those first identified after time
    /// k - 1 and by time k.
    pub threats: Vec<u64>,
    pub identified: Vec<u64>,
    /// Per replication, swept cells by minute 0 ..= minutes (replication-major).
    pub curves: Vec<u32>,
    times: Vec<u32>,
}

impl CoverageTotals {
    fn new(cells: usize, times: &[u32]) -> Self {
        let k = times.len();
        CoverageTotals { swept: vec![0; cells * k], threats: vec![0; cells], identified: vec![0; cells * k], curves: Vec::new(), times: times.to_vec() }
    }

    /// The index of the first time at or after second `s` (times.len(): none).
    #[inline]
    fn bucket(&self, s: u32) -> usize {
        self.times.partition_point(|&t| t < s)
    }

    fn add(&mut self, c: &RepCoverage) {
        let k = self.times.len();
        for (cell, &f) in c.first_s.iter().enumerate() {
            if f < OUTSIDE {
                let b = self.bucket(f);
                if b < k {
                    self.swept[cell * k + b] += 1;
                }
            }
        }
        for (slot, &cell) in c.threat_cell.iter().enumerate() {
            if cell == NEVER {
                continue;
            }
            self.threats[cell as usize] += 1;
            let b = self.bucket(c.identified_s[slot]);
            if b < k {
                self.identified[cell as usize * k + b] += 1;
            }
        }
        self.curves.extend_from_slice(&c.curve);
    }

    /// Per time and cell (time-major), of the cells `keep`: the counts by that time.
    fn cumulative(&self, v: &[u64], keep: &[usize]) -> Vec<u64> {
        let k = self.times.len();
        let mut out = vec![0u64; k * keep.len()];
        for (j, &cell) in keep.iter().enumerate() {
            let mut sum = 0;
            for b in 0..k {
                sum += v[cell * k + b];
                out[b * keep.len() + j] = sum;
            }
        }
        out
    }
}

impl Model {
    /// Replication `rep` of stream `seed` with its sweep of `grid` recorded.
    pub fn replicate_covered(&self, seed: u64, rep: u64, grid: &CellGrid) -> (ReplicationSummary, RepCoverage) {
        let field = self.field_of(seed, rep);
        // the disc the sensor sweeps: its radius, or a graded law's W / 2
        let r = self.rules.sensor.footprint_r;
        let mut cov = RepCoverage::new(grid, self.minutes(), field.targets.len());
        // where each vehicle stood after the last second, if it was sweeping
        let mut last: Vec<Option<(f64, f64)>> = Vec::new();
        let mut known = 0u32;
        let rep_result = self.replicate_on(&field, seed, rep, |t, fleet: &[Vehicle], board| {
            last.resize(fleet.len(), None);
            for (v, prev) in fleet.iter().zip(last.iter_mut()) {
                let now = (v.pose.x, v.pose.y);
                if !sweeping(&v.mode) {
                    *prev = None;
                    continue;
                }
                // a vehicle standing where it swept last second sweeps nothing new
                if *prev != Some(now) {
                    cov.sweep(grid, prev.unwrap_or(now), now, r, t);
                }
                *prev = Some(now);
            }
            if board.identified_count > known {
                known = board.identified_count;
                for (s, &id) in cov.identified_s.iter_mut().zip(&board.identified) {
                    if id && *s == NEVER {
                        *s = t;
                    }
                }
            }
            if t % 60 == 0 {
                cov.curve[(t / 60) as usize] = cov.swept;
            }
        });
        // carry the final count over the rest of the mission (as the clearance curve)
        for m in (rep_result.end_s as usize / 60) + 1..cov.curve.len() {
            cov.curve[m] = cov.swept;
        }
        cov.threat_cell = field
            .targets
            .iter()
            .map(|tg| {
                let k = grid.cell_of(tg.x, tg.y);
                if tg.threat && grid.inside[k] { k as u32 } else { NEVER }
            })
            .collect();
        (rep_result, cov)
    }

    /// `chunk_table` with the coverage of `spec` as one more entry, `coverage`: the counted
    /// cells' centres (x_m, y_m), `times_s`, per time and cell the replications that had swept
    /// it (`swept`) and, with uniform targets, the threats that lay in each cell (`threats`) and
    /// those identified by each time (`identified`); the swept cells by minute per replication
    /// (`swept_curves`), `cells` and `cell_m`.
    pub fn chunk_table_covered(&self, seed: u64, first: u64, count: u64, threads: usize, spec: &CoverageSpec) -> Result<Table, String> {
        if let Some(p) = spec.problem(self).or_else(|| self.placement_problem(seed, first, count)) {
            return Err(p);
        }
        let grid = CellGrid::new(&self.field.lane, spec.cell_m);
        let times = &spec.times_s;
        let mut totals = CoverageTotals::new(grid.centres.len(), times);
        let mut replications = Vec::with_capacity(count as usize);
        let sums = Mutex::new(TargetTotals::new(self.target_slots()));
        let mut start = first;
        let batch = BATCH.min((BATCH_BYTES / (4 * grid.centres.len())).max(1) as u64);
        while start < first + count {
            let n = batch.min(first + count - start);
            let covered = |r| {
                let (rep, cover) = self.replicate_covered(seed, r, &grid);
                (self.summed(rep, &sums), cover)
            };
            for (r, c) in montecarlo::run_chunk(start, n, threads, covered)? {
                totals.add(&c);
                replications.push(r);
            }
            start += n;
        }
        let chunk = Chunk { replications, targets: sums.into_inner().expect("no thread panicked while adding") };
        let points = self.rules.obstacles.mapped_counts == crate::lane::spec::MappedCounts::Points;
        let table = chunk.table(&self.target_rows(), self.minutes(), self.field.threats, points);
        Ok(table.with("coverage", coverage_table(&grid, times, totals, self.minutes(), self.scenario.targets.layout == Layout::Uniform)))
    }
}

/// The coverage entry of a chunk's table: only the counted cells.
fn coverage_table(grid: &CellGrid, times: &[u32], t: CoverageTotals, minutes: usize, uniform: bool) -> Table {
    let keep: Vec<usize> = (0..grid.centres.len()).filter(|&k| grid.inside[k]).collect();
    let reps = t.curves.len() / (minutes + 1);
    let mut out = Table::new()
        .with("x_m", keep.iter().map(|&k| grid.centres[k].0).collect::<Vec<f64>>())
        .with("y_m", keep.iter().map(|&k| grid.centres[k].1).collect::<Vec<f64>>())
        .with("times_s", times.to_vec())
        .with("swept", Matrix::from_rows(times.len(), keep.len(), t.cumulative(&t.swept, &keep)))
        .with("swept_curves", Matrix::from_rows(reps, minutes + 1, t.curves.clone()))
        .with("cells", Entry::Int(keep.len() as i64))
        .with("cell_m", Entry::Float(grid.cell));
    if uniform {
        out = out
            .with("threats", keep.iter().map(|&k| t.threats[k]).collect::<Vec<u64>>())
            .with("identified", Matrix::from_rows(times.len(), keep.len(), t.cumulative(&t.identified, &keep)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lane::spec::Scenario;

    #[test]
    fn a_capsule_marks_the_cells_whose_centres_it_covers() {
        // 10 m x 10 m lane, 1 m cells: centres at 0.5, 1.5, ... A segment from (2, 5) to (6, 5)
        // with r = 0.6 covers the centres at y = 4.5 and 5.5 (0.5 away) for x = 2.5 .. 5.5, and
        // (1.5, 4.5), (1.5, 5.5) are sqrt(0.5) = 0.71 > 0.6 from (2, 5): not swept.
        let mut sc = Scenario::thesis_default();
        sc.lane.width_m = 10.0;
        sc.lane.length_m = 10.0;
        let lane = Lane::of(&sc);
        let grid = CellGrid::new(&lane, 1.0);
        assert_eq!(grid.inside_count, 100);
        let mut c = RepCoverage::new(&grid, 1, 0);
        c.sweep(&grid, (2.0, 5.0), (6.0, 5.0), 0.6, 7);
        let swept: Vec<(f64, f64)> = (0..100).filter(|&k| c.first_s[k] == 7).map(|k| grid.centres[k]).collect();
        let mut want = Vec::new();
        for y in [4.5, 5.5] {
            for x in [2.5, 3.5, 4.5, 5.5] {
                want.push((x, y));
            }
        }
        assert_eq!(swept, want);
        assert_eq!(c.swept, 8);
        // a second sweep keeps the first time
        c.sweep(&grid, (2.0, 5.0), (2.0, 5.0), 0.6, 9);
        assert_eq!(c.swept, 8);
    }

    #[test]
    fn cells_outside_the_lane_are_never_swept() {
        // a grid whose left half is marked outside the lane (as a polygon's cells would be):
        // a footprint across both halves marks only the inside ones, and none counts outside
        let mut sc = Scenario::thesis_default();
        sc.lane.width_m = 10.0;
        sc.lane.length_m = 10.0;
        let mut grid = CellGrid::new(&Lane::of(&sc), 1.0);
        for k in 0..grid.inside.len() {
            grid.inside[k] = grid.centres[k].0 > 5.0;
        }
        let mut c = RepCoverage::new(&grid, 1, 0);
        c.sweep(&grid, (0.0, 5.0), (10.0, 5.0), 0.6, 3);
        let swept: Vec<usize> = (0..100).filter(|&k| c.first_s[k] == 3).collect();
        assert_eq!(swept.len(), 10, "the 5 inside cells of the rows y = 4.5 and 5.5");
        assert!(swept.iter().all(|&k| grid.inside[k]));
        let mut totals = CoverageTotals::new(100, &[3]);
        totals.add(&c);
        assert!((0..100).all(|k| grid.inside[k] || totals.swept[k] == 0));
        assert_eq!(totals.swept.iter().sum::<u64>(), 10);
    }

    #[test]
    fn partial_cells_are_centred_on_their_part_inside() {
        let mut sc = Scenario::thesis_default();
        sc.lane.width_m = 2.5;
        sc.lane.length_m = 1.0;
        let grid = CellGrid::new(&Lane::of(&sc), 1.0);
        assert_eq!((grid.nx, grid.ny), (3, 1));
        assert_eq!(grid.centres, vec![(0.5, 0.5), (1.5, 0.5), (2.25, 0.5)]);
        assert_eq!(grid.cell_of(2.5, 1.0), 2);
    }
}
