//! The URDFs through `#[derive(DhRobot)]`'s `urdf` key: the compiled code against Pinocchio's
//! values, to 1e-9 of each quantity's scale.

use dh_derive::DhRobot;
use dh_model::Robot;
use dh_model::nalgebra::{DMatrix, SVector};
use serde_json::Value;

#[derive(DhRobot)]
#[dh(urdf = "tests/data/ur5_robot.urdf", tip = "tool0")]
struct Ur5;

#[derive(DhRobot)]
#[dh(
    urdf = "tests/data/panda.urdf",
    tip = "panda_hand_tcp",
    convention = "standard"
)]
struct Panda;

#[derive(DhRobot)]
#[dh(urdf = "tests/data/so101.urdf", tip = "gripper_frame_link", gravity = [0.0, 0.0, -9.81])]
struct So101;

#[path = "../../model/tests/common/mod.rs"]
mod common;
use common::{matrix, vector};

#[track_caller]
fn close(what: &str, got: &[f64], rows: usize, want: &DMatrix<f64>) {
    // nalgebra stores columns.
    let got = DMatrix::from_column_slice(rows, got.len() / rows, got);
    let scale = want.iter().fold(1e-3_f64, |a, b| a.max(b.abs()));
    let err = (&got - want).amax();
    assert!(
        err <= 1e-9 * scale,
        "{what}: error {err:e}\n got {got}\nwant {want}"
    );
}

fn check<R: Robot<N>, const N: usize>(robot: &R, name: &str) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/urdf_reference.json"
    );
    let data: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for (k, s) in data[name]["states"].as_array().unwrap().iter().enumerate() {
        let at = format!("{name} state {k}");
        let v = |key: &str| SVector::<f64, N>::from_vec(vector(&s[key]));
        let (q, qd, qdd) = (v("q"), v("qd"), v("qdd"));
        let (t, j) = robot.forward_kinematics_and_jacobian(&q);
        close(&format!("{at} T"), t.as_slice(), 4, &matrix(&s["T"]));
        close(&format!("{at} J0"), j.as_slice(), 6, &matrix(&s["J0"]));
        close(
            &format!("{at} M"),
            robot.mass_matrix(&q).as_slice(),
            N,
            &matrix(&s["M"]),
        );
        let g = DMatrix::from_column_slice(N, 1, &vector(&s["G"]));
        close(
            &format!("{at} G"),
            robot.gravity_torques(&q).as_slice(),
            N,
            &g,
        );
        let rigid = robot.inverse_dynamics(&q, &qd, &qdd) - robot.friction_torques(&qd);
        let tau = DMatrix::from_column_slice(N, 1, &vector(&s["tau"]));
        close(&format!("{at} tau"), rigid.as_slice(), N, &tau);
    }
}

#[test]
fn derived_from_urdf_the_compiled_robots_match_pinocchio() {
    check(&Ur5, "ur5");
    check(&Panda, "panda");
    check(&So101, "so101");
    assert_eq!(Panda.spec().convention, dh_model::Convention::Standard);
}
