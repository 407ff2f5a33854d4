//! The trait `#[derive(DhRobot)]` implements: straight-line kinematics and dynamics of one robot,
//! generic over the scalar.

use nalgebra::{Matrix4, RealField, SMatrix, SVector};

use crate::spec::RobotSpec;

/// Where forward dynamics exists: every pivot `D_j` of the `L D Lᵀ` factorisation of `M` exceeds
/// this fraction of `M_jj` (a positive definite `M` has `0 < D_j ≤ M_jj`). Below it `M` is
/// singular, or so nearly that `M⁻¹` would multiply rounding errors by more than 10¹², and
/// [`Robot::forward_dynamics`] returns `None`. The generated code and
/// `NumericModel::forward_dynamics` apply the same rule, so they agree on which states have a
/// result.
pub const PIVOT_TOLERANCE: f64 = 1e-12;

/// A serial robot with `N` joints, its kinematics and dynamics in closed form.
///
/// Sign conventions: `tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd)`; `M` includes the joints'
/// armatures (reflected rotor inertia); `G` is the torque that holds the arm still; `C` is the
/// Christoffel matrix, so `Ṁ - 2C` is skew-symmetric; `F` is the joints' viscous and Coulomb
/// friction, zero when the description has none.
pub trait Robot<const N: usize> {
    /// The robot's name, as given in its description.
    const NAME: &'static str;

    /// The validated description, SI units.
    fn spec(&self) -> RobotSpec;

    /// The tool's pose in the world frame: `base · (the chain) · tool`, the last link frame's
    /// pose when the description has neither.
    fn forward_kinematics<T: RealField + Copy>(&self, q: &SVector<T, N>) -> Matrix4<T>;

    /// The pose of every link frame in the world frame, base to tip (the tool not included).
    fn link_frames<T: RealField + Copy>(&self, q: &SVector<T, N>) -> [Matrix4<T>; N];

    /// The geometric Jacobian of the tool point, rows `[v; w]`, world frame.
    fn jacobian<T: RealField + Copy>(&self, q: &SVector<T, N>) -> SMatrix<T, 6, N>;

    /// The pose and the Jacobian together, sharing their trigonometry and subexpressions:
    /// cheaper than calling [`Robot::forward_kinematics`] and [`Robot::jacobian`] apart.
    fn forward_kinematics_and_jacobian<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
    ) -> (Matrix4<T>, SMatrix<T, 6, N>);

    /// The joint-space inertia matrix `M(q)`, the armatures on its diagonal.
    fn mass_matrix<T: RealField + Copy>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N>;

    /// The Christoffel Coriolis/centrifugal matrix `C(q, qd)`.
    fn coriolis_matrix<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> SMatrix<T, N, N>;

    /// The gravity torques `G(q)`.
    fn gravity_torques<T: RealField + Copy>(&self, q: &SVector<T, N>) -> SVector<T, N>;

    /// `tau = M qdd + C qd + G + F(qd)`.
    fn inverse_dynamics<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> SVector<T, N>;

    /// `qdd = M⁻¹ (tau - C qd - G - F(qd))`; `None` where `M` is singular or nearly so (see
    /// [`PIVOT_TOLERANCE`]).
    fn forward_dynamics<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> Option<SVector<T, N>>;

    /// `T = qdᵀ M qd / 2`: the links' and the rotors' kinetic energy.
    fn kinetic_energy<T: RealField + Copy>(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> T;

    /// `U = -Σ m g · c`, the centres of mass `c` in the world frame.
    fn potential_energy<T: RealField + Copy>(&self, q: &SVector<T, N>) -> T;

    /// `J̇(q, q̇) q̇`, rows `[v; w]`, world frame: the tool point's acceleration when
    /// `q̈ = 0`, the drift term of operational-space control (`ẍ = J q̈ + J̇ q̇`).
    fn jacobian_drift<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> SVector<T, 6>;

    /// `F(qd)`: each joint's friction torque, `viscous qd` plus the Coulomb torque of `qd`'s
    /// sign (none at `qd = 0`), what [`Robot::inverse_dynamics`] adds to the rigid body's;
    /// zero when the description has no friction.
    fn friction_torques<T: RealField + Copy>(&self, qd: &SVector<T, N>) -> SVector<T, N>;

    /// `(∂τ/∂q, ∂τ/∂q̇)` of [`Robot::inverse_dynamics`] at `(q, qd, qdd)`; `∂τ/∂q̈` is `M`.
    /// Viscous friction's derivative is its coefficient; Coulomb friction's is zero (it is
    /// constant on each side of `q̇ = 0`, where it jumps).
    fn inverse_dynamics_derivatives<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> (SMatrix<T, N, N>, SMatrix<T, N, N>);

    /// `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)` of [`Robot::forward_dynamics`] at `(q, qd, tau)` (`∂q̈/∂τ` is
    /// `M⁻¹`), from `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = FD(q, qd, tau)`; `None` where forward
    /// dynamics is. Friction as in [`Robot::inverse_dynamics_derivatives`].
    #[allow(clippy::type_complexity)]
    fn forward_dynamics_derivatives<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> Option<(SMatrix<T, N, N>, SMatrix<T, N, N>, SMatrix<T, N, N>)>;
}
