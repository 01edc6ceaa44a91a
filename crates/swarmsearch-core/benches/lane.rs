//! Criterion benches of the engine: one replication of the thesis lane (no obstacles) for
//! several fleet sizes, single-threaded. Throughput is reported per vehicle-second stepped.
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use serde_json::json;
use std::hint::black_box;
use std::path::Path;
use swarmsearch_core::{Model, Scenario};

fn lane(c: &mut Criterion) {
    let mut g = c.benchmark_group("lane_1h");
    g.sample_size(10);
    for vehicles in [25u32, 100] {
        let sc = Scenario::from_value(
            &json!({"fleet": {"vehicles": vehicles}, "mission": {"duration_s": 3600, "end_when_all_identified": false}}),
            Path::new("."),
        )
        .unwrap();
        let model = Model::new(sc);
        g.throughput(Throughput::Elements(vehicles as u64 * 3600));
        g.bench_with_input(BenchmarkId::from_parameter(vehicles), &vehicles, |b, _| {
            let mut rep = 0;
            b.iter(|| {
                rep += 1;
                black_box(model.replicate(1, rep))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, lane);
criterion_main!(benches);
