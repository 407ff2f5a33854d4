//! The command line under hostile files: mutations of valid descriptions through `check`,
//! `ops` and `expand`, and mutations of a valid log through `identify`, each exit 0, 1 or 2
//! within a time bound, never a panic; `check` never 1 (a description it accepts, its code
//! holds). The log reader also takes arbitrary text in-process.
//! Bounded in cases and size so that it runs in CI in well under a minute.

mod common;

use std::io::Read as _;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use dh_verify::identification::data::{Needs, Reader, Row};
use proptest::prelude::*;

/// A run that takes longer than this hangs.
const BOUND: Duration = Duration::from_secs(60);

/// Valid inputs to mutate: two small descriptions, and a short log of the two-link arm.
const SPECS: &[&str] = &[
    include_str!("../../generated/robots/twolink.toml"),
    include_str!("../../generated/robots/planar-3r.toml"),
];

/// Pieces that tend to reach the readers' corners.
const PIECES: &[&str] = &[
    "0x1",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-0",
    "99999999999999999999",
    "[",
    "]",
    "=",
    "\"",
    "\n[[link]]\n",
    "\n[units]\nlength = \"mm\"\n",
    "mass = -1",
    "joint = \"prismatic\"",
    "limits = [1, -1]",
    ",",
    "#",
    "\n",
    ",,",
    "1e-320",
    "1e-20",
    "0.000",
    "t",
    "q1",
    "tau2",
    "qd1",
    "\r",
];

fn log() -> String {
    let mut text = String::from("t,q1,q2,tau1,tau2\n");
    for k in 0..200 {
        let t = k as f64 * 0.01;
        text.push_str(&format!(
            "{t},{},{},{},{}\n",
            (t).sin(),
            (2.0 * t).cos(),
            t.cos(),
            0.5 * t
        ));
    }
    text
}

/// `seed` with one to five spans replaced, inserted or deleted.
fn mutate(seed: String) -> impl Strategy<Value = String> {
    prop::collection::vec(
        (
            any::<prop::sample::Index>(),
            0usize..16,
            0..3u8,
            0..PIECES.len(),
        ),
        1..6,
    )
    .prop_map(move |edits| {
        let mut text: Vec<char> = seed.chars().collect();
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

/// Runs `dh-verify args`, killing it past [`BOUND`]: its exit code and standard error.
fn run_bounded(args: &[&str]) -> Result<(i32, String), TestCaseError> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_dh-verify"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return Ok((status.code().unwrap_or(-1), err));
        }
        if start.elapsed() > BOUND {
            child.kill().unwrap();
            return Err(TestCaseError::fail(format!("{args:?} ran past {BOUND:?}")));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn scratch(name: &str, text: &str) -> String {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dh-verify-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// Runs `dh-verify args`: no panic, exit 0, 1 or 2, a reason given with 2; its exit code
/// and standard error.
fn exits_cleanly(args: &[&str]) -> Result<(i32, String), TestCaseError> {
    let (code, err) = run_bounded(args)?;
    prop_assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    prop_assert!((0..=2).contains(&code), "{args:?}: exit {code}: {err}");
    if code == 2 {
        prop_assert!(
            !err.trim().is_empty(),
            "{args:?}: exit 2 without saying why"
        );
    }
    Ok((code, err))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn mutated_descriptions_through_the_commands(
        text in (0..SPECS.len()).prop_flat_map(|k| mutate(SPECS[k].to_string()))
    ) {
        let path = scratch("spec.toml", &text);
        // A description is refused (2) or its code holds (0): a failure (1) on one that was
        // accepted is a defect of the code or of the judge (a 1e-20 kg link was one).
        let (code, err) = exits_cleanly(&["check", &path, "--cases", "2"])?;
        prop_assert_ne!(code, 1, "check failed an accepted description: {}\n{}", err, text);
        exits_cleanly(&["ops", &path])?;
        exits_cleanly(&["expand", &path])?;
    }

    #[test]
    fn mutated_logs_through_identify(text in mutate(log())) {
        let path = scratch("log.csv", &text);
        exits_cleanly(&["identify", &common::robot("twolink"), &path, "--cutoff", "2"])?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The reader refuses or reads any text; a refusal names the file.
    #[test]
    fn the_log_reader_takes_any_text(text in "\\PC{0,300}", derivatives in any::<bool>()) {
        let needs = if derivatives { Needs::Trajectory } else { Needs::Measurements };
        match Reader::new(text.as_bytes(), "log.csv", 2, needs) {
            Err(e) => prop_assert!(e.to_string().starts_with("log.csv")),
            Ok(mut reader) => {
                let mut row = Row::default();
                loop {
                    match reader.next_into(&mut row) {
                        Ok(true) => prop_assert!(row.q.len() == 2 && row.t.is_finite()),
                        Ok(false) => break,
                        Err(e) => {
                            prop_assert!(e.line.is_some(), "{e}");
                            break;
                        }
                    }
                }
            }
        }
    }
}
