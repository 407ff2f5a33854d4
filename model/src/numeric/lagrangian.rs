//! Inverse dynamics from the energies alone: `tau = d/dt dL/dqd - dL/dq`, `L = T - U`, by
//! central finite differences, sharing nothing with Newton–Euler but the kinematics.
//!
//! - `dL/dqd_i`: a central difference in `qd_i` with step 1. `T` is exactly quadratic in `qd`,
//!   so this difference has no truncation error at any step; a large one keeps rounding small.
//! - `d/dt`: the momentum is differentiated along the trajectory `q + qd t + qdd t²/2`, and
//!   `dL/dq_i` in `q_i`, each by the five-point stencil
//!   `(-f(2h) + 8 f(h) - 8 f(-h) + f(-2h)) / 12h` with `h = 1e-3`: truncation error
//!   `h⁴ f⁽⁵⁾ / 30` (about `3e-14` of the fifth derivative) and rounding about `ε |L| / h`
//!   (about `2e-13 |L|`).
//!
//! Together the error is near `1e-11` of the torque scale for arms of unit size and speed;
//! tests allow `1e-6` relative.

use nalgebra::DVector;

use super::energy::{kinetic_energy, potential_energy};
use crate::spec::RobotSpec;

/// The step of the five-point stencils, in s (time) and rad or m (joint positions).
pub const STENCIL_STEP: f64 = 1e-3;
/// The step of the central difference in the joint velocities (exact for a quadratic).
pub const VELOCITY_STEP: f64 = 1.0;

/// `f'(0)` by the five-point central difference with step `h`: error `h⁴ f⁽⁵⁾ / 30` plus
/// rounding of about `ε |f| / h`. `f` may return a number or a vector.
pub fn five_point<V>(f: impl Fn(f64) -> V, h: f64) -> V
where
    V: core::ops::Neg<Output = V>
        + core::ops::Add<Output = V>
        + core::ops::Sub<Output = V>
        + core::ops::Mul<f64, Output = V>
        + core::ops::Div<f64, Output = V>,
{
    (-f(2.0 * h) + f(h) * 8.0 - f(-h) * 8.0 + f(-2.0 * h)) / (12.0 * h)
}

fn lagrangian(spec: &RobotSpec, q: &[f64], qd: &[f64]) -> f64 {
    kinetic_energy(spec, q, qd) - potential_energy(spec, q)
}

fn shifted(x: &[f64], i: usize, by: f64) -> Vec<f64> {
    let mut y = x.to_vec();
    y[i] += by;
    y
}

/// `dL/dqd_i` (only `T` depends on `qd`).
fn momentum(spec: &RobotSpec, q: &[f64], qd: &[f64], i: usize) -> f64 {
    let s = VELOCITY_STEP;
    (kinetic_energy(spec, q, &shifted(qd, i, s)) - kinetic_energy(spec, q, &shifted(qd, i, -s)))
        / (2.0 * s)
}

/// `tau` from Lagrange's equations, the derivatives taken by finite differences of `T - U`.
pub fn lagrangian_inverse_dynamics(
    spec: &RobotSpec,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> DVector<f64> {
    let n = spec.dof();
    let along = |t: f64| -> (Vec<f64>, Vec<f64>) {
        let qt = (0..n)
            .map(|k| q[k] + qd[k] * t + 0.5 * qdd[k] * t * t)
            .collect();
        let qdt = (0..n).map(|k| qd[k] + qdd[k] * t).collect();
        (qt, qdt)
    };
    DVector::from_fn(n, |i, _| {
        let dp_dt = five_point(
            |t| {
                let (qt, qdt) = along(t);
                momentum(spec, &qt, &qdt, i)
            },
            STENCIL_STEP,
        );
        let dl_dq = five_point(|h| lagrangian(spec, &shifted(q, i, h), qd), STENCIL_STEP);
        dp_dt - dl_dq
    })
}
