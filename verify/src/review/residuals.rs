//! How far each generated function is from the reference data (the Robotics Toolbox's values,
//! cross-checked with Pinocchio) and from the numeric model, evaluated from the emitted graph
//! (the IR evaluator, in `f64`) at the reference states and at deterministic random states.

use dh_codegen::{Method, SymbolicModel};
use dh_model::nalgebra::{DMatrix, DVector, Matrix4, Vector3};
use dh_model::numeric::max_abs;
use dh_model::{NumericModel, ValidSpec};
use serde_json::Value;

use crate::states::States;

/// The number of random states each function is compared at.
pub const STATES: usize = 64;

/// The largest error relative to the reference's scale (at least 1e-3, as the reference
/// tests take it), over some states.
#[derive(Debug, Clone, Copy, Default)]
pub struct Residual {
    /// The largest `max |got - want| / max(max |want|, 1e-3)`.
    pub relative: f64,
}

impl Residual {
    fn add(&mut self, got: &DMatrix<f64>, want: &DMatrix<f64>) {
        let scale = max_abs(want).max(1e-3);
        let err = if got.shape() == want.shape() {
            max_abs(&(got - want)) / scale
        } else {
            f64::INFINITY
        };
        // A NaN is the worst residual there is.
        self.relative = if err.is_nan() || self.relative.is_nan() {
            f64::NAN
        } else {
            self.relative.max(err)
        };
    }

    /// The residual as the page prints it: below the next power of ten, so that the page
    /// reads the same whatever the last bit of the platform's sine.
    pub fn bound(&self) -> String {
        match self.relative {
            r if r.is_nan() => "NaN".into(),
            0.0 => "0 (exact)".into(),
            r => format!("< 1e{}", r.log10().floor() as i32 + 1),
        }
    }
}

fn dynamic(m: &Matrix4<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(4, 4, m.as_slice())
}

fn column(v: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

fn scalar(v: f64) -> DMatrix<f64> {
    DMatrix::from_element(1, 1, v)
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .map(|a| a.iter().map(numbers).collect())
        .unwrap_or_default();
    let cols = rows.first().map_or(0, Vec::len);
    DMatrix::from_fn(rows.len(), cols, |i, j| rows[i][j])
}

/// Each method's residual against a robot's reference states (`robot` is its entry of
/// `rtb_reference.json`): the functions the reference has values for.
pub fn against_reference(model: &SymbolicModel, robot: &Value) -> Vec<(Method, Residual)> {
    let mut out: Vec<(Method, Residual)> = [
        Method::ForwardKinematics,
        Method::Jacobian,
        Method::MassMatrix,
        Method::CoriolisMatrix,
        Method::GravityTorques,
        Method::InverseDynamics,
        Method::ForwardDynamics,
    ]
    .into_iter()
    .map(|m| (m, Residual::default()))
    .collect();
    for state in robot["states"].as_array().into_iter().flatten() {
        let (q, qd, qdd) = (
            numbers(&state["q"]),
            numbers(&state["qd"]),
            numbers(&state["qdd"]),
        );
        let tau = numbers(&state["tau"]);
        for (method, residual) in &mut out {
            let (got, want) = match method {
                Method::ForwardKinematics => {
                    (dynamic(&model.forward_kinematics(&q)), matrix(&state["T"]))
                }
                Method::Jacobian => (model.jacobian(&q), matrix(&state["J0"])),
                Method::MassMatrix => (model.mass_matrix(&q), matrix(&state["M"])),
                Method::CoriolisMatrix => (model.coriolis_matrix(&q, &qd), matrix(&state["C"])),
                Method::GravityTorques => (
                    column(&model.gravity_torques(&q)),
                    column(&DVector::from_vec(numbers(&state["G"]))),
                ),
                Method::InverseDynamics => (
                    column(&model.inverse_dynamics(&q, &qd, &qdd)),
                    column(&DVector::from_vec(tau.clone())),
                ),
                _ => (
                    model
                        .forward_dynamics(&q, &qd, &tau)
                        .map_or_else(|| scalar(f64::NAN), |v| column(&v)),
                    column(&DVector::from_vec(qdd.clone())),
                ),
            };
            residual.add(&got, &want);
        }
    }
    out
}

/// The description's base parameters.
fn own_base(model: &SymbolicModel, spec: &ValidSpec) -> Vec<f64> {
    model
        .generated()
        .base_parameters()
        .expect("the command line has the base parameters")
        .to_base(&spec.parameters())
}

/// Every method's residual against the numeric model at [`STATES`] deterministic states.
pub fn against_numeric(model: &SymbolicModel, spec: &ValidSpec) -> Vec<(Method, Residual)> {
    let numeric = NumericModel::new(spec).expect("a valid spec");
    let mut states = States(0x6A09_E667_F3BC_C909);
    let mut out: Vec<(Method, Residual)> = Method::ALL
        .iter()
        .filter(|&&m| model.generated().has(m))
        .map(|&m| (m, Residual::default()))
        .collect();
    for _ in 0..STATES {
        let [q, qd, qdd] = states.state(spec);
        let tau: Vec<f64> = numeric
            .inverse_dynamics(&q, &qd, &qdd)
            .iter()
            .copied()
            .collect();
        for (method, residual) in &mut out {
            let (got, want) = match method {
                Method::ForwardKinematics => (
                    dynamic(&model.forward_kinematics(&q)),
                    dynamic(&numeric.forward_kinematics(&q)),
                ),
                Method::LinkFrames => {
                    let stack = |frames: Vec<Matrix4<f64>>| {
                        let mut m = DMatrix::zeros(4 * frames.len(), 4);
                        for (i, f) in frames.iter().enumerate() {
                            m.view_mut((4 * i, 0), (4, 4)).copy_from(f);
                        }
                        m
                    };
                    (stack(model.link_frames(&q)), stack(numeric.link_frames(&q)))
                }
                Method::Jacobian => (model.jacobian(&q), numeric.jacobian(&q)),
                Method::ForwardKinematicsAndJacobian => {
                    let (pose, jacobian) = model.forward_kinematics_and_jacobian(&q);
                    residual.add(&dynamic(&pose), &dynamic(&numeric.forward_kinematics(&q)));
                    (jacobian, numeric.jacobian(&q))
                }
                Method::MassMatrix => (model.mass_matrix(&q), numeric.mass_matrix(&q)),
                Method::CoriolisMatrix => (
                    model.coriolis_matrix(&q, &qd),
                    numeric.coriolis_matrix(&q, &qd),
                ),
                Method::GravityTorques => (
                    column(&model.gravity_torques(&q)),
                    column(&numeric.gravity_torques(&q)),
                ),
                Method::InverseDynamics => (
                    column(&model.inverse_dynamics(&q, &qd, &qdd)),
                    column(&numeric.inverse_dynamics(&q, &qd, &qdd)),
                ),
                Method::ForwardDynamics => {
                    match (
                        model.forward_dynamics(&q, &qd, &tau),
                        numeric.forward_dynamics(&q, &qd, &tau),
                    ) {
                        (Some(a), Ok(b)) => (column(&a), column(&b)),
                        // Both say M is singular here: they agree.
                        (None, Err(_)) => (scalar(0.0), scalar(0.0)),
                        _ => (scalar(f64::NAN), scalar(0.0)),
                    }
                }
                Method::KineticEnergy => (
                    scalar(model.kinetic_energy(&q, &qd)),
                    scalar(numeric.kinetic_energy(&q, &qd)),
                ),
                Method::PotentialEnergy => (
                    scalar(model.potential_energy(&q)),
                    scalar(numeric.potential_energy(&q)),
                ),
                Method::JacobianDrift => (
                    column(&model.jacobian_drift(&q, &qd)),
                    column(&numeric.jacobian_drift(&q, &qd)),
                ),
                Method::FrictionTorques => (
                    column(&model.friction_torques(&qd)),
                    column(&numeric.friction_torques(&qd)),
                ),
                Method::Regressor => (
                    model.regressor(&q, &qd, &qdd),
                    numeric.regressor(&q, &qd, &qdd),
                ),
                Method::BaseRegressor => {
                    let base = model
                        .generated()
                        .base_parameters()
                        .expect("the command line has the base parameters");
                    (
                        model
                            .base_regressor(&q, &qd, &qdd)
                            .expect("the command line has the base parameters"),
                        numeric
                            .regressor(&q, &qd, &qdd)
                            .select_columns(&base.columns),
                    )
                }
                Method::InverseDynamicsWith => {
                    let beta = model
                        .generated()
                        .base_parameters()
                        .expect("the command line has the base parameters")
                        .to_base(&spec.parameters());
                    (
                        column(
                            &model
                                .inverse_dynamics_with(&q, &qd, &qdd, &beta)
                                .expect("the command line has the base parameters"),
                        ),
                        column(&numeric.inverse_dynamics(&q, &qd, &qdd)),
                    )
                }
                Method::GravityTorquesWith => (
                    column(
                        &model
                            .gravity_torques_with(&q, &own_base(model, spec))
                            .expect("the command line has the base parameters"),
                    ),
                    column(&numeric.gravity_torques(&q)),
                ),
                Method::MassMatrixWith => (
                    model
                        .mass_matrix_with(&q, &own_base(model, spec))
                        .expect("the command line has the base parameters"),
                    numeric.mass_matrix(&q),
                ),
                Method::InverseDynamicsDerivatives => {
                    let (dq, dqd) = model.inverse_dynamics_derivatives(&q, &qd, &qdd);
                    let (want_dq, want_dqd) = numeric.inverse_dynamics_derivatives(&q, &qd, &qdd);
                    residual.add(&dq, &want_dq);
                    (dqd, want_dqd)
                }
                Method::ForwardDynamicsDerivatives => {
                    match (
                        model.forward_dynamics_derivatives(&q, &qd, &tau),
                        numeric.forward_dynamics_derivatives(&q, &qd, &tau),
                    ) {
                        (Some((dq, dqd, inverse)), Ok((want_dq, want_dqd, want_inverse))) => {
                            residual.add(&dq, &want_dq);
                            residual.add(&dqd, &want_dqd);
                            (inverse, want_inverse)
                        }
                        // Both say M is singular here: they agree.
                        (None, Err(_)) => (scalar(0.0), scalar(0.0)),
                        _ => (scalar(f64::NAN), scalar(0.0)),
                    }
                }
                Method::ClosedFormIk
                | Method::ClosedFormPositionIk
                | Method::ClosedFormIkBranch
                | Method::ClosedFormPositionIkBranch => {
                    closed_form_residual(model, &numeric, *method, &q)
                }
            };
            residual.add(&got, &want);
        }
    }
    out
}

/// A closed form's residual at `q`: the numeric model's pose of every branch against the pose
/// of `q` (its position, for a position's closed form), as one column; NaN if no branch gives
/// `q` back (each joint within 1e-6 of it, up to a whole turn).
fn closed_form_residual(
    model: &SymbolicModel,
    numeric: &NumericModel,
    method: Method,
    q: &[f64],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let target = numeric.forward_kinematics(q);
    let position: Vector3<f64> = target.fixed_view::<3, 1>(0, 3).into_owned();
    let position_only = matches!(
        method,
        Method::ClosedFormPositionIk | Method::ClosedFormPositionIkBranch
    );
    // The one-branch methods, branch by branch.
    let one = |k: usize| {
        if position_only {
            model.closed_form_position_ik_branch(&position, k)
        } else {
            model.closed_form_ik_branch(&target, k)
        }
    };
    let branches: Vec<(usize, DVector<f64>)> = match method {
        Method::ClosedFormPositionIk => model.closed_form_position_ik(&position),
        Method::ClosedFormIk => model.closed_form_ik(&target),
        _ => Some((0..8).filter_map(|k| one(k).map(|b| (k, b))).collect()),
    }
    .expect("the method is emitted for this arm");
    let entries = |pose: &Matrix4<f64>| -> Vec<f64> {
        if position_only {
            pose.fixed_view::<3, 1>(0, 3).iter().copied().collect()
        } else {
            pose.fixed_view::<3, 4>(0, 0).iter().copied().collect()
        }
    };
    let turn = std::f64::consts::TAU;
    let gives_q = branches.iter().any(|(_, b)| {
        b.iter().zip(q).all(|(a, b)| {
            let d = (a - b).rem_euclid(turn);
            d.min(turn - d) < 1e-6
        })
    });
    if !gives_q {
        return (scalar(f64::NAN), scalar(0.0));
    }
    let (mut got, mut want) = (Vec::new(), Vec::new());
    for (_, b) in &branches {
        got.extend(entries(&numeric.forward_kinematics(b.as_slice())));
        want.extend(entries(&target));
    }
    let rows = got.len();
    (
        DMatrix::from_vec(rows, 1, got),
        DMatrix::from_vec(rows, 1, want),
    )
}
