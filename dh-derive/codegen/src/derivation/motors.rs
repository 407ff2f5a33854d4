//! The motors and friction of the description: each armature on `M`'s diagonal and in the
//! kinetic energy, and the rotors' and friction's torques added to the links'.

use super::Model;
use crate::graph::Id;

/// One joint's motor and friction values, joint side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Motor {
    /// Reflected rotor inertia.
    pub(super) armature: f64,
    /// Viscous friction.
    pub(super) viscous: f64,
    /// Coulomb friction for `q̇ > 0` and for `q̇ < 0`.
    pub(super) coulomb: [f64; 2],
}

impl Model {
    /// `F(q̇)`: per joint `viscous q̇ + c s + o s²` with `s = sign(q̇)`, `c` the Coulomb
    /// friction's symmetric part `(c₊ - c₋) / 2` and `o` its offset `(c₊ + c₋) / 2`, so that
    /// it is `c₊` for `q̇ > 0`, `c₋` for `q̇ < 0` and nothing at rest.
    pub fn friction_torques(&mut self) -> Vec<Id> {
        (0..self.dof).map(|i| self.friction(i)).collect()
    }

    /// Joint `i`'s friction torque.
    pub(super) fn friction(&mut self, i: usize) -> Id {
        let g = &mut self.graph;
        let Motor {
            viscous,
            coulomb: [positive, negative],
            ..
        } = self.motors[i];
        let qd = self.inputs.qd[i];
        let mut terms = vec![g.scale(viscous, qd)];
        if positive != 0.0 || negative != 0.0 {
            let s = g.sign(qd);
            terms.push(g.scale(0.5 * (positive - negative), s));
            let s2 = g.mul(s, s);
            terms.push(g.scale(0.5 * (positive + negative), s2));
        }
        g.sum(&terms)
    }

    /// `τ` of the links plus the rotors' `armature q̈` (where `qdd` is given) and the
    /// friction: the torques the joints' motors must give.
    pub(super) fn with_motors(&mut self, links: Vec<Id>, qdd: Option<&[Id]>) -> Vec<Id> {
        links
            .into_iter()
            .enumerate()
            .map(|(i, tau)| {
                let friction = self.friction(i);
                let rotor = match qdd {
                    Some(qdd) => self.graph.scale(self.motors[i].armature, qdd[i]),
                    None => self.graph.constant(0.0),
                };
                self.graph.sum(&[tau, rotor, friction])
            })
            .collect()
    }

    /// `M` of the links with the armatures added to its diagonal.
    pub(super) fn with_armatures(&mut self, mut m: Vec<Id>) -> Vec<Id> {
        let n = self.dof;
        for i in 0..n {
            let armature = self.motors[i].armature;
            if armature != 0.0 {
                let k = self.graph.constant(armature);
                m[i * n + i] = self.graph.add(m[i * n + i], k);
            }
        }
        m
    }

    /// The rotors' kinetic energy, `Σ armature q̇² / 2`, added to the links' `T`.
    pub(super) fn with_rotor_energy(&mut self, links: Id) -> Id {
        let mut terms = vec![links];
        for i in (0..self.dof).filter(|&i| self.motors[i].armature != 0.0) {
            let qd = self.inputs.qd[i];
            let sq = self.graph.mul(qd, qd);
            terms.push(self.graph.scale(0.5 * self.motors[i].armature, sq));
        }
        self.graph.sum(&terms)
    }
}
