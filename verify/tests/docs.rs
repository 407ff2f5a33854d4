//! The review pages in docs/review/ are what the generator emits now.
//!
//! Regenerate with `DH_UPDATE_DOCS=1 cargo test -p dh-verify --test docs`, then review the diff.

use dh_model::ValidSpec;
use dh_verify::review::{BUNDLED, page};

#[test]
fn review_pages_are_fresh() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let update = std::env::var_os("DH_UPDATE_DOCS").is_some();
    std::fs::create_dir_all(root.join("docs/review")).unwrap();
    let reference: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("model/tests/data/rtb_reference.json")).unwrap(),
    )
    .unwrap();
    let mut stale = Vec::new();
    for (stem, ty) in BUNDLED {
        let spec =
            ValidSpec::from_toml_file(root.join(format!("generated/robots/{stem}.toml"))).unwrap();
        let text = page(stem, ty, &spec, reference.get(ty));
        let path = root.join(format!("docs/review/{stem}.md"));
        if std::fs::read_to_string(&path).unwrap_or_default() != text {
            if update {
                std::fs::write(&path, text).unwrap();
            } else {
                stale.push(path.display().to_string());
            }
        }
    }
    assert!(
        stale.is_empty(),
        "stale review pages (DH_UPDATE_DOCS=1 regenerates them): {stale:?}"
    );
}

#[test]
fn the_point_mass_review_shows_the_paper_coefficients_in_the_code() {
    let spec = ValidSpec::from_toml_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/robots/paper-2r-point-mass.toml"
    ))
    .unwrap();
    let m = dh_codegen::Generated::new(&spec).method_pretty(dh_codegen::Method::MassMatrix);
    // (m1 + m2) r1² + m2 r2² and 2 m2 r1 r2 for r1 = 0.2032 m, r2 = 0.17526 m,
    // m1 = 0.021 kg, m2 = 0.04 kg.
    let (r1, r2, m1, m2) = (0.2032_f64, 0.17526_f64, 0.021_f64, 0.04_f64);
    for v in [
        (m1 + m2) * r1 * r1 + m2 * r2 * r2,
        2.0 * m2 * r1 * r2,
        m2 * r2 * r2,
    ] {
        let printed = format!("{v}");
        assert!(m.contains(&printed[..10]), "{printed} not in\n{m}");
    }
    assert!(m.contains("* c2 +"), "{m}");
}

/// The guide's "Check your robot in CI" shows the example crate's test as it is: the test that
/// compiles and runs in the workspace.
#[test]
fn the_guide_shows_the_example_crates_test_verbatim() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let guide = std::fs::read_to_string(root.join("docs/guide.md")).unwrap();
    let test = std::fs::read_to_string(root.join("examples/my-arm/tests/my_arm.rs")).unwrap();
    assert!(
        guide.contains(&format!("```rust,ignore\n{test}```")),
        "docs/guide.md, section 9, no longer shows examples/my-arm/tests/my_arm.rs as it is"
    );
}
