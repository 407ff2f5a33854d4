//! The command line as a user meets it: exit codes, messages, outputs.

mod common;

use common::{dh_verify, robot};

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dh-verify-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_bad_spec_is_rejected_with_file_line_key_and_reason_and_exit_2() {
    let path = temp_file(
        "bad.toml",
        "name = \"bad\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n[[link]]\na = 1.0\nmass = -3.0\n",
    );
    for command in ["check", "expand", "ops"] {
        let (code, _, err) = dh_verify(&[command, path.to_str().unwrap()]);
        assert_eq!(code, 2, "{command}: {err}");
        assert!(
            err.contains(&format!(
                "{}:6:8: link 1, key `mass`: negative mass -3 kg",
                path.display()
            )),
            "{command}: {err}"
        );
    }
    let (code, _, err) = dh_verify(&["check", "no/such.toml"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("no/such.toml: cannot read the spec file"),
        "{err}"
    );
}

#[test]
fn check_passes_a_good_spec_through_the_ir_evaluator() {
    let (code, out, err) = dh_verify(&["check", &robot("stanford"), "--cases", "40"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("stanford") && out.contains("all hold"),
        "{out}"
    );
}

#[test]
fn ops_json_has_every_function_and_the_puma_targets() {
    let (code, out, _) = dh_verify(&["ops", &robot("puma560"), "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for f in [
        "forward_kinematics",
        "link_frames",
        "jacobian",
        "forward_kinematics_and_jacobian",
        "mass_matrix",
        "coriolis_matrix",
        "gravity_torques",
        "inverse_dynamics",
        "forward_dynamics",
        "kinetic_energy",
        "potential_energy",
    ] {
        for k in ["add", "mul", "div", "sqrt", "trig"] {
            assert!(v[f][k].is_u64(), "{f}.{k} in {out}");
        }
    }
    assert!(v["mass_matrix"]["mul"].as_u64().unwrap() <= 250);
    assert!(v["coriolis_matrix"]["mul"].as_u64().unwrap() <= 1000);
}

#[test]
fn paper_writes_the_report_and_the_plots() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dh-verify-paper-{}", std::process::id()));
    let (code, out, err) = dh_verify(&["paper", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("8 of 13 audited claims fail"), "{out}");
    for file in [
        "report.md",
        "workspace.svg",
        "line_angles.svg",
        "line_velocities.svg",
        "line_torques.svg",
    ] {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(text.len() > 500, "{file} is nearly empty");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn help_explains_the_commands() {
    let (code, out, _) = dh_verify(&["--help"]);
    assert_eq!(code, 0);
    for c in ["report", "check", "expand", "ops", "paper"] {
        assert!(out.contains(c), "{out}");
    }
}

#[test]
fn report_checks_every_bundled_robot_and_exits_0() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dh-verify-report-{}", std::process::id()));
    let (code, out, err) = dh_verify(&["report", "--cases", "20", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    for robot in [
        "paper-2r",
        "paper-2r-point-mass",
        "twolink",
        "planar-3r",
        "puma560",
        "stanford",
        "panda",
    ] {
        assert!(
            out.lines()
                .any(|l| l.starts_with(robot) && l.ends_with("all hold")),
            "{robot}: {out}"
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_type_name_that_is_no_rust_identifier_is_bad_input() {
    for name in ["Foo<T>", "my arm", "1abc", "fn", "Self", ""] {
        let (code, out, err) = dh_verify(&["expand", &robot("twolink"), "--type-name", name]);
        assert_eq!(code, 2, "{name:?}: {err}");
        assert!(out.is_empty(), "{name:?}: printed {out}");
        assert!(
            err.contains(&format!("--type-name: `{name}` is not a type name"))
                && err.contains("accepted: a Rust identifier"),
            "{name:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{name:?}: {err}");
    }
    let (code, out, _) = dh_verify(&["expand", &robot("twolink"), "--type-name", "MyArm"]);
    assert_eq!(code, 0);
    assert!(out.contains("impl ::dh_model::Robot<2> for MyArm"));
}

#[test]
fn zero_cases_is_bad_input_not_all_hold() {
    for command in ["check", "report"] {
        let mut args = vec![command];
        let twolink = robot("twolink");
        if command == "check" {
            args.push(&twolink);
        }
        args.extend(["--cases", "0"]);
        let (code, out, err) = dh_verify(&args);
        assert_eq!(code, 2, "{command}: {err}");
        assert!(!out.contains("all hold"), "{command}: {out}");
        assert!(
            err.contains("0 states would check nothing; accepted: 1 or more"),
            "{err}"
        );
    }
}

#[test]
fn an_unwritable_out_folder_is_bad_input_found_before_any_check() {
    // A file where the folder should be (as root, a read-only folder is still writable).
    let file = temp_file("not-a-folder", "");
    for command in ["report", "paper"] {
        let (code, out, err) = dh_verify(&[command, "--out", file.to_str().unwrap()]);
        assert_eq!(code, 2, "{command}: {err}");
        assert!(out.is_empty(), "{command} ran before failing: {out}");
        assert!(
            err.contains(&format!("--out {}: cannot write there", file.display())),
            "{command}: {err}"
        );
    }
}

#[test]
fn progress_is_a_line_per_robot_off_a_terminal() {
    // The test's stderr is a pipe, not a terminal.
    let (code, _, err) = dh_verify(&["check", &robot("planar-3r"), "--cases", "5"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("checking planar-3r: 5 states"), "{err}");
}

/// A link far lighter than the rest (1e-20 kg beside 1 kg) is a regular model, not a
/// degenerate one: the judge once took its joint's exact `M_jj` for rounding of the arm's
/// largest entry, called the joint one that moves nothing, and failed every state at which
/// the generated forward dynamics had its (right) result.
#[test]
fn a_light_link_is_regular() {
    let path = temp_file(
        "light.toml",
        "name = \"light\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\n\
         [[link]]\na = 1.0\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n\
         [[link]]\na = 1.0\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n\
         [[link]]\na = 1.0\nmass = 1e-20\ncom = [-0.5, 0.0, 0.0]\n",
    );
    let (code, out, err) = dh_verify(&["check", path.to_str().unwrap(), "--cases", "20"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(!err.contains("note:"), "{err}");
    assert!(out.contains("all hold"), "{out}");
}

/// A legal but degenerate model (the toolbox's UR5 as shipped: its last link is a point mass
/// on joint 6's axis, so M is singular everywhere) is explained once and not a failure: the
/// properties that still apply hold, and forward dynamics is None.
#[test]
fn a_degenerate_model_is_explained_once_and_passes() {
    let path = temp_file(
        "limp.toml",
        "name = \"limp\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\
         [[link]]\na = 0.4\nmass = 2.0\ncom = [-0.2, 0.0, 0.0]\n\
         [[link]]\nalpha = 1.5707963267948966\na = 0.3\nmass = 1.0\ncom = [-0.15, 0.0, 0.0]\n\
         [[link]]\nd = 0.1\nmass = 0.2\n",
    );
    let (code, out, err) = dh_verify(&["check", path.to_str().unwrap(), "--cases", "40"]);
    assert_eq!(code, 0, "{out}{err}");
    assert_eq!(
        err.matches("note: limp: joint 3 moves no mass and no inertia")
            .count(),
        1,
        "{err}"
    );
    assert!(err.contains("forward dynamics is always None"), "{err}");
    assert!(out.contains("all hold"), "{out}");
    // A regular arm gets no such note.
    let (code, _, err) = dh_verify(&["check", &robot("twolink"), "--cases", "5"]);
    assert_eq!(code, 0);
    assert!(!err.contains("note:"), "{err}");
}

/// A reader that stops early (`dh-verify expand … | head`) closes the pipe: the command ends
/// quietly, with exit 0, rather than panicking on the next line it writes.
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_dh-verify"))
        .args(["expand", &robot("panda")])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 64];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    // The read end is dropped here, with most of the Panda's expansion (hundreds of KB, far
    // more than a pipe holds) not yet written.
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}

fn urdf(name: &str) -> String {
    format!("{}/../urdf/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn import_writes_a_spec_that_check_passes() {
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dh-verify-import-{}.toml", std::process::id()));
    let (code, _, err) = dh_verify(&[
        "import",
        &urdf("ur5_robot.urdf"),
        "--tip",
        "tool0",
        "--convention",
        "standard",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("6 joints: shoulder_pan_joint"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("# Row 1: URDF joint `shoulder_pan_joint` (revolute)"),
        "{text}"
    );
    assert!(
        text.contains("convention = \"standard\"") && text.contains("[tool]"),
        "{text}"
    );
    let (code, report, err) = dh_verify(&["check", out.to_str().unwrap(), "--cases", "20"]);
    assert_eq!(code, 0, "{report}{err}");
    assert!(report.contains("all hold"), "{report}");
}

#[test]
fn import_refuses_bad_urdfs_with_exit_2() {
    let malformed = temp_file("malformed.urdf", "<robot name=\"x\"><link name=\"a\">");
    let mimic = temp_file(
        "mimic.urdf",
        r#"<robot name="m"><link name="a"/>
        <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <link name="c"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
        <joint name="j2" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/><mimic joint="j1"/></joint>
        </robot>"#,
    );
    let cases = [
        (
            malformed.to_str().unwrap().to_string(),
            vec![],
            "not a readable URDF",
        ),
        (
            mimic.to_str().unwrap().to_string(),
            vec![],
            "joint `j2` on the chain mimics `j1`",
        ),
        (urdf("panda.urdf"), vec![], "several leaves: panda_hand_tcp"),
        (urdf("panda.urdf"), vec!["--tip", "hand"], "no link `hand`"),
        (
            "no/such.urdf".to_string(),
            vec![],
            "cannot read no/such.urdf",
        ),
        (
            urdf("ur5_robot.urdf"),
            vec!["--gravity", "0,0"],
            "not three numbers",
        ),
        (
            urdf("ur5_robot.urdf"),
            vec!["--convention", "dh"],
            "not a convention",
        ),
    ];
    for (file, extra, message) in cases {
        let mut args = vec!["import", file.as_str()];
        args.extend(extra);
        let (code, out, err) = dh_verify(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(err.contains(message), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// The numeric model of `spec`, the pose of `q` and that pose as `--pose` takes it
/// (x,y,z,roll,pitch,yaw, 17 digits).
fn pose_argument(
    spec: &str,
    q: &[f64],
) -> (
    dh_model::NumericModel,
    dh_model::nalgebra::Matrix4<f64>,
    String,
) {
    let model =
        dh_model::NumericModel::new(&dh_model::RobotSpec::from_toml_file(spec).unwrap()).unwrap();
    let t = model.forward_kinematics(q);
    let rpy = dh_model::Placement::rpy_of(&t.fixed_view::<3, 3>(0, 0).into_owned());
    let pose = format!(
        "{:?},{:?},{:?},{:?},{:?},{:?}",
        t[(0, 3)],
        t[(1, 3)],
        t[(2, 3)],
        rpy[0],
        rpy[1],
        rpy[2]
    );
    (model, t, pose)
}

#[test]
fn ik_closed_form_prints_every_branch() {
    // The Puma at q = (0.3, -0.4, 0.2, 0.5, -0.6, 0.7): eight branches, each of which the
    // numeric model takes back to the pose, one of them q.
    let spec = robot("puma560");
    let q = [0.3, -0.4, 0.2, 0.5, -0.6, 0.7];
    let (model, t, pose) = pose_argument(&spec, &q);
    let (code, out, err) = dh_verify(&["ik", &spec, "--pose", &pose, "--closed-form"]);
    assert_eq!(code, 0, "{out}{err}");
    let branches: Vec<Vec<f64>> = out
        .lines()
        .filter_map(|l| l.split_once(": q = ["))
        .map(|(_, rest)| {
            rest.trim_end_matches(']')
                .split(", ")
                .map(|v| v.parse().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(branches.len(), 8, "{out}");
    for b in &branches {
        // The pose was printed with 17 digits and its angles rebuilt: 1e-9, not 1e-12.
        let back = model.forward_kinematics(b);
        assert!((back - t).abs().max() < 1e-9, "{back} vs {t}");
    }
    assert!(
        branches
            .iter()
            .any(|b| b.iter().zip(&q).all(|(x, y)| (x - y).abs() < 1e-6))
    );
    // The paper's arm takes a position; beyond its reach, no branch: exit 1.
    let paper = robot("paper-2r");
    let (code, out, err) = dh_verify(&["ik", &paper, "--pose", "0.25,0.1,0", "--closed-form"]);
    assert_eq!(code, 0, "{out}{err}");
    assert_eq!(
        out.lines().filter(|l| l.starts_with("branch ")).count(),
        2,
        "{out}"
    );
    let (code, _, err) = dh_verify(&["ik", &paper, "--pose", "0.5,0,0", "--closed-form"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("no branch"), "{err}");
    // Bad input: exit 2, with what is accepted.
    for (spec, pose, message) in [
        (robot("stanford"), "0.4,0.2,0.3,0,0,0", "no closed form"),
        (paper.clone(), "0.25,0.1,0,0,0,0", "takes a position"),
        (robot("puma560"), "0.4,0.2,0.3", "takes a pose"),
    ] {
        let (code, _, err) = dh_verify(&["ik", &spec, "--pose", pose, "--closed-form"]);
        assert_eq!(code, 2, "{spec}: {err}");
        assert!(err.contains(message), "{spec}: {err}");
    }
}

#[test]
fn ik_solves_a_reachable_pose_and_refuses_the_rest() {
    let spec = robot("puma560");
    // The pose of q = (0.3, -0.4, 0.2, 0.5, -0.6, 0.7), as the toolbox's Puma gives it
    // (forward kinematics of the bundled robot, printed by the test below's route).
    let q = [0.3, -0.4, 0.2, 0.5, -0.6, 0.7];
    let (model, t, pose) = pose_argument(&spec, &q);
    let (code, out, err) = dh_verify(&["ik", &spec, "--pose", &pose]);
    assert_eq!(code, 0, "{out}{err}");
    let line = out
        .lines()
        .find(|l| l.starts_with("q = ["))
        .expect("the joint values");
    let solved: Vec<f64> = line["q = [".len()..line.len() - 1]
        .split(", ")
        .map(|v| v.parse().unwrap())
        .collect();
    let back = model.forward_kinematics(&solved);
    assert!((back - t).abs().max() < 1e-9, "{back} vs {t}");

    let (code, _, err) = dh_verify(&["ik", &spec, "--pose", "3,0,0"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("unreachable") && err.contains("reach bound"),
        "{err}"
    );
    for (args, message) in [
        (vec!["--pose", "1,2"], "not a position or a pose"),
        (
            vec!["--pose", "0.4,0.2,0.3", "--from", "1,2"],
            "accepted: 6 finite joint values",
        ),
        (
            vec!["--pose", "0.4,0.2,0.3", "--tolerance", "0"],
            "a positive number",
        ),
    ] {
        let mut all = vec!["ik", spec.as_str()];
        all.extend(args);
        let (code, _, err) = dh_verify(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert!(err.contains(message), "{all:?}: {err}");
    }
}
