//! Generated code in a `#![no_std]` crate, in f32 as a microcontroller would run it.
#![no_std]

use dh_derive::DhRobot;
use dh_model::Robot;
use dh_model::nalgebra::SVector;

/// The Puma 560, from the bundled description: a copy in this crate, since a spec must lie
/// inside its crate (dh-generated's test `no_std_build` checks that it is the same file).
#[derive(DhRobot)]
#[dh(spec = "robots/puma560.toml")]
pub struct Puma560;

/// The joint torques of a motion, in f32.
pub fn torques(q: [f32; 6], qd: [f32; 6], qdd: [f32; 6]) -> [f32; 6] {
    let v = |a: [f32; 6]| SVector::<f32, 6>::from(a);
    Puma560.inverse_dynamics(&v(q), &v(qd), &v(qdd)).into()
}

/// The joint accelerations a torque gives, `None` where the mass matrix is singular.
pub fn accelerations(q: [f32; 6], qd: [f32; 6], tau: [f32; 6]) -> Option<[f32; 6]> {
    let v = |a: [f32; 6]| SVector::<f32, 6>::from(a);
    Puma560.forward_dynamics(&v(q), &v(qd), &v(tau)).map(Into::into)
}
