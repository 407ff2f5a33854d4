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
/// The energies are not invariant under dropping the base's share (it shifts `U` by a
/// constant), so they keep the original parameters.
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
