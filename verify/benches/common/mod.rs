//! What the benches share.

/// A deterministic uniform number in [-2, 2) (xorshift), so every run times the same inputs;
/// the range is the one the Pinocchio anchor benchmark draws from.
pub fn uniform(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
}
