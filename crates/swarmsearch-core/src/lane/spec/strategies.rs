//! `search.policy` and the keys of the swarm literature's strategies (issue #26): the Lévy walk's
//! exponent and shortest flight, the correlated random walk's turn spread. Each key is read only
//! for its own policy: given with another policy it would be ignored, so it is refused.

use crate::common::reader::Section;
use serde::Serialize;

/// The search policy (`search.policy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Policy {
    Random,
    Lawnmower,
    /// Lévy walk (lane/policy/levy.rs).
    Levy,
    /// Correlated random walk (lane/policy/crw.rs).
    Crw,
    /// Expanding square from a start point in the zone (lane/policy/spiral.rs).
    Spiral,
}

const NAMES: [&str; 5] = ["random", "lawnmower", "levy", "crw", "spiral"];

/// The strategies' own settings, each present only under its policy (so a scenario of another
/// policy resolves as before).
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct StrategySpec {
    /// Lévy walk: flight lengths l >= levy_min_m with density ∝ l^-mu, 1 < mu <= 3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub levy_mu: Option<f64>,
    /// Lévy walk: the shortest flight, m (default: the thesis's leg, TBHC 9 s at 1 ft/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub levy_min_m: Option<f64>,
    /// Correlated random walk: the standard deviation of the wrapped-normal turn, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turn_sd_deg: Option<f64>,
}

/// Defaults and bounds (docs/limits.md).
pub const LEVY_MU: (f64, f64, f64) = (2.0, 1.0, 3.0);
pub const LEVY_MIN_M: (f64, f64, f64) = (2.7432, 1e-3, 1e4);
pub const TURN_SD_DEG: (f64, f64, f64) = (45.0, 0.0, 360.0);

/// `search.policy`, its track spacing (NaN: not given) and the strategies' keys.
pub fn read_policy(s: &Section) -> (Policy, f64, StrategySpec) {
    let policy = match s.choice("policy", "random", &NAMES).as_str() {
        "lawnmower" => Policy::Lawnmower,
        "levy" => Policy::Levy,
        "crw" => Policy::Crw,
        "spiral" => Policy::Spiral,
        _ => Policy::Random,
    };
    // NaN: not given, 2 x the sensor radius once that is known
    let spacing = s.length("track_spacing", f64::NAN, 1e-3, 1e4);
    let name = NAMES[policy as usize];
    // a key of another policy: marked read (not also "unknown") and refused
    let refuse = |key: &str, own: Policy| {
        if policy != own && s.value(key).is_some() {
            let own = NAMES[own as usize];
            s.reader().problem(&s.path(key), "(given)", format!("no {key} while search.policy = \"{name}\" (it would be ignored): set search.policy = \"{own}\""));
        }
    };
    let mut st = StrategySpec::default();
    if policy == Policy::Levy {
        let (d, lo, hi) = LEVY_MU;
        let mu = s.f64("levy_mu", d, lo, hi);
        if mu <= lo {
            s.reader().problem(&s.path("levy_mu"), format!("{mu}"), "a number in (1, 3] (mu = 1 is not a normalisable power law)");
        }
        st.levy_mu = Some(mu);
        let (d, lo, hi) = LEVY_MIN_M;
        st.levy_min_m = Some(s.length("levy_min", d, lo, hi));
    }
    for key in ["levy_mu", "levy_min_m", "levy_min_ft", "levy_min_yd"] {
        refuse(key, Policy::Levy);
    }
    if policy == Policy::Crw {
        let (d, lo, hi) = TURN_SD_DEG;
        st.turn_sd_deg = Some(s.f64("turn_sd_deg", d, lo, hi));
    }
    refuse("turn_sd_deg", Policy::Crw);
    (policy, spacing, st)
}
