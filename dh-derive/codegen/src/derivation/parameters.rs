//! The numeric parameters of each joint frame: the DH constants in the joint-frame chain, and
//! the links' inertia moved into the joint frames (Khalil's parameters), then regrouped.

use dh_model::nalgebra::{Matrix3, Vector3};
use dh_model::{Convention, JointKind, RobotSpec};

use crate::graph::{exact_cos, exact_sin};

/// One joint frame's constants.
#[derive(Debug, Clone)]
pub(super) struct Joint {
    pub(super) kind: JointKind,
    /// `a'`, `cos α'`, `sin α'` of the transform from the previous joint frame.
    pub(super) a: f64,
    pub(super) cos_alpha: f64,
    pub(super) sin_alpha: f64,
    /// Whether `α'` is zero: this joint's axis is parallel to the previous one (same sense).
    pub(super) parallel: bool,
    /// The constant of `θ` (prismatic) or `d` (revolute), and the joint's offset.
    pub(super) theta: f64,
    pub(super) d: f64,
    pub(super) offset: f64,
    /// `E_i`: from the joint frame to the link frame.
    pub(super) tool_a: f64,
    pub(super) tool_cos_alpha: f64,
    pub(super) tool_sin_alpha: f64,
    /// Mass, first moment `m c` and inertia about the origin, in joint-frame axes.
    pub(super) mass: f64,
    pub(super) first_moment: Vector3<f64>,
    pub(super) inertia_origin: Matrix3<f64>,
}

/// `Rx(α)` from its cosine and sine.
fn rot_x(c: f64, s: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Every joint frame of `spec`, with its link's inertia moved into it.
pub(super) fn joints(spec: &RobotSpec) -> Vec<Joint> {
    spec.links
        .iter()
        .enumerate()
        .map(|(i, link)| {
            let ((a, alpha), (tool_a, tool_alpha)) = match spec.convention {
                Convention::Modified => ((link.a, link.alpha), (0.0, 0.0)),
                Convention::Standard => {
                    let prev = if i == 0 {
                        (0.0, 0.0)
                    } else {
                        (spec.links[i - 1].a, spec.links[i - 1].alpha)
                    };
                    (prev, (link.a, link.alpha))
                }
            };
            let (tc, ts) = (exact_cos(tool_alpha), exact_sin(tool_alpha));
            // E = Tx(a) Rx(α): c_J = (a, 0, 0) + Rx c_B; I_J = Rx I_B Rxᵀ.
            let rx = rot_x(tc, ts);
            let com = Vector3::new(tool_a, 0.0, 0.0) + rx * link.com;
            let inertia = rx * link.inertia * rx.transpose();
            let m = link.mass;
            // About the origin: I_o = I_c + m (|c|² 1 - c cᵀ).
            let shift = Matrix3::identity() * com.dot(&com) - com * com.transpose();
            Joint {
                kind: link.joint,
                a,
                cos_alpha: exact_cos(alpha),
                sin_alpha: exact_sin(alpha),
                parallel: exact_cos(alpha) == 1.0,
                theta: link.theta,
                d: link.d,
                offset: link.offset,
                tool_a,
                tool_cos_alpha: tc,
                tool_sin_alpha: ts,
                mass: m,
                first_moment: com * m,
                inertia_origin: inertia + shift * m,
            }
        })
        .collect()
}

/// Moves, for every revolute joint `j` from the tip down, the part of link `j` that a rotation
/// about joint `j`'s axis leaves unchanged onto link `j - 1`: the mass `M_j` (at the joint
/// frame's origin), the first moment `MZ_j` along the axis and the inertia `YY_j diag(1, 1, 0)`
/// (after which `XX_j` becomes `XX_j - YY_j` and `YY_j` zero). That part moves with link `j - 1`
/// whatever `q_j` is, so carrying it there changes no energy and no torque; for joint 1 it moves
/// with the base and drops out. These are the regrouped (base) inertial parameters of Khalil
/// and Gautier, and they make many products in the dynamics vanish.
///
/// The potential energy is not invariant under dropping the base's share (it shifts `U` by a
/// constant), so it keeps the original parameters; the kinetic energy is (that share turns
/// about the fixed axis it is symmetric about, with no energy), and has a regrouped
/// derivation beside its own.
pub(super) fn regroup(joints: &[Joint]) -> Vec<Joint> {
    let mut js = joints.to_vec();
    for j in (0..js.len()).rev() {
        if js[j].kind != JointKind::Revolute {
            continue;
        }
        let m = js[j].mass;
        let mz = js[j].first_moment[2];
        let yy = js[j].inertia_origin[(1, 1)];
        js[j].mass = 0.0;
        js[j].first_moment[2] = 0.0;
        js[j].inertia_origin[(0, 0)] -= yy;
        js[j].inertia_origin[(1, 1)] = 0.0;
        if j == 0 {
            continue;
        }
        // The part in joint frame j-1: rotation Rx(α') (it is symmetric about z_j, so θ_j does
        // not matter) and origin p = (a', -sin α' d_j, cos α' d_j).
        let (ca, sa, d) = (js[j].cos_alpha, js[j].sin_alpha, js[j].d);
        let r = rot_x(ca, sa);
        let p = Vector3::new(js[j].a, -sa * d, ca * d);
        let h = Vector3::new(0.0, -sa * mz, ca * mz);
        let rotated = r * Matrix3::from_diagonal(&Vector3::new(yy, yy, 0.0)) * r.transpose();
        let ph = p.dot(&h);
        let pp = p.dot(&p);
        let parent = &mut js[j - 1];
        parent.mass += m;
        parent.first_moment += h + p * m;
        // I_O = Ī - (h pᵀ + p hᵀ) + 2 (p·h) 1 - m (p pᵀ - |p|² 1)
        parent.inertia_origin +=
            rotated - (h * p.transpose() + p * h.transpose()) - (p * m) * p.transpose()
                + Matrix3::identity() * (2.0 * ph + m * pp);
    }
    js
}

/// The names of one joint frame's ten inertial parameters, in the order SYMORO and Khalil's
/// book list them: the inertia about the frame's origin, the first moment `m c`, the mass.
pub const INERTIAL_NAMES: [&str; 10] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"];

/// `joint` with the ten inertial parameters `link` of its link, given about the link frame's origin
/// in link-frame axes (the layout of `dh_model::parameters`), moved into the joint frame: the link
/// frame is `E = Tx(a) Rx(α)` from it, so `h_J = R h + m t` and
/// `I_J = R I Rᵀ − (h' tᵀ + t h'ᵀ) + 2 (t·h') 1 − m (t tᵀ − |t|² 1)` with `h' = R h`,
/// `t = (a, 0, 0)`. Linear in the parameters, as the regressor's columns need.
pub(super) fn with_link_parameters(joint: &Joint, link: &[f64; 10]) -> Joint {
    let rx = rot_x(joint.tool_cos_alpha, joint.tool_sin_alpha);
    let p = link;
    let io = Matrix3::new(p[0], p[1], p[2], p[1], p[3], p[4], p[2], p[4], p[5]);
    let h = rx * Vector3::new(p[6], p[7], p[8]);
    let m = p[9];
    let t = Vector3::new(joint.tool_a, 0.0, 0.0);
    let inertia = rx * io * rx.transpose()
        - (h * t.transpose() + t * h.transpose())
        - (t * m) * t.transpose()
        + Matrix3::identity() * (2.0 * t.dot(&h) + m * t.dot(&t));
    Joint {
        inertia_origin: inertia,
        first_moment: h + t * m,
        mass: m,
        ..joint.clone()
    }
}

/// One joint's ten inertial parameters in the order of [`INERTIAL_NAMES`].
fn inertial(joint: &Joint) -> [f64; 10] {
    let (i, h) = (&joint.inertia_origin, &joint.first_moment);
    [
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 2)],
        h[0],
        h[1],
        h[2],
        joint.mass,
    ]
}

/// `joint` with the ten inertial parameters `p` (in the order of [`INERTIAL_NAMES`]).
fn with_inertial(joint: &Joint, p: [f64; 10]) -> Joint {
    Joint {
        inertia_origin: Matrix3::new(p[0], p[1], p[2], p[1], p[3], p[4], p[2], p[4], p[5]),
        first_moment: Vector3::new(p[6], p[7], p[8]),
        mass: p[9],
        ..joint.clone()
    }
}

/// The largest regrouping coefficient that is only rounding: each coefficient is `±1`, a
/// sine or cosine of a twist, or one or two of the chain's lengths times those, so one that
/// cancels to zero leaves a few ulps of `max(1, L)²`, with `L` the longest length: the
/// Panda's `XXR3` kept 1.3e-17 of `M5`, `(a₅² + d₅²) − d₅² − a₄²` with `|a₄| = |a₅|`. A
/// coefficient that small and not zero would need two lengths to differ by about 1e-14 m;
/// it is taken to be the zero it rounds from.
fn rounding_residue(joints: &[Joint]) -> f64 {
    let longest = joints
        .iter()
        .flat_map(|j| [j.a, j.d, j.tool_a])
        .fold(1.0f64, |l, x| l.max(x.abs()));
    64.0 * f64::EPSILON * longest * longest
}

/// The inertial parameters of every joint frame (joint `i`'s frame `J_i`, about its origin),
/// as the spec gives them and as the dynamics use them after regrouping, with each regrouped
/// parameter's expression in the given ones.
#[derive(Debug, Clone, PartialEq)]
pub struct InertialParameters {
    /// Per joint, the ten parameters in the order of [`INERTIAL_NAMES`].
    pub original: Vec<[f64; 10]>,
    /// Per joint, the ten regrouped parameters.
    pub regrouped: Vec<[f64; 10]>,
    /// Per joint and parameter, the regrouped parameter as `Σ coefficient · original[joint][k]`:
    /// `(joint, k, coefficient)`, zero coefficients left out, and those that are only
    /// rounding (`rounding_residue`).
    pub regrouping: Vec<[Vec<(usize, usize, f64)>; 10]>,
}

impl InertialParameters {
    /// The parameters of a validated robot.
    pub fn new(spec: &dh_model::ValidSpec) -> Self {
        let joints = joints(spec);
        let original: Vec<[f64; 10]> = joints.iter().map(inertial).collect();
        let regrouped = regroup(&joints).iter().map(inertial).collect();
        // Regrouping is linear in the inertial parameters (its coefficients are the DH
        // constants), so its coefficients are its results for unit parameters.
        let zero: Vec<Joint> = joints.iter().map(|j| with_inertial(j, [0.0; 10])).collect();
        let mut regrouping: Vec<[Vec<(usize, usize, f64)>; 10]> =
            (0..joints.len()).map(|_| Default::default()).collect();
        let residue = rounding_residue(&joints);
        for j in 0..joints.len() {
            for k in 0..10 {
                let mut unit = zero.clone();
                let mut p = [0.0; 10];
                p[k] = 1.0;
                unit[j] = with_inertial(&zero[j], p);
                for (row, joint) in regroup(&unit).iter().enumerate() {
                    for (q, c) in inertial(joint).into_iter().enumerate() {
                        if c.abs() > residue {
                            regrouping[row][q].push((j, k, c));
                        }
                    }
                }
            }
        }
        InertialParameters {
            original,
            regrouped,
            regrouping,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The Panda's `XXR3` is `XX3 − YY3 + YY4 − a₄² M4` (Khalil's rules by hand: joint 5's
    /// mass reaches `YY4` as `a₅² + d₅² − d₅²` and `YY3` as `a₄²`, which cancel for
    /// `|a₄| = |a₅|`), with no share of `M5`, `M6` or `M7`: the rounding left by that
    /// cancellation is not listed as a term of it.
    #[test]
    fn a_coefficient_that_cancels_is_not_listed() {
        let file = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../generated/robots/panda.toml"
        );
        let spec = RobotSpec::from_toml_file(file)
            .unwrap()
            .validated()
            .unwrap();
        let p = InertialParameters::new(&spec);
        let mut xxr3 = p.regrouping[2][0].clone();
        xxr3.sort_by_key(|&(j, k, _)| (j, k));
        assert_eq!(
            xxr3,
            [
                (2, 0, 1.0),
                (2, 3, -1.0),
                (3, 3, 1.0),
                (3, 9, -0.0825 * 0.0825)
            ],
            "XXR3 = XX3 − YY3 + YY4 − a₄² M4"
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The link-frame parameters of `dh_model::parameters`, moved into the joint frames,
        /// are the joint frames' parameters `joints` computes from the centre of mass and the
        /// tensor about it: two routes to one thing.
        #[test]
        fn link_parameters_move_into_the_joint_frames(spec in dh_model::arbitrary::robot_spec(1..=7)) {
            let joints = joints(&spec);
            for (joint, link) in joints.iter().zip(&spec.links) {
                let p: [f64; 10] = link.parameters()[..10].try_into().unwrap();
                let moved = inertial(&with_link_parameters(joint, &p));
                for (a, b) in moved.iter().zip(inertial(joint)) {
                    prop_assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{moved:?} vs {:?}", inertial(joint));
                }
            }
        }

        /// Each regrouped parameter is its expression in the given ones (the coefficients are
        /// read off unit parameters, so this checks that regrouping is linear), and Khalil's
        /// rules hold: a revolute joint keeps `XX - YY` and loses `YY`, `MZ` and `M`.
        #[test]
        fn regrouped_parameters_are_their_expressions(spec in dh_model::arbitrary::robot_spec(1..=7)) {
            let spec = spec.validated().unwrap();
            let p = InertialParameters::new(&spec);
            for (j, link) in spec.links.iter().enumerate() {
                for k in 0..10 {
                    let sum: f64 = p.regrouping[j][k].iter().map(|&(i, q, c)| c * p.original[i][q]).sum();
                    let scale = p.original.iter().flatten().fold(1e-9_f64, |a, b| a.max(b.abs()));
                    prop_assert!((sum - p.regrouped[j][k]).abs() <= 1e-12 * scale * 100.0,
                        "joint {j} parameter {k}: {sum} vs {}", p.regrouped[j][k]);
                }
                if link.joint == JointKind::Revolute {
                    // YY, MZ and M (indices 3, 8, 9) are carried away entirely.
                    for k in [3, 8, 9] {
                        prop_assert!(p.regrouping[j][k].iter().all(|&(i, _, _)| i > j));
                    }
                    prop_assert!(p.regrouping[j][0].contains(&(j, 0, 1.0)));
                    prop_assert!(p.regrouping[j][0].contains(&(j, 3, -1.0)));
                }
            }
        }
    }
}
