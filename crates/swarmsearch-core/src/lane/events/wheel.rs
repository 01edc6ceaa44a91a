//! The event engine's queue: a timing wheel of seconds. Slot `t mod SLOTS` holds a bit set of
//! the vehicles with an event at second t, so that a second's events come out in rank order (the
//! order the plain loop visits them in, which the shared random stream depends on) at the cost
//! of a few words, however many vehicles are quiet.
//!
//! An event further ahead than the wheel reaches is parked in its last slot; whoever takes it
//! out finds it not yet due and inserts it again. Entries may also be stale (an event moved
//! earlier): the caller keeps each vehicle's true next second and skips the others.

/// Seconds the wheel reaches ahead.
const SLOTS: u32 = 256;

pub struct Wheel {
    /// Words per slot (vehicles / 64, rounded up).
    words: usize,
    bits: Vec<u64>,
}

impl Wheel {
    pub fn new(vehicles: usize) -> Wheel {
        let words = vehicles.div_ceil(64).max(1);
        Wheel { words, bits: vec![0; words * SLOTS as usize] }
    }

    /// Vehicle `i` has an event at second `at` (> `now`, the second being worked).
    #[inline]
    pub fn insert(&mut self, i: usize, at: u32, now: u32) {
        debug_assert!(at > now, "an event in the past");
        let at = at.min(now.saturating_add(SLOTS - 1));
        let slot = (at % SLOTS) as usize * self.words;
        self.bits[slot + i / 64] |= 1 << (i % 64);
    }

    /// Words of a slot's bit set.
    #[inline]
    pub fn words(&self) -> usize {
        self.words
    }

    /// Word `k` of slot `t`'s bit set (vehicles 64 k .. 64 k + 63), emptied: taken word by
    /// word, so that what a taken event inserts (always into a later slot) can go in meanwhile.
    #[inline]
    pub fn take(&mut self, t: u32, k: usize) -> u64 {
        std::mem::take(&mut self.bits[(t % SLOTS) as usize * self.words + k])
    }
}

/// Pop the lowest vehicle of a taken word.
#[inline]
pub fn pop(word: &mut u64, k: usize) -> Option<usize> {
    if *word == 0 {
        return None;
    }
    let i = k * 64 + word.trailing_zeros() as usize;
    *word &= *word - 1;
    Some(i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_come_out_at_their_second_in_rank_order() {
        let mut w = Wheel::new(130);
        for &(i, at) in &[(129, 5), (3, 5), (64, 5), (7, 6), (0, 5)] {
            w.insert(i, at, 1);
        }
        let taken = |w: &mut Wheel, t: u32| {
            let mut got = Vec::new();
            for k in 0..w.words() {
                let mut word = w.take(t, k);
                while let Some(i) = pop(&mut word, k) {
                    got.push(i);
                }
            }
            got
        };
        assert_eq!(taken(&mut w, 5), vec![0, 3, 64, 129]);
        assert_eq!(taken(&mut w, 5), Vec::<usize>::new(), "a slot is emptied by taking it");
        assert_eq!(taken(&mut w, 6), vec![7]);
    }

    #[test]
    fn far_events_are_parked_in_the_last_slot() {
        let mut w = Wheel::new(2);
        w.insert(1, 10_000, 100);
        assert_eq!(w.take(100 + SLOTS - 1, 0), 0b10);
    }
}
