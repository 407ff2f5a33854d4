//! The same spec gives byte-identical code: twice in one process, and in other processes
//! (whose hash maps are seeded differently).

use std::process::Command;

const ROBOTS: &[&str] = &["puma560", "panda", "stanford", "paper-2r"];

fn spec_path(stem: &str) -> String {
    format!(
        "{}/../generated/robots/{stem}.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn expansion_is_byte_identical_across_runs_and_processes() {
    for stem in ROBOTS {
        let spec = dh_model::ValidSpec::from_toml_file(spec_path(stem)).unwrap();
        let first = dh_codegen::expand_pretty(&spec, "Robot").unwrap();
        assert_eq!(
            first,
            dh_codegen::expand_pretty(&spec, "Robot").unwrap(),
            "{stem}: in-process"
        );
        for run in 0..2 {
            let out = Command::new(env!("CARGO_BIN_EXE_dh-verify"))
                .args(["expand", &spec_path(stem)])
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert_eq!(
                String::from_utf8(out.stdout).unwrap(),
                first,
                "{stem}: process {run}"
            );
        }
    }
}
