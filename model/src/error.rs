//! Typed errors: what is wrong with a description, where, and what is accepted.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;
#[cfg(feature = "std")]
use std::path::PathBuf;

/// Where in a description a problem lies: a top-level key, a key of `[units]`, or a key of
/// one link (numbered from 1, as a user counts them).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// The link, 0-based, when the key belongs to a link.
    pub link: Option<usize>,
    /// The table the key sits in when it is neither top-level nor a link's (`"units"`).
    pub table: Option<&'static str>,
    /// The key.
    pub key: String,
}

impl Place {
    /// A top-level key.
    pub fn top(key: impl Into<String>) -> Self {
        Place {
            link: None,
            table: None,
            key: key.into(),
        }
    }

    /// A key of link `index` (0-based).
    pub fn link(index: usize, key: impl Into<String>) -> Self {
        Place {
            link: Some(index),
            table: None,
            key: key.into(),
        }
    }

    /// A key of a named sub-table such as `units`.
    pub fn table(table: &'static str, key: impl Into<String>) -> Self {
        Place {
            link: None,
            table: Some(table),
            key: key.into(),
        }
    }
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.link, self.table) {
            (Some(i), _) => write!(f, "link {}, key `{}`", i + 1, self.key),
            (None, Some(t)) => write!(f, "key `{}.{}`", t, self.key),
            (None, None) => write!(f, "key `{}`", self.key),
        }
    }
}

/// What is wrong. Every message says what is accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Problem {
    /// A key the description does not know.
    #[error("unknown key `{key}`; accepted keys here: {accepted}")]
    UnknownKey {
        /// The key as written.
        key: String,
        /// The keys accepted at that place, comma-separated.
        accepted: String,
    },
    /// A key given twice.
    #[error("duplicate key `{key}`; each key may be given once")]
    DuplicateKey {
        /// The key as written.
        key: String,
    },
    /// A required key that is absent.
    #[error("missing key `{key}`; {accepted}")]
    MissingKey {
        /// The key.
        key: &'static str,
        /// What may be given.
        accepted: &'static str,
    },
    /// A value of the wrong type.
    #[error("expected {expected}, found {found}")]
    WrongType {
        /// What is accepted, e.g. "a number".
        expected: &'static str,
        /// What was given, e.g. "a string".
        found: &'static str,
    },
    /// An array with the wrong number of elements.
    #[error("expected {expected} numbers, found {found}")]
    WrongLength {
        /// The number of elements accepted.
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// NaN or an infinity.
    #[error("{value} is not a finite number; accepted: finite numbers")]
    NonFinite {
        /// The value given.
        value: f64,
    },
    /// A nonzero number below the smallest normal `f64` in magnitude.
    #[error(
        "{value:e} is below the smallest normal number (2.2e-308) in magnitude: computed with, it keeps few of its digits and its reciprocal overflows; accepted: 0, or a magnitude of at least 2.2e-308"
    )]
    Subnormal {
        /// The value given.
        value: f64,
    },
    /// A mass below zero.
    #[error("negative mass {kilograms} kg; accepted: a mass >= 0 (0 or omitted: a massless link)")]
    NegativeMass {
        /// The mass, converted to kg.
        kilograms: f64,
    },
    /// An inertia tensor with a negative eigenvalue.
    #[error(
        "inertia tensor is not positive semi-definite (smallest eigenvalue {min_eigenvalue:e} kg·m²); accepted: a symmetric tensor [ixx, iyy, izz, ixy, ixz, iyz] about the centre of mass with no negative eigenvalue"
    )]
    InertiaNotPsd {
        /// The smallest eigenvalue (kg·m²).
        min_eigenvalue: f64,
    },
    /// Principal-axis moments that no rigid body has.
    #[error(
        "inertia breaks the triangle inequality {inequality} ({lhs:e} < {rhs:e} kg·m²); a rigid body has ixx + iyy >= izz, iyy + izz >= ixx and izz + ixx >= iyy; accepted: such a tensor, or `lumped_inertia = true` on a link whose tensor knowingly lumps in other bodies (a motor rotor)"
    )]
    TriangleInequality {
        /// The inequality broken.
        inequality: &'static str,
        /// Its left side (kg·m²).
        lhs: f64,
        /// Its right side (kg·m²).
        rhs: f64,
    },
    /// `theta` given on a revolute joint, whose angle is the joint variable.
    #[error(
        "`theta` = {radians} rad would be ignored: a revolute joint's angle is q + offset; accepted: `offset` for a constant angle added to q, or `joint = \"prismatic\"` for a fixed theta"
    )]
    IgnoredTheta {
        /// The value given (rad).
        radians: f64,
    },
    /// `d` given on a prismatic joint, whose offset is the joint variable.
    #[error(
        "`d` = {metres} m would be ignored: a prismatic joint's d is q + offset; accepted: `offset` for a constant length added to q, or `joint = \"revolute\"` for a fixed d"
    )]
    IgnoredD {
        /// The value given (m).
        metres: f64,
    },
    /// A convention name not known.
    #[error(
        "unknown convention `{found}`; accepted: \"standard\" (distal) or \"modified\" (proximal, Craig)"
    )]
    UnknownConvention {
        /// The name given.
        found: String,
    },
    /// A unit name not known.
    #[error("unknown {quantity} unit `{found}`; accepted: {accepted}")]
    UnknownUnit {
        /// "length", "mass" or "angle".
        quantity: &'static str,
        /// The name given.
        found: String,
        /// The names accepted.
        accepted: &'static str,
    },
    /// A joint kind not known.
    #[error("unknown joint `{found}`; accepted: \"revolute\" or \"prismatic\"")]
    UnknownJoint {
        /// The name given.
        found: String,
    },
    /// A description without links.
    #[error(
        "the robot has no links; accepted: one or more links (`[[link]]` tables in TOML, `#[dh(link(...))]` attributes)"
    )]
    NoLinks,
    /// A centre of mass implausibly far from its frame: almost always a unit slip.
    #[error(
        "centre of mass {metres} m from its link frame, beyond the plausible {limit} m (10 × the arm's reach + 1 m); check the length unit (`[units] length`), accepted: a centre of mass within that distance"
    )]
    ComTooFar {
        /// The distance (m).
        metres: f64,
        /// The bound (m).
        limit: f64,
    },
    /// More joints than the generator serves.
    #[error(
        "{joints} joints; accepted: at most {limit} (the derivation and the straight-line code grow faster than n³ with the joints: beyond this the expansion takes minutes)"
    )]
    TooManyJoints {
        /// The links given.
        joints: usize,
        /// The most accepted.
        limit: usize,
    },
    /// A number no arm has: a length, mass or inertia beyond any robot's, most likely a unit
    /// slip or a typo (and, unchecked, large enough to overflow what is computed from it).
    #[error(
        "{value:e} {unit} is beyond any arm's {quantity}; accepted: a {quantity} of at most {limit:e} {unit} in magnitude (check the units, `[units]`)"
    )]
    Implausible {
        /// What the number is: "length", "mass", "inertia".
        quantity: &'static str,
        /// The number, in SI units.
        value: f64,
        /// The largest magnitude accepted.
        limit: f64,
        /// The SI unit.
        unit: &'static str,
    },
    /// Gravity far beyond any planet's surface: most likely given in mm/s².
    #[error(
        "gravity of {magnitude} m/s² is {ratio:.0} times Earth's; gravity is in m/s² whatever `[units]` says (was it written in mm/s²?); accepted: a magnitude of at most {limit} m/s²",
        ratio = magnitude / 9.81
    )]
    ImplausibleGravity {
        /// |gravity| (m/s²).
        magnitude: f64,
        /// The largest magnitude accepted (m/s²).
        limit: f64,
    },
    /// A length of tens of metres in a file with no `[units]`: millimetres read as metres.
    #[error(
        "{metres} m with no `[units]`: longer than any arm's link (the largest reach about {limit} m); the numbers look like millimetres; accepted: `[units] length = \"mm\"` for millimetres, or `length = \"m\"` to say that metres are meant"
    )]
    LooksLikeMillimetres {
        /// The length as read (m).
        metres: f64,
        /// The longest length accepted without `[units]` (m).
        limit: f64,
    },
    /// The arm's mass packed in a volume no material is dense enough for: lengths given in
    /// metres under `length = "mm"` (or "in"), say.
    #[error(
        "{kilograms} kg within a reach of {metres:e} m would be {density:e} kg/m³, denser than any material (osmium: 2.3e4); the lengths look a thousand times too small (metres under `[units] length = \"mm\"`?); accepted: an arm less dense than {limit:e} kg/m³"
    )]
    TooDense {
        /// The total mass (kg).
        kilograms: f64,
        /// The reach (m).
        metres: f64,
        /// Mass over reach cubed (kg/m³).
        density: f64,
        /// The largest density accepted (kg/m³).
        limit: f64,
    },
    /// An armature or a friction coefficient below zero: it would feed energy into the arm.
    #[error(
        "negative {quantity} {value}; accepted: a value >= 0 (friction and rotor inertia take energy out of the arm, never put it in)"
    )]
    NegativeMotorValue {
        /// "armature", "viscous friction", "rotor inertia", ...
        quantity: &'static str,
        /// The value, converted to SI.
        value: f64,
    },
    /// Coulomb friction that pushes the way the joint moves.
    #[error(
        "Coulomb friction [{positive}, {negative}] would push along the motion; accepted: one number c >= 0 (c for q̇ > 0, -c for q̇ < 0), or [c_pos, c_neg] with c_pos >= 0 >= c_neg"
    )]
    CoulombSign {
        /// The torque for `q̇ > 0`, in SI.
        positive: f64,
        /// The torque for `q̇ < 0`, in SI.
        negative: f64,
    },
    /// A gearbox of ratio zero: no motor torque reaches the joint.
    #[error(
        "gear ratio 0; accepted: a nonzero ratio G of motor to joint velocity (negative where the motor turns the other way)"
    )]
    ZeroGearRatio,
    /// Both `[link.motor]` and the joint-side values it is converted to.
    #[error(
        "`{key}` given with `[link.motor]`, which sets it too; accepted: the motor table (motor side: inertia, gear_ratio, viscous, coulomb) or the joint-side `armature`, `viscous`, `coulomb`, not both"
    )]
    MotorAndJointSide {
        /// The joint-side key also given.
        key: &'static str,
    },
    /// Motor or friction data on a description with no mass anywhere.
    #[error(
        "motor or friction data on a description whose links have no mass and no inertia: its dynamics would be the motors' alone, which is a description missing its links' inertia; accepted: the links' `mass` and `inertia` with the motor data, or no motor data for a kinematic model"
    )]
    MotorOnMassless,
    /// Joint limits whose lower bound exceeds the upper.
    #[error(
        "limits [{lower}, {upper}] are out of order; accepted: [lower, upper] with lower <= upper"
    )]
    LimitsOutOfOrder {
        /// The lower bound given.
        lower: f64,
        /// The upper bound given.
        upper: f64,
    },
}

/// A problem with the place it concerns and the source location `S` of the offending text
/// (a byte range for TOML, a token span for derive attributes).
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic<S> {
    /// The key or link concerned.
    pub place: Place,
    /// What is wrong.
    pub problem: Problem,
    /// Where the offending text is.
    pub span: S,
}

impl<S> fmt::Display for Diagnostic<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.place, self.problem)
    }
}

/// A place in a text: 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct LineColumn {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
}

impl fmt::Display for LineColumn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// A problem located in a TOML file or string.
pub type Located = Diagnostic<LineColumn>;

/// A problem found by validation, which knows the place but not where its text is.
pub type Unlocated = Diagnostic<()>;

/// Why a description could not be loaded.
#[cfg(feature = "std")]
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    /// The file could not be read.
    #[error("{}: cannot read the spec file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The text is not valid TOML.
    #[error("{}:{line}:{column}: TOML syntax error: {message}", origin(file))]
    Syntax {
        /// The file, when read from one.
        file: Option<PathBuf>,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// The TOML is well-formed but the description is not valid; every problem is listed.
    #[error("{}", render_invalid(file, problems))]
    Invalid {
        /// The file, when read from one.
        file: Option<PathBuf>,
        /// Every problem found, in source order.
        problems: Vec<Located>,
    },
}

#[cfg(feature = "std")]
impl SpecError {
    /// The located problems of an invalid description (empty for I/O and syntax errors).
    pub fn problems(&self) -> &[Located] {
        match self {
            SpecError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}

#[cfg(feature = "std")]
fn origin(file: &Option<PathBuf>) -> String {
    use alloc::string::ToString;
    file.as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "<spec>".to_string())
}

#[cfg(feature = "std")]
fn render_invalid(file: &Option<PathBuf>, problems: &[Located]) -> String {
    let origin = origin(file);
    problems
        .iter()
        .map(|p| format!("{origin}:{}: {}: {}", p.span, p.place, p.problem))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Why a [`crate::NumericModel`] could not compute what was asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The description failed validation.
    #[error("invalid robot description: {}", .0.iter().map(|d| format!("{d}")).collect::<Vec<_>>().join("; "))]
    InvalidSpec(Vec<Unlocated>),
    /// The mass matrix is singular at this configuration, or so nearly that its inverse would
    /// multiply rounding errors by more than 10¹² (`crate::PIVOT_TOLERANCE`; e.g. massless
    /// links leave a joint without inertia), so forward dynamics has no trustworthy solution.
    #[error("the mass matrix is singular (or within PIVOT_TOLERANCE of it) at this configuration")]
    SingularMassMatrix,
}
