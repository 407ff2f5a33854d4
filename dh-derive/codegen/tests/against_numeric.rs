//! The symbolic model, evaluated from its graph, against the numeric reference model.

use dh_codegen::SymbolicModel;
use dh_model::arbitrary::robot_and_state;
use dh_model::nalgebra::{DMatrix, DVector};
use dh_model::numeric::max_abs;
use dh_model::{NumericModel, RobotSpec};
use proptest::prelude::*;

fn close(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>, floor: f64) -> Result<(), String> {
    within(what, got, want, 1e-9 * max_abs(want).max(floor))
}

fn within(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>, tol: f64) -> Result<(), String> {
    let err = max_abs(&(got - want));
    if err <= tol {
        Ok(())
    } else {
        Err(format!(
            "{what}: error {err:e} > {tol:e}\n got {got}\nwant {want}"
        ))
    }
}

fn col(v: DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

/// Every function of the symbolic model against the numeric one at one state.
pub fn compare(spec: &RobotSpec, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<(), String> {
    let sym = SymbolicModel::new(spec).expect("a valid spec");
    let num = NumericModel::new(spec).unwrap();
    let m = num.mass_matrix(q);
    // Scales below which entries are rounding noise of the larger ones.
    let torque = max_abs(&m).max(1.0) * 10.0;
    let fk = |t: dh_model::nalgebra::Matrix4<f64>| DMatrix::from_column_slice(4, 4, t.as_slice());
    close(
        "T",
        &fk(sym.forward_kinematics(q)),
        &fk(num.forward_kinematics(q)),
        1.0,
    )?;
    let (frames, want) = (sym.link_frames(q), num.link_frames(q));
    if frames.len() != want.len() {
        return Err(format!("{} link frames, not {}", frames.len(), want.len()));
    }
    for (k, (a, b)) in frames.into_iter().zip(want).enumerate() {
        close(&format!("frame {k}"), &fk(a), &fk(b), 1.0)?;
    }
    close("J", &sym.jacobian(q), &num.jacobian(q), 1.0)?;
    let (pose, jac) = sym.forward_kinematics_and_jacobian(q);
    close("T (with J)", &fk(pose), &fk(num.forward_kinematics(q)), 1.0)?;
    close("J (with T)", &jac, &num.jacobian(q), 1.0)?;
    close("M", &sym.mass_matrix(q), &m, 1.0)?;
    close(
        "C",
        &sym.coriolis_matrix(q, qd),
        &num.coriolis_matrix(q, qd),
        torque,
    )?;
    close(
        "G",
        &col(sym.gravity_torques(q)),
        &col(num.gravity_torques(q)),
        torque,
    )?;
    let tau = num.inverse_dynamics(q, qd, qdd);
    close(
        "tau",
        &col(sym.inverse_dynamics(q, qd, qdd)),
        &col(tau.clone()),
        torque,
    )?;
    let qdd_back = sym
        .forward_dynamics(q, qd, tau.as_slice())
        .ok_or("forward dynamics found M singular")?;
    let want = DVector::from_column_slice(qdd);
    let err = max_abs(&(&qdd_back - &want));
    if err > 1e-6 * max_abs(&want).max(1.0) {
        return Err(format!("forward dynamics: error {err:e}"));
    }
    let (t, u) = (sym.kinetic_energy(q, qd), sym.potential_energy(q));
    let (tn, un) = (num.kinetic_energy(q, qd), num.potential_energy(q));
    if (t - tn).abs() > 1e-9 * tn.abs().max(1.0) || (u - un).abs() > 1e-9 * un.abs().max(1.0) {
        return Err(format!("energies: T {t} vs {tn}, U {u} vs {un}"));
    }
    let speed = qd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
    close(
        "J̇ q̇",
        &col(sym.jacobian_drift(q, qd)),
        &col(num.jacobian_drift(q, qd)),
        speed * speed,
    )?;
    close(
        "F",
        &col(sym.friction_torques(qd)),
        &col(num.friction_torques(qd)),
        1.0,
    )?;
    close(
        "Y",
        &sym.regressor(q, qd, qdd),
        &num.regressor(q, qd, qdd),
        torque,
    )?;
    with_base_parameters(&sym, &num, q, qd, qdd, torque)?;
    derivatives(&sym, &num, q, qd, qdd, &tau, &m)
}

/// The run-time-parameter functions given the base parameters of the spec's own values are
/// the spec's functions (with the `base-parameters` feature; without it they do not exist).
fn with_base_parameters(
    sym: &SymbolicModel,
    num: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    torque: f64,
) -> Result<(), String> {
    let Some(base) = sym.generated().base_parameters() else {
        return Ok(());
    };
    let beta = base.to_base(&num.spec().parameters());
    let tau = col(num.inverse_dynamics(q, qd, qdd));
    let missing = "a run-time-parameter function is missing with the feature on";
    let yb = sym.base_regressor(q, qd, qdd).ok_or(missing)?;
    close(
        "Y_b β",
        &col(yb * DVector::from_vec(beta.clone())),
        &tau,
        torque,
    )?;
    let with = sym
        .inverse_dynamics_with(q, qd, qdd, &beta)
        .ok_or(missing)?;
    close("τ(β)", &col(with), &tau, torque)?;
    let g = sym.gravity_torques_with(q, &beta).ok_or(missing)?;
    close("G(β)", &col(g), &col(num.gravity_torques(q)), torque)?;
    let m = sym.mass_matrix_with(q, &beta).ok_or(missing)?;
    close("M(β)", &m, &num.mass_matrix(q), 1.0)
}

/// The dynamics' derivatives against the numeric model's central differences, to its
/// stencil's error (`dh_model::numeric` states it) and, for forward dynamics, `M⁻¹`'s
/// magnification of it.
fn derivatives(
    sym: &SymbolicModel,
    num: &NumericModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &DVector<f64>,
    m: &DMatrix<f64>,
) -> Result<(), String> {
    let speed = qd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
    let ms = max_abs(m).max(1e-12);
    let viscous = num
        .spec()
        .links
        .iter()
        .fold(0.0_f64, |a, l| a.max(l.viscous));
    let scale_q = ms * (speed * speed + max_abs(&DVector::from_column_slice(qdd)))
        + max_abs(&num.gravity_torques(q));
    let scale_qd = ms * speed + viscous;
    let (dq, dqd) = sym.inverse_dynamics_derivatives(q, qd, qdd);
    let (want_dq, want_dqd) = num.inverse_dynamics_derivatives(q, qd, qdd);
    within("∂τ/∂q", &dq, &want_dq, 1e-8 * scale_q)?;
    within("∂τ/∂q̇", &dqd, &want_dqd, 1e-9 * scale_qd)?;
    let (fq, fqd, inverse) = sym
        .forward_dynamics_derivatives(q, qd, tau.as_slice())
        .ok_or("forward dynamics' derivatives found M singular")?;
    // A point of the numeric stencil may be singular where the state is not.
    let Ok((want_fq, want_fqd, want_inverse)) =
        num.forward_dynamics_derivatives(q, qd, tau.as_slice())
    else {
        return Ok(());
    };
    let eig = m.clone().symmetric_eigenvalues();
    let magnification = (eig.max() / eig.min()).abs() / eig.min().abs();
    within("M⁻¹", &inverse, &want_inverse, 1e-12 * magnification)?;
    within("∂q̈/∂q", &fq, &want_fq, 1e-9 * magnification * scale_q)?;
    within("∂q̈/∂q̇", &fqd, &want_fqd, 1e-10 * magnification * scale_qd)
}

/// The bundled robot `file` (its TOML's name without extension).
fn bundled(file: &str) -> RobotSpec {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../generated/robots");
    RobotSpec::from_toml_file(format!("{dir}/{file}.toml")).unwrap()
}

#[test]
fn bundled_reference_robots_match_the_numeric_model() {
    for file in ["twolink", "puma560", "stanford", "panda", "paper-2r"] {
        let spec = bundled(file);
        let n = spec.dof();
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.4 * i as f64).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.7 - 0.3 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| -0.5 + 0.2 * i as f64).collect();
        if let Err(e) = compare(&spec, &q, &qd, &qdd) {
            panic!("{file}: {e}");
        }
    }
}

// The random robots as two tests of half proptest's number of cases each, drawn independently:
// as many robots as one test would check, on two threads of the test harness instead of one
// (this test was one core's work for most of this binary's time).
proptest! {
    #![proptest_config(ProptestConfig::with_cases(ProptestConfig::default().cases.div_ceil(2)))]
    #[test]
    fn random_robots_match_the_numeric_model((spec, (q, qd, qdd)) in robot_and_state(1..=8)) {
        compare(&spec, &q, &qd, &qdd).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn more_random_robots_match_the_numeric_model((spec, (q, qd, qdd)) in robot_and_state(1..=8)) {
        compare(&spec, &q, &qd, &qdd).map_err(TestCaseError::fail)?;
    }
}

// A light last link (its mass, inertia and rotor 1e-20 of a random arm's): the arm is not
// degenerate, and the judge and the code agree on whether forward dynamics exists. The judge
// once took that joint's exact `M_jj` for rounding of the arm's largest entry and called the
// arm degenerate.
proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn a_light_last_link_keeps_forward_dynamics((spec, (q, qd, qdd)) in robot_and_state(2..=4)) {
        let regular = NumericModel::new(&spec).unwrap().degeneracy().is_none();
        prop_assume!(regular);
        let mut spec = spec;
        let last = spec.links.last_mut().unwrap();
        last.mass *= 1e-20;
        last.inertia *= 1e-20;
        last.armature *= 1e-20;
        let sym = SymbolicModel::new(&spec).expect("a valid spec");
        let num = NumericModel::new(&spec).unwrap();
        prop_assert_eq!(num.degeneracy(), None);
        let tau = num.inverse_dynamics(&q, &qd, &qdd);
        let by_judge = num.forward_dynamics(&q, &qd, tau.as_slice());
        let by_code = sym.forward_dynamics(&q, &qd, tau.as_slice());
        prop_assert_eq!(by_judge.is_ok(), by_code.is_some(), "M = {}", num.mass_matrix(&q));
    }
}

/// Two joint axes 0.0009 rad from parallel: the base parameters' combinations `K` then have
/// true terms of 1e-10 to 1e-9 of their columns' size, which `M(β)` needs to meet `M` to 1e-9.
/// When they were taken for rounding and dropped, `M(β)` missed by 2.6e-9 (found by the random
/// robots above, shrunk by proptest).
#[test]
fn nearly_parallel_axes_keep_m_of_the_base_parameters() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    let spec = RobotSpec::from_toml_file(format!("{dir}/nearly_parallel_axes.toml")).unwrap();
    let q = [
        0.0,
        -0.8973716566244658,
        -1.7102574637806829,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    let rest = [0.0; 7];
    compare(&spec, &q, &rest, &rest).unwrap();
}

#[test]
fn a_joint_that_moves_nothing_has_no_forward_dynamics() {
    // Modified DH: link 2's point mass sits on joint 2's axis, so M22 = 0 at every q.
    let spec = RobotSpec::from_toml_str(
        "name = \"limp\"\nconvention = \"modified\"\ngravity = [9.81, 0.0, 0.0]\n\
         [[link]]\nmass = 0.1\ncom = [0.1, 0.0, 0.0]\n[[link]]\na = 0.2\nmass = 0.04\n",
    )
    .unwrap();
    let sym = SymbolicModel::new(&spec).expect("a valid spec");
    let num = NumericModel::new(&spec).unwrap();
    for q in [[0.1, 0.2], [1.0, -2.0]] {
        assert_eq!(sym.forward_dynamics(&q, &[0.0, 0.0], &[1.0, 1.0]), None);
        assert!(num.forward_dynamics(&q, &[0.0, 0.0], &[1.0, 1.0]).is_err());
        // M itself still agrees, and is singular as it should be.
        let m = sym.mass_matrix(&q);
        close("M", &m, &num.mass_matrix(&q), 1.0).unwrap();
        assert_eq!(m[(1, 1)], 0.0);
    }
    assert!(
        dh_codegen::expand_pretty(&spec.clone().validated().unwrap(), "Limp")
            .unwrap()
            .contains("Always `None`")
    );
}

/// Legal numbers at the ends of their ranges: a last link's mass of 2.3e-308 kg (near the
/// smallest normal number), 1e-200 kg, and a first link of the largest mass and length
/// accepted. Every function is finite and meets the numeric model's to its absolute floor. (A
/// mass of 1.01e-320 kg, which the spec now refuses as subnormal, once made the mass matrix
/// NaN through hoisting; `graph::tests::extreme_numbers_are_not_hoisted` holds that fix.)
#[test]
fn extreme_legal_numbers_give_finite_values() {
    let planar = |m1: f64, a1: f64, m3: f64| {
        format!(
            "name = \"edge\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\n\
             [[link]]\na = {a1:e}\nmass = {m1:e}\ncom = [-0.5, 0.0, 0.0]\n\
             [[link]]\na = 1.0\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n\
             [[link]]\na = 1.0\nmass = {m3:e}\ncom = [-0.5, 0.0, 0.0]\n\
             [units]\nlength = \"m\"\n"
        )
    };
    let max_mass = dh_model::spec::MAX_MASS;
    let max_length = dh_model::spec::MAX_LENGTH;
    for (m1, a1, m3) in [
        (1.0, 1.0, 2.3e-308),
        (1.0, 1.0, 1e-200),
        (max_mass, max_length, 2.3e-308),
    ] {
        let spec = RobotSpec::from_toml_str(&planar(m1, a1, m3)).unwrap();
        let sym = SymbolicModel::new(&spec).expect("a valid spec");
        let num = NumericModel::new(&spec).unwrap();
        let (q, qd, qdd) = ([0.3, -1.1, 2.0], [0.7, -0.4, 0.2], [-0.5, 0.3, 0.9]);
        let m = num.mass_matrix(&q);
        let torque = max_abs(&m).max(1.0) * 10.0;
        let what = format!("m1 = {m1:e}, a1 = {a1:e}, m3 = {m3:e}");
        let checks = [
            ("M", sym.mass_matrix(&q), m.clone()),
            (
                "C",
                sym.coriolis_matrix(&q, &qd),
                num.coriolis_matrix(&q, &qd),
            ),
            (
                "G",
                col(sym.gravity_torques(&q)),
                col(num.gravity_torques(&q)),
            ),
            (
                "tau",
                col(sym.inverse_dynamics(&q, &qd, &qdd)),
                col(num.inverse_dynamics(&q, &qd, &qdd)),
            ),
            (
                "Y",
                sym.regressor(&q, &qd, &qdd),
                num.regressor(&q, &qd, &qdd),
            ),
            (
                "∂τ/∂q",
                sym.inverse_dynamics_derivatives(&q, &qd, &qdd).0,
                num.inverse_dynamics_derivatives(&q, &qd, &qdd).0,
            ),
        ];
        for (name, got, want) in checks {
            assert!(
                got.iter().all(|x| x.is_finite()),
                "{what}: {name} is not finite: {got}"
            );
            close(name, &got, &want, torque).unwrap_or_else(|e| panic!("{what}: {e}"));
        }
        let t = sym.kinetic_energy(&q, &qd);
        let want = num.kinetic_energy(&q, &qd);
        assert!(
            (t - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{what}: T {t} vs {want}"
        );
    }
}

#[test]
fn an_invalid_spec_is_an_error_not_a_panic() {
    let mut spec = bundled("twolink");
    spec.links[1].mass = f64::NAN;
    let err = SymbolicModel::new(&spec).unwrap_err();
    assert!(
        err.to_string()
            .contains("link 2, key `mass`: NaN is not a finite number"),
        "{err}"
    );
}

/// The judge and the code agree on where forward dynamics exists, at singular and nearly
/// singular states: a folded 2R arm (massless link 1, a point mass at the tip) is singular at
/// q2 = 0 and nearly so close to it. The rule is `dh_model::PIVOT_TOLERANCE`: here the second
/// pivot is sin²q2 / (2 + 2 cos q2) of its diagonal, below 1e-12 for |q2| under about 2e-6.
#[test]
fn forward_dynamics_exists_where_both_models_say_so() {
    let spec = RobotSpec::from_toml_str(
        "name = \"folded\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\n\
         [[link]]\na = 1.0\n[[link]]\na = 1.0\nmass = 1.0\n",
    )
    .unwrap();
    let sym = SymbolicModel::new(&spec).expect("a valid spec");
    let num = NumericModel::new(&spec).unwrap();
    let (qd, tau) = ([0.3, -0.2], [1.0, 0.5]);
    for (q2, exists) in [
        (0.0, false),
        (1e-8, false),
        (-1e-6, false),
        // 1.56e-12 of the diagonal: above the rule's 1e-12 of M22, below 1e-12 of M12 (twice
        // M22 here), so a floor taken from the wrong entry of M is found.
        (2.5e-6, true),
        (1e-5, true),
        (1e-4, true),
        (0.3, true),
        (std::f64::consts::PI - 1e-5, true),
    ] {
        let q = [0.4, q2];
        let generated = sym.forward_dynamics(&q, &qd, &tau);
        let numeric = num.forward_dynamics(&q, &qd, &tau);
        assert_eq!(generated.is_some(), exists, "generated code at q2 = {q2:e}");
        assert_eq!(numeric.is_ok(), exists, "numeric model at q2 = {q2:e}");
        if let (Some(a), Ok(b)) = (generated, numeric) {
            // Near the singularity M⁻¹ magnifies rounding by up to 1 / sin²q2.
            let magnification = 1.0 / (q2.sin() * q2.sin());
            let err = max_abs(&(&a - &b));
            assert!(
                err <= 1e-14 * magnification * max_abs(&b).max(1.0),
                "q2 = {q2:e}: {a} vs {b}"
            );
        }
    }
}

/// Where a diagonal entry of M is exactly zero, its pivot is too, and `0 > 0` must not pass
/// for positive: joint 2's axis crosses joint 1's at right angles, and the only mass sits on
/// joint 1's axis when q2 = 0, so M = diag(0, m) there (and M11 = m sin²q2 elsewhere).
#[test]
fn a_vanishing_diagonal_of_m_has_no_forward_dynamics() {
    let spec = RobotSpec::from_toml_str(
        "name = \"mass-on-the-axis\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
         [units]\nangle = \"deg\"\n[[link]]\nalpha = 90.0\n[[link]]\nmass = 1.0\ncom = [0.0, 1.0, 0.0]\n",
    )
    .unwrap();
    let sym = SymbolicModel::new(&spec).expect("a valid spec");
    let num = NumericModel::new(&spec).unwrap();
    let (qd, tau) = ([0.3, -0.2], [1.0, 0.5]);
    for (q, exists) in [([0.4, 0.0], false), ([0.4, 0.5], true)] {
        let m = sym.mass_matrix(&q);
        if !exists {
            assert_eq!(m[(0, 0)], 0.0, "M11 at q = {q:?}");
        }
        assert_eq!(
            sym.forward_dynamics(&q, &qd, &tau).is_some(),
            exists,
            "at q = {q:?}"
        );
        assert_eq!(
            num.forward_dynamics(&q, &qd, &tau).is_ok(),
            exists,
            "at q = {q:?}"
        );
        assert_eq!(
            sym.forward_dynamics_derivatives(&q, &qd, &tau).is_some(),
            exists,
            "derivatives at q = {q:?}"
        );
    }
}

/// The evaluator's closed forms: every branch reaches the numeric model's pose, one is the
/// joint values, each branch computed alone is the same branch, and arms without a closed
/// form have none.
#[test]
fn closed_forms_reach_the_target_branch_by_branch() {
    let puma = bundled("puma560");
    let (sym, num) = (
        SymbolicModel::new(&puma).unwrap(),
        NumericModel::new(&puma).unwrap(),
    );
    for q in [
        [0.3, -0.5, 0.8, 1.1, -0.7, 0.2],
        [-1.2, 0.4, -0.3, -2.0, 1.3, 2.5],
    ] {
        let pose = num.forward_kinematics(&q);
        let found = sym
            .closed_form_ik(&pose)
            .expect("the Puma has a closed form");
        assert!(found.len() >= 2, "{} branches", found.len());
        let mut nearest = f64::INFINITY;
        for (b, branch) in &found {
            let err = (num.forward_kinematics(branch.as_slice()) - pose)
                .abs()
                .max();
            assert!(err < 1e-9, "branch {b} misses by {err:e}");
            nearest = nearest.min((branch - DVector::from_column_slice(&q)).abs().max());
        }
        assert!(nearest < 1e-9, "no branch is {q:?}");
        for b in 0..8 {
            let alone = sym.closed_form_ik_branch(&pose, b);
            match found.iter().find(|(k, _)| *k == b) {
                Some((_, branch)) => {
                    let alone = alone.unwrap_or_else(|| panic!("branch {b} alone is missing"));
                    assert!((alone - branch).abs().max() < 1e-9, "branch {b}");
                }
                None => assert_eq!(alone, None, "branch {b}"),
            }
        }
        assert_eq!(sym.closed_form_ik_branch(&pose, 8), None);
        assert_eq!(
            sym.closed_form_position_ik(&pose.fixed_view::<3, 1>(0, 3).into()),
            None
        );
    }
    // Out of reach: no branch, though each formula still returns numbers (NaN).
    let mut far = num.forward_kinematics(&[0.0; 6]);
    far[(0, 3)] += 10.0;
    assert_eq!(sym.closed_form_ik(&far), Some(Vec::new()));
    assert_eq!(sym.closed_form_ik_branch(&far, 0), None);
    let planar = bundled("twolink");
    let (sym, num) = (
        SymbolicModel::new(&planar).unwrap(),
        NumericModel::new(&planar).unwrap(),
    );
    let q = [0.4, 1.1];
    let position = num
        .forward_kinematics(&q)
        .fixed_view::<3, 1>(0, 3)
        .into_owned();
    let found = sym
        .closed_form_position_ik(&position)
        .expect("a planar arm");
    assert_eq!(found.len(), 2, "both elbows");
    for (b, branch) in &found {
        let reached = num.forward_kinematics(branch.as_slice());
        assert!((reached.fixed_view::<3, 1>(0, 3) - position).abs().max() < 1e-9);
        let alone = sym.closed_form_position_ik_branch(&position, *b).unwrap();
        assert!((alone - branch).abs().max() < 1e-12, "branch {b}");
    }
    assert_eq!(sym.closed_form_position_ik_branch(&position, 2), None);
    assert_eq!(sym.closed_form_ik(&num.forward_kinematics(&q)), None);
    let panda = SymbolicModel::new(&bundled("panda")).unwrap();
    assert_eq!(
        panda.closed_form_ik(&dh_model::nalgebra::Matrix4::identity()),
        None
    );
}
