//! The tracked vehicle's moves (`Kinematics::advance`) of `LANES` vehicles at once, one move a
//! lane (`Kinematics::advance_each`): the operations of `advance`'s loop without calls on each
//! lane's values, its branches made selects, and the sines and cosines of every step together
//! as `advance` computes them (`math::sin_cos_each`), so the same bits. A lane whose values
//! leave that loop's common path (a heading or command beyond what keeps every wrap in
//! `wrap_near`'s range, a half track-speed difference that is not normal) gives None: its move
//! is left to `advance`.
//!
//! Where `advance` leaves out an operation that changes no bit, the lanes make it: the gain's
//! `k e` (1 e is e), the slip's `v (1 - slip)` (v 1 is v), the compass's `psi + err` (psi + 0
//! is psi but for psi = -0, and psi_com - 0 is psi_com + 0 but for psi_com = -0, which `advance`
//! gives the addition too).

use super::{Lane, Mask, LANES};
use crate::common::kinematics::{Pose, STEPS};
use crate::common::math;
use crate::common::moves::Move;
use std::f64::consts::{PI, TAU};

/// Euler steps of a move.
const N: usize = STEPS as usize;

/// The tracked model's constants for `tracked_with` (`Kinematics`' and `respond::Tracked`'s).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TrackedLaw {
    /// The heading gain, 1/s.
    pub k: f64,
    /// The rate limit, rad/s.
    pub max_rate: f64,
    /// The track width D, m, and half of it (`0.5 * D`, as `Tracked` computes it).
    pub d: f64,
    pub half_d: f64,
    /// The share of its command a track delivers (1 - slip).
    pub s: f64,
}

/// `kinematics::wrap_near` each lane for a in (-2 pi, 4 pi) (where it is Some), its branches
/// made selects: [0, pi] is its own; (pi, 4 pi) and (-2 pi, 0) are a -+ tau, less tau again
/// above pi.
#[inline(always)]
fn wrap_near<L: Lane>(a: L) -> L {
    let up = a.ge(L::splat(0.0));
    let w = a + L::select(up, L::splat(-TAU), L::splat(TAU));
    let w = L::select(L::splat(PI).lt(w), w - L::splat(TAU), w);
    L::select(up.and(L::splat(PI).ge(a)), a, w)
}

/// A batch's working arrays (each step's headings, forward speeds, sines and cosines, eight
/// lanes a step), kept from batch to batch: set up afresh, their zeroing cost 6 % of the
/// batch.
#[derive(Debug, Clone)]
pub struct Steps {
    psis: [f64; N * LANES],
    us: [f64; N * LANES],
    sin: [f64; N * LANES],
    cos: [f64; N * LANES],
}

impl Default for Steps {
    fn default() -> Steps {
        Steps { psis: [0.0; N * LANES], us: [0.0; N * LANES], sin: [0.0; N * LANES], cos: [0.0; N * LANES] }
    }
}

/// The ends of the tracked model's `moves`, one a lane: each the pose `Kinematics::advance`
/// computes for it, or None where it leaves the common path. Each lane steps the heading's
/// recurrence through all `N` steps: where `advance` finds the heading settled (a step leaves its
/// bits unchanged) and repeats the last step's displacement, the lane's later steps repeat that
/// step's operations on the same values, so the same bits.
#[inline(always)]
pub(crate) fn tracked_with<L: Lane>(law: &TrackedLaw, moves: &[Move; LANES], steps: &mut Steps) -> [Option<Pose>; LANES] {
    let column = |f: fn(&Move) -> f64| -> [f64; LANES] { std::array::from_fn(|i| f(&moves[i])) };
    let (psi_com, err, u_com) = (column(|m| m.psi_com), column(|m| m.err), column(|m| m.u_com));
    let h = column(|m| m.dt / STEPS as f64);
    let Steps { psis, us, sin, cos } = steps;
    let (mut psi_end, mut fine) = (column(|m| m.psi), [0.0; LANES]);
    let (k, max, d, half_d, s) = (L::splat(law.k), L::splat(law.max_rate), L::splat(law.d), L::splat(law.half_d), L::splat(law.s));
    let (zero, two, pi) = (L::splat(0.0), L::splat(2.0), L::splat(PI));
    for i in (0..LANES).step_by(L::WIDTH) {
        let (psi_com, err, u, h) = (L::load(&psi_com, i), L::load(&err, i), L::load(&u_com, i), L::load(&h, i));
        let mut psi = L::load(&psi_end, i);
        // Every wrap below is of an angle in (-2 pi, 4 pi) (`wrap_near`'s Some): a heading
        // within [-pi, pi] (the first, then wraps); psi_com - psi - err, a command less the
        // compass error's size above -pi and plus it below 3 pi (by 1e-3, for rounding);
        // psi + r h, a step's turn r h within 3 (|r| is the limit at most).
        let wrong = err.abs();
        let ok_com = L::splat(1e-3 - PI).lt(psi_com - wrong).and((psi_com + wrong).lt(L::splat(3.0 * PI - 1e-3)));
        let mut ok = pi.ge(psi.abs()).and(ok_com).and((max * h).lt(L::splat(3.0)));
        for j in 0..N {
            psi.store(psis, j * LANES + i);
            let r_com = k * wrap_near(psi_com - (psi + err));
            // `limited`: within the limit, else the limit of its sign
            let r_com = L::select(max.ge(r_com.abs()), r_com, L::select(r_com.lt(zero), zero - max, max));
            // `Tracked::near`: the tracks' speeds (d r / 2 normal), the forward solution
            let half = half_d * r_com;
            ok = ok.and(half.abs().ge(L::splat(4.5e-308)));
            let (vl, vr) = ((u - half) * s, (u + half) * s);
            ((vl + vr) / two).store(us, j * LANES + i);
            psi = wrap_near(psi + (vr - vl) / d * h);
        }
        psi.store(&mut psi_end, i);
        L::one_where(ok).store(&mut fine, i);
    }
    // the displacements: the sines and cosines of every step's heading as `advance` computes
    // them (common/trig.rs), a step's eight at a time (one loop over all eighty cost 20 % more:
    // its constants no longer fit the registers), the displacements added in the steps' order
    for ((x, s), c) in psis.chunks_exact(LANES).zip(sin.chunks_exact_mut(LANES)).zip(cos.chunks_exact_mut(LANES)) {
        math::sin_cos_each::<LANES>(x.try_into().unwrap(), s.try_into().unwrap(), c.try_into().unwrap());
    }
    let (mut x, mut y) = (column(|m| m.x), column(|m| m.y));
    for j in 0..N {
        for i in (0..LANES).step_by(L::WIDTH) {
            let (u, h, at) = (L::load(us, j * LANES + i), L::load(&h, i), j * LANES + i);
            (L::load(&x, i) + u * L::load(cos, at) * h).store(&mut x, i);
            (L::load(&y, i) + u * L::load(sin, at) * h).store(&mut y, i);
        }
    }
    std::array::from_fn(|l| (fine[l] != 0.0).then_some(Pose { x: x[l], y: y[l], psi: psi_end[l] }))
}
