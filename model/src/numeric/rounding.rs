//! How large the terms are that the numeric `M`'s diagonal is computed from: its rounding is
//! a few units of that size, which is each joint's own, not the whole arm's.

use super::NumericModel;
use super::jacobian::frames_and_axes;
use super::kinematics::{origin, rotation};
use crate::JointKind;

impl NumericModel {
    /// For each joint `j`, a bound on the terms its `M_jj` is computed from: its armature, and
    /// over the links it carries (`k ≥ j`) each one's mass times the square of the farthest
    /// of their centres of mass and frame origins from the frame origin `j`'s axis passes
    /// through, plus its inertia's trace (for a prismatic joint, the masses alone).
    /// Newton–Euler moves those links' forces between those frames, so the numeric `M_jj` is
    /// exact to a few units of rounding of this size. The generated `M_jj`, derived symbolically, is exactly zero where the joint
    /// moves nothing; this one is rounding of this size there, however light the links are
    /// beside the rest of the arm.
    pub(crate) fn mass_matrix_term_sizes(&self, q: &[f64]) -> Vec<f64> {
        let spec = &self.spec;
        let (frames, axes) = frames_and_axes(spec, q);
        let coms: Vec<_> = spec
            .links
            .iter()
            .zip(&frames)
            .map(|(link, frame)| origin(frame) + rotation(frame) * link.com)
            .collect();
        (0..spec.dof())
            .map(|j| {
                let carried = j..spec.dof();
                let armature = spec.links[j].armature.abs();
                if spec.links[j].joint == JointKind::Prismatic {
                    return armature + carried.map(|k| spec.links[k].mass).sum::<f64>();
                }
                let reach = carried
                    .clone()
                    .flat_map(|k| [coms[k], origin(&frames[k])])
                    .map(|p| (p - axes[j].point).norm())
                    .fold(0.0, f64::max);
                armature
                    + carried
                        .map(|k| {
                            let link = &spec.links[k];
                            link.mass * reach * reach + link.inertia.trace().abs()
                        })
                        .sum::<f64>()
            })
            .collect()
    }
}
