//! A downstream crate as a user writes one: `MyArm`, derived from `my_arm.toml`, and checked
//! in `tests/my_arm.rs` by dh-check against the numeric model and the physics.

#![warn(missing_docs)]

use dh_derive::DhRobot;

/// The arm of `my_arm.toml`: three joints, the last prismatic, a motor on the first.
#[derive(Debug, Clone, Copy, Default, DhRobot)]
#[dh(spec = "my_arm.toml")]
pub struct MyArm;
