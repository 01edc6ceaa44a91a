//! Vehicle kinematics (chapter IV) and navigation error: the models on their own, then through
//! whole replications. Statistical checks use fixed seeds and tolerances of 4 standard errors.

use swarmsearch_core::common::math;
use serde_json::json;
use std::f64::consts::PI;
use std::path::Path;
use swarmsearch_core::common::kinematics::{self, forward, track_speeds, turning_radius, wrap, KinModel, Kinematics, Pose};
use swarmsearch_core::common::navigation::{bounded_gauss, Markov};
use swarmsearch_core::common::rng::Stream;
use swarmsearch_core::lane::vehicle::Mode;
use swarmsearch_core::lane::replication::Stepping;
use swarmsearch_core::{Model, Scenario};

fn scenario(v: serde_json::Value) -> Scenario {
    Scenario::from_value(&v, Path::new(".")).expect("valid scenario")
}

fn kin(v: serde_json::Value) -> Kinematics {
    Kinematics::new(&scenario(json!({ "kinematics": v })).kinematics)
}

// ---------------------------------------------------------------- kinematics on their own

#[test]
fn tracked_heading_error_decays_as_exp_minus_k_t() {
    // K = 0.5 /s, a 0.4 rad step (K e = 0.2 rad/s, below the 45 deg/s limit): the error after n
    // Euler steps of h is exactly e0 (1 - K h)^n, and within 0.01 rad of e0 exp(-K t).
    let k = kin(json!({"model": "tracked", "heading_gain_per_s": 0.5}));
    let e0 = 0.4;
    let mut p = Pose { x: 0.0, y: 0.0, psi: 0.0 };
    let h = 1.0 / kinematics::STEPS as f64;
    for t in 1..=10 {
        p = k.advance(p, e0, 0.0, 0.3, 1.0);
        let err = e0 - p.psi;
        let discrete = e0 * (1.0 - 0.5 * h).powi((t * kinematics::STEPS) as i32);
        assert!((err - discrete).abs() < 1e-12, "t {t}: {err} vs {discrete}");
        assert!((err - e0 * math::exp(-0.5 * t as f64)).abs() < 0.01, "t {t}: {err}");
    }
    // settles: after 20 s the error is below 1e-4 rad
    for _ in 0..10 {
        p = k.advance(p, e0, 0.0, 0.3, 1.0);
    }
    assert!((e0 - p.psi).abs() < 1e-4);
}

#[test]
fn tracked_turn_rate_is_limited() {
    // a 2 rad error at K = 1: the command saturates at 45 deg/s for the whole first second
    let k = kin(json!({"model": "tracked", "heading_gain_per_s": 1.0, "max_heading_rate_deg_s": 45}));
    let p = k.advance(Pose { x: 0.0, y: 0.0, psi: 0.0 }, 2.0, 0.0, 0.3, 1.0);
    assert!((p.psi - 45f64.to_radians()).abs() < 1e-12, "{}", p.psi.to_degrees());
    // the other way round too, across the +-pi cut: from 3 rad to -3 rad is +0.283 rad (short way)
    let q = k.advance(Pose { x: 0.0, y: 0.0, psi: 3.0 }, -3.0, 0.0, 0.3, 0.1);
    assert!(wrap(q.psi - 3.0) > 0.0);
}

#[test]
fn track_speeds_round_trip_and_slip_scales_advance_and_turn() {
    let d = 0.3;
    for &(u, r) in &[(0.3, 0.0), (0.3, 0.5), (0.0, -1.0), (0.61, 0.2)] {
        let (vl, vr) = track_speeds(u, r, d);
        assert!((vr - vl - r * d).abs() < 1e-15 && ((vl + vr) / 2.0 - u).abs() < 1e-15);
        let (u2, r2) = forward(vl, vr, d);
        assert!((u2 - u).abs() < 1e-15 && (r2 - r).abs() < 1e-12);
    }
    // slip 0.25: each track delivers 3/4 of its command, so do the advance and the turn rate
    let k = kin(json!({"model": "tracked", "track_slip": 0.25, "track_width_m": 0.3}));
    let (u, r) = k.response(0.4, 0.2);
    assert!((u - 0.3).abs() < 1e-15 && (r - 0.15).abs() < 1e-12, "{u} {r}");
    // straight ahead with slip: 0.75 of the distance
    let p = k.advance(Pose { x: 0.0, y: 0.0, psi: 0.0 }, 0.0, 0.0, 0.4, 10.0);
    assert!((p.x - 3.0).abs() < 1e-12 && p.y == 0.0);
}

#[test]
fn straight_line_with_no_error_is_exact() {
    for model in ["tracked", "steered"] {
        let k = kin(json!({ "model": model }));
        let psi = 0.3;
        let mut p = Pose { x: 1.0, y: 2.0, psi };
        for _ in 0..100 {
            p = k.advance(p, psi, 0.0, 0.3048, 1.0);
        }
        assert_eq!(p.psi, psi, "{model}");
        let (s, c) = math::sin_cos(psi);
        assert!((p.x - 1.0 - 30.48 * c).abs() < 1e-9 && (p.y - 2.0 - 30.48 * s).abs() < 1e-9, "{model}");
    }
}

#[test]
fn steered_turn_rate_is_u_over_r_with_r_from_fig_4_2() {
    // Fig. 4.2: r = U / R, R = L / (2 tan beta). L = 0.3 m, beta_max = 30 deg, U = 0.3 m/s.
    let k = kin(json!({"model": "steered", "wheelbase_m": 0.3, "max_steer_deg": 30, "max_heading_rate_deg_s": 3600,
                        "heading_gain_per_s": 5}));
    assert_eq!(k.model, KinModel::Steered);
    let r_min = turning_radius(0.3, 30f64.to_radians());
    assert!((r_min - 0.3 / (2.0 * math::tan(30f64.to_radians()))).abs() < 1e-15);
    // a small command is met exactly (beta below the limit) ...
    let (_, r) = k.response(0.3, 0.1);
    assert!((r - 0.1).abs() < 1e-12);
    // ... a large one saturates at the steering limit: r = U / R_min
    let (_, r) = k.response(0.3, 10.0);
    assert!((r - 0.3 / r_min).abs() < 1e-12, "{r}");
    // driving a saturated turn for a while traces a circle of radius R_min about its centre
    let mut p = Pose { x: 0.0, y: 0.0, psi: 0.0 };
    let (cx, cy) = (0.0, r_min); // turning left from heading 0
    for _ in 0..20 {
        // command always 90 deg to the left of the current heading: saturated
        p = k.advance(p, p.psi + PI / 2.0, 0.0, 0.3, 0.5);
        let rad = math::hypot(p.x - cx, p.y - cy);
        // Euler drift over 10 s with h = 0.05 s stays within 3 % of the radius
        assert!((rad - r_min).abs() < 0.03 * r_min, "{rad} vs {r_min}");
    }
    // the steering angle never exceeds its limit: no turn tighter than R_min for any command
    for cmd in [-50.0, -2.0, 2.0, 50.0] {
        let (u, r) = k.response(0.3, cmd);
        assert!(u / r.abs() >= r_min - 1e-12);
    }
}

// ---------------------------------------------------------------- navigation error on its own

#[test]
fn gauss_markov_has_its_sd_and_autocorrelation() {
    let (sigma, tau, n) = (2.0, 10.0, 400_000usize);
    let mut rng = Stream::new(3, 0);
    let mut m = Markov::new(sigma, tau, 1.0, &mut rng);
    let xs: Vec<f64> = (0..n).map(|_| m.step(&mut rng)).collect();
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    let a = math::exp(-1.0f64 / tau);
    let lag = |k: usize| xs.windows(k + 1).map(|w| (w[0] - mean) * (w[k] - mean)).sum::<f64>() / (n - k) as f64 / var;
    // AR(1): var(sample variance) ~ 2 s^4 (1 + a^2) / (1 - a^2) / n; var(r1) ~ (1 - a^2) / n
    let var_se = (2.0 * sigma.powi(4) * (1.0 + a * a) / (1.0 - a * a) / n as f64).sqrt();
    assert!((var - sigma * sigma).abs() < 4.0 * var_se, "var {var}, se {var_se}");
    let r1_se = ((1.0 - a * a) / n as f64).sqrt();
    assert!((lag(1) - a).abs() < 4.0 * r1_se, "r1 {} vs {a}", lag(1));
    // exp(-dt/tau) at dt = 10 s as well (looser: the SE of r_k grows with k)
    assert!((lag(10) - a.powi(10)).abs() < 0.02, "r10 {}", lag(10));
}

#[test]
fn bounded_gaussian_never_exceeds_its_bound() {
    // gps_vh_err: s.d. 0.14 m, redrawn outside +-0.14 m: the truncated s.d. is 0.5396 sigma
    let mut rng = Stream::new(4, 0);
    let n = 100_000;
    let xs: Vec<f64> = (0..n).map(|_| bounded_gauss(&mut rng, 0.14, 0.14)).collect();
    assert!(xs.iter().all(|x| x.abs() <= 0.14));
    let sd = (xs.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
    // SE of the sd ~ sd * sqrt((kurtosis - 1) / 4n); kurtosis of the 1-sigma truncated normal < 3
    let se = 0.5396 * 0.14 * (2.0 / (4.0 * n as f64)).sqrt();
    assert!((sd - 0.5396 * 0.14).abs() < 4.0 * se, "{sd}");
}

// ---------------------------------------------------------------- through replications

/// Per-replication results of both steppers over seeds 1..3, reps 0..2.
fn summaries(v: serde_json::Value, stepping: Stepping) -> Vec<String> {
    let mut m = Model::new(scenario(v));
    m.stepping = stepping;
    (1..3).flat_map(|s| (0..2).map(move |r| (s, r))).map(|(s, r)| format!("{:?}", m.replicate(s, r))).collect()
}

fn fnv(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100_0000_01b3);
    }
    h
}

#[test]
fn replications_are_bit_identical_to_the_recorded_ones() {
    // Recorded with the portable math of issue #24 (the last deliberate change of results) with
    // the same probe: seed 7, replications 0..3 of the bundled scenario and of a 50-rock lane,
    // through both steppers: (end_s, identified, encounters, FNV-1a of the Debug text of the
    // whole ReplicationSummary). RECORD=1 prints the lines instead of comparing them.
    let bundled = include_str!("../../../python/swarmsearch/scenarios/surf-zone-thesis.toml");
    let cases = [
        ("bundled", Scenario::from_toml_str(bundled, Path::new(".")).unwrap()),
        ("rocks50", scenario(json!({"obstacles": {"count": 50}, "mission": {"duration_s": 7200}}))),
    ];
    let mut got = Vec::new();
    for (name, sc) in cases {
        for st in [Stepping::Plain, Stepping::Events] {
            let mut m = Model::new(sc.clone());
            m.stepping = st;
            for rep in 0..3u64 {
                let r = m.replicate(7, rep);
                got.push(format!("{name} {st:?} {rep} {} {} {} {:016x}", r.end_s, r.identified, r.encounters, fnv(&recorded_text(&r))));
            }
        }
    }
    if std::env::var_os("RECORD").is_some() {
        println!("{}", got.join("\n"));
        return;
    }
    let expected: Vec<&str> = BASELINE.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    assert_eq!(got, expected);
}

const BASELINE: &str = include_str!("dynamics_baseline.txt");

/// The Debug text as recorded: the fields added since left out while they hold their defaults
/// (the board's communication view; the summary's own Debug leaves out `stuck`, counted since
/// issue #27 and tested in tests/stepping.rs, and issue #25's options while they are off), so
/// the recorded digests still hold.
fn recorded_text(r: &swarmsearch_core::lane::metrics::ReplicationSummary) -> String {
    format!("{r:?}").replace(", identified_onboard: None", "").replace(", onboard: None", "")
}

#[test]
fn error_settings_use_the_plain_stepper_and_both_agree() {
    for v in [
        json!({"kinematics": {"model": "tracked"}, "mission": {"duration_s": 2400}}),
        json!({"navigation": {"compass_bias_deg": 3}, "mission": {"duration_s": 2400}}),
        json!({"search": {"policy": "lawnmower"}, "mission": {"duration_s": 2400}}),
    ] {
        let m = Model::new(scenario(v.clone()));
        assert!(m.needs_plain(), "{v}");
        assert_eq!(summaries(v.clone(), Stepping::Events), summaries(v.clone(), Stepping::Plain), "{v}");
    }
    assert!(!Model::new(Scenario::thesis_default()).needs_plain());
}

#[test]
fn compass_bias_turns_a_straight_run_by_the_bias() {
    // one vehicle, no targets, no turns: every move while searching is along the command less
    // the vehicle's bias (ideal kinematics turn at once)
    let sc = scenario(json!({"fleet": {"vehicles": 1}, "lane": {"zones": 1}, "targets": {"count": 0},
                             "search": {"tbhc_s": 86400, "turn_range_deg": 0},
                             "navigation": {"compass_bias_deg": 5}, "mission": {"duration_s": 600}}));
    let m = Model::new(sc);
    let mut checked = 0;
    let mut bias = 0.0;
    let mut last: Option<(f64, f64, f64)> = None;
    m.replicate_with(11, 0, |_, fleet, _| {
        let v = &fleet[0];
        let d = v.dynamics.as_ref().expect("navigation error: vehicles carry dynamics");
        bias = d.nav.bias;
        if let (Some((x, y, cmd)), Mode::Disperse | Mode::Search) = (last, v.mode) {
            let (dx, dy) = (v.pose.x - x, v.pose.y - y);
            if math::hypot(dx, dy) > 0.3 && (v.pose.heading.angle() - cmd).abs() < 1e-12 {
                assert!((wrap(math::atan2(dy, dx) - (cmd - bias))).abs() < 1e-9);
                checked += 1;
            }
        }
        last = Some((v.pose.x, v.pose.y, v.pose.heading.angle()));
    });
    assert!(bias.abs() > 1e-3 && checked > 50, "bias {bias}, {checked} moves checked");
}

#[test]
fn tracked_vehicles_search_and_steer_smoothly() {
    // tracked kinematics through a whole mission: the true heading lags the command after turns,
    // and targets are still found
    let sc = scenario(json!({"kinematics": {"model": "tracked", "heading_gain_per_s": 0.5}, "mission": {"duration_s": 3600}}));
    let m = Model::new(sc);
    let mut lag = 0.0f64;
    let r = m.replicate_with(2, 0, |_, fleet, _| {
        for v in fleet {
            if let (Some(d), Mode::Search) = (v.dynamics.as_ref(), v.mode) {
                lag = lag.max(wrap(v.pose.heading.angle() - d.psi).abs());
            }
        }
    });
    assert!(lag > 0.5, "{lag}");
    assert!(r.identified > 10, "{}", r.identified);
}

#[test]
fn sensing_uses_the_truth_not_the_belief() {
    // a 3 m (s.d.) Gauss-Markov GPS error: every classification starts with the vehicle's true
    // position within the sensor radius of the target, while its belief is often outside it
    let sc = scenario(json!({"navigation": {"gps": "gauss-markov", "gps_sigma_m": 3.0, "gps_tau_s": 30}, "mission": {"duration_s": 3600}}));
    let m = Model::new(sc);
    let targets = m.field.targets.clone();
    let r_s = m.rules.sensor.r;
    let (mut n, mut belief_out) = (0, 0);
    let mut prev: Vec<u8> = Vec::new();
    m.replicate_with(5, 0, |_, fleet, _| {
        prev.resize(fleet.len(), 0);
        for (i, v) in fleet.iter().enumerate() {
            if let Mode::Classify { target, waited: 0, .. } = v.mode {
                if prev[i] != 6 {
                    let t = &targets[target as usize];
                    assert!(math::hypot(t.x - v.pose.x, t.y - v.pose.y) <= r_s + 1e-9);
                    let (bx, by) = v.belief();
                    n += 1;
                    belief_out += usize::from(math::hypot(t.x - bx, t.y - by) > r_s);
                }
            }
            prev[i] = v.mode.code();
        }
    });
    eprintln!("{belief_out} of {n} classifications with the belief outside the sensor radius");
    assert!(n > 20 && belief_out * 2 > n, "{belief_out} of {n} with the belief outside");
}

#[test]
fn mapped_rock_centres_carry_the_gps_error() {
    // mean distance of the estimated from the true rock centre, over the rocks mapped in 4
    // replications: it grows with the GPS error (s.d. 1 m Gauss-Markov vs none)
    let err = |nav: serde_json::Value| -> (f64, usize) {
        let sc = scenario(json!({"obstacles": {"count": 40}, "navigation": nav, "mission": {"duration_s": 3600}}));
        let m = Model::new(sc);
        let mut errs = Vec::new();
        for rep in 0..4 {
            let r = m.replicate(9, rep);
            for (rock, out) in r.rocks.iter().zip(&r.board.rocks) {
                if out.mapped_s >= 0 && !out.partial {
                    errs.push(math::hypot(out.est_x - rock.x, out.est_y - rock.y));
                }
            }
        }
        (errs.iter().sum::<f64>() / errs.len() as f64, errs.len())
    };
    let (none, n0) = err(json!({}));
    let (gps, n1) = err(json!({"gps": "gauss-markov", "gps_sigma_m": 1.0, "gps_tau_s": 60}));
    assert!(n0 > 20 && n1 > 20, "{n0} {n1}");
    // with a 1 m s.d. the mean radial error of a 2-D Gaussian is 1.25 m; without, the bounding
    // box estimate is off by a fraction of the rock
    eprintln!("mapped centre error: none {none:.3} m ({n0} rocks), gps 1 m: {gps:.3} m ({n1} rocks)");
    assert!(gps > none + 0.5, "none {none:.3} m, gps {gps:.3} m");
}

#[test]
fn bad_kinematics_and_navigation_settings_are_reported_together() {
    let v = json!({"kinematics": {"model": "hover", "track_slip": 1.5, "heading_gain_per_s": 0, "wheels": 4},
                   "navigation": {"gps": "loran", "compass_bias_deg": -1},
                   "search": {"policy": "zigzag", "track_spacing_m": -1}});
    let e = Scenario::from_value(&v, Path::new(".")).unwrap_err();
    let paths: Vec<&str> = e.problems.iter().map(|p| p.path.as_str()).collect();
    for p in ["kinematics.model", "kinematics.track_slip", "kinematics.heading_gain_per_s", "kinematics.wheels",
              "navigation.gps", "navigation.compass_bias_deg", "search.policy", "search.track_spacing_m"] {
        assert!(paths.contains(&p), "{p} missing from {paths:?}");
    }
    let e = Scenario::from_value(&json!({"search": {"policy": "lawnmower"}, "fleet": {"transit": "random-heading"}}), Path::new(".")).unwrap_err();
    assert_eq!(e.problems[0].path, "fleet.transit");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let sc = scenario(json!({"search": {"policy": "lawnmower"}, "kinematics": {"model": "tracked"},
                             "navigation": {"gps": "bounded", "compass_noise_deg": 3}, "mission": {"duration_s": 1800}}));
    let m = Model::new(sc);
    let run = |threads: usize| -> Vec<String> {
        m.run_chunk(3, 0, 6, threads).unwrap().replications.iter().map(|r| format!("{r:?}")).collect()
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn tracked_and_steered_differ_where_their_kinematics_do() {
    // docs/dynamics.md: at the defaults both deliver the commanded (u, r) (no slip; the steering
    // limit binds only above 2 U tan 30 deg / L = 67.4 deg/s, the rate limit is 45 deg/s), so
    // their replications agree; with slip, or a rate limit above the steering's, they differ.
    let run = |k: serde_json::Value| summaries(json!({"kinematics": k, "mission": {"duration_s": 2400}}), Stepping::Events);
    let (u, l, beta) = (0.3048f64, 0.3f64, 30f64.to_radians());
    assert!((2.0 * u * math::tan(beta) / l).to_degrees() > 45.0);
    assert_eq!(run(json!({"model": "tracked"})), run(json!({"model": "steered"})));
    let steered_fast = run(json!({"model": "steered", "max_heading_rate_deg_s": 90}));
    assert_ne!(run(json!({"model": "tracked", "max_heading_rate_deg_s": 90})), steered_fast);
    assert_ne!(run(json!({"model": "tracked", "track_slip": 0.2})), run(json!({"model": "steered"})));
}
