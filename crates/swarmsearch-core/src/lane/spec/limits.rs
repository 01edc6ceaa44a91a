//! Up-front limits of a lane scenario (issue #18): cross-field bounds on lengths against the
//! lane, and an estimate of the memory one replication needs, refused above `MEMORY_BUDGET`
//! so that a scenario that cannot run is a problem (exit 2), not an allocation abort.
//! docs/limits.md lists every bound and how the estimate is made.
//!
//! The estimate follows the allocations of lane/world.rs, lane/obstacles/, common/grid.rs,
//! lane/vehicle and lane/replication.rs; it depends on plain data only (the spec never reads
//! the runtime modules), so the formulas are repeated here and tests/limits.rs checks them
//! against the runtime's own (`ring_points`, `size_of::<Vehicle>()`).

use super::sections::{Layout, Memory, ObstacleLayout};
use super::Scenario;
use crate::common::reader::{Reader, FT};

/// The most memory one replication may need, bytes (2 GiB). A chunk run on T threads needs
/// about the shared field plus T times this.
pub const MEMORY_BUDGET: u64 = 2 << 30;

/// Bytes per vehicle besides its bit sets (an upper bound on `size_of::<Vehicle>()` plus its
/// plan and crowd entries; tests/limits.rs checks it).
pub const VEHICLE_BYTES: u64 = 1024;

/// Cells of side `cell` over width x length (as Clearance::around and Grid::new count them).
fn cells(width: f64, length: f64, cell: f64) -> f64 {
    (width / cell).ceil().max(1.0) * (length / cell).ceil().max(1.0)
}

/// Cells of a `Grid` (its cell side is at least max(width, length) / 4096).
fn grid_cells(width: f64, length: f64, cell: f64) -> f64 {
    cells(width, length, cell.max(1e-6).max(width.max(length) / 4096.0))
}

/// Point obstacles on the ring of a rock of diameter `d` (lane/obstacles/rocks.rs ring_points).
pub fn ring_points(d: f64) -> f64 {
    if d == 0.0 { 1.0 } else { (std::f64::consts::PI * d / FT).floor() + 1.0 }
}

/// One part of the estimate: what drives it and its bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Need {
    /// The fields that drive it (a problem's path).
    pub fields: &'static str,
    pub what: &'static str,
    pub bytes: f64,
}

/// The memory one replication of `sc` needs, by part (bytes; f64 so absurd sizes do not overflow).
pub fn memory_needs(sc: &Scenario) -> Vec<Need> {
    let (w, l) = (sc.lane.width_m, sc.lane.length_m);
    let targets = match sc.targets.layout {
        Layout::Uniform => sc.targets.count as f64,
        _ => sc.target_list.len() as f64,
    };
    let vehicles = sc.fleet.vehicles as f64;
    let mut out = Vec::new();
    // the target clearance (0.5 m cells: an f64 per cell while built, then an f32) and grid
    // (u32 per cell), built for every lane whatever its targets
    let grids = cells(w, l, 0.5) * 12.0 + grid_cells(w, l, sc.sensor.target_radius_m.max(0.25)) * 4.0;
    out.push(Need { fields: "lane.width_m × lane.length_m", what: "the target grids", bytes: grids });
    // per target: position, grid entry, board counts, totals
    let target_field = if sc.targets.layout == Layout::File { "targets.file" } else { "targets.count" };
    out.push(Need { fields: target_field, what: "the targets", bytes: targets * 80.0 });
    if sc.targets.clutter > 0 {
        // clutter objects are targets to the sensor (lane/sensor/clutter.rs)
        out.push(Need { fields: "targets.clutter", what: "the clutter objects", bytes: sc.targets.clutter as f64 * 80.0 });
    }
    // rocks: the file's, or `count` of the largest diameter drawn
    let (rocks, points) = match sc.obstacles.layout {
        ObstacleLayout::File => {
            let f = &sc.obstacles.fixed;
            (f.len() as f64, f.iter().map(|r| ring_points(r.diameter)).sum::<f64>())
        }
        ObstacleLayout::Random => {
            let n = sc.obstacles.count as f64;
            (n, n * ring_points(sc.obstacles.diameter_range_m[1]))
        }
    };
    if rocks > 0.0 {
        // rock clearance (1 m cells, f64 while built then f32), point and centre grids (u32 per cell)
        let g = cells(w, l, 1.0) * 12.0 + grid_cells(w, l, 1.25) * 4.0 + grid_cells(w, l, 1.0) * 4.0;
        out.push(Need { fields: "lane.width_m × lane.length_m", what: "the rock grids", bytes: g });
        let fields = match sc.obstacles.layout {
            ObstacleLayout::File => "obstacles.file",
            ObstacleLayout::Random => "obstacles.count × obstacles.diameter_range_m",
        };
        // per point: (x, y), its rock, the grid's id and copy, a found flag; per rock: the rock,
        // its outcome, its claim, its centre in the grid
        out.push(Need { fields, what: "the rock points", bytes: points * 45.0 + rocks * 120.0 });
        // every vehicle's mapped bit set
        out.push(Need { fields: "fleet.vehicles × obstacles.count", what: "the vehicles' mapped-rock bit sets", bytes: vehicles * (rocks / 64.0).ceil() * 8.0 });
    }
    out.push(Need { fields: "fleet.vehicles", what: "the vehicles", bytes: vehicles * VEHICLE_BYTES as f64 });
    if sc.targets.memory == Memory::Vehicle {
        out.push(Need { fields: "targets.memory = \"vehicle\": fleet.vehicles × targets", what: "the vehicles' target memories", bytes: vehicles * (targets / 64.0).ceil() * 8.0 });
    }
    if sc.comms.limited() {
        // limited communication (lane/comms): each vehicle's view of the TO calls and of the rocks
        let view = (targets / 64.0).ceil() * 8.0 + if sc.obstacles.shared_map { rocks * 4.0 } else { 0.0 };
        out.push(Need { fields: "fleet.vehicles × (targets + obstacles.count): comms", what: "the vehicles' views (comms)", bytes: vehicles * view });
    }
    // the identified and mapped curves, a u32 per minute each
    out.push(Need { fields: "mission.duration_s", what: "the curves", bytes: ((sc.mission.duration_s / 60) as f64 + 1.0) * 8.0 });
    out
}

/// Total bytes one replication needs.
pub fn memory_need(sc: &Scenario) -> f64 {
    memory_needs(sc).iter().map(|n| n.bytes).sum()
}

fn bytes_text(b: f64) -> String {
    if b >= 1e12 {
        format!("{:.3e} bytes", b)
    } else if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", (b / 1e6).ceil())
    }
}

/// Refuse a scenario whose replication would need more than `MEMORY_BUDGET`: a problem at the
/// largest part's fields, with the estimate.
pub fn check_memory(sc: &Scenario, r: &Reader) {
    let needs = memory_needs(sc);
    let total: f64 = needs.iter().map(|n| n.bytes).sum();
    if total <= MEMORY_BUDGET as f64 {
        return;
    }
    let big = needs.iter().max_by(|a, b| a.bytes.total_cmp(&b.bytes)).expect("some need");
    let value = format!("{}: {} need about {} (one replication about {} in all)", big.fields, big.what, bytes_text(big.bytes), bytes_text(total));
    r.problem(memory_path(big.fields), value, format!("a scenario one replication of which needs at most {} GiB ({}; docs/limits.md)", MEMORY_BUDGET >> 30, bytes_text(MEMORY_BUDGET as f64)));
}

/// The first field named in a need's description (the problem's path).
fn memory_path(fields: &str) -> &str {
    fields.split([' ', ':']).next().unwrap_or(fields)
}

/// The most sub-steps a second may take: a searching vehicle moves in steps no longer than its
/// sensor radius (set_env: no_subst = speed / radius + 1), so a tiny sensor at a high speed
/// multiplies the work of every second; beyond this a run would seem to hang.
pub const MAX_SUBSTEPS: u32 = 1000;

/// Refuse a search speed so far above the sensor radius that a second needs more than
/// `MAX_SUBSTEPS` sub-steps.
pub fn check_substeps(sc: &Scenario, r: &Reader) {
    let (v, rs) = (sc.fleet.search_speed_mps, sc.sensor.target_radius_m);
    if sc.substeps() > MAX_SUBSTEPS {
        r.problem(
            "fleet.search_speed_mps",
            format!("{v} m/s with sensor.target_radius_m = {rs} m: {} sub-steps a second", sc.substeps()),
            format!("a speed at most {MAX_SUBSTEPS} x the sensor radius per second (each sub-step moves at most the radius; docs/limits.md)"),
        );
    }
}

/// Cross-field bounds of lengths against the lane: a sensor, avoidance distance or rock larger
/// than the lane (or its zones) is a problem.
pub fn check_lengths(sc: &Scenario, r: &Reader) {
    let (w, l) = (sc.lane.width_m, sc.lane.length_m);
    let zone = l / sc.lane.zones as f64;
    let span = w.min(zone);
    let why = format!("a length <= the lane's width and its zones' length, min({w}, {zone}) m");
    let at_most = |path: &str, v: f64| {
        if v > span {
            r.problem(path, format!("{v} m"), why.clone());
        }
    };
    at_most("sensor.target_radius_m", sc.sensor.target_radius_m);
    at_most("sensor.obstacle_radius_m", sc.sensor.obstacle_radius_m);
    // (its default is the sensor radius: one problem for one value given)
    let (d, rs) = (sc.avoidance.vehicle_distance_m, sc.sensor.target_radius_m);
    if !(d == rs && rs > span) {
        at_most("avoidance.vehicle_distance_m", d);
    }
    let rock = w.min(l);
    let d = sc.obstacles.diameter_range_m[1];
    if d > rock {
        r.problem("obstacles.diameter_range_m", format!("{:?} m", sc.obstacles.diameter_range_m), format!("diameters <= the lane's width and length, min({w}, {l}) m"));
    }
}
