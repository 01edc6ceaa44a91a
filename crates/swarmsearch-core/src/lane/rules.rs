//! Behaviour rules, compiled from a scenario into the constants the step loop reads: one part
//! per concern, each built by (and living beside) the concern that reads it, in a file that
//! imports neither the vehicle nor the event engine (so that both may read the rules).

use crate::lane::area::BoundaryRules;
use crate::lane::comms::CommsRules;
use crate::lane::motion::model::MotionRules;
use crate::lane::obstacles::ObstacleRules;
use crate::lane::policy::SearchRules;
use crate::lane::sensor::SensorRules;
use crate::lane::spec::{FailuresSpec, OnFailure, Reporting, Scenario};
use crate::lane::stuck::StuckRules;

/// Everything a vehicle's step needs to know about the scenario, in SI units and radians.
#[derive(Debug, Clone)]
pub struct Rules {
    /// Speeds, sub-steps, kinematics (lane/motion).
    pub motion: MotionRules,
    /// The target sensor: its radius, detection, classification and memory (lane/sensor).
    pub sensor: SensorRules,
    /// The search plan and random search's turns and stops (lane/policy).
    pub search: SearchRules,
    /// The lane's boundary (lane/area.rs).
    pub boundary: BoundaryRules,
    /// Vehicle-to-vehicle avoidance (lane/avoidance.rs, lane/events/sweep.rs).
    pub avoidance: AvoidanceRules,
    /// The obstacle sensor, mapping and escape (lane/obstacles).
    pub obstacles: ObstacleRules,
    /// Who can hear whom (lane/comms); None: the shared board.
    pub comms: Option<CommsRules>,
    /// Vehicle failures (lane/vehicle/failure.rs).
    pub failures: FailureRules,
    /// How long a vehicle may stay in transit, an edge stop, circumnavigation or an escape (lane/stuck.rs).
    pub stuck: StuckRules,
    /// The landing craft's corridor (lane/risk.rs); None: no transit risk.
    pub risk: Option<crate::lane::risk::Corridor>,
}

/// Vehicle-to-vehicle avoidance's rules (avoidance; the rule is lane/avoidance.rs's).
#[derive(Debug, Clone)]
pub struct AvoidanceRules {
    /// A vehicle this close to a higher-ranked one waits (0: off), m.
    pub distance: f64,
}

/// Vehicle failures' rules (failures; the process is lane/vehicle/failure.rs's).
#[derive(Debug, Clone)]
pub struct FailureRules {
    /// Whether any vehicle can fail (off: nothing is drawn, nothing changes).
    pub on: bool,
    /// The exponential law's rate, per second of operation.
    pub rate_per_s: f64,
    pub release_p: f64,
    pub on_failure: OnFailure,
    pub reporting: Reporting,
    /// Whether finds are counted at recovery (`vehicle::failure::recover`): on-recovery
    /// reporting with failures on, or with a limited station range (lane/comms).
    pub recovers: bool,
}

impl FailureRules {
    fn new(f: &FailuresSpec, station_limited: bool) -> FailureRules {
        let recovers = f.reporting == Reporting::OnRecovery && (f.on() || station_limited);
        FailureRules { on: f.on(), rate_per_s: f.rate_per_h / 3600.0, release_p: f.release_p, on_failure: f.on_failure, reporting: f.reporting, recovers }
    }

    /// Whether a failed vehicle stays as an obstacle that every other vehicle's plan must heed.
    pub fn leaves_wrecks(&self) -> bool {
        self.on && self.on_failure == OnFailure::Obstacle
    }
}

impl Rules {
    pub fn new(sc: &Scenario) -> Rules {
        Rules {
            motion: MotionRules::new(sc),
            sensor: SensorRules::new(sc),
            search: SearchRules::new(sc),
            boundary: BoundaryRules { edge_band_stop: sc.boundary.edge_band_stop },
            avoidance: AvoidanceRules { distance: sc.avoidance.vehicle_distance_m },
            obstacles: ObstacleRules::new(sc),
            comms: comms_rules(sc),
            failures: FailureRules::new(&sc.failures, sc.comms.station_limited()),
            stuck: StuckRules::new(sc),
            risk: sc.risk.as_ref().map(crate::lane::risk::Corridor::new),
        }
    }
}

/// The communication rules, the station by default at the release points' centroid.
fn comms_rules(sc: &Scenario) -> Option<CommsRules> {
    if !sc.comms.limited() {
        return None;
    }
    let release: Vec<(f64, f64)> = match sc.comms.station_m {
        Some(_) => Vec::new(),
        None => crate::lane::lane::Lane::of(sc).release.iter().map(|r| r.0).collect(),
    };
    let fleet_memory = SensorRules::new(sc).memory == crate::lane::spec::Memory::Linked;
    CommsRules::new(&sc.comms, &release, sc.obstacles.shared_map, fleet_memory)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::geometry::Heading;
    use crate::common::rng::Stream;
    use crate::lane::lane::Corner;

    #[test]
    fn turn_range_is_uniform_within_bounds() {
        // 20 000 turns from heading 90 deg with range +-90: mean turn 0, variance (pi/2)^2 / 3.
        let rules = Rules::new(&Scenario::thesis_default());
        let mut rng = Stream::new(11, 0);
        let n = 20_000;
        let up = Heading::from_angle(std::f64::consts::FRAC_PI_2);
        let turns: Vec<f64> = (0..n).map(|_| rules.search.random_turn(up, &mut rng).angle() - std::f64::consts::FRAC_PI_2).collect();
        let a = rules.search.turn_range;
        assert!(turns.iter().all(|t| t.abs() <= a + 1e-12));
        let mean = turns.iter().sum::<f64>() / n as f64;
        let var = turns.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / n as f64;
        let sd = (a * a / 3.0).sqrt();
        // mean within 3 standard errors of 0; variance within 3 standard errors of a^2/3
        // (the variance of (U^2) for U uniform on [-a, a] is 4 a^4 / 45)
        assert!(mean.abs() < 3.0 * sd / (n as f64).sqrt(), "mean {mean}");
        let var_se = (4.0 * a.powi(4) / 45.0 / n as f64).sqrt();
        assert!((var - a * a / 3.0).abs() < 3.0 * var_se, "var {var}");
        // each quarter of the range holds a quarter of the turns (within 3 binomial standard errors)
        for q in 0..4 {
            let lo = -a + q as f64 * a / 2.0;
            let k = turns.iter().filter(|t| **t >= lo && **t < lo + a / 2.0).count() as f64;
            let se = (n as f64 * 0.25 * 0.75).sqrt();
            assert!((k - n as f64 / 4.0).abs() < 3.0 * se, "quarter {q}: {k}");
        }
    }

    #[test]
    fn dispersal_heading_points_into_the_lane() {
        let rules = Rules::new(&Scenario::thesis_default());
        let mut rng = Stream::new(5, 0);
        for _ in 0..1000 {
            let l = rules.search.dispersal_heading(Corner::Left, &mut rng).angle().to_degrees();
            let r = rules.search.dispersal_heading(Corner::Right, &mut rng).angle().to_degrees();
            assert!((10.0..=80.0).contains(&l), "{l}");
            assert!((100.0..=170.0).contains(&r), "{r}");
        }
    }
}
