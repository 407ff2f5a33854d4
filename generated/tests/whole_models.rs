//! The toolbox's whole models (motors, gearboxes, friction) against its own values: the
//! compiled `Puma560Motors`, and the generated functions of the Stanford arm and the Panda
//! through the IR evaluator, to 1e-9 of each quantity's scale.

#[path = "../../model/tests/common/mod.rs"]
mod common;

use common::{assert_close, dvector, matrix, whole_model_toml, whole_reference};
use dh_codegen::SymbolicModel;
use dh_generated::Puma560Motors;
use dh_model::nalgebra::{DMatrix, DVector, SVector};
use dh_model::{Robot, RobotSpec};

/// The toolbox's Orion5 as a user declares it in attributes, in millimetres and degrees,
/// mounted 30.309 mm along the world's x axis with its tool pitched a quarter turn. The
/// toolbox has no inertia for it: kinematics only.
#[derive(dh_derive::DhRobot)]
#[dh(name = "orion5", convention = "standard", gravity = [0.0, 0.0, -9.81])]
#[dh(units(length = "mm", angle = "deg"))]
#[dh(base(xyz = [30.309, 0.0, 0.0]), tool(rpy = [0.0, 90.0, 0.0]))]
#[dh(link(alpha = 90.0, d = 53.0))]
#[dh(link(a = 170.384, limits = [10.0, 122.5]))]
#[dh(link(a = -136.307, limits = [20.0, 340.0]))]
#[dh(link(a = 126.0, limits = [45.0, 315.0]))]
struct Orion5;

fn col(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v)
}

#[test]
fn the_compiled_whole_puma_matches_the_toolbox() {
    let data = whole_reference();
    for (k, s) in data["Puma560"]["states"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let at = format!("Puma560 state {k}");
        let v = |key: &str| SVector::<f64, 6>::from_vec(common::vector(&s[key]));
        let (q, qd, qdd, tau) = (v("q"), v("qd"), v("qdd"), v("tau"));
        let m = Puma560Motors.mass_matrix(&q);
        assert_close(
            &format!("{at} M"),
            &DMatrix::from_column_slice(6, 6, m.as_slice()),
            &matrix(&s["M"]),
            1e-9,
        );
        let checks = [
            ("G", Puma560Motors.gravity_torques(&q), "G"),
            ("friction", Puma560Motors.friction_torques(&qd), "friction"),
            ("tau", Puma560Motors.inverse_dynamics(&q, &qd, &qdd), "tau"),
        ];
        for (what, got, key) in checks {
            assert_close(
                &format!("{at} {what}"),
                &col(got.as_slice()),
                &col(dvector(&s[key]).as_slice()),
                1e-9,
            );
        }
        let back = Puma560Motors
            .forward_dynamics(&q, &qd, &tau)
            .expect("M is positive definite");
        assert_close(
            &format!("{at} forward dynamics"),
            &col(back.as_slice()),
            &col(qdd.as_slice()),
            1e-7,
        );
    }
}

#[test]
fn generated_whole_models_match_the_toolbox() {
    let data = whole_reference();
    for name in ["Stanford", "Panda"] {
        let robot = &data[name];
        let spec = RobotSpec::from_toml_str(&whole_model_toml(name, robot)).unwrap();
        let model = SymbolicModel::new(&spec).unwrap();
        for (k, s) in robot["states"].as_array().unwrap().iter().enumerate() {
            let at = format!("{name} state {k}");
            let (q, qd, qdd) = (
                common::vector(&s["q"]),
                common::vector(&s["qd"]),
                common::vector(&s["qdd"]),
            );
            assert_close(
                &format!("{at} M"),
                &model.mass_matrix(&q),
                &matrix(&s["M"]),
                1e-9,
            );
            let pairs: [(&str, DVector<f64>); 3] = [
                ("G", model.gravity_torques(&q)),
                ("friction", model.friction_torques(&qd)),
                ("tau", model.inverse_dynamics(&q, &qd, &qdd)),
            ];
            for (key, got) in pairs {
                assert_close(
                    &format!("{at} {key}"),
                    &col(got.as_slice()),
                    &col(dvector(&s[key]).as_slice()),
                    1e-9,
                );
            }
        }
    }
}

/// The generated kinematics with the toolbox's base and tool (the Panda's flange, the Orion5's
/// mounting and tool), through the IR evaluator: the tool's pose and the tool point's Jacobian
/// in the world frame, to 1e-12.
#[test]
fn generated_poses_and_jacobians_with_base_and_tool_match_the_toolbox() {
    let data = whole_reference();
    for name in ["Puma560", "Stanford", "Panda", "Orion5"] {
        let robot = &data[name];
        let spec = RobotSpec::from_toml_str(&whole_model_toml(name, robot)).unwrap();
        let model = SymbolicModel::new(&spec).unwrap();
        for (k, s) in robot["states"].as_array().unwrap().iter().enumerate() {
            let at = format!("{name} state {k}");
            let q = common::vector(&s["q"]);
            let t = model.forward_kinematics(&q);
            assert_close(
                &format!("{at} T"),
                &DMatrix::from_column_slice(4, 4, t.as_slice()),
                &matrix(&s["T"]),
                1e-12,
            );
            assert_close(
                &format!("{at} J0"),
                &model.jacobian(&q),
                &matrix(&s["J0"]),
                1e-12,
            );
        }
    }
}

/// The compiled Orion5, declared by attributes with its base and tool, against the toolbox's
/// tool poses and Jacobians, to 1e-12.
#[test]
fn the_compiled_orion5_with_base_and_tool_matches_the_toolbox() {
    let data = whole_reference();
    for (k, s) in data["Orion5"]["states"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let q = SVector::<f64, 4>::from_vec(common::vector(&s["q"]));
        let (t, j) = Orion5.forward_kinematics_and_jacobian(&q);
        assert_close(
            &format!("Orion5 state {k} T"),
            &DMatrix::from_column_slice(4, 4, t.as_slice()),
            &matrix(&s["T"]),
            1e-12,
        );
        assert_close(
            &format!("Orion5 state {k} J0"),
            &DMatrix::from_column_slice(6, 4, j.as_slice()),
            &matrix(&s["J0"]),
            1e-12,
        );
        let frames = Orion5.link_frames(&q);
        assert_close(
            &format!("Orion5 state {k} FK is the last frame and the tool"),
            &DMatrix::from_column_slice(4, 4, Orion5.forward_kinematics(&q).as_slice()),
            &DMatrix::from_column_slice(
                4,
                4,
                (frames[3] * Orion5.spec().tool.transform()).as_slice(),
            ),
            1e-15,
        );
    }
}
