//! Generated code builds in a `#![no_std]` crate whose dh-model and nalgebra have no `std`.

use std::process::Command;

#[test]
fn no_std_build() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let read = |path: &str| std::fs::read_to_string(format!("{root}/{path}")).unwrap();
    assert_eq!(
        read("generated/no-std-check/robots/puma560.toml"),
        read("generated/robots/puma560.toml"),
        "the no_std crate's copy of the Puma's description differs from the bundled one"
    );
    let output = Command::new(env!("CARGO"))
        .args(["build", "--quiet", "--manifest-path"])
        .arg(format!("{root}/generated/no-std-check/Cargo.toml"))
        // Under the target directory in use, wherever it is, not the source tree's `target/`.
        .env(
            "CARGO_TARGET_DIR",
            concat!(env!("CARGO_TARGET_TMPDIR"), "/no-std-check"),
        )
        .output()
        .expect("cargo runs");
    assert!(
        output.status.success(),
        "the no_std crate does not build:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    // What the crate links (proc-macro dependencies left out) has no `std` feature anywhere.
    let tree = Command::new(env!("CARGO"))
        .args([
            "tree",
            "--quiet",
            "-e",
            "normal,no-proc-macro",
            "-f",
            "{p} [{f}]",
            "--prefix",
            "none",
        ])
        .arg("--manifest-path")
        .arg(format!("{root}/generated/no-std-check/Cargo.toml"))
        .output()
        .expect("cargo runs");
    let tree = String::from_utf8_lossy(&tree.stdout);
    assert!(tree.contains("dh-model v"), "{tree}");
    assert!(tree.contains("nalgebra v"), "{tree}");
    for line in tree.lines() {
        let features = line.rsplit_once('[').map(|(_, f)| f).unwrap_or("");
        assert!(
            !features.split([',', ']']).any(|f| f == "std"),
            "a dependency of the no_std crate has std on: {line}"
        );
    }
}
