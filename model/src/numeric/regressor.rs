//! The regressor `Y(q, q̇, q̈)` by the linearity of Newton–Euler in the parameters: each
//! inertial column is the change of the torques when one parameter grows by one, from a
//! reference arm of unit point masses, through this module's own Newton–Euler ([`super::rnea`],
//! which knows nothing of the parameter layout); the armature and friction columns are the
//! description's own friction law ([`LinkSpec::friction`]) with unit coefficients.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::rnea::rnea;
use crate::parameters::PER_JOINT;
use crate::spec::{LinkSpec, RobotSpec};

/// A link with the ten inertial parameters `p` (about the link frame's origin, in the order
/// of [`crate::parameters::PARAMETER_KINDS`]), as Newton–Euler takes them: mass, centre of
/// mass `h / m`, inertia about it. Needs `m ≠ 0`; the tensor need not be physical.
fn link_with(link: &LinkSpec, p: &[f64]) -> LinkSpec {
    let m = p[9];
    let c = Vector3::new(p[6], p[7], p[8]) / m;
    let origin = Matrix3::new(p[0], p[1], p[2], p[1], p[3], p[4], p[2], p[4], p[5]);
    LinkSpec {
        mass: m,
        com: c,
        inertia: origin - (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * m,
        armature: 0.0,
        viscous: 0.0,
        coulomb: [0.0, 0.0],
        ..link.clone()
    }
}

/// `Y(q, q̇, q̈)`, `n × 14 n`.
pub fn regressor(spec: &RobotSpec, q: &[f64], qd: &[f64], qdd: &[f64]) -> DMatrix<f64> {
    let n = spec.dof();
    // The reference arm: a unit point mass at every link frame's origin.
    let mut unit = [0.0; 10];
    unit[9] = 1.0;
    let reference = RobotSpec {
        links: spec.links.iter().map(|l| link_with(l, &unit)).collect(),
        ..spec.clone()
    };
    let base = rnea(&reference, q, qd, qdd, &spec.gravity);
    let mut y = DMatrix::zeros(n, PER_JOINT * n);
    for j in 0..n {
        for k in 0..10 {
            let mut p = unit;
            p[k] += 1.0;
            let mut moved = reference.clone();
            moved.links[j] = link_with(&spec.links[j], &p);
            let column: DVector<f64> = rnea(&moved, q, qd, qdd, &spec.gravity) - &base;
            y.set_column(PER_JOINT * j + k, &column);
        }
        let unit_law = |viscous: f64, coulomb: [f64; 2]| {
            LinkSpec {
                viscous,
                coulomb,
                ..LinkSpec::default()
            }
            .friction(qd[j])
        };
        let at = PER_JOINT * j;
        y[(j, at + 10)] = qdd[j];
        y[(j, at + 11)] = unit_law(1.0, [0.0, 0.0]);
        // Fc sign(q̇): c₊ = 1, c₋ = -1; Fo sign(q̇)²: c₊ = c₋ = 1.
        y[(j, at + 12)] = unit_law(0.0, [1.0, -1.0]);
        y[(j, at + 13)] = unit_law(0.0, [1.0, 1.0]);
    }
    y
}
