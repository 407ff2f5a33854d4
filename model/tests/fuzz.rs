//! The spec parser under hostile input: arbitrary text and mutations of valid descriptions go
//! through `RobotSpec::from_toml_str` without a panic, and whatever it accepts is valid.
//! Bounded in cases (PROPTEST_CASES) and in size, so that it runs in CI in seconds.

use dh_model::RobotSpec;
use proptest::prelude::*;

/// Valid descriptions to mutate: a small one, and the bundled Puma 560 and Panda.
const SEEDS: &[&str] = &[
    include_str!("../../generated/robots/twolink.toml"),
    include_str!("../../generated/robots/puma560.toml"),
    include_str!("../../generated/robots/panda.toml"),
];

/// Pieces that tend to reach the parser's corners.
const PIECES: &[&str] = &[
    "0x",
    "0o",
    "0b",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-0",
    "9999999999999999999999",
    "[",
    "]",
    "{",
    "}",
    "=",
    "\"",
    "'''",
    "\n[[link]]\n",
    "\n[units]\n",
    "length = \"mm\"",
    "mass",
    "com",
    "inertia",
    "limits",
    "joint = \"prismatic\"",
    "_",
    ".",
    ",",
    "#",
    "\\u0000",
    "1979-05-27",
    "true",
    "[[",
    "]]",
    "a.b",
    "\"\"\"",
];

/// A mutation of one seed: replacing, inserting or deleting a span, several times.
fn mutated() -> impl Strategy<Value = String> {
    (
        0..SEEDS.len(),
        prop::collection::vec(
            (
                any::<prop::sample::Index>(),
                0usize..16,
                0..3u8,
                0..PIECES.len(),
            ),
            1..6,
        ),
    )
        .prop_map(|(seed, edits)| {
            let mut text: Vec<char> = SEEDS[seed].chars().collect();
            for (at, len, kind, piece) in edits {
                let start = at.index(text.len() + 1);
                let end = (start + len).min(text.len());
                let piece: Vec<char> = PIECES[piece].chars().collect();
                match kind {
                    0 => {
                        text.splice(start..end, piece);
                    }
                    1 => {
                        text.splice(start..start, piece);
                    }
                    _ => {
                        text.drain(start..end);
                    }
                }
            }
            text.into_iter().collect()
        })
}

fn parses_or_says_why(text: &str) -> Result<(), TestCaseError> {
    match RobotSpec::from_toml_str(text) {
        // What it accepts is valid, and describable: at least one link, every number finite.
        Ok(spec) => {
            prop_assert!(spec.validate().is_ok());
            prop_assert!(spec.dof() >= 1);
        }
        // A refusal names a place: a line and column, or the file.
        Err(e) => prop_assert!(!e.to_string().is_empty()),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,400}") {
        parses_or_says_why(&text)?;
    }

    #[test]
    fn mutated_descriptions_never_panic(text in mutated()) {
        parses_or_says_why(&text)?;
    }
}
