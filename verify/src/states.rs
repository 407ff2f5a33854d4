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

    /// [`States::state`] with every revolute angle scaled by `turns` (many turns of a
    /// continuous joint): angle sums about parallel axes are rounded, so their sines lose
    /// accuracy in proportion to |q| (see the guide's "Accuracy").
    pub fn state_with_turns(&mut self, spec: &RobotSpec, turns: f64) -> [Vec<f64>; 3] {
        let [mut q, qd, qdd] = self.state(spec);
        for (qi, link) in q.iter_mut().zip(&spec.links) {
            if link.joint == JointKind::Revolute {
                *qi *= turns;
            }
        }
        [q, qd, qdd]
    }
}

/// Every this-many-th state that `dh-verify check` and `report` draw has its angles scaled by
/// [`LARGE_ANGLE_TURNS`], so that the checks cover joints far from their zero.
pub const LARGE_ANGLE_EVERY: usize = 10;

/// The scale of those states' angles: up to about ±3000 rad (500 turns).
pub const LARGE_ANGLE_TURNS: f64 = 1000.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn many_turns_scale_the_revolute_angles_only() {
        let spec = RobotSpec::from_toml_str(
            "name = \"rp\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
             [[link]]\na = 0.5\nmass = 1.0\n[[link]]\njoint = \"prismatic\"\nmass = 1.0\n",
        )
        .unwrap();
        let [q, qd, qdd] = States(7).state(&spec);
        let [big, bqd, bqdd] = States(7).state_with_turns(&spec, LARGE_ANGLE_TURNS);
        assert_eq!(big[0], q[0] * LARGE_ANGLE_TURNS);
        assert!(big[0].abs() <= std::f64::consts::PI * LARGE_ANGLE_TURNS);
        assert_eq!(big[1], q[1]);
        assert_eq!((bqd, bqdd), (qd, qdd));
    }
}
