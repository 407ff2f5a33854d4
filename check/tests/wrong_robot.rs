//! The check must fail on wrong code, and say where: a hand-written robot that is the paper's
//! 2R arm (gravity in its plane) with one term off (joint 2's gravity torque 1% too large, or
//! one entry of `∂τ/∂q̇` off by 1e-3).

use dh_check::{Config, assert_robot_holds, check, properties::CompiledRobot};
use dh_generated::Paper2R;
use dh_model::nalgebra::{Matrix4, RealField, SMatrix, SVector, convert};
use dh_model::{Robot, RobotSpec};

/// Which term is off.
#[derive(Clone, Copy, PartialEq)]
enum Fault {
    /// Joint 2's gravity torque, 1% too large.
    Gravity,
    /// `∂τ₂/∂q̇₁`, 1e-3 too large.
    VelocityDerivative,
}

struct WrongArm(Fault);

/// The arm whose gravity torque is off.
const WRONG_GRAVITY: WrongArm = WrongArm(Fault::Gravity);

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
        if self.0 == Fault::Gravity {
            g[1] *= convert::<f64, T>(1.01);
        }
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
    fn inverse_dynamics_derivatives<T: RealField + Copy>(
        &self,
        q: &SVector<T, 2>,
        qd: &SVector<T, 2>,
        qdd: &SVector<T, 2>,
    ) -> (SMatrix<T, 2, 2>, SMatrix<T, 2, 2>) {
        let (dq, mut dqd) = Paper2R.inverse_dynamics_derivatives(q, qd, qdd);
        if self.0 == Fault::VelocityDerivative {
            dqd[(1, 0)] += convert::<f64, T>(1e-3);
        }
        (dq, dqd)
    }
    fn forward_dynamics_derivatives<T: RealField + Copy>(
        &self,
        q: &SVector<T, 2>,
        qd: &SVector<T, 2>,
        tau: &SVector<T, 2>,
    ) -> Option<(SMatrix<T, 2, 2>, SMatrix<T, 2, 2>, SMatrix<T, 2, 2>)> {
        Paper2R.forward_dynamics_derivatives(q, qd, tau)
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
        &CompiledRobot::<_, 2>(WRONG_GRAVITY),
        &WRONG_GRAVITY.spec(),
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
fn a_wrong_derivative_fails_its_own_properties_and_no_other() {
    let arm = WrongArm(Fault::VelocityDerivative);
    let failure = check(&CompiledRobot::<_, 2>(arm), &Paper2R.spec(), &config())
        .expect_err("a wrong ∂τ/∂q̇ must not pass");
    let names: Vec<&str> = failure.failures.iter().map(|(p, _)| *p).collect();
    for wanted in [
        "∂τ/∂q̇ equals the numeric model's central differences",
        "∂q̈/∂q̇ equals −M⁻¹ ∂τ/∂q̇",
    ] {
        assert!(names.contains(&wanted), "{wanted}: {names:?}");
    }
    assert!(
        names
            .iter()
            .all(|n| n.contains("∂τ/∂q̇") || n.contains("(∂τ/∂q̇)")),
        "{names:?}"
    );
}

#[test]
#[should_panic(expected = "G equals the numeric G")]
fn assert_robot_holds_panics_with_the_failure() {
    assert_robot_holds(WRONG_GRAVITY, &config());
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
            &CompiledRobot::<_, 2>(WRONG_GRAVITY),
            &WRONG_GRAVITY.spec(),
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
