//! The import's choices and refusals on small URDFs; its FK against the URDF's own chain of
//! transforms on a chain with every kind of consecutive axes and a prismatic joint.

use super::*;
use dh_model::NumericModel;
use dh_model::nalgebra::UnitQuaternion;

const INERTIAL: &str = r#"<inertial><origin xyz="0.1 0.02 0.03" rpy="0.3 0.2 0.1"/><mass value="1.5"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0.0" iyy="0.03" iyz="0.002" izz="0.04"/></inertial>"#;

/// A URDF with links `l0..=ln` and the given joints `(name, type, xyz, rpy, axis, extra)`
/// joining `l{k}` to `l{k+1}`.
fn chain(joints: &[(&str, &str, &str, &str, &str, &str)]) -> String {
    let mut s = String::from("<robot name=\"probe\">\n<link name=\"l0\"/>\n");
    for k in 1..=joints.len() {
        s += &format!("<link name=\"l{k}\">{INERTIAL}</link>\n");
    }
    for (k, (name, kind, xyz, rpy, axis, extra)) in joints.iter().enumerate() {
        s += &format!(
            "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"l{k}\"/><child link=\"l{}\"/>\
             <origin xyz=\"{xyz}\" rpy=\"{rpy}\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"1\"/>{extra}</joint>\n",
            k + 1
        );
    }
    s + "</robot>\n"
}

/// Every kind of consecutive axes: skew, intersecting, parallel, coincident, a prismatic joint,
/// a fixed joint in the middle, a tilted axis.
fn varied() -> String {
    chain(&[
        ("j1", "revolute", "0 0 0.3", "0 0 0", "0 0 1", ""),
        (
            "j2",
            "revolute",
            "0.1 0.05 0.2",
            "0.4 -0.3 0.2",
            "0 1 0",
            "",
        ),
        ("j3", "revolute", "0 0 0.35", "0 0 0", "0 1 0", ""),
        ("j4", "continuous", "0 0 0", "0 0 0", "0 -1 0", ""),
        ("f", "fixed", "0.05 0 0.1", "0.1 0.2 0.3", "1 0 0", ""),
        ("j5", "prismatic", "0 0.1 0", "0 0 0", "0.3 0.4 0.5", ""),
        ("j6", "revolute", "0.02 0 0.08", "1.0 0 0", "1 0 0", ""),
    ])
}

/// The URDF's own forward kinematics: every joint's origin, then its motion about or along
/// its axis, chained from the root to `tip`.
fn urdf_fk(text: &str, q: &[f64], tip: &str) -> Matrix4<f64> {
    let robot = urdf_rs::read_from_string(text).unwrap();
    let tree = Tree::new(&robot).unwrap();
    let path = tree.path_to(tree.link(tip).unwrap());
    let mut t = Matrix4::identity();
    let mut k = 0;
    for j in path {
        let joint = &robot.joints[j];
        t *= tree::origin(joint);
        let axis = dh_model::nalgebra::Unit::new_normalize(Vector3::from(joint.axis.xyz.0));
        match joint.joint_type {
            JointType::Revolute | JointType::Continuous => {
                t *= UnitQuaternion::from_axis_angle(&axis, q[k]).to_homogeneous();
                k += 1;
            }
            JointType::Prismatic => {
                t *= Matrix4::new_translation(&(axis.into_inner() * q[k]));
                k += 1;
            }
            _ => {}
        }
    }
    t
}

#[test]
fn the_imported_chain_moves_as_the_urdf_in_both_conventions() {
    let text = varied();
    for convention in [Convention::Modified, Convention::Standard] {
        let options = ImportOptions {
            convention,
            ..ImportOptions::default()
        };
        let imported = import_str(&text, &options).unwrap();
        assert_eq!(imported.spec.dof(), 6);
        assert_eq!(imported.spec.links[4].joint, JointKind::Prismatic);
        assert_eq!(imported.rows[3].kind, "continuous");
        assert_eq!(imported.spec.links[3].limits, None);
        assert_eq!(imported.spec.links[0].limits, Some((-2.0, 2.0)));
        // The fixed joint merged l5 into l4's body, carried by j4.
        assert_eq!(imported.rows[3].links, ["l4", "l5"]);
        let back = RobotSpec::from_toml_str(&imported.to_toml()).unwrap();
        assert_eq!(back, imported.spec);
        let model = NumericModel::new(&imported.spec).unwrap();
        for k in 0..20 {
            let q: Vec<f64> = (0..6)
                .map(|i| ((k * 7 + i * 3) as f64 * 0.731).sin() * 1.9)
                .collect();
            let want = urdf_fk(&text, &q, "l7");
            let got = model.forward_kinematics(&q);
            assert!(
                (got - want).abs().max() < 1e-12,
                "{convention:?} q = {q:?}\n got {got}\nwant {want}"
            );
        }
    }
}

#[test]
fn the_lumped_body_keeps_mass_and_centre() {
    // Two links joined by a fixed joint are one body: its mass the sum, its centre the mean.
    let text = chain(&[
        ("j1", "revolute", "0 0 0.3", "0 0 0", "0 0 1", ""),
        ("f", "fixed", "0.5 0 0", "0 0 0", "1 0 0", ""),
    ]);
    let imported = import_str(&text, &ImportOptions::default()).unwrap();
    let link = &imported.spec.links[0];
    assert_eq!(link.mass, 3.0);
    // Each COM sits 0.1 0.02 0.03 from its link frame along rotated axes: in the link frame
    // the two differ by the fixed joint's 0.5 m along x.
    let model = NumericModel::new(&imported.spec).unwrap();
    let frame = model.link_frames(&[0.0])[0];
    let com_world = frame.fixed_view::<3, 3>(0, 0) * link.com + frame.fixed_view::<3, 1>(0, 3);
    let c = Vector3::new(0.1, 0.02, 0.03);
    let want = (Vector3::new(0.0, 0.0, 0.3) + c + Vector3::new(0.5, 0.0, 0.3) + c) / 2.0;
    assert!((com_world - want).norm() < 1e-15, "{com_world} vs {want}");
}

fn error(text: &str, tip: Option<&str>) -> String {
    let options = ImportOptions {
        tip: tip.map(str::to_string),
        ..ImportOptions::default()
    };
    match import_str(text, &options) {
        Ok(_) => panic!("imported, but should not have:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unsupported_input_is_refused_naming_the_joint() {
    let two = |kind: &str, extra: &str| {
        chain(&[
            ("j1", "revolute", "0 0 0.3", "0 0 0", "0 0 1", ""),
            ("j2", kind, "0 0 0.3", "0 0 0", "0 1 0", extra),
        ])
    };
    let m = error(
        &two("revolute", "<mimic joint=\"j1\" multiplier=\"1\"/>"),
        None,
    );
    assert!(m.contains("joint `j2`") && m.contains("mimics `j1`"), "{m}");
    let m = error(&two("floating", ""), None);
    assert!(m.contains("joint `j2`") && m.contains("floating"), "{m}");
    let m = error(&two("planar", ""), None);
    assert!(m.contains("joint `j2`") && m.contains("planar"), "{m}");
    let m = error(
        &two("revolute", "").replace("axis xyz=\"0 1 0\"", "axis xyz=\"0 0 0\""),
        None,
    );
    assert!(m.contains("joint `j2`") && m.contains("zero axis"), "{m}");
    // Without any inertial, joint j1 moves nothing.
    let bare = two("revolute", "").replace(INERTIAL, "");
    let m = error(&bare, None);
    assert!(m.contains("joint `j1` moves no mass"), "{m}");
    // A link that is the child of two joints closes a loop.
    let looped = two("revolute", "").replace(
        "</robot>",
        "<joint name=\"back\" type=\"fixed\"><parent link=\"l0\"/><child link=\"l2\"/></joint></robot>",
    );
    let m = error(&looped, None);
    assert!(
        m.contains("link `l2` closes a loop") && m.contains("`back`"),
        "{m}"
    );
    let m = error(
        &two("revolute", "").replace("child link=\"l2\"", "child link=\"nowhere\""),
        None,
    );
    assert!(m.contains("joint `j2` names the link `nowhere`"), "{m}");
}

#[test]
fn tips_and_leaves_are_checked() {
    let text = chain(&[("j1", "revolute", "0 0 0.3", "0 0 0", "0 0 1", "")]);
    let m = error(&text, Some("hand"));
    assert!(m.contains("no link `hand`") && m.contains("l1"), "{m}");
    let forked = text.replace(
        "</robot>",
        &format!("<link name=\"side\">{INERTIAL}</link><joint name=\"s\" type=\"revolute\"><parent link=\"l0\"/><child link=\"side\"/><axis xyz=\"1 0 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>"),
    );
    let m = error(&forked, None);
    assert!(
        m.contains("several leaves") && m.contains("l1") && m.contains("side"),
        "{m}"
    );
    // With a tip the side branch is locked and lumped into the root: a note says so.
    let imported = import_str(
        &forked,
        &ImportOptions {
            tip: Some("l1".into()),
            ..ImportOptions::default()
        },
    )
    .unwrap();
    assert!(
        imported
            .notes
            .iter()
            .any(|n| n.contains("locked at 0") && n.contains('s'))
    );
    assert!(imported.notes.iter().any(|n| n.contains("side")));
    let m = error(
        &chain(&[("f", "fixed", "0 0 1", "0 0 0", "1 0 0", "")]),
        None,
    );
    assert!(
        m.contains("no revolute, continuous or prismatic joint"),
        "{m}"
    );
}

#[test]
fn malformed_xml_is_an_error_not_a_panic() {
    for text in [
        "",
        "<robot name=\"x\"><link name=\"a\">",
        "not xml at all",
        "<robot><joint/></robot>",
    ] {
        let m = error(text, None);
        assert!(!m.is_empty());
    }
}

/// Whether `a` is a multiple of π/2 exactly, as the import writes a right angle.
fn is_right(a: f64) -> bool {
    a == (a / FRAC_PI_2).round() * FRAC_PI_2
}

/// The imported spec's pose of the tip at each `q` is the URDF's, to 1e-10: what taking an
/// angle within 1e-9 of a right angle as that angle may cost.
fn fk_is_the_urdfs<const N: usize>(text: &str, imported: &Imported, qs: &[[f64; N]], tip: &str) {
    let model = NumericModel::new(&imported.spec).unwrap();
    for q in qs {
        let want = urdf_fk(text, q, tip);
        let got = model.forward_kinematics(q);
        assert!(
            (got - want).abs().max() < 1e-10,
            "q = {q:?}\n got {got}\nwant {want}"
        );
    }
}

/// A URDF's π/2 to 11 digits (`1.57079632679`, as the UR5's and many others' files write it)
/// in the tool's placement is the right angle: written exact and noted, the pose still the
/// URDF's to its own precision. An angle 1e-4 from a right angle is kept as written.
#[test]
fn a_tool_angle_within_1e_9_of_a_right_angle_is_that_right_angle() {
    let arm = |tool_rpy: &str| {
        chain(&[
            ("j1", "revolute", "0 0 0.3", "0 0 0", "0 0 1", ""),
            ("j2", "revolute", "0 0 0.2", "0 0 0", "0 1 0", ""),
            ("t", "fixed", "0 0.08 0", tool_rpy, "1 0 0", ""),
        ])
    };
    let text = arm("-1.57079632679 0 0");
    let imported = import_str(&text, &ImportOptions::default()).unwrap();
    let rpy = imported.spec.tool.rpy;
    assert!(rpy.iter().all(|&a| is_right(a)), "{rpy:?}");
    assert!(
        imported
            .notes
            .iter()
            .any(|n| n.starts_with("the tool's") && n.contains("4.9e-12 rad")),
        "{:?}",
        imported.notes
    );
    fk_is_the_urdfs(&text, &imported, &[[0.3, -0.7], [1.2, 0.4]], "l3");
    let imported = import_str(&arm("-1.5707 0 0"), &ImportOptions::default()).unwrap();
    let rpy = imported.spec.tool.rpy;
    assert!(rpy.iter().any(|&a| !is_right(a)), "{rpy:?}");
    assert!(
        imported.notes.iter().all(|n| !n.starts_with("the tool's")),
        "{:?}",
        imported.notes
    );
}

/// The UR5's shoulder as its URDF writes it: a pitch of `1.57079632679` (π/2 to 11 digits)
/// tilts the upper arm, so the DH offset of the next joint comes out 4.9e-12 short of π. It
/// is written as π and noted, the arm still the URDF's to its own precision; a tilt of
/// `1.5707` gives an offset that is kept as it comes.
#[test]
fn an_offset_within_1e_9_of_a_right_angle_is_that_right_angle() {
    let arm = |pitch: &str| {
        let tilt = format!("0 {pitch} 0");
        chain(&[
            ("j1", "revolute", "0 0 0.089", "0 0 0", "0 0 1", ""),
            ("j2", "revolute", "0 0.136 0", &tilt, "0 1 0", ""),
            ("j3", "revolute", "0 -0.12 0.425", "0 0 0", "0 1 0", ""),
            ("j4", "revolute", "0 0 0.392", &tilt, "0 1 0", ""),
        ])
    };
    let text = arm("1.57079632679");
    let imported = import_str(&text, &ImportOptions::default()).unwrap();
    let offsets: Vec<f64> = imported.spec.links.iter().map(|l| l.offset).collect();
    assert!(offsets.iter().all(|&a| is_right(a)), "{offsets:?}");
    let noted: Vec<&String> = imported
        .notes
        .iter()
        .filter(|n| n.contains("'s offset") && n.contains("e-12 rad from it"))
        .collect();
    assert!(!noted.is_empty(), "{:?}", imported.notes);
    let named = |n: &&String| n.contains("taken as π") || n.contains("taken as -π");
    assert!(noted.iter().all(named), "{noted:?}");
    let qs = [[0.3, -0.7, 1.1, 0.2], [1.2, 0.4, -0.9, -1.5]];
    fk_is_the_urdfs(&text, &imported, &qs, "l4");
    let imported = import_str(&arm("1.5707"), &ImportOptions::default()).unwrap();
    let offsets: Vec<f64> = imported.spec.links.iter().map(|l| l.offset).collect();
    assert!(offsets.iter().any(|&a| !is_right(a)), "{offsets:?}");
    assert!(
        imported.notes.iter().all(|n| !n.contains("'s offset")),
        "{:?}",
        imported.notes
    );
}
