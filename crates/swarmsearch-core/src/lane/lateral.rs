//! The lateral range curve of a scenario's target sensor (issue #26; Washburn, *Search and
//! Detection*, §2.2): straight passes of one searching vehicle past a single target at given
//! lateral offsets, each pass through the engine's own vehicle (`Vehicle::second`: its sub-steps,
//! its sensing rule and its draws). The pass's scenario is purpose-built from the user's: their
//! `[sensor]` and search speed (so their sub-steps), in an open rectangle with nothing else (no
//! obstacles, currents, failures, kinematics or navigation error, no heading change in the pass);
//! a pass starts out of the sensor's reach at an along-track phase drawn uniformly over one
//! sub-step (so the looks are not aligned with the target) and ends when the target is detected
//! or left out of reach. `Model::lateral_range` returns the passes that detected it at each offset.

use crate::common::geometry::Heading;
use crate::common::montecarlo;
use crate::common::rng::Stream;
use crate::lane::obstacles::Obstacles;
use crate::lane::replication::Model;
use crate::lane::sensor;
use crate::lane::spec::targets::Target;
use crate::lane::spec::Scenario;
use crate::lane::vehicle::Vehicle;
use crate::lane::world::{Field, World};
use serde_json::json;
use std::path::Path;

/// The most a lateral offset may be (m), and the most passes per offset.
pub const MAX_OFFSET_M: f64 = 1e4;
pub const MAX_PASSES: u64 = 10_000_000;
/// Open water around the pass (m): beyond the edge band and any avoidance of edges.
const MARGIN: f64 = 20.0;

/// The passes' own scenario: the user's sensor and search speed, nothing else.
fn pass_scenario(user: &Scenario, width: f64, length: f64, seconds: u32) -> Result<Scenario, String> {
    let v = json!({
        "lane": {"width_m": width, "length_m": length, "zones": 1},
        "fleet": {"vehicles": 1, "start": "uniform", "search_speed_mps": user.fleet.search_speed_mps},
        "search": {"tbhc_s": seconds + 1, "position_check_s": 0},
        "sensor": serde_json::to_value(&user.sensor).map_err(|e| e.to_string())?,
        "targets": {"layout": "uniform", "count": 0},
        "avoidance": {"vehicle_distance_m": 0.0},
        "mission": {"duration_s": seconds + 1},
    });
    Scenario::from_value(&v, Path::new(".")).map_err(|e| e.to_string())
}

impl Model {
    /// Of `passes` straight passes at each of `offsets` (m) past a single target, those that
    /// detected it (the stream `seed`: pass j at offset i is replication i x passes + j).
    pub fn lateral_range(user: &Scenario, offsets: &[f64], passes: u64, seed: u64, threads: usize) -> Result<Vec<u64>, String> {
        if let Some(x) = offsets.iter().find(|x| !x.is_finite() || x.abs() > MAX_OFFSET_M) {
            return Err(format!("offsets: {x} is not a lateral offset in [-{MAX_OFFSET_M}, {MAX_OFFSET_M}] m"));
        }
        if passes == 0 || passes > MAX_PASSES {
            return Err(format!("passes: {passes} is not a whole number in [1, {MAX_PASSES}]"));
        }
        // out of the sensor's reach (its radius, or a graded law's range) by 1 m
        let reach = sensor::SensorRules::new(user).r + 1.0;
        let widest = offsets.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let (width, length) = (2.0 * (widest + reach + MARGIN), 2.0 * (reach + MARGIN));
        let speed = user.fleet.search_speed_mps;
        let seconds = (2.0 * reach / speed).ceil() as u32 + 2;
        let model = Model::new(pass_scenario(user, width, length, seconds)?);
        let (cx, cy) = (width / 2.0, length / 2.0);
        let field = Field::new(model.field.lane.clone(), vec![Target { x: cx, y: cy, threat: true }], model.rules.sensor.r);
        let obstacles = Obstacles::none(width, length);
        let step = speed / model.rules.motion.substeps as f64;
        let n = offsets.len() as u64;
        let hits = montecarlo::run_chunk(0, n * passes, threads, |k| {
            let x = offsets[(k / passes) as usize];
            let mut rng = Stream::new(seed, k);
            let start = (cx + x, cy - reach - step * rng.uniform());
            let mut v = Vehicle::searching(0, 0, start, Heading { x: 0.0, y: 1.0 }, 1, 0, &model.rules);
            let mut w = World::new(&field, &obstacles);
            w.detect = sensor::detection_stream(&model.rules.sensor, &rng);
            for t in 1..=seconds {
                w.board.now = t;
                v.second(&mut w, &model.rules, &mut rng);
                if w.board.encounters[0] > 0 {
                    return true;
                }
                if v.pose.y > cy + reach {
                    break;
                }
            }
            false
        })?;
        Ok(hits.chunks(passes.max(1) as usize).map(|c| c.iter().filter(|h| **h).count() as u64).collect())
    }
}
