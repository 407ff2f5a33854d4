//! `excite`, `simulate` and `identify` as a user meets them: the whole chain through files,
//! and bad logs refused with the line or the reason, exit 2, never a panic.

mod common;

use std::path::PathBuf;

use common::{dh_verify, robot};

fn dir() -> PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dh-verify-identify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn temp_file(name: &str, text: &str) -> String {
    let path = dir().join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn path(name: &str) -> String {
    dir().join(name).display().to_string()
}

#[test]
fn excite_simulate_identify_through_files() {
    let spec = robot("twolink");
    let traj = path("twolink-traj.csv");
    let (code, out, err) = dh_verify(&[
        "excite",
        &spec,
        "--evaluations",
        "200",
        "--rate",
        "200",
        "--out",
        &traj,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("condition number of the stacked base regressor"),
        "{out}"
    );
    let data = path("twolink-data.csv");
    let (code, _, err) = dh_verify(&[
        "simulate",
        &spec,
        &traj,
        "--torque-noise",
        "0.01",
        "--position-noise",
        "1e-6",
        "--resolution",
        "1e-6",
        "--seed",
        "4",
        "--out",
        &data,
    ]);
    assert_eq!(code, 0, "{err}");
    let (est, plots) = (path("twolink-est.toml"), path("twolink-plots"));
    let (code, out, err) = dh_verify(&[
        "identify",
        &spec,
        &data,
        "--out",
        &est,
        "--validate",
        &data,
        "--plots",
        &plots,
    ]);
    assert_eq!(code, 0, "{err}");
    for says in [
        "%σ",
        "condition number",
        "residual RMS per joint",
        "validation on",
        "zero-phase low-pass at 10 Hz",
    ] {
        assert!(out.contains(says), "`{says}` missing from\n{out}");
    }
    for svg in ["torques.svg", "residuals.svg"] {
        let text = std::fs::read_to_string(PathBuf::from(&plots).join(svg)).unwrap();
        let legend = if svg == "torques.svg" {
            "predicted"
        } else {
            "residual"
        };
        assert!(text.starts_with("<svg") && text.contains(legend), "{svg}");
    }
    // The estimates drive `simulate --parameters`: noise-free torques from them equal the
    // noisy log's within a few noise levels.
    let again = path("twolink-again.csv");
    let (code, _, err) = dh_verify(&[
        "simulate",
        &spec,
        &traj,
        "--parameters",
        &est,
        "--out",
        &again,
    ]);
    assert_eq!(code, 0, "{err}");
    let read = |p: &str| -> Vec<Vec<f64>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let (noisy, predicted) = (read(&data), read(&again));
    assert_eq!(noisy.len(), predicted.len());
    let worst = noisy
        .iter()
        .zip(&predicted)
        .flat_map(|(a, b)| (3..5).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0f64, f64::max);
    assert!(worst < 6.0 * 0.01, "{worst}");
}

#[test]
fn bad_logs_exit_2_naming_the_line_or_the_reason() {
    let spec = robot("twolink");
    let head = "t,q1,q2,tau1,tau2\n";
    let mut at_rest = String::from(head);
    for k in 0..3000 {
        at_rest.push_str(&format!("{},0.1,0.2,0.0,1.5\n", k as f64 * 0.001));
    }
    let cases = [
        (
            "missing.csv",
            "t,q1,tau1,tau2\n0,0,0,0\n".to_string(),
            "missing column(s) q2",
        ),
        (
            "nan.csv",
            format!("{head}0,0,0,0,0\n0.001,nan,0,0,0\n"),
            "missing.csv",
        ),
        (
            "backwards.csv",
            format!("{head}0,0,0,0,0\n0.002,0,0,0,0\n0.001,0,0,0,0\n"),
            ":4: time 0.001 s does not come after",
        ),
        (
            "short.csv",
            format!("{head}0,0,0,0,0\n0.001,0,0,0,0\n"),
            "equations",
        ),
        // Every row of a joint with Coulomb friction is left out at rest, which is said.
        (
            "rest.csv",
            at_rest.clone(),
            "rows near zero speed are left out",
        ),
        (
            "uneven.csv",
            format!("{head}0,0,0,0,0\n0.001,0,0,0,0\n0.0025,0,0,0,0\n"),
            ":4: the step from the previous sample",
        ),
    ];
    for (name, text, says) in cases {
        let file = temp_file(name, &text);
        let (code, _, err) = dh_verify(&["identify", &spec, &file]);
        let says = if name == "nan.csv" {
            ":3: column `q1`: NaN is not a finite number"
        } else {
            says
        };
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(says), "{name}: `{says}` not in {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
    // Without leaving rows out, a motion at rest leaves combinations unexcited.
    let file = temp_file("rest-all-rows.csv", &at_rest);
    let (code, _, err) = dh_verify(&["identify", &spec, &file, "--min-speed", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("does not excite every base parameter"),
        "{err}"
    );
    // A log whose derivatives are given still refuses a motion at rest.
    let mut rest = String::from("t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n");
    for k in 0..100 {
        rest.push_str(&format!("{},0.1,0.2,0,0,0,0,0,1.5\n", k as f64 * 0.001));
    }
    let file = temp_file("rest-derivatives.csv", &rest);
    let (code, _, err) = dh_verify(&["identify", &spec, &file, "--min-speed", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("does not excite"), "{err}");
}

#[test]
fn bad_options_exit_2_saying_what_is_accepted() {
    let spec = robot("twolink");
    let out = path("never.csv");
    for (args, says) in [
        (
            vec!["excite", &spec, "--harmonics", "1", "--out", &out],
            "accepted: 2 or more",
        ),
        (
            vec!["excite", &spec, "--max-velocity", "1,2,3", "--out", &out],
            "one number for every joint, or 2",
        ),
        (
            vec!["excite", &spec, "--joint-limits", "0:1", "--out", &out],
            "1 ranges for 2 joints",
        ),
        (
            vec!["excite", &spec, "--max-acceleration=-1", "--out", &out],
            "accepted: a positive number",
        ),
    ] {
        let (code, _, err) = dh_verify(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    let data = temp_file(
        "cutoff.csv",
        "t,q1,q2,tau1,tau2\n0,0,0,0,0\n0.01,0,0,0,0\n0.02,0,0,0,0\n",
    );
    let (code, _, err) = dh_verify(&["identify", &spec, &data, "--cutoff", "80"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("Nyquist"), "{err}");
}

#[test]
fn estimates_no_physical_arm_has_are_warned_about() {
    let spec = robot("twolink");
    let traj = path("warn-traj.csv");
    let (code, _, err) = dh_verify(&[
        "excite",
        &spec,
        "--evaluations",
        "50",
        "--rate",
        "100",
        "--out",
        &traj,
    ]);
    assert_eq!(code, 0, "{err}");
    let exact = path("warn-exact.csv");
    let (code, _, err) = dh_verify(&["simulate", &spec, &traj, "--derivatives", "--out", &exact]);
    assert_eq!(code, 0, "{err}");
    let est = path("warn-est.toml");
    let (code, out, err) = dh_verify(&["identify", &spec, &exact, "--out", &est]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("warning"), "{out}");
    // An arm whose joint 1 pushed with its viscous friction: no physical arm does.
    let text = std::fs::read_to_string(&est).unwrap();
    let negative: String = text
        .lines()
        .map(|l| {
            if l.starts_with("Fv1 = ") {
                "Fv1 = -0.5".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_ne!(negative, text.trim_end(), "the estimates have Fv1");
    let est = temp_file("warn-negative.toml", &negative);
    let wrong = path("warn-wrong.csv");
    let (code, _, err) = dh_verify(&[
        "simulate",
        &spec,
        &traj,
        "--derivatives",
        "--parameters",
        &est,
        "--out",
        &wrong,
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = dh_verify(&["identify", &spec, &wrong]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("warning: Fv1 = Fv1 is estimated -5.0000e-1"),
        "{out}"
    );
    assert_eq!(out.matches("warning").count(), 1, "{out}");
}
