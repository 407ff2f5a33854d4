//! The one parser both spellings of a description go through.
//!
//! TOML files and `#[derive(DhRobot)]` attributes are first turned into the same small tree of
//! [`Raw`] values, each carrying the source location `S` of its text (a byte range for TOML, a
//! token span in the derive). [`parse_raw`] turns that tree into a [`RobotSpec`] in SI units and
//! validates it, so both spellings accept exactly the same keys and report the same problems.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use nalgebra::Vector3;

use crate::error::{Diagnostic, Place, Problem};
use crate::placement::Placement;
use crate::spec::{Convention, JointKind, LinkSpec, RobotSpec, ValidSpec, inertia_from_entries};

/// A value of the description tree.
#[derive(Debug, Clone, PartialEq)]
pub enum RawValue<S> {
    /// A number (integer and float literals alike).
    Number(f64),
    /// A string.
    Str(String),
    /// A boolean.
    Bool(bool),
    /// An array.
    Array(Vec<Raw<S>>),
    /// A table, its entries in source order (duplicates kept, so they can be reported).
    Table(Vec<RawEntry<S>>),
    /// Anything else the source can spell (a TOML date, ...), by the name of its type.
    Other(&'static str),
    /// A value whose problem the front end has reported already (a derive attribute's
    /// expression that does not evaluate): the parser says nothing more of it, so that the
    /// other problems are still found and none is reported twice.
    Invalid,
}

/// A value and where its text is.
#[derive(Debug, Clone, PartialEq)]
pub struct Raw<S> {
    /// The value.
    pub value: RawValue<S>,
    /// Where it was written.
    pub span: S,
}

/// One `key = value` of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct RawEntry<S> {
    /// The key.
    pub key: String,
    /// Where the key was written.
    pub key_span: S,
    /// The value.
    pub value: Raw<S>,
}

impl<S> RawValue<S> {
    /// The type's name as the error messages say it: "a number", "a string", ...
    pub fn type_name(&self) -> &'static str {
        match self {
            RawValue::Number(_) => "a number",
            RawValue::Str(_) => "a string",
            RawValue::Bool(_) => "a boolean",
            RawValue::Array(_) => "an array",
            RawValue::Table(_) => "a table",
            RawValue::Other(name) => name,
            RawValue::Invalid => "an invalid value",
        }
    }
}

/// A closed set of keys: each table's accepted keys are an enum, so that every key is matched
/// exhaustively and a key added later cannot fall into another key's arm.
trait Key: Copy + 'static {
    /// Every key, in the order the messages list them.
    const ALL: &'static [Self];
    /// The key as written.
    fn name(self) -> &'static str;
}

/// An enum of keys and their spellings, with its [`Key`] impl.
macro_rules! keys {
    ($(#[$doc:meta])* enum $ty:ident { $($variant:ident = $name:literal),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        enum $ty {
            $($variant),+
        }

        impl Key for $ty {
            const ALL: &'static [Self] = &[$($ty::$variant),+];
            fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }
    };
}

keys! {
    /// The top-level keys of a description.
    enum TopKey {
        Name = "name",
        Convention = "convention",
        Gravity = "gravity",
        Units = "units",
        Link = "link",
        Base = "base",
        Tool = "tool",
    }
}

keys! {
    /// The keys of `[base]` and `[tool]`.
    enum PlacementKey {
        Xyz = "xyz",
        Rpy = "rpy",
    }
}

keys! {
    /// The keys of `[units]`.
    enum UnitKey {
        Length = "length",
        Mass = "mass",
        Angle = "angle",
    }
}

keys! {
    /// The keys of a link.
    enum LinkKey {
        Joint = "joint",
        A = "a",
        Alpha = "alpha",
        D = "d",
        Theta = "theta",
        Offset = "offset",
        Mass = "mass",
        Com = "com",
        Inertia = "inertia",
        Limits = "limits",
        LumpedInertia = "lumped_inertia",
        Armature = "armature",
        Viscous = "viscous",
        Coulomb = "coulomb",
        Motor = "motor",
    }
}

keys! {
    /// The keys of a link's `[link.motor]`: the motor's values as Robotics Toolbox stores
    /// them, referred to the motor side of the gearbox.
    enum MotorKey {
        Inertia = "inertia",
        GearRatio = "gear_ratio",
        Viscous = "viscous",
        Coulomb = "coulomb",
    }
}

const LENGTH_UNITS: &[(&str, f64)] = &[("m", 1.0), ("mm", 1e-3), ("in", 0.0254)];
const MASS_UNITS: &[(&str, f64)] = &[("kg", 1.0), ("g", 1e-3)];
const ANGLE_UNITS: &[(&str, f64)] = &[("rad", 1.0), ("deg", core::f64::consts::PI / 180.0)];

/// Scale factors from the description's units to SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// Metres per length unit.
    pub length: f64,
    /// Kilograms per mass unit.
    pub mass: f64,
    /// Radians per angle unit.
    pub angle: f64,
}

impl Default for Units {
    fn default() -> Self {
        Units {
            length: 1.0,
            mass: 1.0,
            angle: 1.0,
        }
    }
}

struct Parser<S> {
    diagnostics: Vec<Diagnostic<S>>,
    /// Where each key was written, to locate the physics problems found after conversion.
    spans: Vec<(Place, S)>,
    /// The links whose armature and friction come from a `[link.motor]` table.
    motor_links: Vec<usize>,
}

impl<S: Clone> Parser<S> {
    fn report(&mut self, place: Place, problem: Problem, span: &S) {
        self.diagnostics.push(Diagnostic {
            place,
            problem,
            span: span.clone(),
        });
    }

    /// The entries of a table, each key once, with the key they are: unknown and duplicate
    /// keys are reported and dropped.
    fn entries<'t, K: Key + PartialEq>(
        &mut self,
        entries: &'t [RawEntry<S>],
        place: impl Fn(&str) -> Place,
    ) -> Vec<(K, &'t RawEntry<S>)> {
        let mut kept: Vec<(K, &RawEntry<S>)> = Vec::new();
        for entry in entries {
            match K::ALL.iter().copied().find(|k| k.name() == entry.key) {
                None => {
                    let accepted: Vec<&str> = K::ALL.iter().map(|k| k.name()).collect();
                    self.report(
                        place(&entry.key),
                        Problem::UnknownKey {
                            key: entry.key.clone(),
                            accepted: accepted.join(", "),
                        },
                        &entry.key_span,
                    );
                }
                Some(key) if kept.iter().any(|(k, _)| *k == key) => self.report(
                    place(&entry.key),
                    Problem::DuplicateKey {
                        key: entry.key.clone(),
                    },
                    &entry.key_span,
                ),
                Some(key) => {
                    self.spans
                        .push((place(&entry.key), entry.value.span.clone()));
                    kept.push((key, entry));
                }
            }
        }
        kept
    }

    fn number(&mut self, place: Place, raw: &Raw<S>) -> Option<f64> {
        match raw.value {
            RawValue::Invalid => None,
            RawValue::Number(v) if crate::spec::usable(v) => Some(v),
            RawValue::Number(value) => {
                self.report(place, crate::spec::unusable(value), &raw.span);
                None
            }
            ref other => {
                self.report(
                    place,
                    Problem::WrongType {
                        expected: "a number",
                        found: other.type_name(),
                    },
                    &raw.span,
                );
                None
            }
        }
    }

    /// A number in the description's `unit`, stored in SI into `slot`.
    fn scalar(&mut self, place: Place, raw: &Raw<S>, unit: f64, slot: &mut f64) {
        if let Some(v) = self.number(place, raw) {
            *slot = v * unit;
        }
    }

    fn numbers<const K: usize>(&mut self, place: Place, raw: &Raw<S>) -> Option<[f64; K]> {
        if matches!(raw.value, RawValue::Invalid) {
            return None;
        }
        let RawValue::Array(items) = &raw.value else {
            let expected = match K {
                2 => "an array of 2 numbers",
                3 => "an array of 3 numbers",
                _ => "an array of 6 numbers",
            };
            self.report(
                place,
                Problem::WrongType {
                    expected,
                    found: raw.value.type_name(),
                },
                &raw.span,
            );
            return None;
        };
        if items.len() != K {
            self.report(
                place,
                Problem::WrongLength {
                    expected: K,
                    found: items.len(),
                },
                &raw.span,
            );
            return None;
        }
        let mut out = [0.0; K];
        let mut ok = true;
        for (slot, item) in out.iter_mut().zip(items) {
            match self.number(place.clone(), item) {
                Some(v) => *slot = v,
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    fn string<'r>(&mut self, place: Place, raw: &'r Raw<S>) -> Option<&'r str> {
        match &raw.value {
            RawValue::Str(s) => Some(s),
            RawValue::Invalid => None,
            other => {
                self.report(
                    place,
                    Problem::WrongType {
                        expected: "a string",
                        found: other.type_name(),
                    },
                    &raw.span,
                );
                None
            }
        }
    }

    fn unit(
        &mut self,
        raw: &RawEntry<S>,
        quantity: &'static str,
        table: &[(&str, f64)],
        accepted: &'static str,
    ) -> Option<f64> {
        let place = Place::table("units", quantity);
        let name = self.string(place.clone(), &raw.value)?;
        match table.iter().find(|(n, _)| *n == name) {
            Some((_, factor)) => Some(*factor),
            None => {
                self.report(
                    place,
                    Problem::UnknownUnit {
                        quantity,
                        found: name.to_string(),
                        accepted,
                    },
                    &raw.value.span,
                );
                None
            }
        }
    }

    /// The entries of a value that must be a table, or a reported type error.
    fn table<'r>(
        &mut self,
        place: Place,
        raw: &'r Raw<S>,
        expected: &'static str,
    ) -> Option<&'r [RawEntry<S>]> {
        match &raw.value {
            RawValue::Table(entries) => Some(entries),
            RawValue::Invalid => None,
            other => {
                self.report(
                    place,
                    Problem::WrongType {
                        expected,
                        found: other.type_name(),
                    },
                    &raw.span,
                );
                None
            }
        }
    }

    fn units(&mut self, raw: &Raw<S>) -> Units {
        let mut units = Units::default();
        let Some(entries) = self.table(
            Place::top("units"),
            raw,
            "a table of `length`, `mass`, `angle`",
        ) else {
            return units;
        };
        for (key, entry) in self.entries(entries, |k| Place::table("units", k)) {
            match key {
                UnitKey::Length => {
                    if let Some(f) =
                        self.unit(entry, "length", LENGTH_UNITS, "\"m\", \"mm\", \"in\"")
                    {
                        units.length = f;
                    }
                }
                UnitKey::Mass => {
                    if let Some(f) = self.unit(entry, "mass", MASS_UNITS, "\"kg\", \"g\"") {
                        units.mass = f;
                    }
                }
                UnitKey::Angle => {
                    if let Some(f) = self.unit(entry, "angle", ANGLE_UNITS, "\"rad\", \"deg\"") {
                        units.angle = f;
                    }
                }
            }
        }
        units
    }

    /// `[base]` or `[tool]`: a translation in length units and a roll–pitch–yaw in angle units,
    /// each defaulting to zero.
    fn placement(&mut self, table: &'static str, raw: &Raw<S>, units: &Units) -> Placement {
        let mut placement = Placement::IDENTITY;
        let Some(entries) = self.table(Place::top(table), raw, "a table of `xyz`, `rpy`") else {
            return placement;
        };
        for (key, entry) in self.entries::<PlacementKey>(entries, |k| Place::table(table, k)) {
            let place = Place::table(table, key.name());
            if let Some(v) = self.numbers::<3>(place, &entry.value) {
                match key {
                    PlacementKey::Xyz => placement.xyz = Vector3::from(v) * units.length,
                    PlacementKey::Rpy => placement.rpy = Vector3::from(v) * units.angle,
                }
            }
        }
        placement
    }

    fn link(&mut self, index: usize, raw: &Raw<S>, units: &Units) -> Option<LinkSpec> {
        let entries = self.table(Place::top("link"), raw, "a table of link keys")?;
        let entries = self.entries::<LinkKey>(entries, |k| Place::link(index, k));
        let before = self.diagnostics.len();
        let mut link = LinkSpec::default();
        // The joint kind decides the unit of `offset` and `limits`, so it is read first.
        if let Some((_, e)) = entries.iter().find(|(k, _)| *k == LinkKey::Joint) {
            let place = Place::link(index, "joint");
            if let Some(name) = self.string(place.clone(), &e.value) {
                match name {
                    "revolute" => link.joint = JointKind::Revolute,
                    "prismatic" => link.joint = JointKind::Prismatic,
                    other => self.report(
                        place,
                        Problem::UnknownJoint {
                            found: other.to_string(),
                        },
                        &e.value.span,
                    ),
                }
            }
        }
        let joint_unit = match link.joint {
            JointKind::Revolute => units.angle,
            JointKind::Prismatic => units.length,
        };
        let motor = MotorUnits::new(link.joint, units);
        let mut motor_table = None;
        for &(key, e) in &entries {
            let place = Place::link(index, key.name());
            let raw = &e.value;
            match key {
                LinkKey::Joint => {}
                LinkKey::LumpedInertia => match raw.value {
                    RawValue::Bool(b) => link.lumped_inertia = b,
                    RawValue::Invalid => {}
                    ref other => self.report(
                        place,
                        Problem::WrongType {
                            expected: "a boolean",
                            found: other.type_name(),
                        },
                        &raw.span,
                    ),
                },
                LinkKey::A => self.scalar(place, raw, units.length, &mut link.a),
                LinkKey::Alpha => self.scalar(place, raw, units.angle, &mut link.alpha),
                LinkKey::D => self.scalar(place, raw, units.length, &mut link.d),
                LinkKey::Theta => self.scalar(place, raw, units.angle, &mut link.theta),
                LinkKey::Offset => self.scalar(place, raw, joint_unit, &mut link.offset),
                LinkKey::Mass => self.scalar(place, raw, units.mass, &mut link.mass),
                LinkKey::Com => {
                    if let Some(c) = self.numbers::<3>(place, raw) {
                        link.com = Vector3::from(c) * units.length;
                    }
                }
                LinkKey::Inertia => {
                    if let Some(i) = self.numbers::<6>(place, raw) {
                        link.inertia =
                            inertia_from_entries(i) * (units.mass * units.length * units.length);
                    }
                }
                LinkKey::Limits => {
                    if let Some([lo, hi]) = self.numbers::<2>(place, raw) {
                        link.limits = Some((lo * joint_unit, hi * joint_unit));
                    }
                }
                LinkKey::Armature => self.scalar(place, raw, motor.armature, &mut link.armature),
                LinkKey::Viscous => self.scalar(place, raw, motor.viscous, &mut link.viscous),
                LinkKey::Coulomb => {
                    if let Some(c) = self.coulomb(place, raw) {
                        link.coulomb = c.map(|c| c * motor.torque);
                    }
                }
                LinkKey::Motor => motor_table = Some(e),
            }
        }
        if let Some(entry) = motor_table {
            for (key, other) in &entries {
                let clash = match key {
                    LinkKey::Armature | LinkKey::Viscous | LinkKey::Coulomb => key.name(),
                    _ => continue,
                };
                self.report(
                    Place::link(index, clash),
                    Problem::MotorAndJointSide { key: clash },
                    &other.key_span,
                );
            }
            self.motor_links.push(index);
            self.motor(index, entry, units, link.joint, &mut link);
        }
        (self.diagnostics.len() == before).then_some(link)
    }

    /// A Coulomb friction: one number `c` (`[c, -c]`) or `[c_pos, c_neg]`, in the
    /// description's units.
    fn coulomb(&mut self, place: Place, raw: &Raw<S>) -> Option<[f64; 2]> {
        match raw.value {
            RawValue::Number(_) | RawValue::Invalid => self.number(place, raw).map(|c| [c, -c]),
            RawValue::Array(_) => self.numbers::<2>(place, raw),
            ref other => {
                self.report(
                    place,
                    Problem::WrongType {
                        expected: "a number c (c for q̇ > 0, -c for q̇ < 0) or an array [c_pos, c_neg]",
                        found: other.type_name(),
                    },
                    &raw.span,
                );
                None
            }
        }
    }

    /// `[link.motor]`, converted to the joint side: `armature = G² Jm`, `viscous = G² B`,
    /// `coulomb = |G| [Tc+, Tc-]`.
    fn motor(
        &mut self,
        index: usize,
        entry: &RawEntry<S>,
        units: &Units,
        joint: JointKind,
        link: &mut LinkSpec,
    ) {
        let Some(entries) = self.table(
            Place::link(index, "motor"),
            &entry.value,
            "a table of `inertia`, `gear_ratio`, `viscous`, `coulomb`",
        ) else {
            return;
        };
        let entries =
            self.entries::<MotorKey>(entries, |k| Place::link(index, format!("motor.{k}")));
        // The rotor turns whatever the joint does: its values are rotational, and a
        // prismatic joint's gear ratio is radians of the motor per length unit of the joint.
        let rotational = units.mass * units.length * units.length;
        let per_joint_unit = match joint {
            JointKind::Revolute => 1.0,
            JointKind::Prismatic => 1.0 / units.length,
        };
        let ratio_given = entries.iter().any(|(k, _)| *k == MotorKey::GearRatio);
        let (mut inertia, mut ratio, mut viscous, mut coulomb) = (0.0, None, 0.0, [0.0, 0.0]);
        for (key, e) in entries {
            let place = Place::link(index, format!("motor.{}", key.name()));
            let raw = &e.value;
            match key {
                MotorKey::Inertia => self.scalar(place, raw, rotational, &mut inertia),
                MotorKey::Viscous => self.scalar(place, raw, rotational, &mut viscous),
                MotorKey::Coulomb => {
                    if let Some(c) = self.coulomb(place, raw) {
                        coulomb = c.map(|c| c * rotational);
                    }
                }
                MotorKey::GearRatio => {
                    if let Some(g) = self.number(place.clone(), raw) {
                        if g == 0.0 {
                            self.report(place, Problem::ZeroGearRatio, &raw.span);
                        } else {
                            ratio = Some(g * per_joint_unit);
                        }
                    }
                }
            }
        }
        let Some(g) = ratio else {
            if !ratio_given {
                self.report(
                    Place::link(index, "motor.gear_ratio"),
                    Problem::MissingKey {
                        key: "gear_ratio",
                        accepted: "give the gearbox's ratio G of motor to joint velocity, e.g. gear_ratio = -62.61 (1 for a direct drive)",
                    },
                    &entry.key_span,
                );
            }
            return;
        };
        // Negative rotor values are reported as the joint-side values they become, whose
        // signs G² and |G| keep.
        link.armature = g * g * inertia;
        link.viscous = g * g * viscous;
        link.coulomb = coulomb.map(|c| g.abs() * c);
    }

    fn span_of(&self, place: &Place) -> Option<S> {
        self.spans
            .iter()
            .find(|(p, _)| p == place)
            .map(|(_, s)| s.clone())
    }
}

/// Turns a description tree into a validated [`RobotSpec`] in SI units ([`ValidSpec`]).
///
/// `root` is the top-level table's entries and `root_span` where the description as a whole is
/// (used for problems with no better place, such as a missing key). Every problem found is
/// returned, not only the first.
///
/// ```
/// use dh_model::raw::{parse_raw, Raw, RawEntry, RawValue};
/// let entry = |key: &str, value| RawEntry {
///     key: key.into(),
///     key_span: (),
///     value: Raw { value, span: () },
/// };
/// let num = |v| Raw { value: RawValue::Number(v), span: () };
/// let root = vec![
///     entry("name", RawValue::Str("one".into())),
///     entry("convention", RawValue::Str("standard".into())),
///     entry("gravity", RawValue::Array(vec![num(0.0), num(0.0), num(-9.81)])),
///     entry("units", RawValue::Table(vec![entry("length", RawValue::Str("mm".into()))])),
///     entry("link", RawValue::Array(vec![Raw {
///         value: RawValue::Table(vec![entry("a", RawValue::Number(250.0))]),
///         span: (),
///     }])),
/// ];
/// let spec = parse_raw(&root, ()).unwrap();
/// assert_eq!(spec.links[0].a, 0.25);
/// ```
pub fn parse_raw<S: Clone>(
    root: &[RawEntry<S>],
    root_span: S,
) -> Result<ValidSpec, Vec<Diagnostic<S>>> {
    let mut p = Parser {
        diagnostics: Vec::new(),
        spans: Vec::new(),
        motor_links: Vec::new(),
    };
    let entries = p.entries::<TopKey>(root, |k| Place::top(k));
    let get = |key: TopKey| {
        entries
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, e)| &e.value)
    };

    let units = get(TopKey::Units)
        .map(|raw| p.units(raw))
        .unwrap_or_default();

    let name = match get(TopKey::Name) {
        Some(raw) => p.string(Place::top("name"), raw).map(str::to_string),
        None => {
            p.report(
                Place::top("name"),
                Problem::MissingKey {
                    key: "name",
                    accepted: "give the robot a name, e.g. name = \"puma560\"",
                },
                &root_span,
            );
            None
        }
    };
    let convention = match get(TopKey::Convention) {
        Some(raw) => match p.string(Place::top("convention"), raw) {
            Some("standard") => Some(Convention::Standard),
            Some("modified") => Some(Convention::Modified),
            Some(other) => {
                p.report(
                    Place::top("convention"),
                    Problem::UnknownConvention {
                        found: other.to_string(),
                    },
                    &raw.span,
                );
                None
            }
            None => None,
        },
        None => {
            p.report(
                Place::top("convention"),
                Problem::MissingKey {
                    key: "convention",
                    accepted: "accepted: \"standard\" (distal) or \"modified\" (proximal, Craig)",
                },
                &root_span,
            );
            None
        }
    };
    let gravity = match get(TopKey::Gravity) {
        Some(raw) => p
            .numbers::<3>(Place::top("gravity"), raw)
            .map(Vector3::from),
        None => {
            p.report(
                Place::top("gravity"),
                Problem::MissingKey {
                    key: "gravity",
                    accepted: "give the gravitational acceleration in the world frame (the frame `base` is given in; m/s²), e.g. gravity = [0.0, 0.0, -9.81]",
                },
                &root_span,
            );
            None
        }
    };
    let base = get(TopKey::Base)
        .map(|raw| p.placement("base", raw, &units))
        .unwrap_or_default();
    let tool = get(TopKey::Tool)
        .map(|raw| p.placement("tool", raw, &units))
        .unwrap_or_default();
    let mut links = Vec::new();
    let mut links_ok = true;
    match get(TopKey::Link) {
        Some(Raw {
            value: RawValue::Array(items),
            ..
        }) => {
            for (index, item) in items.iter().enumerate() {
                match p.link(index, item, &units) {
                    Some(link) => links.push(link),
                    None => links_ok = false,
                }
            }
        }
        Some(raw) => {
            p.report(
                Place::top("link"),
                Problem::WrongType {
                    expected: "an array of link tables (`[[link]]`)",
                    found: raw.value.type_name(),
                },
                &raw.span,
            );
            links_ok = false;
        }
        None => {}
    }
    let (Some(name), Some(convention), Some(gravity), true) = (name, convention, gravity, links_ok)
    else {
        return Err(p.diagnostics);
    };
    if !p.diagnostics.is_empty() {
        return Err(p.diagnostics);
    }
    let spec = RobotSpec {
        name,
        convention,
        gravity,
        links,
        base,
        tool,
    };
    let mut problems: Vec<(Place, Problem)> = Vec::new();
    if get(TopKey::Units).is_none() {
        problems.extend(millimetres_without_units(&spec));
    }
    match spec.validated() {
        Ok(valid) if problems.is_empty() => return Ok(valid),
        Ok(_) => {}
        Err(found) => {
            // A key taken for millimetres is explained once, by that: its length also fails
            // the checks meant for metres.
            let explained: Vec<Place> = problems.iter().map(|(place, _)| place.clone()).collect();
            problems.extend(
                found
                    .into_iter()
                    .filter(|d| !explained.contains(&d.place))
                    .map(|d| (d.place, d.problem)),
            );
        }
    }
    for (mut place, problem) in problems {
        // A joint-side value converted from `[link.motor]` is reported at the table.
        if place.link.is_some_and(|i| p.motor_links.contains(&i))
            && ["armature", "viscous", "coulomb"].contains(&place.key.as_str())
        {
            place.key = "motor".into();
        }
        let span = p
            .span_of(&place)
            .or_else(|| p.span_of(&Place::top("link")))
            .unwrap_or_else(|| root_span.clone());
        p.report(place, problem, &span);
    }
    Err(p.diagnostics)
}

/// Scale factors to SI of a joint's motor values, which depend on the joint's kind: torques
/// (N·m) for a revolute joint, forces (N) for a prismatic one.
struct MotorUnits {
    /// Of `armature`: kg·m² or kg.
    armature: f64,
    /// Of `viscous`: N·m·s/rad (kg·m²/s) or N·s/m (kg/s).
    viscous: f64,
    /// Of `coulomb`: N·m or N.
    torque: f64,
}

impl MotorUnits {
    fn new(joint: JointKind, units: &Units) -> Self {
        let (m, l) = (units.mass, units.length);
        match joint {
            JointKind::Revolute => MotorUnits {
                armature: m * l * l,
                viscous: m * l * l,
                torque: m * l * l,
            },
            JointKind::Prismatic => MotorUnits {
                armature: m,
                viscous: m,
                torque: m * l,
            },
        }
    }
}

/// The longest length a description without `[units]` may have (m): no arm's link is longer
/// (the largest reach about 20 m), while a file in millimetres has many such numbers.
const LONGEST_WITHOUT_UNITS: f64 = 20.0;

/// The first length beyond [`LONGEST_WITHOUT_UNITS`] of a description that gave no `[units]`:
/// millimetres read as metres (`a = 300`, a 300 m arm). With `[units] length = "m"` the same
/// number is taken as meant.
fn millimetres_without_units(spec: &RobotSpec) -> Option<(Place, Problem)> {
    let placed = [("base", &spec.base), ("tool", &spec.tool)]
        .into_iter()
        .find_map(|(table, placement)| {
            placement
                .xyz
                .iter()
                .find(|v| v.abs() > LONGEST_WITHOUT_UNITS && v.is_finite())
                .map(|&metres| {
                    (
                        Place::table(table, "xyz"),
                        Problem::LooksLikeMillimetres {
                            metres,
                            limit: LONGEST_WITHOUT_UNITS,
                        },
                    )
                })
        });
    let linked = spec.links.iter().enumerate().find_map(|(index, link)| {
        let mut lengths = alloc::vec![("a", link.a), ("d", link.d)];
        lengths.extend(link.com.iter().map(|&c| ("com", c)));
        lengths
            .into_iter()
            .find(|(_, v)| v.abs() > LONGEST_WITHOUT_UNITS && v.is_finite())
            .map(|(key, metres)| {
                (
                    Place::link(index, key),
                    Problem::LooksLikeMillimetres {
                        metres,
                        limit: LONGEST_WITHOUT_UNITS,
                    },
                )
            })
    });
    linked.or(placed)
}
