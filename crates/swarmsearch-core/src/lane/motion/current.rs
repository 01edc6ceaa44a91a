//! A current: the water moving the vehicles (issue #25; docs/environment.md, "Currents"). A
//! uniform longshore (x) and cross-shore (y, positive shoreward) velocity, optionally only in
//! the surf band `band_m`; a random fluctuation per replication, an Ornstein-Uhlenbeck process
//! on each component held constant over `update_s` (so that a run between updates is straight
//! and the event engine keeps its quiet runs); `rips` rip cells at random along-shore positions,
//! each an offshore jet (MacMahan et al., JGR 109, C01033, 2004). A vehicle takes on `coupling`
//! of the water's velocity: its ground displacement is its commanded one plus the drift.
//!
//! This file holds the section's spec and reader (plain data: `lane/spec` reads it), the
//! compiled rules (`Current`, a `Force` case of `MotionRules`), one replication's water
//! (`Water`, drawn from its own stream) and the rule at the lane's edge (`settle`). It imports
//! no runtime module.

use crate::common::math;
use crate::common::navigation::Markov;
use crate::common::reader::Section;
use crate::common::rng::Stream;
use crate::lane::area::{moves_between, Area};
use serde::Serialize;

/// Key of the current's stream (the fluctuation and the rip positions), forked from the
/// replication's stream without advancing it: still water draws exactly what it always drew.
const CURRENT: u64 = 0x0000_4355_5252_454E;

/// A fluctuation component is clipped to this many standard deviations (so that the drift,
/// and with it `MotionRules::reach`, has a bound; a clip happens once in about 16 000 draws).
pub const CLIP_SD: f64 = 4.0;

/// Update windows one replication may hold (`mission.duration_s / current.update_s`).
pub const MAX_WINDOWS: u64 = 1_000_000;

/// The `[current]` section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurrentSpec {
    /// Mean along-shore velocity (along x, signed), m/s.
    pub longshore_mps: f64,
    /// Mean cross-shore velocity (along y, positive shoreward), m/s.
    pub cross_shore_mps: f64,
    /// The current flows only for y in [y0, y1] (the surf band); absent: the whole lane.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_m: Option<[f64; 2]>,
    /// Stationary s.d. of each component's fluctuation, m/s.
    pub sd_mps: f64,
    /// The fluctuation's time constant (autocorrelation exp(-dt / tau)), s.
    pub tau_s: f64,
    /// The fluctuation is held constant over windows of this many seconds.
    pub update_s: u32,
    /// Rip cells per replication, at uniform along-shore positions.
    pub rips: u32,
    /// A rip's offshore speed, m/s.
    pub rip_speed_mps: f64,
    /// A rip's width (a top-hat jet centred on its position), m.
    pub rip_width_m: f64,
    /// The fraction of the water's velocity a vehicle takes on (a swimmer 1, a crawler less).
    pub coupling: f64,
}

impl Default for CurrentSpec {
    fn default() -> Self {
        CurrentSpec {
            longshore_mps: 0.0,
            cross_shore_mps: 0.0,
            band_m: None,
            sd_mps: 0.0,
            tau_s: 300.0,
            update_s: 60,
            rips: 0,
            rip_speed_mps: 0.5,
            rip_width_m: 20.0,
            coupling: 1.0,
        }
    }
}

impl CurrentSpec {
    /// Every key at its default (the section is then left out of a resolved scenario).
    pub fn is_default(&self) -> bool {
        *self == CurrentSpec::default()
    }

    /// Whether any water moves any vehicle (else the lane is still water, as before issue #25).
    pub fn flows(&self) -> bool {
        let rips = self.rips > 0 && self.rip_speed_mps > 0.0;
        self.coupling > 0.0 && (self.longshore_mps != 0.0 || self.cross_shore_mps != 0.0 || self.sd_mps > 0.0 || rips)
    }
}

/// Read `[current]`; `length_m` is the lane's (the band lies within it).
pub fn read_current(s: &Section, length_m: f64, duration_s: u32) -> CurrentSpec {
    let d = CurrentSpec::default();
    let band_m = if s.has("band_m") || s.has("band_ft") || s.has("band_yd") {
        let b = s.length_pair("band", [0.0, length_m], 0.0, 1e5);
        if b[1] > length_m {
            s.reader().problem(&s.path("band_m"), format!("[{}, {}]", b[0], b[1]), format!("a band [y0, y1] within the lane, 0 <= y0 <= y1 <= lane.length_m = {length_m}"));
        }
        Some(b)
    } else {
        s.length_pair("band", [0.0, length_m], 0.0, 1e5);
        None
    };
    let spec = CurrentSpec {
        longshore_mps: s.f64("longshore_mps", d.longshore_mps, -10.0, 10.0),
        cross_shore_mps: s.f64("cross_shore_mps", d.cross_shore_mps, -10.0, 10.0),
        band_m,
        sd_mps: s.f64("sd_mps", d.sd_mps, 0.0, 5.0),
        tau_s: s.f64("tau_s", d.tau_s, 1.0, 1e7),
        update_s: s.uint("update_s", d.update_s as u64, 1, 86_400) as u32,
        rips: s.uint("rips", d.rips as u64, 0, 1000) as u32,
        rip_speed_mps: s.f64("rip_speed_mps", d.rip_speed_mps, 0.0, 10.0),
        rip_width_m: s.length("rip_width", d.rip_width_m, 0.01, 1e5),
        coupling: s.f64("coupling", d.coupling, 0.0, 1.0),
    };
    if spec.sd_mps > 0.0 && (duration_s as u64).div_ceil(spec.update_s as u64) > MAX_WINDOWS {
        s.reader().problem(&s.path("update_s"), spec.update_s.to_string(), format!("at least mission.duration_s / {MAX_WINDOWS} s when current.sd_mps > 0 (one fluctuation is drawn per update)"));
    }
    spec
}

/// A current's rules, compiled once per scenario (the `Force::Current` case of `MotionRules`).
#[derive(Debug, Clone)]
pub struct Current {
    pub spec: CurrentSpec,
    /// The band's y range (the whole plane when the band covers the lane).
    band: (f64, f64),
    /// Sub-steps' length, s (a move's drift is the velocity times this).
    dt: f64,
    /// The speed a vehicle pushed out of the lane returns at: its fastest, m/s.
    return_speed: f64,
}

impl Current {
    pub fn new(spec: &CurrentSpec, length_m: f64, substeps: u32, return_speed: f64) -> Current {
        let band = match spec.band_m {
            Some([y0, y1]) if y0 > 0.0 || y1 < length_m => (y0, y1),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        };
        Current { spec: spec.clone(), band, dt: 1.0 / substeps as f64, return_speed }
    }

    /// Whether the drift is the same everywhere (no band, no rips): then a run between updates
    /// is straight and the event engine's quiet runs apply.
    pub fn uniform(&self) -> bool {
        self.band.0 == f64::NEG_INFINITY && (self.spec.rips == 0 || self.spec.rip_speed_mps == 0.0)
    }

    /// The most the water moves a vehicle in a second, m (clipped fluctuation and rips included).
    pub fn max_speed(&self) -> f64 {
        let s = &self.spec;
        let f = CLIP_SD * s.sd_mps;
        let rip = if s.rips > 0 { s.rip_speed_mps } else { 0.0 };
        s.coupling * (math::hypot(s.longshore_mps.abs() + f, s.cross_shore_mps.abs() + f) + rip) * (1.0 + 1e-12)
    }

    /// Replication's water: the fluctuation's windows and the rips' positions, drawn from the
    /// current's own stream forked from `rng` (not advanced); `width_m` is the lane's.
    pub fn water(&self, rng: &Stream, width_m: f64, duration_s: u32) -> Water {
        let s = &self.spec;
        let mut rng = rng.fork(CURRENT);
        let k = s.coupling * self.dt;
        let mut windows = Vec::new();
        // each window's water speed, m/s
        let mut speeds = Vec::new();
        if s.sd_mps > 0.0 {
            // an Ornstein-Uhlenbeck process sampled every update_s: a first-order Gauss-Markov
            // sequence, started from its stationary law (common/navigation.rs)
            let n = (duration_s as u64).div_ceil(s.update_s as u64).max(1) as usize;
            let dt = s.update_s as f64;
            let mut ou = Markov::new(s.sd_mps, s.tau_s, dt, &mut rng);
            let mut ov = Markov::new(s.sd_mps, s.tau_s, dt, &mut rng);
            let clip = |e: f64| e.clamp(-CLIP_SD * s.sd_mps, CLIP_SD * s.sd_mps);
            for i in 0..n {
                if i > 0 {
                    ou.step(&mut rng);
                    ov.step(&mut rng);
                }
                let (u, v) = (s.longshore_mps + clip(ou.x), s.cross_shore_mps + clip(ov.x));
                speeds.push(math::hypot(u, v));
                windows.push((k * u, k * v));
            }
        } else {
            speeds.push(math::hypot(s.longshore_mps, s.cross_shore_mps));
            windows.push((k * s.longshore_mps, k * s.cross_shore_mps));
        }
        let rips: Vec<f64> = if s.rip_speed_mps > 0.0 { (0..s.rips).map(|_| rng.range(0.0, width_m)).collect() } else { Vec::new() };
        let rip = if rips.is_empty() { 0.0 } else { s.rip_speed_mps };
        Water {
            speeds: speeds.into_iter().map(|c| s.coupling * (c + rip) * (1.0 + 1e-12)).collect(),
            windows,
            update_s: s.update_s,
            band: self.band,
            rips,
            rip_half: 0.5 * s.rip_width_m,
            rip_move: -k * s.rip_speed_mps,
            return_move: self.return_speed * self.dt,
            k,
        }
    }
}

/// One replication's water, as a vehicle's move reads it: the drift of a move (one sub-step) at
/// a point and a mission second.
#[derive(Debug, Clone, PartialEq)]
pub struct Water {
    /// Per update window: a move's drift, coupling x velocity x sub-step, m.
    windows: Vec<(f64, f64)>,
    update_s: u32,
    band: (f64, f64),
    /// The rips' along-shore centres, m.
    rips: Vec<f64>,
    rip_half: f64,
    /// A rip's drift per move (offshore: toward y = 0), m.
    rip_move: f64,
    /// What a vehicle's fastest move gains against the water, m.
    return_move: f64,
    /// A move's drift per m/s of water: coupling x sub-step, s.
    k: f64,
    /// Per update window: the most the water moves a vehicle in a second, m (at most
    /// `Current::max_speed`).
    speeds: Vec<f64>,
}

impl Water {
    /// The update window of mission second `t` (second 1 is the first window's).
    #[inline]
    fn window(&self, t: u32) -> (f64, f64) {
        self.windows[self.index(t)]
    }

    /// The index of second `t`'s update window (second 1 is the first window's; past the last,
    /// the last).
    #[inline]
    fn index(&self, t: u32) -> usize {
        ((t.saturating_sub(1) / self.update_s) as usize).min(self.windows.len() - 1)
    }

    /// The water's velocity outside the rips in second `t` (inside the band), m/s: for traces.
    pub fn flow(&self, t: u32) -> (f64, f64) {
        let (dx, dy) = self.window(t);
        (dx / self.k, dy / self.k)
    }

    /// The most the water moves a vehicle in any of seconds `t0..=t1`, m: the fastest of their
    /// windows' velocities and a rip's, times the coupling (the avoidance sweep's bound,
    /// lane/events/sweep.rs).
    #[inline]
    pub fn max_speed_within(&self, t0: u32, t1: u32) -> f64 {
        self.speeds[self.index(t0)..=self.index(t1)].iter().copied().fold(0.0, f64::max)
    }

    /// The rips' along-shore centres, m.
    pub fn rips(&self) -> &[f64] {
        &self.rips
    }

    /// The last second of the window of second `t` (a quiet run's moves stay in one window).
    #[inline]
    pub fn window_end(&self, t: u32) -> u32 {
        if self.windows.len() == 1 {
            return u32::MAX;
        }
        (t.saturating_sub(1) / self.update_s + 1).saturating_mul(self.update_s)
    }

    /// The drift of a move starting at (x, y) in second `t`, m.
    #[inline]
    pub fn drift(&self, x: f64, y: f64, t: u32) -> (f64, f64) {
        if y < self.band.0 || y > self.band.1 {
            return (0.0, 0.0);
        }
        let (dx, mut dy) = self.window(t);
        for &r in &self.rips {
            if (x - r).abs() <= self.rip_half {
                dy += self.rip_move;
            }
        }
        (dx, dy)
    }

    /// `drift` where the water is uniform (no band, no rips: `Current::uniform`, the only water
    /// the event engine's quiet runs and one-pass seconds meet, `MotionRules::coasts`): the
    /// update window's alone, the same bits.
    #[inline(always)]
    pub fn uniform_drift(&self, t: u32) -> (f64, f64) {
        debug_assert!(self.band == (f64::NEG_INFINITY, f64::INFINITY) && self.rips.is_empty(), "not uniform water");
        self.window(t)
    }

    /// The step of a quiet second (one move of `speed` along `h` plus the uniform water's drift), a bound on
    /// the ground speed it makes (its length, widened by more than its rounding, and positive:
    /// a longer bound only shortens a run), and the last second it holds for. (Inlined into
    /// each plan: as a call it cost a current's vehicle-step 3 %, measured.)
    #[inline(always)]
    pub fn run_step(&self, hx: f64, hy: f64, speed: f64, t: u32) -> ((f64, f64), f64, u32) {
        let (cx, cy) = self.uniform_drift(t);
        let (dx, dy) = (hx * speed + cx, hy * speed + cy);
        ((dx, dy), (dx * dx + dy * dy).sqrt() * (1.0 + 1e-12) + 1e-12, self.window_end(t))
    }
}

/// Where the water takes a move that the lane's edge may stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ground {
    /// Inside: the move ends at (x, y) (the obstacles still to be asked).
    Move(f64, f64),
    /// The command itself leaves the lane: refused, as in still water.
    Refused,
    /// The water carries it out faster than it can return: swept out of the lane, to (x, y).
    Swept(f64, f64),
}

/// A move from (x, y) whose command ends at `still` and whose drift `d` takes it to `end`
/// (beyond the lane by more than `eps`): a vehicle pushed out tries to return; it can if its
/// fastest speed beats the water's outward component there, and then holds the edge (the
/// rectangle: the move's outward part is cancelled; a polygon: the drift is); else it is
/// swept out.
#[inline]
pub fn settle(area: &Area, water: &Water, still: (f64, f64), end: (f64, f64), d: (f64, f64), eps: f64) -> Ground {
    if !area.beyond(end.0, end.1, eps) {
        return Ground::Move(end.0, end.1);
    }
    settle_beyond(area, water, still, end, d, eps)
}

/// `settle` for a move whose end is beyond the lane (out of line: most moves end inside).
#[inline(never)]
fn settle_beyond(area: &Area, water: &Water, still: (f64, f64), end: (f64, f64), d: (f64, f64), eps: f64) -> Ground {
    let outward = match *area {
        Area::Rect { x0, y0, x1, y1 } => {
            let mut o: f64 = 0.0;
            if end.0 < x0 - eps { o = o.max(-d.0) }
            if end.0 > x1 + eps { o = o.max(d.0) }
            if end.1 < y0 - eps { o = o.max(-d.1) }
            if end.1 > y1 + eps { o = o.max(d.1) }
            o
        }
        Area::Poly(_) => math::hypot(d.0, d.1),
    };
    if outward >= water.return_move {
        return Ground::Swept(end.0, end.1);
    }
    if area.beyond(still.0, still.1, eps) {
        return Ground::Refused;
    }
    match *area {
        Area::Rect { x0, y0, x1, y1 } => Ground::Move(end.0.clamp(x0, x1), end.1.clamp(y0, y1)),
        Area::Poly(_) => Ground::Move(still.0, still.1),
    }
}

/// A quiet run's moves from (x, y) in a uniform current: the command `cmd` plus the drift `d`
/// each, settled as `drift_move` settles them (`settle`). Returns the step every such move
/// makes and how many moves make it (0: not even the first). On an axis where the vehicle
/// holds the rectangle's edge (the drift pushes it against it, it can return: `settle` clamps
/// it back) the step is 0, the same clamp each move; the same where its step is too small to move it;
/// on a free axis the move's end and its command's end stay inside the lane by the drift's size. A polygon lane's run is the first
/// move's step with no bound of its own (its zone's edge band, inside the lane, bounds it).
/// (Inlined, as `Water::run_step`: a call cost 0.5 %, measured.)
#[inline(always)]
pub fn run_moves(area: &Area, water: &Water, (x, y): (f64, f64), cmd: (f64, f64), d: (f64, f64), eps: f64) -> ((f64, f64), f64) {
    let step = (cmd.0 + d.0, cmd.1 + d.1);
    let end = (x + step.0, y + step.1);
    if let Area::Rect { x0, y0, x1, y1 } = *area {
        // most runs: settle moves a vehicle to its move's end while that lies inside the lane
        if !area.beyond(end.0, end.1, eps) {
            let jx = if step.0 == 0.0 { f64::INFINITY } else { moves_between(x, step.0, x0, x1) };
            let jy = if step.1 == 0.0 { f64::INFINITY } else { moves_between(y, step.1, y0, y1) };
            return (step, jx.min(jy));
        }
    }
    let Ground::Move(nx, ny) = settle(area, water, (x + cmd.0, y + cmd.1), end, d, eps) else {
        return (step, 0.0);
    };
    let Area::Rect { x0, y0, x1, y1 } = *area else {
        return (step, if (nx, ny) == end { f64::INFINITY } else { 0.0 });
    };
    // per axis: free (the move ends where its step takes it) or held at the edge (it stays)
    let axis = |p: f64, s: f64, n: f64, e: f64, lo: f64, hi: f64, c: f64| {
        if n == p {
            (0.0, f64::INFINITY)
        } else if n == e {
            (s, moves_between(p, s, lo + c.abs(), hi - c.abs()))
        } else {
            (s, 0.0)
        }
    };
    let (sx, jx) = axis(x, step.0, nx, end.0, x0, x1, d.0);
    let (sy, jy) = axis(y, step.1, ny, end.1, y0, y1, d.1);
    ((sx, sy), jx.min(jy))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn current(spec: CurrentSpec) -> Current {
        Current::new(&spec, 384.0, 1, 0.6)
    }

    #[test]
    fn a_marker_drifts_coupling_times_current_times_t() {
        // 0.25 m/s longshore, -0.125 m/s cross-shore, coupling 0.5: after 1000 one-second
        // moves of nothing commanded, exactly 125 m and -62.5 m (every sum is exact in binary)
        let c = current(CurrentSpec { longshore_mps: 0.25, cross_shore_mps: -0.125, coupling: 0.5, ..Default::default() });
        let w = c.water(&Stream::new(1, 0), 45.72, 3600);
        let (mut x, mut y) = (0.0, 0.0);
        for t in 1..=1000 {
            let (dx, dy) = w.drift(x, y, t);
            x += dx;
            y += dy;
        }
        assert_eq!((x, y), (0.5 * 0.25 * 1000.0, 0.5 * -0.125 * 1000.0));
    }

    #[test]
    fn fluctuation_is_held_over_a_window_and_has_its_sd() {
        let c = current(CurrentSpec { longshore_mps: 0.2, sd_mps: 0.1, tau_s: 60.0, update_s: 30, ..Default::default() });
        let w = c.water(&Stream::new(3, 0), 45.72, 30 * 20_000);
        assert_eq!(w.drift(1.0, 1.0, 1), w.drift(1.0, 1.0, 30));
        assert_ne!(w.drift(1.0, 1.0, 30), w.drift(1.0, 1.0, 31));
        assert_eq!(w.window_end(1), 30);
        assert_eq!(w.window_end(31), 60);
        // 20 000 windows, autocorrelation exp(-1/2) per window: the s.d. of the sample variance
        // is about sd^2 sqrt(2 (1 + a^2) / (n (1 - a^2))); mean within 3 of its standard errors
        let xs: Vec<f64> = (0..20_000).map(|i| w.drift(0.0, 0.0, 1 + 30 * i).0 - 0.2).collect();
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        let a = crate::common::math::exp(-0.5);
        let mean_se = 0.1 * ((1.0 + a) / (1.0 - a) / n).sqrt();
        let var_se = 0.01 * (2.0 * (1.0 + a * a) / (n * (1.0 - a * a))).sqrt();
        assert!(mean.abs() < 3.0 * mean_se, "mean {mean}");
        assert!((var - 0.01).abs() < 3.0 * var_se + 1e-4, "var {var}");
    }

    #[test]
    fn uniform_water_drifts_alike_everywhere() {
        // the engine's `uniform_drift` gives `drift`'s bits wherever the vehicle is, every second
        let c = current(CurrentSpec { longshore_mps: 0.15, cross_shore_mps: -0.05, sd_mps: 0.1, update_s: 7, coupling: 0.7, rips: 2, rip_speed_mps: 0.0, ..Default::default() });
        assert!(c.uniform());
        let w = c.water(&Stream::new(5, 1), 45.72, 700);
        for t in 1..=710 {
            for (x, y) in [(0.0, 0.0), (12.5, 300.0), (-3.0, 1e4)] {
                assert_eq!(w.uniform_drift(t), w.drift(x, y, t), "second {t} at ({x}, {y})");
            }
        }
    }

    #[test]
    fn the_replications_fastest_water_bounds_every_second_and_the_scenarios() {
        // the avoidance sweep's reach (lane/events/sweep.rs): a second's drift (one sub-step's
        // move here) never exceeds its windows' max_speed_within, which never exceeds the
        // clipped bound
        let c = current(CurrentSpec { longshore_mps: 0.1, cross_shore_mps: -0.05, sd_mps: 0.05, update_s: 10, coupling: 0.8, ..Default::default() });
        let w = c.water(&Stream::new(5, 0), 45.72, 36_000);
        let within = |t0: u32, t1: u32| (t0..=t1).map(|t| { let (dx, dy) = w.drift(1.0, 1.0, t); crate::common::math::hypot(dx, dy) }).fold(0.0, f64::max);
        // the whole mission, then a few seconds: the windows they fall in (10 s each)
        assert!(w.max_speed_within(1, 36_000) < c.max_speed());
        for (t0, t1) in [(1, 36_000), (1, 1), (1, 10), (5, 25), (9, 11), (35_990, 36_000)] {
            let m = w.max_speed_within(t0, t1);
            assert!(within(t0, t1) <= m && m <= within(t0, t1) * (1.0 + 1e-9), "{t0}..={t1}");
        }
        assert_eq!(w.max_speed_within(35_990, 99_999), w.max_speed_within(35_990, 36_000));
        let rip = current(CurrentSpec { longshore_mps: 0.2, rips: 2, rip_speed_mps: 0.5, ..Default::default() });
        assert_eq!(rip.water(&Stream::new(5, 0), 45.72, 3600).max_speed_within(1, 3600), rip.max_speed());
    }

    #[test]
    fn rips_flow_offshore_inside_the_band_only() {
        let c = current(CurrentSpec { rips: 1, rip_speed_mps: 1.0, rip_width_m: 10.0, band_m: Some([50.0, 150.0]), ..Default::default() });
        assert!(!c.uniform());
        let w = c.water(&Stream::new(4, 0), 45.72, 3600);
        let r = w.rips[0];
        assert_eq!(w.drift(r + 4.9, 100.0, 1), (0.0, -1.0));
        assert_eq!(w.drift(r + 5.1, 100.0, 1), (0.0, 0.0));
        assert_eq!(w.drift(r, 160.0, 1), (0.0, 0.0));
    }

    #[test]
    fn the_edge_holds_a_vehicle_that_can_return_and_sweeps_one_that_cannot() {
        let area = Area::Rect { x0: 0.0, y0: 0.0, x1: 10.0, y1: 10.0 };
        let weak = current(CurrentSpec { longshore_mps: 0.5, ..Default::default() }).water(&Stream::new(1, 0), 10.0, 100);
        let strong = current(CurrentSpec { longshore_mps: 0.8, ..Default::default() }).water(&Stream::new(1, 0), 10.0, 100);
        // up the right edge, pushed outward: held at the edge, or swept out
        assert_eq!(settle(&area, &weak, (10.0, 5.3), (10.5, 5.3), (0.5, 0.0), 1e-9), Ground::Move(10.0, 5.3));
        assert_eq!(settle(&area, &strong, (10.0, 5.3), (10.8, 5.3), (0.8, 0.0), 1e-9), Ground::Swept(10.8, 5.3));
        // steering out of the lane itself: refused as in still water
        assert_eq!(settle(&area, &weak, (10.2, 5.0), (10.7, 5.0), (0.5, 0.0), 1e-9), Ground::Refused);
        assert_eq!(settle(&area, &weak, (5.0, 5.0), (5.5, 5.0), (0.5, 0.0), 1e-9), Ground::Move(5.5, 5.0));
    }
}
