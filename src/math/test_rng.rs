//! The deterministic generator of the crate's unit tests (SplitMix64).

/// The next value of the sequence kept in `state`.
pub(crate) fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The generator as a value, with integer ranges.
pub(crate) struct Rng(pub u64);

impl Rng {
    /// The next value.
    pub(crate) fn next(&mut self) -> u64 {
        next(&mut self.0)
    }
    /// A value in `lo..hi`.
    pub(crate) fn range(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next() % (hi - lo) as u64) as i64
    }
}
