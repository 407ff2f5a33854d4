//! What the command-line tests share: running the binary, and the bundled robots' files.
//! Each test file uses its own part of it.
#![allow(dead_code)]

use std::process::Command;

/// Runs `dh-verify` with `args`: its exit code, standard output and standard error.
pub fn dh_verify(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dh-verify"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The path of the bundled robot `stem`'s description.
pub fn robot(stem: &str) -> String {
    format!(
        "{}/../generated/robots/{stem}.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}
