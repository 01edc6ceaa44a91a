//! A vehicle's search plan in its zone: random search (II.C, the thesis) or the lawnmower (II.A,
//! `lawnmower`). Every policy branch of a vehicle's second is a question to its plan, and the
//! fleet's plans are drawn up here; a new policy is a new case here (and its own module beside
//! `lawnmower`), plus its name in `spec::Policy`.

pub mod lawnmower;

use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use crate::lane::spec::{Policy, Scenario, TbhcClock};
use crate::lane::lane::{Corner, Lane};
use lawnmower::{Lawn, ON_TRACK};

/// What a move or a block brought: hold the heading, turn to a new one, or the plan is done.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Turn {
    Hold,
    Turn(Heading),
    Done,
}

/// The plans of a fleet under `policy`: vehicle i searches zone `zones[i]`, from the left
/// release corner if `left[i]`; `spacing` is the lawnmower's track spacing.
pub fn for_fleet(policy: Policy, lane: &Lane, zones: &[usize], left: &[bool], spacing: f64) -> Vec<SearchPlan> {
    match policy {
        Policy::Random => vec![SearchPlan::Random; zones.len()],
        Policy::Lawnmower => lawnmower::assign(lane, zones, left, spacing).into_iter().map(SearchPlan::Lawnmower).collect(),
    }
}

/// Whether quiet-second skipping is exact under `policy` (a quiet run assumes random search:
/// straight runs between periodic turns).
pub fn coasts(policy: Policy) -> bool {
    matches!(policy, Policy::Random)
}

#[derive(Debug, Clone, PartialEq)]
pub enum SearchPlan {
    /// Random search: forward for TBHC, stop, a random turn (II.C).
    Random,
    /// Parallel tracks across the lane (II.A); random search after the last track.
    Lawnmower(Lawn),
}

impl SearchPlan {
    /// The lawnmower's plan, if the vehicle follows one.
    pub fn lawn(&self) -> Option<&Lawn> {
        match self {
            SearchPlan::Random => None,
            SearchPlan::Lawnmower(l) => Some(l),
        }
    }

    /// Whether the periodic heading change applies (random search: forward for TBHC, then turn).
    #[inline]
    pub fn turns_periodically(&self) -> bool {
        matches!(self, SearchPlan::Random)
    }

    /// The heading the plan commands now (the lawnmower's leg or step-over), if it commands one:
    /// at zone entry, after a position check and after a classification (the lawnmower holds its
    /// track past the object whatever the call).
    #[inline]
    pub fn track_heading(&self) -> Option<Heading> {
        match self {
            SearchPlan::Random => None,
            SearchPlan::Lawnmower(l) => Some(l.heading()),
        }
    }

    /// Whether transit has brought the vehicle to its zone (random search: its true y at the
    /// zone's seaward bound) or to its first track (lawnmower, by position fix). The fix is read
    /// only by a plan that uses it (common/navigation.rs draws it when read).
    #[inline]
    pub fn arrived(&self, y: f64, believed_y: impl FnOnce() -> f64, zone_lo: f64) -> bool {
        match self {
            SearchPlan::Random => y >= zone_lo,
            SearchPlan::Lawnmower(l) => believed_y() >= l.first_y() - ON_TRACK,
        }
    }

    /// The length of the next move: `len`, but on the lawnmower the move that reaches the next
    /// track (in transit or stepping over) is cut short so as to end on it, not up to a move
    /// beyond it (which would open gaps of up to s + U between tracks).
    #[inline]
    pub fn move_len(&self, len: f64, in_transit: bool, believed_y: impl FnOnce() -> f64) -> f64 {
        let SearchPlan::Lawnmower(l) = self else { return len };
        match in_transit {
            true => len.min((l.first_y() - believed_y()).max(ON_TRACK)),
            false if l.stepping => l.step_len(len, believed_y()),
            false => len,
        }
    }

    /// After a move, given the believed position: the lawnmower's turn at a leg's or a
    /// step-over's end; None for random search (whose boundary rule applies; no fix is read).
    #[inline]
    pub fn after_move(&mut self, belief: impl FnOnce() -> (f64, f64)) -> Option<Turn> {
        match self {
            SearchPlan::Random => None,
            SearchPlan::Lawnmower(l) => {
                let (bx, by) = belief();
                Some(l.after_move(bx, by))
            }
        }
    }

    /// The way ahead is blocked (the lane's edge, a known rock): the lawnmower ends its leg or
    /// step-over; None for random search (whose own rule applies).
    #[inline]
    pub fn blocked(&mut self) -> Option<Turn> {
        match self {
            SearchPlan::Random => None,
            SearchPlan::Lawnmower(l) => Some(l.blocked()),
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
