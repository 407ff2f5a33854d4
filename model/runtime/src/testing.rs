//! Helpers of this crate's tests.

/// A deterministic uniform number in [0, 1) (xorshift), the one every test of the crate draws from.
pub(crate) fn uniform(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}
