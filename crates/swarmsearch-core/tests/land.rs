//! The land UXO field (PUCA): each behaviour rule on one vehicle, validation, determinism, and
//! properties over whole replications (inside the fence, clear of obstacles, every load delivered).

use swarmsearch_core::common::math;
use serde_json::{json, Value};
use std::f64::consts::FRAC_PI_2;
use std::path::Path;
use swarmsearch_core::AnyScenario;
use swarmsearch_core::common::geometry::Heading;
use swarmsearch_core::common::rng::Stream;
use swarmsearch_core::land::field::{Fence, Layout, Pile, Square};
use swarmsearch_core::land::rules::Rules;
use swarmsearch_core::land::vehicle::{Goal, Mode, Vehicle};
use swarmsearch_core::land::world::{TargetState, World};
use swarmsearch_core::land::{LandModel, LandScenario};

fn land(extra: Value) -> LandScenario {
    let mut doc = json!({"kind": "land-puca"});
    for (k, v) in extra.as_object().unwrap() {
        doc[k] = v.clone();
    }
    LandScenario::from_value(&doc).expect("valid land scenario")
}

/// Rules with no random turns within the test (TBHC far away, zero range) and no handling times
/// (unless `extra` sets them: its keys are merged per section).
fn straight(extra: Value) -> (LandScenario, Rules) {
    let mut e = json!({"search": {"tbhc_s": 86400, "turn_range_deg": 0.0}, "fleet": {"pickup_s": 0, "drop_s": 0}});
    for (k, v) in extra.as_object().unwrap() {
        match (e.get_mut(k), v) {
            (Some(Value::Object(have)), Value::Object(more)) => have.extend(more.clone()),
            _ => e[k] = v.clone(),
        }
    }
    let sc = land(e);
    let r = Rules::new(&sc);
    (sc, r)
}

const SQUARE: Square = Square { side: 30.0, fence_range: 1.0 };
const PILE: Pile = Pile { x: 15.0, y: 15.0, radius: 1.0 };

fn world<'a>(obstacles: &'a [(f64, f64)], targets: &'a [(f64, f64)]) -> World<'a> {
    World { square: SQUARE, pile: PILE, obstacles, targets, state: vec![TargetState::Lying; targets.len()], cleared: 0, contacts: 0 }
}

fn vehicle(at: (f64, f64), angle: f64, r: &Rules) -> Vehicle {
    let mut v = Vehicle::new(0, at, &SQUARE, r, &mut Stream::new(9, 9), 4);
    v.heading = Heading::from_angle(angle);
    v
}

fn close(a: Heading, b: Heading) -> bool {
    (a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9
}

#[test]
fn placed_vehicles_bias_perpendicular_to_the_nearest_fence_pointing_in() {
    let (_, r) = straight(json!({}));
    for (at, fence) in [((2.0, 14.0), Fence::West), ((28.0, 16.0), Fence::East), ((14.0, 2.5), Fence::South), ((16.0, 27.0), Fence::North)] {
        let v = Vehicle::new(0, at, &SQUARE, &r, &mut Stream::new(1, 0), 1);
        assert!(close(v.bias, fence.inward()), "{fence:?}");
        assert!(v.heads_in_from(&SQUARE));
        // zero random range: the first heading is the bias itself
        assert!(close(v.heading, fence.inward()));
    }
}

#[test]
fn at_each_fence_the_heading_reflects_and_the_bias_points_in() {
    let (_, r) = straight(json!({}));
    let cases = [((0.8, 10.0), std::f64::consts::PI + 0.5, Fence::West), ((29.3, 10.0), -0.4, Fence::East), ((10.0, 0.6), -1.0, Fence::South), ((10.0, 29.5), 2.0, Fence::North)];
    for (at, angle, fence) in cases {
        let mut w = world(&[], &[]);
        let mut v = vehicle(at, angle, &r);
        let before = v.heading;
        v.second(&mut w, &r, 1, &mut Stream::new(1, 1));
        let n = fence.inward();
        let d = before.x * n.x + before.y * n.y;
        assert!(d < 0.0, "the case heads out through {fence:?}");
        let want = Heading { x: before.x - 2.0 * d * n.x, y: before.y - 2.0 * d * n.y };
        assert!(close(v.heading, want), "{fence:?}: angle of departure = angle of incidence");
        assert!(close(v.bias, n), "{fence:?}: bias perpendicular, inward");
        assert_eq!(w.contacts, 1);
    }
}

#[test]
fn a_detected_target_is_picked_up_and_carried_home_to_the_pile() {
    let (_, r) = straight(json!({}));
    let targets = [(10.3, 10.0)];
    let mut w = world(&[], &targets);
    let mut v = vehicle((10.0, 10.0), 0.0, &r);
    let mut rng = Stream::new(1, 2);
    v.second(&mut w, &r, 1, &mut rng);
    assert_eq!(v.load, Some(0));
    assert_eq!(v.mode, Mode::Carry);
    assert_eq!(w.state[0], TargetState::Carried { by: 0, since_s: 1 });
    // homing: the heading basis is the pile, line of sight
    v.second(&mut w, &r, 2, &mut rng);
    let to_pile = PILE.heading_from(v.x, v.y);
    assert!(close(v.heading, to_pile));
    // carried all the way: dropped inside the drop-off area, then searching again
    let mut t = 2;
    while v.load.is_some() {
        t += 1;
        v.second(&mut w, &r, t, &mut rng);
        assert!(t < 2000);
    }
    assert!(PILE.reached(v.x, v.y));
    assert_eq!(w.cleared, 1);
    assert!(matches!(w.state[0], TargetState::Cleared { by: 0, picked_s: 1, .. }));
    assert_eq!(v.mode, Mode::Search);
    assert_eq!(v.acted, Mode::Drop { left_s: 0 });
}

#[test]
fn detection_probability_is_rolled_once_per_entry_into_the_circle() {
    let (_, r) = straight(json!({"sensor": {"detection_p": 0.0}}));
    let targets = [(10.2, 10.0)];
    let mut w = world(&[], &targets);
    let mut v = vehicle((10.0, 10.0), 0.0, &r);
    for t in 1..20 {
        v.second(&mut w, &r, t, &mut Stream::new(1, t as u64));
    }
    assert_eq!(v.load, None);
    assert_eq!(w.state[0], TargetState::Lying);
}

#[test]
fn searching_into_an_obstacle_veers_right_90_degrees() {
    let (_, r) = straight(json!({}));
    let obstacles = [(10.45, 10.0)];
    let mut w = world(&obstacles, &[]);
    let mut v = vehicle((10.0, 10.0), 0.0, &r);
    v.second(&mut w, &r, 1, &mut Stream::new(1, 3));
    assert_eq!(v.acted, Mode::VeerRight);
    assert!(close(v.heading, Heading::from_angle(-FRAC_PI_2)), "now heading -y, 90 deg right of +x");
    assert_eq!(v.mode, Mode::Search);
    assert!((v.y - (10.0 - r.step)).abs() < 1e-9 && (v.x - 10.0).abs() < 1e-9);
}

#[test]
fn carrying_into_an_obstacle_avoids_right_then_back_then_homes() {
    let (_, r) = straight(json!({}));
    // carrying from the west towards the pile (+x); an obstacle just ahead
    let obstacles = vec![(10.45, 15.0)];
    let targets = [(1.0, 1.0)];
    let mut w = world(&obstacles, &targets);
    let mut v = vehicle((10.0, 15.0), 0.0, &r);
    v.pick_up(&mut w, 0, 0, &r);
    let mut rng = Stream::new(1, 4);
    v.second(&mut w, &r, 1, &mut rng);
    assert_eq!(v.acted, Mode::Carry);
    assert!(matches!(v.mode, Mode::AvoidRight { .. }));
    assert!(close(v.heading, Heading::from_angle(-FRAC_PI_2)), "Avoid Right: 90 deg right of the goal");
    // blocked again during Avoid Right: another 90 deg right, back from the goal
    let obstacles2 = vec![(10.45, 15.0), (10.0, 14.6)];
    let mut w2 = world(&obstacles2, &targets);
    w2.state = w.state.clone();
    v.second(&mut w2, &r, 2, &mut rng);
    assert!(matches!(v.mode, Mode::AvoidBack { .. }));
    assert!(close(v.heading, Heading::from_angle(std::f64::consts::PI)), "Avoid Back: heading away from the pile");
    // clear again: the back leg, then the right leg, then homing
    let mut w3 = world(&[], &targets);
    w3.state = w.state.clone();
    let mut seen = vec![];
    for t in 3..60 {
        v.second(&mut w3, &r, t, &mut rng);
        seen.push(v.acted);
    }
    let first_right = seen.iter().position(|m| matches!(m, Mode::AvoidRight { .. })).expect("tries right again");
    assert!(seen[..first_right].iter().all(|m| matches!(m, Mode::AvoidBack { .. })));
    assert!(seen[first_right..].contains(&Mode::Carry), "then back to homing");
}

#[test]
fn state_based_back_up_comes_before_the_turn_when_configured() {
    let (_, r) = straight(json!({"avoidance": {"back_up_m": 0.3, "turn_deg": 100.0}}));
    let obstacles = [(10.45, 15.0)];
    let targets = [(1.0, 1.0)];
    let mut w = world(&obstacles, &targets);
    let mut v = vehicle((10.0, 15.0), 0.0, &r);
    v.pick_up(&mut w, 0, 0, &r);
    let mut rng = Stream::new(1, 5);
    v.second(&mut w, &r, 1, &mut rng);
    assert_eq!(v.acted, Mode::BackUp { left_m: 0.3, then: swarmsearch_core::land::vehicle::Then::AvoidRight });
    assert!(v.x < 10.0, "backed away from the obstacle");
    for t in 2..10 {
        v.second(&mut w, &r, t, &mut rng);
        if matches!(v.mode, Mode::AvoidRight { .. }) {
            assert!(close(v.heading, Heading::from_angle(-100f64.to_radians())), "turned 100 deg right");
            return;
        }
    }
    panic!("never reached Avoid Right");
}

#[test]
fn behaviour_based_rotates_away_from_the_sector_the_obstacle_is_in() {
    let (_, r) = straight(json!({"avoidance": {"policy": "behavior-based"}}));
    for (obstacle, left) in [((10.4, 9.9), true), ((10.4, 10.1), false)] {
        let obs = [obstacle];
        let mut w = world(&obs, &[]);
        let mut v = vehicle((10.0, 10.0), 0.0, &r);
        v.second(&mut w, &r, 1, &mut Stream::new(1, 6));
        assert!(matches!(v.acted, Mode::Rotate { .. }));
        let turned = math::atan2(v.heading.y, v.heading.x);
        if left {
            assert!((turned - r.rotate).abs() < 1e-9, "detect in the right sector: rotate left");
        } else {
            assert!((turned + r.rotate).abs() < 1e-9, "detect in the left sector: rotate right");
        }
        assert_eq!((v.x, v.y), (10.0, 10.0), "no step while the obstacle is detected");
    }
}

#[test]
fn behaviour_based_steps_then_turns_back_to_its_goal() {
    let (_, r) = straight(json!({"avoidance": {"policy": "behavior-based"}}));
    let obs = [(10.4, 9.95)];
    let mut w = world(&obs, &[]);
    let mut v = vehicle((10.0, 10.0), 0.0, &r);
    let mut rng = Stream::new(1, 7);
    let mut t = 0;
    while !matches!(v.acted, Mode::Step { .. }) {
        t += 1;
        v.second(&mut w, &r, t, &mut rng);
        assert!(t < 30);
    }
    // the step after rotating left, then a turn right back towards the obstacle (clockwise following)
    assert_eq!(v.acted, Mode::Step { goal: Goal::Heading(Heading::from_angle(0.0)), turned_left: true });
    assert!(matches!(v.mode, Mode::Rotate { turned_left: false, dir: 0, .. }));
    let mut modes = vec![];
    for k in 0..40 {
        v.second(&mut w, &r, t + 1 + k, &mut rng);
        modes.push(v.mode);
    }
    assert!(modes.contains(&Mode::Search), "back to searching along its heading");
    assert!(v.x > 10.6, "passed the obstacle");
}

#[test]
fn validation_reports_every_problem_at_once_with_its_range() {
    let doc = json!({"kind": "land-puca", "fleet": {"vehicles": 0, "speed_mps": 50.0, "colour": "red"},
                     "boundary": {"policy": "bounce"}, "search": {"turn_range_deg": 200}, "extra": 1});
    let e = LandScenario::from_value(&doc).unwrap_err();
    let paths: Vec<&str> = e.problems.iter().map(|p| p.path.as_str()).collect();
    for want in ["fleet.vehicles", "fleet.speed_mps", "fleet.colour", "boundary.policy", "search.turn_range_deg", "extra"] {
        assert!(paths.contains(&want), "{want} missing from {paths:?}");
    }
    let policy = e.problems.iter().find(|p| p.path == "boundary.policy").unwrap();
    assert!(policy.allowed.contains("reflect") && policy.allowed.contains("state-based"));
    let speed = e.problems.iter().find(|p| p.path == "fleet.speed_mps").unwrap();
    assert!(speed.allowed.contains("10"), "range shown: {}", speed.allowed);
}

#[test]
fn lengths_take_units_and_kind_dispatches() {
    let sc = land(json!({"field": {"side_ft": 100.0}}));
    assert!((sc.field.side_m - 30.48).abs() < 1e-9);
    let lane = AnyScenario::from_value(&json!({"kind": "lane"}), Path::new(".")).unwrap();
    assert!(matches!(lane, AnyScenario::Lane(_)));
    assert!(matches!(AnyScenario::from_value(&json!({}), Path::new(".")).unwrap(), AnyScenario::Lane(_)));
    assert!(matches!(AnyScenario::from_value(&json!({"kind": "land-puca"}), Path::new(".")).unwrap(), AnyScenario::Land(_)));
    let bad = AnyScenario::from_value(&json!({"kind": "sea"}), Path::new(".")).unwrap_err();
    assert_eq!(bad.problems[0].path, "kind");
    assert!(bad.problems[0].allowed.contains("land-puca") && bad.problems[0].allowed.contains("lane"));
    // land keys in a lane document are unknown keys there
    let mixed = AnyScenario::from_value(&json!({"field": {"side_m": 30}}), Path::new(".")).unwrap_err();
    assert_eq!(mixed.problems[0].path, "field");
}

#[test]
fn results_do_not_depend_on_threads_or_chunks() {
    let m = LandModel::new(land(json!({"mission": {"duration_s": 1800}})));
    let one = m.run_chunk(5, 0, 12, 1).unwrap();
    let two = m.run_chunk(5, 0, 12, 2).unwrap();
    let mut split = m.run_chunk(5, 0, 5, 2).unwrap();
    split.extend(m.run_chunk(5, 5, 7, 1).unwrap());
    assert_eq!(one, two);
    assert_eq!(one, split);
    assert_ne!(one[0], one[1]);
    assert_ne!(m.run_chunk(6, 0, 1, 1).unwrap()[0], one[0]);
}

/// Every second of several replications: inside the fence, never closer than the vehicle radius
/// to an obstacle point, every drop inside the drop-off area, every load accounted for.
fn check_properties(extra: Value, reps: u64) -> (u32, u32) {
    let sc = land(extra);
    let m = LandModel::new(sc);
    let vr = m.rules.vehicle_radius;
    let (mut cleared, mut picked) = (0, 0);
    for rep in 0..reps {
        let layout: Layout = m.layout(3, rep);
        let mut last = 0;
        let res = m.replicate_with(3, rep, &layout, |t, fleet, w| {
            for v in fleet {
                assert!(m.square.contains(v.x, v.y), "rep {rep} t {t}: vehicle {} left the fence at ({}, {})", v.id, v.x, v.y);
                for o in &layout.obstacles {
                    let d = ((v.x - o.0).powi(2) + (v.y - o.1).powi(2)).sqrt();
                    assert!(d >= vr - 1e-9, "rep {rep} t {t}: vehicle {} {d} m from an obstacle", v.id);
                }
                if let Some(i) = v.load {
                    assert_eq!(w.state[i as usize], TargetState::Carried { by: v.id, since_s: match w.state[i as usize] { TargetState::Carried { since_s, .. } => since_s, _ => 0 } });
                }
                if matches!(v.acted, Mode::Drop { left_s: 0 }) {
                    assert!(m.pile.reached(v.x, v.y), "dropped outside the pile area");
                }
            }
            assert!(w.cleared >= last);
            last = w.cleared;
            let carried = w.state.iter().filter(|s| matches!(s, TargetState::Carried { .. })).count();
            assert_eq!(carried, fleet.iter().filter(|v| v.load.is_some()).count(), "every carried target is on a vehicle");
        });
        cleared += res.cleared;
        picked += res.picked;
        for o in &res.outcomes {
            if o.cleared_s >= 0 {
                assert!(o.picked_s >= 0 && o.picked_s < o.cleared_s);
            }
        }
    }
    (cleared, picked)
}

#[test]
fn properties_reflect_state_based() {
    let (c, p) = check_properties(json!({"mission": {"duration_s": 5400}}), 4);
    assert!(c > 0 && p >= c);
}

#[test]
fn properties_sbsb_behavior_based_crowded() {
    check_properties(json!({"boundary": {"policy": "state-based"}, "avoidance": {"policy": "behavior-based"}, "obstacles": {"count": 150}, "mission": {"duration_s": 3600}}), 3);
    check_properties(json!({"avoidance": {"back_up_m": 0.3, "turn_deg": 100.0}, "obstacles": {"count": 150}, "mission": {"duration_s": 3600}}), 3);
}

#[test]
fn every_carried_target_reaches_the_pile_given_time() {
    // no obstacles, 6 h: a target picked up is delivered within the straight-line homing time
    // (plus the detours round targets still lying); the mission ends at the last delivery
    let m = LandModel::new(land(json!({"obstacles": {"count": 0}, "targets": {"count": 10}, "mission": {"duration_s": 21600}})));
    let homing_bound = (15.0f64 * 2f64.sqrt() / m.rules.carry_step) as i64 + 600 + (m.rules.pickup_s + m.rules.drop_s) as i64;
    for r in m.run_chunk(2, 0, 8, 0).unwrap() {
        for o in &r.outcomes {
            if o.picked_s >= 0 && o.picked_s + homing_bound < r.end_s as i64 {
                assert!(o.cleared_s >= 0 && o.cleared_s - o.picked_s <= homing_bound, "{o:?}");
            }
        }
        assert_eq!(*r.curve.last().unwrap(), r.cleared_end);
        assert_eq!(r.curve[180], r.cleared, "cleared is counted at the 180-min mission time");
        if r.all_cleared() {
            let last = r.outcomes.iter().map(|o| o.cleared_s).max().unwrap();
            assert_eq!(last as u32, r.end_s, "the mission ends when the last target reaches the pile");
        }
    }
}

#[test]
fn the_thesis_default_is_the_issue_scenario() {
    let sc = LandScenario::thesis_default();
    assert_eq!((sc.fleet.vehicles, sc.targets.count, sc.obstacles.count), (5, 20, 20));
    assert_eq!((sc.search.turn_range_deg, sc.mission.duration_s, sc.count_cleared_at_s()), (90.0, 14400, 10800));
    assert_eq!((sc.fleet.speed_mps, sc.fleet.pickup_s, sc.fleet.drop_s), (0.17, 20, 20));
    assert_eq!(sc.sensor.target_radius_m, 0.381);
    assert_eq!(sc.field.side_m, 30.0);
}

// -- the Table 5.2 readings' options (docs/land.md, "Reading Table 5.2") --------------------------

/// One vehicle carrying target 0 from `at` straight to the pile: (second it was cleared, the
/// vehicle's positions each second).
fn deliver(extra: Value, at: (f64, f64)) -> (u32, Vec<(f64, f64)>, Vec<Mode>) {
    let (_, r) = straight(extra);
    let targets = [(at.0 + 0.3, at.1)];
    let mut w = world(&[], &targets);
    let mut v = vehicle(at, 0.0, &r);
    let mut rng = Stream::new(1, 7);
    let (mut path, mut acted) = (vec![], vec![]);
    for t in 1..2000 {
        v.second(&mut w, &r, t, &mut rng);
        path.push((v.x, v.y));
        acted.push(v.acted);
        if let TargetState::Cleared { at_s, .. } = w.state[0] {
            return (at_s, path, acted);
        }
    }
    panic!("never delivered");
}

#[test]
fn pick_up_and_drop_off_handling_times_stand_the_vehicle_still() {
    let (plain, ..) = deliver(json!({}), (10.0, 15.0));
    let (slow, path, acted) = deliver(json!({"fleet": {"pickup_s": 4, "drop_s": 3}}), (10.0, 15.0));
    assert_eq!(slow, plain + 7, "4 s standing at pick-up and 3 s at drop-off, nothing else changes");
    // detected in second 1; seconds 2-5 stand still in PickUp, then homing moves again
    assert!(acted[1..5].iter().all(|m| matches!(m, Mode::PickUp { .. })), "{:?}", &acted[..6]);
    assert!(path[1..5].iter().all(|p| *p == path[0]));
    assert_eq!(acted[5], Mode::Carry);
    assert!(path[5].0 > path[0].0);
    // the last 3 seconds before the drop stand in the drop-off area
    let n = acted.len();
    assert!(acted[n - 4..n - 1].iter().all(|m| matches!(m, Mode::Drop { left_s } if *left_s > 0)));
    assert!(path[n - 4..].iter().all(|p| *p == path[n - 1]) && PILE.reached(path[n - 1].0, path[n - 1].1));
    assert_eq!(acted[n - 1], Mode::Drop { left_s: 0 });
}

#[test]
fn carrying_speed_is_its_own_multiple_of_the_search_speed() {
    let (_, r) = straight(json!({"fleet": {"speed_mps": 0.15, "carry_speed_ratio": 2.0}}));
    assert!((r.carry_step - 0.3).abs() < 1e-12);
    let targets = [(10.3, 15.0)];
    let mut w = world(&[], &targets);
    let mut v = vehicle((10.0, 15.0), 0.0, &r);
    let mut rng = Stream::new(1, 8);
    v.second(&mut w, &r, 1, &mut rng); // a search step at 0.15 m/s, then the pick-up
    assert!((v.x - 10.15).abs() < 1e-9 && v.load == Some(0));
    v.second(&mut w, &r, 2, &mut rng); // homing at 0.30 m/s
    assert!((v.x - 10.45).abs() < 1e-9, "x = {}", v.x);
    let (plain, ..) = deliver(json!({}), (5.0, 15.0));
    let (fast, ..) = deliver(json!({"fleet": {"carry_speed_ratio": 2.0}}), (5.0, 15.0));
    assert!(fast < plain && (plain - fast) as f64 > 0.4 * plain as f64, "{fast} vs {plain}");
    // the obstacle sensor must still see an obstacle before a carrying step touches it
    let e = LandScenario::from_value(&json!({"kind": "land-puca", "fleet": {"speed_mps": 0.15, "carry_speed_ratio": 3.0}})).unwrap_err();
    assert_eq!(e.problems[0].path, "fleet.carry_speed_ratio");
}

#[test]
fn a_mirroring_fence_keeps_the_bias_along_the_fence() {
    for (rule, want) in [("inward", Heading { x: 0.0, y: 1.0 }), ("mirror", Heading::from_angle(FRAC_PI_2 / 2.0))] {
        let (_, r) = straight(json!({"boundary": {"bias_reset": rule}}));
        let mut w = world(&[], &[]);
        let mut v = vehicle((10.0, 0.6), -FRAC_PI_2 / 2.0, &r); // south-east, towards the south fence
        v.bias = Heading::from_angle(-FRAC_PI_2 / 2.0);
        v.second(&mut w, &r, 1, &mut Stream::new(1, 1));
        assert!(close(v.bias, want), "{rule}: bias {:?}", v.bias);
        assert!(close(v.heading, Heading::from_angle(FRAC_PI_2 / 2.0)), "{rule}: the heading reflects either way");
    }
    // a bias that already points in is kept by the mirror
    let (_, r) = straight(json!({"boundary": {"bias_reset": "mirror"}}));
    let mut w = world(&[], &[]);
    let mut v = vehicle((10.0, 0.6), -1.0, &r);
    v.bias = Heading::from_angle(0.3);
    v.second(&mut w, &r, 1, &mut Stream::new(1, 1));
    assert!(close(v.bias, Heading::from_angle(0.3)));
    assert!(LandScenario::from_value(&json!({"kind": "land-puca", "boundary": {"bias_reset": "bounce"}})).is_err());
}

#[test]
fn cleared_is_counted_at_its_own_time_while_the_run_goes_on() {
    let run = |mission: Value| LandModel::new(land(json!({"mission": mission}))).run_chunk(4, 0, 6, 1).unwrap();
    let long = run(json!({"duration_s": 7200, "count_cleared_at_s": 1800}));
    let plain = run(json!({"duration_s": 7200}));
    let mut later = 0;
    for (a, b) in long.iter().zip(&plain) {
        assert_eq!(a.curve, b.curve, "the count's time does not change the run");
        assert_eq!((a.end_s, a.cleared_end), (b.end_s, b.cleared));
        assert_eq!(a.cleared, a.curve[30], "cleared at minute 30");
        assert_eq!(a.all_cleared(), a.cleared_end == a.targets);
        later += (a.cleared_end > a.cleared) as u32;
    }
    assert!(later > 0, "some targets reach the pile after minute 30");
    // a count time past the run's end counts at the end
    for r in run(json!({"duration_s": 600, "count_cleared_at_s": 1800})) {
        assert_eq!(r.cleared, r.cleared_end);
    }
    assert!(LandScenario::from_value(&json!({"kind": "land-puca", "mission": {"count_cleared_at": 3}})).is_err(), "unknown key");
}
