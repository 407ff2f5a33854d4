//! One test per audited claim of the paper: the verdict, and the number behind it, from the
//! generated models. The expected verdicts were worked out by hand from the paper's text.

use dh_verify::audit::{self, Finding, Verdict};

#[track_caller]
fn expect(f: Finding, verdict: Verdict, evidence_has: &[&str]) {
    assert_eq!(f.verdict, verdict, "{}: {}", f.id, f.evidence);
    for part in evidence_has {
        assert!(
            f.evidence.contains(part),
            "{}: evidence lacks {part:?}: {}",
            f.id,
            f.evidence
        );
    }
}

#[test]
fn eq1_has_a_sign_slip_in_its_last_column() {
    expect(
        audit::eq1_matrix(),
        Verdict::Fails,
        &["entry (3, 4)", "-0.4777", "+cos(α) d = 0.4777"],
    );
}

#[test]
fn eq1_with_table2_does_not_give_eq2_the_standard_convention_does() {
    // Modified DH with r_(i-1) = (r1, r2): (r1 + r2 cos θ1, r2 sin θ1) = (14.2535, 2.9161);
    // eq. (2): (8 cos 25° + 6.9 cos 70°, 8 sin 25° + 6.9 sin 70°) = (9.6104, 9.8648).
    expect(
        audit::table2_convention(),
        Verdict::Fails,
        &[
            "(14.2535, 2.9161) in",
            "eq. (2) at (9.6104, 9.8648) in",
            "generated standard model gives (9.6104, 9.8648)",
        ],
    );
}

#[test]
fn forward_kinematics_holds() {
    expect(
        audit::forward_kinematics(),
        Verdict::Holds,
        &["x = 9.6104 in, y = 9.8648 in"],
    );
}

#[test]
fn eq5_holds() {
    expect(audit::eq5(), Verdict::Holds, &["45.000000°", "-45.000000°"]);
}

#[test]
fn eq6_swaps_the_atan2_arguments() {
    // With x, y, k1, k2 > 0, atan2(x, y) = 90° - atan2(y, x), so the swapped arguments give
    // (90° - φ) - (90° - ψ) = -(φ - ψ) = -θ1: -25° at the FK example.
    expect(
        audit::eq6(),
        Verdict::Fails,
        &["θ1 = -25.0000°", "gives 25.0000°"],
    );
}

#[test]
fn jacobian_holds() {
    expect(audit::jacobian(), Verdict::Holds, &["three states"]);
}

#[test]
fn scalar_dynamics_hold_with_gravity_along_x() {
    expect(
        audit::scalar_dynamics(),
        Verdict::Holds,
        &["gravity along +x", "cosines"],
    );
}

#[test]
fn the_matrix_form_coriolis_term_is_malformed() {
    let f = audit::matrix_form_coriolis();
    expect(
        f.clone(),
        Verdict::Fails,
        &[
            "2×2 matrix",
            "cannot be added",
            "one mixed term in each column",
        ],
    );
    // Independently: exactly one of the readings is skew, and it is the Christoffel one.
    let arm = dh_verify::paper::PointMassArm::paper();
    let readings = audit::coriolis_readings(&arm, [0.4, 1.1], [0.9, -1.3]);
    let skew: Vec<_> = readings.iter().filter(|r| r.skew).collect();
    assert_eq!(skew.len(), 1, "{readings:#?}");
    assert!(
        readings
            .iter()
            .filter(|r| !r.skew)
            .all(|r| r.asymmetry > 1e-4)
    );
}

#[test]
fn matlab_fk_program_as_printed_stops_on_a_wrapped_comment() {
    expect(
        audit::matlab_fk(),
        Verdict::Fails,
        &["coordinates", "X = 9.6104 in, Y = 9.8648 in"],
    );
}

#[test]
fn matlab_ik_program_does_not_run_as_written() {
    expect(
        audit::matlab_ik(),
        Verdict::Fails,
        &["1×10 matrix", "c2.^2"],
    );
}

#[test]
fn arduino_tables_follow_from_the_matlab_program() {
    expect(
        audit::arduino_tables(),
        Verdict::Holds,
        &["rounded to 4 decimals"],
    );
}

#[test]
fn storing_the_tables_as_int_moves_the_end_effector() {
    let f = audit::arduino_int();
    expect(f.clone(), Verdict::Fails, &["mm"]);
    // Truncating 8.5284° and 72.3954° loses up to ~0.9° per joint: millimetres at a 15-inch reach.
    let mm: f64 = f
        .evidence
        .split("up to ")
        .nth(2)
        .unwrap()
        .split(" mm")
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(mm > 1.0 && mm < 20.0, "{mm} mm");
}

#[test]
fn fig12_torques_are_impossible_with_table_1() {
    let f = audit::fig12_torques();
    expect(f.clone(), Verdict::Fails, &["too large"]);
    let peak: f64 = f
        .evidence
        .split("at most ")
        .nth(1)
        .unwrap()
        .split(" N·m")
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(peak < 1.0, "peak {peak} N·m");
}

#[test]
fn every_finding_is_in_the_audit_and_the_errata() {
    let errata = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/paper-errata.md"
    ))
    .unwrap();
    for f in audit::audit() {
        assert!(
            errata.contains(&format!("`{}`", f.id)),
            "docs/paper-errata.md does not cite {}",
            f.id
        );
    }
}
