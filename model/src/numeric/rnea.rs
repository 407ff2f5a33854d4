//! Recursive Newton–Euler inverse dynamics, written in the world frame.
//!
//! Forward pass: the angular velocity and acceleration of each link and the linear acceleration
//! of its frame origin, starting from a base that accelerates at `-gravity` (so gravity loads
//! come out of the same pass). Backward pass: each subtree's net force and its moment about the
//! world origin; a joint's torque is that moment's component along the joint axis, taken about a
//! point on the axis (revolute), or the force's component along it (prismatic).

use nalgebra::{DVector, Vector3};

use super::kinematics::{joint_axes, link_frames, origin, rotation};
use crate::spec::{JointKind, RobotSpec};

/// `tau = M(q) qdd + C(q, qd) qd + G(q)`, with `gravity` the gravitational acceleration used
/// for `G` (pass zero to leave gravity out).
pub fn rnea(
    spec: &RobotSpec,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: &Vector3<f64>,
) -> DVector<f64> {
    let n = spec.dof();
    let frames = link_frames(spec, q);
    let axes = joint_axes(spec, &frames);

    // Net force on each link and its moment about the world origin.
    let mut force = vec![Vector3::zeros(); n];
    let mut moment = vec![Vector3::zeros(); n];

    let (mut w, mut dw) = (Vector3::zeros(), Vector3::zeros());
    let mut a: Vector3<f64> = -gravity;
    // Frame 0's origin: the base's, fixed in the world.
    let mut o_prev = spec.base.xyz;
    for i in 0..n {
        let link = &spec.links[i];
        let (z, p) = (axes[i].z, axes[i].point);
        let o = origin(&frames[i]);
        let (w_next, dw_next, a_next);
        match link.joint {
            JointKind::Revolute => {
                w_next = w + z * qd[i];
                dw_next = dw + z * qdd[i] + w.cross(&(z * qd[i]));
                // The axis point moves with the parent link and with this one alike.
                let r_parent = p - o_prev;
                let a_axis = a + dw.cross(&r_parent) + w.cross(&w.cross(&r_parent));
                let r = o - p;
                a_next = a_axis + dw_next.cross(&r) + w_next.cross(&w_next.cross(&r));
            }
            JointKind::Prismatic => {
                w_next = w;
                dw_next = dw;
                let r = o - o_prev;
                a_next = a
                    + dw.cross(&r)
                    + w.cross(&w.cross(&r))
                    + 2.0 * w.cross(&(z * qd[i]))
                    + z * qdd[i];
            }
        }
        (w, dw, a, o_prev) = (w_next, dw_next, a_next, o);

        let rot = rotation(&frames[i]);
        let c = o + rot * link.com;
        let rc = c - o;
        let a_com = a + dw.cross(&rc) + w.cross(&w.cross(&rc));
        let inertia = rot * link.inertia * rot.transpose();
        let f = a_com * link.mass;
        let n_com = inertia * dw + w.cross(&(inertia * w));
        force[i] = f;
        moment[i] = n_com + c.cross(&f);
    }

    let mut tau = DVector::zeros(n);
    let (mut f_sub, mut n_sub) = (Vector3::zeros(), Vector3::zeros());
    for i in (0..n).rev() {
        f_sub += force[i];
        n_sub += moment[i];
        let (z, p) = (axes[i].z, axes[i].point);
        tau[i] = match spec.links[i].joint {
            JointKind::Revolute => z.dot(&(n_sub - p.cross(&f_sub))),
            JointKind::Prismatic => z.dot(&f_sub),
        };
    }
    tau
}
