//! The target sensor: cookie-cutter detection within a radius (II.D; srh_tg) and classification
//! with a probability of correct classification (II.D; cl_pr).

use crate::common::bits::has_bit;
use crate::common::rng::Stream;
use crate::lane::rules::Rules;
use crate::lane::spec::Memory;
use crate::lane::world::{Board, Field};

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
pub fn nearest(field: &Field, board: &Board, rules: &Rules, x: f64, y: f64, ig: Ignore) -> Option<u32> {
    let memory = rules.memory;
    field
        .target_grid
        .nearest(x, y, rules.sensor_r, |t| {
            Some(t) != ig.passing
                && Some(t) != ig.missed
                && match memory {
                    Memory::None => true,
                    Memory::Vehicle => !has_bit(ig.known, t),
                    Memory::Fleet => !board.reported[t as usize],
                }
        })
        .map(|(t, _)| t)
}

/// Whether the target is still within `r` of (x, y).
pub fn within(field: &Field, t: u32, x: f64, y: f64, r: f64) -> bool {
    let tg = &field.targets[t as usize];
    (tg.x - x).powi(2) + (tg.y - y).powi(2) < r * r
}

/// Classify target `t`: correct with probability PCC (cl_pr: drand48() <= tg_pcc). Counts the
/// encounter and its outcome, marks a threat identified on its first TO and a non-threat's TO as a
/// false alarm.
pub fn classify(t: u32, field: &Field, board: &mut Board, rules: &Rules, rng: &mut Stream) -> Call {
    let i = t as usize;
    let threat = field.targets[i].threat;
    board.encounters[i] += 1;
    let correct = rng.chance(rules.pcc);
    if threat == correct {
        board.to[i] += 1;
        board.reported[i] = true;
        if !threat {
            board.false_alarms += 1;
        } else if !board.identified[i] {
            board.identified[i] = true;
            board.identified_count += 1;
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
    use crate::lane::zones::Lane;
    use crate::lane::spec::Scenario;
    use crate::lane::spec::targets::Target;

    #[test]
    fn classification_frequency_matches_pcc() {
        // 20 000 classifications of a threat and of a non-threat at PCC 0.6: the TO frequency is
        // within 3 binomial standard errors of 0.6 and of 0.4.
        let sc = Scenario::thesis_default();
        let rules = Rules::new(&sc);
        let targets = vec![Target { x: 1.0, y: 1.0, threat: true }, Target { x: 5.0, y: 1.0, threat: false }];
        let field = Field::new(Lane::of(&sc), targets, rules.sensor_r);
        let mut board = Board::new(2);
        let mut rng = Stream::new(7, 0);
        let n = 20_000;
        for _ in 0..n {
            classify(0, &field, &mut board, &rules, &mut rng);
            classify(1, &field, &mut board, &rules, &mut rng);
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
