//! Bit sets over indices (targets known, rocks mapped).

/// Whether bit `i` of a bit set is set (false beyond its end).
#[inline]
pub fn has_bit(bits: &[u64], i: u32) -> bool {
    bits.get((i / 64) as usize).is_some_and(|b| b & (1 << (i % 64)) != 0)
}

/// Set bit `i` of a bit set (ignored beyond its end).
#[inline]
pub fn set_bit(bits: &mut [u64], i: u32) {
    if let Some(b) = bits.get_mut((i / 64) as usize) {
        *b |= 1 << (i % 64);
    }
}
