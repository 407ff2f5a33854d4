//! Deterministic states for the checks and the benches (xorshift), so that a failure can be
//! rerun and every run times the same inputs.

use dh_model::{JointKind, RobotSpec};

/// A deterministic generator of states (xorshift), so a failure can be rerun.
pub struct States(pub u64);

impl States {
    /// The next number, uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A state `[q, qd, qdd]`: revolute angles in [-π, π), prismatic positions in
    /// [-0.5, 0.5), velocities in [-2, 2), accelerations in [-3, 3).
    pub fn state(&mut self, spec: &RobotSpec) -> [Vec<f64>; 3] {
        let mut q = Vec::new();
        for link in &spec.links {
            q.push(match link.joint {
                JointKind::Revolute => (self.uniform() * 2.0 - 1.0) * std::f64::consts::PI,
                JointKind::Prismatic => self.uniform() - 0.5,
            });
        }
        let n = spec.dof();
        let qd = (0..n).map(|_| self.uniform() * 4.0 - 2.0).collect();
        let qdd = (0..n).map(|_| self.uniform() * 6.0 - 3.0).collect();
        [q, qd, qdd]
    }
}
