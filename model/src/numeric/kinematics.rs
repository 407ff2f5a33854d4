//! Forward kinematics by chained homogeneous transforms (both DH conventions).

use nalgebra::{Matrix4, Vector3};

use crate::spec::{Convention, JointKind, LinkSpec, RobotSpec};

/// Rotation about x by `t` as a homogeneous transform.
fn rot_x(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, //
        0.0, c, -s, 0.0, //
        0.0, s, c, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    )
}

/// Rotation about z by `t` as a homogeneous transform.
fn rot_z(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, //
        s, c, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    )
}

fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    Matrix4::new_translation(&Vector3::new(x, y, z))
}

/// The DH joint angle and offset of a link at joint value `q`.
pub fn theta_d(link: &LinkSpec, q: f64) -> (f64, f64) {
    match link.joint {
        JointKind::Revolute => (q + link.offset, link.d),
        JointKind::Prismatic => (link.theta, q + link.offset),
    }
}

/// The transform from frame `i-1` to frame `i`:
/// standard `Rz(theta) Tz(d) Tx(a) Rx(alpha)`, modified `Rx(alpha) Tx(a) Rz(theta) Tz(d)`.
pub fn link_transform(convention: Convention, link: &LinkSpec, q: f64) -> Matrix4<f64> {
    let (theta, d) = theta_d(link, q);
    match convention {
        Convention::Standard => {
            rot_z(theta) * trans(0.0, 0.0, d) * trans(link.a, 0.0, 0.0) * rot_x(link.alpha)
        }
        Convention::Modified => {
            rot_x(link.alpha) * trans(link.a, 0.0, 0.0) * rot_z(theta) * trans(0.0, 0.0, d)
        }
    }
}

/// The pose of every link frame in the world frame: element `i` is `T_base T_0^{i+1}`.
pub fn link_frames(spec: &RobotSpec, q: &[f64]) -> Vec<Matrix4<f64>> {
    let mut pose = spec.base.transform();
    spec.links
        .iter()
        .zip(q)
        .map(|(link, &qi)| {
            pose *= link_transform(spec.convention, link, qi);
            pose
        })
        .collect()
}

/// The tool's pose in the world frame, from the link frames of [`link_frames`].
pub fn tool_pose(spec: &RobotSpec, frames: &[Matrix4<f64>]) -> Matrix4<f64> {
    frames.last().expect("a validated spec has links") * spec.tool.transform()
}

/// A joint's axis in the world frame: its unit direction and a point on it.
#[derive(Debug, Clone, Copy)]
pub struct JointAxis {
    /// Unit direction.
    pub z: Vector3<f64>,
    /// A point on the axis.
    pub point: Vector3<f64>,
}

/// The axis of every joint. With the standard convention joint `i` moves about `z_{i-1}`
/// through the origin of frame `i-1` (frame 0 being the base's); with the modified one about
/// `z_i` through the origin of frame `i` (the rotation and translation along z come last in
/// its transform).
pub fn joint_axes(spec: &RobotSpec, frames: &[Matrix4<f64>]) -> Vec<JointAxis> {
    let axis_of = |m: &Matrix4<f64>| JointAxis {
        z: m.fixed_view::<3, 1>(0, 2).into_owned(),
        point: m.fixed_view::<3, 1>(0, 3).into_owned(),
    };
    (0..frames.len())
        .map(|i| match spec.convention {
            Convention::Standard if i == 0 => axis_of(&spec.base.transform()),
            Convention::Standard => axis_of(&frames[i - 1]),
            Convention::Modified => axis_of(&frames[i]),
        })
        .collect()
}

/// The origin of a homogeneous transform.
pub fn origin(m: &Matrix4<f64>) -> Vector3<f64> {
    m.fixed_view::<3, 1>(0, 3).into_owned()
}

/// The rotation block of a homogeneous transform.
pub fn rotation(m: &Matrix4<f64>) -> nalgebra::Matrix3<f64> {
    m.fixed_view::<3, 3>(0, 0).into_owned()
}
