//! The `[kinematics]` and `[navigation]` sections' readers (their specs are plain data of
//! `common::kinematics` and `common::navigation`, beside the pure motion functions they set up).

use crate::common::kinematics::{KinModel, KinematicsSpec};
use crate::common::navigation::{Gps, NavigationSpec};
use crate::common::reader::Section;

pub fn read_kinematics(s: &Section) -> KinematicsSpec {
    KinematicsSpec {
        model: match s.choice("model", "ideal", &["ideal", "tracked", "steered"]).as_str() {
            "tracked" => KinModel::Tracked,
            "steered" => KinModel::Steered,
            _ => KinModel::Ideal,
        },
        // K dt < 2 keeps the Euler integration of the heading loop stable (dt = 1/STEPS s or less)
        heading_gain_per_s: s.f64("heading_gain_per_s", 1.0, 1e-3, 10.0),
        max_heading_rate_deg_s: s.f64("max_heading_rate_deg_s", 45.0, 1e-3, 3600.0),
        track_width_m: s.length("track_width", 0.3, 1e-3, 100.0),
        track_slip: s.f64("track_slip", 0.0, 0.0, 0.99),
        wheelbase_m: s.length("wheelbase", 0.3, 1e-3, 100.0),
        max_steer_deg: s.f64("max_steer_deg", 30.0, 0.1, 89.0),
    }
}

pub fn read_navigation(s: &Section) -> NavigationSpec {
    let gps = match s.choice("gps", "none", &["none", "bounded", "gauss-markov"]).as_str() {
        "bounded" => Gps::Bounded,
        "gauss-markov" => Gps::GaussMarkov,
        _ => Gps::None,
    };
    let gps_sigma_m = s.length("gps_sigma", 0.14, 0.0, 1e3);
    let gps_bound_m = s.length("gps_bound", gps_sigma_m, 0.0, 1e4);
    if gps == Gps::Bounded && gps_sigma_m > 0.0 && gps_bound_m <= 0.0 {
        s.reader().problem(&s.path("gps_bound_m"), gps_bound_m.to_string(), "a bound > 0 when navigation.gps = \"bounded\"");
    }
    NavigationSpec {
        gps,
        gps_sigma_m,
        gps_bound_m,
        gps_tau_s: s.f64("gps_tau_s", 60.0, 1e-3, 1e7),
        compass_bias_deg: s.f64("compass_bias_deg", 0.0, 0.0, 90.0),
        compass_noise_deg: s.f64("compass_noise_deg", 0.0, 0.0, 90.0),
        compass_tau_s: s.f64("compass_tau_s", 60.0, 1e-3, 1e7),
    }
}
