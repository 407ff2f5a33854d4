//! Geometric Jacobians by cross products: `z_j × (p - p_j)` for revolute joints, `z_j` for
//! prismatic ones.

use nalgebra::{DMatrix, Matrix4, Vector3};

use super::kinematics::{JointAxis, joint_axes, link_frames, origin, tool_pose};
use crate::spec::{JointKind, RobotSpec};

/// The 6 × n Jacobian, rows `[v; w]` in the world frame, of a point `point` rigidly attached to
/// link `link` (0-based): joints after `link` do not move it.
pub fn point_jacobian(
    spec: &RobotSpec,
    axes: &[JointAxis],
    link: usize,
    point: &Vector3<f64>,
) -> DMatrix<f64> {
    let n = spec.dof();
    let mut j = DMatrix::zeros(6, n);
    for (col, (l, axis)) in spec.links.iter().zip(axes).enumerate().take(link + 1) {
        match l.joint {
            JointKind::Revolute => {
                let v = axis.z.cross(&(point - axis.point));
                j.fixed_view_mut::<3, 1>(0, col).copy_from(&v);
                j.fixed_view_mut::<3, 1>(3, col).copy_from(&axis.z);
            }
            JointKind::Prismatic => {
                j.fixed_view_mut::<3, 1>(0, col).copy_from(&axis.z);
            }
        }
    }
    j
}

/// The frames and joint axes at `q`, computed once for the Jacobians that need both.
pub fn frames_and_axes(spec: &RobotSpec, q: &[f64]) -> (Vec<Matrix4<f64>>, Vec<JointAxis>) {
    let frames = link_frames(spec, q);
    let axes = joint_axes(spec, &frames);
    (frames, axes)
}

/// The geometric Jacobian of the tool point, 6 × n, rows `[v; w]`, world frame.
pub fn jacobian(spec: &RobotSpec, q: &[f64]) -> DMatrix<f64> {
    let (frames, axes) = frames_and_axes(spec, q);
    let last = spec.dof() - 1;
    point_jacobian(spec, &axes, last, &origin(&tool_pose(spec, &frames)))
}
