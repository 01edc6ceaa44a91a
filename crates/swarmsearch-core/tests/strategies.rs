//! The swarm literature's search strategies (issue #26): the Lévy walk's flight lengths follow
//! the power law (a Kolmogorov–Smirnov test), the correlated random walk's turns have the set
//! spread, the expanding square's first legs are where they should be, and every new key is
//! validated.

use serde_json::json;
use std::path::Path;
use swarmsearch_core::common::geometry::Heading;
use swarmsearch_core::common::math;
use swarmsearch_core::common::rng::Stream;
use swarmsearch_core::lane::policy::crw::Crw;
use swarmsearch_core::lane::policy::levy::{flight_length, Levy};
use swarmsearch_core::lane::policy::spiral::Spiral;
use swarmsearch_core::lane::policy::Turn;
use swarmsearch_core::{Model, Scenario};

fn scenario(v: serde_json::Value) -> Scenario {
    Scenario::from_value(&v, Path::new(".")).expect("valid scenario")
}

fn problems(v: serde_json::Value) -> Vec<(String, String)> {
    Scenario::from_value(&v, Path::new(".")).unwrap_err().problems.into_iter().map(|p| (p.path, p.allowed)).collect()
}

/// The Kolmogorov–Smirnov distance of `xs` from the CDF `f`.
fn ks(mut xs: Vec<f64>, f: impl Fn(f64) -> f64) -> f64 {
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = xs.len() as f64;
    xs.iter().enumerate().map(|(i, &x)| (f(x) - i as f64 / n).abs().max(((i + 1) as f64 / n - f(x)).abs())).fold(0.0, f64::max)
}

#[test]
fn levy_flight_lengths_follow_the_power_law() {
    let n = 10_000;
    // the KS critical value at the 1 % level is 1.628 / sqrt(n)
    let crit = 1.628 / (n as f64).sqrt();
    for (k, &mu) in [1.5, 2.0, 2.5, 3.0].iter().enumerate() {
        let l0 = 2.7432;
        let mut rng = Stream::new(26, k as u64);
        let xs: Vec<f64> = (0..n).map(|_| flight_length(&mut rng, mu, l0)).collect();
        assert!(xs.iter().all(|&x| x >= l0));
        let d = ks(xs.clone(), |x| 1.0 - math::powf(x / l0, 1.0 - mu));
        assert!(d < crit, "mu {mu}: KS distance {d} >= {crit}");
        // and not another exponent's law (the test has power)
        let other = ks(xs, |x| 1.0 - math::powf(x / l0, 1.0 - (mu + 0.25)));
        assert!(other > crit, "mu {mu}: indistinguishable from mu + 0.25 ({other})");
    }
}

#[test]
fn a_levy_flight_lasts_its_length_at_search_speed() {
    let speed = 0.3048;
    let mut l = Levy::new(Stream::new(3, 0), 2.0, 2.7432, speed, std::f64::consts::PI);
    let mut copy = Stream::new(3, 0);
    let mut h = Heading { x: 1.0, y: 0.0 };
    for _ in 0..1000 {
        // the plan's stream: a flight length, then (at the flight's end) a turn and the next length
        let len = flight_length(&mut copy, 2.0, 2.7432);
        assert_eq!(l.flight_s, ((len / speed).ceil().min(1e9)) as u32);
        let a = copy.range(-std::f64::consts::PI, std::f64::consts::PI);
        let next = l.turn(h);
        assert!((h.rotated(a).x - next.x).abs() < 1e-15 && (h.rotated(a).y - next.y).abs() < 1e-15);
        h = next;
    }
}

#[test]
fn crw_turns_have_the_set_spread() {
    let n = 10_000;
    // a narrow spread: the angles' standard deviation (SE sigma / sqrt(2 n))
    let sd = 30f64.to_radians();
    let mut c = Crw { rng: Stream::new(5, 0), sd };
    let a: Vec<f64> = (0..n).map(|_| c.turn_angle()).collect();
    let mean = a.iter().sum::<f64>() / n as f64;
    let s = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n as f64 - 1.0)).sqrt();
    assert!(mean.abs() < 3.0 * sd / (n as f64).sqrt(), "mean {mean}");
    assert!((s - sd).abs() < 3.0 * sd / (2.0 * n as f64).sqrt(), "sd {s} vs {sd}");
    // a wide one, wrapped: the headings' turn has mean cosine exp(-sigma^2 / 2)
    let sd = 120f64.to_radians();
    let mut c = Crw { rng: Stream::new(6, 0), sd };
    let mut h = Heading { x: 0.0, y: 1.0 };
    let cosines: Vec<f64> = (0..n)
        .map(|_| {
            let next = c.turn(h);
            let cos = h.x * next.x + h.y * next.y;
            h = next;
            cos
        })
        .collect();
    let m = cosines.iter().sum::<f64>() / n as f64;
    let expect = math::exp(-sd * sd / 2.0);
    let var = (1.0 + math::exp(-2.0 * sd * sd)) / 2.0 - expect * expect;
    assert!((m - expect).abs() < 3.0 * (var / n as f64).sqrt(), "mean cosine {m} vs {expect}");
}

#[test]
fn the_spirals_first_legs_run_round_the_start() {
    // one zone, one vehicle: the start is the zone's centre, the pitch the track spacing
    let sc = scenario(json!({"lane": {"zones": 1}, "fleet": {"vehicles": 1}, "search": {"policy": "spiral"},
                              "targets": {"layout": "uniform", "count": 1}, "mission": {"duration_s": 3000}}));
    let m = Model::new(sc);
    let (cx, cy) = (45.72 / 2.0, 384.048 / 2.0);
    let d = 2.0 * 0.6096;
    let corners = [(cx, cy), (cx + d, cy), (cx + d, cy + d), (cx - d, cy + d), (cx - d, cy - d), (cx + 2.0 * d, cy - d),
                   (cx + 2.0 * d, cy + 2.0 * d), (cx - 2.0 * d, cy + 2.0 * d), (cx - 2.0 * d, cy - 2.0 * d)];
    let mut path = Vec::new();
    m.replicate_with(1, 0, |_, fleet, _| path.push((fleet[0].pose.x, fleet[0].pose.y)));
    // the corners are reached in order (each move that reaches a corner ends on it)
    let mut from = 0;
    for (k, c) in corners.iter().enumerate() {
        let at = path[from..].iter().position(|p| (p.0 - c.0).abs() < 1e-6 && (p.1 - c.1).abs() < 1e-6);
        let at = at.unwrap_or_else(|| panic!("corner {k} {c:?} not reached after second {from}"));
        from += at + 1;
        // between corners the legs are straight: along one axis
        if k > 0 {
            let p = corners[k - 1];
            assert!(p.0 == c.0 || p.1 == c.1);
        }
    }
}

#[test]
fn a_zones_spirals_interleave_and_end_once_beyond_the_zone() {
    let sc = scenario(json!({"fleet": {"vehicles": 10}, "search": {"policy": "spiral", "track_spacing_m": 1.5}}));
    let m = Model::new(sc);
    let mut fleet = m.fleet(1, 0, 0);
    m.equip(&mut fleet, &Stream::new(1, 0));
    // 2 vehicles per zone: starts s/2 either side of the zone's centre, pitch 2 s
    let zone0: Vec<&Spiral> = fleet.iter().filter(|v| v.assignment.zone == 0).map(|v| v.assignment.plan.spiral().unwrap()).collect();
    let (lo, hi) = m.field.lane.zone(0);
    assert_eq!(zone0.len(), 2);
    for (j, s) in zone0.iter().enumerate() {
        let off = (j as f64 - 0.5) * 1.5;
        assert!((s.start.0 - (45.72 / 2.0 + off)).abs() < 1e-12 && (s.start.1 - ((lo + hi) / 2.0 + off)).abs() < 1e-12);
        assert_eq!(s.pitch, 3.0);
    }
    // driven leg by leg: every goal in the zone, the spiral done once a corner is beyond it both ways
    let mut s = zone0[0].clone();
    s.enter(s.start.0, s.start.1);
    let [x0, x1, y0, y1] = s.bounds;
    let mut legs = 0;
    loop {
        let (gx, gy) = s.goal;
        assert!((x0..=x1).contains(&gx) && (y0..=y1).contains(&gy));
        let step = (s.dir.x, s.dir.y);
        match s.after_move(gx, gy, step) {
            Turn::Done => break,
            Turn::Turn(_) => legs += 1,
            Turn::Hold => unreachable!("at the goal"),
        }
    }
    let (ring_x, ring_y) = (((x1 - x0) / 2.0 / 3.0).ceil(), ((y1 - y0) / 2.0 / 3.0).ceil());
    assert!(legs as f64 >= 4.0 * ring_x.max(ring_y) - 4.0, "{legs} legs");
    assert!(!(x0..=x1).contains(&s.corner.0) || !(y0..=y1).contains(&s.corner.1));
}

#[test]
fn new_keys_are_validated_and_a_key_of_another_policy_is_refused() {
    for (v, path) in [
        (json!({"search": {"policy": "levy", "levy_mu": 1.0}}), "search.levy_mu"),
        (json!({"search": {"policy": "levy", "levy_mu": 3.5}}), "search.levy_mu"),
        (json!({"search": {"policy": "levy", "levy_min_m": 0.0}}), "search.levy_min_m"),
        (json!({"search": {"policy": "levy", "levy_min_m": "far"}}), "search.levy_min_m"),
        (json!({"search": {"policy": "crw", "turn_sd_deg": -1}}), "search.turn_sd_deg"),
        (json!({"search": {"policy": "crw", "turn_sd_deg": 400}}), "search.turn_sd_deg"),
        (json!({"search": {"policy": "walk"}}), "search.policy"),
    ] {
        let p = problems(v.clone());
        assert!(p.iter().any(|(q, _)| q == path), "{v}: {p:?}");
    }
    for (v, path, own) in [
        (json!({"search": {"levy_mu": 2.0}}), "search.levy_mu", "levy"),
        (json!({"search": {"policy": "crw", "levy_min_ft": 9}}), "search.levy_min_ft", "levy"),
        (json!({"search": {"policy": "levy", "turn_sd_deg": 10}}), "search.turn_sd_deg", "crw"),
    ] {
        let p = problems(v.clone());
        assert_eq!(p.len(), 1, "{v}: {p:?}");
        assert_eq!(p[0].0, path);
        assert!(p[0].1.contains(&format!("search.policy = \"{own}\"")), "{p:?}");
    }
    let p = problems(json!({"search": {"policy": "spiral"}, "fleet": {"start": "uniform"}}));
    assert_eq!(p[0].0, "fleet.start");
    // a unit: levy_min_ft is feet; the resolved scenario has the keys of its policy only
    let sc = scenario(json!({"search": {"policy": "levy", "levy_min_ft": 10}}));
    assert!((sc.search.strategy.levy_min_m.unwrap() - 3.048).abs() < 1e-12);
    let text = sc.to_toml_string();
    assert!(text.contains("levy_mu = 2.0") && !text.contains("turn_sd_deg"));
    let back = Scenario::from_toml_str(&text, Path::new(".")).expect("the resolved scenario reads back");
    assert_eq!(back.search.strategy, sc.search.strategy);
    assert!(!Scenario::thesis_default().to_toml_string().contains("levy"));
}
