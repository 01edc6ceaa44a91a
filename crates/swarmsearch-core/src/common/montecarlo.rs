//! Many replications in parallel (rayon), for every model. A chunk is replications first ..
//! first + count; each replication draws only from its own stream, so any split over threads or
//! workers gives bit-identical results.

use rayon::prelude::*;

/// `replicate(r)` for r in `first .. first + count`, in replication order, with `threads`
/// threads (0: all cores).
pub fn run_chunk<R: Send>(first: u64, count: u64, threads: usize, replicate: impl Fn(u64) -> R + Sync + Send) -> Result<Vec<R>, String> {
    let work = || -> Vec<R> { (first..first + count).into_par_iter().map(&replicate).collect() };
    if threads == 0 {
        Ok(work())
    } else {
        Ok(rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?.install(work))
    }
}
