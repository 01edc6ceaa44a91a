//! One land vehicle: `enum Mode` and the per-second `second()` that matches on it. Figures 2.2
//! (search / pick up / carry / drop) and 3.6 (Veer Right, Avoid Right, Avoid Back) read off the
//! match arms; III.A's state-based back-up and Fig. 3.3's sector rotation are states too.

use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use std::f64::consts::FRAC_PI_2;
use super::field::{blocks, dot, reflect, Square};
use super::rules::Rules;
use super::spec::{AvoidancePolicy, BiasReset, BoundaryPolicy};
use super::world::{TargetState, World};

/// Where a behaviour-based avoidance turns back to when it is done (Fig. 3.3: "head to goal point").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Goal {
    /// Carrying: the pile.
    Pile,
    /// Searching: the search heading the vehicle had when it met the obstacle.
    Heading(Heading),
}

/// What follows a back-up (III.A: "stop, back up, turn, go forward, turn back").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Then {
    AvoidRight,
    /// SBSB at a fence: turn, forward, then resume this heading and test again (V.B).
    FenceTurn { resume: Heading },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Random search: heading = bias + uniform random, redrawn every TBHC (eq. 2.4).
    Search,
    /// Search-mode obstacle: turn 90 deg right and search on (III.B, Fig. 3.6).
    VeerRight,
    /// A target detected: stand while picking it up (`fleet.pickup_s`; II.B "detecting and picking up").
    PickUp { left_s: u32 },
    /// Carrying a target: heading basis switched to the pile (II.B, Fig. 2.2).
    Carry,
    /// Carrying, blocked: turn right and go that way a set distance (III.B, Fig. 3.6).
    AvoidRight { left_m: f64 },
    /// Blocked again in Avoid Right: another 90 deg right, away from the goal (III.B, Fig. 3.6).
    AvoidBack { left_m: f64 },
    /// State-based: back up before the turn (III.A, Fig. 3.1).
    BackUp { left_m: f64, then: Then },
    /// SBSB: the forward leg after the turn away from the fence (V.B; III.A "go forward ~1 m").
    FenceForward { left_m: f64, resume: Heading },
    /// Behaviour-based: rotate away from the sector the obstacle lies in (Fig. 3.3 pseudo-algorithm).
    Rotate { goal: Goal, turned_left: bool, dir: i8 },
    /// Behaviour-based: one forward step, then turn right or head to the goal (Fig. 3.3).
    Step { goal: Goal, turned_left: bool },
    /// At the pile: stand `left_s` more seconds (`fleet.drop_s`), then put the target down (II.B, Fig. 2.2).
    Drop { left_s: u32 },
}

pub const MODE_NAMES: [&str; 11] = ["search", "veer-right", "carry", "avoid-right", "avoid-back", "back-up", "fence-forward", "rotate", "step", "drop", "pick-up"];

impl Mode {
    pub fn code(&self) -> u8 {
        match self {
            Mode::Search => 0,
            Mode::VeerRight => 1,
            Mode::Carry => 2,
            Mode::AvoidRight { .. } => 3,
            Mode::AvoidBack { .. } => 4,
            Mode::BackUp { .. } => 5,
            Mode::FenceForward { .. } => 6,
            Mode::Rotate { .. } => 7,
            Mode::Step { .. } => 8,
            Mode::Drop { .. } => 9,
            Mode::PickUp { .. } => 10,
        }
    }
}

pub struct Vehicle {
    pub id: u32,
    pub x: f64,
    pub y: f64,
    pub heading: Heading,
    pub bias: Heading,
    pub mode: Mode,
    /// The mode that acted in the last second (for traces: transitions are immediate).
    pub acted: Mode,
    pub load: Option<u32>,
    pub next_turn_s: u32,
    /// Targets inside the sensor circle after the last second: detection is rolled once per entry (II.D).
    pub in_range: Vec<u32>,
}

/// Whether a state's second ended in an action (a move or a turn) or handed over to another state.
enum Flow {
    Acted,
    Next,
}

impl Vehicle {
    /// Placed inside the fence; the bias is perpendicular to the nearest side, pointing in (II.B).
    pub fn new(id: u32, at: (f64, f64), square: &Square, r: &Rules, rng: &mut Stream, targets: usize) -> Vehicle {
        let bias = square.nearest_fence(at.0, at.1).inward();
        let heading = bias.rotated(rng.range(-r.turn_range, r.turn_range));
        Vehicle { id, x: at.0, y: at.1, heading, bias, mode: Mode::Search, acted: Mode::Search, load: None, next_turn_s: r.tbhc, in_range: Vec::with_capacity(targets.min(8)) }
    }

    /// One second: states hand over immediately until one acts; then the target sensor looks.
    pub fn second(&mut self, w: &mut World, r: &Rules, t: u32, rng: &mut Stream) {
        for _ in 0..6 {
            let m = self.mode;
            if let Flow::Acted = self.act(w, r, t, rng) {
                self.acted = m;
                break;
            }
        }
        if self.load.is_none() {
            self.sense(w, r, t, rng);
        }
    }

    fn act(&mut self, w: &mut World, r: &Rules, t: u32, rng: &mut Stream) -> Flow {
        match self.mode {
            Mode::Search => {
                if t >= self.next_turn_s {
                    self.heading = self.bias.rotated(rng.range(-r.turn_range, r.turn_range)); // eq. 2.4
                    self.next_turn_s = t + r.tbhc;
                }
                if let Some(f) = w.square.approached(self.x, self.y, self.heading) {
                    if r.boundary == BoundaryPolicy::Reflect || r.fence_reset_bias {
                        self.bias = match r.bias_reset {
                            BiasReset::Inward => f.inward(), // II.B: bias reset perpendicular to the fence, inward
                            BiasReset::Mirror => reflect(self.bias, f), // II.B "changed to reflect the BUGS back": mirrored
                        };
                    }
                    w.contacts += 1;
                    match r.boundary {
                        BoundaryPolicy::Reflect => self.heading = reflect(self.heading, f), // BRSB (V.B)
                        BoundaryPolicy::StateBased => {
                            // SBSB (V.B): the fence handled like an obstacle, III.A's scheme
                            self.mode = Mode::BackUp { left_m: r.fence_back_up, then: Then::FenceTurn { resume: self.heading } };
                            return Flow::Next;
                        }
                    }
                }
                if self.obstacle_ahead(w, r).is_some() {
                    return self.meet_obstacle(w, r);
                }
                if !self.forward(w, r) {
                    return self.meet_obstacle(w, r);
                }
                Flow::Acted
            }
            Mode::VeerRight => {
                self.heading = self.heading.rotated(-FRAC_PI_2); // III.B Fig. 3.6: a new heading 90 deg right
                self.mode = Mode::Search;
                self.forward(w, r);
                Flow::Acted
            }
            Mode::PickUp { left_s } => {
                // standing still is this second's action; then home on the pile (II.B, Fig. 2.2)
                self.mode = if left_s > 1 { Mode::PickUp { left_s: left_s - 1 } } else { Mode::Carry };
                Flow::Acted
            }
            Mode::Carry => {
                if w.pile.reached(self.x, self.y) {
                    self.mode = Mode::Drop { left_s: r.drop_s };
                    return Flow::Next;
                }
                self.heading = w.pile.heading_from(self.x, self.y); // II.B: homing on the drop-off area
                if self.obstacle_ahead(w, r).is_some() || !self.forward(w, r) {
                    return self.meet_obstacle(w, r);
                }
                Flow::Acted
            }
            Mode::AvoidRight { left_m } => {
                if self.obstacle_ahead(w, r).is_some() {
                    self.avoid_back(r); // Fig. 3.6: blocked again during Avoid Right
                    return Flow::Acted;
                }
                if !self.forward(w, r) {
                    self.avoid_back(r);
                    return Flow::Acted;
                }
                let left_m = left_m - self.step(r);
                self.mode = if left_m <= 0.0 { Mode::Carry } else { Mode::AvoidRight { left_m } }; // Fig. 3.6: back to homing
                Flow::Acted
            }
            Mode::AvoidBack { left_m } => {
                if self.obstacle_ahead(w, r).is_some() || !self.forward(w, r) {
                    self.avoid_back(r);
                    return Flow::Acted;
                }
                let left_m = left_m - self.step(r);
                if left_m <= 0.0 {
                    // Fig. 3.6 / III.B: "try to move right and then return to its original heading"
                    self.heading = w.pile.heading_from(self.x, self.y).rotated(-r.avoid_turn);
                    self.mode = Mode::AvoidRight { left_m: r.avoid_forward };
                } else {
                    self.mode = Mode::AvoidBack { left_m };
                }
                Flow::Acted
            }
            Mode::BackUp { left_m, then } => {
                if left_m > 0.0 {
                    self.backward(w, r, left_m.min(self.step(r))); // III.A: stop and back up
                    let left_m = left_m - self.step(r);
                    if left_m > 0.0 {
                        self.mode = Mode::BackUp { left_m, then };
                        return Flow::Acted;
                    }
                }
                match then {
                    Then::AvoidRight => self.avoid_right(r),
                    Then::FenceTurn { resume } => {
                        self.heading = self.heading.rotated(-r.fence_turn); // III.A: turn (~100 deg)
                        self.mode = Mode::FenceForward { left_m: r.fence_forward, resume };
                    }
                }
                Flow::Acted
            }
            Mode::FenceForward { left_m, resume } => {
                let moved = self.obstacle_ahead(w, r).is_none() && self.forward(w, r);
                let left_m = left_m - self.step(r);
                if !moved || left_m <= 0.0 {
                    self.heading = resume; // III.A: turn back to the goal, then test (the next Search second)
                    self.mode = Mode::Search;
                } else {
                    self.mode = Mode::FenceForward { left_m, resume };
                }
                Flow::Acted
            }
            Mode::Rotate { goal, turned_left, dir } => {
                if goal == Goal::Pile && w.pile.reached(self.x, self.y) {
                    self.mode = Mode::Drop { left_s: r.drop_s }; // Fig. 3.3: "Dropping if BUG is within Goal Neighborhood"
                    return Flow::Next;
                }
                match self.obstacle_ahead(w, r) {
                    Some(bearing) => {
                        // Fig. 3.3: rotate left if the detect lies in the right sector, right if in the
                        // left; the side is chosen once per rotation, so it cannot swing back and forth
                        let dir = if dir != 0 { dir } else if bearing < 0.0 { 1 } else { -1 };
                        self.heading = self.heading.rotated(dir as f64 * r.rotate);
                        self.mode = Mode::Rotate { goal, turned_left: turned_left || dir > 0, dir };
                        Flow::Acted
                    }
                    None => {
                        self.mode = Mode::Step { goal, turned_left };
                        Flow::Next
                    }
                }
            }
            Mode::Step { goal, turned_left } => {
                if !self.forward(w, r) {
                    self.heading = self.heading.rotated(r.rotate);
                    self.mode = Mode::Rotate { goal, turned_left: true, dir: 1 };
                    return Flow::Acted;
                }
                if turned_left {
                    self.heading = self.heading.rotated(-r.rotate); // Fig. 3.3: turned left and moved a full step: turn right
                    self.mode = Mode::Rotate { goal, turned_left: false, dir: 0 };
                } else {
                    self.head_to(goal, w); // Fig. 3.3: moved without turning left: head to goal
                }
                Flow::Acted
            }
            Mode::Drop { left_s } if left_s > 0 => {
                self.mode = Mode::Drop { left_s: left_s - 1 }; // standing in the drop-off area (fleet.drop_s)
                Flow::Acted
            }
            Mode::Drop { .. } => {
                if let Some(i) = self.load.take() {
                    if let TargetState::Carried { by, since_s } = w.state[i as usize] {
                        w.state[i as usize] = TargetState::Cleared { by, picked_s: since_s, at_s: t }; // a target is cleared when dropped at the pile
                        w.cleared += 1;
                    }
                }
                // II.B: re-enter the field: bias and heading point back the way the vehicle came
                self.bias = w.pile.heading_from(self.x, self.y).reversed();
                self.heading = self.bias.rotated(rng.range(-r.turn_range, r.turn_range));
                self.next_turn_s = t + r.tbhc;
                self.mode = Mode::Search;
                Flow::Acted
            }
        }
    }

    /// An obstacle in the way: the response depends on the avoidance family and on the load.
    fn meet_obstacle(&mut self, w: &mut World, r: &Rules) -> Flow {
        w.contacts += 1;
        match r.avoidance {
            AvoidancePolicy::BehaviorBased => {
                let goal = if self.load.is_some() { Goal::Pile } else { Goal::Heading(self.heading) };
                self.mode = Mode::Rotate { goal, turned_left: false, dir: 0 };
            }
            AvoidancePolicy::StateBased if self.load.is_none() => self.mode = Mode::VeerRight, // Fig. 3.6
            AvoidancePolicy::StateBased if r.avoid_back_up > 0.0 => {
                self.mode = Mode::BackUp { left_m: r.avoid_back_up, then: Then::AvoidRight } // III.A
            }
            AvoidancePolicy::StateBased => self.mode = Mode::AvoidRight { left_m: 0.0 },
        }
        if let Mode::AvoidRight { .. } = self.mode {
            self.avoid_right(r);
            return Flow::Acted; // the turn is this second's action
        }
        Flow::Next
    }

    /// Turn right and set out on the Avoid Right leg (Fig. 3.6).
    pub fn avoid_right(&mut self, r: &Rules) {
        self.heading = self.heading.rotated(-r.avoid_turn);
        self.mode = Mode::AvoidRight { left_m: r.avoid_forward };
    }

    /// Another 90 deg right, moving back from the original heading (Fig. 3.6).
    pub fn avoid_back(&mut self, r: &Rules) {
        self.heading = self.heading.rotated(-FRAC_PI_2);
        self.mode = Mode::AvoidBack { left_m: r.avoid_forward };
    }

    fn head_to(&mut self, goal: Goal, w: &World) {
        match goal {
            Goal::Pile => {
                self.mode = Mode::Carry;
                self.heading = w.pile.heading_from(self.x, self.y);
            }
            Goal::Heading(h) => {
                self.mode = Mode::Search;
                self.heading = h; // a due heading change is drawn the next second (III.B)
            }
        }
    }

    fn is_obstacle(&self, w: &World, i: usize) -> bool {
        // while carrying, targets not yet acquired are obstacles too (II.B)
        self.load.is_some() && w.state[i] == TargetState::Lying
    }

    /// The nearest obstacle within Rd inside the sector ahead: its bearing (positive: left).
    pub fn obstacle_ahead(&self, w: &World, r: &Rules) -> Option<f64> {
        let rd2 = r.obstacle_radius * r.obstacle_radius;
        let mut best: Option<(f64, f64)> = None;
        let mut look = |p: (f64, f64)| {
            let (dx, dy) = (p.0 - self.x, p.1 - self.y);
            let d2 = dx * dx + dy * dy;
            if d2 >= rd2 || d2 == 0.0 || best.is_some_and(|b| b.0 <= d2) {
                return;
            }
            let d = d2.sqrt();
            let along = (dx * self.heading.x + dy * self.heading.y) / d;
            if along >= r.sector_cos {
                let side = self.heading.x * dy - self.heading.y * dx; // cross product: > 0 left
                best = Some((d2, side));
            }
        };
        w.obstacles.iter().for_each(|&p| look(p));
        if self.load.is_some() {
            (0..w.targets.len()).filter(|&i| self.is_obstacle(w, i)).for_each(|i| look(w.targets[i]));
        }
        best.map(|b| b.1)
    }

    fn clear_path(&self, w: &World, r: &Rules, to: (f64, f64)) -> bool {
        let from = (self.x, self.y);
        w.square.contains(to.0, to.1)
            && !w.obstacles.iter().any(|&p| blocks(p, from, to, r.vehicle_radius))
            && !(0..w.targets.len()).any(|i| self.is_obstacle(w, i) && blocks(w.targets[i], from, to, r.vehicle_radius))
    }

    /// This second's distance: the transit speed while carrying, else the search speed (IV.B).
    pub fn step(&self, r: &Rules) -> f64 {
        if self.load.is_some() { r.carry_step } else { r.step }
    }

    /// One second ahead at speed; false (and no move) if the fence or an obstacle blocks it.
    pub fn forward(&mut self, w: &World, r: &Rules) -> bool {
        let d = self.step(r);
        let to = (self.x + self.heading.x * d, self.y + self.heading.y * d);
        self.move_to(w, r, to)
    }

    fn backward(&mut self, w: &World, r: &Rules, d: f64) -> bool {
        let to = (self.x - self.heading.x * d, self.y - self.heading.y * d);
        self.move_to(w, r, to)
    }

    fn move_to(&mut self, w: &World, r: &Rules, to: (f64, f64)) -> bool {
        if self.clear_path(w, r, to) {
            (self.x, self.y) = to;
            true
        } else {
            false
        }
    }

    /// The target sensor (II.D): a lying target entering the circle is detected with probability p
    /// and picked up; the heading basis switches to the pile (II.B, Fig. 2.2).
    fn sense(&mut self, w: &mut World, r: &Rules, t: u32, rng: &mut Stream) {
        let r2 = r.target_radius * r.target_radius;
        let mut k = 0;
        let mut picked = None;
        let before = self.in_range.len();
        for i in 0..w.targets.len() {
            if w.state[i] != TargetState::Lying {
                continue;
            }
            let (dx, dy) = (w.targets[i].0 - self.x, w.targets[i].1 - self.y);
            if dx * dx + dy * dy > r2 {
                continue;
            }
            let was_in = self.in_range[..before].contains(&(i as u32));
            if picked.is_none() && !was_in && rng.chance(r.detection_p) {
                picked = Some(i);
            } else {
                self.in_range.push(i as u32);
                k += 1;
            }
        }
        self.in_range.drain(..before);
        debug_assert_eq!(self.in_range.len(), k);
        if let Some(i) = picked {
            self.pick_up(w, i, t, r);
        }
    }

    /// Pick target `i` up and carry it to the pile (II.B, Fig. 2.2), after `fleet.pickup_s` standing.
    pub fn pick_up(&mut self, w: &mut World, i: usize, t: u32, r: &Rules) {
        w.state[i] = TargetState::Carried { by: self.id, since_s: t };
        self.load = Some(i as u32);
        self.in_range.clear();
        self.mode = if r.pickup_s > 0 { Mode::PickUp { left_s: r.pickup_s } } else { Mode::Carry };
    }

    /// Whether the heading points into the field along the nearest fence's normal (a test helper).
    pub fn heads_in_from(&self, square: &Square) -> bool {
        dot(self.bias, square.nearest_fence(self.x, self.y).inward()) > 0.999
    }
}
