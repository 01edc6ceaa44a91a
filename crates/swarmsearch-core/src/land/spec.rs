//! The land UXO field scenario (`kind = "land-puca"`), typed and validated, in SI units.
//!
//! Defaults are the thesis's EOD PUCA runs (V.B, Table 5.2): a 30 m square, 5 vehicles,
//! 20 point obstacles, 20 targets, +-90 deg random headings redrawn every 2 s, boundary
//! reflection with state-based obstacle avoidance (BRSB), runs of 4 h (V.B's BRSB runs) with the
//! targets cleared counted at the 180-min mission time. The vehicle speed and the pick-up and
//! drop-off times are not in the thesis: their defaults are fitted on Table 5.2 (docs/land.md).

use crate::common::error::ScenarioError;
use crate::common::reader::{top_level, Reader, Section};
use serde::Serialize;
use serde_json::Value;

/// The bundled default speed, m/s: fitted on Table 5.2 and the 72 % at 50 min (docs/land.md).
pub const DEFAULT_SPEED_MPS: f64 = 0.17;
/// The bundled pick-up and drop-off times, s each: fitted with the speed (docs/land.md).
pub const DEFAULT_HANDLING_S: u64 = 20;
/// Table 5.2's mission: "The mission time was chosen at 3 hours" (V.B); `cleared` is counted then.
pub const MISSION_S: u64 = 10_800;
/// The runs go on to 4 h (V.B's BRSB runs), so a time to clear can pass the mission (Table 5.2).
pub const RUN_S: u64 = 14_400;

/// What a vehicle does at a fence (V.B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryPolicy {
    /// BRSB: the heading is mirrored and the bias set perpendicular to the fence, inward (II.B).
    Reflect,
    /// SBSB: the fence is treated like an obstacle, state-based: back up, turn, forward, resume (V.B, III.A).
    StateBased,
}

/// How a fence resets the heading bias under BRSB (II.B: "its bias heading is changed to reflect
/// the BUGS back into the search area").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BiasReset {
    /// The bias is set perpendicular to the fence, pointing in (the reading of Fig. 2.1's placement rule).
    Inward,
    /// The bias is mirrored in the fence (its component along the fence is kept), like the heading.
    Mirror,
}

/// How a vehicle avoids obstacles (III.A, III.B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AvoidancePolicy {
    /// Fig. 3.6: Veer Right while searching; Avoid Right, then Avoid Back, while carrying
    /// (with III.A's optional back-up before the turn).
    StateBased,
    /// Fig. 3.3: +-45 deg sector split left/right, rotate away while detected, step, turn back.
    BehaviorBased,
}

#[derive(Debug, Clone, Serialize)]
pub struct FieldSpec {
    /// Side of the fenced square (II.B: 30 m).
    pub side_m: f64,
    /// A fence tells the vehicle which side it approaches within this range (II.B: 1 m).
    pub fence_range_m: f64,
    /// Radius of the drop-off area around the pile at the centre (II.B: "enters the drop-off area").
    pub pile_radius_m: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct LandFleetSpec {
    pub vehicles: u32,
    /// Forward (and backing) speed; not in the thesis, calibrated (docs/land.md).
    pub speed_mps: f64,
    /// No obstacle point ever comes closer to a vehicle's centre than this.
    pub vehicle_radius_m: f64,
    /// Carrying ("in transit") speed as a multiple of `speed_mps` (IV.B: u_max in transit,
    /// u_search in search); 1: the same speed.
    pub carry_speed_ratio: f64,
    /// Seconds standing still to pick a detected target up, before homing (not in the thesis; fitted).
    pub pickup_s: u32,
    /// Seconds standing still in the drop-off area to put the target down (not in the thesis; fitted).
    pub drop_s: u32,
}

#[derive(Debug, Clone, Serialize)]
pub struct LandSearchSpec {
    /// psi_random uniform in [-turn_range_deg, +turn_range_deg] (eq. 2.4).
    pub turn_range_deg: f64,
    /// A new heading "approximately every two seconds" (II.B).
    pub tbhc_s: u32,
}

#[derive(Debug, Clone, Serialize)]
pub struct LandSensorSpec {
    /// Target sensor radius (II.D: .3810 m).
    pub target_radius_m: f64,
    /// Detection probability when a target enters the sensor circle (II.D: 1 down to .6).
    pub detection_p: f64,
    /// Obstacle sensor range Rd (III.B pseudo-algorithm).
    pub obstacle_radius_m: f64,
    /// Obstacle sensor half-angle ahead (III.A: +-45 deg).
    pub obstacle_sector_deg: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct LandBoundarySpec {
    pub policy: BoundaryPolicy,
    /// SBSB only: back-up distance, turn to the right and forward leg (III.A's state-based scheme).
    pub back_up_m: f64,
    pub turn_deg: f64,
    pub forward_m: f64,
    /// SBSB only: whether the fence still resets the heading bias (II.B's rule). Off by default:
    /// a state-based boundary treats the fence as an obstacle only (docs/land.md).
    pub reset_bias: bool,
    /// How the bias is reset at a fence (II.B): `inward` (perpendicular) or `mirror`.
    pub bias_reset: BiasReset,
}

#[derive(Debug, Clone, Serialize)]
pub struct LandAvoidanceSpec {
    pub policy: AvoidancePolicy,
    /// State-based: the Avoid Right turn (Fig. 3.6: 90 deg; III.A's generic scheme: ~100 deg).
    pub turn_deg: f64,
    /// State-based: the Avoid Right / Avoid Back leg ("a certain amount of time"; III.A: ~1 m).
    pub forward_m: f64,
    /// State-based: back up this far before the Avoid Right turn (Fig. 3.6: 0; III.A backs up).
    pub back_up_m: f64,
    /// Behaviour-based: rotation per second while an obstacle is in the sector (Fig. 3.3).
    pub rotate_deg: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct CountSpec {
    /// Points drawn uniformly inside the fence band, outside the drop-off area, every replication.
    pub count: u32,
}

#[derive(Debug, Clone, Serialize)]
pub struct LandMissionSpec {
    pub duration_s: u32,
    pub end_when_all_cleared: bool,
    /// The second at which `cleared` is counted (a run may go on past it); 0, or a run that ends
    /// earlier: at the run's end.
    pub count_cleared_at_s: u32,
}

/// A whole land scenario, every field resolved.
#[derive(Debug, Clone, Serialize)]
pub struct LandScenario {
    pub kind: String,
    pub name: String,
    pub description: String,
    pub field: FieldSpec,
    pub fleet: LandFleetSpec,
    pub search: LandSearchSpec,
    pub sensor: LandSensorSpec,
    pub targets: CountSpec,
    pub obstacles: CountSpec,
    pub boundary: LandBoundarySpec,
    pub avoidance: LandAvoidanceSpec,
    pub mission: LandMissionSpec,
}

fn finished<'a, T>(s: Section<'a>, read: impl FnOnce(&Section<'a>) -> T) -> T {
    let out = read(&s);
    s.finish();
    out
}

impl LandScenario {
    pub fn from_value(doc: &Value) -> Result<LandScenario, ScenarioError> {
        let root = match doc {
            Value::Object(m) => m,
            other => return Err(ScenarioError::single("(document)", other.to_string(), "a table of sections")),
        };
        let r = Reader::default();
        let top = top_level(&r, root);
        let kind = top.choice("kind", "land-puca", &["land-puca"]);
        let name = top.string("name", "unnamed");
        let description = top.string("description", "");
        let field = finished(top.table("field"), |s| FieldSpec {
            side_m: s.length("side", 30.0, 4.0, 1e4),
            fence_range_m: s.length("fence_range", 1.0, 0.0, 1e3),
            pile_radius_m: s.length("pile_radius", 1.0, 1e-3, 1e3),
        });
        let fleet = finished(top.table("fleet"), |s| LandFleetSpec {
            vehicles: s.uint("vehicles", 5, 1, 10_000) as u32,
            speed_mps: s.f64("speed_mps", DEFAULT_SPEED_MPS, 1e-3, 10.0),
            vehicle_radius_m: s.length("vehicle_radius", 0.15, 0.0, 10.0),
            carry_speed_ratio: s.f64("carry_speed_ratio", 1.0, 0.1, 10.0),
            pickup_s: s.uint("pickup_s", DEFAULT_HANDLING_S, 0, 3600) as u32,
            drop_s: s.uint("drop_s", DEFAULT_HANDLING_S, 0, 3600) as u32,
        });
        let search = finished(top.table("search"), |s| LandSearchSpec {
            turn_range_deg: s.f64("turn_range_deg", 90.0, 0.0, 180.0),
            tbhc_s: s.uint("tbhc_s", 2, 1, 86_400) as u32,
        });
        let sensor = finished(top.table("sensor"), |s| LandSensorSpec {
            target_radius_m: s.length("target_radius", 0.381, 1e-3, 10.0),
            detection_p: s.f64("detection_p", 1.0, 0.0, 1.0),
            obstacle_radius_m: s.length("obstacle_radius", 0.5, 1e-3, 10.0),
            obstacle_sector_deg: s.f64("obstacle_sector_deg", 45.0, 1.0, 90.0),
        });
        let targets = finished(top.table("targets"), |s| CountSpec { count: s.uint("count", 20, 1, 1000) as u32 });
        let obstacles = finished(top.table("obstacles"), |s| CountSpec { count: s.uint("count", 20, 0, 1000) as u32 });
        let boundary = finished(top.table("boundary"), |s| LandBoundarySpec {
            policy: match s.choice("policy", "reflect", &["reflect", "state-based"]).as_str() {
                "state-based" => BoundaryPolicy::StateBased,
                _ => BoundaryPolicy::Reflect,
            },
            back_up_m: s.length("back_up", 0.3, 0.0, 10.0),
            turn_deg: s.f64("turn_deg", 100.0, 1.0, 180.0),
            forward_m: s.length("forward", 1.0, 0.0, 100.0),
            reset_bias: s.bool("reset_bias", false),
            bias_reset: match s.choice("bias_reset", "inward", &["inward", "mirror"]).as_str() {
                "mirror" => BiasReset::Mirror,
                _ => BiasReset::Inward,
            },
        });
        let avoidance = finished(top.table("avoidance"), |s| LandAvoidanceSpec {
            policy: match s.choice("policy", "state-based", &["state-based", "behavior-based"]).as_str() {
                "behavior-based" => AvoidancePolicy::BehaviorBased,
                _ => AvoidancePolicy::StateBased,
            },
            turn_deg: s.f64("turn_deg", 90.0, 1.0, 180.0),
            forward_m: s.length("forward", 1.0, 0.0, 100.0),
            back_up_m: s.length("back_up", 0.0, 0.0, 10.0),
            rotate_deg: s.f64("rotate_deg", 15.0, 1.0, 90.0),
        });
        let mission = finished(top.table("mission"), |s| LandMissionSpec {
            duration_s: s.uint("duration_s", RUN_S, 1, 30 * 86_400) as u32,
            end_when_all_cleared: s.bool("end_when_all_cleared", true),
            count_cleared_at_s: s.uint("count_cleared_at_s", MISSION_S, 0, 30 * 86_400) as u32,
        });
        top.finish();
        let sc = LandScenario { kind, name, description, field, fleet, search, sensor, targets, obstacles, boundary, avoidance, mission };
        sc.cross_checks(&r);
        let problems = r.into_problems();
        if problems.is_empty() { Ok(sc) } else { Err(ScenarioError { problems }) }
    }

    /// Rules that tie fields together (each named by the field that would have to change).
    fn cross_checks(&self, r: &Reader) {
        let (f, v, s) = (&self.field, &self.fleet, &self.sensor);
        if v.speed_mps > s.target_radius_m {
            r.problem("fleet.speed_mps", v.speed_mps.to_string(), format!("at most sensor.target_radius_m = {} (one second's move may not skip the sensor circle)", s.target_radius_m));
        }
        if v.vehicle_radius_m + v.speed_mps >= s.obstacle_radius_m {
            r.problem("fleet.vehicle_radius_m", v.vehicle_radius_m.to_string(), format!("less than sensor.obstacle_radius_m - fleet.speed_mps = {} (an obstacle must be sensed before it is touched)", s.obstacle_radius_m - v.speed_mps));
        }
        let carry = v.speed_mps * v.carry_speed_ratio;
        if v.carry_speed_ratio > 1.0 && v.vehicle_radius_m + carry >= s.obstacle_radius_m {
            r.problem("fleet.carry_speed_ratio", v.carry_speed_ratio.to_string(), format!("less than (sensor.obstacle_radius_m - fleet.vehicle_radius_m) / fleet.speed_mps = {} (an obstacle must be sensed before it is touched while carrying)", (s.obstacle_radius_m - v.vehicle_radius_m) / v.speed_mps));
        }

        let inner = f.side_m / 2.0 - f.fence_range_m;
        if f.pile_radius_m >= inner * 0.5 {
            r.problem("field.pile_radius_m", f.pile_radius_m.to_string(), format!("less than half of field.side_m / 2 - field.fence_range_m = {}", inner * 0.5));
        }
    }

    pub fn from_json_str(text: &str) -> Result<LandScenario, ScenarioError> {
        let v: Value = serde_json::from_str(text).map_err(|e| ScenarioError::single("(document)", e.to_string(), "valid JSON"))?;
        LandScenario::from_value(&v)
    }

    pub fn from_toml_str(text: &str) -> Result<LandScenario, ScenarioError> {
        let v: Value = toml::from_str(text).map_err(|e| ScenarioError::single("(document)", e.to_string().trim().to_string(), "valid TOML"))?;
        LandScenario::from_value(&v)
    }

    /// The bundled `land-puca-thesis` scenario: every default.
    pub fn thesis_default() -> LandScenario {
        LandScenario::from_value(&serde_json::json!({"kind": "land-puca", "name": "land-puca-thesis"})).expect("defaults are valid")
    }

    pub fn to_json_value(&self) -> Value {
        serde_json::to_value(self).expect("a land scenario serialises to JSON")
    }

    pub fn minutes(&self) -> usize {
        (self.mission.duration_s / 60) as usize
    }

    /// The second at which `cleared` is counted: `mission.count_cleared_at_s`, or the run's end.
    pub fn count_cleared_at_s(&self) -> u32 {
        match self.mission.count_cleared_at_s {
            0 => self.mission.duration_s,
            t => t,
        }
    }
}
