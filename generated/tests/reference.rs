//! The compiled, derived robots against the reference data (Robotics Toolbox, cross-checked
//! with Pinocchio) to 1e-9, and the paper's arm as declared by attributes against its TOML.

use dh_generated::{Panda, Paper2R, Puma560, Stanford, TwoLink};
use dh_model::nalgebra::{DMatrix, SVector};
use dh_model::{NumericModel, Robot, RobotSpec};
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../model/tests/data/rtb_reference.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(vector).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

#[track_caller]
fn close(what: &str, got: DMatrix<f64>, want: &DMatrix<f64>) {
    let scale = want.iter().fold(1e-3_f64, |a, b| a.max(b.abs()));
    let err = (&got - want).amax();
    assert!(
        err <= 1e-9 * scale,
        "{what}: error {err:e}\n got {got}\nwant {want}"
    );
}

fn dm<const R: usize, const C: usize>(m: dh_model::nalgebra::SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

fn check<const N: usize, R: Robot<N>>(robot: R, name: &str) -> usize {
    let data = reference();
    let states = data[name]["states"].as_array().unwrap();
    for (k, s) in states.iter().enumerate() {
        let at = format!("{name} state {k}");
        let q = SVector::<f64, N>::from_vec(vector(&s["q"]));
        let qd = SVector::<f64, N>::from_vec(vector(&s["qd"]));
        let qdd = SVector::<f64, N>::from_vec(vector(&s["qdd"]));
        close(
            &format!("{at} T"),
            dm(robot.forward_kinematics(&q)),
            &matrix(&s["T"]),
        );
        close(
            &format!("{at} J0"),
            dm(robot.jacobian(&q)),
            &matrix(&s["J0"]),
        );
        let (pose, jac) = robot.forward_kinematics_and_jacobian(&q);
        close(&format!("{at} T (with J)"), dm(pose), &matrix(&s["T"]));
        close(&format!("{at} J0 (with T)"), dm(jac), &matrix(&s["J0"]));
        close(
            &format!("{at} M"),
            dm(robot.mass_matrix(&q)),
            &matrix(&s["M"]),
        );
        close(
            &format!("{at} C"),
            dm(robot.coriolis_matrix(&q, &qd)),
            &matrix(&s["C"]),
        );
        let g = DMatrix::from_column_slice(N, 1, &vector(&s["G"]));
        close(&format!("{at} G"), dm(robot.gravity_torques(&q)), &g);
        let tau = DMatrix::from_column_slice(N, 1, &vector(&s["tau"]));
        close(
            &format!("{at} tau"),
            dm(robot.inverse_dynamics(&q, &qd, &qdd)),
            &tau,
        );
        let tau_v = SVector::<f64, N>::from_column_slice(tau.as_slice());
        let back = robot
            .forward_dynamics(&q, &qd, &tau_v)
            .expect("M positive definite");
        assert!(
            (back - qdd).amax() <= 1e-7 * qdd.amax().max(1.0),
            "{at} forward dynamics"
        );
        // Each function is compacted on its own, so the two may round differently.
        let last = robot.link_frames(&q)[N - 1];
        assert!(
            (last - robot.forward_kinematics(&q)).amax() < 1e-14,
            "{at} frames"
        );
    }
    states.len()
}

/// Both instances of every generated function: the one `dh_model::__private::dispatch` (dh-runtime)
/// picks here (fused, where the processor has AVX2 and FMA and the build does not assume them), and
/// the one the build targets. The only test of this binary that sets the switch; the others pass
/// with either instance.
#[test]
fn derived_robots_match_the_reference_data_in_both_instances() {
    let dispatched = dh_model::dispatches::<f64>();
    let q = SVector::<f64, 7>::from_fn(|i, _| 0.4 * i as f64 - 1.1);
    let qd = SVector::<f64, 7>::from_fn(|i, _| 0.7 - 0.3 * i as f64);
    let fused_c = Panda.coriolis_matrix(&q, &qd);
    for on in [false, true] {
        dh_model::set_dispatch(on);
        let checked = check(TwoLink, "TwoLink")
            + check(Puma560, "Puma560")
            + check(Stanford, "Stanford")
            + check(Panda, "Panda");
        assert_eq!(checked, 32);
    }
    // The instances are really two: where one fuses and the other does not, the Panda's
    // Coriolis matrix (over a thousand products) differs in some bits.
    dh_model::set_dispatch(false);
    let plain_c = Panda.coriolis_matrix(&q, &qd);
    dh_model::set_dispatch(true);
    let differ = fused_c
        .iter()
        .zip(plain_c.iter())
        .filter(|(a, b)| a.to_bits() != b.to_bits())
        .count();
    assert_eq!(differ > 0, dispatched, "{differ} entries differ");
}

#[test]
fn energies_match_the_numeric_model() {
    let model = NumericModel::new(&Panda.spec()).unwrap();
    let q = SVector::<f64, 7>::from_fn(|i, _| 0.2 * i as f64 - 0.5);
    let qd = SVector::<f64, 7>::from_fn(|i, _| 0.9 - 0.25 * i as f64);
    let t = Panda.kinetic_energy(&q, &qd);
    let u = Panda.potential_energy(&q);
    assert!((t - model.kinetic_energy(q.as_slice(), qd.as_slice())).abs() < 1e-12);
    assert!((u - model.potential_energy(q.as_slice())).abs() < 1e-12);
}

#[test]
fn the_attribute_spelling_equals_the_toml_spelling() {
    let from_file =
        RobotSpec::from_toml_file(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/paper-2r.toml"))
            .unwrap();
    assert_eq!(Paper2R.spec(), from_file);
    assert_eq!(<Paper2R as Robot<2>>::NAME, "paper-2r");
}
