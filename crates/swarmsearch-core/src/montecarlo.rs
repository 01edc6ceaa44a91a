//! Many replications in parallel (rayon). A chunk is replications first .. first + count; each
//! replication draws only from its own stream, so any split over threads or workers gives
//! bit-identical results.

use crate::metrics::{Replication, TargetTotals};
use crate::replication::Model;
use rayon::prelude::*;

/// The replications of one chunk, in replication order, and their per-target sums.
pub struct Chunk {
    pub replications: Vec<Replication>,
    pub targets: TargetTotals,
}

impl Model {
    /// Run replications `first .. first + count` with `threads` threads (0: all cores).
    pub fn run_chunk(&self, seed: u64, first: u64, count: u64, threads: usize) -> Result<Chunk, String> {
        let work = || -> Vec<Replication> {
            (first..first + count).into_par_iter().map(|r| self.replicate(seed, r)).collect()
        };
        let mut replications = if threads == 0 {
            work()
        } else {
            rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?.install(work)
        };
        let mut targets = TargetTotals::new(self.target_slots());
        for r in &replications {
            targets.add(&r.board);
        }
        // per-target detail is in the sums; keep the per-replication rows light (rock outcomes stay)
        for r in &mut replications {
            let rocks = std::mem::take(&mut r.board.rocks);
            r.board = crate::world::Board::new(0);
            r.board.rocks = rocks;
        }
        Ok(Chunk { replications, targets })
    }
}
