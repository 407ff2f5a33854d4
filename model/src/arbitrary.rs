//! Proptest strategies for random robots that a physicist would accept: DH tables of any
//! shape in both conventions, prismatic joints, and inertias built from a positive definite
//! second moment of mass (so positive definite and within the triangle inequalities).
//!
//! ```
//! use proptest::strategy::{Strategy, ValueTree};
//! let mut runner = proptest::test_runner::TestRunner::deterministic();
//! let spec = dh_model::arbitrary::robot_spec(1..=8).new_tree(&mut runner).unwrap().current();
//! assert!(spec.validate().is_ok());
//! ```

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;

use crate::placement::Placement;
use crate::spec::{Convention, JointKind, LinkSpec, RobotSpec};

/// An inertia tensor about the centre of mass: `I = tr(S) 1 - S` for a second moment of mass
/// `S = m R diag(s) Rᵀ` with every `s > 0`, which is what a body of positive density gives.
pub fn inertia(mass: f64) -> impl Strategy<Value = Matrix3<f64>> {
    (
        prop::array::uniform3(1e-3..0.05f64),
        prop::array::uniform3(-PI..PI),
    )
        .prop_map(move |(s, [roll, pitch, yaw])| {
            let r = Rotation3::from_euler_angles(roll, pitch, yaw).into_inner();
            let second_moment =
                r * Matrix3::from_diagonal(&Vector3::from(s)) * r.transpose() * mass;
            Matrix3::identity() * second_moment.trace() - second_moment
        })
}

/// One link: revolute with probability 3/4, lengths within 0.6 m, a centre of mass within
/// 0.3 m of its frame, masses 0.1 to 5 kg.
pub fn link() -> impl Strategy<Value = LinkSpec> {
    (
        prop::bool::weighted(0.25),
        -0.6..0.6f64,
        -PI..PI,
        -0.6..0.6f64,
        -PI..PI,
        -0.5..0.5f64,
        0.1..5.0f64,
        prop::array::uniform3(-0.3..0.3f64),
        motor(),
    )
        .prop_flat_map(
            |(prismatic, a, alpha, d, theta, offset, mass, com, motor)| {
                inertia(mass).prop_map(move |inertia| {
                    let (armature, viscous, coulomb) = motor;
                    let joint = if prismatic {
                        JointKind::Prismatic
                    } else {
                        JointKind::Revolute
                    };
                    LinkSpec {
                        joint,
                        a,
                        alpha,
                        d: if prismatic { 0.0 } else { d },
                        theta: if prismatic { theta } else { 0.0 },
                        offset,
                        mass,
                        com: Vector3::from(com),
                        inertia,
                        limits: None,
                        lumped_inertia: false,
                        armature,
                        viscous,
                        coulomb,
                    }
                })
            },
        )
}

/// A joint's armature, viscous and Coulomb friction: none for half the joints (the rigid body
/// alone), otherwise each within what a geared joint of a small arm has, Coulomb asymmetric,
/// and for one joint in eight Coulomb friction in one direction of motion only (a legal
/// spec, and the case where one of its two values is zero).
pub fn motor() -> impl Strategy<Value = (f64, f64, [f64; 2])> {
    prop_oneof![
        4 => Just((0.0, 0.0, [0.0, 0.0])),
        3 => (0.0..0.5f64, 0.0..1.0f64, 0.0..0.5f64, -0.5..=0.0f64).prop_map(|(a, v, p, n)| (
            a,
            v,
            [p, n]
        )),
        1 => (0.0..0.5f64, 0.0..1.0f64, 0.01..0.5f64, prop::bool::ANY).prop_map(
            |(a, v, c, forward)| (a, v, if forward { [c, 0.0] } else { [0.0, -c] })
        ),
    ]
}

/// A placement: the identity for half of them (most arms have no base or tool), otherwise an
/// offset within 0.5 m in each axis and any orientation.
pub fn placement() -> impl Strategy<Value = Placement> {
    prop_oneof![
        Just(Placement::IDENTITY),
        (
            prop::array::uniform3(-0.5..0.5f64),
            prop::array::uniform3(-PI..PI)
        )
            .prop_map(|(xyz, rpy)| Placement {
                xyz: xyz.into(),
                rpy: rpy.into(),
            }),
    ]
}

/// A robot with a number of joints in `dof`, either convention, gravity of 9.81 m/s² in a
/// random direction, and a base and a tool each either absent or random.
pub fn robot_spec(dof: RangeInclusive<usize>) -> impl Strategy<Value = RobotSpec> {
    (
        prop::collection::vec(link(), dof),
        prop::bool::ANY,
        prop::array::uniform3(-1.0..1.0f64),
        placement(),
        placement(),
    )
        .prop_map(|(links, modified, g, base, tool)| {
            let g = Vector3::from(g);
            let gravity = if g.norm() > 1e-3 {
                g.normalize() * 9.81
            } else {
                Vector3::new(0.0, 0.0, -9.81)
            };
            RobotSpec {
                name: "random".to_string(),
                convention: if modified {
                    Convention::Modified
                } else {
                    Convention::Standard
                },
                gravity,
                links,
                base,
                tool,
            }
        })
}

/// Joint positions, velocities and accelerations `(q, qd, qdd)`.
pub type State = (Vec<f64>, Vec<f64>, Vec<f64>);

/// A state `(q, qd, qdd)` for `spec`: angles in `[-π, π]`, slides in `[-0.5, 0.5]` m,
/// velocities within 2 and accelerations within 3 (per second, per second squared).
pub fn state(spec: &RobotSpec) -> impl Strategy<Value = State> + use<> {
    let n = spec.dof();
    let q: Vec<BoxedStrategy<f64>> = spec
        .links
        .iter()
        .map(|l| match l.joint {
            JointKind::Revolute => (-PI..PI).boxed(),
            JointKind::Prismatic => (-0.5..0.5f64).boxed(),
        })
        .collect();
    (
        q,
        prop::collection::vec(-2.0..2.0f64, n),
        prop::collection::vec(-3.0..3.0f64, n),
    )
}

/// A random robot with a random state of it.
pub fn robot_and_state(dof: RangeInclusive<usize>) -> impl Strategy<Value = (RobotSpec, State)> {
    robot_spec(dof).prop_flat_map(|spec| {
        let state = state(&spec);
        (Just(spec), state)
    })
}
