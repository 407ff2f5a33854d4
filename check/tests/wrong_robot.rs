//! The check must fail on wrong code, and say where: a hand-written robot that is the paper's
//! 2R arm (gravity in its plane) with one term off (joint 2's gravity torque 1% too large).

use dh_check::{Config, assert_robot_holds, check, properties::CompiledRobot};
use dh_generated::Paper2R;
use dh_model::nalgebra::{Matrix4, RealField, SMatrix, SVector, convert};
use dh_model::{Robot, RobotSpec};

struct WrongArm;

impl Robot<2> for WrongArm {
    const NAME: &'static str = "wrong-arm";
    fn spec(&self) -> RobotSpec {
        Paper2R.spec()
    }
    fn forward_kinematics<T: RealField + Copy>(&self, q: &SVector<T, 2>) -> Matrix4<T> {
        Paper2R.forward_kinematics(q)
    }
    fn link_frames<T: RealField + Copy>(&self, q: &SVector<T, 2>) -> [Matrix4<T>; 2] {
        Paper2R.link_frames(q)
    }
    fn jacobian<T: RealField + Copy>(&self, q: &SVector<T, 2>) -> SMatrix<T, 6, 2> {
        Paper2R.jacobian(q)
    }
    fn forward_kinematics_and_jacobian<T: RealField + Copy>(
        &self,
        q: &SVector<T, 2>,
    ) -> (Matrix4<T>, SMatrix<T, 6, 2>) {
        Paper2R.forward_kinematics_and_jacobian(q)
    }
    fn mass_matrix<T: RealField + Copy>(&self, q: &SVector<T, 2>) -> SMatrix<T, 2, 2> {
        Paper2R.mass_matrix(q)
    }
    fn coriolis_matrix<T: RealField + Copy>(
        &self,
        q: &SVector<T, 2>,
        qd: &SVector<T, 2>,
    ) -> SMatrix<T, 2, 2> {
        Paper2R.coriolis_matrix(q, qd)
    }
    /// The one term off.
    fn gravity_torques<T: RealField + Copy>(&self, q: &SVector<T, 2>) -> SVector<T, 2> {
        let mut g = Paper2R.gravity_torques(q);
        g[1] *= convert::<f64, T>(1.01);
        g
    }
    fn inverse_dynamics<T: RealField + Copy>(
        &self,
        q: &SVector<T, 2>,
        qd: &SVector<T, 2>,
        qdd: &SVector<T, 2>,
    ) -> SVector<T, 2> {
        Paper2R.inverse_dynamics(q, qd, qdd)
    }
    fn forward_dynamics<T: RealField + Copy>(
        &self,
        q: &SVector<T, 2>,
        qd: &SVector<T, 2>,
        tau: &SVector<T, 2>,
    ) -> Option<SVector<T, 2>> {
        Paper2R.forward_dynamics(q, qd, tau)
    }
    fn kinetic_energy<T: RealField + Copy>(&self, q: &SVector<T, 2>, qd: &SVector<T, 2>) -> T {
        Paper2R.kinetic_energy(q, qd)
    }
    fn potential_energy<T: RealField + Copy>(&self, q: &SVector<T, 2>) -> T {
        Paper2R.potential_energy(q)
    }
    fn jacobian_drift<T: RealField + Copy>(
        &self,
        q: &SVector<T, 2>,
        qd: &SVector<T, 2>,
    ) -> SVector<T, 6> {
        Paper2R.jacobian_drift(q, qd)
    }
    fn friction_torques<T: RealField + Copy>(&self, qd: &SVector<T, 2>) -> SVector<T, 2> {
        Paper2R.friction_torques(qd)
    }
}

fn config() -> Config {
    Config {
        cases: 32,
        ..Config::default()
    }
}

#[test]
fn the_wrong_term_fails_and_the_failure_names_it_with_values_and_a_replay() {
    let failure = check(
        &CompiledRobot::<_, 2>(WrongArm),
        &WrongArm.spec(),
        &config(),
    )
    .expect_err("a wrong gravity torque must not pass");
    let names: Vec<&str> = failure.failures.iter().map(|(p, _)| *p).collect();
    assert!(names.contains(&"G equals the numeric G"), "{names:?}");
    assert!(
        names.contains(&"G is the gradient of the potential energy"),
        "{names:?}"
    );
    // The properties that do not read G still hold: only G's own and its sum with M, C, F fail.
    assert_eq!(names.len(), 3, "{names:?}");
    assert!(
        names.contains(&"inverse dynamics equals M qdd + C qd + G + F"),
        "{names:?}"
    );
    let text = failure.to_string();
    for says in [
        "failed at the state (shrunk)",
        "q   = [",
        "code under test:",
        "reference:",
        "difference:",
        "replay: DH_CHECK_STATE='q=[",
    ] {
        assert!(text.contains(says), "`{says}` not in\n{text}");
    }
    // The state printed is the one replayed.
    let (q, qd, qdd) = &failure.state;
    assert!(
        text.contains(&format!("q={q:?};qd={qd:?};qdd={qdd:?}")),
        "{text}"
    );
}

#[test]
#[should_panic(expected = "G equals the numeric G")]
fn assert_robot_holds_panics_with_the_failure() {
    assert_robot_holds(WrongArm, &config());
}

#[test]
fn the_right_robot_passes_every_property() {
    let summary = check(&CompiledRobot::<_, 2>(Paper2R), &Paper2R.spec(), &config()).unwrap();
    assert_eq!(summary.cases, 32);
    assert!(summary.properties >= 25, "{summary:?}");
    dh_check::assert_parameters_hold(Paper2R, &config());
    dh_check::assert_base_parameters_hold(Paper2R, &config());
}

/// `Config::default()` takes its number of states from `PROPTEST_CASES`, and `DH_CHECK_STATE`
/// checks the one state it names: both read in a child run of this test binary, so that the
/// environment of the other tests is not touched.
#[test]
fn the_environment_sets_the_cases_and_replays_a_state() {
    if std::env::var_os("DH_CHECK_CHILD").is_some() {
        assert_eq!(Config::default().cases, 7);
        let failure = check(
            &CompiledRobot::<_, 2>(WrongArm),
            &WrongArm.spec(),
            &config(),
        )
        .expect_err("the replayed state fails");
        assert_eq!(
            failure.state,
            (vec![0.3, -0.2], vec![0.0, 1.0], vec![0.5, 0.0])
        );
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "the_environment_sets_the_cases_and_replays_a_state",
        ])
        .env("DH_CHECK_CHILD", "1")
        .env("PROPTEST_CASES", "7")
        .env(
            dh_check::REPLAY,
            "q=[0.3, -0.2];qd=[0.0, 1.0];qdd=[0.5, 0.0]",
        )
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("1 passed"),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
