//! The closed forms on random arms of each structure: random DH rows with the structure's
//! zeros and parallel axes, any other value random, a random base and tool half the time. The
//! numeric model (which shares no code with the generator) gives the target of random joint
//! values; every branch must reach it, and one branch must be the joint values themselves.

use std::f64::consts::PI;

use dh_model::arbitrary::{link, placement};
use dh_model::nalgebra::Matrix4;
use dh_model::{Convention, JointKind, LinkSpec, NumericModel, RobotSpec};
use proptest::prelude::*;

use super::Structure;
use crate::derivation::Model;
use crate::graph::{Var, VarKind};

/// A twist that keeps consecutive axes clear of parallel: ±(0.3 to π − 0.3).
fn twist() -> impl Strategy<Value = f64> {
    (0.3..PI - 0.3, prop::bool::ANY).prop_map(|(a, flip)| if flip { -a } else { a })
}

/// A row's `(a, alpha, d)`: `None` keeps the random value. An `alpha` of 0 (parallel axes) is
/// turned to π for half the arms' rows, so that parallel axes point both ways.
type Row = (Option<f64>, Option<f64>, Option<f64>);

fn arm(rows: Vec<Row>) -> impl Strategy<Value = RobotSpec> {
    let n = rows.len();
    (
        prop::collection::vec(link(), n),
        prop::collection::vec(twist(), n),
        prop::collection::vec(0.1..0.5f64, n),
        prop::collection::vec(prop::bool::ANY, n),
        placement(),
        placement(),
    )
        .prop_map(move |(links, twists, lengths, flips, base, tool)| {
            let links = links
                .into_iter()
                .zip(&rows)
                .enumerate()
                .map(|(i, (l, &(a, alpha, d)))| LinkSpec {
                    joint: JointKind::Revolute,
                    theta: 0.0,
                    // Lengths kept clear of zero, so that parallel axes stay apart.
                    a: a.unwrap_or(lengths[i]),
                    alpha: match alpha {
                        Some(0.0) if flips[i] => PI,
                        Some(fixed) => fixed,
                        None => twists[i],
                    },
                    d: d.unwrap_or(l.d),
                    ..l
                })
                .collect();
            RobotSpec {
                name: "random".into(),
                convention: Convention::Standard,
                gravity: [0.0, 0.0, -9.81].into(),
                links,
                base,
                tool,
            }
        })
}

/// Axes 2 ∥ 3 (`alpha2 = 0`) and 4, 5, 6 through one point (`a4 = a5 = d5 = 0`).
const SPHERICAL_WRIST: [Row; 6] = [
    (None, None, None),
    (None, Some(0.0), None),
    (None, None, None),
    (Some(0.0), None, Some(0.3)),
    (Some(0.0), None, Some(0.0)),
    (None, None, None),
];

/// Axes 2 ∥ 3 ∥ 4 (`alpha2 = alpha3 = 0`), axes 5 and 6 meeting (`a5 = 0`).
const THREE_PARALLEL: [Row; 6] = [
    (None, None, None),
    (None, Some(0.0), None),
    (None, Some(0.0), None),
    (None, None, None),
    (Some(0.0), None, None),
    (None, None, None),
];

/// Axes 1 ∥ 2 (`alpha1 = 0`).
const PLANAR_TWO_LINK: [Row; 2] = [(None, Some(0.0), None), (None, None, None)];

fn spherical_wrist() -> impl Strategy<Value = RobotSpec> {
    arm(SPHERICAL_WRIST.to_vec())
}

fn three_parallel() -> impl Strategy<Value = RobotSpec> {
    arm(THREE_PARALLEL.to_vec())
}

fn planar_two_link() -> impl Strategy<Value = RobotSpec> {
    arm(PLANAR_TWO_LINK.to_vec())
}

/// `rows` with the rows `changes` names replaced.
fn changed(rows: &[Row], changes: &[(usize, Row)]) -> Vec<Row> {
    let mut rows = rows.to_vec();
    for &(i, row) in changes {
        rows[i] = row;
    }
    rows
}

/// Arms one property short of a structure, each named by what it lacks: every condition of
/// the recognition is needed, so none of them has a closed form.
fn near_misses() -> Vec<(&'static str, BoxedStrategy<RobotSpec>)> {
    let (no, zero, short) = (None, Some(0.0), Some(0.1));
    let wrist = |c: &[(usize, Row)]| arm(changed(&SPHERICAL_WRIST, c)).boxed();
    let parallel = |c: &[(usize, Row)]| arm(changed(&THREE_PARALLEL, c)).boxed();
    let planar = |c: &[(usize, Row)]| arm(changed(&PLANAR_TWO_LINK, c)).boxed();
    vec![
        ("wrist: axes 1 ∥ 2", wrist(&[(0, (no, zero, no))])),
        ("wrist: axes 2, 3 not parallel", wrist(&[(1, (no, no, no))])),
        (
            "wrist: axes 2 and 3 one line",
            wrist(&[(1, (zero, zero, no))]),
        ),
        (
            "wrist: axes 4, 5 apart",
            wrist(&[(3, (short, no, Some(0.3)))]),
        ),
        ("wrist: axis 6 apart", wrist(&[(4, (short, no, zero))])),
        (
            "wrist: axis 6 moved along 5",
            wrist(&[(4, (zero, no, short))]),
        ),
        (
            "wrist: axes 5 and 6 one line",
            wrist(&[(4, (zero, zero, zero))]),
        ),
        (
            "wrist: centre on axis 3",
            wrist(&[(2, (zero, no, no)), (3, (zero, no, zero))]),
        ),
        ("parallel: axes 1 ∥ 2", parallel(&[(0, (no, zero, no))])),
        (
            "parallel: axis 4 not parallel",
            parallel(&[(2, (no, no, no))]),
        ),
        (
            "parallel: axes 2 and 3 one line",
            parallel(&[(1, (zero, zero, no))]),
        ),
        (
            "parallel: axes 3 and 4 one line",
            parallel(&[(2, (zero, zero, no))]),
        ),
        (
            "parallel: axis 5 parallel too",
            parallel(&[(3, (no, zero, no))]),
        ),
        (
            "parallel: axes 5 and 6 one line",
            parallel(&[(4, (zero, zero, no))]),
        ),
        (
            "parallel: axes 5, 6 apart",
            parallel(&[(4, (short, no, no))]),
        ),
        ("planar: axes not parallel", planar(&[(0, (no, no, no))])),
        ("planar: axes one line", planar(&[(0, (zero, zero, no))])),
        (
            "planar: tool on axis 2",
            planar(&[(1, (zero, no, no))])
                .prop_map(|spec| RobotSpec {
                    tool: dh_model::Placement::IDENTITY,
                    ..spec
                })
                .boxed(),
        ),
    ]
}

/// The closed form's branches for `target` (a pose's 16 entries, column-major, or a position):
/// all at once, and each alone (the one-branch derivation, with the branch's signs as inputs);
/// the two must agree.
/// A branch's joints as the graph of every branch gives them, and as the graph of that branch
/// alone does.
type TwoWays = (Vec<f64>, Vec<f64>);

/// The structure, and each branch that reaches the target, both ways.
fn branches(spec: &RobotSpec, target: &[f64]) -> (Option<Structure>, Vec<TwoWays>) {
    let mut model = Model::new(spec);
    let structure = model.closed_form_structure();
    let n = model.dof;
    let derive = |model: &mut Model, single: bool| {
        if n == 2 {
            model.closed_form_position_ik(single)
        } else {
            model.closed_form_ik(single)
        }
    };
    let (Some(every), Some(one)) = (derive(&mut model, false), derive(&mut model, true)) else {
        return (structure, Vec::new());
    };
    let evaluate = |model: &Model, outputs: &[crate::graph::Id], branch: usize| {
        model.graph.evaluate(outputs, &|v: Var| match v.kind {
            VarKind::Pose | VarKind::Position => target[v.index],
            VarKind::Branch => {
                if (branch >> v.index) & 1 == 0 {
                    1.0
                } else {
                    -1.0
                }
            }
            _ => panic!("the closed form reads only its target"),
        })
    };
    let values = evaluate(&model, &every.outputs, 0);
    let k = values.len() / (n + 1);
    assert_eq!(
        Some(k),
        structure.map(Structure::branches),
        "the branches computed are the structure's"
    );
    let (joints, margins) = values.split_at(n * k);
    let reaches = |q: &[f64], m: f64| m >= 0.0 && q.iter().all(|x| x.is_finite());
    let mut kept = Vec::new();
    for (b, (q, m)) in joints.chunks(n).zip(margins).enumerate() {
        let alone = evaluate(&model, &one.outputs, b);
        let (qa, ma) = alone.split_at(n);
        assert_eq!(
            reaches(q, *m),
            reaches(qa, ma[0]),
            "branch {b}: {q:?} alone {qa:?}"
        );
        if reaches(q, *m) {
            kept.push((q.to_vec(), qa.to_vec()));
        }
    }
    (structure, kept)
}

/// Every branch in `pairs`, as the graph of all branches gives it and as its own graph does,
/// reaches `pose` to 1e-12 (every entry of the 4 × 4 pose).
fn every_way_reaches(numeric: &NumericModel, pairs: &[TwoWays], pose: &Matrix4<f64>, what: &str) {
    for (every, alone) in pairs {
        for q in [every, alone] {
            let err = (numeric.forward_kinematics(q) - pose).abs().max();
            assert!(err <= 1e-12, "{what}: {q:?} misses by {err:e}");
        }
    }
}

/// The largest difference of two angles, each up to a whole turn.
fn angle_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y).rem_euclid(2.0 * PI);
            d.min(2.0 * PI - d)
        })
        .fold(0.0, f64::max)
}

fn check(spec: &RobotSpec, q: &[f64], want: Structure) -> Result<(), TestCaseError> {
    let numeric = NumericModel::new(spec).unwrap();
    let pose = numeric.forward_kinematics(q);
    let position_only = want == Structure::PlanarTwoLink;
    let target: Vec<f64> = if position_only {
        pose.fixed_view::<3, 1>(0, 3).iter().copied().collect()
    } else {
        pose.as_slice().to_vec()
    };
    let (structure, pairs) = branches(spec, &target);
    prop_assert_eq!(structure, Some(want));
    for (b, (q, alone)) in pairs.iter().enumerate() {
        // The two graphs hold the same formulas compacted apart, so they round apart, and
        // the arc tangents amplify that where the target is near an axis: 1.4e-12 was seen
        // on a planar arm with a base and a tool. Another branch is 0.1 rad off or more.
        prop_assert!(
            angle_gap(q, alone) < 1e-9,
            "branch {b}: {q:?} alone {alone:?}"
        );
    }
    let found: Vec<Vec<f64>> = pairs.into_iter().map(|(q, _)| q).collect();
    let entries = |m: &Matrix4<f64>| -> Vec<f64> {
        if position_only {
            m.fixed_view::<3, 1>(0, 3).iter().copied().collect()
        } else {
            m.fixed_view::<3, 4>(0, 0).iter().copied().collect()
        }
    };
    let goal = entries(&pose);
    for b in &found {
        let reached = entries(&numeric.forward_kinematics(b));
        let err = reached
            .iter()
            .zip(&goal)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        prop_assert!(err < 1e-9, "branch {b:?} misses the target by {err:e}");
    }
    let nearest = found
        .iter()
        .map(|b| angle_gap(b, q))
        .fold(f64::INFINITY, f64::min);
    prop_assert!(
        nearest < 1e-6,
        "no branch of {} is the joint values {q:?} (nearest {nearest:e}): {found:?}",
        found.len()
    );
    Ok(())
}

/// Arms one property short of a structure have no closed form: 16 random arms of each kind.
#[test]
fn near_misses_have_no_closed_form() {
    for (what, arms) in near_misses() {
        let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(16));
        let result = runner.run(&arms, |spec| {
            prop_assert_eq!(Model::new(&spec).closed_form_structure(), None);
            Ok(())
        });
        if let Err(e) = result {
            panic!("{what}: {e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn spherical_wrist_arms_are_solved(
        spec in spherical_wrist(),
        q in prop::collection::vec(-3.0..3.0f64, 6),
    ) {
        check(&spec, &q, Structure::SphericalWrist)?;
    }

    /// Wrists with axes 4 ⟂ 5 and 6 oblique, or 5 ⟂ 6 and 4 oblique: γ then needs its
    /// general formula, the common wrist's (both right angles) would be wrong.
    #[test]
    fn oblique_wrists_are_solved(
        spec in prop_oneof![
            arm(changed(&SPHERICAL_WRIST, &[(3, (Some(0.0), Some(PI / 2.0), Some(0.3)))])),
            arm(changed(&SPHERICAL_WRIST, &[(4, (Some(0.0), Some(-PI / 2.0), Some(0.0)))])),
        ],
        q in prop::collection::vec(-3.0..3.0f64, 6),
    ) {
        check(&spec, &q, Structure::SphericalWrist)?;
    }

    #[test]
    fn three_parallel_arms_are_solved(
        spec in three_parallel(),
        q in prop::collection::vec(-3.0..3.0f64, 6),
    ) {
        check(&spec, &q, Structure::ThreeParallel)?;
    }

    #[test]
    fn planar_two_link_arms_are_solved(
        spec in planar_two_link(),
        q in prop::collection::vec(-3.0..3.0f64, 2),
    ) {
        check(&spec, &q, Structure::PlanarTwoLink)?;
    }

    /// Random arms have none of the structures (almost surely): no closed form, rather than
    /// a formula that assumes one.
    #[test]
    fn other_arms_have_no_closed_form(spec in dh_model::arbitrary::robot_spec(1..=7)) {
        let mut model = Model::new(&spec);
        prop_assert_eq!(model.closed_form_structure(), None);
    }
}

/// A six-joint arm from DH rows `(a, alpha, d)`, 1 kg per link, mounted with the base
/// rotation `rpy`.
fn six_joints(convention: &str, rows: [(f64, f64, f64); 6], rpy: [f64; 3]) -> RobotSpec {
    let mut text = format!(
        "name = \"arm\"\nconvention = \"{convention}\"\ngravity = [0.0, 0.0, -9.81]\n\
         [base]\nxyz = [0.0, 0.0, 0.0]\nrpy = [{}, {}, {}]\n",
        rpy[0], rpy[1], rpy[2]
    );
    for (a, alpha, d) in rows {
        text += &format!("[[link]]\na = {a:?}\nalpha = {alpha:?}\nd = {d:?}\nmass = 1.0\n");
    }
    RobotSpec::from_toml_str(&text).unwrap()
}

/// A Puma-like arm in modified DH, no base or tool, its last axis offset from the wrist centre
/// by `wrist_offset` (`a5`).
fn modified_puma(wrist_offset: f64) -> RobotSpec {
    six_joints(
        "modified",
        [
            (0.0, 0.0, 0.0),
            (0.0, -PI / 2.0, 0.2435),
            (0.4318, 0.0, -0.0934),
            (0.0203, -PI / 2.0, 0.4331),
            (0.0, PI / 2.0, 0.0),
            (wrist_offset, -PI / 2.0, 0.0),
        ],
        [0.0, 0.0, 0.0],
    )
}

/// The UR5's standard DH rows `(a, α, d)`: three parallel axes.
const UR5: [(f64, f64, f64); 6] = [
    (0.0, PI / 2.0, 0.089159),
    (-0.425, 0.0, 0.0),
    (-0.39225, 0.0, 0.0),
    (0.0, PI / 2.0, 0.10915),
    (0.0, -PI / 2.0, 0.09465),
    (0.0, 0.0, 0.0823),
];

/// The UR5's table (three parallel axes) with its parallel axes along each coordinate axis
/// and along (1, 1, 1): the closed form measures joint 2 to 4's sum from a direction across
/// those axes, which must exist whichever way they point.
#[test]
fn three_parallel_axes_along_any_direction_are_solved() {
    // At zero the parallel axes are along −y of the base; these turn them onto y, x, z and
    // (1, 1, 1) / √3.
    let diagonal = dh_model::nalgebra::Rotation3::rotation_between(
        &dh_model::nalgebra::Vector3::new(0.0, -1.0, 0.0),
        &dh_model::nalgebra::Vector3::new(1.0, 1.0, 1.0),
    )
    .unwrap()
    .euler_angles();
    for rpy in [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, PI / 2.0],
        [PI / 2.0, 0.0, 0.0],
        [diagonal.0, diagonal.1, diagonal.2],
    ] {
        let spec = six_joints("standard", UR5, rpy);
        for q in [
            [0.3, -1.1, 0.7, 0.4, 1.2, -0.5],
            [-2.0, 0.5, -1.5, 2.5, -0.8, 1.9],
        ] {
            if let Err(e) = check(&spec, &q, Structure::ThreeParallel) {
                panic!("base rpy {rpy:?}, q {q:?}: {e}");
            }
        }
    }
}

/// `AXIS_TOLERANCE` as documented: lines closer than it times the arm's size (1 + the
/// farthest of the axes' points and the tool point at zero, here the joint frames' origins)
/// meet. A Puma-like arm in modified DH whose last axis misses the wrist centre by `offset`
/// (`a5`): recognised at 1e-12 times the size less one half, not at 1.5 times the size.
#[test]
fn axes_meet_within_the_tolerance_times_the_arm_size() {
    let farthest = NumericModel::new(&modified_puma(0.0))
        .unwrap()
        .link_frames(&[0.0; 6])
        .iter()
        .map(|t| t.fixed_view::<3, 1>(0, 3).norm())
        .fold(0.0, f64::max);
    let size = 1.0 + farthest;
    let structure = |offset: f64| Model::new(&modified_puma(offset)).closed_form_structure();
    assert_eq!(structure(0.0), Some(Structure::SphericalWrist));
    let inside = super::AXIS_TOLERANCE * (size - 0.5);
    assert_eq!(
        structure(inside),
        Some(Structure::SphericalWrist),
        "size {size}"
    );
    assert_eq!(
        structure(1.5 * super::AXIS_TOLERANCE * size),
        None,
        "size {size}"
    );
}

/// At and near the wrist's singularity (axes 4 and 6 in line: `q₅ = 0` or `π` on these arms)
/// every branch reaches the pose to 1e-12, through the graph of every branch and through each
/// branch's own. Joints 4 and 6 are each fixed there only to about `ε / |sin q₅|`, their sum
/// (or difference) well: joint 6 read against joint 4 carries joint 4's error, so the pose
/// does not. Found apart, they missed it on the bundled Puma by 3e-11 at `q₅ = 1e-6`, 4e-8
/// at 1e-9 and 1.7 at 0 (rounding leaves the wrist a hair off its singularity, and the two
/// angles turn it by unrelated amounts); the UR5's joint 5, from `√(1 − c²)`, by √ε (1.4e-8 at
/// 1e-9); an oblique wrist's γ by 6e-10 at 1e-6, losing branches closer. The exactly singular
/// targets (a quarter turn of the last joint at zero) give the pair `(0, 0)` to joint 4.
#[test]
fn wrists_at_and_near_their_singularity_reach_the_pose() {
    let bundled = RobotSpec::from_toml_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../generated/robots/puma560.toml"
    ))
    .unwrap();
    let oblique = |alpha5: f64| {
        let rows = [
            (0.0, PI / 2.0, 0.5),
            (0.43, 0.0, 0.0),
            (0.02, PI / 2.0, 0.0),
            (0.0, 1.0, 0.43),
            (0.0, alpha5, 0.0),
            (0.0, 0.0, 0.1),
        ];
        six_joints("standard", rows, [0.0; 3])
    };
    let arms = [
        ("bundled Puma 560", bundled, Structure::SphericalWrist, true),
        (
            "modified-DH Puma",
            modified_puma(0.0),
            Structure::SphericalWrist,
            true,
        ),
        (
            "UR5",
            six_joints("standard", UR5, [0.0; 3]),
            Structure::ThreeParallel,
            true,
        ),
        // h5·h6 = h4·h5: axis 6 lines up with axis 4 at q₅ = 0.
        (
            "oblique wrist",
            oblique(-1.0),
            Structure::SphericalWrist,
            false,
        ),
        // h5·h6 = −h4·h5: axis 6 lines up against axis 4 at q₅ = 0.
        (
            "oblique wrist, against",
            oblique(PI - 1.0),
            Structure::SphericalWrist,
            false,
        ),
    ];
    let quarter = Matrix4::new(
        0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    );
    for (name, spec, structure, common) in arms {
        let numeric = NumericModel::new(&spec).unwrap();
        let mut targets = Vec::new();
        // A common wrist lines its axes 4 and 6 up at q₅ = π too; an oblique one (whose axes
        // there are in one plane, the two ways of joint 5 meeting) does not.
        let near = [1e-3, 1e-6, -3e-9, 1e-12, 0.0, PI - 1e-9, PI];
        for &q5 in &near[..if common { 7 } else { 5 }] {
            for q in [
                [0.3, -0.5, 0.7, 0.4, q5, 0.2],
                [0.0, PI / 2.0, -PI / 2.0, 1.1, q5, -0.3],
                // The UR5's home, but for the elbow: stretched straight (q₃ = 0) its two
                // solutions meet, and rounding can leave no root (noted, not handled here).
                [0.0, -PI / 2.0, 0.3, -PI / 2.0, q5, 0.0],
            ] {
                targets.push((format!("q {q:?}"), numeric.forward_kinematics(&q)));
            }
        }
        let zero = numeric.forward_kinematics(&[0.0; 6]);
        targets.push(("zero, last joint a quarter turn".into(), zero * quarter));
        targets.push((
            "zero, last joint a half turn".into(),
            zero * quarter * quarter,
        ));
        for (what, pose) in targets {
            let (found, pairs) = branches(&spec, pose.as_slice());
            assert_eq!(found, Some(structure), "{name}");
            assert!(!pairs.is_empty(), "{name}, {what}: no branch");
            if common && structure == Structure::SphericalWrist && what.starts_with('q') {
                assert_eq!(pairs.len(), 8, "{name}, {what}");
            }
            every_way_reaches(&numeric, &pairs, &pose, &format!("{name}, {what}"));
        }
    }
}

/// A base turned by a half turn about z, or a quarter turn about z or x, is exact: its
/// rotation's rounding (`sin π = 1.2e-16`) is not carried into the closed form as terms. The
/// UR5's table (whose constants are all far from zero) solves with no constant below 1e-12
/// under each turn, with as many multiplications and arc tangents as unturned, and still
/// reaches its targets. (A half turn about x still leaves one constant of 5.9e-18: the
/// derivation's own products of the arm's points, such as the wrist centre's, are not
/// cleaned.)
#[test]
fn a_base_turned_by_right_angles_costs_the_closed_form_nothing() {
    use crate::graph::Node;
    let cost = |rpy: [f64; 3]| {
        let spec = six_joints("standard", UR5, rpy);
        let mut model = Model::new(&spec);
        let every = model.closed_form_ik(false).expect("three parallel axes");
        let g = &model.graph;
        let mut constants = Vec::new();
        for id in g.reachable(&every.outputs) {
            match g.node(id) {
                Node::Const(c) => constants.push(c.get()),
                Node::Sum { terms, constant } => {
                    constants.push(constant.get());
                    constants.extend(terms.iter().map(|t| t.1.get()));
                }
                _ => {}
            }
        }
        // Below 1e-20 is the singular wrist's lean (`SINGULAR_LEAN`, 1e-28), put there on
        // purpose; rounding's residues of the arm's numbers are above.
        let residue = constants
            .iter()
            .find(|c| c.abs() > 1e-20 && c.abs() < 1e-12);
        assert!(
            residue.is_none(),
            "base rpy {rpy:?}: a constant {residue:?}"
        );
        check(
            &spec,
            &[0.3, -1.1, 0.7, 0.4, 1.2, -0.5],
            Structure::ThreeParallel,
        )
        .unwrap_or_else(|e| panic!("base rpy {rpy:?}: {e}"));
        crate::emit::count_nodes(g, &every.outputs)
    };
    let unturned = cost([0.0, 0.0, 0.0]);
    for rpy in [[0.0, 0.0, PI], [0.0, 0.0, PI / 2.0], [PI / 2.0, 0.0, 0.0]] {
        let turned = cost(rpy);
        assert_eq!(
            (turned.mul, turned.atan2),
            (unturned.mul, unturned.atan2),
            "base rpy {rpy:?}: {turned:?} against {unturned:?}"
        );
    }
}

/// A common wrist exactly at its singularity (`v6 = h4` to the last bit, `R_w` a turn of
/// 0.6 about `h4`): joint 4's pair is `(0, 0)`, which fixes nothing; joint 4 takes the angle
/// 0 and joint 6 the whole turn. Without that, both took `atan2(0, 0) = 0` and missed the
/// turn.
#[test]
fn a_common_wrist_exactly_at_its_singularity_takes_the_whole_turn_in_joint_6() {
    use crate::graph::Graph;
    use dh_model::nalgebra::{Rotation3, Vector3};
    let mut g = Graph::default();
    let input: Vec<_> = (0..9).map(|i| g.var(VarKind::Pose, i)).collect();
    let v6 = [input[0], input[1], input[2]];
    let turned = [
        [input[3], input[4], input[5]],
        [input[6], input[7], input[8]],
    ];
    let (z, y) = ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]);
    let betas = [g.constant(1.0), g.constant(-1.0)];
    let joints: Vec<_> = super::wrist(&mut g, [z, y, z], v6, turned, &betas)
        .into_iter()
        .flatten()
        .collect();
    let (c, s) = (0.6f64.cos(), 0.6f64.sin());
    // R_w h6 = h4; R_w e1 and R_w e2 for e1 = h5 × h6 = x, e2 = h6 × e1 = y.
    let values = [0.0, 0.0, 1.0, c, s, 0.0, -s, c, 0.0];
    let q = g.evaluate(&joints, &|v: Var| values[v.index]);
    let want = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.6);
    for b in q.chunks(3) {
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), b[0])
            * Rotation3::from_axis_angle(&Vector3::y_axis(), b[1])
            * Rotation3::from_axis_angle(&Vector3::z_axis(), b[2]);
        let err = (r.matrix() - want.matrix()).abs().max();
        assert!(err < 1e-15, "{b:?} misses R_w by {err:e}");
    }
}

/// A deterministic sequence of angles in [−3, 3) from `seed` (xorshift).
fn angles(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 6.0 - 3.0
    }
}

/// The pose of `q`, at the edge of the arm's reach: every branch, as the graph of all branches
/// and as its own graph give it, reaches it to 1e-12 and one is `q` to `near`; `outside`, the
/// same target just out of reach, gets no branch that misses it.
fn reached_at_the_edge(
    spec: &RobotSpec,
    numeric: &NumericModel,
    q: &[f64],
    outside: &Matrix4<f64>,
    near: f64,
) {
    let pose = numeric.forward_kinematics(q);
    for (target, reachable) in [(&pose, true), (outside, false)] {
        let (_, pairs) = branches(spec, target.as_slice());
        every_way_reaches(numeric, &pairs, target, &format!("q = {q:?}"));
        if reachable {
            let nearest = pairs
                .iter()
                .map(|(b, _)| angle_gap(b, q))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < near, "q = {q:?} not among {pairs:?}");
        }
    }
}

/// An elbow stretched straight or folded (the UR5's `q₃ = 0` or `π`; its home pose is
/// stretched) keeps its branches: the two elbow solutions meet there, and rounding put the
/// square under their root on either side of zero, so that 8 of these 300 poses had no
/// branch and 30 more lost the one they came from. A target moved out of reach by 10⁻⁹ of
/// its distance gets no wrong branch for it.
#[test]
fn an_elbow_stretched_straight_or_folded_keeps_its_branches() {
    let ur5 = six_joints("standard", UR5, [0.0; 3]);
    let numeric = NumericModel::new(&ur5).unwrap();
    let mut next = angles(12345);
    for k in 0..300 {
        let elbow = if k % 2 == 0 { 0.0 } else { PI };
        let q = [next(), next(), elbow, next(), next(), next()];
        let pose = numeric.forward_kinematics(&q);
        let mut outside = pose;
        for i in 0..3 {
            outside[(i, 3)] *= 1.0 + 1e-9;
        }
        reached_at_the_edge(&ur5, &numeric, &q, &outside, 1e-6);
    }
}

/// A wrist centre on the circle the shoulder's offset leaves about axis 1 (the bundled Puma's wrist
/// straight above its shoulder, where its two shoulders meet) keeps its branches: the square under
/// their root fell below zero by rounding, and 102 of these 300 poses had no branch. Every branch
/// reaches the pose; the joint values are fixed there only to about √ε times the arm's leverage
/// (2·10⁻⁵ at most here), so the nearest branch is held to 10⁻⁴. The same targets moved 10⁻⁹ of
/// their distance toward axis 1, out of reach, get no wrong branch.
#[test]
fn a_wrist_centre_where_the_shoulders_meet_keeps_its_branches() {
    let puma = RobotSpec::from_toml_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../generated/robots/puma560.toml"
    ))
    .unwrap();
    let numeric = NumericModel::new(&puma).unwrap();
    let mut next = angles(777);
    let mut cases = 0;
    for _ in 0..300 {
        let (q1, q2, q4, q5, q6) = (next(), 0.5 * next(), next(), next(), next());
        // With q1 = 0 the wrist centre (the tool's origin: d6 = 0) is over axis 1 where its
        // x is zero: bisect q3 for it.
        let x = |q3: f64| numeric.forward_kinematics(&[0.0, q2, q3, 0.0, 0.0, 0.0])[(0, 3)];
        let step = 2.0 * PI / 64.0;
        let Some(start) = (0..64)
            .map(|i| -PI + step * i as f64)
            .find(|&a| x(a).signum() != x(a + step).signum())
        else {
            continue;
        };
        let (mut lo, mut hi) = (start, start + step);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if x(mid).signum() == x(lo).signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        cases += 1;
        let q = [q1, q2, lo, q4, q5, q6];
        let pose = numeric.forward_kinematics(&q);
        let mut inside = pose;
        for i in 0..2 {
            inside[(i, 3)] *= 1.0 - 1e-9;
        }
        reached_at_the_edge(&puma, &numeric, &q, &inside, 1e-4);
    }
    assert!(cases > 250, "only {cases} cases");
}

/// At and next to the wrist's singularity of a three-parallel arm (the UR5, `q₅` at 0 or π
/// or within 10⁻¹⁴, where the targets' own rounding is as large as `q₅`) the turn of joints 2
/// to 4 is free but for its sum with joint 6. Every branch must still reach the pose (to
/// 1e-12), and every target keep its own shoulder's branches. With the pair alone, of these
/// 3 000 targets 36 got no branch and 82 lost their own shoulder's.
#[test]
fn a_three_parallel_wrist_at_its_singularity_keeps_its_branches() {
    let ur5 = six_joints("standard", UR5, [0.0; 3]);
    let numeric = NumericModel::new(&ur5).unwrap();
    let near = [0.0, 1e-16, 1e-15, 1e-14, PI, PI - 1e-15];
    let mut next = angles(777);
    for k in 0..3000 {
        let q = [next(), next(), next(), next(), near[k % near.len()], next()];
        keeps_its_shoulder(&ur5, &numeric, &q, 1e-9);
    }
}

/// The branches of `q`'s pose reach it, both ways ([`every_way_reaches`]), and one of them
/// has `q`'s own shoulder (joint 1 to `near`).
fn keeps_its_shoulder(spec: &RobotSpec, numeric: &NumericModel, q: &[f64; 6], near: f64) {
    let pose = numeric.forward_kinematics(q);
    let (_, pairs) = branches(spec, pose.as_slice());
    every_way_reaches(numeric, &pairs, &pose, &format!("q = {q:?}"));
    let own = pairs
        .iter()
        .any(|(b, _)| angle_gap(&b[..1], &q[..1]) < near);
    assert!(
        own,
        "q = {q:?}: {} branches, none of its shoulder",
        pairs.len()
    );
}

/// A three-parallel arm at the ends of its reach, at and near its wrist's singularity: the
/// elbow stretched or folded (`q₃` = 0 or π), or stretched with the offset in line with it, as
/// in the UR's upright home pose `[0, −π/2, 0, −π/2, 0, 0]` (which is also where its two
/// shoulders meet), with `q₅` from 0 to 10⁻² and π. There the target's own turn of joints 2
/// to 4 is one of the last that reach, and the pair's rounding (`ε / |sin q₅|`) left the
/// point just out of reach: with the weak lean alone, 152 of these 961 targets got no
/// branch (the home pose among them) and 25 more lost their own shoulder's. Every one must
/// keep its own shoulder's branches (to 10⁻⁶: where the shoulders meet they are fixed only to
/// about √ε), every branch reaching the pose to 1e-12.
#[test]
fn a_three_parallel_arm_at_the_ends_of_its_reach_keeps_its_branches() {
    let ur5 = six_joints("standard", UR5, [0.0; 3]);
    let numeric = NumericModel::new(&ur5).unwrap();
    let mut next = angles(2026);
    let mut targets = vec![[0.0, -PI / 2.0, 0.0, -PI / 2.0, 0.0, 0.0]];
    for q3 in [0.0, PI] {
        for q5 in [0.0, 1e-15, 1e-12, 1e-8, 1e-5, 1e-3, PI - 1e-8] {
            for _ in 0..40 {
                targets.push([next(), next(), q3, next(), q5, next()]);
            }
        }
    }
    // In line: D² within 10⁻⁶ of its greatest (the offset turned by up to 3·10⁻³).
    for off in [0.0, 1e-6, 1e-4, -3e-3] {
        for q5 in [0.0, 1e-13, 3e-10, 1e-7, 1e-4] {
            for k in 0..20 {
                let q2 = if k == 0 { -PI / 2.0 } else { next() };
                targets.push([next(), q2, 0.0, -PI / 2.0 + off, q5, next()]);
            }
        }
    }
    for q in &targets {
        keeps_its_shoulder(&ur5, &numeric, q, 1e-6);
    }
}
