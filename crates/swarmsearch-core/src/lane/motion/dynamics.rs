//! A vehicle that is not ideal (chapter IV): its true heading and navigation errors, and the
//! controlled move through the kinematic model of `common::kinematics`.

use crate::common::moves::{Ahead, Move};
use crate::common::geometry::Heading;
use crate::common::kinematics::{wrap, KinModel, Kinematics, Pose};
use crate::lane::rules::Rules;
use crate::lane::vehicle::Vehicle;
use crate::lane::world::World;
use super::current::Water;
use super::MOVE_EPS;

/// Where a vehicle at `pose` believes it is: the truth plus its position-fix error (read now).
#[inline]
pub(crate) fn believed(pose: &crate::lane::vehicle::Pose, dynamics: &Option<Box<crate::lane::motion::model::Dynamics>>) -> (f64, f64) {
    match dynamics {
        None => (pose.x, pose.y),
        Some(d) => {
            let (ex, ey) = d.nav.position_error();
            (pose.x + ex, pose.y + ey)
        }
    }
}

/// The ideal kinematics' controlled move of `len` from `pose` toward `psi_com` with compass
/// error `err`: the instant turn, whose true heading is the command less the error, and the
/// move's end along it.
/// `sin_cos` gives the heading's sine and cosine (the controller's memo, or the navigation's
/// prediction: the same bits).
#[inline(always)]
fn ideal_move(pose: &crate::lane::vehicle::Pose, psi_com: f64, err: f64, len: f64, sin_cos: impl FnOnce(f64) -> (f64, f64)) -> (f64, (f64, f64)) {
    let psi = wrap(psi_com - err);
    let (s, c) = sin_cos(psi);
    (psi, (pose.x + len * c, pose.y + len * s))
}

/// A tracked or steered vehicle's controlled move of `len` from `pose`, its true heading `psi`,
/// toward `psi_com` with compass error `err`: the model's Euler steps (chapter IV), their
/// end the one computed `ahead` where it is this move's.
#[inline(always)]
fn kinematic_move(pose: &crate::lane::vehicle::Pose, psi: f64, psi_com: f64, err: f64, len: f64, kin: &Kinematics, ahead: &Ahead) -> (f64, (f64, f64)) {
    let m = Move { x: pose.x, y: pose.y, psi, psi_com, err, u_com: pose.speed, dt: len / pose.speed };
    let p = match ahead.of(&m) {
        Some(p) => p,
        None => kin.advance(Pose { x: pose.x, y: pose.y, psi }, psi_com, err, pose.speed, m.dt),
    };
    (p.psi, (p.x, p.y))
}

impl Vehicle {
    /// Where the vehicle believes it is: the truth plus its position-fix error.
    #[inline]
    pub fn belief(&self) -> (f64, f64) {
        believed(&self.pose, &self.dynamics)
    }

    /// Position-fix error now (belief minus truth).
    #[inline]
    pub fn nav_error(&self) -> (f64, f64) {
        match &self.dynamics {
            None => (0.0, 0.0),
            Some(d) => d.nav.position_error(),
        }
    }

    /// The direction the vehicle actually faces (its commanded heading when ideal and error-free).
    #[inline]
    pub fn facing(&self) -> Heading {
        match &self.dynamics {
            None => self.pose.heading,
            Some(d) => d.nav.memo.heading(d.psi),
        }
    }

    /// Once a second: the navigation errors move on.
    #[inline]
    pub(crate) fn tick_navigation(&mut self) {
        if let Some(d) = self.dynamics.as_mut() {
            d.nav.tick();
        }
    }

    /// The true heading follows a move made without the controller (transit, mapping, back-off).
    #[inline]
    pub(crate) fn sync_heading(&mut self) {
        // (the angle only when there are dynamics: atan2 on every back-off costs the ideal path)
        if let Some(d) = self.dynamics.as_mut() {
            d.psi = d.nav.memo.angle(self.pose.heading);
        }
    }

    /// One controlled move of `len` toward the commanded heading: with no dynamics exactly
    /// `try_move`; else the kinematic model steering by the compass as read. A refused move (the
    /// lane's edge, a rock) keeps the heading change but not the displacement. Err holds where
    /// the refused move would have gone.
    pub(crate) fn try_drive(&mut self, len: f64, w: &World, rules: &Rules) -> Result<(), (f64, f64)> {
        let Some(d) = self.dynamics.as_mut() else {
            return if self.try_move(len, w) { Ok(()) } else { Err(self.ahead(self.pose.heading, len)) };
        };
        let err = d.nav.compass_error();
        let psi_com = d.nav.memo.angle(self.pose.heading);
        let (nx, ny) = match rules.motion.kinematics.model {
            KinModel::Ideal => {
                let (psi, end) = ideal_move(&self.pose, psi_com, err, len, |psi| d.nav.memo.sin_cos(psi));
                d.psi = psi;
                end
            }
            _ => {
                let (psi, end) = kinematic_move(&self.pose, d.psi, psi_com, err, len, &rules.motion.kinematics, &d.ahead);
                d.psi = psi;
                end
            }
        };
        if let Some(water) = &w.water {
            return self.drift_drive((nx, ny), water, w);
        }
        if w.field.lane.area.beyond(nx, ny, MOVE_EPS) || w.obstacles.blocks(self.pose.x, self.pose.y, nx, ny) {
            return Err((nx, ny));
        }
        self.pose.px = self.pose.x;
        self.pose.py = self.pose.y;
        self.pose.x = nx;
        self.pose.y = ny;
        Ok(())
    }

    /// The controlled move this second makes if the vehicle goes on searching (`try_drive`'s
    /// inputs for one sub-step, the compass error after the second's tick), for its end computed
    /// ahead (lane/events/ahead.rs); None when it does not search or has no dynamics.
    #[inline]
    pub(crate) fn coming_move(&mut self, rules: &Rules) -> Option<Move> {
        if !matches!(self.mode, crate::lane::vehicle::Mode::Search) {
            return None;
        }
        let d = self.dynamics.as_mut()?;
        let len = self.pose.speed / rules.motion.substeps as f64;
        Some(Move { x: self.pose.x, y: self.pose.y, psi: d.psi, psi_com: d.nav.memo.angle(self.pose.heading), err: d.nav.compass_error_next(), u_com: self.pose.speed, dt: len / self.pose.speed })
    }

    /// `try_drive`'s move of `len` in still water without obstacles (events/dynamic.rs), where it
    /// stays in the lane: made, and true; else false, and nothing touched but the caches (the
    /// memo, the predicted headings, the deviates drawn ahead, none of them model state:
    /// `try_drive` then computes the same values). The ideal kinematics' sine and cosine come
    /// from `Nav::heading_sin_cos`, the same bits as the memo's. `IDEAL`: the kinematics are
    /// the ideal ones (`KinModel::Ideal`).
    #[inline(always)]
    pub(crate) fn try_drive_open<const IDEAL: bool>(&mut self, len: f64, w: &World, kin: &Kinematics) -> bool {
        let Some(d) = self.dynamics.as_mut() else { return false };
        let err = d.nav.compass_error();
        let psi_com = d.nav.memo.angle(self.pose.heading);
        let (psi, (nx, ny)) = if IDEAL {
            ideal_move(&self.pose, psi_com, err, len, |psi| d.nav.heading_sin_cos(psi_com, psi))
        } else {
            kinematic_move(&self.pose, d.psi, psi_com, err, len, kin, &d.ahead)
        };
        if w.field.lane.area.beyond(nx, ny, MOVE_EPS) {
            return false;
        }
        d.psi = psi;
        self.pose.px = self.pose.x;
        self.pose.py = self.pose.y;
        self.pose.x = nx;
        self.pose.y = ny;
        true
    }

    /// The controlled move's end `still` plus the water's drift (current.rs), as `drift_move`.
    fn drift_drive(&mut self, still: (f64, f64), water: &Water, w: &World) -> Result<(), (f64, f64)> {
        let (x, y) = (self.pose.x, self.pose.y);
        let d = water.drift(x, y, w.board.now);
        let end = (still.0 + d.0, still.1 + d.1);
        self.settle_drift(water, still, end, d, w)
    }
}
