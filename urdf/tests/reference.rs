//! The three URDFs (UR5, Panda with its hand, SO-101) imported, written as TOML, read back, and
//! checked against Pinocchio's own URDF parser: the tip's pose and Jacobian, `M`, `G` and the
//! rigid-body torques, to 1e-9 of each quantity's scale, in both DH conventions.

use std::path::PathBuf;

use dh_model::nalgebra::{DMatrix, DVector};
use dh_model::{Convention, NumericModel, RobotSpec};
use dh_urdf::{ImportOptions, import_file};
use serde_json::Value;

fn data(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(file)
}

fn reference() -> Value {
    serde_json::from_str(&std::fs::read_to_string(data("urdf_reference.json")).unwrap()).unwrap()
}

#[path = "../../model/tests/common/mod.rs"]
mod common;
use common::{matrix, vector};

#[track_caller]
fn close(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>) {
    let scale = want.iter().fold(1e-3_f64, |a, b| a.max(b.abs()));
    let err = (got - want).amax();
    assert!(
        err <= 1e-9 * scale,
        "{what}: error {err:e} (scale {scale:e})\n got {got}\nwant {want}"
    );
}

fn col(v: DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

/// The spec imported from `name`'s URDF, through its written TOML.
pub fn imported_spec(name: &str, convention: Convention) -> RobotSpec {
    let r = &reference()[name];
    let options = ImportOptions {
        tip: Some(r["tip"].as_str().unwrap().to_string()),
        convention,
        ..ImportOptions::default()
    };
    let imported = import_file(data(r["urdf"].as_str().unwrap()), &options).unwrap();
    let rows: Vec<&str> = imported.rows.iter().map(|s| s.joint.as_str()).collect();
    let joints: Vec<&str> = r["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_str().unwrap())
        .collect();
    assert_eq!(rows, joints, "{name}: the chain's joints, in order");
    let text = imported.to_toml();
    let spec = RobotSpec::from_toml_str(&text).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
    assert_eq!(
        spec, imported.spec,
        "{name}: the TOML reads back as the spec"
    );
    spec
}

#[test]
fn imported_urdfs_match_pinocchio() {
    let reference = reference();
    for name in ["ur5", "panda", "so101"] {
        for convention in [Convention::Modified, Convention::Standard] {
            let spec = imported_spec(name, convention);
            let model = NumericModel::new(&spec).unwrap();
            for (k, s) in reference[name]["states"]
                .as_array()
                .unwrap()
                .iter()
                .enumerate()
            {
                let at = format!("{name} ({}) state {k}", convention.as_str());
                let (q, qd, qdd) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
                let t = model.forward_kinematics(&q);
                close(
                    &format!("{at} T"),
                    &DMatrix::from_column_slice(4, 4, t.as_slice()),
                    &matrix(&s["T"]),
                );
                close(&format!("{at} J0"), &model.jacobian(&q), &matrix(&s["J0"]));
                close(&format!("{at} M"), &model.mass_matrix(&q), &matrix(&s["M"]));
                close(
                    &format!("{at} G"),
                    &col(model.gravity_torques(&q)),
                    &DMatrix::from_column_slice(q.len(), 1, &vector(&s["G"])),
                );
                // Pinocchio's RNEA is the rigid body's; the import adds the URDF's damping.
                let rigid = model.inverse_dynamics(&q, &qd, &qdd) - model.friction_torques(&qd);
                close(
                    &format!("{at} tau"),
                    &col(rigid),
                    &DMatrix::from_column_slice(q.len(), 1, &vector(&s["tau"])),
                );
            }
        }
    }
}

/// The UR5 the inverse-kinematics bench compiles is this import's output, not a stale copy.
#[test]
fn the_benchmarked_ur5_is_the_import_of_its_urdf() {
    let options = ImportOptions {
        tip: Some("tool0".into()),
        ..ImportOptions::default()
    };
    let fresh = import_file(data("ur5_robot.urdf"), &options)
        .unwrap()
        .to_toml();
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../verify/benches/ur5.toml");
    let kept = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        kept,
        fresh,
        "{} is stale: rewrite it with `dh-verify import urdf/tests/data/ur5_robot.urdf --tip tool0 --out verify/benches/ur5.toml`",
        path.display()
    );
}
