//! The tracked and steered vehicles' moves (`Kinematics::advance`) of `LANES` vehicles at once,
//! one move a lane (`Kinematics::advance_each`): the operations of `advance`'s loop without calls
//! on each lane's values (the steered model's atan and tan: arctan.rs), its branches made
//! selects, and the sines and cosines of every step together as `advance` computes them
//! (`math::sin_cos_each`), so the same bits. A lane whose values leave that loop's common path
//! (a heading or command beyond what keeps every wrap in `wrap_near`'s range; the tracked
//! model's half track-speed difference not normal; the steered one's atan or tan argument out of
//! its inlined copy's range, or no speed) gives None: its move is left to `advance`.
//!
//! Where `advance` leaves out an operation that changes no bit, the lanes make it: the gain's
//! `k e` (1 e is e), the slip's `v (1 - slip)` (v 1 is v), the compass's `psi + err` (psi + 0
//! is psi but for psi = -0, and psi_com - 0 is psi_com + 0 but for psi_com = -0, which `advance`
//! gives the addition too). The steered response's memo of its last rate command (`Steered`)
//! returns what it would compute again, so the lanes compute it each step.

use super::{arctan, Lane, Mask, LANES};
use crate::common::kinematics::{Kinematics, Pose, STEPS};
use crate::common::math;
use crate::common::moves::Move;
use std::f64::consts::{PI, TAU};

/// Euler steps of a move.
const N: usize = STEPS as usize;

/// A kinematic model's response in lanes: `respond.rs`'s `near` each lane.
pub(crate) trait Law: Copy {
    /// The lanes where every step's turn r h is within 3 rad (so that `psi + r h` is in
    /// `wrap_near`'s range) and the response is the model's at speed `u` (`Kinematics::advance`'s
    /// choice of `Respond`).
    fn turns_near<L: Lane>(&self, u: L, h: L) -> L::Mask;
    /// The forward speed and heading rate at speed `u` for rate command `r_com`, and the lanes
    /// where `near` is Some.
    fn respond<L: Lane>(&self, u: L, r_com: L) -> (L, L, L::Mask);
}

/// The tracked model's constants, as `respond::Tracked` hoists them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TrackedLaw {
    /// The rate limit, rad/s.
    max_rate: f64,
    /// The track width D, m, and half of it (`0.5 * D`).
    d: f64,
    half_d: f64,
    /// The share of its command a track delivers (1 - slip).
    s: f64,
}

impl TrackedLaw {
    pub(crate) fn of(k: &Kinematics) -> TrackedLaw {
        TrackedLaw { max_rate: k.max_rate, d: k.track_width, half_d: 0.5 * k.track_width, s: 1.0 - k.slip }
    }
}

impl Law for TrackedLaw {
    #[inline(always)]
    fn turns_near<L: Lane>(&self, _: L, h: L) -> L::Mask {
        // (|r| is the limit at most)
        (L::splat(self.max_rate) * h).lt(L::splat(3.0))
    }

    #[inline(always)]
    fn respond<L: Lane>(&self, u: L, r_com: L) -> (L, L, L::Mask) {
        // `Tracked::near`: the tracks' speeds (d r / 2 normal), the forward solution
        let half = L::splat(self.half_d) * r_com;
        let normal = half.abs().ge(L::splat(4.5e-308));
        let s = L::splat(self.s);
        let (vl, vr) = ((u - half) * s, (u + half) * s);
        ((vl + vr) / L::splat(2.0), (vr - vl) / L::splat(self.d), normal)
    }
}

/// The steered model's constants, as `respond::Steered` hoists them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SteeredLaw {
    /// The wheelbase L, m, and half of it (`0.5 * L`).
    l: f64,
    half_l: f64,
    /// The steering limit, rad.
    max_steer: f64,
}

impl SteeredLaw {
    pub(crate) fn of(k: &Kinematics) -> SteeredLaw {
        SteeredLaw { l: k.wheelbase, half_l: 0.5 * k.wheelbase, max_steer: k.max_steer }
    }
}

impl Law for SteeredLaw {
    #[inline(always)]
    fn turns_near<L: Lane>(&self, u: L, h: L) -> L::Mask {
        // |r| = u tan(beta) / (L / 2) at most, tan beta below 0.8 where `tan_near` is Some;
        // `Steered` is the response at u > 0 only
        let zero = L::splat(0.0);
        zero.lt(u).and((u * h * L::splat(0.8) / L::splat(self.half_l)).lt(L::splat(3.0)))
    }

    #[inline(always)]
    fn respond<L: Lane>(&self, u: L, r_com: L) -> (L, L, L::Mask) {
        // `Steered::near`: the steering angle within its limit, the rate U / R
        let (beta, atan_ok) = arctan::atan_near(L::splat(self.l) * r_com / (L::splat(2.0) * u));
        let (tan, tan_ok) = arctan::tan_near(within(beta, L::splat(self.max_steer)));
        (u, u / (L::splat(self.half_l) / tan), atan_ok.and(tan_ok))
    }
}

/// `x` within +-`max` as `advance`'s limits take it (`if |x| <= max { x } else { x.clamp(-max,
/// max) }`), each lane: x, else the limit of its sign.
#[inline(always)]
fn within<L: Lane>(x: L, max: L) -> L {
    let zero = L::splat(0.0);
    L::select(max.ge(x.abs()), x, L::select(x.lt(zero), zero - max, max))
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

/// The ends of the `moves` of `kin`, its response `law`, one a lane: each the pose `Kinematics::advance` computes
/// for it, or None where it leaves the common path. Each lane steps the heading's
/// recurrence through all `N` steps: where `advance` finds the heading settled (a step leaves its
/// bits unchanged) and repeats the last step's displacement, the lane's later steps repeat that
/// step's operations on the same values, so the same bits.
#[inline(always)]
pub(crate) fn ends_with<L: Lane, R: Law>(kin: &Kinematics, law: &R, moves: &[Move; LANES], steps: &mut Steps) -> [Option<Pose>; LANES] {
    let column = |f: fn(&Move) -> f64| -> [f64; LANES] { std::array::from_fn(|i| f(&moves[i])) };
    let (psi_com, err, u_com) = (column(|m| m.psi_com), column(|m| m.err), column(|m| m.u_com));
    let h = column(|m| m.dt / STEPS as f64);
    let Steps { psis, us, sin, cos } = steps;
    let (mut psi_end, mut fine) = (column(|m| m.psi), [0.0; LANES]);
    let (k, max, pi) = (L::splat(kin.k), L::splat(kin.max_rate), L::splat(PI));
    for i in (0..LANES).step_by(L::WIDTH) {
        let (psi_com, err, u, h) = (L::load(&psi_com, i), L::load(&err, i), L::load(&u_com, i), L::load(&h, i));
        let mut psi = L::load(&psi_end, i);
        // Every wrap below is of an angle in (-2 pi, 4 pi) (`wrap_near`'s Some): a heading
        // within [-pi, pi] (the first, then wraps); psi_com - psi - err, a command less the
        // compass error's size above -pi and plus it below 3 pi (by 1e-3, for rounding);
        // psi + r h, a step's turn r h within 3 (`turns_near`).
        let wrong = err.abs();
        let ok_com = L::splat(1e-3 - PI).lt(psi_com - wrong).and((psi_com + wrong).lt(L::splat(3.0 * PI - 1e-3)));
        let mut ok = pi.ge(psi.abs()).and(ok_com).and(law.turns_near(u, h));
        for j in 0..N {
            psi.store(psis, j * LANES + i);
            // the rate command (`limited`)
            let r_com = within(k * wrap_near(psi_com - (psi + err)), max);
            let (fwd, r, near) = law.respond(u, r_com);
            ok = ok.and(near);
            fwd.store(us, j * LANES + i);
            psi = wrap_near(psi + r * h);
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
