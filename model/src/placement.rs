//! Where the arm is mounted and where its tool point is: a rigid placement by a translation and
//! URDF's fixed-axis roll–pitch–yaw.

use nalgebra::{ComplexField, Matrix3, Matrix4, RealField, Vector3};

/// A rigid placement of one frame in another: the child frame's origin `xyz` (m) and its
/// orientation by URDF's fixed-axis roll, pitch, yaw (rad), `R = Rz(yaw) Ry(pitch) Rx(roll)`.
///
/// As a spec's `base` it places the arm's frame 0 in the world frame; as its `tool` it places
/// the tool point's frame in the last link frame.
///
/// ```
/// use dh_model::Placement;
/// use dh_model::nalgebra::Vector3;
/// let quarter = std::f64::consts::FRAC_PI_2;
/// // A yaw of a quarter turn takes the child's x axis to the parent's y axis.
/// let p = Placement { xyz: Vector3::new(0.0, 0.0, 0.1), rpy: Vector3::new(0.0, 0.0, quarter) };
/// let x = p.rotation() * Vector3::x();
/// assert!((x - Vector3::y()).norm() < 1e-15);
/// assert_eq!(p.transform()[(2, 3)], 0.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The child frame's origin in the parent frame (m).
    pub xyz: Vector3<f64>,
    /// Roll, pitch and yaw about the parent's fixed x, y and z axes, applied in that order (rad).
    pub rpy: Vector3<f64>,
}

impl Placement {
    /// The identity: the child frame is the parent frame.
    pub const IDENTITY: Placement = Placement {
        xyz: Vector3::new(0.0, 0.0, 0.0),
        rpy: Vector3::new(0.0, 0.0, 0.0),
    };

    /// Whether the placement is exactly the identity, so that it changes nothing.
    pub fn is_identity(&self) -> bool {
        *self == Placement::IDENTITY
    }

    /// Whether the orientation is exactly the identity (the placement at most translates).
    pub fn is_translation(&self) -> bool {
        self.rpy == Vector3::zeros()
    }

    /// `Rz(yaw) Ry(pitch) Rx(roll)`: the child frame's axes as columns in the parent frame.
    pub fn rotation(&self) -> Matrix3<f64> {
        let [r, p, y] = [self.rpy.x, self.rpy.y, self.rpy.z];
        // Exact zeros stay exact (sin 0 = 0, cos 0 = 1), so an unrotated placement gives the
        // identity matrix itself.
        let (sr, cr) = (ComplexField::sin(r), ComplexField::cos(r));
        let (sp, cp) = (ComplexField::sin(p), ComplexField::cos(p));
        let (sy, cy) = (ComplexField::sin(y), ComplexField::cos(y));
        Matrix3::new(
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            -sp,
            cp * sr,
            cp * cr,
        )
    }

    /// The homogeneous transform from the child frame to the parent frame.
    pub fn transform(&self) -> Matrix4<f64> {
        let mut t = Matrix4::identity();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation());
        t.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.xyz);
        t
    }

    /// The roll, pitch and yaw of a rotation matrix, `R = Rz(yaw) Ry(pitch) Rx(roll)`, with
    /// pitch in `[-π/2, π/2]`; at pitch `±π/2` (gimbal lock) roll takes the whole turn about
    /// x and yaw is 0.
    pub fn rpy_of(r: &Matrix3<f64>) -> Vector3<f64> {
        let pitch = ComplexField::asin((-r[(2, 0)]).clamp(-1.0, 1.0));
        if ComplexField::abs(r[(2, 0)]) < 1.0 - 1e-12 {
            let roll = RealField::atan2(r[(2, 1)], r[(2, 2)]);
            let yaw = RealField::atan2(r[(1, 0)], r[(0, 0)]);
            Vector3::new(roll, pitch, yaw)
        } else {
            // cos(pitch) = 0: only roll ∓ yaw is defined; take yaw = 0.
            let roll = RealField::atan2(-r[(1, 2)], r[(1, 1)]);
            let pitch = if r[(2, 0)] < 0.0 {
                core::f64::consts::FRAC_PI_2
            } else {
                -core::f64::consts::FRAC_PI_2
            };
            Vector3::new(roll, pitch, 0.0)
        }
    }

    /// The placement of a homogeneous transform (its rotation part must be orthonormal).
    pub fn from_transform(t: &Matrix4<f64>) -> Placement {
        let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
        Placement {
            xyz: t.fixed_view::<3, 1>(0, 3).into_owned(),
            rpy: Placement::rpy_of(&r),
        }
    }
}

impl Default for Placement {
    /// The identity.
    fn default() -> Self {
        Placement::IDENTITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    /// nalgebra's Euler angles apply roll, then pitch, then yaw about fixed axes: URDF's
    /// convention, by a second route.
    #[test]
    fn the_rotation_is_nalgebras_roll_pitch_yaw() {
        for rpy in [
            [0.3, -0.7, 2.1],
            [-2.9, 1.2, -0.4],
            [0.0, core::f64::consts::FRAC_PI_2, 0.5],
        ] {
            let p = Placement {
                xyz: Vector3::zeros(),
                rpy: rpy.into(),
            };
            let by_nalgebra = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
            assert!(
                (p.rotation() - by_nalgebra.matrix()).norm() < 1e-15,
                "{rpy:?}"
            );
        }
    }

    /// A roll turns y into z; a pitch turns z into x; composed, roll acts first.
    #[test]
    fn fixed_axes_act_roll_first() {
        let q = core::f64::consts::FRAC_PI_2;
        let roll = Placement {
            xyz: Vector3::zeros(),
            rpy: Vector3::new(q, 0.0, 0.0),
        };
        assert!((roll.rotation() * Vector3::y() - Vector3::z()).norm() < 1e-15);
        let both = Placement {
            xyz: Vector3::zeros(),
            rpy: Vector3::new(q, q, 0.0),
        };
        // y --roll--> z --pitch--> x.
        assert!((both.rotation() * Vector3::y() - Vector3::x()).norm() < 1e-15);
    }

    #[test]
    fn angles_come_back_from_the_matrix() {
        for rpy in [
            [0.3, -0.7, 2.1],
            [-2.9, 1.2, -0.4],
            [0.0, 0.0, -core::f64::consts::FRAC_PI_4],
            [1.0, core::f64::consts::FRAC_PI_2, 0.0],
            [-0.5, -core::f64::consts::FRAC_PI_2, 0.0],
        ] {
            let p = Placement {
                xyz: Vector3::new(1.0, -2.0, 3.0),
                rpy: rpy.into(),
            };
            let back = Placement::from_transform(&p.transform());
            assert!((back.rotation() - p.rotation()).norm() < 1e-14, "{rpy:?}");
            assert!((back.rpy - p.rpy).norm() < 1e-12, "{rpy:?}: {:?}", back.rpy);
            assert_eq!(back.xyz, p.xyz);
        }
    }

    #[test]
    fn the_identity_is_exact() {
        assert_eq!(Placement::IDENTITY.rotation(), Matrix3::identity());
        assert!(Placement::default().is_identity());
    }
}
