use swarmsearch_core::land::{LandModel, LandScenario};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(200);
    let extra: serde_json::Value = serde_json::from_str(args.get(2).map(|s| s.as_str()).unwrap_or("{}")).unwrap();
    let mut doc = serde_json::json!({"kind": "land-puca"});
    for (k, v) in extra.as_object().unwrap() { doc[k] = v.clone(); }
    let sc = LandScenario::from_value(&doc).unwrap();
    let m = LandModel::new(sc);
    let t0 = std::time::Instant::now();
    let reps = m.run_chunk(1, 0, n, 0).unwrap();
    let el = t0.elapsed().as_secs_f64();
    let k = reps.len() as f64;
    let end: f64 = reps.iter().map(|r| r.end_s as f64 / 60.0).sum::<f64>() / k;
    let cl: f64 = reps.iter().map(|r| r.cleared as f64).sum::<f64>() / k;
    let c50: f64 = reps.iter().map(|r| r.curve[50.min(r.curve.len()-1)] as f64 / r.targets as f64).sum::<f64>() / k;
    let contacts: f64 = reps.iter().map(|r| r.contacts as f64).sum::<f64>() / k;
    println!("n={n} end_min={end:.1} cleared={cl:.2} frac50={c50:.3} contacts={contacts:.0} wall={el:.2}s");
}
