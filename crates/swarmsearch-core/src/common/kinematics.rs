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
//! `lane/vehicle/dynamics.rs`. The continuous model is integrated with `STEPS` fixed Euler steps per move (deterministic).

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

/// Wrap an angle to (-pi, pi].
pub fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let mut w = a.rem_euclid(t);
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
    wheelbase / (2.0 * beta.tan())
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
    pub fn rate_command(&self, psi_com: f64, psi_measured: f64) -> f64 {
        (self.k * wrap(psi_com - psi_measured)).clamp(-self.max_rate, self.max_rate)
    }

    /// Actual forward speed and heading rate for commands (u_com, r_com).
    pub fn response(&self, u_com: f64, r_com: f64) -> (f64, f64) {
        match self.model {
            KinModel::Ideal => (u_com, r_com),
            KinModel::Tracked => {
                let (vl, vr) = track_speeds(u_com, r_com, self.track_width);
                let s = 1.0 - self.slip;
                forward(vl * s, vr * s, self.track_width)
            }
            KinModel::Steered => {
                if u_com <= 0.0 {
                    return (0.0, 0.0);
                }
                let beta = (self.wheelbase * r_com / (2.0 * u_com)).atan().clamp(-self.max_steer, self.max_steer);
                (u_com, u_com / turning_radius(self.wheelbase, beta))
            }
        }
    }

    /// Drive for `dt` seconds at commanded speed `u_com` toward commanded heading `psi_com`, the
    /// compass reading the true heading plus `compass_err`: `STEPS` Euler steps of the forward
    /// solution. (Not for `ideal`, whose turns are instant.)
    pub fn advance(&self, p: Pose, psi_com: f64, compass_err: f64, u_com: f64, dt: f64) -> Pose {
        let h = dt / STEPS as f64;
        let mut q = p;
        for _ in 0..STEPS {
            let r_com = self.rate_command(psi_com, q.psi + compass_err);
            let (u, r) = self.response(u_com, r_com);
            let (s, c) = q.psi.sin_cos();
            q.x += u * c * h;
            q.y += u * s * h;
            q.psi = wrap(q.psi + r * h);
        }
        q
    }
}
