//! The lawnmower policy: its tracks and strips, the exhaustive-search clearance time of II.A
//! (t = A / (U 2 r N) with p = 1), and its loss of coverage under compass error.

use serde_json::json;
use std::path::Path;
use swarmsearch_core::lane::policy::lawnmower::{assign, tracks};
use swarmsearch_core::lane::vehicle::Mode;
use swarmsearch_core::lane::lane::Lane;
use swarmsearch_core::{Model, Scenario};

fn scenario(v: serde_json::Value) -> Scenario {
    Scenario::from_value(&v, Path::new(".")).expect("valid scenario")
}

#[test]
fn tracks_are_spaced_as_set_and_cover_the_strip() {
    for &(y0, y1, s) in &[(0.0, 15.36, 1.2192), (10.0, 20.0, 2.5), (0.0, 1.0, 2.0), (3.0, 9.0, 1.5)] {
        let t = tracks(y0, y1, s);
        assert!(t.windows(2).all(|w| w[1] > w[0]));
        // spaced s apart, but the last, moved in to the strip's top less s/2
        for w in t.windows(2).take(t.len().saturating_sub(2)) {
            assert!((w[1] - w[0] - s).abs() < 1e-9, "{t:?}");
        }
        if y1 - y0 > s {
            assert!((t[0] - y0 - s / 2.0).abs() < 1e-12);
            assert!(*t.last().unwrap() <= y1 - s / 2.0 + 1e-12);
        }
        // every point of the strip is within s/2 of a track
        for k in 0..=1000 {
            let y = y0 + (y1 - y0) * k as f64 / 1000.0;
            let d = t.iter().map(|ty| (ty - y).abs()).fold(f64::INFINITY, f64::min);
            assert!(d <= s / 2.0 + 1e-9, "y {y}: {d} from {t:?}");
        }
    }
}

#[test]
fn a_zones_vehicles_get_disjoint_strips_that_tile_it() {
    let sc = scenario(json!({"fleet": {"vehicles": 13}}));
    let m = Model::new(sc);
    let fleet = m.fleet(1, 0, 0);
    let zones: Vec<usize> = fleet.iter().map(|v| v.assignment.zone).collect();
    let left: Vec<bool> = (0..13).map(|i| i % 2 == 0).collect();
    let lane: &Lane = &m.field.lane;
    let plans = assign(lane, &zones, &left, 1.2192);
    for z in 0..lane.zones() {
        let mut strips: Vec<(f64, f64)> = plans.iter().zip(&zones).filter(|(_, &vz)| vz == z).map(|(p, _)| p.strip).collect();
        strips.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
        let (lo, hi) = lane.zone(z);
        assert!((strips[0].0 - lo).abs() < 1e-9 && (strips.last().unwrap().1 - hi).abs() < 1e-9);
        for w in strips.windows(2) {
            assert!((w[0].1 - w[1].0).abs() < 1e-9, "zone {z}: {strips:?}");
        }
    }
    // the first leg runs away from the vehicle's release side
    assert!(plans[0].dir > 0.0 && plans[1].dir < 0.0);
}

/// Exhaustive search with perfect navigation and p = 1: pcc 1, detection 1, no obstacles.
fn exhaustive(nav: serde_json::Value, run_on: bool) -> Scenario {
    scenario(json!({"search": {"policy": "lawnmower"}, "sensor": {"pcc": 1.0, "detection_p": 1.0},
                    "navigation": nav, "mission": {"duration_s": if run_on { 3600 } else { 14400 }, "end_when_all_identified": !run_on}}))
}

struct Sweep {
    /// Per vehicle: second of arrival at its first track, second its last track was done, seconds
    /// it did not move in between.
    entry: Vec<u32>,
    done: Vec<u32>,
    stopped: Vec<u32>,
    end_s: u32,
    identified: u32,
    threats: u32,
    /// Threats identified by second t (index t).
    curve: Vec<u32>,
}

fn sweep(m: &Model, seed: u64, rep: u64, check_strips: bool) -> Sweep {
    let n = m.scenario.fleet.vehicles as usize;
    let (mut entry, mut done, mut stopped) = (vec![0u32; n], vec![0u32; n], vec![0u32; n]);
    let mut last = vec![(f64::NAN, f64::NAN); n];
    let mut curve = vec![0u32];
    let r_s = m.rules.sensor.r;
    let r = m.replicate_with(seed, rep, |t, fleet, board| {
        curve.push(board.identified_count);
        for (i, v) in fleet.iter().enumerate() {
            let on = v.assignment.plan.lawn().is_some() && !matches!(v.mode, Mode::Queued | Mode::Transit);
            if on && entry[i] == 0 {
                entry[i] = t;
            }
            if entry[i] > 0 && done[i] == 0 {
                if v.assignment.plan.lawn().is_none() {
                    done[i] = t;
                } else if (v.pose.x, v.pose.y) == last[i] {
                    stopped[i] += 1;
                }
                if check_strips {
                    // between its first and last track (plus one move's overshoot): its swath
                    // (+-r, r = s/2) reaches into another's strip by at most one move
                    if let Some(l) = v.assignment.plan.lawn() {
                        let u = m.rules.motion.search_speed;
                        assert!(v.pose.y >= l.tracks[0] - 1e-9 && v.pose.y <= l.tracks.last().unwrap() + u + 1e-9,
                                "vehicle {i} at y {} outside its strip {:?}", v.pose.y, l.strip);
                        assert!(l.tracks[0] - r_s >= l.strip.0 - 1e-5 && l.tracks.last().unwrap() + r_s <= l.strip.1 + 1e-5);
                    }
                }
            }
            last[i] = (v.pose.x, v.pose.y);
        }
    });
    Sweep { entry, done, stopped, end_s: r.end_s, identified: r.identified, threats: r.threats, curve }
}

#[test]
fn with_perfect_navigation_and_p_1_the_lane_is_cleared_by_the_exhaustive_time() {
    // II.A (eq. 2.1): an exhaustive search with p = 1 clears the area by t = A / (U 2 r N).
    // Here per vehicle, precisely: it finishes its strip by
    //   entry + (m W + (y_last - y_0)) / U + 2 m + 2 + stopped,
    // m its tracks, W the lane width, U the search speed, `stopped` its seconds without moving
    // (classification stops and yields to other vehicles): the legs and step-overs' length at
    // speed U, plus at most one second's overshoot at each turn. And every threat is identified
    // by the time the last vehicle is done; m W / U summed over a zone's vehicles is A_zone / (U 2 r)
    // to within the rounding of the tracks, so that max (done - entry - stopped) ~ A / (U 2 r N).
    let m = Model::new(exhaustive(json!({}), true));
    let w = m.field.lane.width;
    let u = m.rules.motion.search_speed;
    let a = w * m.field.lane.length;
    let theory = a / (u * 2.0 * m.scenario.sensor.target_radius_m * m.scenario.fleet.vehicles as f64);
    let plans = {
        let mut f = m.fleet(1, 0, 0);
        let rng = swarmsearch_core::common::rng::Stream::new(1, 0);
        m.equip(&mut f, &rng);
        f.into_iter().map(|v| v.assignment.plan.lawn().cloned().unwrap()).collect::<Vec<_>>()
    };
    for rep in 0..3 {
        // the mission runs on after the last threat, so that every vehicle finishes its strip
        let s = sweep(&m, 1, rep, true);
        assert_eq!(s.identified, s.threats, "rep {rep}: all threats identified");
        let all_at = s.curve.iter().position(|&c| c == s.threats).unwrap() as u32;
        let mut worst: f64 = 0.0;
        for (i, p) in plans.iter().enumerate() {
            assert!(s.done[i] > 0, "rep {rep}: vehicle {i} never finished");
            let mt = p.tracks.len() as f64;
            let bound = s.entry[i] as f64 + (mt * w + (p.tracks.last().unwrap() - p.tracks[0])) / u + 2.0 * mt + 2.0 + s.stopped[i] as f64;
            assert!((s.done[i] as f64) <= bound, "rep {rep} vehicle {i}: done {} > bound {bound:.0}", s.done[i]);
            worst = worst.max((s.done[i] - s.entry[i] - s.stopped[i]) as f64);
        }
        let last_done = *s.done.iter().max().unwrap();
        assert!(all_at <= last_done, "rep {rep}: all identified at {all_at}, after the last vehicle was done ({last_done})");
        // the sweep itself is A / (U 2 r N) to within the tracks' rounding (13 tracks of 1.2192 m
        // for a 15.36 m strip: 15.85 m of swath) and the step-overs
        assert!(worst >= theory && worst <= theory * 1.12, "rep {rep}: sweep {worst} s vs A/(U 2r N) = {theory:.0} s");
        eprintln!("rep {rep}: A/(U 2r N) = {theory:.0} s; slowest sweep (moving) {worst:.0} s; last entry {} s; last done {last_done} s; all identified at {all_at} s",
                  s.entry.iter().max().unwrap());
    }
}

#[test]
fn compass_error_loses_coverage_by_that_time() {
    // Identified fraction at the perfect-navigation clearance time T (the latest end over the
    // perfect runs): exactly 1 without error (previous test); with a 7 deg (s.d.) per-vehicle
    // compass bias plus 5 deg of Gauss-Markov noise (tau 100 s) it is lower, by more than
    // 4 standard errors of the mean over 8 replications.
    let perfect = Model::new(exhaustive(json!({}), false));
    let t_clear = (0..8).map(|r| sweep(&perfect, 2, r, false).end_s).max().unwrap() as usize;
    let skewed = Model::new(exhaustive(json!({"compass_bias_deg": 7, "compass_noise_deg": 5, "compass_tau_s": 100}), false));
    let fr: Vec<f64> = (0..8)
        .map(|r| {
            let s = sweep(&skewed, 2, r, false);
            s.curve[t_clear.min(s.curve.len() - 1)] as f64 / s.threats as f64
        })
        .collect();
    let n = fr.len() as f64;
    let mean = fr.iter().sum::<f64>() / n;
    let se = (fr.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt();
    eprintln!("identified by T = {t_clear} s: perfect 1.000, compass error {mean:.3} +- {se:.3} (SE)");
    assert!(mean + 4.0 * se < 1.0, "{mean} +- {se}");
}

#[test]
fn lawnmower_among_rocks_and_with_tracked_kinematics_finishes_its_strips() {
    // no vehicle stalls: among 50 rocks (known rocks end a leg), and with tracked vehicles that
    // turn in arcs at the leg ends, every vehicle finishes its strip and searches at random after
    for extra in [json!({"obstacles": {"count": 50}}), json!({"kinematics": {"model": "tracked", "heading_gain_per_s": 1.0}})] {
        let mut v = json!({"search": {"policy": "lawnmower"}, "sensor": {"pcc": 1.0},
                           "mission": {"duration_s": 7200, "end_when_all_identified": false}});
        for (k, val) in extra.as_object().unwrap() {
            v[k] = val.clone();
        }
        let m = Model::new(scenario(v.clone()));
        let s = sweep(&m, 4, 0, false);
        let unfinished = s.done.iter().filter(|&&d| d == 0).count();
        assert_eq!(unfinished, 0, "{v}: {unfinished} vehicles never finished their strips");
        // (tracked vehicles overshoot each track as their heading loop settles, ~u psi / K = 0.5 m
        // after a 90 deg turn at K = 1: the pass leaves gaps, found later by the random search)
        assert!(s.identified as f64 >= 0.8 * s.threats as f64, "{v}: {} of {}", s.identified, s.threats);
        eprintln!("{extra}: last strip done at {} s, {} of {} identified by 7200 s", s.done.iter().max().unwrap(), s.identified, s.threats);
    }
}
