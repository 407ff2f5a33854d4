//! What the benchmarks share: the states they time.

use dh_model::nalgebra::SVector;
use dh_verify::states::States;

/// How many states each function is timed over.
pub const STATES: usize = 256;

/// The states timed, the same in every run: uniform in [-2, 2], as the Pinocchio anchor
/// benchmark draws them.
pub fn states<const N: usize>() -> Vec<[SVector<f64, N>; 3]> {
    let mut x = States(0x9E37_79B9_7F4A_7C15);
    (0..STATES)
        .map(|_| [(); 3].map(|_| SVector::<f64, N>::from_fn(|_, _| x.uniform() * 4.0 - 2.0)))
        .collect()
}
