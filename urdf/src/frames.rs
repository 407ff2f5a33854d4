//! Denavit–Hartenberg frames for a chain of joint axes, and the table they give.
//!
//! Joint frame `J_i` has its z axis along joint `i`'s axis, in the URDF axis's own direction
//! (so a positive joint value turns or slides the same way), and its x axis along the common
//! normal from axis `i` to axis `i + 1`, its origin where that normal meets axis `i`. Where the
//! common normal is not unique, one is chosen, always the same way:
//!
//! - *intersecting* axes: the origin at the intersection, x along `z_i × z_{i+1}`;
//! - *parallel* axes: the normal through the point where the previous normal meets axis `i`
//!   (so `d_i = 0`), or through the URDF joint's origin for the first joint;
//! - *coincident* axes: the same origin, x the previous joint frame's x (or, for the first
//!   joint, the root frame's x axis, else its y axis, made perpendicular to the axis);
//! - the *last* joint: its origin where the previous normal meets its axis, x the previous x.
//!
//! The frames are built at the URDF's zero configuration, so each row's `offset` is the angle
//! (or, for a prismatic joint, the distance) the table has at zero: the URDF's joint variables
//! pass unchanged into the spec.

use dh_model::nalgebra::{Matrix3, Matrix4, Vector3};
use dh_model::numeric::kinematics::link_transform;
use dh_model::{Convention, LinkSpec};

/// Two directions closer to parallel than this (the sine of their angle) are parallel.
const PARALLEL: f64 = 1e-9;
/// Two lines closer than this (m) intersect.
const INTERSECTING: f64 = 1e-9;

/// A joint axis: a unit direction and a point on it, in the root frame at zero configuration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axis {
    pub(crate) point: Vector3<f64>,
    pub(crate) direction: Vector3<f64>,
}

/// How two consecutive axes lie, for the comment on each row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Relation {
    Skew,
    Intersecting,
    Parallel,
    Coincident,
    Last,
}

impl Relation {
    pub(crate) fn describe(self) -> &'static str {
        match self {
            Relation::Skew => "is skew to the next axis: x along their common normal",
            Relation::Intersecting => "meets the next axis: x along z × z_next",
            Relation::Parallel => "is parallel to the next axis: the normal chosen with d = 0",
            Relation::Coincident => "is the next axis too: x kept from the previous joint",
            Relation::Last => "is the last: x kept from the previous joint",
        }
    }
}

/// The joint frames `J_1..J_n` (root frame, zero configuration) of a chain of axes, with how
/// each axis lies to the next.
pub(crate) fn joint_frames(axes: &[Axis]) -> Vec<(Matrix4<f64>, Relation)> {
    let n = axes.len();
    let mut frames = Vec::with_capacity(n);
    // The point on axis i that the previous normal reaches, and the previous x.
    let mut reached = axes[0].point;
    let mut previous_x: Option<Vector3<f64>> = None;
    for i in 0..n {
        let z = axes[i].direction;
        let (origin, x, relation) = if i + 1 == n {
            (reached, perpendicular(z, previous_x), Relation::Last)
        } else {
            let next = axes[i + 1];
            let cross = z.cross(&next.direction);
            if cross.norm() > PARALLEL {
                // Closest points of the two lines: p + s z and p' + t z'.
                let w = axes[i].point - next.point;
                let (b, d, e) = (z.dot(&next.direction), z.dot(&w), next.direction.dot(&w));
                let denominator = 1.0 - b * b;
                let s = (b * e - d) / denominator;
                let t = (e - b * d) / denominator;
                let on_this = axes[i].point + z * s;
                let on_next = next.point + next.direction * t;
                let gap = on_next - on_this;
                if gap.norm() > INTERSECTING {
                    (on_this, gap.normalize(), Relation::Skew)
                } else {
                    (on_this, cross.normalize(), Relation::Intersecting)
                }
            } else {
                let across = next.point - reached;
                let normal = across - z * z.dot(&across);
                if normal.norm() > INTERSECTING {
                    (reached, normal.normalize(), Relation::Parallel)
                } else {
                    (reached, perpendicular(z, previous_x), Relation::Coincident)
                }
            }
        };
        let y = z.cross(&x);
        let mut frame = Matrix4::identity();
        frame
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&Matrix3::from_columns(&[x, y, z]));
        frame.fixed_view_mut::<3, 1>(0, 3).copy_from(&origin);
        frames.push((frame, relation));
        if i + 1 < n {
            // Where this frame's x line meets the next axis: along x by the normal's length.
            let next = axes[i + 1];
            let along = x.dot(&(next.point - origin));
            let candidate = origin + x * along;
            // On the next axis by construction (up to rounding); project to be exact.
            reached = next.point + next.direction * next.direction.dot(&(candidate - next.point));
        }
        previous_x = Some(x);
    }
    frames
}

/// A unit vector perpendicular to `z`: `preferred` made perpendicular, else the root's x or y.
fn perpendicular(z: Vector3<f64>, preferred: Option<Vector3<f64>>) -> Vector3<f64> {
    let candidates = preferred.into_iter().chain([Vector3::x(), Vector3::y()]);
    for c in candidates {
        let p = c - z * z.dot(&c);
        if p.norm() > 1e-6 {
            return p.normalize();
        }
    }
    unreachable!("x and y cannot both be parallel to a unit z")
}

/// `(a, α, θ, d)` with `T = Rx(α) Tx(a) Rz(θ) Tz(d)`, and the largest entry of what is left
/// of `T` after those four (zero when `T` has that form, as consecutive joint frames do).
pub(crate) fn modified_row(t: &Matrix4<f64>) -> ([f64; 4], f64) {
    let r = t.fixed_view::<3, 3>(0, 0);
    let p = t.fixed_view::<3, 1>(0, 3);
    let alpha = (-r[(1, 2)]).atan2(r[(2, 2)]);
    let theta = (-r[(0, 1)]).atan2(r[(0, 0)]);
    let a = p[0];
    let d = p[2] * alpha.cos() - p[1] * alpha.sin();
    // The modified link transform `Rx(α) Tx(a) Rz(θ) Tz(d)` of a revolute row at `q = θ`.
    let row = LinkSpec {
        a,
        alpha,
        d,
        ..LinkSpec::default()
    };
    let rebuilt = link_transform(Convention::Modified, &row, theta);
    ([a, alpha, theta, d], (rebuilt - t).abs().max())
}

/// `Tx(a) Rx(α)`: a standard row's constant tail, the standard link transform with `θ = d = 0`.
pub(crate) fn standard_tail(a: f64, alpha: f64) -> Matrix4<f64> {
    let row = LinkSpec {
        a,
        alpha,
        ..LinkSpec::default()
    };
    link_transform(Convention::Standard, &row, 0.0)
}

/// The inverse of a rigid transform.
pub(crate) fn inverse(t: &Matrix4<f64>) -> Matrix4<f64> {
    let r = t.fixed_view::<3, 3>(0, 0).transpose();
    let p = -(r * t.fixed_view::<3, 1>(0, 3));
    let mut out = Matrix4::identity();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    out.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(p: [f64; 3], d: [f64; 3]) -> Axis {
        Axis {
            point: p.into(),
            direction: Vector3::from(d).normalize(),
        }
    }

    /// Consecutive frames always have the modified form, whatever the axes' relation.
    #[test]
    fn consecutive_frames_are_one_row_apart() {
        let chains = [
            // Skew, intersecting, parallel, coincident, and parallel again.
            vec![
                axis([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
                axis([0.3, 0.1, 0.5], [0.0, 1.0, 0.2]),
                axis([0.3, 0.4, 0.56], [1.0, 0.0, 0.0]),
                axis([0.3, 0.9, 0.2], [1.0, 0.0, 0.0]),
                axis([-1.0, 0.9, 0.2], [-1.0, 0.0, 0.0]),
                axis([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            ],
        ];
        for axes in chains {
            let frames = joint_frames(&axes);
            for (k, ((f, _), a)) in frames.iter().zip(&axes).enumerate() {
                let z = f.fixed_view::<3, 1>(0, 2).into_owned();
                assert!((z - a.direction).norm() < 1e-12, "axis {k}");
                let o = f.fixed_view::<3, 1>(0, 3).into_owned();
                let off = (o - a.point) - a.direction * a.direction.dot(&(o - a.point));
                assert!(off.norm() < 1e-12, "origin {k} off its axis by {off}");
            }
            for w in frames.windows(2) {
                let (_, residual) = modified_row(&(inverse(&w[0].0) * w[1].0));
                assert!(residual < 1e-12, "residual {residual}");
            }
            let relations: Vec<Relation> = frames.iter().map(|(_, r)| *r).collect();
            assert_eq!(
                relations,
                [
                    Relation::Skew,
                    Relation::Intersecting,
                    Relation::Parallel,
                    Relation::Coincident,
                    Relation::Skew,
                    Relation::Last
                ]
            );
        }
    }
}
