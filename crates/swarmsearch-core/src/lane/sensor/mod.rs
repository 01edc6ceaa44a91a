//! The target sensor: cookie-cutter detection within a radius (II.D; srh_tg) or a graded law
//! (graded.rs, issue #26), and classification with a probability of correct classification
//! (II.D; cl_pr); its section of the scenario (spec.rs), its rules, and its bound on the seconds
//! a straight run is certainly quiet.

pub mod clutter;
pub mod graded;
pub mod spec;
pub mod table;

use crate::common::bits::has_bit;
use crate::common::geometry::floor;
use crate::common::rng::Stream;
use crate::lane::area::BOUND_EPS;
use crate::lane::spec::{Memory, NtoPass, OnDetection, Scenario};
use crate::lane::world::{Board, Field};
use graded::Graded;

/// How the sensor detects a target in range.
#[derive(Debug, Clone, PartialEq)]
pub enum SensorLaw {
    /// Within the radius `r`, with probability `detection_p` per encounter (the thesis).
    Definite,
    /// A detection rate drawn per sub-step within `r`, the law's range (graded.rs): the
    /// inverse-cube law or a tabulated lateral range curve's (table.rs).
    Graded(Graded),
}

/// The target sensor's rules (sensor, and the memory of targets.memory).
#[derive(Debug, Clone)]
pub struct SensorRules {
    /// Sensor radius with the program's tolerance (srh_tg: tg_sensor + 0.000005); with a graded
    /// law its range (`max_range_m`): no target farther is a candidate.
    pub r: f64,
    pub law: SensorLaw,
    /// The radius of the swept disc that coverage maps draw: r, or a graded law's W / 2.
    pub footprint_r: f64,
    /// The probability that a clutter object is called TO (lane/sensor/spec.rs).
    pub clutter_to_p: f64,
    pub detection_p: f64,
    pub pcc: f64,
    pub classify_s: u32,
    pub report_s: u32,
    pub nto_pass: NtoPass,
    pub nto_pass_s: u32,
    pub on_detection: OnDetection,
    pub memory: Memory,
}

impl SensorRules {
    pub fn new(sc: &Scenario) -> SensorRules {
        let s = &sc.sensor;
        let (r, law, footprint_r) = match s.detection {
            spec::Detection::Definite => (s.target_radius_m + 5e-6, SensorLaw::Definite, s.target_radius_m + 5e-6),
            spec::Detection::InverseCube => {
                let law = Graded::inverse_cube(s.sweep_width_m, s.max_range_m, sc.fleet.search_speed_mps, sc.substeps());
                (s.max_range_m, SensorLaw::Graded(law), s.sweep_width_m / 2.0)
            }
            spec::Detection::Table => {
                let points = s.lateral_range_m.as_deref().unwrap_or(&[[0.0, 0.0], [1.0, 0.0]]);
                let law = table::law(points, sc.fleet.search_speed_mps, sc.substeps());
                (law.range, SensorLaw::Graded(law), s.table_width() / 2.0)
            }
        };
        SensorRules {
            r,
            law,
            footprint_r,
            clutter_to_p: s.clutter_to(),
            detection_p: sc.sensor.detection_p,
            pcc: sc.sensor.pcc,
            classify_s: sc.sensor.classify_s,
            report_s: sc.sensor.report_s,
            nto_pass: sc.sensor.nto_pass,
            nto_pass_s: sc.sensor.nto_pass_s,
            on_detection: sc.sensor.on_detection,
            // counting in passing: a target called TO leaves everyone's search (detection removes it)
            memory: match if sc.sensor.on_detection == OnDetection::Count { Memory::Fleet } else { sc.targets.memory } {
                // the fleet's calls become each vehicle's view when communication is limited
                Memory::Fleet if sc.comms.limited() => Memory::Linked,
                m => m,
            },
        }
    }

    /// The quick test of the quiet-run bound (lane/events/quiet.rs): whether a target may come
    /// within range on a straight run of length `reach` from a point `nearest` (a lower bound)
    /// from every target.
    #[inline]
    pub fn may_sense_within(&self, nearest: f64, reach: f64) -> bool {
        nearest - self.r <= reach
    }

    /// The seconds certainly quiet for the target sensor (at most; as a float, to be taken as a
    /// bound's minimum) on a straight run at `speed` from a point `nearest` from every target:
    /// the sensing position of the last (after one move fewer) is out of range of every target.
    #[inline]
    pub fn quiet_s(&self, nearest: f64, speed: f64) -> f64 {
        1.0 + floor((nearest - self.r - BOUND_EPS) / speed)
    }
}

/// Key of the graded sensor's detection stream (forked from the replication's without advancing
/// it, so a definite sensor's scenario draws what it always drew).
const DETECT: u64 = 0x0026_DE7E_C700_0026;

/// The replication's detection stream: a graded law's own, None for the definite sensor.
pub fn detection_stream(rules: &SensorRules, rng: &Stream) -> Option<Stream> {
    matches!(rules.law, SensorLaw::Graded(_)).then(|| rng.fork(DETECT))
}

/// A classification's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// Threat object: report, then turn away.
    To,
    /// Non-threat object: pass through it.
    Nto,
}

/// What a vehicle must not detect now: the object it is passing (trafic 5), one it just failed to
/// detect (detection p < 1), and what its memory holds.
#[derive(Debug, Clone, Copy)]
pub struct Ignore<'a> {
    pub passing: Option<u32>,
    pub missed: Option<u32>,
    pub known: &'a [u64],
}

/// The nearest target in range that the vehicle may detect (ties: lowest index), honouring memory.
pub fn nearest(field: &Field, board: &Board, rules: &SensorRules, x: f64, y: f64, ig: Ignore) -> Option<u32> {
    field.target_grid.nearest(x, y, rules.r, |t| eligible(board, rules, ig, t)).map(|(t, _)| t)
}

/// The distance from (x, y) to the nearest target the vehicle may detect now, if under
/// `radius`, else `radius`: a quiet-run bound sharper than the clearance map's (which counts
/// every target and is capped). What the memory holds it keeps, so a target ineligible now
/// stays so through the run.
#[inline]
pub fn eligible_clearance(field: &Field, board: &Board, rules: &SensorRules, (x, y): (f64, f64), ig: Ignore, radius: f64) -> f64 {
    match field.coarse_grid.nearest(x, y, radius, |t| eligible(board, rules, ig, t)) {
        Some((_, d2)) => d2.sqrt(),
        None => radius,
    }
}

/// Whether target `t` may be detected now: not the object passed, not one just missed, not one
/// the memory holds.
#[inline]
pub(crate) fn eligible(board: &Board, rules: &SensorRules, ig: Ignore, t: u32) -> bool {
    Some(t) != ig.passing
        && Some(t) != ig.missed
        && match rules.memory {
            Memory::None => true,
            Memory::Vehicle | Memory::Linked => !has_bit(ig.known, t),
            Memory::Fleet => !board.reported[t as usize],
        }
}

/// The detection roll of a target in range: detected with probability `detection_p` per
/// encounter (no draw when it is 1: the program's sensor).
#[inline]
pub fn detected(rules: &SensorRules, rng: &mut Stream) -> bool {
    if rules.detection_p < 1.0 && !rng.chance(rules.detection_p) {
        return false;
    }
    true
}

/// Whether the target is still within `r` of (x, y).
pub fn within(field: &Field, t: u32, x: f64, y: f64, r: f64) -> bool {
    let tg = &field.targets[t as usize];
    (tg.x - x).powi(2) + (tg.y - y).powi(2) < r * r
}

/// Classify target `t`: correct with probability PCC (cl_pr: drand48() <= tg_pcc). Counts the
/// encounter and its outcome, marks a threat identified on its first TO and a non-threat's TO as a
/// false alarm.
pub fn classify(t: u32, field: &Field, board: &mut Board, rules: &SensorRules, rng: &mut Stream) -> Call {
    let i = t as usize;
    let threat = field.targets[i].threat;
    board.encounters[i] += 1;
    // clutter (issue #26): called TO with its own probability, never a threat
    let correct = if field.is_clutter(t) { !rng.chance(rules.clutter_to_p) } else { rng.chance(rules.pcc) };
    if threat == correct {
        board.to[i] += 1;
        board.reported[i] = true;
        if !threat {
            board.false_alarms += 1;
        } else {
            board.identify(i);
        }
        Call::To
    } else {
        board.nto[i] += 1;
        Call::Nto
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lane::rules::Rules;
    use crate::lane::lane::Lane;
    use crate::lane::spec::Scenario;
    use crate::lane::spec::targets::Target;

    #[test]
    fn classification_frequency_matches_pcc() {
        // 20 000 classifications of a threat and of a non-threat at PCC 0.6: the TO frequency is
        // within 3 binomial standard errors of 0.6 and of 0.4.
        let sc = Scenario::thesis_default();
        let rules = Rules::new(&sc);
        let targets = vec![Target { x: 1.0, y: 1.0, threat: true }, Target { x: 5.0, y: 1.0, threat: false }];
        let field = Field::new(Lane::of(&sc), targets, rules.sensor.r);
        let mut board = Board::new(2);
        let mut rng = Stream::new(7, 0);
        let n = 20_000;
        for _ in 0..n {
            classify(0, &field, &mut board, &rules.sensor, &mut rng);
            classify(1, &field, &mut board, &rules.sensor, &mut rng);
        }
        let se = (0.6f64 * 0.4 / n as f64).sqrt();
        let f_threat = board.to[0] as f64 / n as f64;
        let f_false = board.to[1] as f64 / n as f64;
        assert!((f_threat - 0.6).abs() < 3.0 * se, "{f_threat}");
        assert!((f_false - 0.4).abs() < 3.0 * se, "{f_false}");
        assert_eq!(board.encounters[0], n);
        assert_eq!(board.to[0] + board.nto[0], n);
        assert_eq!(board.identified_count, 1);
        assert_eq!(board.false_alarms, board.to[1]);
    }
}
