//! A typed, validated scenario: everything one study cell needs, in SI units.
//!
//! Defaults are the thesis's surf-zone program (appendix, `set_env`) with the table runs'
//! settings (Table 5.3 best row: 25 vehicles, +-90 deg, TBHC 9 s, p = 0.6, 2 ft sensor).
//! Where the thesis's text and its code disagree the code's rule is the default and the
//! text's rule an option (see docs/model.md).

//!
//! This module and its sections depend on `common` and plain data only: the runtime modules
//! read their specs from here, never the other way round.

pub mod failures;
pub mod limits;
pub mod motion;
pub mod risk;
pub mod obstacles;
pub mod sections;
pub mod area;
pub mod shapes;
pub mod strategies;
pub mod targets;

pub use crate::common::kinematics::{KinModel, KinematicsSpec};
pub use crate::common::navigation::{Gps, NavigationSpec};
pub use crate::lane::motion::current::{read_current, CurrentSpec};
pub use crate::lane::sensor::spec::{NtoPass, OnDetection, SensorSpec};
pub use crate::lane::comms::spec::CommsSpec;
pub use failures::{FailuresSpec, OnFailure, Reporting};
pub use sections::*;
pub use strategies::{Policy, StrategySpec};
pub use targets::Target;

use crate::common::error::ScenarioError;
use crate::common::kind::KINDS;
use crate::common::reader::{top_level, Reader, Section};
use serde::Serialize;
use serde_json::Value;
use std::path::Path;

/// A whole scenario, every field resolved.
#[derive(Debug, Clone, Serialize)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    pub lane: LaneSpec,
    pub fleet: FleetSpec,
    pub search: SearchSpec,
    pub boundary: BoundarySpec,
    pub sensor: SensorSpec,
    pub targets: TargetsSpec,
    pub obstacles: ObstaclesSpec,
    pub avoidance: AvoidanceSpec,
    pub mission: MissionSpec,
    pub kinematics: KinematicsSpec,
    pub navigation: NavigationSpec,
    /// Who can hear whom (lane/comms; issue #25); written only when not the default.
    #[serde(skip_serializing_if = "CommsSpec::is_default")]
    pub comms: CommsSpec,
    /// Vehicle failures (issue #25; left out of the resolved scenario while at its defaults).
    #[serde(skip_serializing_if = "FailuresSpec::is_default")]
    pub failures: FailuresSpec,
    /// Water moving the vehicles (issue #25; lane/motion/current.rs); left out when at its defaults.
    #[serde(skip_serializing_if = "CurrentSpec::is_default")]
    pub current: CurrentSpec,
    /// The landing craft's corridor (issue #26; spec/risk.rs); absent: no transit risk.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub risk: Option<risk::RiskSpec>,
    /// The target layout, computed from `targets` (not written to scenario files).
    #[serde(skip)]
    pub target_list: Vec<Target>,
}

impl Scenario {
    /// Parse and validate a scenario document; relative file paths are resolved against `base_dir`.
    pub fn from_value(doc: &Value, base_dir: &Path) -> Result<Scenario, ScenarioError> {
        let root = match doc {
            Value::Object(m) => m,
            other => return Err(ScenarioError::single("(document)", other.to_string(), "a table of sections")),
        };
        let r = Reader::default();
        let top = top_level(&r, root);
        read_kind(&top);
        let name = top.string("name", "unnamed");
        let description = top.string("description", "");
        let lane = finished(top.table("lane"), |s| read_lane(s));
        let fleet = finished(top.table("fleet"), |s| read_fleet(s));
        let search = finished(top.table("search"), |s| read_search(s));
        let boundary = finished(top.table("boundary"), |s| read_boundary(s));
        let sensor = finished(top.table("sensor"), |s| crate::lane::sensor::spec::read_sensor(s));
        let targets = finished(top.table("targets"), |s| read_targets(s, base_dir));
        let obstacles = finished(top.table("obstacles"), |s| read_obstacles(s, base_dir));
        let avoidance = finished(top.table("avoidance"), |s| read_avoidance(s, sensor.target_radius_m));
        let mission = finished(top.table("mission"), |s| read_mission(s));
        let kinematics = finished(top.table("kinematics"), |s| motion::read_kinematics(s));
        let navigation = finished(top.table("navigation"), |s| motion::read_navigation(s));
        let comms = finished(top.table("comms"), |s| crate::lane::comms::spec::read_comms(s));
        let failures = finished(top.table("failures"), |s| failures::read_failures(s));
        let current = finished(top.table("current"), |s| read_current(s, lane.length_m, mission.duration_s));
        let risk = top.has("risk").then(|| {
            let poly = area::lane_polygon(lane.polygon_m.as_ref());
            finished(top.table("risk"), |s| risk::read_risk(s, poly.as_ref(), lane.width_m, lane.length_m))
        });
        let mut search = search;
        if search.track_spacing_m.is_nan() {
            search.track_spacing_m = 2.0 * sensor.target_radius_m;
        }
        if search.policy == Policy::Spiral && fleet.start == Start::Uniform {
            r.problem("fleet.start", "\"uniform\"", "\"corners\" when search.policy = \"spiral\" (each vehicle drives from its zone's entry to its spiral's start)");
        }
        if search.policy == Policy::Spiral && lane.polygon_m.is_some() {
            r.problem("search.policy", "\"spiral\"", "another policy when lane.polygon_m is given (the spiral's squares are laid in a rectangle)");
        }
        if search.policy == Policy::Lawnmower && fleet.transit != Transit::Straight {
            r.problem("fleet.transit", "\"random-heading\"", "\"straight\" when search.policy = \"lawnmower\" (vehicles transit up the lane's side to their first track)");
        }
        if search.policy == Policy::Lawnmower && fleet.start == Start::Uniform {
            r.problem("fleet.start", "\"uniform\"", "\"corners\" when search.policy = \"lawnmower\" (each vehicle's tracks start from its release corner)");
        }
        if let Some(p) = &fleet.release_points_m {
            let poly = area::lane_polygon(lane.polygon_m.as_ref());
            area::check_release_points(p, poly.as_ref(), lane.width_m, lane.length_m, &r);
        }
        top.finish();
        let mut sc = Scenario {
            name,
            description,
            lane,
            fleet,
            search,
            boundary,
            sensor,
            targets,
            obstacles,
            avoidance,
            mission,
            kinematics,
            navigation,
            comms,
            failures,
            current,
            risk,
            target_list: Vec::new(),
        };
        // invalid fields were read as their defaults, so the layout can be checked as well
        sc.target_list = targets::layout(&sc.targets, &sc.lane, &r);
        sc.obstacles.fixed = obstacles::load(&sc.obstacles, &sc.lane, &r);
        if let Some(rows) = &sc.obstacles.rows {
            let open = shapes::LaneOpen {
                release: area::release_points(sc.lane.polygon_m.as_ref(), sc.lane.width_m, sc.fleet.release_points_m.as_ref()),
                area: area::lane_polygon(sc.lane.polygon_m.as_ref()).map_or(sc.lane.width_m * sc.lane.length_m, |p| p.area()),
            };
            let (rocks, shapes) = shapes::read_rows(rows, sc.lane.width_m, sc.lane.length_m, &open, &r);
            sc.obstacles.fixed = rocks;
            sc.obstacles.fixed_shapes = shapes;
        }
        if sc.targets.layout != Layout::File && !sc.targets.file.is_empty() {
            let layout = if sc.targets.layout == Layout::Bands { "bands" } else { "uniform" };
            r.problem("targets.file", format!("{:?}", sc.targets.file), format!("no file while targets.layout = {layout} (it would be ignored): set targets.layout = \"file\""));
        }
        if sc.obstacles.layout != ObstacleLayout::File && !sc.obstacles.file.is_empty() {
            r.problem("obstacles.file", format!("{:?}", sc.obstacles.file), "no file while obstacles.layout = random (it would be ignored): set obstacles.layout = \"file\"");
        }
        limits::check_lengths(&sc, &r);
        limits::check_substeps(&sc, &r);
        // the estimate reads the targets and rocks, so only of an otherwise valid scenario
        if !r.has_problems() {
            limits::check_memory(&sc, &r);
        }
        let problems = r.into_problems();
        if problems.is_empty() { Ok(sc) } else { Err(ScenarioError { problems }) }
    }

    pub fn from_json_str(text: &str, base_dir: &Path) -> Result<Scenario, ScenarioError> {
        let v: Value = serde_json::from_str(text)
            .map_err(|e| ScenarioError::single("(document)", e.to_string(), "valid JSON"))?;
        Scenario::from_value(&v, base_dir)
    }

    pub fn from_toml_str(text: &str, base_dir: &Path) -> Result<Scenario, ScenarioError> {
        let v: Value = toml::from_str(text)
            .map_err(|e| ScenarioError::single("(document)", e.to_string().trim().to_string(), "valid TOML"))?;
        Scenario::from_value(&v, base_dir)
    }

    /// The thesis's Table 5.3 best row with every default.
    pub fn thesis_default() -> Scenario {
        let v = serde_json::json!({"name": "surf-zone-thesis"});
        Scenario::from_value(&v, Path::new(".")).expect("defaults are valid")
    }

    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a scenario serialises to TOML")
    }

    pub fn to_json_value(&self) -> Value {
        serde_json::to_value(self).expect("a scenario serialises to JSON")
    }

    pub fn threat_count(&self) -> u32 {
        match self.targets.layout {
            Layout::Uniform => self.targets.count,
            _ => self.target_list.iter().filter(|t| t.threat).count() as u32,
        }
    }

    /// Sub-steps per second: enough that no move exceeds the sensor radius (set_env: no_subst).
    pub fn substeps(&self) -> u32 {
        (self.fleet.search_speed_mps / self.sensor.target_radius_m).floor() as u32 + 1
    }
}

/// This reader reads the lane; a land document belongs to `land::LandScenario`.
fn read_kind(top: &Section) {
    if top.choice("kind", "lane", &KINDS) == "land-puca" {
        // (the message's words are kept as users and tests have seen them)
        top.reader().problem("kind", "\"land-puca\"", "\"lane\" for this reader (read land-puca documents with land::AnyScenario)");
    }
}

/// Read one section with `read`, then report its unknown keys.
fn finished<'a, T>(s: Section<'a>, read: impl FnOnce(&Section<'a>) -> T) -> T {
    let out = read(&s);
    s.finish();
    out
}

