//! Vehicle kinematics (chapter IV, Figs. 4.1 and 4.2).
//!
//! * `ideal`: constant speed, instant turns (what the thesis's program does; the default).
//! * `tracked`: differential drive. The control law commands a heading rate proportional to the
//!   heading error, r_com = K (psi_com - psi_measured), limited to a maximum rate; inverse
//!   kinematics gives the track speeds v_l = u_com - D r_com / 2, v_r = u_com + D r_com / 2
//!   (the thesis writes wheel rates w = 2 u/d -+ D r/d with d the wheel half-diameter; its printed
//!   pair has both signs alike, a typo); each track delivers (1 - slip) of its commanded speed;
//!   the forward solution u = (v_l + v_r) / 2, r = (v_r - v_l) / D, then
//!   X += u cos(psi) dt, Y += u sin(psi) dt, psi += r dt (Euler, as printed).
//! * `steered`: the Draper vehicle of Fig. 4.2, r = U / R with R = L / (2 tan beta): the
//!   commanded rate sets the steering angle beta = atan(L r_com / (2 U)), limited to
//!   +-max_steer, so the tightest turn has radius L / (2 tan beta_max).
//!
//! Pure functions on plain state (`Pose`); the lane's vehicles drive through them in
//! `lane/motion/dynamics.rs`. The continuous model is integrated with `STEPS` fixed Euler steps per move (deterministic).

use crate::common::lanes::euler::{SteeredLaw, Steps, TrackedLaw};
use crate::common::lanes::{self, LANES};
use crate::common::math;
use crate::common::moves::Move;
use crate::common::respond::{AsWritten, Respond, Steered, Tracked};
use crate::common::geometry::Heading;
use serde::Serialize;

/// Euler steps per move (per sub-step of the 1-s step).
pub const STEPS: u32 = 10;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum KinModel {
    Ideal,
    Tracked,
    Steered,
}

/// The `[kinematics]` section.
#[derive(Debug, Clone, Serialize)]
pub struct KinematicsSpec {
    pub model: KinModel,
    /// K of r_com = K (psi_com - psi), 1/s.
    pub heading_gain_per_s: f64,
    /// Limit on the commanded heading rate (tracked and steered), deg/s.
    pub max_heading_rate_deg_s: f64,
    /// Track separation D, m.
    pub track_width_m: f64,
    /// Fractional track slip: each track delivers (1 - slip) of its commanded speed.
    pub track_slip: f64,
    /// Wheelbase L of the steered vehicle, m.
    pub wheelbase_m: f64,
    pub max_steer_deg: f64,
}

/// Compiled kinematics constants (SI, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    pub model: KinModel,
    pub k: f64,
    pub max_rate: f64,
    pub track_width: f64,
    pub slip: f64,
    pub wheelbase: f64,
    pub max_steer: f64,
}

/// A pose: position and true heading psi (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub psi: f64,
}

/// What a vehicle's controller last computed from an unchanged input, so that it is not computed
/// again: the commanded heading's angle (`Heading::angle`, an atan2) and the sine and cosine of
/// the true heading. Keyed on the inputs' bits, so a hit returns exactly what the call would;
/// no model state.
#[derive(Debug, Clone, Copy, Default)]
pub struct Memo {
    command: Option<(u64, u64)>,
    angle: f64,
    psi: Option<u64>,
    sin: f64,
    cos: f64,
}

impl Memo {
    /// `h.angle()`.
    #[inline]
    pub fn angle(&mut self, h: Heading) -> f64 {
        let key = Some((h.x.to_bits(), h.y.to_bits()));
        if self.command != key {
            self.command = key;
            self.angle = h.angle();
        }
        self.angle
    }

    /// `math::sin_cos(psi)`.
    #[inline]
    pub fn sin_cos(&mut self, psi: f64) -> (f64, f64) {
        if self.psi != Some(psi.to_bits()) {
            self.psi = Some(psi.to_bits());
            (self.sin, self.cos) = math::sin_cos(psi);
        }
        (self.sin, self.cos)
    }

    /// `Heading::from_angle(psi)`, from the sine and cosine kept if they are psi's.
    #[inline]
    pub fn heading(&self, psi: f64) -> Heading {
        if self.psi == Some(psi.to_bits()) {
            Heading { x: self.cos, y: self.sin }
        } else {
            Heading::from_angle(psi)
        }
    }
}

/// Wrap an angle to (-pi, pi].
#[inline]
pub fn wrap(a: f64) -> f64 {
    match wrap_near(a) {
        Some(w) => w,
        None => wrap_beyond(a),
    }
}

/// `wrap(a)` for a in (-2 pi, 2 tau), without a call: else None.
#[inline(always)]
fn wrap_near(a: f64) -> Option<f64> {
    // Branches, not selects, keep this off the heading's chain of Euler steps: [0, pi] is its own
    // wrap; (pi, tau), [tau, 2 tau) and (-tau, 0), with them the heading's range and the rate
    // error's (-pi, 3 pi), get what wrap_beyond computes for them (its r, less tau above pi);
    // the rest goes there.
    use std::f64::consts::{PI, TAU};
    if a >= 0.0 {
        if a <= PI {
            return Some(a);
        }
        if a < TAU {
            return Some(a - TAU);
        }
        if a < 2.0 * TAU {
            // (a - tau, exact, is wrap_beyond's r)
            let w = a - TAU;
            return Some(if w > PI { w - TAU } else { w });
        }
    } else if a > -TAU {
        let w = a + TAU;
        return Some(if w > PI { w - TAU } else { w });
    }
    None
}

/// `wrap` outside [0, pi] (and of NaN).
#[inline(never)]
fn wrap_beyond(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    // rem_euclid(a, t) is r = fmod(a, t), plus t when r < 0. fmod is exact: a itself for |a| < t,
    // and a -+ t for t <= |a| < 2 t (exact by Sterbenz's lemma; a = -t is left to fmod, whose
    // -0 the subtraction would make +0). So the call is needed only beyond: the same bits.
    let r = if a.abs() < t {
        a
    } else if a.abs() < 2.0 * t && a != -t {
        a - t.copysign(a)
    } else {
        a % t
    };
    let mut w = if r < 0.0 { r + t } else { r };
    if w > std::f64::consts::PI {
        w -= t;
    }
    w
}

/// Inverse kinematics: left and right track speeds for forward speed u and heading rate r.
pub fn track_speeds(u: f64, r: f64, d: f64) -> (f64, f64) {
    (u - d * r / 2.0, u + d * r / 2.0)
}

/// Forward solution: forward speed and heading rate from the track speeds.
pub fn forward(vl: f64, vr: f64, d: f64) -> (f64, f64) {
    ((vl + vr) / 2.0, (vr - vl) / d)
}

/// Turning radius of the steered vehicle at steering angle beta (Fig. 4.2: R = L / (2 tan beta)).
pub fn turning_radius(wheelbase: f64, beta: f64) -> f64 {
    wheelbase / (2.0 * math::tan(beta))
}

/// `r.clamp(-max, max)`, out of line.
#[cold]
#[inline(never)]
pub(crate) fn limit(r: f64, max: f64) -> f64 {
    r.clamp(-max, max)
}

/// `track_speeds`' d r / 2 as written (for the tiny and odd values of `response`).
#[cold]
#[inline(never)]
pub(crate) fn half_slow(d: f64, r: f64) -> f64 {
    d * r / 2.0
}

impl Kinematics {
    pub fn new(s: &KinematicsSpec) -> Kinematics {
        Kinematics {
            model: s.model,
            k: s.heading_gain_per_s,
            max_rate: s.max_heading_rate_deg_s.to_radians(),
            track_width: s.track_width_m,
            slip: s.track_slip,
            wheelbase: s.wheelbase_m,
            max_steer: s.max_steer_deg.to_radians(),
        }
    }

    /// The commanded heading rate: K times the heading error as measured, limited.
    #[inline]
    pub fn rate_command(&self, psi_com: f64, psi_measured: f64) -> f64 {
        self.limited(self.k * wrap(psi_com - psi_measured))
    }

    /// A rate command within the limit.
    #[inline]
    fn limited(&self, r: f64) -> f64 {
        // within the limit (most steps): a branch, not min/max, on the heading's chain (|r| <= max
        // is -max <= r <= max, NaN failing both)
        if r.abs() <= self.max_rate { r } else { limit(r, self.max_rate) }
    }

    /// Actual forward speed and heading rate for commands (u_com, r_com).
    #[inline]
    pub fn response(&self, u_com: f64, r_com: f64) -> (f64, f64) {
        match self.model {
            KinModel::Ideal => (u_com, r_com),
            KinModel::Tracked => {
                let d = self.track_width;
                // track_speeds (u -+ d r / 2), its (d r) / 2 as (d / 2) r: the same bits while
                // that is normal (d >= 1e-3 halves exactly, and so does a normal d r); else as
                // written
                let mut half = 0.5 * d * r_com;
                if half.abs() < 4.5e-308 || half.is_nan() {
                    half = half_slow(d, r_com);
                }
                let (vl, vr) = (u_com - half, u_com + half);
                if self.slip == 0.0 {
                    // each track delivers all of its command: v * 1.0 is v
                    forward(vl, vr, d)
                } else {
                    let s = 1.0 - self.slip;
                    forward(vl * s, vr * s, d)
                }
            }
            KinModel::Steered => {
                if u_com <= 0.0 {
                    return (0.0, 0.0);
                }
                let beta = math::atan(self.wheelbase * r_com / (2.0 * u_com));
                // within the limit (most steps): a branch, not min/max, on the heading's chain
                let beta = if beta >= -self.max_steer && beta <= self.max_steer { beta } else { limit(beta, self.max_steer) };
                // turning_radius L / (2 tan beta) as (L / 2) / tan beta: the same quotient of
                // the same exact values (halving L and doubling tan beta are exact)
                (u_com, u_com / (0.5 * self.wheelbase / math::tan(beta)))
            }
        }
    }

    /// Drive for `dt` seconds at commanded speed `u_com` toward commanded heading `psi_com`, the
    /// compass reading the true heading plus `compass_err`: `STEPS` Euler steps of the forward
    /// solution. (Not for `ideal`, whose turns are instant.)
    ///
    /// Each step is a pure function of the heading (the commands are fixed for the move): a
    /// step that leaves the heading's bits unchanged repeats to the end of the move, so its
    /// displacement is added again without recomputing it; a commanded rate equal to the last
    /// step's (a saturated turn) reuses the last steered response. Operations are skipped only
    /// where they cannot change a bit, and none is reordered on a value: the bits of the plain
    /// loop (tests/kinematics_batch.rs). The sines and cosines, off the heading's chain, are
    /// computed after it, together (`euler`); the transcendental functions are `libm`'s, inlined
    /// (common/trig.rs); on a CPU with AVX the loop is compiled for it (the same IEEE operations).
    pub fn advance(&self, p: Pose, psi_com: f64, compass_err: f64, u_com: f64, dt: f64) -> Pose {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (checked just now)
            return unsafe { self.advance_avx(p, psi_com, compass_err, u_com, dt) };
        }
        self.advance_any(p, psi_com, compass_err, u_com, dt)
    }

    /// `advance` of `LANES` moves at once, one a lane (common/lanes/euler.rs): each the pose
    /// `advance` computes for it, or None where it leaves the lanes' common path. For the
    /// tracked and steered models where lanes go four to an instruction (`advances_each`), else
    /// None. `steps`: the batch's working arrays.
    pub fn advance_each(&self, moves: &[Move; LANES], steps: &mut Steps) -> Option<[Option<Pose>; LANES]> {
        match self.model {
            KinModel::Tracked => lanes::ends(self, &TrackedLaw::of(self), moves, steps),
            KinModel::Steered => lanes::ends(self, &SteeredLaw::of(self), moves, steps),
            KinModel::Ideal => None,
        }
    }

    /// `advance_each` two lanes to an instruction, on any CPU: for tests.
    #[doc(hidden)]
    pub fn advance_each_in_pairs(&self, moves: &[Move; LANES]) -> Option<[Option<Pose>; LANES]> {
        match self.model {
            KinModel::Tracked => Some(lanes::ends_in_pairs(self, &TrackedLaw::of(self), moves)),
            KinModel::Steered => Some(lanes::ends_in_pairs(self, &SteeredLaw::of(self), moves)),
            KinModel::Ideal => None,
        }
    }

    /// Whether `advance_each` computes moves here (the tracked and steered models, lanes four to
    /// an instruction).
    pub fn advances_each(&self) -> bool {
        self.model != KinModel::Ideal && lanes::wide()
    }

    /// `advance` compiled for AVX: the same IEEE operations (no FMA, which Rust never uses for
    /// a * b + c anyway), so the same bits in fewer instructions (three operands, four lanes).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn advance_avx(&self, p: Pose, psi_com: f64, compass_err: f64, u_com: f64, dt: f64) -> Pose {
        self.advance_any(p, psi_com, compass_err, u_com, dt)
    }

    /// `advance` compiled for any CPU of the target (on x86-64 what a CPU without AVX runs):
    /// for tests, which compare it with `advance` on this CPU.
    #[doc(hidden)]
    pub fn advance_baseline(&self, p: Pose, psi_com: f64, compass_err: f64, u_com: f64, dt: f64) -> Pose {
        self.advance_any(p, psi_com, compass_err, u_com, dt)
    }

    /// `advance` for any CPU.
    #[inline(always)]
    fn advance_any(&self, p: Pose, psi_com: f64, compass_err: f64, u_com: f64, dt: f64) -> Pose {
        // With no compass error the measured heading psi + 0 is psi (but for psi = -0, and that
        // changes the heading error only when psi_com is -0 too); a gain of 1 (the default)
        // multiplies by nothing (1 e is e). Each case gets its own loop without those operations.
        let exact = compass_err.to_bits() == 0 && psi_com.to_bits() != (-0.0f64).to_bits();
        match self.model {
            KinModel::Tracked if self.slip == 0.0 => self.by_case(exact, p, psi_com, compass_err, dt, Tracked::<false>::new(self, u_com)),
            KinModel::Tracked => self.by_case(exact, p, psi_com, compass_err, dt, Tracked::<true>::new(self, u_com)),
            KinModel::Steered if u_com > 0.0 => self.by_case(exact, p, psi_com, compass_err, dt, Steered::new(self, u_com)),
            // (a steered vehicle at no speed, or ideal: `response` as written)
            _ => self.by_case(exact, p, psi_com, compass_err, dt, AsWritten { k: self, u_com }),
        }
    }

    /// `advance`'s four loops (compass error or none, unit gain or not) for one response.
    #[inline(always)]
    fn by_case<R: Respond>(&self, exact: bool, p: Pose, psi_com: f64, compass_err: f64, dt: f64, f: R) -> Pose {
        match (exact, self.k == 1.0) {
            (true, true) => self.euler::<true, true, R>(p, psi_com, compass_err, dt, f),
            (true, false) => self.euler::<true, false, R>(p, psi_com, compass_err, dt, f),
            (false, true) => self.euler::<false, true, R>(p, psi_com, compass_err, dt, f),
            (false, false) => self.euler::<false, false, R>(p, psi_com, compass_err, dt, f),
        }
    }

    /// `advance`'s Euler steps; `EXACT`: the compass reads the true heading (see there).
    ///
    /// In two passes: the heading's chain of steps first (each step's heading and forward
    /// speed), then the displacements, whose sines and cosines, off that chain, are computed
    /// together (vectorised, common/trig.rs) and added in the steps' order: the same operations
    /// on the same values as one pass.
    #[inline(always)]
    fn euler<const EXACT: bool, const UNIT_GAIN: bool, R: Respond>(&self, p: Pose, psi_com: f64, compass_err: f64, dt: f64, mut response: R) -> Pose {
        const N: usize = STEPS as usize;
        // (the sines and cosines four at a time: the headings padded to a multiple of 4)
        const PAD: usize = N.div_ceil(4) * 4;
        let h = dt / STEPS as f64;
        let (mut psis, mut us) = ([0.0; PAD], [0.0; N]);
        let mut psi = p.psi;
        // steps taken; `settled`: the last left the heading's bits unchanged
        let mut n = 0;
        let mut settled = false;
        // Without calls (so with the loop's values in registers) while every step's values are
        // the common ones; a step that is not stops it before it is taken, and the loop below,
        // which calls what it needs, takes it and the rest.
        while n < N {
            let measured = if EXACT { psi } else { psi + compass_err };
            let Some(e) = wrap_near(psi_com - measured) else { break };
            let r_com = if UNIT_GAIN { e } else { self.k * e };
            // (`limited`, its limit inlined)
            let r_com = if r_com.abs() <= self.max_rate { r_com } else { r_com.clamp(-self.max_rate, self.max_rate) };
            let Some((u, r)) = response.near(r_com) else { break };
            let Some(next) = wrap_near(psi + r * h) else { break };
            psis[n] = psi;
            us[n] = u;
            n += 1;
            if next.to_bits() == psi.to_bits() {
                settled = true;
                break;
            }
            psi = next;
        }
        while n < N && !settled {
            let measured = if EXACT { psi } else { psi + compass_err };
            let r_com = if UNIT_GAIN { self.limited(wrap(psi_com - measured)) } else { self.rate_command(psi_com, measured) };
            let (u, r) = response.at(r_com);
            psis[n] = psi;
            us[n] = u;
            n += 1;
            let next = wrap(psi + r * h);
            if next.to_bits() == psi.to_bits() {
                settled = true;
                break;
            }
            psi = next;
        }
        let mut q = Pose { x: p.x, y: p.y, psi };
        let (mut dx, mut dy) = (0.0, 0.0);
        if n < 4 {
            for i in 0..n {
                let (s, c) = math::sin_cos_inline(psis[i]);
                (dx, dy) = (us[i] * c * h, us[i] * s * h);
                q.x += dx;
                q.y += dy;
            }
        } else {
            for i in n..PAD {
                psis[i] = psis[n - 1];
            }
            let (mut sin, mut cos) = ([0.0; PAD], [0.0; PAD]);
            math::sin_cos_each(&psis, &mut sin, &mut cos);
            // the displacements, vectorised too; their sums in order
            let (mut dxs, mut dys) = ([0.0; N], [0.0; N]);
            for i in 0..N {
                (dxs[i], dys[i]) = (us[i] * cos[i] * h, us[i] * sin[i] * h);
            }
            for i in 0..n {
                (dx, dy) = (dxs[i], dys[i]);
                q.x += dx;
                q.y += dy;
            }
        }
        if settled {
            // every remaining step is the last one again
            for _ in n..N {
                q.x += dx;
                q.y += dy;
            }
        }
        q
    }
}
