//! Random streams: one independent stream per (seed, replication), so a replication's result
//! never depends on the thread count or on how replications are split into chunks.

use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// SplitMix64 finaliser: a bijective mix of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random stream of one replication.
#[derive(Debug, Clone, PartialEq)]
pub struct Stream(Xoshiro256PlusPlus);

impl Stream {
    pub fn new(seed: u64, replication: u64) -> Stream {
        Stream(Xoshiro256PlusPlus::seed_from_u64(mix(seed) ^ mix(replication ^ 0xD1B5_4A32_D192_ED03)))
    }

    /// A new independent stream keyed by `key`, derived from this one's state without
    /// advancing it (so that drawing forks leaves this stream's sequence untouched).
    pub fn fork(&self, key: u64) -> Stream {
        let mut c = self.0.clone();
        Stream(Xoshiro256PlusPlus::seed_from_u64(mix(c.next_u64()) ^ mix(key ^ 0x6A09_E667_F3BC_C908)))
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    #[inline]
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// True with probability p (the thesis's `drand48() <= p`).
    #[inline]
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_seed_and_replication_and_repeat() {
        let a: Vec<f64> = (0..4).map(|_| 0.0).scan(Stream::new(1, 0), |s, _| Some(s.uniform())).collect();
        let b: Vec<f64> = (0..4).map(|_| 0.0).scan(Stream::new(1, 0), |s, _| Some(s.uniform())).collect();
        let c: Vec<f64> = (0..4).map(|_| 0.0).scan(Stream::new(1, 1), |s, _| Some(s.uniform())).collect();
        let d: Vec<f64> = (0..4).map(|_| 0.0).scan(Stream::new(2, 0), |s, _| Some(s.uniform())).collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_ne!(a, d);
        assert!(a.iter().all(|x| (0.0..1.0).contains(x)));
    }
}
