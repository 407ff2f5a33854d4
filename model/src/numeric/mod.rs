//! The numeric reference model: textbook algorithms, written for clarity and sharing no code
//! with the code generator, so that it can judge it.
//!
//! Each algorithm has its module: [`kinematics`] (chained transforms), [`jacobian`] (cross
//! products), [`rnea`] (recursive Newton–Euler), [`energy`] (energies and `M` from the link
//! Jacobians), [`lagrangian`] (finite differences of `T - U`), and the dynamics' partial
//! derivatives by central differences of these. Per-call allocations are
//! accepted here: clarity first.

mod degeneracy;
mod derivatives;
pub use degeneracy::Degeneracy;
pub use derivatives::FORWARD_STEP;
pub mod energy;
pub mod jacobian;
pub mod kinematics;
pub mod lagrangian;
mod ldlt;
pub mod regressor;
pub mod rnea;
mod rounding;

use nalgebra::{DMatrix, DVector, Matrix4, Vector3};

use crate::error::ModelError;
use crate::spec::RobotSpec;

/// A validated robot and the reference algorithms over it (f64, dynamically sized).
///
/// Every method taking joint vectors panics if their length is not [`NumericModel::dof`]:
/// that is a programming error, like indexing out of bounds.
///
/// ```
/// let spec = dh_model::RobotSpec::from_toml_str(r#"
///     name = "pendulum"
///     convention = "standard"
///     gravity = [0.0, -9.81, 0.0]
///     [[link]]
///     a = 1.0
///     mass = 2.0
/// "#).unwrap();
/// let model = dh_model::NumericModel::new(&spec).unwrap();
/// // A point mass of 2 kg at 1 m: M = m l², G = m g l cos(q).
/// assert!((model.mass_matrix(&[0.3])[(0, 0)] - 2.0).abs() < 1e-12);
/// assert!((model.gravity_torques(&[0.0])[0] - 2.0 * 9.81).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct NumericModel {
    spec: RobotSpec,
}

impl NumericModel {
    /// Validates `spec` and keeps a copy.
    pub fn new(spec: &RobotSpec) -> Result<Self, ModelError> {
        spec.validate().map_err(ModelError::InvalidSpec)?;
        Ok(NumericModel { spec: spec.clone() })
    }

    /// The description.
    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.spec.dof()
    }

    fn check(&self, name: &str, v: &[f64]) {
        assert_eq!(
            v.len(),
            self.dof(),
            "{name} has {} entries but the robot `{}` has {} joints",
            v.len(),
            self.spec.name,
            self.dof()
        );
    }

    /// The tool's pose in the world frame: `base · (the chain) · tool`.
    pub fn forward_kinematics(&self, q: &[f64]) -> Matrix4<f64> {
        self.check("q", q);
        kinematics::tool_pose(&self.spec, &kinematics::link_frames(&self.spec, q))
    }

    /// The pose of every link frame in the world frame, base to tip.
    pub fn link_frames(&self, q: &[f64]) -> Vec<Matrix4<f64>> {
        self.check("q", q);
        kinematics::link_frames(&self.spec, q)
    }

    /// The geometric Jacobian of the tool point: 6 × n, rows `[v; w]`, world frame.
    pub fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        self.check("q", q);
        jacobian::jacobian(&self.spec, q)
    }

    /// Recursive Newton–Euler for the links, plus the rotors and friction:
    /// `M qdd + C qd + G + F(qd)`, `M` with the armatures.
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        self.check("q", q);
        self.check("qd", qd);
        self.check("qdd", qdd);
        rnea::rnea(&self.spec, q, qd, qdd, &self.spec.gravity)
            + self.rotor_torques(qdd)
            + self.friction_torques(qd)
    }

    /// The torques that accelerate the rotors, `armature_i qdd_i`.
    fn rotor_torques(&self, qdd: &[f64]) -> DVector<f64> {
        DVector::from_iterator(
            self.dof(),
            self.spec.links.iter().zip(qdd).map(|(l, a)| l.armature * a),
        )
    }

    /// `F(qd)`: each joint's viscous and Coulomb friction ([`crate::LinkSpec::friction`]);
    /// zero without friction in the description.
    pub fn friction_torques(&self, qd: &[f64]) -> DVector<f64> {
        self.check("qd", qd);
        DVector::from_iterator(
            self.dof(),
            self.spec.links.iter().zip(qd).map(|(l, &v)| l.friction(v)),
        )
    }

    /// Newton–Euler without gravity: the joint torques of the given motion alone.
    fn rnea_no_gravity(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        rnea::rnea(&self.spec, q, qd, qdd, &Vector3::zeros())
    }

    /// `M(q)`, column `j` being Newton–Euler with `qdd = e_j`, no velocity, no gravity, and
    /// the rotors' torque for that acceleration (the armature on the diagonal).
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        self.check("q", q);
        let n = self.dof();
        let zero = vec![0.0; n];
        let mut m = DMatrix::zeros(n, n);
        for j in 0..n {
            let mut e = zero.clone();
            e[j] = 1.0;
            m.set_column(
                j,
                &(self.rnea_no_gravity(q, &zero, &e) + self.rotor_torques(&e)),
            );
        }
        // M is symmetric; its columns, computed apart, agree only to rounding.
        (&m + m.transpose()) * 0.5
    }

    /// `M(q)` by the second route, `sum m Jvᵀ Jv + Jwᵀ I Jw` over the link Jacobians.
    pub fn mass_matrix_from_jacobians(&self, q: &[f64]) -> DMatrix<f64> {
        self.check("q", q);
        energy::mass_matrix_from_jacobians(&self.spec, q)
    }

    /// `C(q, qd) qd`: the velocity torques, Newton–Euler with no acceleration and no gravity.
    pub fn velocity_torques(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        self.check("q", q);
        self.check("qd", qd);
        self.rnea_no_gravity(q, qd, &vec![0.0; self.dof()])
    }

    /// The Christoffel-consistent `C(q, qd)`: `C_ij = sum_k Γ_ijk qd_k`, so `Ṁ - 2C` is skew.
    ///
    /// The velocity torques `h(v) = Σ_jk Γ_ijk v_j v_k` are a quadratic form whose symmetric
    /// coefficients are the Christoffel symbols of the first kind, so column `j` of `C` is the
    /// polarisation `(h(qd + s e_j) - h(qd - s e_j)) / 4s`, exact for any step `s`.
    pub fn coriolis_matrix(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
        self.check("q", q);
        self.check("qd", qd);
        let n = self.dof();
        let scale = qd.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        let mut c = DMatrix::zeros(n, n);
        for j in 0..n {
            let (mut plus, mut minus) = (qd.to_vec(), qd.to_vec());
            plus[j] += scale;
            minus[j] -= scale;
            let column = (self.velocity_torques(q, &plus) - self.velocity_torques(q, &minus))
                / (4.0 * scale);
            c.set_column(j, &column);
        }
        c
    }

    /// `G(q)`: the torques that hold the arm still.
    pub fn gravity_torques(&self, q: &[f64]) -> DVector<f64> {
        self.check("q", q);
        let zero = vec![0.0; self.dof()];
        rnea::rnea(&self.spec, q, &zero, &zero, &self.spec.gravity)
    }

    /// Inverse dynamics from `T - U` alone by finite differences (the rotors' energy in `T`),
    /// plus the friction, which no energy describes; see [`lagrangian`] for the steps and the
    /// error (about `1e-11` relative for arms of unit size).
    pub fn lagrangian_inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        self.check("q", q);
        self.check("qd", qd);
        self.check("qdd", qdd);
        lagrangian::lagrangian_inverse_dynamics(&self.spec, q, qd, qdd) + self.friction_torques(qd)
    }

    /// `qdd = M⁻¹ (tau - C qd - G - F(qd))` by `L D Lᵀ`; an error where `M` is singular or nearly
    /// so, by the rule generated code applies ([`crate::PIVOT_TOLERANCE`]).
    pub fn forward_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<DVector<f64>, ModelError> {
        self.check("tau", tau);
        let bias = self.inverse_dynamics(q, qd, &vec![0.0; self.dof()]);
        ldlt::solve(
            &self.mass_matrix(q),
            &(DVector::from_column_slice(tau) - bias),
            &self.mass_matrix_term_sizes(q),
        )
        .ok_or(ModelError::SingularMassMatrix)
    }

    /// `T = qdᵀ M qd / 2`, summed over the links' translational and rotational energy and the
    /// rotors'.
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.check("q", q);
        self.check("qd", qd);
        energy::kinetic_energy(&self.spec, q, qd)
    }

    /// `J̇ q̇`, rows `[v; w]`: the derivative of the twist `J(q + t q̇) q̇` in `t` at 0, by the
    /// five-point stencil on the Jacobian (error about 1e-12 of its scale).
    pub fn jacobian_drift(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        self.check("q", q);
        self.check("qd", qd);
        let qdv = DVector::from_column_slice(qd);
        let twist = |t: f64| {
            let moved: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + t * b).collect();
            self.jacobian(&moved) * &qdv
        };
        lagrangian::five_point(twist, lagrangian::STENCIL_STEP)
    }

    /// `Y(q, qd, qdd)`, `n × 14 n`: `inverse_dynamics = Y · spec.parameters()`, the columns
    /// in the layout of [`crate::parameters`], by the linearity of Newton–Euler
    /// ([`regressor`]).
    pub fn regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DMatrix<f64> {
        self.check("q", q);
        self.check("qd", qd);
        self.check("qdd", qdd);
        regressor::regressor(&self.spec, q, qd, qdd)
    }

    /// `U = -Σ m_i g · c_i`, the centres of mass in the world frame: zero with every one at
    /// the world's origin.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        self.check("q", q);
        energy::potential_energy(&self.spec, q)
    }
}

/// The largest magnitude among the entries of `m`, or NaN if any entry is NaN: what a test
/// compares with its tolerance, so that a NaN fails the comparison. (nalgebra's `amax`, like
/// `f64::max`, passes over a NaN, so a NaN result would compare as a small error.)
///
/// ```
/// use dh_model::nalgebra::DMatrix;
/// let m = DMatrix::from_row_slice(1, 3, &[1.0, -3.0, 2.0]);
/// assert_eq!(dh_model::numeric::max_abs(&m), 3.0);
/// let bad = DMatrix::from_row_slice(1, 2, &[1.0, f64::NAN]);
/// assert!(!(dh_model::numeric::max_abs(&bad) <= 1e9));
/// ```
pub fn max_abs<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> f64 {
    m.iter().fold(0.0, |a: f64, &b| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b.abs())
        }
    })
}
