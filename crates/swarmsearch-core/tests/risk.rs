//! The landing craft's corridor (issue #26; lane/risk.rs, lane/spec/risk.rs): what it counts,
//! that it changes nothing else, and every key validated.

use serde_json::{json, Value};
use std::path::Path;
use swarmsearch_core::lane::replication::Stepping;
use swarmsearch_core::lane::metrics::ReplicationSummary;
use swarmsearch_core::{Model, Scenario};
mod common;
use common::problems;

fn scenario(v: Value) -> Scenario {
    Scenario::from_value(&v, Path::new(".")).expect("valid scenario")
}

fn base() -> Value {
    json!({"mission": {"duration_s": 1800, "end_when_all_identified": false}, "fleet": {"vehicles": 10}})
}

fn with_risk(mut v: Value, risk: Value) -> Value {
    v["risk"] = risk;
    v
}

fn runs(v: Value, n: u64) -> Vec<ReplicationSummary> {
    let m = Model::new(scenario(v));
    (0..n).map(|r| m.replicate(3, r)).collect()
}

#[test]
fn a_corridor_changes_nothing_else() {
    let want: Vec<String> = runs(base(), 4).iter().map(|r| format!("{r:?}")).collect();
    let got: Vec<String> = runs(with_risk(base(), json!({"corridor": "centre", "width_m": 10.0})), 4)
        .into_iter()
        .map(|mut r| {
            assert!(r.corridor.is_some());
            r.corridor = None;
            format!("{r:?}")
        })
        .collect();
    assert_eq!(got, want);
    // and a scenario without [risk] resolves without it
    assert!(scenario(base()).to_json_value().get("risk").is_none());
}

#[test]
fn the_whole_lane_as_corridor_counts_every_threat_left() {
    let sc = scenario(base());
    let (w, l) = (sc.lane.width_m, sc.lane.length_m);
    // a route up the middle, wide enough to hold the whole lane
    let risk = json!({"corridor_m": [[w / 2.0, 0.0], [w / 2.0, l]], "width_m": 2.0 * (w + l)});
    for extra in [json!({}), json!({"failures": {"rate_per_h": 1.5, "reporting": "on-recovery"}})] {
        let mut v = with_risk(base(), risk.clone());
        if let Some(f) = extra.get("failures") {
            v["failures"] = f.clone();
        }
        for r in runs(v, 6) {
            let c = r.corridor.as_ref().unwrap();
            assert_eq!(c.threats, r.threats);
            let left: Vec<u32> = r.curve.iter().map(|&found| r.threats - found).collect();
            assert_eq!(c.left, left, "{extra}");
            assert!(c.left.windows(2).all(|p| p[1] <= p[0]), "never rises");
        }
    }
}

#[test]
fn a_corridor_away_from_every_target_holds_none() {
    let sc = scenario(base());
    let (w, l) = (sc.lane.width_m, sc.lane.length_m);
    // a thin route along the lane's left edge, farther than its half width from every target
    let nearest = sc.target_list.iter().map(|t| t.x).fold(f64::INFINITY, f64::min);
    assert!(nearest > 0.5, "the layout has a target at the edge: {nearest}");
    for r in runs(with_risk(base(), json!({"corridor_m": [[0.0, 0.0], [0.0, l]], "width_m": 0.5})), 3) {
        let c = r.corridor.unwrap();
        assert_eq!(c.threats, 0);
        assert!(c.left.iter().all(|&n| n == 0));
    }
    // a route across the lane's middle holds those threats within its half width, as counted by hand
    let (y, half) = (l / 2.0, 15.0);
    let want = sc.target_list.iter().filter(|t| t.threat && (t.y - y).abs() <= half).count() as u32;
    let r = &runs(with_risk(base(), json!({"corridor_m": [[0.0, y], [w, y]], "width_m": 2.0 * half})), 1)[0];
    assert_eq!(r.corridor.as_ref().unwrap().threats, want);
    assert!(want > 0);
}

#[test]
fn the_event_engine_counts_the_corridor_as_the_plain_loop() {
    let v = with_risk(json!({"mission": {"duration_s": 1200}}), json!({"corridor": "centre", "width_m": 40.0}));
    let events = Model::new(scenario(v.clone()));
    let mut plain = Model::new(scenario(v));
    plain.stepping = Stepping::Plain;
    for r in 0..3 {
        assert_eq!(format!("{:?}", events.replicate(9, r)), format!("{:?}", plain.replicate(9, r)));
    }
}

#[test]
fn the_centre_line_runs_seaward_to_shore() {
    let sc = scenario(with_risk(base(), json!({"corridor": "centre", "width_m": 5.0})));
    let (w, l) = (sc.lane.width_m, sc.lane.length_m);
    let risk = sc.risk.as_ref().unwrap();
    assert_eq!(risk.corridor_m, vec![[w / 2.0, 0.0], [w / 2.0, l]]);
    assert_eq!((risk.actuation_p, risk.goal), (1.0, 0.05));
    // an L-shaped lane: every point of its centre line in the lane, from its seaward end to its shore end
    let l_shape = json!({"polygon_m": [[0, 0], [100, 0], [100, 60], [40, 60], [40, 200], [0, 200]], "zones": 1});
    let sc = scenario(json!({"lane": l_shape, "risk": {"corridor": "centre", "width_m": 5.0}}));
    let c = &sc.risk.as_ref().unwrap().corridor_m;
    assert!(c.first().unwrap()[1] < 1e-6 && c.last().unwrap()[1] > 200.0 - 1e-6);
    assert!(c.iter().all(|p| p[0] >= 0.0 && (p[1] <= 60.0 || p[0] <= 40.0)), "{c:?}");
    assert!(c.iter().any(|p| (p[0] - 50.0).abs() < 1e-9) && c.iter().any(|p| (p[0] - 20.0).abs() < 1e-9));
}

#[test]
fn every_risk_key_is_checked() {
    let bad = |risk: Value, path: &str, says: &str| {
        let p = problems(with_risk(base(), risk.clone()));
        assert!(p.iter().any(|(q, a)| q == path && a.contains(says)), "{risk}: {p:?}");
    };
    let ok = json!({"corridor": "centre", "width_m": 5.0});
    assert!(problems(with_risk(base(), ok.clone())).is_empty());
    bad(json!({"corridor": "centre"}), "risk.width_m", "required");
    bad(json!({"corridor": "centre", "width_m": 0.0}), "risk.width_m", "[0.01, 10000]");
    bad(json!({"corridor": "centre", "width_m": f64::NAN}), "risk.width_m", "a number");
    bad(json!({"corridor": "centre", "width_m": 5.0, "actuation_p": 1.5}), "risk.actuation_p", "[0, 1]");
    bad(json!({"corridor": "centre", "width_m": 5.0, "actuation_p": -0.1}), "risk.actuation_p", "[0, 1]");
    bad(json!({"corridor": "centre", "width_m": 5.0, "goal": 0.0}), "risk.goal", "(0, 1)");
    bad(json!({"corridor": "centre", "width_m": 5.0, "goal": 1.0}), "risk.goal", "(0, 1)");
    bad(json!({"corridor": "centre", "width_m": 5.0, "goal": "low"}), "risk.goal", "(0, 1)");
    bad(json!({"corridor": "middle", "width_m": 5.0}), "risk.corridor", "\"centre\"");
    bad(json!({"width_m": 5.0}), "risk.corridor_m", "risk.corridor = \"centre\"");
    bad(json!({"corridor": "centre", "corridor_m": [[1, 1], [2, 2]], "width_m": 5.0}), "risk.corridor", "only one of");
    bad(json!({"corridor_m": [[1, 1]], "width_m": 5.0}), "risk.corridor_m", "2 to 1000");
    bad(json!({"corridor_m": [[1, 1], [2, "x"]], "width_m": 5.0}), "risk.corridor_m", "finite numbers");
    bad(json!({"corridor_m": [[1, 1], [2, -5]], "width_m": 5.0}), "risk.corridor_m[1]", "inside the lane");
    bad(json!({"corridor": "centre", "width_m": 5.0, "colour": "red"}), "risk.colour", "");
    // in a polygon lane, a segment that leaves the lane between two vertices inside it
    let l_shape = json!({"polygon_m": [[0, 0], [100, 0], [100, 60], [40, 60], [40, 200], [0, 200]], "zones": 1});
    let p = problems(json!({"lane": l_shape, "risk": {"corridor_m": [[90, 10], [20, 190]], "width_m": 5.0}}));
    assert!(p.iter().any(|(q, a)| q == "risk.corridor_m[0]" && a.contains("crosses the lane's edge")), "{p:?}");
    let p = problems(json!({"lane": l_shape, "risk": {"corridor_m": [[90, 10], [20, 30], [20, 190]], "width_m": 5.0}}));
    assert!(p.is_empty(), "{p:?}");
}
