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

use crate::common::math;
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
    // Branches, not selects, keep this off the heading's chain of Euler steps: [0, pi] is its own
    // wrap; (pi, tau) and [-pi, 0), with it the heading's range and most of the rate error's
    // (-pi, 3 pi), get what wrap_beyond computes for them; the rest goes there.
    use std::f64::consts::{PI, TAU};
    if (0.0..=PI).contains(&a) {
        return a;
    }
    if a > PI && a < TAU {
        return a - TAU;
    }
    if (-PI..0.0).contains(&a) {
        let w = a + TAU;
        return if w > PI { w - TAU } else { w };
    }
    wrap_beyond(a)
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
fn limit(r: f64, max: f64) -> f64 {
    r.clamp(-max, max)
}

/// `track_speeds`' d r / 2 as written (for the tiny and odd values of `response`).
#[cold]
#[inline(never)]
fn half_slow(d: f64, r: f64) -> f64 {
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
        // within the limit (most steps): a branch, not min/max, on the heading's chain
        if r >= -self.max_rate && r <= self.max_rate { r } else { limit(r, self.max_rate) }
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
    /// step's (a saturated turn) reuses the last response. Operations are skipped only where
    /// they cannot change a bit, and none is reordered: the bits of the plain loop.
    pub fn advance(&self, p: Pose, psi_com: f64, compass_err: f64, u_com: f64, dt: f64) -> Pose {
        // With no compass error the measured heading psi + 0 is psi (but for psi = -0, and that
        // changes the heading error only when psi_com is -0 too); a gain of 1 (the default)
        // multiplies by nothing (1 e is e). Each case gets its own loop without those operations.
        let exact = compass_err.to_bits() == 0 && psi_com.to_bits() != (-0.0f64).to_bits();
        match (exact, self.k == 1.0) {
            (true, true) => self.euler::<true, true>(p, psi_com, compass_err, u_com, dt),
            (true, false) => self.euler::<true, false>(p, psi_com, compass_err, u_com, dt),
            (false, true) => self.euler::<false, true>(p, psi_com, compass_err, u_com, dt),
            (false, false) => self.euler::<false, false>(p, psi_com, compass_err, u_com, dt),
        }
    }

    /// `advance`'s Euler steps; `EXACT`: the compass reads the true heading (see there).
    #[inline(always)]
    fn euler<const EXACT: bool, const UNIT_GAIN: bool>(&self, p: Pose, psi_com: f64, compass_err: f64, u_com: f64, dt: f64) -> Pose {
        let h = dt / STEPS as f64;
        let mut q = p;
        let mut last: Option<(u64, (f64, f64))> = None;
        let mut n = 0;
        while n < STEPS {
            let measured = if EXACT { q.psi } else { q.psi + compass_err };
            let r_com = if UNIT_GAIN { self.limited(wrap(psi_com - measured)) } else { self.rate_command(psi_com, measured) };
            let (u, r) = match last {
                Some((bits, ur)) if bits == r_com.to_bits() => ur,
                _ => {
                    let ur = self.response(u_com, r_com);
                    last = Some((r_com.to_bits(), ur));
                    ur
                }
            };
            let (s, c) = math::sin_cos(q.psi);
            let (dx, dy) = (u * c * h, u * s * h);
            q.x += dx;
            q.y += dy;
            n += 1;
            let psi = wrap(q.psi + r * h);
            if psi.to_bits() == q.psi.to_bits() {
                // settled: every remaining step is this one again
                for _ in n..STEPS {
                    q.x += dx;
                    q.y += dy;
                }
                break;
            }
            q.psi = psi;
        }
        q
    }
}
