//! Criterion benches of non-ideal motion (issue #13 item 6): one controlled move
//! (`Kinematics::advance`, 10 Euler steps) of the tracked and the steered vehicle, and one 1-h
//! replication of 25 vehicles with tracked, steered and ideal kinematics with navigation error,
//! single-threaded. Throughput is per move, and per vehicle-second stepped.
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use serde_json::json;
use std::hint::black_box;
use std::path::Path;
use swarmsearch_core::common::kinematics::{wrap, Kinematics, Pose};
use swarmsearch_core::{Model, Scenario};

fn scenario(v: serde_json::Value) -> Scenario {
    Scenario::from_value(&v, Path::new(".")).unwrap()
}

fn advance(c: &mut Criterion) {
    let mut g = c.benchmark_group("advance");
    // 900 moves: a new command every 9 moves (TBHC 9 s), 2.1 rad on from the last
    let moves = 900u64;
    g.throughput(Throughput::Elements(moves));
    for model in ["tracked", "steered"] {
        let k = Kinematics::new(&scenario(json!({"kinematics": {"model": model}})).kinematics);
        g.bench_with_input(BenchmarkId::from_parameter(model), &k, |b, k| {
            b.iter(|| {
                let mut p = Pose { x: 0.0, y: 0.0, psi: 0.0 };
                let mut com = 1.0f64;
                for i in 0..moves {
                    if i % 9 == 0 {
                        com = wrap(com + 2.1) + std::f64::consts::PI;
                    }
                    p = k.advance(p, black_box(com), 0.0, 0.3048, 1.0);
                }
                black_box(p)
            })
        });
    }
    g.finish();
}

fn replication(c: &mut Criterion) {
    let mut g = c.benchmark_group("dynamic_lane_1h");
    g.sample_size(10);
    let m = json!({"duration_s": 3600, "end_when_all_identified": false});
    for (name, v) in [
        ("tracked", json!({"kinematics": {"model": "tracked"}, "mission": m})),
        ("steered", json!({"kinematics": {"model": "steered"}, "mission": m})),
        ("ideal-nav", json!({"navigation": {"gps": "gauss-markov", "compass_noise_deg": 2}, "mission": m})),
    ] {
        let model = Model::new(scenario(v));
        g.throughput(Throughput::Elements(25 * 3600));
        g.bench_with_input(BenchmarkId::from_parameter(name), &model, |b, model| {
            let mut rep = 0;
            b.iter(|| {
                rep += 1;
                black_box(model.replicate(1, rep))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, advance, replication);
criterion_main!(benches);
