//! A vehicle's search plan in its zone: random search (II.C, the thesis), the lawnmower (II.A,
//! `lawnmower`), or a strategy of the swarm literature (issue #26): the Lévy walk (`levy`), the
//! correlated random walk (`crw`), the expanding square (`spiral`). Every policy branch of a
//! vehicle's second is a question to its plan, and the fleet's plans are drawn up here; a new
//! policy is a new case here (and its own module beside these), plus its name in `spec::Policy`.

pub mod crw;
pub mod lawnmower;
pub mod levy;
pub mod spiral;

use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use crate::lane::spec::{Policy, Scenario, TbhcClock};
use crate::lane::lane::{Corner, Lane};
use crw::Crw;
use lawnmower::{Lawn, ON_TRACK};
use levy::Levy;
use spiral::Spiral;

/// Keys of the strategies' streams (one per vehicle, forked from the replication's stream
/// without advancing it), so that random search draws exactly what it always drew.
const LEVY: u64 = 0x1E77_F116_0000_0026;
const CRW: u64 = 0xC0_0000_0000_0026;

/// What a move or a block brought: hold the heading, turn to a new one, or the plan is done.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Turn {
    Hold,
    Turn(Heading),
    Done,
}

/// The plans of a fleet under the search rules: vehicle i searches zone `zones[i]`, from the
/// left release corner if `left[i]`; `spacing` is the lawnmower's and the spiral's track
/// spacing; the Lévy walk's and the CRW's streams are forked from `rng`.
pub fn for_fleet(rules: &SearchRules, lane: &Lane, zones: &[usize], left: &[bool], spacing: f64, rng: &Stream) -> Vec<SearchPlan> {
    let n = zones.len() as u64;
    match rules.policy {
        Policy::Random => vec![SearchPlan::Random; zones.len()],
        Policy::Lawnmower => lawnmower::assign(lane, zones, left, spacing).into_iter().map(SearchPlan::Lawnmower).collect(),
        Policy::Levy => (0..n)
            .map(|i| SearchPlan::Levy(Levy::new(rng.fork(LEVY ^ i), rules.levy_mu, rules.levy_min_m, rules.speed, rules.turn_range)))
            .collect(),
        Policy::Crw => (0..n).map(|i| SearchPlan::Crw(Crw { rng: rng.fork(CRW ^ i), sd: rules.turn_sd })).collect(),
        Policy::Spiral => spiral::assign(lane, zones, spacing).into_iter().map(SearchPlan::Spiral).collect(),
    }
}

/// Whether quiet-second skipping is exact under `policy` (a quiet run assumes straight runs
/// between heading changes whose second the plan knows in advance: random search, the Lévy
/// walk's flights, the CRW's TBHC, the spiral's legs (`Spiral::quiet_s`); the lawnmower's legs
/// and step-overs end by position fix).
pub fn coasts(policy: Policy) -> bool {
    !matches!(policy, Policy::Lawnmower)
}

#[derive(Debug, Clone, PartialEq)]
pub enum SearchPlan {
    /// Random search: forward for TBHC, stop, a random turn (II.C).
    Random,
    /// Parallel tracks across the lane (II.A); random search after the last track.
    Lawnmower(Lawn),
    /// Lévy flights, each ended by a position check and a turn (levy.rs).
    Levy(Levy),
    /// Random search's rhythm with wrapped-normal turns (crw.rs).
    Crw(Crw),
    /// An expanding square from a start point in the zone; random search after it (spiral.rs).
    Spiral(Spiral),
}

impl SearchPlan {
    /// The lawnmower's plan, if the vehicle follows one.
    pub fn lawn(&self) -> Option<&Lawn> {
        match self {
            SearchPlan::Lawnmower(l) => Some(l),
            _ => None,
        }
    }

    /// The spiral's plan, if the vehicle follows one.
    pub fn spiral(&self) -> Option<&Spiral> {
        match self {
            SearchPlan::Spiral(s) => Some(s),
            _ => None,
        }
    }

    /// Whether the periodic heading change applies (random search and the CRW: forward for
    /// TBHC, then turn; the Lévy walk: forward for the flight, then turn).
    #[inline]
    pub fn turns_periodically(&self) -> bool {
        matches!(self, SearchPlan::Random | SearchPlan::Levy(_) | SearchPlan::Crw(_))
    }

    /// The Lévy walk's current flight, in seconds of free motion (its heading change falls due
    /// when the since-turn clock reaches it, whatever `tbhc_clock`); None for the others.
    #[inline]
    pub fn flight_s(&self) -> Option<u32> {
        match self {
            SearchPlan::Levy(l) => Some(l.flight_s),
            _ => None,
        }
    }

    /// The heading after a position check: the plan's track, or its own turn from `h` (Lévy,
    /// CRW, from their streams); None for random search (whose turn the rules draw).
    #[inline]
    pub fn new_heading(&mut self, h: Heading) -> Option<Heading> {
        match self {
            SearchPlan::Random => None,
            SearchPlan::Levy(l) => Some(l.turn(h)),
            SearchPlan::Crw(c) => Some(c.turn(h)),
            _ => self.track_heading(),
        }
    }

    /// At zone entry, at the believed position: the heading the plan commands (the lawnmower's
    /// first leg, the way to the spiral's start), if it commands one (no dispersal then).
    #[inline]
    pub fn enter(&mut self, belief: impl FnOnce() -> (f64, f64)) -> Option<Heading> {
        match self {
            SearchPlan::Spiral(s) => {
                let (bx, by) = belief();
                Some(s.enter(bx, by))
            }
            _ => self.track_heading(),
        }
    }

    /// The zone's edge reflected the heading: the Lévy walk's flight ends there, a new one
    /// begins (returns whether the since-turn clock restarts).
    #[inline]
    pub fn reflected(&mut self) -> bool {
        match self {
            SearchPlan::Levy(l) => {
                l.new_flight();
                true
            }
            _ => false,
        }
    }

    /// The heading the plan commands now (the lawnmower's leg or step-over), if it commands one:
    /// at zone entry, after a position check and after a classification (the lawnmower holds its
    /// track past the object whatever the call).
    #[inline]
    pub fn track_heading(&self) -> Option<Heading> {
        match self {
            SearchPlan::Lawnmower(l) => Some(l.heading()),
            SearchPlan::Spiral(s) => Some(s.heading()),
            _ => None,
        }
    }

    /// Whether transit has brought the vehicle to its zone (random search: its true y at the
    /// zone's seaward bound) or to its first track (lawnmower, by position fix). The fix is read
    /// only by a plan that uses it (common/navigation.rs draws it when read).
    #[inline]
    pub fn arrived(&self, y: f64, believed_y: impl FnOnce() -> f64, zone_lo: f64) -> bool {
        match self {
            SearchPlan::Lawnmower(l) => believed_y() >= l.first_y() - ON_TRACK,
            _ => y >= zone_lo,
        }
    }

    /// The length of the next move: `len`, but on the lawnmower the move that reaches the next
    /// track (in transit or stepping over) is cut short so as to end on it, not up to a move
    /// beyond it (which would open gaps of up to s + U between tracks).
    #[inline]
    pub fn move_len(&self, len: f64, in_transit: bool, belief: impl FnOnce() -> (f64, f64)) -> f64 {
        if let SearchPlan::Spiral(s) = self {
            // the spiral's move that reaches its leg's goal ends on it
            if in_transit {
                return len;
            }
            let (bx, by) = belief();
            return len.min(s.left(bx, by).max(ON_TRACK));
        }
        let SearchPlan::Lawnmower(l) = self else { return len };
        let believed_y = || belief().1;
        match in_transit {
            true => len.min((l.first_y() - believed_y()).max(ON_TRACK)),
            false if l.stepping => l.step_len(len, believed_y()),
            false => len,
        }
    }

    /// After a move (`step`, its true displacement), given the believed position: the
    /// lawnmower's or the spiral's turn at a leg's (or a step-over's) end; None for the walks
    /// (whose boundary rule applies; no fix is read).
    #[inline]
    pub fn after_move(&mut self, belief: impl FnOnce() -> (f64, f64), step: (f64, f64)) -> Option<Turn> {
        match self {
            SearchPlan::Lawnmower(l) => {
                let (bx, by) = belief();
                Some(l.after_move(bx, by))
            }
            SearchPlan::Spiral(s) => {
                let (bx, by) = belief();
                Some(s.after_move(bx, by, step))
            }
            _ => None,
        }
    }

    /// The way ahead is blocked (the lane's edge, a known rock): the lawnmower ends its leg or
    /// step-over; None for random search (whose own rule applies).
    #[inline]
    pub fn blocked(&mut self) -> Option<Turn> {
        match self {
            SearchPlan::Lawnmower(l) => Some(l.blocked()),
            SearchPlan::Spiral(s) => Some(s.blocked()),
            _ => None,
        }
    }
}

/// The search's rules: the policy, and random search's turns, stops and dispersal (II.C).
#[derive(Debug, Clone)]
pub struct SearchRules {
    pub policy: Policy,
    pub position_check_s: u32,
    pub dispersal_s: u32,
    /// Dispersal heading range from the left corner, radians.
    pub dispersal: [f64; 2],
    /// Random turns are uniform in [-turn_range, turn_range], radians.
    pub turn_range: f64,
    pub tbhc_s: u32,
    pub tbhc_clock: TbhcClock,
    /// The Lévy walk's exponent and shortest flight (m), the search speed its flights are timed
    /// at (m/s), and the CRW's turn spread (radians); unused by the other policies.
    pub levy_mu: f64,
    pub levy_min_m: f64,
    pub speed: f64,
    pub turn_sd: f64,
}

impl SearchRules {
    pub fn new(sc: &Scenario) -> SearchRules {
        SearchRules {
            policy: sc.search.policy,
            position_check_s: sc.search.position_check_s,
            dispersal_s: sc.search.dispersal_s,
            dispersal: sc.search.dispersal_heading_deg.map(f64::to_radians),
            turn_range: sc.search.turn_range_deg.to_radians(),
            tbhc_s: sc.search.tbhc_s,
            tbhc_clock: sc.search.tbhc_clock,
            levy_mu: sc.search.strategy.levy_mu.unwrap_or(f64::NAN),
            levy_min_m: sc.search.strategy.levy_min_m.unwrap_or(f64::NAN),
            speed: sc.fleet.search_speed_mps,
            turn_sd: sc.search.strategy.turn_sd_deg.unwrap_or(0.0).to_radians(),
        }
    }

    /// A random heading change, uniform in [-turn_range, +turn_range] (II.C; ch_dir, rand_pi(1|2)).
    pub fn random_turn(&self, h: Heading, rng: &mut Stream) -> Heading {
        h.rotated(rng.range(-self.turn_range, self.turn_range))
    }

    /// The dispersal heading at zone entry: uniform in the range from the left corner,
    /// mirrored about the lane's axis from the right corner (II.C; chk_zone, rand_pi(3)).
    pub fn dispersal_heading(&self, corner: Corner, rng: &mut Stream) -> Heading {
        let a = rng.range(self.dispersal[0], self.dispersal[1]);
        Heading::from_angle(match corner {
            Corner::Left => a,
            Corner::Right => std::f64::consts::PI - a,
        })
    }
}
