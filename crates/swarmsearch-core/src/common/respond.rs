//! The kinematic models' responses for `Kinematics::advance`'s Euler loop (common/kinematics.rs):
//! `Kinematics::response(u_com, .)` for one move, its constants taken out of the loop, each also
//! without a call (`near`) where its values are the common ones. The operations on each value
//! are `response`'s.

use crate::common::kinematics::{forward, half_slow, limit, Kinematics};
use crate::common::{math, trig};

/// `Kinematics::response(u_com, .)` for one move.
pub(crate) trait Respond {
    fn at(&mut self, r_com: f64) -> (f64, f64);
    /// `at(r_com)` without a call, or None where that needs one.
    fn near(&mut self, r_com: f64) -> Option<(f64, f64)>;
}

/// `response` itself.
pub(crate) struct AsWritten<'a> {
    pub(crate) k: &'a Kinematics,
    pub(crate) u_com: f64,
}

impl Respond for AsWritten<'_> {
    #[inline(always)]
    fn at(&mut self, r_com: f64) -> (f64, f64) {
        self.k.response(self.u_com, r_com)
    }

    #[inline(always)]
    fn near(&mut self, _: f64) -> Option<(f64, f64)> {
        None
    }
}

/// The tracked vehicle's `response`; `SLIP`: slip is not 0 (at 0 each track delivers all of
/// its command, v * 1.0 is v, and is not multiplied).
pub(crate) struct Tracked<const SLIP: bool> {
    u_com: f64,
    d: f64,
    half_d: f64,
    s: f64,
}

impl<const SLIP: bool> Tracked<SLIP> {
    #[inline(always)]
    pub(crate) fn new(k: &Kinematics, u_com: f64) -> Self {
        // (0.5 * d) * r_com is `response`'s 0.5 * d * r_com
        Tracked { u_com, d: k.track_width, half_d: 0.5 * k.track_width, s: 1.0 - k.slip }
    }
}

impl<const SLIP: bool> Respond for Tracked<SLIP> {
    #[inline(always)]
    fn at(&mut self, r_com: f64) -> (f64, f64) {
        let mut half = self.half_d * r_com;
        // (|half| < 4.5e-308 or NaN: not normal)
        let normal = half.abs() >= 4.5e-308;
        if !normal {
            half = half_slow(self.d, r_com);
        }
        let (vl, vr) = (self.u_com - half, self.u_com + half);
        if SLIP { forward(vl * self.s, vr * self.s, self.d) } else { forward(vl, vr, self.d) }
    }

    #[inline(always)]
    fn near(&mut self, r_com: f64) -> Option<(f64, f64)> {
        let half = self.half_d * r_com;
        let normal = half.abs() >= 4.5e-308;
        if !normal {
            return None;
        }
        let (vl, vr) = (self.u_com - half, self.u_com + half);
        Some(if SLIP { forward(vl * self.s, vr * self.s, self.d) } else { forward(vl, vr, self.d) })
    }
}

/// The steered vehicle's `response` at u_com > 0, its atan and tan inlined; a commanded rate
/// equal to the last one (a saturated turn) gets the last response.
pub(crate) struct Steered {
    u_com: f64,
    l: f64,
    two_u: f64,
    half_l: f64,
    max: f64,
    last: Option<(u64, (f64, f64))>,
}

impl Steered {
    #[inline(always)]
    pub(crate) fn new(k: &Kinematics, u_com: f64) -> Self {
        Steered { u_com, l: k.wheelbase, two_u: 2.0 * u_com, half_l: 0.5 * k.wheelbase, max: k.max_steer, last: None }
    }
}

impl Respond for Steered {
    #[inline(always)]
    fn at(&mut self, r_com: f64) -> (f64, f64) {
        if let Some((bits, ur)) = self.last {
            if bits == r_com.to_bits() {
                return ur;
            }
        }
        let beta = math::atan_inline(self.l * r_com / self.two_u);
        let beta = if beta.abs() <= self.max { beta } else { limit(beta, self.max) };
        let ur = (self.u_com, self.u_com / (self.half_l / math::tan_inline(beta)));
        self.last = Some((r_com.to_bits(), ur));
        ur
    }

    #[inline(always)]
    fn near(&mut self, r_com: f64) -> Option<(f64, f64)> {
        if let Some((bits, ur)) = self.last {
            if bits == r_com.to_bits() {
                return Some(ur);
            }
        }
        let beta = trig::atan_near(self.l * r_com / self.two_u)?;
        let beta = if beta.abs() <= self.max { beta } else { beta.clamp(-self.max, self.max) };
        let ur = (self.u_com, self.u_com / (self.half_l / trig::tan_near(beta)?));
        self.last = Some((r_com.to_bits(), ur));
        Some(ur)
    }
}
