//! The toolbox's whole models, motors and friction included, against its own values
//! (`tests/data/rtb_full_reference.json`): `M` with the armatures, `G`, the friction torques
//! and `tau = M qdd + C qd + G + F`, to 1e-9 of each quantity's scale, through the TOML parser's
//! `[link.motor]` conversion and the numeric model.

mod common;

use common::{assert_close, dvector, matrix, whole_model_toml, whole_reference};
use dh_model::nalgebra::DMatrix;
use dh_model::{NumericModel, RobotSpec};

/// The robots of the data that have inertia (Orion5 is kinematics only).
const ROBOTS: &[&str] = &["Puma560", "Stanford", "Panda"];

fn col(v: dh_model::nalgebra::DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

#[test]
fn every_whole_model_state_matches_the_toolbox() {
    let data = whole_reference();
    for &name in ROBOTS {
        let robot = &data[name];
        let spec = RobotSpec::from_toml_str(&whole_model_toml(name, robot)).unwrap();
        let model = NumericModel::new(&spec).unwrap();
        let states = robot["states"].as_array().unwrap();
        assert_eq!(states.len(), 8, "{name}");
        for (k, s) in states.iter().enumerate() {
            let at = format!("{name} state {k}");
            let (q, qd, qdd) = (
                common::vector(&s["q"]),
                common::vector(&s["qd"]),
                common::vector(&s["qdd"]),
            );
            let rel = 1e-9;
            assert_close(
                &format!("{at} M"),
                &model.mass_matrix(&q),
                &matrix(&s["M"]),
                rel,
            );
            assert_close(
                &format!("{at} G"),
                &col(model.gravity_torques(&q)),
                &col(dvector(&s["G"])),
                rel,
            );
            assert_close(
                &format!("{at} friction"),
                &col(model.friction_torques(&qd)),
                &col(dvector(&s["friction"])),
                rel,
            );
            assert_close(
                &format!("{at} tau"),
                &col(model.inverse_dynamics(&q, &qd, &qdd)),
                &col(dvector(&s["tau"])),
                rel,
            );
            assert_close(
                &format!("{at} tau by the Lagrangian"),
                &col(model.lagrangian_inverse_dynamics(&q, &qd, &qdd)),
                &col(dvector(&s["tau"])),
                1e-6,
            );
            let back = model
                .forward_dynamics(&q, &qd, &common::vector(&s["tau"]))
                .unwrap();
            assert_close(
                &format!("{at} forward dynamics"),
                &col(back),
                &col(dvector(&s["qdd"])),
                1e-7,
            );
        }
    }
}

#[test]
fn the_toolbox_puma_needs_its_motors_torque() {
    // The numbers: at the data's first state the whole Puma needs tens of N·m at joint
    // 1, its rigid bodies alone a few. So the motors are not a rounding matter.
    let data = whole_reference();
    let s = &data["Puma560"]["states"][0];
    let tau = dvector(&s["tau"]);
    let spec = RobotSpec::from_toml_str(&whole_model_toml("puma", &data["Puma560"])).unwrap();
    let rigid = RobotSpec {
        links: spec
            .links
            .iter()
            .map(|l| dh_model::LinkSpec {
                armature: 0.0,
                viscous: 0.0,
                coulomb: [0.0, 0.0],
                ..l.clone()
            })
            .collect(),
        ..spec.clone()
    };
    let (q, qd, qdd) = (
        common::vector(&s["q"]),
        common::vector(&s["qd"]),
        common::vector(&s["qdd"]),
    );
    let rigid_tau = NumericModel::new(&rigid)
        .unwrap()
        .inverse_dynamics(&q, &qd, &qdd);
    assert!(
        tau[0].abs() > 10.0 * rigid_tau[0].abs(),
        "{tau} vs {rigid_tau}"
    );
}

#[test]
fn the_bundled_whole_puma_is_the_reference_puma() {
    let data = whole_reference();
    let from_data =
        RobotSpec::from_toml_str(&whole_model_toml("puma560-motors", &data["Puma560"])).unwrap();
    let bundled =
        RobotSpec::from_toml_file(common::robots_dir().join("puma560-motors.toml")).unwrap();
    assert_eq!(bundled, from_data);
    // The conversion, by hand for joint 1: G = -62.6111, Jm = 2e-4, B = 1.48e-3,
    // Tc = [0.395, -0.435].
    let g: f64 = -62.6111;
    let link = &bundled.links[0];
    assert!((link.armature - g * g * 2e-4).abs() < 1e-15);
    assert!((link.viscous - g * g * 1.48e-3).abs() < 1e-15);
    assert!((link.coulomb[0] - 62.6111 * 0.395).abs() < 1e-12);
    assert!((link.coulomb[1] + 62.6111 * 0.435).abs() < 1e-12);
}

/// Every robot of the data, Orion5 included: the tool's pose `base · chain · tool` and the
/// Jacobian of the tool point in the world frame, to 1e-12.
#[test]
fn every_whole_model_pose_and_jacobian_match_the_toolbox() {
    let data = whole_reference();
    for name in ["Puma560", "Stanford", "Panda", "Orion5"] {
        let robot = &data[name];
        let spec = RobotSpec::from_toml_str(&whole_model_toml(name, robot)).unwrap();
        let model = NumericModel::new(&spec).unwrap();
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

/// The placements written in the TOML are the toolbox's `base` and `tool` matrices.
#[test]
fn the_written_placements_are_the_toolbox_matrices() {
    let data = whole_reference();
    for name in ["Puma560", "Stanford", "Panda", "Orion5"] {
        let robot = &data[name];
        let spec = RobotSpec::from_toml_str(&whole_model_toml(name, robot)).unwrap();
        for (key, placement) in [("base", spec.base), ("tool", spec.tool)] {
            let t = placement.transform();
            assert_close(
                &format!("{name} {key}"),
                &DMatrix::from_column_slice(4, 4, t.as_slice()),
                &matrix(&robot[key]),
                1e-15,
            );
        }
    }
    // The data's Panda has a tool and the Orion5 both: the check above is not of identities.
    assert!(!data["Panda"]["tool"][0][1].as_f64().unwrap().eq(&0.0));
    assert!(!data["Orion5"]["base"][0][3].as_f64().unwrap().eq(&0.0));
}
