//! The regressor `Y(q, q̇, q̈)`: the torques are linear in the dynamic parameters
//! (`dh_model::parameters`), so column `k` is Newton–Euler on the chain whose only nonzero
//! parameter is `k`, set to one. The passes share their kinematics (the graph holds each node
//! once); each column's own nodes are the wrench of one link carried down to the base, and the
//! zeros of every other link fold away as the graph is built.

use dh_model::parameters::PER_JOINT;

use super::Model;
use super::base_parameters::BaseParameters;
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

    /// The base parameters, from the regressor stacked over random states; `None` without
    /// the `base-parameters` feature.
    pub fn base_parameters(&mut self) -> Option<BaseParameters> {
        #[cfg(feature = "base-parameters")]
        if self.base_parameters.is_none() {
            let y = self.regressor();
            let kinds: Vec<_> = self.chain.joints.iter().map(|j| j.kind).collect();
            self.base_parameters = Some(BaseParameters::new(&kinds, &self.graph, &y));
        }
        self.base_parameters.clone()
    }

    /// `Y_b`: the regressor's columns of the base parameters, `n × B` row-major (none
    /// without base parameters).
    pub fn base_regressor(&mut self) -> Vec<Id> {
        let y = self.regressor();
        let Some(base) = self.base_parameters() else {
            return Vec::new();
        };
        let width = PER_JOINT * self.dof;
        (0..self.dof)
            .flat_map(|i| base.columns.iter().map(move |&c| (i, c)))
            .map(|(i, c)| y[i * width + c])
            .collect()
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
            // The joint's own columns: Ia q̈, Fv q̇, Fc sign(q̇), Fo sign(q̇)².
            let g = &mut self.graph;
            let s = g.sign(qd[j]);
            let row = j * width + PER_JOINT * j;
            y[row + 10] = qdd[j];
            y[row + 11] = qd[j];
            y[row + 12] = s;
            y[row + 13] = g.mul(s, s);
        }
        y
    }
}
