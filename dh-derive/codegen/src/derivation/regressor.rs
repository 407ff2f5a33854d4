//! The regressor `Y(q, q̇, q̈)`: the torques are linear in the dynamic parameters
//! (`dh_model::parameters`), so column `k` is Newton–Euler on the chain whose only nonzero
//! parameter is `k`, set to one. The passes share their kinematics (the graph holds each node
//! once); each column's own nodes are the wrench of one link carried down to the base, and the
//! zeros of every other link fold away as the graph is built.

use dh_model::parameters::PER_JOINT;

use super::Model;
use super::chain::Chain;
use super::newton_euler::newton_euler;
use super::parameters::with_link_parameters;
use crate::graph::Id;

impl Model {
    /// `Y`, `n × 14 n` row-major.
    pub fn regressor(&mut self) -> Vec<Id> {
        if self.regressor.is_none() {
            let y = self.derive_regressor();
            self.regressor = Some(y);
        }
        self.regressor.clone().expect("derived above")
    }

    /// Joint `j`'s own regressor columns after its ten inertial ones, the factors of its `Ia`,
    /// `Fv`, `Fc`, `Fo` in its torque: `q̈_j`, `q̇_j`, `sign(q̇_j)`, `sign(q̇_j)²`.
    pub(super) fn motor_columns(&mut self, j: usize) -> [Id; 4] {
        let (qd, qdd) = (self.inputs.qd[j], self.inputs.qdd[j]);
        let s = self.graph.sign(qd);
        [qdd, qd, s, self.graph.mul(s, s)]
    }

    fn derive_regressor(&mut self) -> Vec<Id> {
        let n = self.dof;
        let width = PER_JOINT * n;
        let zero = self.graph.constant(0.0);
        let mut y = vec![zero; n * width];
        let (qd, qdd) = (self.inputs.qd.clone(), self.inputs.qdd.clone());
        let empty: Vec<_> = self
            .chain
            .joints
            .iter()
            .map(|j| with_link_parameters(j, &[0.0; 10]))
            .collect();
        for j in 0..n {
            for k in 0..10 {
                let mut unit = [0.0; 10];
                unit[k] = 1.0;
                let mut joints = empty.clone();
                joints[j] = with_link_parameters(&self.chain.joints[j], &unit);
                let chain = Chain {
                    joints,
                    ..self.chain.clone()
                };
                let column = newton_euler(&mut self.graph, &chain, &qd, &qdd, self.gravity);
                for (i, &tau) in column.iter().enumerate() {
                    y[i * width + PER_JOINT * j + k] = tau;
                }
            }
            let row = j * width + PER_JOINT * j;
            y[row + 10..row + PER_JOINT].copy_from_slice(&self.motor_columns(j));
        }
        y
    }
}
