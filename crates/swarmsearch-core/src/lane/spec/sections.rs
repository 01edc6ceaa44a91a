//! The lane scenario's sections (every one but the kinematics and navigation of `motion`): their
//! typed specs and their readers.

use crate::common::reader::Section;
use serde::Serialize;
use super::strategies::Policy;
use std::path::{Path, PathBuf};

/// The approach lane (II.C, Fig. 2.3): seaward edge at y = 0, beach at y = length.
#[derive(Debug, Clone, Serialize)]
pub struct LaneSpec {
    pub width_m: f64,
    pub length_m: f64,
    /// Equal zones parallel to the beach, each searched by its own share of the fleet.
    pub zones: u32,
    /// The lane as a simple polygon (lane frame, m; spec/area.rs); absent: the rectangle.
    /// Its bounding box sets `width_m` and `length_m`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub polygon_m: Option<Vec<[f64; 2]>>,
    /// Each zone's pieces: the strip [z L / zones, (z + 1) L / zones] clipped to the polygon.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub zone_polygons_m: Option<Vec<Vec<Vec<[f64; 2]>>>>,
}

/// How a vehicle travels from its release corner to its zone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Transit {
    /// Straight up the lane edge (init_veh: psi = pi/2) — the program's rule.
    Straight,
    /// "A uniform random heading in the zone's general direction" (II.C text): aim at a
    /// uniformly random point of the zone's seaward boundary.
    RandomHeading,
}

/// Where the fleet starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Start {
    /// Released in pairs from the seaward corners, transit to the zones (init_veh) — the thesis.
    Corners,
    /// Already searching at t = 0: each vehicle at a uniform point of its zone, heading uniform
    /// (an idealised start for checks against random-search theory; not in the thesis).
    Uniform,
}

#[derive(Debug, Clone, Serialize)]
pub struct FleetSpec {
    pub vehicles: u32,
    /// A pair (one per release corner) every this many seconds (II.C; init_veh).
    pub release_interval_s: u32,
    pub transit_speed_mps: f64,
    pub search_speed_mps: f64,
    pub transit: Transit,
    pub start: Start,
    /// Where vehicle i is released: point i mod n (absent: the two seaward corners).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub release_points_m: Option<Vec<[f64; 2]>>,
}

/// When the periodic heading change falls due.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TbhcClock {
    /// When the time since zone entry is a multiple of TBHC and the vehicle is moving freely
    /// (main loop: clock % tr_head_ch == 0 && trafic == 0) — the program's rule.
    ZoneEntry,
    /// TBHC seconds of free motion after the last turn (II.C text: "forward ... for Tf").
    SinceTurn,
}

#[derive(Debug, Clone, Serialize)]
pub struct SearchSpec {
    /// Random turns are uniform in [-turn_range_deg, +turn_range_deg] (ch_dir, rand_pi).
    pub turn_range_deg: f64,
    /// Time between heading changes, s.
    pub tbhc_s: u32,
    pub tbhc_clock: TbhcClock,
    /// The stop for the position check before each turn (dir_hch).
    pub position_check_s: u32,
    /// Initial dispersal run after zone entry (II.C: 50 s or first contact).
    pub dispersal_s: u32,
    /// Dispersal heading range from the left corner, degrees from the x axis (rand_pi(3));
    /// mirrored (180 - angle) for vehicles from the right corner.
    pub dispersal_heading_deg: [f64; 2],
    /// "random" (the thesis), "lawnmower", "levy", "crw" or "spiral" (lane/policy/).
    pub policy: Policy,
    /// Lawnmower and spiral track spacing (2 x the target sensor radius unless given).
    pub track_spacing_m: f64,
    /// The Lévy walk's and the correlated random walk's keys (spec/strategies.rs).
    #[serde(flatten)]
    pub strategy: super::strategies::StrategySpec,
}

/// When a vehicle in the edge band of its zone stops for a second.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EdgeBandStop {
    /// Only when the boundary actually reflects it (heading outward) — corrected default.
    OnReflect,
    /// Whenever it ends a move inside the band, even heading inward (chk_bnd_area as printed).
    Always,
}

#[derive(Debug, Clone, Serialize)]
pub struct BoundarySpec {
    /// "reflect": departure angle equals the angle of incidence (V.A; chk_bnd_area).
    pub policy: String,
    pub edge_band_stop: EdgeBandStop,
}

/// What vehicles remember of identified targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Memory {
    /// Nothing: every re-encounter costs a full stop (the program).
    None,
    /// A vehicle ignores targets it has classified TO itself.
    Vehicle,
    /// A vehicle ignores targets any vehicle has identified (shared reports).
    Fleet,
    /// "fleet" with limited communication (lane/comms): a vehicle ignores the targets its own
    /// view holds as called TO. Not a scenario value: the rules' memory then.
    Linked,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// The bundled layout: threats in bands parallel to the beach (see spec/targets.rs).
    Bands,
    /// A CSV file with columns x_m, y_m, kind.
    File,
    /// `count` threats at uniform random points of the lane, placed anew every replication
    /// (from their own random stream; for checks against search theory).
    Uniform,
}

#[derive(Debug, Clone, Serialize)]
pub struct TargetsSpec {
    pub layout: Layout,
    pub bands: u32,
    pub count: u32,
    pub rows: u32,
    pub row_spacing_m: f64,
    /// Each band's centre y (absent: band b at (b + 0.5) L / bands); its length is the band count.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_centres_m: Option<Vec<f64>>,
    /// Targets in each band (absent: `count` split evenly, the remainder to the beachward bands).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_counts: Option<Vec<u32>>,
    /// How far each row is shifted along x against the first: 1 interleaves the rows (the
    /// default), 0 lines them up in columns (spec/targets.rs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stagger: Option<f64>,
    /// CSV path (absolute once resolved); empty unless layout = "file".
    pub file: String,
    pub memory: Memory,
    /// Benign mine-like objects placed anew per replication (issue #26; lane/sensor/clutter.rs).
    #[serde(skip_serializing_if = "crate::lane::sensor::clutter::none")]
    pub clutter: u32,
}

/// An obstacle: a rock (a circle, or a point of diameter 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rock {
    pub x: f64,
    pub y: f64,
    pub diameter: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObstacleLayout {
    /// `count` rocks drawn anew every replication (init_ob).
    Random,
    /// Circles (or points, diameter 0) from a CSV file: x_m, y_m, diameter_m.
    File,
}

/// What the mapped count (`mapped`, the mapping curve) counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MappedCounts {
    /// Rocks whose circumnavigation was completed (III.C: the obstacle's size and position reported).
    Rocks,
    /// Point obstacles marked found, as the program's per_ob counts them: every point a vehicle's
    /// obstacle sensor has seen outside transit (srh_ob), and every point inside the box of a
    /// completed circumnavigation (chk_stob). The summary's `obstacles` then counts points too.
    Points,
}

/// When a circumnavigating vehicle's own last TO or NTO target, in range, stops it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MappingTargetStop {
    /// Only when it lies within +-45 deg ahead; the vehicle turns left 50 deg from it — corrected default.
    Ahead,
    /// Wherever it lies in range (the program: srh_tg in hm_fl 4 sets trafic 6); the vehicle turns
    /// left 50 deg only from its last TO target and only if ahead, so a target beside or behind
    /// holds it until the circumnavigation is abandoned (baseline README, finding 2).
    InRange,
}

/// Obstacles on the lane (III.C, V.C.1): rocks as rings of point obstacles.
#[derive(Debug, Clone, Serialize)]
pub struct ObstaclesSpec {
    /// "rocks" on the lane (the land field's point obstacles come with its scenario).
    pub kind: String,
    pub layout: ObstacleLayout,
    pub count: u32,
    /// Rock diameters are uniform in this range (1-10 ft).
    pub diameter_range_m: [f64; 2],
    pub file: String,
    /// An obstacle mapped (or being mapped) by any vehicle is known to all (the thesis's last runs).
    pub shared_map: bool,
    /// Operational obstacle criterion: estimated diameter >= this (OO_crt, 3 ft).
    pub operational_diameter_m: f64,
    /// A circumnavigation still unfinished after this long is abandoned (the program has no bound).
    pub max_mapping_s: u32,
    pub mapped_counts: MappedCounts,
    pub mapping_target_stop: MappingTargetStop,
    /// Random hedgehogs per replication (their own stream; the rocks' placement rule), and
    /// their span range (issue #15).
    pub hedgehogs: u32,
    pub hedgehog_size_m: [f64; 2],
    /// Random straight runs of concertina wire per replication, and their length range.
    pub wires: u32,
    pub wire_length_m: [f64; 2],
    /// How rocks are mapped: the thesis's circumnavigation, or wall following (shapes always are).
    pub mapping: RockMapping,
    /// Escape from pockets (no net progress): "auto" is on when a shape is in the scenario.
    pub escape: Escape,
    pub escape_radius_m: f64,
    pub escape_after_s: u32,
    /// The file's rocks, once read (not written to scenario files).
    #[serde(skip)]
    pub fixed: Vec<Rock>,
    /// The file's shapes, once read (not written to scenario files).
    #[serde(skip)]
    pub fixed_shapes: Vec<super::shapes::Shape>,
    /// A `kind` file's rows as the Python package hands them over (`obstacles.rows`).
    #[serde(skip)]
    pub rows: Option<serde_json::Value>,
}

/// How a rock is mapped (issue #15).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RockMapping {
    /// The thesis's circumnavigation (III.C, Fig. 3.8): the default.
    Thesis,
    /// Wall following, as for shapes (lane/vehicle/follow.rs).
    WallFollow,
}

/// Escape from pockets (issue #15).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Escape {
    /// On when the scenario has a hedgehog, wire or polygon; off for rocks alone.
    Auto,
    On,
    Off,
}

impl ObstaclesSpec {
    /// Whether a shaped obstacle (hedgehog, wire, polygon) can appear.
    pub fn has_shapes(&self) -> bool {
        self.hedgehogs > 0 || self.wires > 0 || !self.fixed_shapes.is_empty()
    }

    /// Whether escape from pockets is on.
    pub fn escape_on(&self) -> bool {
        match self.escape {
            Escape::Auto => self.has_shapes(),
            Escape::On => true,
            Escape::Off => false,
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct AvoidanceSpec {
    /// Vehicle-to-vehicle distance below which the lower-ranked vehicle waits (bug_avoid, bb_dist); 0 turns it off.
    pub vehicle_distance_m: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct MissionSpec {
    pub duration_s: u32,
    pub end_when_all_identified: bool,
}

pub(super) fn read_lane(s: &Section) -> LaneSpec {
    let given = |base: &str| ["m", "ft", "yd"].iter().any(|u| s.has(&format!("{base}_{u}")));
    let (width_given, length_given) = (given("width"), given("length"));
    let mut lane = LaneSpec {
        width_m: s.length("width", 45.72, 1e-3, 1e5),
        length_m: s.length("length", 384.048, 1e-3, 1e5),
        zones: s.uint("zones", 5, 1, 1000) as u32,
        polygon_m: super::area::read_polygon(s),
        zone_polygons_m: None,
    };
    if s.has("polygon_m") && lane.polygon_m.is_none() {
        return lane;
    }
    lane.zone_polygons_m = super::area::read_zone_polygons(s, lane.zones, lane.polygon_m.is_some());
    if let Some(p) = &lane.polygon_m {
        // the polygon's bounding box is the lane's: a width or length given must agree
        let b = super::area::lane_polygon(Some(p)).expect("a polygon").bbox();
        for (given, key, v, extent) in [(width_given, "width_m", lane.width_m, b[2]), (length_given, "length_m", lane.length_m, b[3])] {
            if given && (v - extent).abs() > 1e-9 * extent.max(1.0) {
                s.reader().problem(&s.path(key), format!("{v}"), format!("the polygon's extent {extent} m, or no {key} (lane.polygon_m sets the lane's bounding box)"));
            }
        }
        (lane.width_m, lane.length_m) = (b[2], b[3]);
        if lane.zones > 1 && lane.zone_polygons_m.is_none() && !s.has("zone_polygons_m") {
            s.reader().problem(&s.path("zone_polygons_m"), "(absent)", "the zones' pieces with lane.polygon_m and lane.zones > 1 (the Python package computes them; or set lane.zones = 1)");
        }
    }
    lane
}

pub(super) fn read_fleet(s: &Section) -> FleetSpec {
    FleetSpec {
        vehicles: s.uint("vehicles", 25, 1, 100_000) as u32,
        release_interval_s: s.uint("release_interval_s", 3, 0, 86_400) as u32,
        transit_speed_mps: s.f64("transit_speed_mps", 0.6096, 1e-6, 100.0),
        search_speed_mps: s.f64("search_speed_mps", 0.3048, 1e-6, 100.0),
        transit: match s.choice("transit", "straight", &["straight", "random-heading"]).as_str() {
            "random-heading" => Transit::RandomHeading,
            _ => Transit::Straight,
        },
        start: match s.choice("start", "corners", &["corners", "uniform"]).as_str() {
            "uniform" => Start::Uniform,
            _ => Start::Corners,
        },
        release_points_m: super::area::read_release_points(s),
    }
}

pub(super) fn read_search(s: &Section) -> SearchSpec {
    let (policy, track_spacing_m, strategy) = super::strategies::read_policy(s);
    SearchSpec {
        turn_range_deg: s.f64("turn_range_deg", 90.0, 0.0, 180.0),
        tbhc_s: s.uint("tbhc_s", 9, 1, 86_400) as u32,
        tbhc_clock: match s.choice("tbhc_clock", "zone-entry", &["zone-entry", "since-turn"]).as_str() {
            "since-turn" => TbhcClock::SinceTurn,
            _ => TbhcClock::ZoneEntry,
        },
        position_check_s: s.uint("position_check_s", 1, 0, 3600) as u32,
        dispersal_s: s.uint("dispersal_s", 50, 0, 86_400) as u32,
        dispersal_heading_deg: s.pair("dispersal_heading_deg", [10.0, 80.0], 0.0, 90.0),
        policy,
        track_spacing_m,
        strategy,
    }
}

pub(super) fn read_boundary(s: &Section) -> BoundarySpec {
    BoundarySpec {
        policy: s.choice("policy", "reflect", &["reflect"]),
        edge_band_stop: match s.choice("edge_band_stop", "on-reflect", &["on-reflect", "always"]).as_str() {
            "always" => EdgeBandStop::Always,
            _ => EdgeBandStop::OnReflect,
        },
    }
}

pub(super) fn read_targets(s: &Section, base_dir: &Path) -> TargetsSpec {
    let layout = match s.choice("layout", "bands", &["bands", "file", "uniform"]).as_str() {
        "file" => Layout::File,
        "uniform" => Layout::Uniform,
        _ => Layout::Bands,
    };
    let file = data_file(s, base_dir, layout == Layout::File);
    let band_centres_m = s.length_list("band_centres", 0.0, 1e6);
    let band_counts: Option<Vec<u32>> = s.uint_list("band_counts", 0, 1_000_000).map(|c| c.into_iter().map(|n| n as u32).collect());
    // the lists set the band count and the target count; written beside them, those must agree
    let lists: Vec<(&str, usize)> = [band_centres_m.as_ref().map(|c| ("band_centres_m", c.len())), band_counts.as_ref().map(|c| ("band_counts", c.len()))]
        .into_iter()
        .flatten()
        .collect();
    let written = s.uint("bands", 3, 1, 10_000) as u32;
    let bands = lists.first().map_or(written, |(_, n)| *n as u32);
    for (key, n) in &lists {
        if *n > 10_000 || *n != bands as usize || (s.has("bands") && *n != written as usize) {
            let want = if s.has("bands") { format!("targets.bands = {written}") } else { format!("{bands}, as the other band list") };
            s.reader().problem(&s.path(key), format!("{n} entries"), format!("one entry per band, at most 10000 ({want})"));
        }
    }
    let sum = band_counts.as_ref().map(|c| c.iter().map(|n| u64::from(*n)).sum::<u64>());
    let count = s.uint("count", sum.unwrap_or(57), 0, 1_000_000);
    if let Some(sum) = sum.filter(|sum| (s.has("count") && *sum != count) || *sum > 1_000_000) {
        s.reader().problem(&s.path("band_counts"), format!("{sum} targets in all"), format!("band counts that add up to targets.count ({count}, at most 1000000)"));
    }
    TargetsSpec {
        layout,
        bands,
        count: count as u32,
        rows: s.uint("rows", 3, 1, 1000) as u32,
        row_spacing_m: s.length("row_spacing", 3.0 * crate::common::reader::YD, 0.0, 1e4),
        band_centres_m,
        band_counts,
        stagger: s.has("stagger").then(|| s.f64("stagger", 1.0, 0.0, 1.0)),
        file,
        memory: match s.choice("memory", "none", &["none", "vehicle", "fleet"]).as_str() {
            "vehicle" => Memory::Vehicle,
            "fleet" => Memory::Fleet,
            _ => Memory::None,
        },
        clutter: s.uint("clutter", 0, 0, 1_000_000) as u32,
    }
}

pub(super) fn read_obstacles(s: &Section, base_dir: &Path) -> ObstaclesSpec {
    let layout = match s.choice("layout", "random", &["random", "file"]).as_str() {
        "file" => ObstacleLayout::File,
        _ => ObstacleLayout::Random,
    };
    let file = data_file(s, base_dir, layout == ObstacleLayout::File);
    let ft = crate::common::reader::FT;
    let range = s.length_pair("diameter_range", [ft, 10.0 * ft], 0.0, 1e4);
    ObstaclesSpec {
        kind: s.choice("kind", "rocks", &["rocks"]),
        layout,
        count: s.uint("count", 0, 0, 100_000) as u32,
        diameter_range_m: range,
        file,
        shared_map: s.bool("shared_map", true),
        operational_diameter_m: s.length("operational_diameter", 3.0 * ft, 0.0, 1e4),
        max_mapping_s: s.uint("max_mapping_s", 900, 1, 30 * 86_400) as u32,
        mapped_counts: match s.choice("mapped_counts", "rocks", &["rocks", "points"]).as_str() {
            "points" => MappedCounts::Points,
            _ => MappedCounts::Rocks,
        },
        mapping_target_stop: match s.choice("mapping_target_stop", "ahead", &["ahead", "in-range"]).as_str() {
            "in-range" => MappingTargetStop::InRange,
            _ => MappingTargetStop::Ahead,
        },
        hedgehogs: s.uint("hedgehogs", 0, 0, 100_000) as u32,
        hedgehog_size_m: s.length_pair("hedgehog_size", [1.2, 2.0], 0.01, 1e4),
        wires: s.uint("wires", 0, 0, 10_000) as u32,
        wire_length_m: s.length_pair("wire_length", [10.0, 30.0], 0.1, 1e5),
        mapping: match s.choice("mapping", "thesis", &["thesis", "wall-follow"]).as_str() {
            "wall-follow" => RockMapping::WallFollow,
            _ => RockMapping::Thesis,
        },
        escape: match s.choice("escape", "auto", &["auto", "on", "off"]).as_str() {
            "on" => Escape::On,
            "off" => Escape::Off,
            _ => Escape::Auto,
        },
        escape_radius_m: s.length("escape_radius", 2.0, 0.01, 1e3),
        escape_after_s: s.uint("escape_after_s", 120, 1, 86_400) as u32,
        fixed: Vec::new(),
        fixed_shapes: Vec::new(),
        rows: s.value("rows").cloned(),
    }
}

pub(super) fn read_avoidance(s: &Section, sensor_radius_m: f64) -> AvoidanceSpec {
    // bb_dist = ob_sensor, which the table runs set equal to the target sensor radius.
    AvoidanceSpec { vehicle_distance_m: s.length("vehicle_distance", sensor_radius_m, 0.0, 1e3) }
}

pub(super) fn read_mission(s: &Section) -> MissionSpec {
    MissionSpec {
        duration_s: s.uint("duration_s", 14_400, 1, 30 * 86_400) as u32,
        end_when_all_identified: s.bool("end_when_all_identified", true),
    }
}

/// The section's `file` key: required when its layout is "file", and resolved against `base_dir`.
fn data_file(s: &Section, base_dir: &Path, required: bool) -> String {
    let file = s.string("file", "");
    if !required {
        return file;
    }
    if file.is_empty() {
        s.reader().problem(&s.path("file"), "\"\"", format!("a CSV path when {} = \"file\"", s.path("layout")));
        return file;
    }
    let p = PathBuf::from(&file);
    if p.is_absolute() { file } else { base_dir.join(p).to_string_lossy().into_owned() }
}

