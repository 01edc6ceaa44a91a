//! The target sensor's section of a scenario (`[sensor]`): its typed spec and its reader. Like
//! every spec reader it depends on `common` only (lane/spec reads the whole document through it).

use crate::common::reader::Section;
use serde::Serialize;

/// How far a vehicle drives through an object it classified NTO before it senses it again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NtoPass {
    /// A fixed number of seconds (vh_pass_tm; the program's rule).
    Timed,
    /// Until the object is out of the sensor circle plus one more radius (II.C/III.C text).
    Clear,
}

/// What a vehicle does when it detects a target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OnDetection {
    /// Stop and classify (TC), report a TO (TD) and turn away, or pass an NTO (II.C) — the thesis.
    Stop,
    /// Classify in passing and drive on; a target called TO drops out of everyone's search (an
    /// idealised sensor for checks against random-search theory, where detection removes a target).
    Count,
}

#[derive(Debug, Clone, Serialize)]
pub struct SensorSpec {
    /// Cookie-cutter target sensor radius (tg_sensor).
    pub target_radius_m: f64,
    /// Probability of detecting a target when it enters the sensor circle (1 in the program).
    pub detection_p: f64,
    /// Probability of correct classification (tg_pcc; the thesis's tables call it "p").
    pub pcc: f64,
    /// Classification time TC (10 s in the code, 3 s in the text).
    pub classify_s: u32,
    /// Report time TD after a TO classification (10 s in the code).
    pub report_s: u32,
    pub nto_pass: NtoPass,
    /// Pass time for `nto_pass = "timed"` (vh_pass_tm = 4).
    pub nto_pass_s: u32,
    /// Obstacle sensor radius over the +-45 deg sector ahead (ob_sensor: 4 ft in set_env).
    pub obstacle_radius_m: f64,
    pub on_detection: OnDetection,
}

pub(crate) fn read_sensor(s: &Section) -> SensorSpec {
    SensorSpec {
        target_radius_m: s.length("target_radius", 0.6096, 1e-4, 1e3),
        detection_p: s.f64("detection_p", 1.0, 0.0, 1.0),
        pcc: s.f64("pcc", 0.6, 0.0, 1.0),
        classify_s: s.uint("classify_s", 10, 1, 86_400) as u32,
        report_s: s.uint("report_s", 10, 0, 86_400) as u32,
        nto_pass: match s.choice("nto_pass", "timed", &["timed", "clear"]).as_str() {
            "clear" => NtoPass::Clear,
            _ => NtoPass::Timed,
        },
        nto_pass_s: s.uint("nto_pass_s", 4, 0, 86_400) as u32,
        obstacle_radius_m: s.length("obstacle_radius", 1.2192, 1e-4, 1e3),
        on_detection: match s.choice("on_detection", "stop", &["stop", "count"]).as_str() {
            "count" => OnDetection::Count,
            _ => OnDetection::Stop,
        },
    }
}
