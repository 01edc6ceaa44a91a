//! The tracked and steered vehicles' moves of the coming second, computed together (issue #24):
//! at the start of each second, before any vehicle is served, the move each searching vehicle
//! would make if it goes on as it is (`Vehicle::coming_move`) is computed in lanes, eight
//! vehicles at once (`Kinematics::advance_each`), and its end kept by the vehicle. Its move then takes that end
//! where the move's inputs are the ones predicted, bit for bit (lane/motion/dynamics.rs), else
//! computes its own (a turn, a stop, a yield change them). A move's end is a pure function of its
//! inputs, so results are bit-identical (`tests/stepping.rs` against `Stepping::Plain`, which
//! never computes ahead).

use crate::common::kinematics::Kinematics;
use crate::common::lanes::{euler::Steps, LANES};
use crate::common::moves::Move;
use crate::lane::rules::Rules;
use crate::lane::vehicle::Vehicle;

/// Whether a replication's moves are computed ahead: the tracked or steered model where lanes go
/// four to an instruction.
pub fn on(rules: &Rules) -> bool {
    rules.motion.dynamic && rules.motion.kinematics.advances_each()
}

/// Compute and keep the ends of the fleet's coming moves (`steps`: the batches' working arrays).
pub fn predict(fleet: &mut [Vehicle], rules: &Rules, steps: &mut Steps) {
    let kin = &rules.motion.kinematics;
    let (mut moves, mut who, mut k) = ([Move::default(); LANES], [0; LANES], 0);
    for i in 0..fleet.len() {
        let Some(m) = fleet[i].coming_move(rules) else { continue };
        (moves[k], who[k]) = (m, i);
        k += 1;
        if k == LANES {
            keep(fleet, kin, &moves, &who, steps);
            k = 0;
        }
    }
    if k > 0 {
        keep(fleet, kin, &moves, &who[..k], steps);
    }
}

/// The ends of `moves` kept by the vehicles `who` (the first `who.len()` moves; the rest, left
/// over from the batch before, are computed and dropped).
fn keep(fleet: &mut [Vehicle], kin: &Kinematics, moves: &[Move; LANES], who: &[usize], steps: &mut Steps) {
    let Some(ends) = kin.advance_each(moves, steps) else { return };
    for (l, &i) in who.iter().enumerate() {
        if let (Some(end), Some(d)) = (ends[l], fleet[i].dynamics.as_mut()) {
            d.ahead.keep(&moves[l], end);
        }
    }
}
