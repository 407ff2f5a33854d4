//! Helpers shared by the model's integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use dh_model::nalgebra::{DMatrix, DVector};
use dh_model::{Convention, JointKind, LinkSpec, RobotSpec};
use serde_json::Value;

/// The folder of the bundled robot specs.
pub fn robots_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../generated/robots")
}

/// The project's copy of the reference data.
pub fn reference() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/rtb_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The bundled spec file for each robot of the reference data.
pub const REFERENCE_ROBOTS: &[(&str, &str)] = &[
    ("TwoLink", "twolink.toml"),
    ("Puma560", "puma560.toml"),
    ("Stanford", "stanford.toml"),
    ("Panda", "panda.toml"),
];

pub fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

pub fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(vector).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

pub fn dvector(v: &Value) -> DVector<f64> {
    DVector::from_vec(vector(v))
}

/// A spec built straight from the reference data's link list (no TOML involved), with the
/// lumped-inertia flag the bundled files declare, for comparison with those files.
pub fn spec_from_reference(name: &str, robot: &Value) -> RobotSpec {
    let links = robot["links"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| {
            let joint = match l["joint"].as_str().unwrap() {
                "revolute" => JointKind::Revolute,
                _ => JointKind::Prismatic,
            };
            let inertia = matrix(&l["inertia"]);
            let (ixx, iyy, izz) = (inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)]);
            LinkSpec {
                joint,
                a: l["a"].as_f64().unwrap(),
                alpha: l["alpha"].as_f64().unwrap(),
                d: l["d"].as_f64().unwrap(),
                theta: l["theta"].as_f64().unwrap_or(0.0),
                offset: l["offset"].as_f64().unwrap(),
                mass: l["mass"].as_f64().unwrap(),
                com: dh_model::nalgebra::Vector3::from_vec(vector(&l["com"])),
                inertia: dh_model::nalgebra::Matrix3::from_iterator(
                    inertia.transpose().iter().copied(),
                ),
                limits: l["qlim"]
                    .as_array()
                    .map(|q| (q[0].as_f64().unwrap(), q[1].as_f64().unwrap())),
                lumped_inertia: ixx + iyy < izz || iyy + izz < ixx || izz + ixx < iyy,
                ..LinkSpec::default()
            }
        })
        .collect();
    RobotSpec {
        name: name.to_string(),
        convention: match robot["convention"].as_str().unwrap() {
            "standard" => Convention::Standard,
            _ => Convention::Modified,
        },
        gravity: dh_model::nalgebra::Vector3::from_vec(vector(&robot["gravity"])),
        links,
        base: dh_model::Placement::IDENTITY,
        tool: dh_model::Placement::IDENTITY,
    }
}

/// Largest absolute entry.
pub fn scale(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0_f64, |a, b| a.max(b.abs()))
}

/// `|got - want| <= rel * scale(want)` entrywise, with a floor on the scale so that exact
/// zeros in the reference compare sensibly.
#[track_caller]
pub fn assert_close(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>, rel: f64) {
    assert_eq!(got.shape(), want.shape(), "{what}: shape");
    let tol = rel * scale(want).max(1e-3);
    let err = scale(&(got - want));
    assert!(
        err <= tol,
        "{what}: max error {err:e} exceeds {tol:e}\n got {got}\nwant {want}"
    );
}

/// The project's copy of the toolbox's whole models (motors, friction, base, tool). Found
/// from any crate of the workspace: the generated robots' tests include this module too.
pub fn whole_reference() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../model/tests/data/rtb_full_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A TOML description of a robot of the whole-model reference data, written from the data's
/// own fields: the DH row, the inertia and each joint's motor as the toolbox stores it, in a
/// `[link.motor]` table (so that the parser's conversion to the joint side is what is tested).
pub fn whole_model_toml(name: &str, robot: &Value) -> String {
    let number = |v: &Value| format!("{:?}", v.as_f64().unwrap());
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        format!("[{}]", items.join(", "))
    };
    let mut out = format!(
        "name = \"{name}\"\nconvention = \"{}\"\ngravity = {}\n",
        robot["convention"].as_str().unwrap(),
        list(&vector(&robot["gravity"]))
    );
    for l in robot["links"].as_array().unwrap() {
        let i = matrix(&l["inertia"]);
        let (ixx, iyy, izz) = (i[(0, 0)], i[(1, 1)], i[(2, 2)]);
        out += "\n[[link]]\n";
        out += &format!("joint = \"{}\"\n", l["joint"].as_str().unwrap());
        for key in ["a", "alpha", "offset", "mass"] {
            out += &format!("{key} = {}\n", number(&l[key]));
        }
        match l["joint"].as_str().unwrap() {
            "revolute" => out += &format!("d = {}\n", number(&l["d"])),
            _ => out += &format!("theta = {}\n", number(&l["theta"])),
        }
        out += &format!("com = {}\n", list(&vector(&l["com"])));
        out += &format!(
            "inertia = {}\n",
            list(&[ixx, iyy, izz, i[(0, 1)], i[(0, 2)], i[(1, 2)]])
        );
        if ixx + iyy < izz || iyy + izz < ixx || izz + ixx < iyy {
            out += "lumped_inertia = true\n";
        }
        if l["qlim"].is_array() {
            out += &format!("limits = {}\n", list(&vector(&l["qlim"])));
        }
        out += "[link.motor]\n";
        out += &format!("inertia = {}\n", number(&l["motor_inertia"]));
        out += &format!("gear_ratio = {}\n", number(&l["gear_ratio"]));
        out += &format!("viscous = {}\n", number(&l["motor_viscous"]));
        out += &format!("coulomb = {}\n", list(&vector(&l["motor_coulomb"])));
    }
    out + whole_model_placements(name)
}

/// The base and tool the toolbox's models ship with, as a user writes them: the Panda's flange
/// 0.103 m along its last z axis and turned -45° about it, the Orion5 mounted 30.309 mm along
/// the world's x axis with its tool pitched a quarter turn. The data's own `base` and `tool`
/// matrices are what these are checked against.
pub fn whole_model_placements(name: &str) -> &'static str {
    match name {
        "Panda" => "\n[tool]\nxyz = [0.0, 0.0, 0.103]\nrpy = [0.0, 0.0, -0.7853981633974483]\n",
        "Orion5" => {
            "\n[base]\nxyz = [0.030309, 0.0, 0.0]\n[tool]\nrpy = [0.0, 1.5707963267948966, 0.0]\n"
        }
        _ => "",
    }
}
