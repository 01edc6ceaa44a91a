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

/// The target sensor's detection law (issue #26; docs/model.md, "Graded detection").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Detection {
    /// The cookie cutter: every target within `target_radius_m` (the thesis's sensor; W = 2R).
    Definite,
    /// Koopman's inverse-cube law: a detection rate k / r^3 within `max_range_m`, k set so that a
    /// straight pass's lateral range curve integrates to `sweep_width_m` (lane/sensor/graded.rs).
    InverseCube,
    /// A lateral range curve given as points (`lateral_range_m`), its rate solved per annulus
    /// (lane/sensor/table.rs).
    Table,
}

impl Detection {
    fn is_definite(&self) -> bool {
        *self == Detection::Definite
    }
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
    /// The detection law, and a graded law's sweep width W and the range beyond which it sees
    /// nothing (both NaN, and none of the three written, for the definite sensor).
    #[serde(skip_serializing_if = "Detection::is_definite")]
    pub detection: Detection,
    #[serde(skip_serializing_if = "unset")]
    pub sweep_width_m: f64,
    #[serde(skip_serializing_if = "unset")]
    pub max_range_m: f64,
    /// Probability that a clutter object (`targets.clutter`) is called TO (written only when given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clutter_to_p: Option<f64>,
    /// The table law's curve: [lateral offset m, probability] from 0 to its range.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lateral_range_m: Option<Vec<[f64; 2]>>,
}

impl SensorSpec {
    /// Whether the law is a graded one (a detection rate, not a circle).
    pub fn graded(&self) -> bool {
        self.detection != Detection::Definite
    }

    /// The probability that a clutter object is called TO (0.4 unless given: 1 minus the
    /// default PCC, as often as a non-threat target).
    pub fn clutter_to(&self) -> f64 {
        self.clutter_to_p.unwrap_or(CLUTTER_TO_P)
    }

    /// The table's sweep width: twice the trapezoid integral of its points (0 without a table).
    pub fn table_width(&self) -> f64 {
        self.lateral_range_m.as_deref().unwrap_or(&[]).windows(2).map(|w| (w[1][0] - w[0][0]) * (w[0][1] + w[1][1])).sum()
    }
}

/// The most points of a `sensor.lateral_range_m` table.
pub const MAX_TABLE_POINTS: usize = 1000;

fn unset(v: &f64) -> bool {
    v.is_nan()
}

/// The default of `sensor.clutter_to_p`.
pub const CLUTTER_TO_P: f64 = 0.4;
/// The largest sweep width a graded law may have against its range: its rate cut off at
/// `max_range_m` can sweep at most 2 x that (a cookie cutter of that radius); near it the rate's
/// constant grows without bound (docs/limits.md).
pub const MAX_WIDTH_PER_RANGE: f64 = 1.8;

pub(crate) fn read_sensor(s: &Section) -> SensorSpec {
    let detection = match s.choice("detection", "definite", &["definite", "inverse-cube", "table"]).as_str() {
        "inverse-cube" => Detection::InverseCube,
        "table" => Detection::Table,
        _ => Detection::Definite,
    };
    let mut spec = SensorSpec {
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
        detection,
        sweep_width_m: f64::NAN,
        max_range_m: f64::NAN,
        clutter_to_p: s.has("clutter_to_p").then(|| s.f64("clutter_to_p", CLUTTER_TO_P, 0.0, 1.0)),
        lateral_range_m: None,
    };
    read_graded(s, &mut spec);
    spec
}

/// A graded law's sweep width and range (defaults: the definite sensor's W = 2R, and a range of
/// 3 W), or a table's curve; a key the law does not read may not be given (it would be ignored).
fn read_graded(s: &Section, spec: &mut SensorSpec) {
    let table = s.value("lateral_range_m");
    if spec.detection == Detection::Table {
        spec.lateral_range_m = read_table(s, table);
    } else if let Some(v) = table {
        s.reader().problem(&s.path("lateral_range_m"), v.to_string(), "no value unless sensor.detection = \"table\" (it would be ignored)");
    }
    if spec.detection != Detection::InverseCube {
        for base in ["sweep_width", "max_range"] {
            let v = s.length(base, f64::NAN, 1e-4, 1e3);
            if !v.is_nan() {
                let why = if spec.graded() { "no value with sensor.detection = \"table\" (the table's points set the sweep width and the range)" } else { "no value while sensor.detection = \"definite\" (it would be ignored): set sensor.detection = \"inverse-cube\"" };
                s.reader().problem(&s.path(&format!("{base}_m")), format!("{v} m"), why);
            }
        }
    }
    if !spec.graded() {
        return;
    }
    if spec.detection_p != 1.0 {
        s.reader().problem(&s.path("detection_p"), spec.detection_p.to_string(), "1 with a graded sensor.detection (the law's rate is the detection)");
    }
    if spec.detection == Detection::Table {
        return;
    }
    let w = s.length("sweep_width", 2.0 * spec.target_radius_m, 1e-4, 1e3);
    let r = s.length("max_range", (3.0 * w).min(1e3), 1e-4, 1e3);
    if w > MAX_WIDTH_PER_RANGE * r {
        s.reader().problem(&s.path("sweep_width_m"), format!("{w} m with sensor.max_range_m = {r} m"), format!("a sweep width at most {MAX_WIDTH_PER_RANGE} x sensor.max_range_m (a rate cut off at the range sweeps less than 2 x the range; docs/limits.md)"));
    }
    spec.sweep_width_m = w;
    spec.max_range_m = r;
}

/// `sensor.lateral_range_m`: 2 to 1000 points [x m, p], x from 0 rising strictly to the range
/// (at most 1000 m), p in [0, 1) never rising, 0 at the range.
fn read_table(s: &Section, v: Option<&serde_json::Value>) -> Option<Vec<[f64; 2]>> {
    let path = s.path("lateral_range_m");
    let Some(v) = v else {
        s.reader().problem(&path, "(none)", "a lateral range curve, [[x_m, p], ...], with sensor.detection = \"table\"");
        return None;
    };
    let points: Option<Vec<[f64; 2]>> = v.as_array().and_then(|a| {
        a.iter()
            .map(|p| match p.as_array().map(|xy| xy.iter().map(serde_json::Value::as_f64).collect::<Option<Vec<f64>>>()) {
                Some(Some(xy)) if xy.len() == 2 && xy.iter().all(|z| z.is_finite()) => Some([xy[0], xy[1]]),
                _ => None,
            })
            .collect()
    });
    let ok = points.as_ref().is_some_and(|p| {
        (2..=MAX_TABLE_POINTS).contains(&p.len())
            && p[0][0] == 0.0
            && p.windows(2).all(|w| w[1][0] > w[0][0] && w[1][1] <= w[0][1])
            && p.iter().all(|q| (0.0..1.0).contains(&q[1]))
            && p[p.len() - 1][0] <= 1e3
            && p[p.len() - 1][1] == 0.0
    });
    if !ok {
        s.reader().problem(&path, v.to_string(), format!("2 to {MAX_TABLE_POINTS} points [x_m, p]: x from 0 rising strictly to the range (at most 1000 m), p in [0, 1) never rising, 0 at the range"));
        return None;
    }
    points
}
