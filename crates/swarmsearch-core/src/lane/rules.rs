//! Behaviour rules, compiled from a scenario into the constants the step loop reads.

use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use crate::lane::spec::{EdgeBandStop, MappedCounts, MappingTargetStop, Memory, NtoPass, OnDetection, Scenario, TbhcClock, Transit};
use crate::lane::zones::Corner;

/// Everything a vehicle's step needs to know about the scenario, in SI units and radians.
#[derive(Debug, Clone)]
pub struct Rules {
    pub transit: Transit,
    pub transit_speed: f64,
    pub search_speed: f64,
    /// Sub-steps per second (set_env: no_subst).
    pub substeps: u32,
    /// Sensor radius with the program's tolerance (srh_tg: tg_sensor + 0.000005).
    pub sensor_r: f64,
    pub detection_p: f64,
    pub pcc: f64,
    pub classify_s: u32,
    pub report_s: u32,
    pub nto_pass: NtoPass,
    pub nto_pass_s: u32,
    pub on_detection: OnDetection,
    pub position_check_s: u32,
    pub dispersal_s: u32,
    /// Dispersal heading range from the left corner, radians.
    pub dispersal: [f64; 2],
    /// Random turns are uniform in [-turn_range, turn_range], radians.
    pub turn_range: f64,
    pub tbhc_s: u32,
    pub tbhc_clock: TbhcClock,
    pub edge_band_stop: EdgeBandStop,
    pub memory: Memory,
    pub vehicle_distance: f64,
    /// Obstacle sensor radius with the program's tolerance (srh_ob: ob_sensor + 0.00005).
    pub obstacle_r: f64,
    pub shared_map: bool,
    pub operational_d: f64,
    pub max_mapping_s: u32,
    pub mapped_counts: MappedCounts,
    pub mapping_target_stop: MappingTargetStop,
    /// Kinematic model constants (common/kinematics.rs).
    pub kinematics: crate::common::kinematics::Kinematics,
    pub policy: crate::lane::spec::Policy,
    /// Non-ideal kinematics or any navigation error: vehicles carry `Dynamics`.
    pub dynamic: bool,
    /// Rocks are mapped by wall following (shapes always are; issue #15).
    pub wall_follow_rocks: bool,
    /// Escape from pockets: on, its disc radius and its time (issue #15).
    pub escape: bool,
    pub escape_r: f64,
    pub escape_s: u32,
}

impl Rules {
    pub fn new(sc: &Scenario) -> Rules {
        Rules {
            transit: sc.fleet.transit,
            transit_speed: sc.fleet.transit_speed_mps,
            search_speed: sc.fleet.search_speed_mps,
            substeps: sc.substeps(),
            sensor_r: sc.sensor.target_radius_m + 5e-6,
            detection_p: sc.sensor.detection_p,
            pcc: sc.sensor.pcc,
            classify_s: sc.sensor.classify_s,
            report_s: sc.sensor.report_s,
            nto_pass: sc.sensor.nto_pass,
            nto_pass_s: sc.sensor.nto_pass_s,
            on_detection: sc.sensor.on_detection,
            position_check_s: sc.search.position_check_s,
            dispersal_s: sc.search.dispersal_s,
            dispersal: sc.search.dispersal_heading_deg.map(f64::to_radians),
            turn_range: sc.search.turn_range_deg.to_radians(),
            tbhc_s: sc.search.tbhc_s,
            tbhc_clock: sc.search.tbhc_clock,
            edge_band_stop: sc.boundary.edge_band_stop,
            // counting in passing: a target called TO leaves everyone's search (detection removes it)
            memory: if sc.sensor.on_detection == OnDetection::Count { Memory::Fleet } else { sc.targets.memory },
            vehicle_distance: sc.avoidance.vehicle_distance_m,
            obstacle_r: sc.sensor.obstacle_radius_m + 5e-5,
            shared_map: sc.obstacles.shared_map,
            operational_d: sc.obstacles.operational_diameter_m,
            max_mapping_s: sc.obstacles.max_mapping_s,
            mapped_counts: sc.obstacles.mapped_counts,
            mapping_target_stop: sc.obstacles.mapping_target_stop,
            kinematics: crate::common::kinematics::Kinematics::new(&sc.kinematics),
            policy: sc.search.policy,
            dynamic: sc.kinematics.model != crate::common::kinematics::KinModel::Ideal || sc.navigation.any_error(),
            wall_follow_rocks: sc.obstacles.mapping == crate::lane::spec::RockMapping::WallFollow,
            escape: sc.obstacles.escape_on(),
            escape_r: sc.obstacles.escape_radius_m,
            escape_s: sc.obstacles.escape_after_s,
        }
    }

    /// A random heading change, uniform in [-turn_range, +turn_range] (II.C; ch_dir, rand_pi(1|2)).
    pub fn random_turn(&self, h: Heading, rng: &mut Stream) -> Heading {
        h.rotated(rng.range(-self.turn_range, self.turn_range))
    }

    /// The dispersal heading at zone entry: uniform in the range from the left corner,
    /// mirrored about the lane's axis from the right corner (II.C; chk_zone, rand_pi(3)).
    pub fn dispersal_heading(&self, corner: Corner, rng: &mut Stream) -> Heading {
        let a = rng.range(self.dispersal[0], self.dispersal[1]);
        Heading::from_angle(match corner {
            Corner::Left => a,
            Corner::Right => std::f64::consts::PI - a,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turn_range_is_uniform_within_bounds() {
        // 20 000 turns from heading 90 deg with range +-90: mean turn 0, variance (pi/2)^2 / 3.
        let rules = Rules::new(&Scenario::thesis_default());
        let mut rng = Stream::new(11, 0);
        let n = 20_000;
        let up = Heading::from_angle(std::f64::consts::FRAC_PI_2);
        let turns: Vec<f64> = (0..n).map(|_| rules.random_turn(up, &mut rng).angle() - std::f64::consts::FRAC_PI_2).collect();
        let a = rules.turn_range;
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
            let l = rules.dispersal_heading(Corner::Left, &mut rng).angle().to_degrees();
            let r = rules.dispersal_heading(Corner::Right, &mut rng).angle().to_degrees();
            assert!((10.0..=80.0).contains(&l), "{l}");
            assert!((100.0..=170.0).contains(&r), "{r}");
        }
    }
}
