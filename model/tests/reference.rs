//! The numeric model against the reference data (Robotics Toolbox, cross-checked with
//! Pinocchio): both DH conventions and a prismatic joint.

mod common;

use common::*;
use dh_model::nalgebra::DMatrix;
use dh_model::{NumericModel, RobotSpec};

fn col(v: dh_model::nalgebra::DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

#[test]
fn bundled_spec_files_are_the_reference_robots() {
    let data = reference();
    for (name, file) in REFERENCE_ROBOTS {
        let from_file = RobotSpec::from_toml_file(robots_dir().join(file)).unwrap();
        let mut from_data = spec_from_reference(name, &data[name]);
        from_data.name = from_file.name.clone();
        assert_eq!(
            from_file, from_data,
            "{file} differs from the reference data for {name}"
        );
    }
}

#[test]
fn every_reference_state_matches() {
    let data = reference();
    let mut checked = 0;
    for (name, file) in REFERENCE_ROBOTS {
        let spec = RobotSpec::from_toml_file(robots_dir().join(file)).unwrap();
        let model = NumericModel::new(&spec).unwrap();
        for (k, state) in data[name]["states"].as_array().unwrap().iter().enumerate() {
            let (q, qd, qdd) = (
                vector(&state["q"]),
                vector(&state["qd"]),
                vector(&state["qdd"]),
            );
            let at = format!("{name} state {k}");
            let rel = 1e-9;
            let fk = model.forward_kinematics(&q);
            assert_close(
                &format!("{at} T"),
                &DMatrix::from_column_slice(4, 4, fk.as_slice()),
                &matrix(&state["T"]),
                rel,
            );
            assert_close(
                &format!("{at} J0"),
                &model.jacobian(&q),
                &matrix(&state["J0"]),
                rel,
            );
            assert_close(
                &format!("{at} M (RNEA columns)"),
                &model.mass_matrix(&q),
                &matrix(&state["M"]),
                rel,
            );
            assert_close(
                &format!("{at} M (link Jacobians)"),
                &model.mass_matrix_from_jacobians(&q),
                &matrix(&state["M"]),
                rel,
            );
            assert_close(
                &format!("{at} C"),
                &model.coriolis_matrix(&q, &qd),
                &matrix(&state["C"]),
                rel,
            );
            assert_close(
                &format!("{at} G"),
                &col(model.gravity_torques(&q)),
                &col(dvector(&state["G"])),
                rel,
            );
            assert_close(
                &format!("{at} tau"),
                &col(model.inverse_dynamics(&q, &qd, &qdd)),
                &col(dvector(&state["tau"])),
                rel,
            );
            assert_close(
                &format!("{at} tau (Lagrangian, finite differences)"),
                &col(model.lagrangian_inverse_dynamics(&q, &qd, &qdd)),
                &col(dvector(&state["tau"])),
                1e-6,
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 32, "four robots of eight states each");
}

#[test]
fn forward_dynamics_recovers_the_reference_accelerations() {
    let data = reference();
    for (name, file) in REFERENCE_ROBOTS {
        let model = NumericModel::new(&RobotSpec::from_toml_file(robots_dir().join(file)).unwrap())
            .unwrap();
        for state in data[name]["states"].as_array().unwrap() {
            let (q, qd) = (vector(&state["q"]), vector(&state["qd"]));
            let qdd = model
                .forward_dynamics(&q, &qd, &vector(&state["tau"]))
                .unwrap();
            assert_close(
                &format!("{name} qdd"),
                &col(qdd),
                &col(dvector(&state["qdd"])),
                1e-7,
            );
        }
    }
}

#[test]
fn forward_dynamics_reports_a_singular_mass_matrix() {
    // The second link has no mass and no inertia: nothing resists its joint.
    let spec = RobotSpec::from_toml_str(
        "name = \"limp\"\nconvention = \"standard\"\ngravity = [0, 0, -9.81]\n\
         [[link]]\na = 1.0\nmass = 1.0\n[[link]]\na = 1.0\n",
    )
    .unwrap();
    let model = NumericModel::new(&spec).unwrap();
    assert_eq!(
        model.forward_dynamics(&[0.1, 0.2], &[0.0, 0.0], &[1.0, 1.0]),
        Err(dh_model::ModelError::SingularMassMatrix)
    );
}
