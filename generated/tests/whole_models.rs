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
