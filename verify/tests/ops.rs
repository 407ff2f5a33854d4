//! `ops` counts what the emitted code computes: checked against the text of each bundled
//! robot's expansion.

use dh_codegen::Generated;
use dh_model::ValidSpec;
use dh_verify::review::BUNDLED;

/// The sines and cosines a method's text computes: two for each angle of a batched `sin_cos([..])`
/// (both are computed, used or not) or a `.sin_cos()`, one for `.sin()` or `.cos()`.
fn trig_in(body: &str) -> usize {
    let mut n = 0;
    if let Some(start) = body.find("::dh_model::__private::sin_cos([") {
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
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut checked = 0;
    for (stem, ty) in BUNDLED {
        let spec =
            ValidSpec::from_toml_file(root.join(format!("generated/robots/{stem}.toml"))).unwrap();
        let generated = Generated::new(&spec);
        for (method, ops) in generated.op_counts() {
            let body = generated.method_pretty(method);
            assert_eq!(ops.trig, trig_in(&body), "{stem} ({ty}): {}", method.name());
            checked += 1;
        }
    }
    assert!(checked >= 7 * 10, "only {checked} methods checked");
}
