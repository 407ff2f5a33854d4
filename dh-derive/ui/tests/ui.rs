//! Every bad-input message of the derive, as the compiler shows it to the user.

use std::path::PathBuf;
use std::process::Command;

/// The folder trybuild builds its test crate in, `<target>/tests/trybuild/dh-derive-ui`, wherever
/// the target directory is (`CARGO_TARGET_DIR` may point outside the workspace). A test case's
/// `spec = "data/…"` is relative to that crate's manifest, so the data files go there.
fn trybuild_crate_dir() -> PathBuf {
    let output = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    let metadata = String::from_utf8(output.stdout).expect("cargo metadata prints UTF-8");
    // The one string-valued key this needs, read without a JSON library.
    let key = "\"target_directory\":\"";
    let start = metadata
        .find(key)
        .expect("cargo metadata names the target directory")
        + key.len();
    let end = start + metadata[start..].find('"').expect("a closed string");
    PathBuf::from(metadata[start..end].replace("\\\\", "\\"))
        .join("tests")
        .join("trybuild")
        .join(env!("CARGO_PKG_NAME"))
}

#[test]
fn ui() {
    let data = trybuild_crate_dir().join("data");
    std::fs::create_dir_all(&data).expect("the trybuild folder can be written");
    let source = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ui/data");
    for entry in std::fs::read_dir(&source).expect("tests/ui/data exists") {
        let path = entry.expect("a readable entry").path();
        std::fs::copy(&path, data.join(path.file_name().expect("a file"))).expect("copied");
    }
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
    t.pass("tests/ui-pass/*.rs");
}
