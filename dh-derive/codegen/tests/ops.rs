//! `ops` counts what the emitted code computes: checked against the text of the expansion.

use dh_codegen::{Generated, expand_pretty};
use dh_model::RobotSpec;

/// The sines and cosines a method's text computes: two for each angle of a batched
/// `sin_cos([..])` (both are computed, used or not) or a `.sin_cos()`, one for `.sin()` or `.cos()`.
fn trig_in(body: &str) -> usize {
    let mut n = 0;
    if let Some(start) = body.find("::dh_model::fused::sin_cos([") {
        let args = &body[start..];
        let args = &args[..args.find("])").expect("a closed batch")];
        n += 2 * (args.matches(',').count() + 1 - usize::from(args.trim_end().ends_with(',')));
    }
    n + 2 * body.matches(".sin_cos()").count()
        + body.matches(".sin()").count()
        + body.matches(".cos()").count()
}

#[test]
fn trig_counts_match_the_emitted_text() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../generated/robots");
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).expect("the bundled specs") {
        let path = entry.expect("a directory entry").path();
        let spec = RobotSpec::from_toml_file(&path).expect("a valid bundled spec");
        let text = expand_pretty(&spec, "Robot");
        for (name, ops) in Generated::new(&spec).op_counts() {
            let start = text
                .find(&format!("fn {name}<"))
                .unwrap_or_else(|| panic!("{}: no method {name}", path.display()));
            let body = &text[start..];
            let body = &body[..body[1..].find("\n    fn ").map_or(body.len(), |e| e + 1)];
            assert_eq!(ops.trig, trig_in(body), "{}: {name}", path.display());
            checked += 1;
        }
    }
    assert!(checked >= 7 * 10, "only {checked} methods checked");
}
