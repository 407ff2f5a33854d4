//! Every property of `dh_verify::properties`, on every bundled robot (compiled code) and on
//! random robots (the IR evaluator): 1 to 8 joints, both conventions, prismatic joints,
//! physically valid inertias. 256 cases each by default; `PROPTEST_CASES` changes that.
//! A failure prints the minimal spec and state, to replay.

use dh_codegen::SymbolicModel;
use dh_generated::{
    Panda, Paper2R, Paper2RPointMass, Planar3R, Puma560, Puma560Motors, Stanford, TwoLink,
};
use dh_model::arbitrary::{robot_and_state, state};
use dh_model::nalgebra::SVector;
use dh_model::{BaseParameters, NumericModel, Robot};
use dh_verify::properties::{Compiled, Dynamics, check_state, rk4_energy_drift};
use proptest::prelude::*;

fn report(
    model: &dyn Dynamics,
    numeric: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<(), TestCaseError> {
    let r = check_state(model, numeric, q, qd, qdd);
    prop_assert!(r.checked >= 38, "only {} properties checked", r.checked);
    prop_assert!(r.ok(), "{:#?}", r.failures);
    Ok(())
}

fn compiled_properties<
    const N: usize,
    const P: usize,
    const B: usize,
    R: BaseParameters<N, P, B>,
>(
    robot: R,
) {
    let spec = robot.spec();
    let numeric = NumericModel::new(&spec).unwrap();
    assert_eq!(robot.parameters().as_slice(), spec.parameters().as_slice());
    let model = Compiled::<R, N, P, B>(robot);
    proptest!(|((q, qd, qdd) in state(&spec))| {
        report(&model, &numeric, &q, &qd, &qdd)?;
    });
}

#[test]
fn paper_2r_properties() {
    compiled_properties(Paper2R);
}
#[test]
fn paper_2r_point_mass_properties() {
    compiled_properties(Paper2RPointMass);
}
#[test]
fn twolink_properties() {
    compiled_properties(TwoLink);
}
#[test]
fn planar_3r_properties() {
    compiled_properties(Planar3R);
}
#[test]
fn puma560_properties() {
    compiled_properties(Puma560);
}
#[test]
fn puma560_motors_properties() {
    compiled_properties(Puma560Motors);
}
#[test]
fn stanford_properties() {
    compiled_properties(Stanford);
}
#[test]
fn panda_properties() {
    compiled_properties(Panda);
}

// The random robots as two tests of half proptest's number of cases each, drawn independently:
// as many robots as one test would check, on two threads of the test harness instead of one.
proptest! {
    #![proptest_config(ProptestConfig::with_cases(ProptestConfig::default().cases.div_ceil(2)))]
    #[test]
    fn random_robot_properties((spec, (q, qd, qdd)) in robot_and_state(1..=8)) {
        let numeric = NumericModel::new(&spec).unwrap();
        report(&SymbolicModel::new(&spec).expect("a valid spec"), &numeric, &q, &qd, &qdd)?;
    }

    #[test]
    fn more_random_robot_properties((spec, (q, qd, qdd)) in robot_and_state(1..=8)) {
        let numeric = NumericModel::new(&spec).unwrap();
        report(&SymbolicModel::new(&spec).expect("a valid spec"), &numeric, &q, &qd, &qdd)?;
    }
}

/// RK4's energy error falls as h⁴: halving the step divides the drift by about 16.
///
/// The step starts at 4 ms and is halved while the largest energy error of a half-second run
/// exceeds 1e-7 of the energy scale, down to 1/8 ms: a robot with light links moves fast, and
/// the h⁴ law only holds once the step resolves its motion. Wrong dynamics do not conserve
/// energy at any step, so they fail here. Below 1e-11 of the scale, round-off decides and
/// the ratio is not checked.
fn energy_is_conserved_to_the_integrators_order(
    model: &dyn Dynamics,
    q: &[f64],
    qd: &[f64],
    scale: f64,
) {
    let drift = |h: f64| rk4_energy_drift(model, q, qd, 0.5, h).expect("M stays positive definite");
    let (mut h, mut coarse) = (4e-3, drift(4e-3));
    while coarse > 1e-7 * scale && h > 1.25e-4 {
        h /= 2.0;
        coarse = drift(h);
    }
    assert!(
        coarse <= 1e-7 * scale,
        "drift {coarse:e} at h = {h:e} (energy scale {scale:e})"
    );
    let fine = drift(h / 2.0);
    if coarse > 1e-11 * scale {
        assert!(
            coarse / fine > 8.0,
            "drift {coarse:e} at h = {h:e} -> {fine:e} at h/2: not fourth order"
        );
    }
}

#[test]
fn passive_motion_conserves_energy() {
    fn run<const N: usize, const P: usize, const B: usize, R: BaseParameters<N, P, B>>(robot: R) {
        let q: Vec<f64> = (0..N).map(|i| 0.3 + 0.2 * i as f64).collect();
        let qd: Vec<f64> = (0..N).map(|i| 0.5 - 0.15 * i as f64).collect();
        let model = Compiled::<R, N, P, B>(robot);
        let scale = model.kinetic_energy(&q, &qd).abs() + model.potential_energy(&q).abs() + 1e-3;
        energy_is_conserved_to_the_integrators_order(&model, &q, &qd, scale);
    }
    run(Paper2R);
    run(TwoLink);
    run(Planar3R);
    run(Puma560);
    run(Stanford);
    run(Panda);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(ProptestConfig::default().cases / 16))]
    #[test]
    fn passive_motion_of_random_robots_conserves_energy((spec, (q, qd, _)) in robot_and_state(1..=4)) {
        let model = SymbolicModel::new(&spec).expect("a valid spec");
        let scale = model.kinetic_energy(&q, &qd).abs() + model.potential_energy(&q).abs() + 1e-3;
        energy_is_conserved_to_the_integrators_order(&model, &q, &qd, scale);
    }
}

/// f32 code agrees with f64 within what f32's precision allows for each quantity.
#[test]
fn f32_agrees_with_f64() {
    fn run<const N: usize, const P: usize, const B: usize, R: BaseParameters<N, P, B>>(robot: R) {
        let q = SVector::<f64, N>::from_fn(|i, _| 0.4 - 0.3 * i as f64);
        let qd = SVector::<f64, N>::from_fn(|i, _| 0.8 - 0.2 * i as f64);
        let qdd = SVector::<f64, N>::from_fn(|i, _| -0.6 + 0.25 * i as f64);
        let f = |v: &SVector<f64, N>| v.map(|x| x as f32);
        let tol = |x: f64| 1e-4 * x.max(1.0);
        let m64 = robot.mass_matrix(&q);
        let m32 = robot.mass_matrix(&f(&q)).map(f64::from);
        assert!((m64 - m32).amax() <= tol(m64.amax()), "{}: M", R::NAME);
        let t64 = robot.inverse_dynamics(&q, &qd, &qdd);
        let t32 = robot
            .inverse_dynamics(&f(&q), &f(&qd), &f(&qdd))
            .map(f64::from);
        assert!((t64 - t32).amax() <= tol(t64.amax()), "{}: tau", R::NAME);
        let c64 = robot.coriolis_matrix(&q, &qd);
        let c32 = robot.coriolis_matrix(&f(&q), &f(&qd)).map(f64::from);
        assert!((c64 - c32).amax() <= tol(c64.amax()), "{}: C", R::NAME);
        let (p64, j64) = robot.forward_kinematics_and_jacobian(&q);
        let (p32, j32) = robot.forward_kinematics_and_jacobian(&f(&q));
        assert!(
            (p64 - p32.map(f64::from)).amax() <= tol(1.0),
            "{}: FK",
            R::NAME
        );
        assert!(
            (j64 - j32.map(f64::from)).amax() <= tol(j64.amax()),
            "{}: J",
            R::NAME
        );
        let a64 = robot.forward_dynamics(&q, &qd, &t64).unwrap();
        let a32 = robot
            .forward_dynamics(&f(&q), &f(&qd), &f(&t64))
            .unwrap()
            .map(f64::from);
        // Solving with M loses about cond(M) of f32's precision.
        let eig = dh_model::nalgebra::DMatrix::from_column_slice(N, N, m64.as_slice())
            .symmetric_eigenvalues();
        let cond = eig.max() / eig.min();
        assert!(
            (a64 - a32).amax() <= 1e-6 * cond * a64.amax().max(1.0),
            "{}: qdd (cond {cond:e})",
            R::NAME
        );
    }
    run(Paper2R);
    run(TwoLink);
    run(Planar3R);
    run(Puma560);
    run(Stanford);
    run(Panda);
}

/// `J̇ q̇` of the compiled code against dual numbers through its own Jacobian: the dual part
/// of `J(q + ε q̇) q̇` is exactly `J̇ q̇`, so the two agree to rounding.
fn drift_against_dual_numbers<const N: usize, R: Robot<N>>(robot: R) {
    use num_dual::Dual64;
    let spec = robot.spec();
    proptest!(|((q, qd, _qdd) in state(&spec))| {
        let qv = SVector::<f64, N>::from_column_slice(&q);
        let qdv = SVector::<f64, N>::from_column_slice(&qd);
        let drift = robot.jacobian_drift(&qv, &qdv);
        let dual = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], qd[i]));
        let jacobian_rate = robot.jacobian(&dual).map(|x| x.eps);
        let want = jacobian_rate * qdv;
        let scale = want.amax().max(robot.jacobian(&qv).amax() * qdv.amax() * qdv.amax()).max(1e-9);
        prop_assert!(dh_model::numeric::max_abs(&(drift - want)) <= 1e-12 * scale, "{drift} vs {want}");
    });
}

#[test]
fn jacobian_drift_is_the_jacobian_rate_times_velocity() {
    drift_against_dual_numbers(Paper2R);
    drift_against_dual_numbers(TwoLink);
    drift_against_dual_numbers(Planar3R);
    drift_against_dual_numbers(Puma560);
    drift_against_dual_numbers(Stanford);
    drift_against_dual_numbers(Panda);
}
