//! The robots bundled with dhrobot, each a `#[derive(DhRobot)]` type implementing
//! [`dh_model::Robot`]. Their descriptions are in `robots/`; `expanded/` holds the formatted
//! code the derive emits for each, for review.

#![warn(missing_docs)]

use dh_derive::DhRobot;

/// Every bundled robot: the stem of its file in `robots/` and the name of its type here. The
/// expansion snapshots and the review pages both iterate this one list.
pub const BUNDLED: &[(&str, &str)] = &[
    ("paper-2r", "Paper2R"),
    ("paper-2r-point-mass", "Paper2RPointMass"),
    ("twolink", "TwoLink"),
    ("planar-3r", "Planar3R"),
    ("puma560", "Puma560"),
    ("puma560-motors", "Puma560Motors"),
    ("stanford", "Stanford"),
    ("panda", "Panda"),
];

/// The 2R arm of Biswal, Samnam and Mohanty (2020): Table 1 (the V-REP model) exactly as
/// printed, in mm, g and g·mm², declared with attributes. Gravity along -y (the paper does not
/// say; the arm is taken to move in a vertical plane, y up).
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(name = "paper-2r", convention = "standard", gravity = [0.0, -9.81, 0.0])]
#[dh(units(length = "mm", mass = "g"))]
#[dh(link(a = 200.0, mass = 21.0, com = [19.34, -47.81, 5.0],
          inertia = [50741.90, 84572.0, 133860.0, 0.0, 0.0, 0.0]))]
#[dh(link(a = 180.0, mass = 40.0, com = [8.33, -47.81, 5.0],
          inertia = [42309.72, 52034.95, 93132.93, 0.0, 0.0, 0.0]))]
pub struct Paper2R;

/// The model behind the paper's eq. (13)–(14): r1 = 8 in, r2 = 6.9 in (Table 3), the masses
/// of Table 1 at the link ends, no link inertia, gravity along +x (the direction in which the
/// printed gravity terms hold).
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(spec = "robots/paper-2r-point-mass.toml")]
pub struct Paper2RPointMass;

/// The Robotics Toolbox's planar two-link arm (unit links, point masses at their midpoints).
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(spec = "robots/twolink.toml")]
pub struct TwoLink;

/// A planar 3R arm: TwoLink's unit links and midpoint masses, three of them, gravity along -y.
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(spec = "robots/planar-3r.toml")]
pub struct Planar3R;

/// The Unimation Puma 560, standard DH.
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(spec = "robots/puma560.toml")]
pub struct Puma560;

/// The Unimation Puma 560 as the Robotics Toolbox ships it: [`Puma560`]'s rigid bodies with each
/// joint's motor, gearbox and friction.
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(spec = "robots/puma560-motors.toml")]
pub struct Puma560Motors;

/// The Stanford arm: a prismatic third joint.
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(spec = "robots/stanford.toml")]
pub struct Stanford;

/// The Franka Emika Panda, modified DH.
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(spec = "robots/panda.toml")]
pub struct Panda;

/// The README's and the guide's Rust examples, compiled and run as doctests.
#[cfg(doctest)]
mod documentation {
    #[doc = include_str!("../../README.md")]
    struct Readme;
    #[doc = include_str!("../../docs/guide.md")]
    struct Guide;
}
