//! Every validation error, by its message: the place (line, link, key), the reason, and what
//! is accepted. And units: the paper's Table 1 in mm/g is the same arm as in m/kg.

mod common;

use dh_model::{Problem, RobotSpec, SpecError};

/// A valid one-link description; each test spoils one thing in it.
const BASE: &str = r#"name = "probe"
convention = "standard"
gravity = [0.0, 0.0, -9.81]

[[link]]
a = 0.5
mass = 1.0
com = [0.25, 0.0, 0.0]
inertia = [0.01, 0.02, 0.02, 0.0, 0.0, 0.0]
"#;

fn with_link_line(line: &str) -> String {
    format!("{BASE}{line}\n")
}

/// The error's full message, after checking it is an `Invalid` one with one problem.
fn invalid(text: &str) -> (String, Problem) {
    match RobotSpec::from_toml_str(text) {
        Err(e @ SpecError::Invalid { .. }) => {
            assert_eq!(e.problems().len(), 1, "expected one problem, got: {e}");
            (e.to_string(), e.problems()[0].problem.clone())
        }
        other => panic!("expected an invalid-spec error, got {other:?}"),
    }
}

#[track_caller]
fn assert_message(text: &str, parts: &[&str]) -> Problem {
    let (message, problem) = invalid(text);
    for part in parts {
        assert!(message.contains(part), "message {message:?} lacks {part:?}");
    }
    problem
}

#[test]
fn base_is_valid() {
    RobotSpec::from_toml_str(BASE).unwrap();
}

#[test]
fn unknown_key_lists_the_accepted_ones() {
    let p = assert_message(
        &with_link_line("masss = 2.0"),
        &[
            "<spec>:10:1: link 1, key `masss`: unknown key `masss`",
            "accepted keys here: joint, a, alpha, d, theta, offset, mass, com, inertia, limits, lumped_inertia, armature, viscous, coulomb, motor",
        ],
    );
    assert!(matches!(p, Problem::UnknownKey { .. }));
    assert_message(
        &format!("colour = \"red\"\n{BASE}"),
        &[
            "<spec>:1:1: key `colour`: unknown key",
            "name, convention, gravity, units, link, base, tool",
        ],
    );
    assert_message(
        &format!("{BASE}[units]\ntime = \"s\"\n"),
        &["key `units.time`: unknown key", "length, mass, angle"],
    );
}

#[test]
fn wrong_type() {
    let p = assert_message(
        &BASE.replace("mass = 1.0", "mass = \"heavy\""),
        &["<spec>:7:8: link 1, key `mass`: expected a number, found a string"],
    );
    assert!(matches!(p, Problem::WrongType { .. }));
    assert_message(
        &BASE.replace("com = [0.25, 0.0, 0.0]", "com = [0.25, 0.0]"),
        &["link 1, key `com`: expected 3 numbers, found 2"],
    );
    assert_message(
        &BASE.replace("gravity = [0.0, 0.0, -9.81]", "gravity = -9.81"),
        &["key `gravity`: expected an array of 3 numbers, found a number"],
    );
    assert_message(
        &with_link_line("lumped_inertia = 1"),
        &["expected a boolean, found a number"],
    );
}

#[test]
fn non_finite_number() {
    let p = assert_message(
        &BASE.replace("a = 0.5", "a = nan"),
        &["<spec>:6:5: link 1, key `a`: NaN is not a finite number; accepted: finite numbers"],
    );
    assert!(matches!(p, Problem::NonFinite { .. }));
    assert_message(
        &BASE.replace("com = [0.25, 0.0, 0.0]", "com = [0.25, inf, 0.0]"),
        &["key `com`: inf is not a finite number"],
    );
}

/// A subnormal number (nonzero, below 2.2e-308 in magnitude) is refused, where it is read and
/// where a description built in code is validated: a last link of 1.01e-320 kg made the
/// inverse mass matrix infinite and its products NaN.
#[test]
fn subnormal_number() {
    let p = assert_message(
        &BASE.replace("mass = 1.0", "mass = 1.01e-320"),
        &[
            "<spec>:7:8: link 1, key `mass`: 1.01e-320 is below the smallest normal number (2.2e-308)",
            "accepted: 0, or a magnitude of at least 2.2e-308",
        ],
    );
    assert_eq!(p, Problem::Subnormal { value: 1.01e-320 });
    assert_message(
        &BASE.replace("com = [0.25, 0.0, 0.0]", "com = [0.25, -4e-310, 0.0]"),
        &["key `com`: -4e-310 is below the smallest normal number"],
    );
    // The smallest normal number itself is accepted.
    RobotSpec::from_toml_str(&BASE.replace("mass = 1.0", "mass = 2.2250738585072014e-308"))
        .unwrap();
    let mut spec = RobotSpec::from_toml_str(BASE).unwrap();
    spec.gravity[0] = 5e-324;
    let problems = spec.validate().unwrap_err();
    assert_eq!(problems[0].place.to_string(), "key `gravity`");
    assert_eq!(problems[0].problem, Problem::Subnormal { value: 5e-324 });
}

#[test]
fn negative_mass() {
    let p = assert_message(
        &BASE.replace("mass = 1.0", "mass = -1.5"),
        &["<spec>:7:8: link 1, key `mass`: negative mass -1.5 kg; accepted: a mass >= 0"],
    );
    assert_eq!(p, Problem::NegativeMass { kilograms: -1.5 });
}

#[test]
fn inertia_not_positive_semidefinite() {
    // Eigenvalues of [[1, 2], [2, 1]] are 3 and -1.
    let p = assert_message(
        &BASE.replace(
            "[0.01, 0.02, 0.02, 0.0, 0.0, 0.0]",
            "[1.0, 1.0, 1.5, 2.0, 0.0, 0.0]",
        ),
        &[
            "link 1, key `inertia`: inertia tensor is not positive semi-definite (smallest eigenvalue -1e0",
            "no negative eigenvalue",
        ],
    );
    assert!(matches!(p, Problem::InertiaNotPsd { .. }));
}

#[test]
fn triangle_inequality_and_its_declared_exception() {
    let bad = BASE.replace(
        "[0.01, 0.02, 0.02, 0.0, 0.0, 0.0]",
        "[0.01, 0.01, 0.05, 0.0, 0.0, 0.0]",
    );
    let p = assert_message(
        &bad,
        &[
            "link 1, key `inertia`: inertia breaks the triangle inequality ixx + iyy >= izz (2e-2 < 5e-2 kg·m²)",
            "`lumped_inertia = true`",
        ],
    );
    assert!(matches!(
        p,
        Problem::TriangleInequality {
            inequality: "ixx + iyy >= izz",
            ..
        }
    ));
    RobotSpec::from_toml_str(&format!("{bad}lumped_inertia = true\n")).unwrap();
}

#[test]
fn the_reference_puma_without_its_declaration_is_rejected() {
    let text = std::fs::read_to_string(common::robots_dir().join("puma560.toml")).unwrap();
    let err = RobotSpec::from_toml_str(&text.replace("lumped_inertia = true", "")).unwrap_err();
    let found: Vec<_> = err
        .problems()
        .iter()
        .map(|p| (p.place.link, p.place.key.as_str()))
        .collect();
    assert_eq!(found, [(Some(0), "inertia"), (Some(2), "inertia")], "{err}");
}

#[test]
fn ignored_theta_and_d() {
    let p = assert_message(
        &with_link_line("theta = 0.3"),
        &[
            "link 1, key `theta`: `theta` = 0.3 rad would be ignored",
            "accepted: `offset` for a constant angle",
        ],
    );
    assert_eq!(p, Problem::IgnoredTheta { radians: 0.3 });
    let p = assert_message(
        &with_link_line("joint = \"prismatic\"\nd = 0.2"),
        &[
            "link 1, key `d`: `d` = 0.2 m would be ignored",
            "`offset` for a constant length",
        ],
    );
    assert_eq!(p, Problem::IgnoredD { metres: 0.2 });
    // The same constants are accepted where the joint uses them.
    RobotSpec::from_toml_str(&with_link_line("d = 0.2")).unwrap();
    RobotSpec::from_toml_str(&with_link_line("joint = \"prismatic\"\ntheta = 0.3")).unwrap();
}

#[test]
fn unknown_convention_unit_and_joint() {
    assert_message(
        &BASE.replace("\"standard\"", "\"craig\""),
        &[
            "<spec>:2:14: key `convention`: unknown convention `craig`; accepted: \"standard\" (distal) or \"modified\" (proximal, Craig)",
        ],
    );
    assert_message(
        &format!("{BASE}[units]\nlength = \"cm\"\n"),
        &["key `units.length`: unknown length unit `cm`; accepted: \"m\", \"mm\", \"in\""],
    );
    assert_message(
        &format!("{BASE}[units]\nmass = \"lb\"\n"),
        &["unknown mass unit `lb`; accepted: \"kg\", \"g\""],
    );
    assert_message(
        &format!("{BASE}[units]\nangle = \"grad\"\n"),
        &["unknown angle unit `grad`; accepted: \"rad\", \"deg\""],
    );
    assert_message(
        &with_link_line("joint = \"spherical\""),
        &[
            "link 1, key `joint`: unknown joint `spherical`; accepted: \"revolute\" or \"prismatic\"",
        ],
    );
}

#[test]
fn no_links_and_missing_keys() {
    let head = "name = \"probe\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n";
    let p = assert_message(
        head,
        &["key `link`: the robot has no links; accepted: one or more links"],
    );
    assert_eq!(p, Problem::NoLinks);
    assert_message(
        &BASE.replace("gravity = [0.0, 0.0, -9.81]\n", ""),
        &[
            "key `gravity`: missing key `gravity`",
            "gravity = [0.0, 0.0, -9.81]",
        ],
    );
    assert_message(
        &BASE.replace("convention = \"standard\"\n", ""),
        &["missing key `convention`"],
    );
    assert_message(
        &BASE.replace("name = \"probe\"\n", ""),
        &["missing key `name`"],
    );
}

#[test]
fn centre_of_mass_implausibly_far_is_a_unit_slip() {
    // Reach 0.5 m: the bound is 10 × 0.5 + 1 = 6 m. (In metres said so: without `[units]`,
    // 250 is taken for millimetres, `millimetres_without_units_are_caught`.)
    let p = assert_message(
        &BASE
            .replace("com = [0.25, 0.0, 0.0]", "com = [250.0, 0.0, 0.0]")
            .replace("[[link]]", "[units]\nlength = \"m\"\n\n[[link]]"),
        &[
            "link 1, key `com`: centre of mass 250 m from its link frame, beyond the plausible 6 m",
            "check the length unit",
        ],
    );
    assert_eq!(
        p,
        Problem::ComTooFar {
            metres: 250.0,
            limit: 6.0
        }
    );
    RobotSpec::from_toml_str(&BASE.replace("com = [0.25, 0.0, 0.0]", "com = [5.9, 0.0, 0.0]"))
        .unwrap();
}

#[test]
fn limits_out_of_order() {
    assert_message(
        &with_link_line("limits = [1.0, -1.0]"),
        &["link 1, key `limits`: limits [1, -1] are out of order"],
    );
}

#[test]
fn syntax_error_names_the_line() {
    let err = RobotSpec::from_toml_str("name = \"x\"\nconvention = = 3\n").unwrap_err();
    assert!(matches!(err, SpecError::Syntax { line: 2, .. }), "{err:?}");
    assert!(err.to_string().starts_with("<spec>:2:"), "{err}");
    // TOML itself rejects a key given twice.
    let err = RobotSpec::from_toml_str(&format!("{BASE}mass = 2.0\n")).unwrap_err();
    assert!(matches!(err, SpecError::Syntax { line: 10, .. }), "{err:?}");
}

#[test]
fn file_errors_name_the_file() {
    let err = RobotSpec::from_toml_file("no/such/robot.toml").unwrap_err();
    assert!(
        err.to_string()
            .starts_with("no/such/robot.toml: cannot read the spec file"),
        "{err}"
    );
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dh-model-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    std::fs::write(&file, BASE.replace("mass = 1.0", "mass = -1.0")).unwrap();
    let err = RobotSpec::from_toml_file(&file).unwrap_err();
    assert!(
        err.to_string()
            .starts_with(&format!("{}:7:8: link 1, key `mass`", file.display())),
        "{err}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn every_problem_is_reported_at_once_in_source_order() {
    let text = BASE
        .replace("a = 0.5", "a = \"long\"")
        .replace("mass = 1.0", "mass = -1.0")
        .replace("\"standard\"", "\"sideways\"");
    let err = RobotSpec::from_toml_str(&text).unwrap_err();
    let lines: Vec<usize> = err.problems().iter().map(|p| p.span.line).collect();
    assert_eq!(lines, [2, 6], "{err}");
    // A link with a type error is not checked for physics, so the negative mass waits.
    let text = BASE
        .replace("mass = 1.0", "mass = -1.0")
        .replace("\"standard\"", "\"sideways\"");
    let err = RobotSpec::from_toml_str(&text).unwrap_err();
    assert_eq!(err.problems().len(), 1, "{err}");
}

#[test]
fn units_degrees_and_lengths_convert_at_parse_time() {
    let spec = RobotSpec::from_toml_str(
        "name = \"u\"\nconvention = \"modified\"\ngravity = [0, 0, -9.81]\n[units]\nlength = \"in\"\nangle = \"deg\"\n\
         [[link]]\nalpha = 90\noffset = 45\nlimits = [-90, 90]\n\
         [[link]]\njoint = \"prismatic\"\na = 10\ntheta = 30\noffset = 2\nlimits = [0, 12]\n",
    )
    .unwrap();
    let deg = std::f64::consts::PI / 180.0;
    let [l1, l2] = [&spec.links[0], &spec.links[1]];
    assert!((l1.alpha - 90.0 * deg).abs() < 1e-15 && (l1.offset - 45.0 * deg).abs() < 1e-15);
    assert_eq!(l1.limits, Some((-90.0 * deg, 90.0 * deg)));
    assert!((l2.a - 0.254).abs() < 1e-15 && (l2.theta - 30.0 * deg).abs() < 1e-15);
    // A prismatic joint's offset and limits are lengths.
    assert!((l2.offset - 0.0508).abs() < 1e-15);
    assert_eq!(l2.limits, Some((0.0, 12.0 * 0.0254)));
}

#[test]
fn paper_table_1_in_mm_and_g_is_the_same_arm_in_m_and_kg() {
    let as_printed = RobotSpec::from_toml_file(common::robots_dir().join("paper-2r.toml")).unwrap();
    let in_si = RobotSpec::from_toml_str(
        r#"name = "paper-2r"
convention = "standard"
gravity = [0.0, -9.81, 0.0]
[[link]]
a = 0.200
mass = 0.021
com = [0.01934, -0.04781, 0.005]
inertia = [50741.90e-9, 84572.0e-9, 133860.0e-9, 0.0, 0.0, 0.0]
[[link]]
a = 0.180
mass = 0.040
com = [0.00833, -0.04781, 0.005]
inertia = [42309.72e-9, 52034.95e-9, 93132.93e-9, 0.0, 0.0, 0.0]
"#,
    )
    .unwrap();
    assert_eq!(as_printed.links.len(), 2);
    for (a, b) in as_printed.links.iter().zip(&in_si.links) {
        assert!((a.a - b.a).abs() < 1e-15);
        assert!((a.mass - b.mass).abs() < 1e-15);
        assert!((a.com - b.com).norm() < 1e-15);
        assert!(
            (a.inertia - b.inertia).norm() < 1e-18,
            "{} vs {}",
            a.inertia,
            b.inertia
        );
    }
    // And the dynamics agree.
    let (ma, mb) = (
        dh_model::NumericModel::new(&as_printed).unwrap(),
        dh_model::NumericModel::new(&in_si).unwrap(),
    );
    let q = [0.4, -1.1];
    assert!((ma.mass_matrix(&q) - mb.mass_matrix(&q)).norm() < 1e-15);
    assert!((ma.gravity_torques(&q) - mb.gravity_torques(&q)).norm() < 1e-14);
}

#[test]
fn the_guide_example_spec_is_valid_and_means_what_it_says() {
    let guide =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/guide.md")).unwrap();
    let block = guide
        .split("```toml\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("the guide has a toml block");
    let spec = RobotSpec::from_toml_str(block).unwrap();
    let link = &spec.links[0];
    assert_eq!(
        (link.d, link.mass, link.limits),
        (0.6718, 0.0, Some((-2.79, 2.79)))
    );
    assert!((link.alpha - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    // Puma's link 1: iyy = 0.35 with ixx = izz = 0 breaks the triangle inequality, so the
    // block must declare it lumped, and does.
    assert!(link.lumped_inertia);
    assert_eq!(link.inertia[(1, 1)], 0.35);
    assert!(spec.base.is_identity());
    assert_eq!(spec.tool.xyz[2], 0.103);
    assert_eq!(spec.tool.rpy[2], -std::f64::consts::FRAC_PI_4);
}

/// TOML's integers in every base are read as written: one prefix, underscores dropped, the sign
/// kept. (Prefixes used to be stripped in a chain, so `0x0b1` read as 1 kg.)
#[test]
fn integers_are_read_in_every_base() {
    let mass = |literal: &str| {
        let text = BASE.replace("mass = 1.0", &format!("mass = {literal}"));
        RobotSpec::from_toml_str(&text)
            .unwrap_or_else(|e| panic!("{literal}: {e}"))
            .links[0]
            .mass
    };
    for (literal, value) in [
        ("0x0b1", 177.0),
        ("0x0b10", 2832.0),
        ("0x0B", 11.0),
        ("0xde_ad", 57_005.0),
        ("0o17", 15.0),
        ("0o0b", f64::NAN),
        ("0b101", 5.0),
        ("0b0", 0.0),
        ("1_000", 1000.0),
        ("+7", 7.0),
        ("177", 177.0),
    ] {
        if value.is_nan() {
            // Not TOML: the parser's syntax error, not a number.
            let text = BASE.replace("mass = 1.0", &format!("mass = {literal}"));
            assert!(
                matches!(
                    RobotSpec::from_toml_str(&text),
                    Err(SpecError::Syntax { .. })
                ),
                "{literal}"
            );
        } else {
            assert_eq!(mass(literal), value, "{literal}");
        }
    }
    let a = |literal: &str| {
        let text = BASE.replace("a = 0.5", &format!("a = {literal}"));
        RobotSpec::from_toml_str(&text).unwrap().links[0].a
    };
    assert_eq!(a("-3"), -3.0);
    assert_eq!(a("-0"), 0.0);
}

#[test]
fn integers_beyond_64_bits_are_an_error() {
    for literal in ["99999999999999999999", "-9223372036854775809"] {
        assert_message(
            &BASE.replace("a = 0.5", &format!("a = {literal}")),
            &[
                "link 1, key `a`",
                "expected a number, found an integer outside TOML's 64-bit range",
            ],
        );
    }
    // The 64-bit extremes themselves are integers: read as such (or rejected as implausible
    // lengths), never as out of range.
    let text = BASE.replace("a = 0.5", "a = -9223372036854775808");
    match RobotSpec::from_toml_str(&text) {
        Ok(spec) => assert_eq!(spec.links[0].a, -9_223_372_036_854_775_808.0),
        Err(e) => assert!(!e.to_string().contains("64-bit"), "{e}"),
    }
}

#[test]
fn a_duplicate_key_is_named() {
    let err = RobotSpec::from_toml_str(&with_link_line("mass = 2.0")).unwrap_err();
    assert!(
        err.to_string().contains(
            "<spec>:10:1: TOML syntax error: duplicate key `mass`; each key may be given once"
        ),
        "{err}"
    );
    let err = RobotSpec::from_toml_str(&format!("name = \"twice\"\n{BASE}")).unwrap_err();
    assert!(err.to_string().contains("duplicate key `name`"), "{err}");
}

/// Numbers no arm has are rejected before anything is computed from them: 1e308 used to pass
/// and overflow the unit-slip bound (10 × the reach) to infinity, switching it off.
#[test]
fn magnitudes_no_arm_has_are_rejected() {
    for (line, parts) in [
        (
            "mass = 1e308",
            &[
                "link 1, key `mass`",
                "1e308 kg is beyond any arm's mass",
                "at most 1e6 kg",
            ][..],
        ),
        (
            "a = -2e3",
            &[
                "key `a`",
                "-2e3 m is beyond any arm's length",
                "at most 1e3 m",
            ][..],
        ),
        (
            "com = [1e300, 0.0, 0.0]",
            &["key `com`", "beyond any arm's length"][..],
        ),
        (
            "inertia = [1e308, 1e308, 1e308, 0.0, 0.0, 0.0]",
            &["key `inertia`", "beyond any arm's inertia", "kg·m²"][..],
        ),
    ] {
        let text = BASE
            .replace(
                "mass = 1.0",
                if line.starts_with("mass") {
                    line
                } else {
                    "mass = 1.0"
                },
            )
            .replace(
                "a = 0.5",
                if line.starts_with("a =") {
                    line
                } else {
                    "a = 0.5"
                },
            )
            .replace(
                "com = [0.25, 0.0, 0.0]",
                if line.starts_with("com") {
                    line
                } else {
                    "com = [0.25, 0.0, 0.0]"
                },
            )
            .replace(
                "inertia = [0.01, 0.02, 0.02, 0.0, 0.0, 0.0]",
                if line.starts_with("inertia") {
                    line
                } else {
                    "inertia = [0.01, 0.02, 0.02, 0.0, 0.0, 0.0]"
                },
            )
            // In metres said so: without `[units]` a long length is taken for millimetres.
            .replace("[[link]]", "[units]\nlength = \"m\"\n\n[[link]]");
        assert_message(&text, parts);
    }
    // A prismatic stroke of ±1e308 and a centre of mass at 1e300 m: both rejected, neither
    // switching the other's check off.
    let text = "name = \"p\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n[units]\nlength = \"m\"\n[[link]]\njoint = \"prismatic\"\nlimits = [-1e308, 1e308]\nmass = 1.0\ncom = [1e300, 0.0, 0.0]\n";
    let err = RobotSpec::from_toml_str(text).unwrap_err().to_string();
    assert!(
        err.contains("key `limits`: -1e308 m is beyond any arm's length"),
        "{err}"
    );
    assert!(
        err.contains("key `com`: 1e300 m is beyond any arm's length"),
        "{err}"
    );
}

#[test]
fn gravity_in_millimetres_per_second_squared_is_caught() {
    let text = BASE.replace(
        "gravity = [0.0, 0.0, -9.81]",
        "gravity = [0.0, 0.0, -9810.0]",
    );
    assert_message(
        &text,
        &[
            "key `gravity`",
            "gravity of 9810 m/s² is 1000 times Earth's",
            "mm/s²",
            "at most 100 m/s²",
        ],
    );
}

#[test]
fn millimetres_without_units_are_caught() {
    // A 300 m arm: the numbers are millimetres.
    let text = BASE
        .replace("a = 0.5", "a = 300")
        .replace("com = [0.25, 0.0, 0.0]", "com = [-150, 0.0, 0.0]");
    let p = assert_message(
        &text,
        &[
            "<spec>:6:5: link 1, key `a`: 300 m with no `[units]`",
            "look like millimetres",
            "length = \"mm\"",
        ],
    );
    assert!(matches!(p, Problem::LooksLikeMillimetres { .. }));
    // Said to be metres, the same numbers are taken as meant.
    let metres = text.replace("[[link]]", "[units]\nlength = \"m\"\n\n[[link]]");
    assert_eq!(
        RobotSpec::from_toml_str(&metres).map(|s| s.links[0].a).ok(),
        Some(300.0),
        "{metres}"
    );
}

#[test]
fn metres_under_millimetres_are_caught() {
    // A 0.3 mm arm carrying 2 kg: metres given under length = "mm".
    let text = "name = \"tiny\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n[units]\nlength = \"mm\"\n[[link]]\na = 0.3\nmass = 2.0\ncom = [-0.15, 0.0, 0.0]\n";
    let p = assert_message(
        text,
        &[
            "denser than any material",
            "metres under `[units] length = \"mm\"`",
        ],
    );
    assert!(matches!(p, Problem::TooDense { .. }));
}

#[test]
fn more_joints_than_the_generator_serves_is_an_error() {
    let chain = |n: usize| {
        let mut text = String::from(
            "name = \"snake\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n",
        );
        for _ in 0..n {
            text += "[[link]]\na = 0.1\nmass = 0.1\ncom = [-0.05, 0.0, 0.0]\n";
        }
        text
    };
    let limit = dh_model::spec::MAX_JOINTS;
    assert_eq!(
        RobotSpec::from_toml_str(&chain(limit)).unwrap().dof(),
        limit
    );
    let p = assert_message(
        &chain(limit + 1),
        &[
            "key `link`",
            &format!("{} joints; accepted: at most {limit}", limit + 1),
        ],
    );
    assert!(matches!(p, Problem::TooManyJoints { .. }));
    // Ten thousand links are refused at once, not after the derivation runs out of memory.
    assert!(RobotSpec::from_toml_str(&chain(10_000)).is_err());
}

#[test]
fn motor_values_convert_to_the_joint_side() {
    let spec = RobotSpec::from_toml_str(&with_link_line(
        "[link.motor]\ninertia = 2.0e-4\ngear_ratio = -50.0\nviscous = 1.0e-3\ncoulomb = [0.4, -0.2]",
    ))
    .unwrap();
    let link = &spec.links[0];
    assert!((link.armature - 2500.0 * 2.0e-4).abs() < 1e-15);
    assert!((link.viscous - 2500.0 * 1.0e-3).abs() < 1e-15);
    assert_eq!(link.coulomb, [50.0 * 0.4, 50.0 * -0.2]);
    // One number is symmetric Coulomb friction.
    let spec = RobotSpec::from_toml_str(&with_link_line(
        "armature = 0.5\nviscous = 2.0\ncoulomb = 0.3",
    ))
    .unwrap();
    assert_eq!(
        (
            spec.links[0].armature,
            spec.links[0].viscous,
            spec.links[0].coulomb
        ),
        (0.5, 2.0, [0.3, -0.3])
    );
}

#[test]
fn motor_values_follow_the_units() {
    // g·mm² for a revolute joint's armature and torques; a prismatic joint's gear ratio is per
    // length unit, its armature a mass, its Coulomb friction a force.
    let text = "name = \"u\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
                [units]\nlength = \"mm\"\nmass = \"g\"\n\
                [[link]]\na = 500.0\nmass = 1000.0\narmature = 1.0e9\ncoulomb = 1.0e9\n\
                [[link]]\njoint = \"prismatic\"\nmass = 1000.0\narmature = 2000.0\ncoulomb = 3.0e3\n\
                [link.motor]\n";
    let err = RobotSpec::from_toml_str(text).unwrap_err().to_string();
    assert!(
        err.contains("link 2, key `motor.gear_ratio`: missing key `gear_ratio`"),
        "{err}"
    );
    let text = text.replace("[link.motor]\n", "");
    let spec = RobotSpec::from_toml_str(&text).unwrap();
    assert!((spec.links[0].armature - 1.0).abs() < 1e-15); // 1e9 g·mm² = 1e9 · 1e-3 kg · 1e-6 m²
    assert!((spec.links[0].coulomb[0] - 1.0).abs() < 1e-15);
    assert!((spec.links[1].armature - 2.0).abs() < 1e-15); // 2000 g
    assert!((spec.links[1].coulomb[0] - 3.0e-3).abs() < 1e-15); // 3000 g·mm/s² = 3 mN
    let motor = text.replace(
        "armature = 2000.0\ncoulomb = 3.0e3\n",
        "[link.motor]\ninertia = 1.0e6\ngear_ratio = 0.5\n",
    );
    // G = 0.5 rad per mm = 500 rad/m; Jm = 1e-3 kg·m²: armature = 250 kg.
    let spec = RobotSpec::from_toml_str(&motor).unwrap();
    assert!(
        (spec.links[1].armature - 250.0).abs() < 1e-9,
        "{}",
        spec.links[1].armature
    );
}

#[test]
fn negative_armature_and_friction_are_rejected() {
    for (line, parts) in [
        (
            "armature = -0.1",
            &[
                "link 1, key `armature`",
                "negative armature -0.1",
                "accepted: a value >= 0",
            ][..],
        ),
        (
            "viscous = -2.0",
            &["link 1, key `viscous`", "negative viscous friction -2"][..],
        ),
        (
            "coulomb = -0.5",
            &[
                "link 1, key `coulomb`",
                "would push along the motion",
                "c_pos >= 0 >= c_neg",
            ][..],
        ),
        (
            "coulomb = [0.5, 0.2]",
            &["link 1, key `coulomb`", "[0.5, 0.2]"][..],
        ),
    ] {
        let p = assert_message(&with_link_line(line), parts);
        assert!(matches!(
            p,
            Problem::NegativeMotorValue { .. } | Problem::CoulombSign { .. }
        ));
    }
    // A negative rotor value is reported at the motor table it came from.
    assert_message(
        &with_link_line("[link.motor]\ninertia = -1.0\ngear_ratio = 10.0"),
        &["link 1, key `motor`", "negative armature -100"],
    );
}

#[test]
fn a_gear_ratio_of_zero_is_rejected() {
    let p = assert_message(
        &with_link_line("[link.motor]\ninertia = 1.0e-4\ngear_ratio = 0.0"),
        &[
            "link 1, key `motor.gear_ratio`: gear ratio 0",
            "accepted: a nonzero ratio",
        ],
    );
    assert_eq!(p, Problem::ZeroGearRatio);
}

#[test]
fn a_motor_table_and_its_joint_side_values_are_not_both_accepted() {
    let p = assert_message(
        &format!("{BASE}viscous = 1.0\n[link.motor]\ngear_ratio = 10.0\n"),
        &[
            "link 1, key `viscous`",
            "given with `[link.motor]`",
            "not both",
        ],
    );
    assert_eq!(p, Problem::MotorAndJointSide { key: "viscous" });
    assert_message(
        &with_link_line("[link.motor]\ngear_ratio = 10.0\ntorque = 1.0"),
        &[
            "link 1, key `motor.torque`",
            "accepted keys here: inertia, gear_ratio, viscous, coulomb",
        ],
    );
}

#[test]
fn a_motor_on_a_massless_description_is_rejected() {
    let text = "name = \"k\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
                [[link]]\na = 0.5\n[link.motor]\ninertia = 1.0e-4\ngear_ratio = 50.0\n";
    let p = assert_message(
        text,
        &[
            "link 1, key `motor`",
            "no mass and no inertia",
            "kinematic model",
        ],
    );
    assert_eq!(p, Problem::MotorOnMassless);
}

#[test]
fn base_and_tool_problems_name_their_table_and_key() {
    assert_message(
        &format!("{BASE}[tool]\nrpy_deg = [0.0, 0.0, 90.0]\n"),
        &[
            "key `tool.rpy_deg`: unknown key",
            "accepted keys here: xyz, rpy",
        ],
    );
    assert_message(
        &format!("{BASE}[base]\nxyz = [0.0, 0.1]\n"),
        &["<spec>:11:7: key `base.xyz`", "3"],
    );
    assert_message(
        &format!("{BASE}[base]\nrpy = [0.0, nan, 0.0]\n"),
        &["key `base.rpy`", "finite"],
    );
    assert_message(
        &format!("base = 0.5\n{BASE}"),
        &["key `base`", "a table of `xyz`, `rpy`"],
    );
    // Millimetres without `[units]`: a 150 m tool.
    let p = assert_message(
        &format!("{BASE}[tool]\nxyz = [0.0, 0.0, 150.0]\n"),
        &["key `tool.xyz`", "150"],
    );
    assert!(matches!(p, Problem::LooksLikeMillimetres { .. }));
    // Beyond any arm even when the units say so.
    assert_message(
        &format!("{BASE}[units]\nlength = \"m\"\n[base]\nxyz = [2000.0, 0.0, 0.0]\n"),
        &["key `base.xyz`", "2e3 m is beyond any arm's length"],
    );
}

#[test]
fn base_and_tool_take_the_description_units() {
    let text = r#"name = "probe"
convention = "standard"
gravity = [0.0, 0.0, -9.81]
[units]
length = "mm"
angle = "deg"
[base]
xyz = [100.0, 0.0, 250.0]
rpy = [0.0, 0.0, 90.0]
[tool]
xyz = [0.0, 0.0, 50.0]
[[link]]
a = 500.0
mass = 1.0
"#;
    let spec = RobotSpec::from_toml_str(text).unwrap();
    let v = dh_model::nalgebra::Vector3::new;
    assert_eq!(spec.base.xyz, v(0.1, 0.0, 0.25));
    assert!((spec.base.rpy - v(0.0, 0.0, std::f64::consts::FRAC_PI_2)).norm() < 1e-15);
    assert_eq!(spec.tool.xyz, v(0.0, 0.0, 0.05));
    assert!(spec.tool.is_translation());
}
