//! The generated closed-form inverse kinematics of the bundled arms that have one (the Puma
//! 560's spherical wrist, the planar 2R arms), compiled: every branch's pose by the generated
//! forward kinematics is the target's to 1e-12, the joint values the target came from are one
//! of the branches, the numeric solver's answers are among them, and unreachable targets give
//! no branch.

use std::f64::consts::{PI, TAU};

use dh_generated::{Paper2R, Paper2RPointMass, Puma560, Puma560Motors, TwoLink};
use dh_model::ik::{IkOptions, IkTarget, solve};
use dh_model::nalgebra::{Matrix4, SVector, Vector3};
use dh_model::{ClosedFormIk, ClosedFormPositionIk, IkBranches, Robot};

/// A deterministic sequence in [0, 1).
fn uniform(k: u64) -> f64 {
    let mut z = k.wrapping_mul(0x9e37_79b9_7f4a_7c15).wrapping_add(0x51ed);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Joint values uniform in (-π, π).
fn random_q<const N: usize>(k: u64) -> SVector<f64, N> {
    SVector::from_fn(|i, _| PI * (2.0 * uniform(k * 17 + i as u64) - 1.0))
}

/// The largest difference of two joint vectors' angles, each up to a whole turn.
fn angle_gap<const N: usize>(a: &SVector<f64, N>, b: &SVector<f64, N>) -> f64 {
    a.iter()
        .zip(b.iter())
        .map(|(x, y)| {
            let d = (x - y).rem_euclid(TAU);
            d.min(TAU - d)
        })
        .fold(0.0, f64::max)
}

/// How far the branch nearest `q` is from it, in angle.
fn nearest<const N: usize>(branches: &IkBranches<f64, N>, q: &SVector<f64, N>) -> f64 {
    branches
        .as_slice()
        .iter()
        .map(|b| angle_gap(b, q))
        .fold(f64::INFINITY, f64::min)
}

fn largest_gap(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

/// The eight branches of the pose of `q`, each reaching it to 1e-12 (every entry of the 4 × 4
/// pose).
fn eight_branches_reach<R: ClosedFormIk<6>>(robot: &R, q: &SVector<f64, 6>) -> IkBranches<f64, 6> {
    let pose = robot.forward_kinematics(q);
    let branches = robot.closed_form_ik(&pose);
    assert_eq!(branches.len(), 8, "{}: q = {q}: {branches:?}", R::NAME);
    for (b, solution) in branches.iter() {
        let err = largest_gap(&robot.forward_kinematics(solution), &pose);
        assert!(
            err <= 1e-12,
            "{}: q = {q}: branch {b} off by {err:e}",
            R::NAME
        );
    }
    branches
}

/// `cases` random joint vectors: all eight branches found, each reaching the pose, one of them
/// the joint values themselves.
fn pose_round_trips<R: ClosedFormIk<6>>(robot: &R, cases: u64) {
    for k in 0..cases {
        let q = random_q::<6>(k);
        let branches = eight_branches_reach(robot, &q);
        let gap = nearest(&branches, &q);
        assert!(
            gap < 1e-9,
            "{}: case {k}: q = {q} not among the branches",
            R::NAME
        );
    }
}

#[test]
fn puma_branches_reach_the_pose() {
    assert!(Puma560::STRUCTURE.starts_with("spherical wrist"));
    pose_round_trips(&Puma560, 2000);
    pose_round_trips(&Puma560Motors, 200);
}

/// At and near the wrist's singularity (`q₅` within 10⁻⁶ of 0 or π, where axes 4 and 6 line
/// up): all eight branches, each reaching the pose. Joints 4 and 6 are each fixed there only
/// to about `ε / |sin q₅|`, so the joint values need not be among the branches; the pose must
/// be. (Joints 4 and 6 found apart missed it by up to 1.7 at `q₅ = 0`.)
fn singular_round_trips<R: ClosedFormIk<6>>(robot: &R, cases: u64) {
    let near = [0.0, 1e-12, -1e-9, 1e-6, PI, PI - 1e-9, -PI + 1e-12];
    for k in 0..cases {
        let mut q = random_q::<6>(k);
        q[4] = near[k as usize % near.len()];
        eight_branches_reach(robot, &q);
    }
}

#[test]
fn puma_branches_reach_the_pose_at_the_wrist_singularity() {
    singular_round_trips(&Puma560, 700);
    singular_round_trips(&Puma560Motors, 70);
}

/// The Puma's elbow angle with the arm stretched straight: where the wrist centre is farthest
/// from the shoulder (joint 2's origin), found on the forward kinematics by a ternary search.
fn puma_stretched_elbow() -> f64 {
    let reach = |q3: f64| {
        let pose = Puma560.forward_kinematics(&SVector::<f64, 6>::new(0.0, 0.0, q3, 0.0, 0.0, 0.0));
        let shoulder = Puma560.link_frames(&SVector::<f64, 6>::zeros())[0];
        (pose.fixed_view::<3, 1>(0, 3) - shoulder.fixed_view::<3, 1>(0, 3)).norm()
    };
    let coarse = (0..2000)
        .map(|k| PI * (k as f64 / 1000.0 - 1.0))
        .fold(0.0, |best, q| if reach(q) > reach(best) { q } else { best });
    let (mut lo, mut hi) = (coarse - 0.01, coarse + 0.01);
    for _ in 0..100 {
        let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if reach(a) < reach(b) { lo = a } else { hi = b }
    }
    (lo + hi) / 2.0
}

/// In `f32` too, every target gets its eight branches, each reaching the pose to 1e-4 (about
/// 800 of `f32`'s ε; the worst seen is 3·10⁻⁵), with the elbow anywhere and stretched
/// straight, where its two solutions meet. (With a tolerance of `f64`'s size for the square
/// under the elbow's root, 10 977 of 20 000 stretched targets got no branch in `f32`.)
#[test]
fn puma_branches_reach_the_pose_in_f32_with_the_elbow_stretched() {
    let straight = puma_stretched_elbow();
    for k in 0..2000 {
        let mut q = random_q::<6>(k);
        if k % 2 == 1 {
            q[2] = straight;
        }
        let pose = Puma560.forward_kinematics(&q);
        let branches = Puma560.closed_form_ik(&pose.cast::<f32>());
        assert_eq!(branches.len(), 8, "case {k}: q = {q}: {branches:?}");
        for (b, solution) in branches.iter() {
            let back = Puma560.forward_kinematics(&solution.cast::<f64>());
            let err = largest_gap(&back, &pose);
            assert!(err <= 1e-4, "case {k}: q = {q}: branch {b} off by {err:e}");
        }
    }
}

/// Both elbow branches, each at the position to 1e-12 m, one of them the joint values.
fn position_round_trips<R: ClosedFormPositionIk<2>>(robot: &R, cases: u64) {
    for k in 0..cases {
        let q = random_q::<2>(k);
        let position: Vector3<f64> = robot.forward_kinematics(&q).fixed_view::<3, 1>(0, 3).into();
        let branches = robot.closed_form_position_ik(&position);
        assert_eq!(branches.len(), 2, "{}: case {k}: {branches:?}", R::NAME);
        for (b, solution) in branches.iter() {
            let reached: Vector3<f64> = robot
                .forward_kinematics(solution)
                .fixed_view::<3, 1>(0, 3)
                .into();
            let err = (reached - position).abs().max();
            assert!(
                err <= 1e-12,
                "{}: case {k}: branch {b} off by {err:e}",
                R::NAME
            );
        }
        let gap = nearest(&branches, &q);
        assert!(
            gap < 1e-9,
            "{}: case {k}: q = {q} not among the branches",
            R::NAME
        );
    }
}

#[test]
fn planar_arms_have_both_elbow_branches() {
    position_round_trips(&Paper2R, 2000);
    position_round_trips(&Paper2RPointMass, 500);
    position_round_trips(&TwoLink, 500);
}

/// The paper's eq. (5)–(6), corrected (docs/paper-errata.md: eq. (6)'s atan2 arguments in
/// the order of the paper's own MATLAB program), written out here: `θ2 = ±acos(…)`,
/// `θ1 = atan2(y, x) − atan2(r2 sin θ2, r1 + r2 cos θ2)`. The generated branches are the same
/// two angles.
#[test]
fn planar_branches_are_the_papers_corrected_equations() {
    let (r1, r2) = (0.2, 0.18);
    for k in 0..500 {
        let q = random_q::<2>(k);
        let p = Paper2R.forward_kinematics(&q);
        let (x, y) = (p[(0, 3)], p[(1, 3)]);
        let c2 = ((x * x + y * y - r1 * r1 - r2 * r2) / (2.0 * r1 * r2)).clamp(-1.0, 1.0);
        let branches = Paper2R.closed_form_position_ik(&Vector3::new(x, y, p[(2, 3)]));
        for theta2 in [c2.acos(), -c2.acos()] {
            let theta1 = y.atan2(x) - (r2 * theta2.sin()).atan2(r1 + r2 * theta2.cos());
            let paper = SVector::<f64, 2>::new(theta1, theta2);
            let gap = nearest(&branches, &paper);
            assert!(
                gap < 1e-7,
                "case {k}: ({theta1}, {theta2}) not generated: {branches:?}"
            );
        }
    }
}

#[test]
fn the_paper_arm_branch_zero_has_the_second_joint_positive() {
    // The FK example: θ1 = 25°, θ2 = 45°, and its mirror image θ2 = -45°.
    let q = SVector::<f64, 2>::new(25f64.to_radians(), 45f64.to_radians());
    let p: Vector3<f64> = Paper2R
        .forward_kinematics(&q)
        .fixed_view::<3, 1>(0, 3)
        .into();
    let branches = Paper2R.closed_form_position_ik(&p);
    assert!(
        angle_gap(branches.branch(0).expect("branch 0"), &q) < 1e-12,
        "{branches:?}"
    );
    let mirror = branches.branch(1).expect("branch 1");
    assert!((mirror[1] + q[1]).abs() < 1e-12, "{branches:?}");
}

/// Joint values uniform within the Puma's limits (the numeric solver keeps to them).
fn within_limits(k: u64) -> SVector<f64, 6> {
    let spec = Puma560.spec();
    SVector::from_fn(|i, _| {
        let (lo, hi) = spec.links[i].limits.expect("the Puma has limits");
        lo + (hi - lo) * uniform(k * 13 + i as u64 + 7)
    })
}

/// Every answer of the numeric solver, from random starts, is one of the closed form's
/// branches: the closed form misses none that exists.
#[test]
fn numeric_solutions_are_among_the_branches() {
    let options = IkOptions::default();
    let mut solved = 0;
    for k in 0..300 {
        let pose = Puma560.forward_kinematics(&within_limits(k));
        let branches = Puma560.closed_form_ik(&pose);
        let start = within_limits(k + 100_000);
        let Ok(s) = solve(&Puma560, &IkTarget::Pose(pose), &start, &options) else {
            continue;
        };
        solved += 1;
        let gap = nearest(&branches, &s.q);
        assert!(
            gap < 1e-6,
            "case {k}: numeric {} not a branch: {branches:?}",
            s.q
        );
    }
    assert!(solved >= 295, "the numeric solver solved {solved} of 300");
    for k in 0..300 {
        let p: Vector3<f64> = Paper2R
            .forward_kinematics(&random_q::<2>(k))
            .fixed_view::<3, 1>(0, 3)
            .into();
        let branches = Paper2R.closed_form_position_ik(&p);
        let start = random_q::<2>(k + 100_000);
        if let Ok(s) = solve(&Paper2R, &IkTarget::Position(p), &start, &options) {
            let gap = nearest(&branches, &s.q);
            assert!(gap < 1e-6, "case {k}: numeric {} not a branch", s.q);
        }
    }
}

#[test]
fn unreachable_targets_give_no_branch() {
    // Beyond the Puma's reach, at any orientation.
    let mut far = Puma560.forward_kinematics(&SVector::zeros());
    far[(0, 3)] = 3.0;
    assert!(Puma560.closed_form_ik(&far).is_empty());
    // The base origin: inside the shoulder offset's dead zone.
    let mut origin = far;
    origin[(0, 3)] = 0.0;
    origin[(1, 3)] = 0.0;
    origin[(2, 3)] = 0.0;
    let near = Puma560.closed_form_ik(&origin);
    assert!(near.is_empty(), "{near:?}");
    // The planar arm: beyond its reach, inside its inner circle, and off its plane.
    let reach = 0.2 + 0.18;
    assert!(
        Paper2R
            .closed_form_position_ik(&Vector3::new(reach + 1e-6, 0.0, 0.0))
            .is_empty()
    );
    assert!(
        Paper2R
            .closed_form_position_ik(&Vector3::new(0.01, 0.0, 0.0))
            .is_empty()
    );
    let mut p: Vector3<f64> = Paper2R
        .forward_kinematics(&SVector::from([0.3, 0.4]))
        .fixed_view::<3, 1>(0, 3)
        .into();
    assert_eq!(Paper2R.closed_form_position_ik(&p).len(), 2);
    p.z += 1e-6;
    assert!(Paper2R.closed_form_position_ik(&p).is_empty());
}

#[test]
fn limits_keep_the_branches_within_them() {
    let pose = Puma560.forward_kinematics(&random_q::<6>(3));
    let all = Puma560.closed_form_ik(&pose);
    let spec = Puma560.spec();
    let within: IkBranches<f64, 6> = all.within_limits(&spec);
    assert!(!within.is_empty() && within.len() < all.len(), "{within:?}");
    for (b, q) in within.iter() {
        assert!(angle_gap(q, all.branch(b).unwrap()) < 1e-12);
        for (i, link) in spec.links.iter().enumerate() {
            let (lo, hi) = link.limits.unwrap();
            assert!(
                lo <= q[i] && q[i] <= hi,
                "branch {b}: joint {i} at {}",
                q[i]
            );
        }
    }
}

/// One branch alone is that branch of the full set: present where it is, and the same joint
/// values; a number past the branches is `None`.
#[test]
fn one_branch_alone_is_that_branch() {
    for k in 0..300 {
        let pose = Puma560.forward_kinematics(&random_q::<6>(k));
        let all = Puma560.closed_form_ik(&pose);
        for b in 0..8 {
            match (Puma560.closed_form_ik_branch(&pose, b), all.branch(b)) {
                (Some(one), Some(want)) => {
                    assert!(angle_gap(&one, want) < 1e-12, "case {k}, branch {b}")
                }
                (None, None) => {}
                (one, want) => panic!("case {k}, branch {b}: alone {one:?}, in the set {want:?}"),
            }
        }
        assert!(Puma560.closed_form_ik_branch(&pose, 8).is_none());
    }
    let mut far = Puma560.forward_kinematics(&SVector::zeros());
    far[(0, 3)] = 3.0;
    assert!((0..8).all(|b| Puma560.closed_form_ik_branch(&far, b).is_none()));
    for k in 0..300 {
        let p: Vector3<f64> = Paper2R
            .forward_kinematics(&random_q::<2>(k))
            .fixed_view::<3, 1>(0, 3)
            .into();
        let all = Paper2R.closed_form_position_ik(&p);
        for b in 0..2 {
            let one = Paper2R
                .closed_form_position_ik_branch(&p, b)
                .expect("both reach");
            assert!(
                angle_gap(&one, all.branch(b).unwrap()) < 1e-12,
                "case {k}, branch {b}"
            );
        }
        assert!(Paper2R.closed_form_position_ik_branch(&p, 2).is_none());
        let off = p + Vector3::new(0.0, 0.0, 1e-6);
        assert!(Paper2R.closed_form_position_ik_branch(&off, 0).is_none());
    }
}
