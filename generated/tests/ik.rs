//! Numeric inverse kinematics on the bundled arms: random joint values within the limits, their
//! pose by the generated forward kinematics, solved back from the zero configuration; the
//! solution's own pose must be the target's to 1e-9 m and 1e-9 rad. Unreachable targets must
//! be errors.

use dh_generated::{
    Panda, Paper2R, Paper2RPointMass, Planar3R, Puma560, Puma560Motors, Stanford, TwoLink,
};
use dh_model::ik::{IkError, IkOptions, IkTarget, solve};
use dh_model::nalgebra::{Matrix3, SVector, Vector3};
use dh_model::{JointKind, Robot};

/// The angle between two rotations from the Frobenius norm of their difference,
/// `|R - R'| = 2√2 sin(θ/2)`: precise for small angles, unlike the trace's `acos`.
fn turn(r: &Matrix3<f64>, rt: &Matrix3<f64>) -> f64 {
    2.0 * ((r - rt).norm() / (2.0 * 2f64.sqrt())).min(1.0).asin()
}

/// A deterministic sequence in [0, 1).
fn uniform(k: u64) -> f64 {
    let mut z = k
        .wrapping_mul(0x9e37_79b9_7f4a_7c15)
        .wrapping_add(0x1234_5678);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

fn random_q<R: Robot<N>, const N: usize>(robot: &R, k: u64) -> SVector<f64, N> {
    let spec = robot.spec();
    SVector::from_fn(|i, _| {
        let (lo, hi) = spec.links[i].limits.unwrap_or(match spec.links[i].joint {
            JointKind::Revolute => (-3.0, 3.0),
            JointKind::Prismatic => (0.0, 0.5),
        });
        lo + (hi - lo) * uniform(k * 31 + i as u64)
    })
}

/// Solves `cases` random poses; returns how many failed.
fn round_trips<R: Robot<N>, const N: usize>(robot: &R, cases: u64, position_only: bool) -> usize {
    let mut failed = 0;
    for k in 0..cases {
        let want = robot.forward_kinematics(&random_q(robot, k));
        let target = if position_only {
            IkTarget::Position(want.fixed_view::<3, 1>(0, 3).into_owned())
        } else {
            IkTarget::Pose(want)
        };
        match solve(robot, &target, &SVector::zeros(), &IkOptions::default()) {
            Ok(s) => {
                let got = robot.forward_kinematics(&s.q);
                let dp = (got.fixed_view::<3, 1>(0, 3) - want.fixed_view::<3, 1>(0, 3)).norm();
                assert!(dp <= 1e-9, "{}: case {k}: position off by {dp:e}", R::NAME);
                if !position_only {
                    let r: Matrix3<f64> = got.fixed_view::<3, 3>(0, 0).into_owned();
                    let rt: Matrix3<f64> = want.fixed_view::<3, 3>(0, 0).into_owned();
                    let angle = turn(&r, &rt);
                    assert!(angle <= 1e-9, "{}: case {k}: turned by {angle:e}", R::NAME);
                }
                let spec = robot.spec();
                for (i, l) in spec.links.iter().enumerate() {
                    if let Some((lo, hi)) = l.limits {
                        assert!(
                            s.q[i] >= lo && s.q[i] <= hi,
                            "{}: joint {i} out of its limits",
                            R::NAME
                        );
                    }
                }
            }
            Err(e) => {
                eprintln!("{}: case {k}: {e}", R::NAME);
                failed += 1
            }
        }
    }
    failed
}

#[test]
fn random_reachable_poses_are_solved_within_the_limits() {
    let cases = 200;
    for (name, failed) in [
        ("puma560", round_trips(&Puma560, cases, false)),
        ("panda", round_trips(&Panda, cases, false)),
        ("stanford", round_trips(&Stanford, cases, false)),
        ("puma560 position", round_trips(&Puma560, cases, true)),
        ("panda position", round_trips(&Panda, cases, true)),
    ] {
        // 99.5% of poses: at most one failure in 200.
        assert!(
            failed <= 1,
            "{name}: {failed} of {cases} random reachable poses not solved"
        );
    }
}

/// One round trip: `q` → FK → IK → FK, the two poses equal to 1e-9 m and 1e-9 rad.
fn round_trip<R: Robot<N>, const N: usize>(robot: &R, unit: &[f64]) -> Result<(), String> {
    let spec = robot.spec();
    let q = SVector::<f64, N>::from_fn(|i, _| {
        let (lo, hi) = spec.links[i].limits.unwrap_or(match spec.links[i].joint {
            JointKind::Revolute => (-3.0, 3.0),
            JointKind::Prismatic => (0.0, 0.5),
        });
        lo + (hi - lo) * unit[i]
    });
    let want = robot.forward_kinematics(&q);
    let s = solve(
        robot,
        &IkTarget::Pose(want),
        &SVector::zeros(),
        &IkOptions::default(),
    )
    .map_err(|e| format!("{}: q = {q}: {e}", R::NAME))?;
    let got = robot.forward_kinematics(&s.q);
    let dp = (got.fixed_view::<3, 1>(0, 3) - want.fixed_view::<3, 1>(0, 3)).norm();
    let r: Matrix3<f64> = got.fixed_view::<3, 3>(0, 0).into_owned();
    let rt: Matrix3<f64> = want.fixed_view::<3, 3>(0, 0).into_owned();
    let angle = turn(&r, &rt);
    if dp > 1e-9 || angle > 1e-9 {
        return Err(format!(
            "{}: q = {q}: off by {dp:e} m, {angle:e} rad",
            R::NAME
        ));
    }
    Ok(())
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config::with_cases(24))]
    /// Every bundled robot: random joint values within the limits, their pose, solved back.
    #[test]
    fn ik_round_trips_on_every_bundled_robot(unit in proptest::collection::vec(0.0..1.0f64, 7)) {
        let checks = [
            round_trip(&Paper2R, &unit),
            round_trip(&Paper2RPointMass, &unit),
            round_trip(&TwoLink, &unit),
            round_trip(&Planar3R, &unit),
            round_trip(&Puma560, &unit),
            round_trip(&Puma560Motors, &unit),
            round_trip(&Stanford, &unit),
            round_trip(&Panda, &unit),
        ];
        for c in checks {
            proptest::prop_assert!(c.is_ok(), "{}", c.unwrap_err());
        }
    }
}

#[test]
fn unreachable_targets_are_errors_not_answers() {
    // Beyond the reach bound: refused before any iteration.
    let far = IkTarget::Position(Vector3::new(3.0, 0.0, 0.0));
    match solve(&Puma560, &far, &SVector::zeros(), &IkOptions::default()) {
        Err(IkError::Unreachable { reason, .. }) => assert!(reason.contains("reach"), "{reason}"),
        other => panic!("{other:?}"),
    }
    // Within the bound but not reachable at this orientation: a pose whose position the arm
    // reaches only with its tool pointing otherwise (the Puma's wrist centre at the tool
    // point is short of the tool by d6 = 0; so use a point near the base axis, inside the
    // shoulder offset's dead zone, with any orientation).
    let dead_zone = IkTarget::Position(Vector3::new(0.0, 0.0, 0.0));
    let options = IkOptions {
        restarts: 5,
        ..IkOptions::default()
    };
    let result = solve(&Puma560, &dead_zone, &SVector::zeros(), &options);
    assert!(result.is_err(), "the Puma's own base origin: {result:?}");
    // A rotation that is not one.
    let mut bad = Puma560.forward_kinematics(&SVector::zeros());
    bad[(0, 0)] = 2.0;
    assert!(matches!(
        solve(&Puma560, &IkTarget::Pose(bad), &SVector::zeros(), &options),
        Err(IkError::InvalidTarget(_))
    ));
}
