//! The dynamic parameters: the model linear in them, `τ = Y(q, q̇, q̈) π`.
//!
//! Each joint `j` (1-based in names) has [`PER_JOINT`] parameters, in this order:
//!
//! | name | meaning |
//! | --- | --- |
//! | `XXj XYj XZj YYj YZj ZZj` | link `j`'s inertia tensor about the **origin of link frame `j`** (the frame `com` and `inertia` are given in), link-frame axes: `I_c + m (|c|² 1 − c cᵀ)` |
//! | `MXj MYj MZj` | its first moment `m c`, link frame `j` |
//! | `Mj` | its mass |
//! | `Iaj` | the joint's armature |
//! | `Fvj` | viscous friction: `Fv q̇` |
//! | `Fcj` | Coulomb friction, its symmetric part `(c₊ − c₋) / 2`: `Fc sign(q̇)` |
//! | `Foj` | Coulomb friction, its offset `(c₊ + c₋) / 2`: `Fo sign(q̇)²` (none at rest) |
//!
//! About the frame's origin and with the first moment instead of the centre of mass, the
//! torques are linear in the parameters: that is what identification needs, and why the
//! centre of mass is not one of them.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use nalgebra::{Matrix3, RealField, SMatrix, SVector, Vector3};

use crate::robot::Robot;
use crate::spec::{LinkSpec, RobotSpec};

/// The number of parameters of each joint.
pub const PER_JOINT: usize = 14;

/// The names of one joint's parameters, in order, without the joint's number.
pub const PARAMETER_KINDS: [&str; PER_JOINT] = [
    "XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "Ia", "Fv", "Fc", "Fo",
];

/// The names of every parameter of an `n`-joint robot: `XX1`, `XY1`, …, `Fo{n}`.
pub fn parameter_names(n: usize) -> Vec<String> {
    (1..=n)
        .flat_map(|j| PARAMETER_KINDS.iter().map(move |k| format!("{k}{j}")))
        .collect()
}

impl LinkSpec {
    /// The link's parameters in the order of [`PARAMETER_KINDS`].
    ///
    /// ```
    /// let link = dh_model::LinkSpec {
    ///     mass: 2.0,
    ///     com: [0.5, 0.0, 0.0].into(),
    ///     coulomb: [0.3, -0.1],
    ///     ..Default::default()
    /// };
    /// let p = link.parameters();
    /// assert_eq!(p[6], 1.0); // MX = m c_x
    /// assert_eq!(p[5], 0.5); // ZZ = m c_x² about the origin
    /// assert!((p[12] - 0.2).abs() < 1e-15 && (p[13] - 0.1).abs() < 1e-15); // Fc, Fo
    /// ```
    pub fn parameters(&self) -> [f64; PER_JOINT] {
        let (m, c) = (self.mass, self.com);
        let origin = self.inertia + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * m;
        let h = c * m;
        let [positive, negative] = self.coulomb;
        [
            origin[(0, 0)],
            origin[(0, 1)],
            origin[(0, 2)],
            origin[(1, 1)],
            origin[(1, 2)],
            origin[(2, 2)],
            h[0],
            h[1],
            h[2],
            m,
            self.armature,
            self.viscous,
            0.5 * (positive - negative),
            0.5 * (positive + negative),
        ]
    }
}

impl RobotSpec {
    /// Every joint's [`LinkSpec::parameters`], joint 1 first: `π` of `τ = Y π`.
    pub fn parameters(&self) -> Vec<f64> {
        self.links.iter().flat_map(|l| l.parameters()).collect()
    }
}

/// The model linear in its dynamic parameters, as `#[derive(DhRobot)]` emits it: `P` is
/// `14 N` ([`PER_JOINT`] per joint, in the layout of this module).
///
/// `inverse_dynamics(q, q̇, q̈) = regressor(q, q̇, q̈) · parameters()` to rounding, for any
/// state; a different parameter vector gives the torques of the same arm with those
/// parameters (a payload, identified values).
pub trait Parameters<const N: usize, const P: usize>: Robot<N> {
    /// Every parameter's name, in order: `XX1`, …, `Fo{N}`.
    const PARAMETER_NAMES: [&'static str; P];

    /// The description's values of the parameters.
    fn parameters(&self) -> SVector<f64, P>;

    /// `Y(q, q̇, q̈)`, `N × P`: column `k` is the torque per unit of parameter `k`.
    fn regressor<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> SMatrix<T, N, P>;
}

/// The base parameters: the combinations of the dynamic parameters that the torques
/// determine, as `#[derive(DhRobot)]` finds them at expansion time (the regressor stacked over
/// random states, its columns kept in the layout's order where they add to the rank). Each
/// base parameter is one kept parameter plus the later ones it absorbs: `β = T π`.
///
/// `base_regressor(q, q̇, q̈) · to_base(π) = regressor(q, q̇, q̈) · π` for every parameter
/// vector `π`, so identification estimates `β` (`B` numbers) rather than the `P` that no data
/// can tell apart.
pub trait BaseParameters<const N: usize, const P: usize, const B: usize>: Parameters<N, P> {
    /// Each base parameter's name: the kept parameter's, with `R` before the joint number
    /// where it absorbs others (`ZZR1`, as Khalil writes the regrouped parameters).
    const BASE_PARAMETER_NAMES: [&'static str; B];

    /// The description's base parameters, `to_base(parameters())`.
    fn base_parameters(&self) -> SVector<f64, B>;

    /// `β = T π`: the base parameters of the full parameters `p`.
    fn to_base<T: RealField + Copy>(&self, p: &SVector<T, P>) -> SVector<T, B>;

    /// `Y_b(q, q̇, q̈)`, `N × B`: the regressor's columns of the base parameters.
    fn base_regressor<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
    ) -> SMatrix<T, N, B>;

    /// `τ(q, q̇, q̈)` of the same arm with base parameters `base` (identified values, or
    /// [`BaseParameters::base_parameters`] plus a payload's [`BaseParameters::payload`]):
    /// one straight-line Newton–Euler pass with the parameters as inputs.
    fn inverse_dynamics_with<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        qdd: &SVector<T, N>,
        base: &SVector<T, B>,
    ) -> SVector<T, N>;

    /// `G(q)` of the same arm with base parameters `base`.
    fn gravity_torques_with<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        base: &SVector<T, B>,
    ) -> SVector<T, N>;

    /// `M(q)` of the same arm with base parameters `base`, the armatures included.
    fn mass_matrix_with<T: RealField + Copy>(
        &self,
        q: &SVector<T, N>,
        base: &SVector<T, B>,
    ) -> SMatrix<T, N, N>;

    /// The change of the base parameters when the last link carries a payload of `mass` (kg)
    /// with its centre of mass at `com` and inertia `inertia` about it (kg·m²), both in the
    /// last link's frame: add it to [`BaseParameters::base_parameters`].
    fn payload(&self, mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> SVector<f64, B> {
        let body = LinkSpec {
            mass,
            com,
            inertia,
            ..LinkSpec::default()
        };
        let own = body.parameters();
        let mut p = SVector::<f64, P>::zeros();
        for k in 0..10 {
            p[P - PER_JOINT + k] = own[k];
        }
        self.to_base(&p)
    }
}
