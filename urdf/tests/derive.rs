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

/// The UR5 in the standard convention too: the closed form must not depend on which DH rows
/// describe the same axes.
#[derive(DhRobot)]
#[dh(
    urdf = "tests/data/ur5_robot.urdf",
    tip = "tool0",
    convention = "standard"
)]
struct Ur5Standard;

/// The largest difference of two joint vectors' angles, each up to a whole turn.
fn angle_gap(a: &[f64], b: &[f64]) -> f64 {
    let turn = std::f64::consts::TAU;
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y).rem_euclid(turn);
            d.min(turn - d)
        })
        .fold(0.0, f64::max)
}

/// The UR5's closed form (three parallel axes) at Pinocchio's poses: the reference joint values
/// are one of the branches, and every branch's pose is Pinocchio's to 1e-12.
fn closed_form_at_pinocchio_poses<R: dh_model::ClosedFormIk<6>>(robot: &R) {
    assert!(
        R::STRUCTURE.starts_with("three parallel axes"),
        "{}",
        R::STRUCTURE
    );
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/urdf_reference.json"
    );
    let data: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for (k, s) in data["ur5"]["states"].as_array().unwrap().iter().enumerate() {
        let q = vector(&s["q"]);
        let t = matrix(&s["T"]);
        let pose = dh_model::nalgebra::Matrix4::from_fn(|i, j| t[(i, j)]);
        let branches = robot.closed_form_ik(&pose);
        assert!(!branches.is_empty(), "state {k}: no branch");
        for (b, solution) in branches.iter() {
            let err = (robot.forward_kinematics(solution) - pose).abs().max();
            assert!(err <= 1e-12, "state {k}: branch {b} off by {err:e}");
        }
        let nearest = branches
            .as_slice()
            .iter()
            .map(|b| angle_gap(b.as_slice(), &q))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-9,
            "state {k}: q = {q:?} not a branch: {branches:?}"
        );
    }
    // And random joint values: every branch reaches their pose.
    for k in 0..1000u64 {
        let q = SVector::<f64, 6>::from_fn(|i, _| {
            let x = ((k * 6 + i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 11) as f64;
            (x / (1u64 << 53) as f64) * 6.0 - 3.0
        });
        let nearest = nearest_branch(robot, &q, 6);
        assert!(nearest < 1e-9, "case {k}: q = {q} not a branch");
    }
}

/// The closed form's branches for the pose of `q`, each reaching it to 1e-12; the largest gap
/// to `q` of the nearest one over its first `joints` joints.
fn nearest_branch<R: dh_model::ClosedFormIk<6>>(
    robot: &R,
    q: &SVector<f64, 6>,
    joints: usize,
) -> f64 {
    let pose = robot.forward_kinematics(q);
    let branches = robot.closed_form_ik(&pose);
    for (b, solution) in branches.iter() {
        let err = (robot.forward_kinematics(solution) - pose).abs().max();
        assert!(err <= 1e-12, "q = {q}: branch {b} off by {err:e}");
    }
    branches
        .as_slice()
        .iter()
        .map(|b| angle_gap(&b.as_slice()[..joints], &q.as_slice()[..joints]))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_ur5s_closed_form_reaches_pinocchios_poses() {
    closed_form_at_pinocchio_poses(&Ur5);
    closed_form_at_pinocchio_poses(&Ur5Standard);
}

/// The UR5's upright home pose `[0, −π/2, 0, −π/2, 0, 0]` (its wrist at its singularity, its
/// elbow stretched with the wrist's offset in line, its wrist centre where its two shoulders
/// meet), and targets with the elbow stretched or folded and the wrist at or near its
/// singularity, through the compiled closed form: each gets a branch of its own shoulder
/// (to 10⁻⁶, which is all the meeting shoulders fix), every branch reaching the pose to 1e-12.
/// The home pose got no branch before the closed form leaned at the end of the reach.
fn closed_form_at_the_ends_of_the_reach<R: dh_model::ClosedFormIk<6>>(robot: &R) {
    use std::f64::consts::PI;
    let mut targets = vec![[0.0, -PI / 2.0, 0.0, -PI / 2.0, 0.0, 0.0]];
    for k in 0..240u64 {
        let r = |i: u64| {
            let x = ((k * 6 + i).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 11) as f64;
            (x / (1u64 << 53) as f64) * 6.0 - 3.0
        };
        let q3 = if k % 2 == 0 { 0.0 } else { PI };
        let q5 = [0.0, 1e-12, 1e-8, 1e-5, PI][(k / 2 % 5) as usize];
        targets.push([r(0), r(1), q3, r(3), q5, r(5)]);
    }
    for q in &targets {
        let q = SVector::<f64, 6>::from_column_slice(q);
        let nearest = nearest_branch(robot, &q, 1);
        assert!(nearest < 1e-6, "q = {q}: no branch of its shoulder");
    }
}

#[test]
fn the_ur5s_closed_form_reaches_its_home_pose_and_its_stretched_singular_poses() {
    closed_form_at_the_ends_of_the_reach(&Ur5);
    closed_form_at_the_ends_of_the_reach(&Ur5Standard);
}

/// The same in `f32`, where the closed form's leans at the wrist's singularity take `f32`'s
/// rounding as theirs ([`dh_model::__private::Value::rounding_constant`]): targets at the
/// singularity (`q₅ = 0`, with the elbow anywhere, stretched or folded, or stretched with the
/// offset in line as in the home pose) and near it each get a branch of their own shoulder (to
/// 10⁻³), every branch reaching the `f64` pose to 1e-4. With `f64`'s leans, 128 of these 601
/// targets got no branch, 7 more none of their own shoulder, and one a branch more than 1e-4
/// off the pose.
#[test]
fn the_ur5s_closed_form_in_f32_keeps_its_branches_at_the_wrists_singularity() {
    use dh_model::ClosedFormIk;
    use dh_model::nalgebra::Matrix4;
    use std::f64::consts::PI;
    let mut targets = vec![[0.0, -PI / 2.0, 0.0, -PI / 2.0, 0.0, 0.0]];
    for k in 0..600u64 {
        let r = |i: u64| {
            let x = ((k * 6 + i).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 11) as f64;
            (x / (1u64 << 53) as f64) * 6.0 - 3.0
        };
        let (q3, q4) = match k % 4 {
            0 => (r(2), r(3)),
            1 => (0.0, r(3)),
            2 => (PI, r(3)),
            _ => (0.0, -PI / 2.0),
        };
        let q5 = [0.0, PI, 1e-6, 1e-3][(k / 4 % 4) as usize];
        targets.push([r(0), r(1), q3, q4, q5, r(5)]);
    }
    for q in &targets {
        let q = SVector::<f64, 6>::from_column_slice(q);
        let pose = Ur5.forward_kinematics(&q);
        let pose32: Matrix4<f32> = pose.map(|x| x as f32);
        let branches = Ur5.closed_form_ik(&pose32);
        let mut own = false;
        for (b, solution) in branches.iter() {
            let solution = solution.map(f64::from);
            let err = (Ur5.forward_kinematics(&solution) - pose).abs().max();
            assert!(err <= 1e-4, "q = {q}: branch {b} off by {err:e}");
            own |= angle_gap(&solution.as_slice()[..1], &q.as_slice()[..1]) < 1e-3;
        }
        assert!(own, "q = {q}: no branch of its shoulder: {branches:?}");
    }
}
