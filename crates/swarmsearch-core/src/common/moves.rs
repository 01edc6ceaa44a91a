//! A controlled move's inputs (`Kinematics::advance`'s), and a vehicle's move computed ahead of
//! it: several vehicles' moves at once, in lanes (`Kinematics::advance_each`, lanes/euler.rs),
//! each kept by its vehicle, keyed on the move's inputs' bits, until the move asks for it
//! (`Ahead`). A move's end is a pure function of those inputs, so one kept is the one the move
//! would compute: no model state.

use crate::common::kinematics::Pose;

/// A controlled move's inputs: where it starts (the true heading `psi`), the commanded heading,
/// the compass error, the commanded speed and the duration.
#[derive(Debug, Clone, Copy, Default)]
pub struct Move {
    pub x: f64,
    pub y: f64,
    pub psi: f64,
    pub psi_com: f64,
    pub err: f64,
    pub u_com: f64,
    pub dt: f64,
}

impl Move {
    #[inline(always)]
    fn bits(&self) -> [u64; 7] {
        [self.x, self.y, self.psi, self.psi_com, self.err, self.u_com, self.dt].map(f64::to_bits)
    }
}

/// A vehicle's move computed ahead: its end, and the move it is for.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ahead {
    key: Option<[u64; 7]>,
    end: (f64, f64, f64),
}

impl Ahead {
    /// Keep `end`, the end of move `m`.
    #[inline]
    pub fn keep(&mut self, m: &Move, end: Pose) {
        self.key = Some(m.bits());
        self.end = (end.x, end.y, end.psi);
    }

    /// The end kept, if it is move `m`'s (the same inputs' bits).
    #[inline(always)]
    pub fn of(&self, m: &Move) -> Option<Pose> {
        let (k, b) = (self.key.as_ref()?, m.bits());
        // (each word's difference or'ed: no call to compare the arrays, no branch a word)
        let differ = (k[0] ^ b[0]) | (k[1] ^ b[1]) | (k[2] ^ b[2]) | (k[3] ^ b[3]) | (k[4] ^ b[4]) | (k[5] ^ b[5]) | (k[6] ^ b[6]);
        (differ == 0).then_some(Pose { x: self.end.0, y: self.end.1, psi: self.end.2 })
    }
}
