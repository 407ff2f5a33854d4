//! Loads a robot description and prints its M, C and G at a state.
//!
//! `cargo run -p dh-model --example dynamics_at_a_state [SPEC.toml]`
//! (default: the bundled Puma 560).

use std::process::ExitCode;

use dh_model::{NumericModel, RobotSpec};

fn main() -> ExitCode {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../generated/robots/puma560.toml"
        )
        .to_string()
    });
    let spec = match RobotSpec::from_toml_file(&path) {
        Ok(spec) => spec,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let model = match NumericModel::new(&spec) {
        Ok(model) => model,
        Err(e) => {
            eprintln!("{path}: {e}");
            return ExitCode::from(2);
        }
    };
    let n = model.dof();
    // A fixed, unremarkable state: every joint at 0.3 (rad or m), moving at 0.5 per second.
    let q = vec![0.3; n];
    let qd = vec![0.5; n];
    println!(
        "{} ({n} joints, {} DH) at q = {q:?}, qd = {qd:?}",
        spec.name,
        spec.convention.as_str()
    );
    println!("M(q) ={:.6}", model.mass_matrix(&q));
    println!("C(q, qd) ={:.6}", model.coriolis_matrix(&q, &qd));
    println!("G(q) ={:.6}", model.gravity_torques(&q).transpose());
    ExitCode::SUCCESS
}
