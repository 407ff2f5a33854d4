//! The joint trajectory along the paper's line trace, which the reproduction plots and the
//! audit checks the printed torques against.

use crate::paper;

/// One instant of a joint trajectory (rad, rad/s, rad/s²).
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Joint angles.
    pub q: [f64; 2],
    /// Joint velocities.
    pub qd: [f64; 2],
    /// Joint accelerations.
    pub qdd: [f64; 2],
}

/// Quintic rest-to-rest blend `s(τ) = 10τ³ - 15τ⁴ + 6τ⁵` and its derivatives.
fn quintic(tau: f64) -> (f64, f64, f64) {
    let (t2, t3) = (tau * tau, tau * tau * tau);
    (
        10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2,
        30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2,
        60.0 * tau - 180.0 * t2 + 120.0 * t3,
    )
}

/// The line trace: the Arduino program visits the MATLAB program's ten points, one every
/// 1.5 s. Here each step is a smooth rest-to-rest (quintic) move in joint space taking the
/// whole 1.5 s, from point 1 at rest to point 10 at rest; `per_segment` samples per step.
pub fn line_trajectory(per_segment: usize) -> Vec<Sample> {
    let (t1, t2) = paper::matlab_ik(true).expect("the corrected program runs");
    let way: Vec<[f64; 2]> = (0..t1.len())
        .map(|k| [t1[k].to_radians(), t2[k].to_radians()])
        .collect();
    let step = paper::ARDUINO_STEP_MS / 1000.0;
    let mut out = Vec::new();
    for (k, pair) in way.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        let last = k + 2 == way.len();
        let n = if last { per_segment + 1 } else { per_segment };
        for i in 0..n {
            let tau = i as f64 / per_segment as f64;
            let (s, sd, sdd) = quintic(tau);
            let d = [b[0] - a[0], b[1] - a[1]];
            out.push(Sample {
                t: (k as f64 + tau) * step,
                q: [a[0] + s * d[0], a[1] + s * d[1]],
                qd: [sd * d[0] / step, sd * d[1] / step],
                qdd: [sdd * d[0] / (step * step), sdd * d[1] / (step * step)],
            });
        }
    }
    out
}
