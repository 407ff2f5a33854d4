//! The robot description: a Denavit–Hartenberg table with each link's inertia, in SI units.
//!
//! A [`RobotSpec`] is built by [`crate::raw::parse_raw`] from TOML or from derive attributes
//! (both spellings go through the same code), or directly in code; [`RobotSpec::validate`]
//! checks the physics either way.

use alloc::string::String;
use alloc::vec::Vec;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::error::{Diagnostic, Place, Problem, Unlocated};
use crate::placement::Placement;

/// The Denavit–Hartenberg convention of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Convention {
    /// Standard (distal): `T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`.
    Standard,
    /// Modified (proximal, Craig): `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`.
    Modified,
}

impl Convention {
    /// The spelling used in specs: `"standard"` or `"modified"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        }
    }
}

/// The kind of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the joint's z axis: `theta_i = q_i + offset`.
    Revolute,
    /// Translation along the joint's z axis: `d_i = q_i + offset`.
    Prismatic,
}

impl JointKind {
    /// The spelling used in specs: `"revolute"` or `"prismatic"`.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// One row of the DH table and the inertia of the link it moves, in SI units.
///
/// With the standard convention `a`, `alpha` are `a_i`, `alpha_i`; with the modified one they are
/// `a_{i-1}`, `alpha_{i-1}`. The centre of mass and the inertia are expressed in the link's own
/// frame (frame `i`).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    /// Revolute or prismatic.
    pub joint: JointKind,
    /// Link length (m).
    pub a: f64,
    /// Link twist (rad).
    pub alpha: f64,
    /// Link offset (m); constant for revolute joints, must be 0 for prismatic ones.
    pub d: f64,
    /// Joint angle (rad); constant for prismatic joints, must be 0 for revolute ones.
    pub theta: f64,
    /// Added to the joint variable (rad for revolute, m for prismatic).
    pub offset: f64,
    /// Mass (kg); 0 for a massless link.
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, link-frame axes (kg·m²), symmetric.
    pub inertia: Matrix3<f64>,
    /// Joint limits `(lower, upper)` (rad or m), if given.
    pub limits: Option<(f64, f64)>,
    /// The tensor lumps in more than this link's rigid body (a motor rotor's reflected inertia,
    /// say), so the rigid-body triangle inequality is not required of it. It must still be
    /// positive semi-definite.
    pub lumped_inertia: bool,
    /// Reflected rotor inertia on the joint side, added to `M`'s diagonal: kg·m² for a revolute
    /// joint, kg for a prismatic one. `G² Jm` for a motor of inertia `Jm` behind a gearbox of
    /// ratio `G`.
    pub armature: f64,
    /// Viscous friction: the torque (N·m, or N for a prismatic joint) `viscous · q̇`.
    pub viscous: f64,
    /// Coulomb friction: the torque for `q̇ > 0` and the torque for `q̇ < 0` (`[c, -c]` when
    /// symmetric), none at `q̇ = 0`. The first is ≥ 0, the second ≤ 0.
    pub coulomb: [f64; 2],
}

impl LinkSpec {
    /// The friction torque at joint velocity `qd`: `viscous · qd` plus the Coulomb torque of
    /// `qd`'s sign (none at 0). What inverse dynamics adds to `M q̈ + C q̇ + G`.
    ///
    /// ```
    /// let link = dh_model::LinkSpec { viscous: 2.0, coulomb: [0.5, -0.25], ..Default::default() };
    /// assert_eq!(link.friction(1.0), 2.5);
    /// assert_eq!(link.friction(-1.0), -2.25);
    /// assert_eq!(link.friction(0.0), 0.0);
    /// ```
    pub fn friction(&self, qd: f64) -> f64 {
        let coulomb = if qd > 0.0 {
            self.coulomb[0]
        } else if qd < 0.0 {
            self.coulomb[1]
        } else {
            0.0
        };
        self.viscous * qd + coulomb
    }

    /// Whether the link has an armature or friction.
    pub fn has_motor(&self) -> bool {
        self.armature != 0.0 || self.viscous != 0.0 || self.coulomb != [0.0, 0.0]
    }
}

impl Default for LinkSpec {
    /// A massless revolute link with every length and angle zero, as the spec defaults say.
    fn default() -> Self {
        LinkSpec {
            joint: JointKind::Revolute,
            a: 0.0,
            alpha: 0.0,
            d: 0.0,
            theta: 0.0,
            offset: 0.0,
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
            limits: None,
            lumped_inertia: false,
            armature: 0.0,
            viscous: 0.0,
            coulomb: [0.0, 0.0],
        }
    }
}

/// A validated robot description, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSpec {
    /// The robot's name.
    pub name: String,
    /// The DH convention of the table.
    pub convention: Convention,
    /// Gravitational acceleration in the world frame (m/s²), e.g. `[0, 0, -9.81]`: the frame
    /// `base` is given in, which is the arm's frame 0 when `base` is the identity.
    pub gravity: Vector3<f64>,
    /// The links, base to tip.
    pub links: Vec<LinkSpec>,
    /// Where the arm's frame 0 is in the world frame.
    pub base: Placement,
    /// The tool point's frame in the last link frame: forward kinematics and the Jacobian are
    /// the tool's.
    pub tool: Placement,
}

/// Builds the symmetric inertia tensor from its six entries `[ixx, iyy, izz, ixy, ixz, iyz]`,
/// where `ixy` is the tensor's (0, 1) entry, as URDF writes it.
pub fn inertia_from_entries(e: [f64; 6]) -> Matrix3<f64> {
    let [ixx, iyy, izz, ixy, ixz, iyz] = e;
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// The six entries `[ixx, iyy, izz, ixy, ixz, iyz]` of a symmetric inertia tensor.
pub fn inertia_entries(i: &Matrix3<f64>) -> [f64; 6] {
    [
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 2)],
    ]
}

impl RobotSpec {
    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// The arm's reach bound: the sum of every |a| and |d| and the tool's offset (m). Prismatic
    /// strokes are included through their limits where given.
    pub fn reach(&self) -> f64 {
        self.tool.xyz.norm()
            + self
                .links
                .iter()
                .map(|l| {
                    let stroke = match (l.joint, l.limits) {
                        (JointKind::Prismatic, Some((lo, hi))) => lo.abs().max(hi.abs()),
                        _ => 0.0,
                    };
                    l.a.abs() + l.d.abs() + stroke
                })
                .sum::<f64>()
    }

    /// The farthest a centre of mass may lie from its link frame before it is taken for a
    /// unit slip: 10 × the reach plus 1 m.
    pub fn com_distance_limit(&self) -> f64 {
        10.0 * self.reach() + 1.0
    }

    /// The description as a [`ValidSpec`], if it passes [`RobotSpec::validate`].
    pub fn validated(self) -> Result<ValidSpec, Vec<Unlocated>> {
        self.validate()?;
        Ok(ValidSpec(self))
    }

    /// Checks the physics of a description: every number finite and not subnormal, masses
    /// non-negative, inertias positive semi-definite and within the triangle inequalities, no
    /// constant that the joint would ignore, plausible centres of mass, ordered limits, at
    /// least one link.
    ///
    /// Returns every problem found, each with the place it concerns.
    ///
    /// ```
    /// use dh_model::{RobotSpec, LinkSpec, Convention, Placement};
    /// let mut spec = RobotSpec {
    ///     name: "one".into(),
    ///     convention: Convention::Standard,
    ///     gravity: [0.0, 0.0, -9.81].into(),
    ///     links: vec![LinkSpec { a: 1.0, mass: -1.0, ..LinkSpec::default() }],
    ///     base: Placement::IDENTITY,
    ///     tool: Placement::IDENTITY,
    /// };
    /// let problems = spec.validate().unwrap_err();
    /// assert_eq!(problems[0].place.to_string(), "link 1, key `mass`");
    /// spec.links[0].mass = 1.0;
    /// assert!(spec.validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<(), Vec<Unlocated>> {
        let mut problems = Vec::new();
        if self.links.is_empty() {
            problems.push((Place::top("link"), Problem::NoLinks));
        }
        if self.links.len() > MAX_JOINTS {
            problems.push((
                Place::top("link"),
                Problem::TooManyJoints {
                    joints: self.links.len(),
                    limit: MAX_JOINTS,
                },
            ));
        }
        if let Some(&value) = self.gravity.iter().find(|g| !usable(**g)) {
            problems.push((Place::top("gravity"), unusable(value)));
        } else if self.gravity.norm() > MAX_GRAVITY {
            problems.push((
                Place::top("gravity"),
                Problem::ImplausibleGravity {
                    magnitude: self.gravity.norm(),
                    limit: MAX_GRAVITY,
                },
            ));
        }
        // Every number finite and within what an arm can have first: only then are the
        // bounds below, computed from sums and products of them, free of overflow.
        let before = problems.len();
        for (index, link) in self.links.iter().enumerate() {
            check_numbers(index, link, &mut problems);
        }
        check_placement("base", &self.base, &mut problems);
        check_placement("tool", &self.tool, &mut problems);
        if problems.len() == before {
            let limit = self.com_distance_limit();
            for (index, link) in self.links.iter().enumerate() {
                validate_link(index, link, limit, &mut problems);
            }
            self.check_density(&mut problems);
            self.check_motors(&mut problems);
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems
                .into_iter()
                .map(|(place, problem)| Diagnostic {
                    place,
                    problem,
                    span: (),
                })
                .collect())
        }
    }
}

/// The most joints a description may have: longer chains than any arm's (snake robots
/// included): at 60 joints the expansion takes 48 s and 3.3 GB (docs/performance.md,
/// "Expansion time").
pub const MAX_JOINTS: usize = 32;

/// The largest length accepted (m): beyond any arm, so that a unit slip or a typo is caught,
/// and small enough that no bound computed from lengths overflows.
pub const MAX_LENGTH: f64 = 1e3;
/// The largest mass accepted (kg).
pub const MAX_MASS: f64 = 1e6;
/// The largest inertia entry accepted (kg·m²): the largest mass at the largest length.
pub const MAX_INERTIA: f64 = MAX_MASS * MAX_LENGTH * MAX_LENGTH;
/// The largest friction coefficient accepted (N·m, N·m·s/rad, or N and N·s/m): a thousand
/// times the largest industrial joint's, so that only a slip goes beyond it.
pub const MAX_FRICTION: f64 = 1e6;
/// The largest gravity accepted (m/s²): ten times Earth's, about four times Jupiter's.
pub const MAX_GRAVITY: f64 = 100.0;
/// The largest density accepted (kg/m³), the arm's mass over its reach cubed: fifty times
/// osmium's, so that only a unit slip (metres read as millimetres) goes beyond it.
pub const MAX_DENSITY: f64 = 1e6;

impl RobotSpec {
    /// Mass over reach cubed, against [`MAX_DENSITY`]: lengths a thousand times too small.
    fn check_density(&self, problems: &mut Vec<(Place, Problem)>) {
        let kilograms: f64 = self.links.iter().map(|l| l.mass).sum();
        let com = self.links.iter().map(|l| l.com.norm()).fold(0.0, f64::max);
        let metres = self.reach().max(com);
        if metres == 0.0 || kilograms <= 0.0 {
            return;
        }
        let density = kilograms / (metres * metres * metres);
        if density > MAX_DENSITY {
            problems.push((
                Place::top("link"),
                Problem::TooDense {
                    kilograms,
                    metres,
                    density,
                    limit: MAX_DENSITY,
                },
            ));
        }
    }
}

impl RobotSpec {
    /// Armatures and friction: non-negative, Coulomb against the motion, and only on a
    /// description that has some mass.
    fn check_motors(&self, problems: &mut Vec<(Place, Problem)>) {
        let massless = self
            .links
            .iter()
            .all(|l| l.mass == 0.0 && l.inertia == Matrix3::zeros());
        for (index, link) in self.links.iter().enumerate() {
            let place = |key: &'static str| Place::link(index, key);
            for (key, quantity, value) in [
                ("armature", "armature", link.armature),
                ("viscous", "viscous friction", link.viscous),
            ] {
                if value < 0.0 {
                    problems.push((place(key), Problem::NegativeMotorValue { quantity, value }));
                }
            }
            let [positive, negative] = link.coulomb;
            if positive < 0.0 || negative > 0.0 {
                problems.push((
                    place("coulomb"),
                    Problem::CoulombSign { positive, negative },
                ));
            }
            if massless && link.has_motor() {
                let key = if link.armature != 0.0 {
                    "armature"
                } else if link.viscous != 0.0 {
                    "viscous"
                } else {
                    "coulomb"
                };
                problems.push((place(key), Problem::MotorOnMassless));
            }
        }
    }
}

/// Every number of a link finite, and within what an arm can have.
fn check_numbers(index: usize, link: &LinkSpec, problems: &mut Vec<(Place, Problem)>) {
    let place = |key: &'static str| Place::link(index, key);
    let mut lengths: Vec<(&str, f64)> = alloc::vec![("a", link.a), ("d", link.d)];
    lengths.extend(link.com.iter().map(|&c| ("com", c)));
    if link.joint == JointKind::Prismatic {
        lengths.push(("offset", link.offset));
        if let Some((lo, hi)) = link.limits {
            lengths.extend([("limits", lo), ("limits", hi)]);
        }
    }
    let inertia = inertia_entries(&link.inertia).map(|i| ("inertia", i));
    let checks = lengths
        .into_iter()
        .map(|(key, v)| (key, v, "length", MAX_LENGTH, "m"))
        .chain(core::iter::once((
            "mass", link.mass, "mass", MAX_MASS, "kg",
        )))
        .chain(
            inertia
                .into_iter()
                .map(|(key, v)| (key, v, "inertia", MAX_INERTIA, "kg·m²")),
        );
    let (armature_limit, armature_unit, torque_unit) = match link.joint {
        JointKind::Revolute => (MAX_INERTIA, "kg·m²", "N·m"),
        JointKind::Prismatic => (MAX_MASS, "kg", "N"),
    };
    let motor = [
        (
            "armature",
            link.armature,
            "armature",
            armature_limit,
            armature_unit,
        ),
        (
            "viscous",
            link.viscous,
            "friction",
            MAX_FRICTION,
            torque_unit,
        ),
        (
            "coulomb",
            link.coulomb[0],
            "friction",
            MAX_FRICTION,
            torque_unit,
        ),
        (
            "coulomb",
            link.coulomb[1],
            "friction",
            MAX_FRICTION,
            torque_unit,
        ),
    ];
    let checks = checks.chain(motor);
    let mut reported: Vec<&str> = Vec::new();
    for (key, value, quantity, limit, unit) in checks {
        // A non-finite number is reported by `validate_link`'s finiteness check.
        if value.is_finite() && value.abs() > limit && !reported.contains(&key) {
            reported.push(key);
            problems.push((
                place(key),
                Problem::Implausible {
                    quantity,
                    value,
                    limit,
                    unit,
                },
            ));
        }
    }
}

/// Whether a number can be computed with: finite, and zero or normal. A subnormal number
/// (nonzero, below `f64::MIN_POSITIVE`, 2.2e-308, in magnitude) keeps few of its digits
/// through arithmetic and its reciprocal overflows: a last link of 1e-320 kg made the inverse
/// mass matrix infinite and its products NaN.
pub(crate) fn usable(value: f64) -> bool {
    value.is_finite() && !value.is_subnormal()
}

/// What is wrong with a number that is not [`usable`].
pub(crate) fn unusable(value: f64) -> Problem {
    if value.is_finite() {
        Problem::Subnormal { value }
    } else {
        Problem::NonFinite { value }
    }
}

/// A placement's numbers: finite, and its offset within [`MAX_LENGTH`].
fn check_placement(table: &'static str, p: &Placement, problems: &mut Vec<(Place, Problem)>) {
    if let Some(&value) = p.xyz.iter().find(|v| !usable(**v)) {
        problems.push((Place::table(table, "xyz"), unusable(value)));
    } else if let Some(&value) = p.xyz.iter().find(|v| v.abs() > MAX_LENGTH) {
        problems.push((
            Place::table(table, "xyz"),
            Problem::Implausible {
                quantity: "length",
                value,
                limit: MAX_LENGTH,
                unit: "m",
            },
        ));
    }
    if let Some(&value) = p.rpy.iter().find(|v| !usable(**v)) {
        problems.push((Place::table(table, "rpy"), unusable(value)));
    }
}

fn validate_link(
    index: usize,
    link: &LinkSpec,
    com_limit: f64,
    problems: &mut Vec<(Place, Problem)>,
) {
    let place = |key: &'static str| Place::link(index, key);
    let scalars = [
        ("a", link.a),
        ("alpha", link.alpha),
        ("d", link.d),
        ("theta", link.theta),
        ("offset", link.offset),
        ("mass", link.mass),
        ("armature", link.armature),
        ("viscous", link.viscous),
        ("coulomb", link.coulomb[0]),
        ("coulomb", link.coulomb[1]),
    ];
    let mut finite = true;
    for (key, value) in scalars {
        if !usable(value) {
            problems.push((place(key), unusable(value)));
            finite = false;
        }
    }
    for (key, values) in [
        ("com", link.com.as_slice().to_vec()),
        ("inertia", inertia_entries(&link.inertia).to_vec()),
    ] {
        if let Some(value) = values.iter().copied().find(|v| !usable(*v)) {
            problems.push((place(key), unusable(value)));
            finite = false;
        }
    }
    if let Some((lower, upper)) = link.limits {
        if !usable(lower) || !usable(upper) {
            let value = if usable(lower) { upper } else { lower };
            problems.push((place("limits"), unusable(value)));
        } else if lower > upper {
            problems.push((place("limits"), Problem::LimitsOutOfOrder { lower, upper }));
        }
    }
    if !finite {
        return;
    }
    if link.mass < 0.0 {
        problems.push((
            place("mass"),
            Problem::NegativeMass {
                kilograms: link.mass,
            },
        ));
    }
    match link.joint {
        JointKind::Revolute if link.theta != 0.0 => problems.push((
            place("theta"),
            Problem::IgnoredTheta {
                radians: link.theta,
            },
        )),
        JointKind::Prismatic if link.d != 0.0 => {
            problems.push((place("d"), Problem::IgnoredD { metres: link.d }))
        }
        _ => {}
    }
    check_inertia(&link.inertia, link.lumped_inertia, &mut |p| {
        problems.push((place("inertia"), p))
    });
    let distance = link.com.norm();
    if distance > com_limit {
        problems.push((
            place("com"),
            Problem::ComTooFar {
                metres: distance,
                limit: com_limit,
            },
        ));
    }
}

/// Relative tolerance of the inertia checks, so that a tensor written with rounded entries
/// (a thin rod, `Izz = 0`) is not rejected for rounding.
const INERTIA_TOLERANCE: f64 = 1e-9;

fn check_inertia(inertia: &Matrix3<f64>, lumped: bool, report: &mut dyn FnMut(Problem)) {
    let scale = inertia.diagonal().abs().max().max(f64::MIN_POSITIVE);
    let tol = INERTIA_TOLERANCE * scale;
    let eigen = SymmetricEigen::new(*inertia);
    let min_eigenvalue = eigen.eigenvalues.min();
    if min_eigenvalue < -tol {
        report(Problem::InertiaNotPsd { min_eigenvalue });
        return;
    }
    if lumped {
        return;
    }
    let (ixx, iyy, izz) = (inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)]);
    for (inequality, lhs, rhs) in [
        ("ixx + iyy >= izz", ixx + iyy, izz),
        ("iyy + izz >= ixx", iyy + izz, ixx),
        ("izz + ixx >= iyy", izz + ixx, iyy),
    ] {
        if lhs < rhs - tol {
            report(Problem::TriangleInequality {
                inequality,
                lhs,
                rhs,
            });
        }
    }
}

/// A description that passed [`RobotSpec::validate`]: what the code generator takes, so that
/// it never sees a description it would have to reject. Made by [`RobotSpec::validated`];
/// reads as the [`RobotSpec`] it holds.
///
/// ```
/// let spec = dh_model::RobotSpec::from_toml_str(r#"
///     name = "pendulum"
///     convention = "standard"
///     gravity = [0.0, -9.81, 0.0]
///     [[link]]
///     a = 1.0
///     mass = 2.0
/// "#).unwrap();
/// let valid = spec.validated().unwrap();
/// assert_eq!(valid.dof(), 1);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ValidSpec(RobotSpec);

impl ValidSpec {
    /// The description.
    pub fn spec(&self) -> &RobotSpec {
        &self.0
    }

    /// The description, given back.
    pub fn into_inner(self) -> RobotSpec {
        self.0
    }
}

impl core::ops::Deref for ValidSpec {
    type Target = RobotSpec;
    fn deref(&self) -> &RobotSpec {
        &self.0
    }
}

impl TryFrom<RobotSpec> for ValidSpec {
    type Error = Vec<Unlocated>;
    fn try_from(spec: RobotSpec) -> Result<Self, Self::Error> {
        spec.validated()
    }
}
