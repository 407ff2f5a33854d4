//! Models that are legal but degenerate: a mass matrix singular at every configuration, so
//! that forward dynamics never has a result. Published models have this (a last link that is a
//! point mass on its joint's axis); it is worth one plain sentence, not a failure per state.

use core::fmt;

use super::NumericModel;
use crate::JointKind;

/// Why `M` is singular at every configuration: the first joint whose pivot fails everywhere.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Degeneracy {
    /// The joint (0-based).
    pub joint: usize,
    /// Whether its motion moves no mass and no inertia at all (`M_jj = 0`); otherwise it only
    /// repeats the motion of the joints before it.
    pub moves_nothing: bool,
}

impl fmt::Display for Degeneracy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let joint = self.joint + 1;
        if self.moves_nothing {
            write!(
                f,
                "joint {joint} moves no mass and no inertia (what it carries lies on its axis, or has none): the mass matrix is singular at every configuration, so forward dynamics is always None; everything else is defined"
            )
        } else {
            write!(
                f,
                "joint {joint} only repeats the motion of the joints before it: the mass matrix is singular at every configuration, so forward dynamics is always None; everything else is defined"
            )
        }
    }
}

/// The configurations tried: a few generic ones (no special angle, no zero), so that a
/// singularity found at all of them is the model's and not a configuration's.
const SAMPLES: [f64; 4] = [0.3711, -1.2093, 2.0317, -0.6429];

impl NumericModel {
    /// The model's degeneracy, if its mass matrix is singular at every configuration by
    /// [`crate::PIVOT_TOLERANCE`]'s rule (tried at four generic configurations).
    pub fn degeneracy(&self) -> Option<Degeneracy> {
        let n = self.dof();
        let mut first_failing = Vec::with_capacity(SAMPLES.len());
        let mut moves_nothing = vec![true; n];
        for (k, &base) in SAMPLES.iter().enumerate() {
            let q: Vec<f64> = (0..n)
                .map(|i| {
                    let v = base * (1.0 + 0.37 * i as f64) + 0.11 * k as f64;
                    match self.spec.links[i].joint {
                        JointKind::Revolute => v,
                        JointKind::Prismatic => 0.1 * v,
                    }
                })
                .collect();
            let m = self.mass_matrix(&q);
            let sizes = self.mass_matrix_term_sizes(&q);
            for (j, nothing) in moves_nothing.iter_mut().enumerate() {
                *nothing &= m[(j, j)].abs() <= super::ldlt::ROUNDING * sizes[j];
            }
            match super::ldlt::factor(&m, &sizes) {
                // Regular here: not singular everywhere.
                Ok(_) => return None,
                Err(j) => first_failing.push(j),
            }
        }
        let joint = moves_nothing
            .iter()
            .position(|&b| b)
            .unwrap_or(first_failing[0]);
        Some(Degeneracy {
            joint,
            moves_nothing: moves_nothing[joint],
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::{NumericModel, RobotSpec};

    fn model(text: &str) -> NumericModel {
        NumericModel::new(&RobotSpec::from_toml_str(text).unwrap()).unwrap()
    }

    #[test]
    fn a_last_link_on_its_axis_moves_nothing() {
        // Joint 2 turns a point mass that lies on its axis.
        let m = model(
            "name = \"tip\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
             [[link]]\na = 0.5\nmass = 1.0\ncom = [-0.25, 0.0, 0.0]\n[[link]]\nd = 0.1\nmass = 1.0\n",
        );
        let d = m.degeneracy().expect("degenerate");
        assert_eq!((d.joint, d.moves_nothing), (1, true));
        assert!(
            d.to_string()
                .starts_with("joint 2 moves no mass and no inertia")
        );
        assert!(d.to_string().contains("forward dynamics is always None"));
    }

    /// A last link of 1e-20 kg beside links of 1 kg: its joint's `M_jj` is 1e-20 of the
    /// others', far below their rounding, but exact. Taken for rounding of the arm's largest
    /// entry, it made the model "move no mass", and `dh-verify check` failed every state
    /// where the generated forward dynamics (rightly) had a result.
    #[test]
    fn a_light_last_link_is_not_degenerate() {
        for mass in ["1e-20", "1e-200"] {
            let m = model(&format!(
                "name = \"light\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\n\
                 [[link]]\na = 1.0\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n\
                 [[link]]\na = 1.0\nmass = {mass}\ncom = [-0.5, 0.0, 0.0]\n"
            ));
            assert_eq!(m.degeneracy(), None, "mass {mass}");
            assert!(
                m.forward_dynamics(&[0.3, 1.1], &[0.0, 0.0], &[0.0, 0.0])
                    .is_ok()
            );
        }
    }

    #[test]
    fn a_regular_arm_is_not_degenerate() {
        let m = model(
            "name = \"two\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
             [[link]]\na = 0.5\nmass = 1.0\ncom = [-0.25, 0.0, 0.0]\n[[link]]\na = 0.4\nmass = 1.0\ncom = [-0.2, 0.0, 0.0]\n",
        );
        assert_eq!(m.degeneracy(), None);
    }
}
