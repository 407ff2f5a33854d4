//! URDF import for **dhrobot**: a URDF's serial chain as a Denavit–Hartenberg [`RobotSpec`]
//! with base and tool, its joint variables unchanged.
//!
//! The chain runs from the URDF's root link to a tip link (by default the one leaf). Along it,
//! revolute, continuous (revolute without limits) and prismatic joints become the spec's rows;
//! fixed joints merge the links they join. Every joint off the chain is locked at zero and its
//! links ride rigidly on the chain link they hang from, their inertia lumped into it. Each DH
//! axis lies along its URDF joint's axis in the same direction, and each row's `offset` is the
//! table's value at the URDF's zero, so a joint reading means the same in both. Where the
//! common normal of two axes is not unique, one is chosen the same way every time:
//! intersecting axes put the origin at the intersection and x along `z_i × z_{i+1}`, parallel
//! ones take the normal with `d_i = 0`, coincident ones and the last keep the previous x. The first
//! joint frame is the spec's `base` (its place in the root frame), and what is left from the
//! last link frame to the tip is its `tool`. A joint's `<dynamics damping friction>` becomes
//! its viscous and Coulomb friction; limits are kept.
//!
//! ```
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="arm">
//!     <inertial><origin xyz="0.5 0 0"/><mass value="2"/>
//!       <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
//!   </link>
//!   <joint name="swing" type="continuous">
//!     <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
//!   </joint>
//! </robot>"#;
//! let imported = dh_urdf::import_str(urdf, &dh_urdf::ImportOptions::default()).unwrap();
//! assert_eq!(imported.spec.dof(), 1);
//! assert_eq!(imported.rows[0].joint, "swing");
//! // The written TOML reads back as the same spec.
//! let back = dh_model::RobotSpec::from_toml_str(&imported.to_toml()).unwrap();
//! assert_eq!(back, imported.spec);
//! ```

mod frames;
mod toml_out;
mod tree;

use std::f64::consts::FRAC_PI_2;
use std::path::Path;

use dh_model::nalgebra::{Matrix3, Matrix4, Vector3};
use dh_model::{Convention, JointKind, LinkSpec, Placement, RobotSpec};
use urdf_rs::JointType;

use frames::{Axis, inverse, joint_frames, modified_row, standard_tail};
use tree::{Tree, moves, pose};

/// What the import may be told.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// The chain's last link; `None`: the URDF's one leaf.
    pub tip: Option<String>,
    /// The table's convention.
    pub convention: Convention,
    /// Gravity in the URDF's root frame (m/s²).
    pub gravity: [f64; 3],
}

impl Default for ImportOptions {
    /// The one leaf, the modified convention, gravity `(0, 0, -9.81)`.
    fn default() -> Self {
        ImportOptions {
            tip: None,
            convention: Convention::Modified,
            gravity: [0.0, 0.0, -9.81],
        }
    }
}

/// Where a spec's row comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct RowSource {
    /// The URDF joint.
    pub joint: String,
    /// Its URDF type: `revolute`, `continuous` or `prismatic`.
    pub kind: &'static str,
    /// The URDF links whose bodies the row's link carries (fixed and locked ones included).
    pub links: Vec<String>,
    /// How its axis lies to the next one, which decides the DH frame's choice.
    pub relation: String,
}

/// An imported URDF: the spec, where each row comes from, and what the import noticed.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The description, SI units, validated.
    pub spec: RobotSpec,
    /// Row `i`'s URDF joint and links.
    pub rows: Vec<RowSource>,
    /// The URDF file's name, for the written TOML's header.
    pub source: String,
    /// Things worth a reader's attention (locked joints, inertias declared lumped, links fixed
    /// to the root), one sentence each.
    pub notes: Vec<String>,
}

impl Imported {
    /// The spec as a TOML file, each row commented with its URDF joint.
    pub fn to_toml(&self) -> String {
        toml_out::write(self)
    }
}

/// Why a URDF could not be imported. Each names the joint or link concerned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// The system's reason.
        message: String,
    },
    /// Not a URDF document.
    #[error("not a readable URDF: {0}")]
    Xml(String),
    /// A joint names a link that does not exist.
    #[error("joint `{joint}` names the link `{link}`, which the URDF does not have")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// A link is the child of two joints, or cut off from the root: a closed loop.
    #[error(
        "link `{link}` closes a loop (joints `{}` and `{}`); accepted: a tree, each link the child of at most one joint",
        joints[0], joints[1]
    )]
    Loop {
        /// The link.
        link: String,
        /// The joints that reach it.
        joints: [String; 2],
    },
    /// Every link is some joint's child.
    #[error("the URDF has no root link (every link is a joint's child, e.g. of `{}`): its joints close a loop", joint.as_deref().unwrap_or("?"))]
    NoRoot {
        /// A joint of the loop.
        joint: Option<String>,
    },
    /// More than one link is no joint's child.
    #[error("the URDF has several root links: {}; accepted: one tree", links.join(", "))]
    SeveralRoots {
        /// The roots.
        links: Vec<String>,
    },
    /// `tip` is not a link.
    #[error("there is no link `{tip}`; the URDF's leaves are: {}", leaves.join(", "))]
    NoSuchTip {
        /// The tip asked for.
        tip: String,
        /// The leaves.
        leaves: Vec<String>,
    },
    /// No tip given and the tree has several leaves.
    #[error("the URDF has several leaves: {}; say which ends the chain with --tip (tip = \"...\" in the derive)", leaves.join(", "))]
    SeveralLeaves {
        /// The leaves.
        leaves: Vec<String>,
    },
    /// A joint type the chain cannot have.
    #[error(
        "joint `{joint}` on the chain is {kind}; accepted on the chain: revolute, continuous, prismatic and fixed joints"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type.
        kind: &'static str,
    },
    /// A mimic joint on the chain: its value is not free.
    #[error(
        "joint `{joint}` on the chain mimics `{of}`; accepted: independent joints on the chain (a mimic joint off it is locked at 0)"
    )]
    Mimic {
        /// The joint.
        joint: String,
        /// The joint it follows.
        of: String,
    },
    /// A joint axis of zero length.
    #[error("joint `{joint}` has a zero axis; accepted: a nonzero `<axis xyz>`")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// No moving joint between the root and the tip.
    #[error("no revolute, continuous or prismatic joint lies between the root and `{tip}`")]
    NoMovingJoint {
        /// The tip.
        tip: String,
    },
    /// A chain joint moves no mass at all: every link from it to the tip (and everything they
    /// carry) is without `<inertial>`.
    #[error(
        "joint `{joint}` moves no mass: no link from it to the tip has an `<inertial>` with mass, so M would be singular; accepted: inertials on the links the chain's joints move"
    )]
    MovesNoMass {
        /// The joint.
        joint: String,
    },
    /// The values make an invalid description (e.g. an inertia that is not positive
    /// semi-definite); the message names the row's URDF joint.
    #[error("{0}")]
    Invalid(String),
}

/// Reads and imports a URDF file.
pub fn import_file(path: impl AsRef<Path>, options: &ImportOptions) -> Result<Imported, UrdfError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| UrdfError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let mut imported = import_str(&text, options)?;
    imported.source = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(imported)
}

/// Imports a URDF document.
pub fn import_str(text: &str, options: &ImportOptions) -> Result<Imported, UrdfError> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Xml(e.to_string()))?;
    import(&robot, options)
}

/// Imports a parsed URDF.
pub fn import(robot: &urdf_rs::Robot, options: &ImportOptions) -> Result<Imported, UrdfError> {
    let tree = Tree::new(robot)?;
    let tip = tree.tip(options.tip.as_deref())?;
    let path = tree.path_to(tip);
    let mut moving = Vec::new();
    for &j in &path {
        let joint = &robot.joints[j];
        if moves(joint)? {
            if let Some(m) = &joint.mimic {
                return Err(UrdfError::Mimic {
                    joint: joint.name.clone(),
                    of: m.joint.clone(),
                });
            }
            moving.push(j);
        }
    }
    if moving.is_empty() {
        return Err(UrdfError::NoMovingJoint {
            tip: robot.links[tip].name.clone(),
        });
    }
    let n = moving.len();

    // Each moving joint's axis in the root frame, at zero: the joint frame is its child link's.
    let mut axes = Vec::with_capacity(n);
    for &j in &moving {
        let joint = &robot.joints[j];
        let frame = tree.pose[tree.child(j)];
        let local = Vector3::from(joint.axis.xyz.0);
        if local.norm() == 0.0 || !local.norm().is_finite() {
            return Err(UrdfError::ZeroAxis {
                joint: joint.name.clone(),
            });
        }
        let rotation: Matrix3<f64> = frame.fixed_view::<3, 3>(0, 0).into_owned();
        axes.push(Axis {
            point: frame.fixed_view::<3, 1>(0, 3).into_owned(),
            direction: (rotation * local).normalize(),
        });
    }
    let frames = joint_frames(&axes);

    // The modified rows between consecutive joint frames, the first frame being the base.
    let mut modified = Vec::with_capacity(n);
    for i in 0..n {
        let previous = if i == 0 { frames[0].0 } else { frames[i - 1].0 };
        let (row, residual) = modified_row(&(inverse(&previous) * frames[i].0));
        if residual > 1e-9 {
            return Err(UrdfError::Invalid(format!(
                "joint `{}`: the DH frames do not chain (residual {residual:e}); this is a bug in the import, please report it with the URDF",
                robot.joints[moving[i]].name
            )));
        }
        modified.push(row);
    }
    let link_frame = |i: usize| -> Matrix4<f64> {
        match options.convention {
            Convention::Modified => frames[i].0,
            Convention::Standard => {
                let (a, alpha) = next_normal(&modified, i);
                frames[i].0 * standard_tail(a, alpha)
            }
        }
    };

    // Bodies: each link's inertia, in the root frame, to the chain joint that carries it.
    let mut bodies = vec![Body::default(); n];
    let mut carried: Vec<Vec<String>> = vec![Vec::new(); n];
    let mut on_root = Vec::new();
    for (l, link) in robot.links.iter().enumerate() {
        match tree.carrier(l, &moving) {
            Some(k) => {
                bodies[k].add(&tree.pose[l], &link.inertial);
                carried[k].push(link.name.clone());
            }
            None if link.inertial.mass.value != 0.0 => on_root.push(link.name.clone()),
            None => {}
        }
    }
    for (k, &j) in moving.iter().enumerate() {
        if bodies[k..].iter().all(|b| b.mass == 0.0) {
            return Err(UrdfError::MovesNoMass {
                joint: robot.joints[j].name.clone(),
            });
        }
    }

    let mut notes = Vec::new();
    if !on_root.is_empty() {
        notes.push(format!(
            "links fixed to the root ({}) carry no joint: their mass does not enter the dynamics",
            on_root.join(", ")
        ));
    }
    let locked: Vec<&str> = robot
        .joints
        .iter()
        .enumerate()
        .filter(|(j, joint)| !path.contains(j) && !matches!(joint.joint_type, JointType::Fixed))
        .map(|(_, joint)| joint.name.as_str())
        .collect();
    if !locked.is_empty() {
        notes.push(format!(
            "joints off the chain, locked at 0 and lumped into the link they ride on: {}",
            locked.join(", ")
        ));
    }

    let mut links = Vec::with_capacity(n);
    let mut rows = Vec::with_capacity(n);
    for (i, &j) in moving.iter().enumerate() {
        let joint = &robot.joints[j];
        let [a_prev, alpha_prev, theta, d] = modified[i];
        let (a, alpha) = match options.convention {
            Convention::Modified => (a_prev, alpha_prev),
            Convention::Standard => next_normal(&modified, i),
        };
        let prismatic = joint.joint_type == JointType::Prismatic;
        // The row's turn about its axis: a revolute joint's offset, a prismatic one's θ.
        let what = if prismatic { "θ" } else { "offset" };
        let turn = right_angle(
            theta,
            &format!("joint `{}`'s {what}", joint.name),
            &mut notes,
        );
        let (body_com, body_inertia) = bodies[i].in_frame(&link_frame(i));
        // Rounding from the frame changes, below 1e-15 of the body's size, made exact zeros.
        let body_com = body_com.map(clean);
        let size = body_inertia.abs().max();
        let body_inertia = body_inertia.map(|v| if v.abs() < 1e-15 * size { 0.0 } else { v });
        let mut link = LinkSpec {
            joint: if prismatic {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            },
            a: clean(a),
            alpha: clean(alpha),
            d: if prismatic { 0.0 } else { clean(d) },
            theta: if prismatic { turn } else { 0.0 },
            offset: if prismatic { clean(d) } else { turn },
            mass: bodies[i].mass,
            com: body_com,
            inertia: body_inertia,
            limits: limits(joint, &mut notes),
            ..LinkSpec::default()
        };
        if let Some(dynamics) = &joint.dynamics {
            link.viscous = dynamics.damping;
            link.coulomb = [dynamics.friction, -dynamics.friction];
        }
        let [ixx, iyy, izz] = [0, 1, 2].map(|k| link.inertia[(k, k)]);
        let slack = 1e-12 * (ixx + iyy + izz).max(f64::MIN_POSITIVE);
        if ixx + iyy + slack < izz || iyy + izz + slack < ixx || izz + ixx + slack < iyy {
            link.lumped_inertia = true;
            notes.push(format!(
                "the inertia carried by joint `{}` breaks the triangle inequality as the URDF gives it; kept, declared lumped_inertia",
                joint.name
            ));
        }
        links.push(link);
        rows.push(RowSource {
            joint: joint.name.clone(),
            kind: match joint.joint_type {
                JointType::Continuous => "continuous",
                JointType::Prismatic => "prismatic",
                _ => "revolute",
            },
            links: carried[i].clone(),
            relation: frames[i].1.describe().to_string(),
        });
    }

    // Frame 0 of either table is the first joint frame at zero: on joint 1's axis, as the
    // standard table needs, and one row of zeros from it, as the modified one then has.
    let base_frame = frames[0].0;
    let tool = inverse(&link_frame(n - 1)) * tree.pose[tip];
    let spec = RobotSpec {
        name: robot.name.clone(),
        convention: options.convention,
        gravity: options.gravity.into(),
        links,
        base: placement(&base_frame, "base", &mut notes),
        tool: placement(&tool, "tool", &mut notes),
    };
    if let Err(problems) = spec.validate() {
        let lines: Vec<String> = problems
            .iter()
            .map(|p| match p.place.link {
                Some(i) => format!("joint `{}` (row {}): {}", rows[i].joint, i + 1, p.problem),
                None => format!("{}: {}", p.place, p.problem),
            })
            .collect();
        return Err(UrdfError::Invalid(lines.join("\n")));
    }
    Ok(Imported {
        spec,
        rows,
        source: String::new(),
        notes,
    })
}

/// A standard row's `(a_i, α_i)`: the normal to the next axis, which the next modified row
/// holds; none after the last joint.
fn next_normal(modified: &[[f64; 4]], i: usize) -> (f64, f64) {
    match modified.get(i + 1) {
        Some(row) => (row[0], row[1]),
        None => (0.0, 0.0),
    }
}

/// A joint's limits: `None` for continuous joints and for limits the URDF leaves open
/// (infinite) or empty (lower = upper).
fn limits(joint: &urdf_rs::Joint, notes: &mut Vec<String>) -> Option<(f64, f64)> {
    if joint.joint_type == JointType::Continuous {
        return None;
    }
    let (lo, hi) = (joint.limit.lower, joint.limit.upper);
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    if lo >= hi {
        notes.push(format!(
            "joint `{}` gives limits [{lo}, {hi}], no range: taken as no limits",
            joint.name
        ));
        return None;
    }
    Some((lo, hi))
}

/// Rounding below 1e-15 of a length or angle is made exact, so a table written from frames
/// says 0 where the URDF meant 0.
fn clean(v: f64) -> f64 {
    if v.abs() < 1e-15 { 0.0 } else { v }
}

/// A base or tool angle, or a row's offset, this close to a multiple of π/2 is that multiple:
/// the tolerance to which the import takes two axes as parallel, so that a URDF's
/// `1.57079632679` (π/2 to 11 digits, 4.9e-12 short) is the right angle it means in a
/// placement and about a joint as it is between axes. Kept, the difference is a rotation by
/// the small angle that costs the generated code multiplications by its sine (the UR5's tool:
/// 9 of its FK + Jacobian's 84; its two offsets of π − 4.9e-12: 22 of its closed form's 305).
const RIGHT_ANGLE: f64 = 1e-9;

/// `angle` made the multiple of π/2 it is within [`RIGHT_ANGLE`] of, else as it is (rounding
/// below 1e-15 made 0); noted, naming `what`, where it moves by more than the rounding of the
/// transforms it comes from (1e-12).
fn right_angle(angle: f64, what: &str, notes: &mut Vec<String>) -> f64 {
    let turns = (angle / FRAC_PI_2).round();
    let right = turns * FRAC_PI_2;
    let off = angle - right;
    if off.abs() >= RIGHT_ANGLE {
        return clean(angle);
    }
    if off.abs() >= 1e-12 {
        let named = match turns as i64 {
            0 => "0".to_string(),
            1 => "π/2".to_string(),
            -1 => "-π/2".to_string(),
            2 => "π".to_string(),
            -2 => "-π".to_string(),
            k => format!("{k}π/2"),
        };
        // Small angles in exponent form, others as decimals: both to the last digit.
        let written = if angle.abs() < 1e-3 {
            format!("{angle:e}")
        } else {
            format!("{angle}")
        };
        notes.push(format!(
            "{what} {written} is taken as {named}: it is {:.1e} rad from it, \
             within the {RIGHT_ANGLE:e} to which axes are taken parallel",
            off.abs()
        ));
    }
    clean(right)
}

/// A transform as a base or tool placement (`what`), with rounding of exact zeros made exact
/// and angles within [`RIGHT_ANGLE`] of a right angle made that right angle ([`right_angle`]).
fn placement(t: &Matrix4<f64>, what: &str, notes: &mut Vec<String>) -> Placement {
    let p = Placement::from_transform(t);
    let mut rpy = p.rpy;
    for (angle, name) in rpy.iter_mut().zip(["roll", "pitch", "yaw"]) {
        *angle = right_angle(*angle, &format!("the {what}'s {name}"), notes);
    }
    Placement {
        xyz: p.xyz.map(clean),
        rpy,
    }
}

/// One rigid body's mass, first moment and inertia about the root origin, summed from links.
#[derive(Debug, Clone, Default)]
struct Body {
    mass: f64,
    first_moment: Vector3<f64>,
    inertia_origin: Matrix3<f64>,
}

impl Body {
    /// Adds a link's inertial, its frame at `frame` in the root frame.
    fn add(&mut self, frame: &Matrix4<f64>, inertial: &urdf_rs::Inertial) {
        let m = inertial.mass.value;
        if m == 0.0 {
            return;
        }
        let com_frame = frame * pose(&inertial.origin);
        let r = com_frame.fixed_view::<3, 3>(0, 0).into_owned();
        let c: Vector3<f64> = com_frame.fixed_view::<3, 1>(0, 3).into_owned();
        let i = &inertial.inertia;
        let local = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        let about_com = r * local * r.transpose();
        self.mass += m;
        self.first_moment += c * m;
        self.inertia_origin += about_com + parallel_axis(m, &c);
    }

    /// The body's centre of mass and its inertia about it, in the frame `frame`'s axes.
    fn in_frame(&self, frame: &Matrix4<f64>) -> (Vector3<f64>, Matrix3<f64>) {
        if self.mass == 0.0 {
            return (Vector3::zeros(), Matrix3::zeros());
        }
        let com = self.first_moment / self.mass;
        let about_com = self.inertia_origin - parallel_axis(self.mass, &com);
        let r = frame.fixed_view::<3, 3>(0, 0).into_owned();
        let o: Vector3<f64> = frame.fixed_view::<3, 1>(0, 3).into_owned();
        let local = r.transpose() * about_com * r;
        // Exactly symmetric, as the spec's six entries are.
        let symmetric = (local + local.transpose()) * 0.5;
        (r.transpose() * (com - o), symmetric)
    }
}

/// `m (|c|² 1 - c cᵀ)`: a point mass's inertia about the origin.
fn parallel_axis(m: f64, c: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * c.dot(c) - c * c.transpose()) * m
}

#[cfg(test)]
mod tests;
