//! Properties of the numeric model on random robots (1 to 8 joints, both conventions,
//! prismatic joints, valid inertias): its routes agree with each other and with the physics.
//! 256 cases each by default; `PROPTEST_CASES` changes that.

use dh_model::NumericModel;
use dh_model::arbitrary::robot_and_state;
use dh_model::nalgebra::DVector;
use dh_model::numeric::lagrangian::five_point;
use dh_model::numeric::max_abs;
use proptest::prelude::*;

fn shifted(x: &[f64], dir: &[f64], h: f64) -> Vec<f64> {
    x.iter().zip(dir).map(|(a, b)| a + h * b).collect()
}

proptest! {
    #[test]
    fn mass_matrix_routes_agree_and_it_is_symmetric_positive_definite(
        (spec, (q, _, _)) in robot_and_state(1..=8)
    ) {
        let model = NumericModel::new(&spec).unwrap();
        let m = model.mass_matrix(&q);
        let m2 = model.mass_matrix_from_jacobians(&q);
        let scale = max_abs(&m);
        prop_assert!(max_abs(&(&m - &m2)) <= 1e-11 * scale, "RNEA columns {m} vs link Jacobians {m2}");
        prop_assert!(max_abs(&(&m - m.transpose())) <= 1e-12 * scale);
        prop_assert!(m.clone().cholesky().is_some(), "not positive definite: {m}");
    }

    #[test]
    fn mdot_minus_2c_is_skew_and_c_qd_is_the_velocity_torque(
        (spec, (q, qd, _)) in robot_and_state(1..=8)
    ) {
        let model = NumericModel::new(&spec).unwrap();
        // Ṁ along the motion, by a central difference in time (error ~ h² ≈ 1e-10 relative).
        let h = 1e-5;
        let mdot = (model.mass_matrix(&shifted(&q, &qd, h)) - model.mass_matrix(&shifted(&q, &qd, -h))) / (2.0 * h);
        let c = model.coriolis_matrix(&q, &qd);
        let s = &mdot - 2.0 * &c;
        // Rounding in the difference is about ε |M| / h, so the scale is |M| |qd|.
        let speed = qd.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
        let scale = max_abs(&mdot).max(max_abs(&c)).max(max_abs(&model.mass_matrix(&q)) * speed);
        prop_assert!(max_abs(&(&s + s.transpose())) <= 1e-7 * scale, "Ṁ - 2C not skew: {s}");
        let qdv = DVector::from_column_slice(&qd);
        let h_rnea = model.velocity_torques(&q, &qd);
        let torque_scale = max_abs(&h_rnea).max(max_abs(&model.mass_matrix(&q)) * speed * speed);
        prop_assert!(max_abs(&(&c * &qdv - &h_rnea)) <= 1e-11 * torque_scale);
    }

    #[test]
    fn newton_euler_equals_m_qdd_plus_c_qd_plus_g_plus_f_and_the_lagrangian(
        (spec, (q, qd, qdd)) in robot_and_state(1..=8)
    ) {
        let model = NumericModel::new(&spec).unwrap();
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        let (qdv, qddv) = (DVector::from_column_slice(&qd), DVector::from_column_slice(&qdd));
        let (m, c, g) = (model.mass_matrix(&q), model.coriolis_matrix(&q, &qd), model.gravity_torques(&q));
        let f = model.friction_torques(&qd);
        // Rounding follows the terms' sizes, not their sum: inertia and gravity can cancel.
        let scale = max_abs(&tau)
            .max(max_abs(&m) * max_abs(&qddv))
            .max(max_abs(&c) * max_abs(&qdv))
            .max(max_abs(&g))
            .max(max_abs(&f))
            .max(1e-6);
        let assembled = m * qddv + c * qdv + g + f;
        prop_assert!(max_abs(&(&tau - assembled)) <= 1e-11 * scale);
        let lagrange = model.lagrangian_inverse_dynamics(&q, &qd, &qdd);
        prop_assert!(max_abs(&(&tau - &lagrange)) <= 1e-6 * scale, "RNEA {tau} vs Lagrangian {lagrange}");
    }

    #[test]
    fn forward_dynamics_inverts_inverse_dynamics(
        (spec, (q, qd, qdd)) in robot_and_state(1..=8)
    ) {
        let model = NumericModel::new(&spec).unwrap();
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        let back = model.forward_dynamics(&q, &qd, tau.as_slice()).unwrap();
        let m = model.mass_matrix(&q);
        // The solve loses about cond(M) digits.
        let eig = m.clone().symmetric_eigenvalues();
        let cond = eig.max() / eig.min();
        let err = max_abs(&(&back - DVector::from_column_slice(&qdd)));
        prop_assert!(err <= 1e-13 * cond * 3.0, "error {err:e} with cond(M) = {cond:e}");
    }

    #[test]
    fn energies_match_m_and_g(
        (spec, (q, qd, _)) in robot_and_state(1..=8)
    ) {
        let model = NumericModel::new(&spec).unwrap();
        let qdv = DVector::from_column_slice(&qd);
        let t = model.kinetic_energy(&q, &qd);
        let quad = 0.5 * qdv.dot(&(model.mass_matrix(&q) * &qdv));
        prop_assert!((t - quad).abs() <= 1e-12 * t.abs().max(1e-9));
        // G is the gradient of U (five-point differences, error ~ 1e-12).
        let g = model.gravity_torques(&q);
        let h = 1e-3;
        for i in 0..q.len() {
            let mut e = vec![0.0; q.len()];
            e[i] = 1.0;
            let du = five_point(|s| model.potential_energy(&shifted(&q, &e, s)), h);
            prop_assert!((du - g[i]).abs() <= 1e-8 * max_abs(&g).max(1e-6), "dU/dq{i} = {du} vs G = {g}");
        }
    }

    #[test]
    fn jacobian_is_the_derivative_of_forward_kinematics(
        (spec, (q, qd, _)) in robot_and_state(1..=8)
    ) {
        let model = NumericModel::new(&spec).unwrap();
        let j = model.jacobian(&q);
        let twist = &j * DVector::from_column_slice(&qd);
        let h = 1e-5;
        let (tp, tm, t0) = (
            model.forward_kinematics(&shifted(&q, &qd, h)),
            model.forward_kinematics(&shifted(&q, &qd, -h)),
            model.forward_kinematics(&q),
        );
        let dt = (tp - tm) / (2.0 * h);
        let v = dt.fixed_view::<3, 1>(0, 3).into_owned();
        // Ṙ Rᵀ = [w]×.
        let w_hat = dt.fixed_view::<3, 3>(0, 0) * t0.fixed_view::<3, 3>(0, 0).transpose();
        let w = dh_model::nalgebra::Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]);
        // Truncation is ~h² of the twist; rounding in the difference is ~ε |T| / h ≈ 2e-11 |T|,
        // which decides when the robot barely moves.
        let rounding = 1e-9 * max_abs(&t0).max(1.0);
        let tol = 1e-8 * max_abs(&twist) + rounding;
        prop_assert!(max_abs(&(v - twist.fixed_rows::<3>(0))) <= tol, "linear rows");
        prop_assert!(max_abs(&(w - twist.fixed_rows::<3>(3))) <= tol, "angular rows");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The regressor times the description's parameters is inverse dynamics, and the
    /// regressor is linear in the parameters: another arm's parameters give that arm's torques.
    #[test]
    fn regressor_times_parameters_is_inverse_dynamics(
        (spec, (q, qd, qdd)) in robot_and_state(1..=7),
        other in dh_model::arbitrary::robot_spec(7..=7),
    ) {
        let model = NumericModel::new(&spec).unwrap();
        let y = model.regressor(&q, &qd, &qdd);
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        let p = DVector::from_vec(spec.parameters());
        let scale = max_abs(&tau).max(max_abs(&y) * max_abs(&p)).max(1e-6);
        prop_assert!(max_abs(&(&y * &p - &tau)) <= 1e-10 * scale, "Y π {} vs τ {tau}", &y * &p);
        // The same chain with another arm's inertia and motors: Y is the chain's alone.
        let mut changed = spec.clone();
        for (link, donor) in changed.links.iter_mut().zip(&other.links) {
            link.mass = donor.mass;
            link.com = donor.com;
            link.inertia = donor.inertia;
            link.armature = donor.armature;
            link.viscous = donor.viscous;
            link.coulomb = donor.coulomb;
        }
        let changed_model = NumericModel::new(&changed).unwrap();
        let tau2 = changed_model.inverse_dynamics(&q, &qd, &qdd);
        let p2 = DVector::from_vec(changed.parameters());
        let scale2 = max_abs(&tau2).max(max_abs(&y) * max_abs(&p2)).max(1e-6);
        prop_assert!(max_abs(&(&y * &p2 - &tau2)) <= 1e-10 * scale2);
    }
}

proptest! {
    /// A base only places the arm: the same arm unmounted sees gravity turned by the base's
    /// rotation, `Rᵀ g`, and has the same `M`, `C`, `G` and torques; its tool's pose is the
    /// base's transform times the unmounted one, and its Jacobian the unmounted one with both
    /// halves turned by `R`. The tool is the last link frame times the tool's transform, its
    /// Jacobian the last frame's carried to the tool point.
    #[test]
    fn a_base_turns_gravity_and_places_the_kinematics_and_a_tool_extends_the_last_frame(
        (spec, (q, qd, qdd)) in robot_and_state(1..=7)
    ) {
        let model = NumericModel::new(&spec).unwrap();
        let r = spec.base.rotation();
        let unmounted_spec = dh_model::RobotSpec {
            base: dh_model::Placement::IDENTITY,
            tool: dh_model::Placement::IDENTITY,
            gravity: r.transpose() * spec.gravity,
            ..spec.clone()
        };
        let unmounted = NumericModel::new(&unmounted_spec).unwrap();
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        let scale = max_abs(&tau).max(max_abs(&model.mass_matrix(&q))).max(1.0);
        for (what, a, b) in [
            ("tau", tau.clone(), unmounted.inverse_dynamics(&q, &qd, &qdd)),
            ("G", model.gravity_torques(&q), unmounted.gravity_torques(&q)),
        ] {
            prop_assert!(max_abs(&(&a - &b)) <= 1e-11 * scale, "{what}: {a} vs {b}");
        }
        prop_assert!(max_abs(&(model.mass_matrix(&q) - unmounted.mass_matrix(&q))) <= 1e-11 * scale);
        prop_assert!(
            max_abs(&(model.coriolis_matrix(&q, &qd) - unmounted.coriolis_matrix(&q, &qd)))
                <= 1e-11 * scale
        );

        let last = *unmounted.link_frames(&q).last().unwrap();
        let want = spec.base.transform() * last * spec.tool.transform();
        let got = model.forward_kinematics(&q);
        prop_assert!((got - want).abs().max() <= 1e-12 * want.abs().max(), "{got} vs {want}");
        let frames = model.link_frames(&q);
        prop_assert!((frames.last().unwrap() - spec.base.transform() * last).abs().max() <= 1e-12 * want.abs().max());

        // The unmounted last frame's Jacobian, carried to the tool point: v += w × arm.
        let j0 = unmounted.jacobian(&q);
        let arm = last.fixed_view::<3, 3>(0, 0) * spec.tool.xyz;
        let mut carried = j0.clone();
        for col in 0..spec.dof() {
            let w = j0.fixed_view::<3, 1>(3, col).into_owned();
            let v = j0.fixed_view::<3, 1>(0, col) + w.cross(&arm);
            carried.fixed_view_mut::<3, 1>(0, col).copy_from(&(r * v));
            carried.fixed_view_mut::<3, 1>(3, col).copy_from(&(r * w));
        }
        let j = model.jacobian(&q);
        prop_assert!(max_abs(&(&j - &carried)) <= 1e-12 * max_abs(&j).max(1.0), "{j} vs {carried}");
    }
}
