//! The properties that make generated code trustworthy, checked at one state: agreement with
//! the numeric reference (Newton–Euler and the finite-difference Lagrangian), and the physics'
//! own invariants. Used by [`crate::check`], by the project's test suites and by
//! `dh-verify check` and `report`.

use dh_model::nalgebra::{DMatrix, DVector, Matrix4, SVector};
use dh_model::numeric::lagrangian::five_point;
use dh_model::numeric::{FORWARD_STEP, max_abs};
use dh_model::{BaseParameters, NumericModel, Parameters, Robot};

/// A robot's generated functions over `f64` slices: the IR evaluator of any spec, or the
/// compiled code of a derived type.
pub trait Dynamics {
    /// The number of joints.
    fn dof(&self) -> usize;
    /// The last link frame's pose.
    fn forward_kinematics(&self, q: &[f64]) -> Matrix4<f64>;
    /// Every link frame's pose.
    fn link_frames(&self, q: &[f64]) -> Vec<Matrix4<f64>>;
    /// The geometric Jacobian, 6 × n.
    fn jacobian(&self, q: &[f64]) -> DMatrix<f64>;
    /// The pose and the Jacobian from their shared function, where the model has one.
    fn forward_kinematics_and_jacobian(&self, _q: &[f64]) -> Option<(Matrix4<f64>, DMatrix<f64>)> {
        None
    }
    /// `M(q)`.
    fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64>;
    /// `C(q, qd)`.
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64>;
    /// `G(q)`.
    fn gravity_torques(&self, q: &[f64]) -> DVector<f64>;
    /// `tau`.
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64>;
    /// `qdd`, `None` where `M` is singular.
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Option<DVector<f64>>;
    /// `T`.
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64;
    /// `U`.
    fn potential_energy(&self, q: &[f64]) -> f64;
    /// `J̇ q̇`, rows `[v; w]`.
    fn jacobian_drift(&self, q: &[f64], qd: &[f64]) -> DVector<f64>;
    /// `F(qd)`.
    fn friction_torques(&self, qd: &[f64]) -> DVector<f64>;
    /// `Y(q, qd, qdd)`, `n × 14 n`, where the model has its parameters as data
    /// ([`Parameters`]); `None` leaves the regressor's properties out.
    fn regressor(&self, _q: &[f64], _qd: &[f64], _qdd: &[f64]) -> Option<DMatrix<f64>> {
        None
    }
    /// For full parameters `p`: `Y_b T p` and inverse dynamics with the base parameters
    /// `T p`, where the model has base parameters ([`BaseParameters`]).
    fn with_base_parameters(
        &self,
        _q: &[f64],
        _qd: &[f64],
        _qdd: &[f64],
        _p: &[f64],
    ) -> Option<(DVector<f64>, DVector<f64>)> {
        None
    }
    /// `(∂τ/∂q, ∂τ/∂q̇)` at `(q, qd, qdd)`.
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> (DMatrix<f64>, DMatrix<f64>);
    /// `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)` at `(q, qd, tau)`, `None` where `M` is singular.
    #[allow(clippy::type_complexity)]
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Option<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)>;
    /// The derivatives of inverse dynamics at `(q, qd, qdd)` and of forward dynamics at
    /// `(q, qd, tau)` along `(dq, dqd)`, exactly, where the implementation can (dual numbers
    /// through its own inverse and forward dynamics); the second `None` where forward dynamics
    /// is.
    #[allow(clippy::too_many_arguments)]
    fn dynamics_along(
        &self,
        _q: &[f64],
        _qd: &[f64],
        _qdd: &[f64],
        _tau: &[f64],
        _dq: &[f64],
        _dqd: &[f64],
    ) -> Option<(DVector<f64>, Option<DVector<f64>>)> {
        None
    }
    /// `Ṁ` along `qd`, exactly, where the implementation can (dual numbers); `None` to have it
    /// taken by finite differences.
    fn mass_matrix_rate(&self, _q: &[f64], _qd: &[f64]) -> Option<DMatrix<f64>> {
        None
    }
}

/// A type implementing [`Robot`] seen through [`Dynamics`]: every property but the
/// regressor's. Used by [`crate::assert_robot_holds`].
pub struct CompiledRobot<R, const N: usize>(pub R);

/// A type implementing [`Parameters`] seen through [`Dynamics`]: the regressor's properties
/// too. Used by [`crate::assert_parameters_hold`].
pub struct CompiledParameters<R, const N: usize, const P: usize>(pub R);

/// A type implementing [`BaseParameters`] seen through [`Dynamics`]: every property. Used by
/// [`crate::assert_base_parameters_hold`].
pub struct Compiled<R, const N: usize, const P: usize, const B: usize>(pub R);

fn sv<const N: usize>(v: &[f64]) -> SVector<f64, N> {
    SVector::<f64, N>::from_column_slice(v)
}

fn dm<const R: usize, const C: usize>(m: dh_model::nalgebra::SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

/// The methods of [`Robot`], the same for the three adapters.
macro_rules! robot_methods {
    () => {
        fn dof(&self) -> usize {
            N
        }
        fn forward_kinematics(&self, q: &[f64]) -> Matrix4<f64> {
            self.0.forward_kinematics(&sv::<N>(q))
        }
        fn link_frames(&self, q: &[f64]) -> Vec<Matrix4<f64>> {
            self.0.link_frames(&sv::<N>(q)).to_vec()
        }
        fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
            dm(self.0.jacobian(&sv::<N>(q)))
        }
        fn forward_kinematics_and_jacobian(
            &self,
            q: &[f64],
        ) -> Option<(Matrix4<f64>, DMatrix<f64>)> {
            let (t, j) = self.0.forward_kinematics_and_jacobian(&sv::<N>(q));
            Some((t, dm(j)))
        }
        fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
            dm(self.0.mass_matrix(&sv::<N>(q)))
        }
        fn coriolis_matrix(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
            dm(self.0.coriolis_matrix(&sv::<N>(q), &sv::<N>(qd)))
        }
        fn gravity_torques(&self, q: &[f64]) -> DVector<f64> {
            DVector::from_column_slice(self.0.gravity_torques(&sv::<N>(q)).as_slice())
        }
        fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
            let tau = self
                .0
                .inverse_dynamics(&sv::<N>(q), &sv::<N>(qd), &sv::<N>(qdd));
            DVector::from_column_slice(tau.as_slice())
        }
        fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Option<DVector<f64>> {
            self.0
                .forward_dynamics(&sv::<N>(q), &sv::<N>(qd), &sv::<N>(tau))
                .map(|v| DVector::from_column_slice(v.as_slice()))
        }
        fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
            self.0.kinetic_energy(&sv::<N>(q), &sv::<N>(qd))
        }
        fn potential_energy(&self, q: &[f64]) -> f64 {
            self.0.potential_energy(&sv::<N>(q))
        }
        fn jacobian_drift(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
            let drift = self.0.jacobian_drift(&sv::<N>(q), &sv::<N>(qd));
            DVector::from_column_slice(drift.as_slice())
        }
        fn friction_torques(&self, qd: &[f64]) -> DVector<f64> {
            DVector::from_column_slice(self.0.friction_torques(&sv::<N>(qd)).as_slice())
        }
        fn inverse_dynamics_derivatives(
            &self,
            q: &[f64],
            qd: &[f64],
            qdd: &[f64],
        ) -> (DMatrix<f64>, DMatrix<f64>) {
            let (dq, dqd) =
                self.0
                    .inverse_dynamics_derivatives(&sv::<N>(q), &sv::<N>(qd), &sv::<N>(qdd));
            (dm(dq), dm(dqd))
        }
        fn forward_dynamics_derivatives(
            &self,
            q: &[f64],
            qd: &[f64],
            tau: &[f64],
        ) -> Option<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
            let (dq, dqd, inverse) =
                self.0
                    .forward_dynamics_derivatives(&sv::<N>(q), &sv::<N>(qd), &sv::<N>(tau))?;
            Some((dm(dq), dm(dqd), dm(inverse)))
        }
        fn dynamics_along(
            &self,
            q: &[f64],
            qd: &[f64],
            qdd: &[f64],
            tau: &[f64],
            dq: &[f64],
            dqd: &[f64],
        ) -> Option<(DVector<f64>, Option<DVector<f64>>)> {
            use num_dual::Dual64;
            // (q + ε dq, qd + ε dqd) with ε² = 0: the dual parts are exactly the derivatives
            // along the direction.
            let dual = |x: &[f64], dx: &[f64]| {
                SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(x[i], dx[i]))
            };
            let constant = |x: &[f64]| SVector::<Dual64, N>::from_fn(|i, _| Dual64::from(x[i]));
            let (q, qd) = (dual(q, dq), dual(qd, dqd));
            let id = self.0.inverse_dynamics(&q, &qd, &constant(qdd));
            let fd = self.0.forward_dynamics(&q, &qd, &constant(tau));
            let eps = |v: SVector<Dual64, N>| DVector::from_fn(N, |i, _| v[i].eps);
            Some((eps(id), fd.map(eps)))
        }
        fn mass_matrix_rate(&self, q: &[f64], qd: &[f64]) -> Option<DMatrix<f64>> {
            use num_dual::Dual64;
            // M(q + ε qd) with ε² = 0: the dual part is exactly Ṁ.
            let qdual = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], qd[i]));
            let m = self.0.mass_matrix(&qdual);
            Some(DMatrix::from_fn(N, N, |i, j| m[(i, j)].eps))
        }
    };
}

impl<R: Robot<N>, const N: usize> Dynamics for CompiledRobot<R, N> {
    robot_methods!();
}

impl<R: Parameters<N, P>, const N: usize, const P: usize> Dynamics for CompiledParameters<R, N, P> {
    robot_methods!();
    fn regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<DMatrix<f64>> {
        Some(dm(self.0.regressor(
            &sv::<N>(q),
            &sv::<N>(qd),
            &sv::<N>(qdd),
        )))
    }
}

impl<R: BaseParameters<N, P, B>, const N: usize, const P: usize, const B: usize> Dynamics
    for Compiled<R, N, P, B>
{
    robot_methods!();
    fn regressor(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<DMatrix<f64>> {
        Some(dm(self.0.regressor(
            &sv::<N>(q),
            &sv::<N>(qd),
            &sv::<N>(qdd),
        )))
    }
    fn with_base_parameters(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        p: &[f64],
    ) -> Option<(DVector<f64>, DVector<f64>)> {
        let (q, qd, qdd) = (sv::<N>(q), sv::<N>(qd), sv::<N>(qdd));
        let beta = self.0.to_base(&SVector::<f64, P>::from_column_slice(p));
        let yb = self.0.base_regressor(&q, &qd, &qdd) * beta;
        let tau = self.0.inverse_dynamics_with(&q, &qd, &qdd, &beta);
        Some((
            DVector::from_column_slice(yb.as_slice()),
            DVector::from_column_slice(tau.as_slice()),
        ))
    }
}

fn col(v: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

fn shifted(x: &[f64], dir: &[f64], h: f64) -> Vec<f64> {
    x.iter().zip(dir).map(|(a, b)| a + h * b).collect()
}

fn unit(n: usize, i: usize) -> Vec<f64> {
    let mut e = vec![0.0; n];
    e[i] = 1.0;
    e
}

/// The failures found at one state, each saying which property broke and by how much.
#[derive(Debug, Default)]
pub struct Report {
    /// `(property, message)` for each property that did not hold.
    pub failures: Vec<(&'static str, String)>,
    /// How many properties were checked.
    pub checked: usize,
}

impl Report {
    fn expect(&mut self, property: &'static str, err: f64, tol: f64) {
        self.checked += 1;
        // A NaN error is a failure too.
        if err.is_nan() || err > tol {
            self.failures
                .push((property, format!("error {err:.3e} exceeds {tol:.3e}")));
        }
    }

    /// Like `expect` for two values: a failure shows both and their difference.
    fn close(&mut self, property: &'static str, got: &DMatrix<f64>, want: &DMatrix<f64>, tol: f64) {
        let err = if got.shape() == want.shape() {
            max_abs(&(got - want))
        } else {
            f64::INFINITY
        };
        self.checked += 1;
        if err.is_nan() || err > tol {
            let difference = if got.shape() == want.shape() {
                format!("{:.6e}", got - want)
            } else {
                format!("shapes {:?} and {:?}", got.shape(), want.shape())
            };
            self.failures.push((
                property,
                format!(
                    "error {err:.3e} exceeds {tol:.3e}\n  code under test:{got:.9e}  reference:{want:.9e}  difference:{difference}"
                ),
            ));
        }
    }

    /// Whether every property held.
    pub fn ok(&self) -> bool {
        self.failures.is_empty()
    }
}

/// Checks every property at `(q, qd, qdd)` against the numeric model of the same spec.
pub fn check_state(
    model: &dyn Dynamics,
    numeric: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Report {
    check(model, numeric, q, qd, qdd, false)
}

/// [`check_state`] for a model whose mass matrix is singular at every configuration
/// ([`NumericModel::degeneracy`]): every property that still applies, with forward dynamics
/// required to be `None` instead of to invert inverse dynamics, and `M` positive
/// semi-definite instead of definite.
pub fn check_degenerate_state(
    model: &dyn Dynamics,
    numeric: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Report {
    check(model, numeric, q, qd, qdd, true)
}

fn check(
    model: &dyn Dynamics,
    numeric: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    singular_everywhere: bool,
) -> Report {
    let n = model.dof();
    let mut r = Report::default();
    let rel = 1e-9;

    // Kinematics.
    let fk = model.forward_kinematics(q);
    let as_dm = |t: Matrix4<f64>| DMatrix::from_column_slice(4, 4, t.as_slice());
    let length = as_dm(fk).abs().max().max(1.0);
    r.close(
        "FK equals the numeric chain",
        &as_dm(fk),
        &as_dm(numeric.forward_kinematics(q)),
        rel * length,
    );
    let frames = model.link_frames(q);
    let last = frames.last().copied().unwrap_or_else(Matrix4::identity);
    let tool = numeric.spec().tool.transform();
    r.close(
        "link_frames and the tool end in forward_kinematics",
        &as_dm(last * tool),
        &as_dm(fk),
        1e-12 * length,
    );
    let j = model.jacobian(q);
    r.close(
        "Jacobian equals the numeric one",
        &j,
        &numeric.jacobian(q),
        rel * max_abs(&j).max(1.0),
    );
    if let Some((pose, jac)) = model.forward_kinematics_and_jacobian(q) {
        r.close(
            "forward_kinematics_and_jacobian's pose is forward_kinematics",
            &as_dm(pose),
            &as_dm(fk),
            1e-12 * length,
        );
        r.close(
            "forward_kinematics_and_jacobian's Jacobian is jacobian",
            &jac,
            &j,
            1e-12 * max_abs(&j).max(1.0),
        );
    }
    {
        // d T / dt along qd: linear rows from the origin, angular rows from Ṙ Rᵀ.
        let h = 1e-6;
        let dt = (model.forward_kinematics(&shifted(q, qd, h))
            - model.forward_kinematics(&shifted(q, qd, -h)))
            / (2.0 * h);
        let v = dt.fixed_view::<3, 1>(0, 3).into_owned();
        let w_hat = dt.fixed_view::<3, 3>(0, 0) * fk.fixed_view::<3, 3>(0, 0).transpose();
        let twist = &j * DVector::from_column_slice(qd);
        let scale = max_abs(&twist).max(length * 1e-3);
        // FK is evaluated at q ± h qd, each angle rounded to its ulp: far from zero (many turns
        // of a joint) that rounding, over 2h, is the difference's own error.
        let q_max = max_abs(&DVector::from_column_slice(q)).max(1.0);
        let rounding = 4.0 * f64::EPSILON * q_max * length / h;
        let lin = max_abs(&(v - twist.fixed_rows::<3>(0)));
        let ang = max_abs(
            &(dh_model::nalgebra::Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)])
                - twist.fixed_rows::<3>(3)),
        );
        r.expect(
            "Jacobian linear rows are the derivative of FK",
            lin,
            1e-6 * scale + rounding,
        );
        r.expect(
            "Jacobian angular rows are the derivative of FK",
            ang,
            1e-6 * scale + rounding,
        );
    }
    {
        // J̇ q̇ against the numeric model's, the twist J q̇ differentiated along qd by the
        // five-point stencil (error about 1e-12 of J's scale times |qd|²).
        let speed = max_abs(&DVector::from_column_slice(qd));
        let drift = col(&model.jacobian_drift(q, qd));
        let scale = max_abs(&j).max(length * 1e-3) * speed * speed;
        r.close(
            "J̇ q̇ equals the derivative of the twist J q̇",
            &drift,
            &col(&numeric.jacobian_drift(q, qd)),
            1e-8 * scale.max(1e-12),
        );
    }

    // Mass matrix.
    let m = model.mass_matrix(q);
    let ms = max_abs(&m).max(1e-12);
    r.close(
        "M equals the numeric M",
        &m,
        &numeric.mass_matrix(q),
        rel * ms,
    );
    r.close("M is symmetric", &m, &m.transpose(), 1e-12 * ms);
    r.checked += 1;
    if singular_everywhere {
        let smallest = m.clone().symmetric_eigenvalues().min();
        if smallest < -1e-12 * ms {
            r.failures.push((
                "M is positive semi-definite",
                format!("eigenvalue {smallest:e} of {m:.3e}"),
            ));
        }
    } else if m.clone().cholesky().is_none() {
        r.failures.push((
            "M is positive definite",
            format!("Cholesky fails on {m:.3e}"),
        ));
    }
    {
        // T is quadratic in qd, so this second difference is exact up to rounding.
        let t = |v: &[f64]| model.kinetic_energy(q, v);
        let hess = DMatrix::from_fn(n, n, |a, b| {
            let (ea, eb) = (unit(n, a), unit(n, b));
            let pp = shifted(&shifted(qd, &ea, 1.0), &eb, 1.0);
            let pm = shifted(&shifted(qd, &ea, 1.0), &eb, -1.0);
            let mp = shifted(&shifted(qd, &ea, -1.0), &eb, 1.0);
            let mm = shifted(&shifted(qd, &ea, -1.0), &eb, -1.0);
            (t(&pp) - t(&pm) - t(&mp) + t(&mm)) / 4.0
        });
        let speed = qd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
        r.close(
            "M is the Hessian of the kinetic energy in qd",
            &hess,
            &m,
            1e-9 * ms * speed * speed,
        );
    }

    // Coriolis.
    let c = model.coriolis_matrix(q, qd);
    let qdv = DVector::from_column_slice(qd);
    let qddv = DVector::from_column_slice(qdd);
    let speed = qd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
    let torque_scale = ms * (speed * speed + max_abs(&qddv)) + max_abs(&numeric.gravity_torques(q));
    r.close(
        "C qd equals the Newton-Euler velocity torques",
        &col(&(&c * &qdv)),
        &col(&numeric.velocity_torques(q, qd)),
        rel * torque_scale,
    );
    r.close(
        "C equals the polarised Newton-Euler velocity terms",
        &c,
        &numeric.coriolis_matrix(q, qd),
        rel * ms * speed,
    );
    {
        // C_ij = Σ_k Γ_ijk qd_k, Γ_ijk = (∂_k M_ij + ∂_j M_ik - ∂_i M_jk) / 2, with ∂M from
        // central differences of the numeric model's M (error ~ h² + ε/h ≈ 1e-8 relative).
        let h = 1e-5;
        let dm: Vec<DMatrix<f64>> = (0..n)
            .map(|k| {
                let e = unit(n, k);
                (numeric.mass_matrix(&shifted(q, &e, h)) - numeric.mass_matrix(&shifted(q, &e, -h)))
                    / (2.0 * h)
            })
            .collect();
        let christoffel = DMatrix::from_fn(n, n, |i, j| {
            (0..n)
                .map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k])
                .sum::<f64>()
        });
        r.close(
            "C equals the Christoffel-symbol construction",
            &c,
            &christoffel,
            1e-6 * ms * speed,
        );
    }
    let (mdot, tol) = match model.mass_matrix_rate(q, qd) {
        Some(exact) => (exact, 1e-10 * ms * speed),
        None => {
            let h = 1e-6;
            let fd = (model.mass_matrix(&shifted(q, qd, h))
                - model.mass_matrix(&shifted(q, qd, -h)))
                / (2.0 * h);
            (fd, 1e-6 * ms * speed)
        }
    };
    let s = &mdot - 2.0 * &c;
    r.close(
        "Mdot - 2C is skew-symmetric",
        &(&s + s.transpose()),
        &DMatrix::zeros(n, n),
        tol,
    );

    // Gravity.
    let g = model.gravity_torques(q);
    r.close(
        "G equals the numeric G",
        &col(&g),
        &col(&numeric.gravity_torques(q)),
        rel * torque_scale,
    );
    let grad = DVector::from_fn(n, |i, _| {
        five_point(
            |h| model.potential_energy(&shifted(q, &unit(n, i), h)),
            1e-3,
        )
    });
    r.close(
        "G is the gradient of the potential energy",
        &col(&grad),
        &col(&g),
        1e-8 * torque_scale,
    );

    // Friction.
    let friction = model.friction_torques(qd);
    let friction_scale = max_abs(&friction).max(1e-12);
    r.close(
        "friction equals the numeric friction",
        &col(&friction),
        &col(&numeric.friction_torques(qd)),
        1e-12 * friction_scale,
    );
    r.expect(
        "friction dissipates: qdᵀ F >= 0",
        (-qdv.dot(&friction)).max(0.0),
        1e-12 * friction_scale * speed,
    );

    // Inverse dynamics.
    let tau = model.inverse_dynamics(q, qd, qdd);
    r.close(
        "inverse dynamics equals Newton-Euler",
        &col(&tau),
        &col(&numeric.inverse_dynamics(q, qd, qdd)),
        rel * torque_scale,
    );
    let torque_scale = torque_scale + friction_scale;
    r.close(
        "inverse dynamics equals M qdd + C qd + G + F",
        &col(&tau),
        &col(&(&m * &qddv + &c * &qdv + &g + &friction)),
        rel * torque_scale,
    );
    r.close(
        "inverse dynamics equals the finite-difference Lagrangian",
        &col(&tau),
        &col(&numeric.lagrangian_inverse_dynamics(q, qd, qdd)),
        1e-6 * torque_scale,
    );

    // The model linear in its parameters.
    if let Some(y) = model.regressor(q, qd, qdd) {
        let p = DVector::from_vec(numeric.spec().parameters());
        let scale = max_abs(&y).max(1e-12);
        r.close(
            "the regressor equals the numeric regressor",
            &y,
            &numeric.regressor(q, qd, qdd),
            rel * scale,
        );
        r.close(
            "the regressor times the parameters is inverse dynamics",
            &col(&(&y * &p)),
            &col(&tau),
            rel * (torque_scale + scale * max_abs(&p)),
        );
        // Other parameters than the description's: each scaled by its own factor in [0.5, 1.5]
        // and shifted by 0.1, so that no parameter is zero and none keeps its value.
        let other: Vec<f64> = p
            .iter()
            .enumerate()
            .map(|(k, v)| v * (1.0 + 0.5 * (k as f64 * 0.7).sin()) + 0.1)
            .collect();
        if let Some((reduced, with)) = model.with_base_parameters(q, qd, qdd, &other) {
            let want = &y * DVector::from_column_slice(&other);
            let tol = rel * (torque_scale + scale * max_abs(&DVector::from_column_slice(&other)));
            r.close(
                "the base regressor times the base parameters is Y p",
                &col(&reduced),
                &col(&want),
                tol,
            );
            r.close(
                "inverse dynamics with the base parameters is Y p",
                &col(&with),
                &col(&want),
                tol,
            );
        }
    }

    // Forward dynamics.
    match model.forward_dynamics(q, qd, tau.as_slice()) {
        Some(_) if singular_everywhere => {
            r.checked += 1;
            r.failures.push((
                "forward dynamics is None where M is singular everywhere",
                "returned a value".into(),
            ));
        }
        None if singular_everywhere => r.checked += 1,
        Some(back) => {
            let eig = m.clone().symmetric_eigenvalues();
            let cond = (eig.max() / eig.min()).abs();
            r.expect(
                "forward dynamics inverts inverse dynamics",
                max_abs(&(&back - &qddv)),
                1e-12 * cond * max_abs(&qddv).max(1.0),
            );
        }
        None => {
            r.checked += 1;
            r.failures.push((
                "forward dynamics inverts inverse dynamics",
                "returned None".into(),
            ));
        }
    }

    derivatives(
        &mut r,
        model,
        numeric,
        q,
        qd,
        qdd,
        &tau,
        &m,
        singular_everywhere,
    );

    // Energy.
    let t = model.kinetic_energy(q, qd);
    r.expect(
        "kinetic energy is qdᵀ M qd / 2",
        (t - 0.5 * qdv.dot(&(&m * &qdv))).abs(),
        1e-12 * ms * speed * speed,
    );
    {
        // Along q + qd t + qdd t²/2, d(T + U)/dt = qdᵀ (tau - F): the power the motors put
        // in, less what friction takes out.
        let e = |s: f64| {
            let qs: Vec<f64> = (0..n)
                .map(|i| q[i] + qd[i] * s + 0.5 * qdd[i] * s * s)
                .collect();
            let qds: Vec<f64> = (0..n).map(|i| qd[i] + qdd[i] * s).collect();
            model.kinetic_energy(&qs, &qds) + model.potential_energy(&qs)
        };
        let power = qdv.dot(&(&tau - &friction));
        r.expect(
            "power balance d(T + U)/dt = qdᵀ (tau - F)",
            (five_point(e, 1e-3) - power).abs(),
            1e-7 * torque_scale * speed,
        );
    }
    r
}

/// The properties of the dynamics' derivatives at the state, `tau` its inverse dynamics and
/// `m` its mass matrix.
#[allow(clippy::too_many_arguments)]
fn derivatives(
    r: &mut Report,
    model: &dyn Dynamics,
    numeric: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &DVector<f64>,
    m: &DMatrix<f64>,
    singular_everywhere: bool,
) {
    let n = model.dof();
    let rel = 1e-9;
    let (dq, dqd) = model.inverse_dynamics_derivatives(q, qd, qdd);
    let (want_dq, want_dqd) = numeric.inverse_dynamics_derivatives(q, qd, qdd);
    let speed = qd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
    let ms = max_abs(m).max(1e-12);
    let viscous = DVector::from_iterator(n, numeric.spec().links.iter().map(|l| l.viscous));
    // ∂τ/∂q carries M's, C's and G's derivatives, each bounded by their own scale.
    let gravity = max_abs(&numeric.gravity_torques(q));
    let scale_q = ms * (speed * speed + max_abs(&DVector::from_column_slice(qdd))) + gravity;
    let scale_qd = ms * speed + max_abs(&viscous);
    // The five-point stencil in q errs by about 1e-12 of the torques' scale (and by the
    // rounding of q ± h at large angles): 1e-8 leaves room for both.
    let q_max = q.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
    let stencil = 1e-8 * scale_q + 4.0 * f64::EPSILON * q_max * max_abs(tau) / 1e-3;
    r.close(
        "∂τ/∂q equals the numeric model's central differences",
        &dq,
        &want_dq,
        stencil,
    );
    r.close(
        "∂τ/∂q̇ equals the numeric model's central differences",
        &dqd,
        &want_dqd,
        rel * scale_qd,
    );
    // The velocity terms are quadratic in q̇ (Euler's theorem), friction's viscous part linear
    // and Coulomb's of zero derivative: (∂τ/∂q̇) q̇ = 2 C q̇ + Fv q̇.
    let qdv = DVector::from_column_slice(qd);
    let c = model.coriolis_matrix(q, qd);
    r.close(
        "(∂τ/∂q̇) q̇ equals 2 C q̇ + Fv q̇",
        &col(&(&dqd * &qdv)),
        &col(&(2.0 * &c * &qdv + viscous.component_mul(&qdv))),
        rel * scale_qd * speed,
    );
    let zeros = vec![0.0; n];
    let (dg, at_rest) = model.inverse_dynamics_derivatives(q, &zeros, &zeros);
    r.close(
        "∂τ/∂q̇ is Fv at q̇ = 0",
        &at_rest,
        &DMatrix::from_diagonal(&viscous),
        rel * scale_qd,
    );
    r.close(
        "∂G/∂q is symmetric (the Hessian of U)",
        &dg,
        &dg.transpose(),
        rel * (gravity + ms),
    );
    // Dual numbers through the code's own inverse and forward dynamics, along (qd, qdd).
    let along = model.dynamics_along(q, qd, qdd, tau.as_slice(), qd, qdd);
    if let Some((id_along, _)) = &along {
        let qddv = DVector::from_column_slice(qdd);
        r.close(
            "∂τ/∂q q̇ + ∂τ/∂q̇ q̈ equals dual numbers through inverse dynamics",
            &col(&(&dq * &qdv + &dqd * &qddv)),
            &col(id_along),
            rel * (scale_q * speed + scale_qd * max_abs(&qddv)),
        );
    }

    let fd = model.forward_dynamics_derivatives(q, qd, tau.as_slice());
    let fd_exists = model.forward_dynamics(q, qd, tau.as_slice()).is_some();
    r.checked += 1;
    if fd.is_some() != fd_exists {
        r.failures.push((
            "forward dynamics derivatives exist where forward dynamics does",
            format!(
                "forward dynamics {}, its derivatives {}",
                if fd_exists { "Some" } else { "None" },
                if fd.is_some() { "Some" } else { "None" }
            ),
        ));
    }
    let Some((fq, fqd, inverse)) = fd else {
        return;
    };
    if singular_everywhere {
        return;
    }
    let eig = m.clone().symmetric_eigenvalues();
    let cond = (eig.max() / eig.min()).abs();
    let inverse_scale = 1.0 / eig.min().abs();
    r.close(
        "M⁻¹ M is the identity",
        &(&inverse * m),
        &DMatrix::identity(n, n),
        1e-12 * cond,
    );
    r.close("M⁻¹ is symmetric", &inverse, &inverse.transpose(), 0.0);
    // At τ = ID(q, q̇, q̈) forward dynamics returns q̈ (to cond · ε), so the identity
    // ∂q̈/∂x = −M⁻¹ ∂τ/∂x holds with inverse dynamics' derivatives at q̈.
    r.close(
        "∂q̈/∂q equals −M⁻¹ ∂τ/∂q",
        &fq,
        &(-&inverse * &dq),
        1e-10 * cond * inverse_scale * scale_q,
    );
    r.close(
        "∂q̈/∂q̇ equals −M⁻¹ ∂τ/∂q̇",
        &fqd,
        &(-&inverse * &dqd),
        1e-10 * cond * inverse_scale * scale_qd,
    );
    if let Ok((want_q, want_qd, want_inverse)) =
        numeric.forward_dynamics_derivatives(q, qd, tau.as_slice())
    {
        r.close(
            "M⁻¹ equals the numeric inverse",
            &inverse,
            &want_inverse,
            1e-12 * cond * inverse_scale,
        );
        // Far from zero each angle's rounding, over the difference's step, is the
        // reference's own error.
        let rounding = 4.0 * f64::EPSILON * q_max * max_abs(&want_q) / FORWARD_STEP;
        r.close(
            "∂q̈/∂q equals the numeric model's central differences",
            &fq,
            &want_q,
            1e-9 * cond * inverse_scale * scale_q + rounding,
        );
        r.close(
            "∂q̈/∂q̇ equals the numeric model's central differences",
            &fqd,
            &want_qd,
            1e-10 * cond * inverse_scale * scale_qd,
        );
    }
    if let Some((_, Some(fd_along))) = &along {
        let qddv = DVector::from_column_slice(qdd);
        r.close(
            "∂q̈/∂q q̇ + ∂q̈/∂q̇ q̈ equals dual numbers through forward dynamics",
            &col(&(&fq * &qdv + &fqd * &qddv)),
            &col(fd_along),
            1e-10 * cond * inverse_scale * (scale_q * speed + scale_qd * max_abs(&qddv)),
        );
    }
}

/// Largest total-energy error `|T + U − E₀|` over the steps of a passive RK4 simulation (the motors
/// cancelling the friction, `tau = F(qd)`, and nothing else) of `duration` seconds from `(q, qd)`
/// with step `h`, or `None` where forward dynamics failed.
///
/// The largest error along the run, not the error at its end, is what falls as `h⁴`
/// robustly: the error at one instant has a coefficient that can pass through zero there,
/// and then the next order decides how it scales with `h`.
pub fn rk4_energy_drift(
    model: &dyn Dynamics,
    q: &[f64],
    qd: &[f64],
    duration: f64,
    h: f64,
) -> Option<f64> {
    let n = model.dof();
    let energy = |q: &[f64], qd: &[f64]| model.kinetic_energy(q, qd) + model.potential_energy(q);
    // The motors give exactly the friction torque: the rest of the arm moves freely.
    let accel = |q: &[f64], qd: &[f64]| {
        model
            .forward_dynamics(q, qd, model.friction_torques(qd).as_slice())
            .map(|a| a.as_slice().to_vec())
    };
    let (mut x, mut v) = (q.to_vec(), qd.to_vec());
    let e0 = energy(&x, &v);
    let mut worst: f64 = 0.0;
    let steps = (duration / h).round() as usize;
    let add = |a: &[f64], b: &[f64], k: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + k * y).collect()
    };
    for _ in 0..steps {
        let a1 = accel(&x, &v)?;
        let (x2, v2) = (add(&x, &v, h / 2.0), add(&v, &a1, h / 2.0));
        let a2 = accel(&x2, &v2)?;
        let (x3, v3) = (add(&x, &v2, h / 2.0), add(&v, &a2, h / 2.0));
        let a3 = accel(&x3, &v3)?;
        let (x4, v4) = (add(&x, &v3, h), add(&v, &a3, h));
        let a4 = accel(&x4, &v4)?;
        for i in 0..n {
            x[i] += h / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            v[i] += h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
        }
        worst = worst.max((energy(&x, &v) - e0).abs());
    }
    Some(worst)
}
