//! Run a scenario from the command line, without Python:
//! `cargo run --release --example run -- '{"fleet": {"vehicles": 50}}' 1000 1`
//! (scenario as JSON, replications, seed). Prints means and vehicle-steps per second.
use std::time::Instant;
use swarmsearch_core::{Model, Scenario};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let json = args.get(1).map(String::as_str).unwrap_or("{}");
    let reps: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let threads: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0);
    let sc = match Scenario::from_json_str(json, std::path::Path::new(".")) {
        Ok(s) => s,
        Err(e) => {
            eprint!("{e}");
            std::process::exit(2);
        }
    };
    let model = Model::new(sc);
    let t0 = Instant::now();
    let chunk = model.run_chunk(seed, 0, reps, threads).expect("thread pool");
    let wall = t0.elapsed().as_secs_f64();
    let n = reps as f64;
    let r = &chunk.replications;
    let mean = |f: &dyn Fn(&swarmsearch_core::ReplicationSummary) -> f64| r.iter().map(f).sum::<f64>() / n;
    let end = mean(&|x| x.end_s as f64 / 60.0);
    let idf = mean(&|x| x.identified as f64);
    let sd = (r.iter().map(|x| (x.identified as f64 - idf).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
    let steps: u64 = r.iter().map(|x| x.vehicle_steps).sum();
    println!(
        "rocks {:.1} mapped {:.2}  reps {reps}  mean_end_min {end:.2}  mean_identified {idf:.3} (se {:.3})  encounters {:.1}  TO {:.1}  NTO {:.1}  vehicle-steps {steps}  wall {wall:.3} s  {:.3e} vehicle-steps/s",
        mean(&|x| x.rocks.len() as f64),
        mean(&|x| x.mapped as f64),
        sd / n.sqrt(),
        mean(&|x| x.encounters as f64),
        mean(&|x| x.to_classifications as f64),
        mean(&|x| x.nto_classifications as f64),
        steps as f64 / wall
    );
}
