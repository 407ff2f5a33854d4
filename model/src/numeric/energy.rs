//! Kinetic and potential energy, from the link velocities given by the link Jacobians.

use nalgebra::DMatrix;

use super::jacobian::{frames_and_axes, point_jacobian};
use super::kinematics::{origin, rotation};
use crate::spec::RobotSpec;

/// Each link's centre-of-mass Jacobian (6 × n, rows `[v; w]`) and its inertia tensor in world
/// axes, at `q`.
pub fn link_jacobians(spec: &RobotSpec, q: &[f64]) -> Vec<(DMatrix<f64>, nalgebra::Matrix3<f64>)> {
    let (frames, axes) = frames_and_axes(spec, q);
    spec.links
        .iter()
        .enumerate()
        .map(|(i, link)| {
            let rot = rotation(&frames[i]);
            let com = origin(&frames[i]) + rot * link.com;
            (
                point_jacobian(spec, &axes, i, &com),
                rot * link.inertia * rot.transpose(),
            )
        })
        .collect()
}

/// `T = sum_i (m_i |v_ci|^2 + w_i . I_i w_i + armature_i qd_i^2) / 2`: the links' and the
/// rotors' energy (a rotor behind its gearbox turns at `G qd_i`, so `Jm (G qd_i)² / 2`).
pub fn kinetic_energy(spec: &RobotSpec, q: &[f64], qd: &[f64]) -> f64 {
    let rotors: f64 = spec
        .links
        .iter()
        .zip(qd)
        .map(|(link, v)| 0.5 * link.armature * v * v)
        .sum();
    let qd = nalgebra::DVector::from_column_slice(qd);
    rotors
        + link_jacobians(spec, q)
            .iter()
            .zip(&spec.links)
            .map(|((j, inertia), link)| {
                let twist = j * &qd;
                let v = twist.fixed_rows::<3>(0);
                let w = twist.fixed_rows::<3>(3).into_owned();
                0.5 * (link.mass * v.norm_squared() + w.dot(&(inertia * w)))
            })
            .sum::<f64>()
}

/// `U = -sum_i m_i g . c_i`, zero with every centre of mass at the world origin.
pub fn potential_energy(spec: &RobotSpec, q: &[f64]) -> f64 {
    let (frames, _) = frames_and_axes(spec, q);
    spec.links
        .iter()
        .zip(&frames)
        .map(|(link, frame)| {
            let com = origin(frame) + rotation(frame) * link.com;
            -link.mass * spec.gravity.dot(&com)
        })
        .sum()
}

/// `M = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i`, plus the armatures on the diagonal: the
/// Hessian of `T` in `qd`, built from the link Jacobians (a route independent of
/// Newton–Euler).
pub fn mass_matrix_from_jacobians(spec: &RobotSpec, q: &[f64]) -> DMatrix<f64> {
    let n = spec.dof();
    let mut m = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        n,
        spec.links.iter().map(|l| l.armature),
    ));
    for ((j, inertia), link) in link_jacobians(spec, q).iter().zip(&spec.links) {
        let jv = j.rows(0, 3);
        let jw = j.rows(3, 3);
        m += link.mass * jv.transpose() * jv + jw.transpose() * inertia * jw;
    }
    m
}
