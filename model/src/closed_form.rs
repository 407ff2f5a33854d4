//! Closed-form inverse kinematics: the traits the derive implements for arms whose structure
//! allows it, and the branches they return.
//!
//! The derive recognises three structures from the description's joint axes (at `q = 0`, in
//! the world frame) and emits straight-line code for each, every branch at once:
//!
//! | structure | which arms | target | branches |
//! | --- | --- | --- | --- |
//! | planar two-link | two revolute joints, parallel axes (the paper's 2R) | a position | 2 |
//! | spherical wrist | six revolute joints, axes 2 and 3 parallel, axes 4, 5, 6 through one point (Puma 560, most industrial arms) | a pose | 8 |
//! | three parallel | six revolute joints, axes 2, 3 and 4 parallel, axes 5 and 6 meeting (the UR family) | a pose | 8 |
//!
//! Any other arm has no closed form here; `dh_model::ik::solve` (a numeric solver) serves
//! every arm. The joint values a branch gives are angles in `(-π, π]`; joint limits are not
//! applied ([`IkBranches::within_limits`] does that). A pose at a singularity, where a
//! structure's solutions are not isolated (the wrist centre on the first axis, joint 5 at
//! zero), and a pose within rounding of the workspace's boundary, give no branch there: use
//! the numeric solver at such poses.

use nalgebra::{Matrix4, RealField, SVector, Vector3};

use crate::robot::Robot;
use crate::spec::{JointKind, RobotSpec};

/// The most branches a closed form returns (8: shoulder, elbow and wrist each two ways).
pub const MAX_BRANCHES: usize = 8;

/// A planar two-link arm gives no branch for a target farther than this from its plane
/// (metres): such a position is not reachable.
pub const PLANE_TOLERANCE: f64 = 1e-9;

/// The joint vectors that reach one target, in the order of the structure's branches (see each
/// trait); the branches without a solution left out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkBranches<T: RealField + Copy, const N: usize> {
    solutions: [SVector<T, N>; MAX_BRANCHES],
    branches: [u8; MAX_BRANCHES],
    len: usize,
}

impl<T: RealField + Copy, const N: usize> IkBranches<T, N> {
    /// The branches whose every joint value is finite and whose margin is not negative (a
    /// square root of a negative number, a target off the plane of a planar arm), from the
    /// `K` candidates the generated code computes. Not for use outside generated code.
    #[doc(hidden)]
    #[inline(always)]
    pub fn from_candidates<const K: usize>(candidates: [[T; N]; K], margins: [T; K]) -> Self {
        const { assert!(K <= MAX_BRANCHES, "at most MAX_BRANCHES candidates") };
        let mut out = IkBranches {
            solutions: [SVector::zeros(); MAX_BRANCHES],
            branches: [0; MAX_BRANCHES],
            len: 0,
        };
        for (k, (q, margin)) in candidates.iter().zip(margins).enumerate() {
            // `v − v` is zero where `v` is finite and NaN where it is not, so the sum is finite
            // exactly where every value is (and never overflows): one test a candidate where
            // `all(is_finite)` tested and branched on each value (with the inlining, the Puma's
            // eight-branch call went from about 205 to 175 ns).
            #[allow(clippy::eq_op)]
            let finite = q
                .iter()
                .fold(T::zero(), |sum, &v| sum + (v - v))
                .is_finite();
            if margin >= T::zero() && finite {
                out.solutions[out.len] = SVector::from_column_slice(q);
                out.branches[out.len] = k as u8;
                out.len += 1;
            }
        }
        out
    }

    /// How many branches reach the target.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no branch reaches the target (it is out of reach, or singular).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The joint vectors.
    pub fn as_slice(&self) -> &[SVector<T, N>] {
        &self.solutions[..self.len]
    }

    /// Each joint vector with the number of its branch (`0..BRANCHES`, as each trait lists
    /// them), so that a controller can stay on one branch along a path.
    pub fn iter(&self) -> impl Iterator<Item = (usize, &SVector<T, N>)> {
        self.branches[..self.len]
            .iter()
            .map(|&b| usize::from(b))
            .zip(&self.solutions[..self.len])
    }

    /// The joint vector of branch `branch`, if it reaches the target.
    pub fn branch(&self, branch: usize) -> Option<&SVector<T, N>> {
        self.iter().find(|(b, _)| *b == branch).map(|(_, q)| q)
    }

    /// The branches whose every revolute joint, shifted by a whole turn where that brings it
    /// within the joint's limits, is within them (and every prismatic joint within its
    /// limits), with the shifted values; joints without limits are not restricted.
    pub fn within_limits(&self, spec: &RobotSpec) -> Self {
        let mut out = *self;
        out.len = 0;
        let turn = T::two_pi();
        for k in 0..self.len {
            let mut q = self.solutions[k];
            let fits = spec.links.iter().enumerate().all(|(i, link)| {
                let Some((lo, hi)) = link.limits else {
                    return true;
                };
                let (lo, hi) = (
                    nalgebra::convert::<f64, T>(lo),
                    nalgebra::convert::<f64, T>(hi),
                );
                if link.joint == JointKind::Revolute {
                    for shift in [T::zero(), turn, -turn] {
                        let v = q[i] + shift;
                        if v >= lo && v <= hi {
                            q[i] = v;
                            return true;
                        }
                    }
                    false
                } else {
                    q[i] >= lo && q[i] <= hi
                }
            });
            if fits {
                out.solutions[out.len] = q;
                out.branches[out.len] = self.branches[k];
                out.len += 1;
            }
        }
        out
    }
}

/// One branch from the joints and margin the generated code computes: `None` unless every
/// joint is finite and the margin not negative. Not for use outside generated code.
#[doc(hidden)]
pub fn one_branch<T: RealField + Copy, const N: usize>(
    q: [T; N],
    margin: T,
) -> Option<SVector<T, N>> {
    (margin >= T::zero() && q.iter().all(|v| v.is_finite())).then(|| SVector::from(q))
}

/// A six-joint arm with a closed-form inverse kinematics of the pose (a spherical wrist, or
/// three parallel axes): every joint vector whose forward kinematics is the target, at most
/// [`MAX_BRANCHES`].
///
/// Branch `k` takes the first solution of the shoulder (joint 1) if bit 2 of `k` is clear,
/// the second if set; bit 1 chooses the same way for the elbow (joint 3; for three parallel
/// axes, joint 5), bit 0 for the wrist (joints 4 to 6; for three parallel axes, joint 3).
pub trait ClosedFormIk<const N: usize>: Robot<N> {
    /// The structure recognised, in words.
    const STRUCTURE: &'static str;

    /// Every branch that reaches `pose`, the tool's pose in the world frame (a rigid transform:
    /// the rotation orthonormal).
    fn closed_form_ik<T: RealField + Copy>(&self, pose: &Matrix4<T>) -> IkBranches<T, N>;

    /// Branch `branch` alone (numbered as above), computing only what it needs: `None` if it
    /// does not reach `pose`, or if `branch` is 8 or more.
    fn closed_form_ik_branch<T: RealField + Copy>(
        &self,
        pose: &Matrix4<T>,
        branch: usize,
    ) -> Option<SVector<T, N>>;
}

/// A planar two-link arm's closed-form inverse kinematics: both elbow branches that put the
/// tool point at a position.
///
/// Branch 0 and branch 1 are the two elbow solutions, mirror images about the line from the
/// first axis to the target: for the paper's arm (both axes along +z), branch 0 is the one
/// with the second joint's angle from the stretched-out arm positive.
pub trait ClosedFormPositionIk<const N: usize>: Robot<N> {
    /// The structure recognised, in words.
    const STRUCTURE: &'static str;

    /// Every branch that puts the tool point at `position` (world frame). A position more
    /// than [`PLANE_TOLERANCE`] off the arm's plane gives none.
    fn closed_form_position_ik<T: RealField + Copy>(
        &self,
        position: &Vector3<T>,
    ) -> IkBranches<T, N>;

    /// Branch `branch` alone (0 or 1): `None` if it does not reach `position`, or if `branch`
    /// is 2 or more.
    fn closed_form_position_ik_branch<T: RealField + Copy>(
        &self,
        position: &Vector3<T>,
        branch: usize,
    ) -> Option<SVector<T, N>>;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A candidate is kept exactly where its margin is not negative and every value is finite:
    /// an infinity or a NaN anywhere drops it; values whose sum would overflow do not.
    #[test]
    fn candidates_with_an_infinity_a_nan_or_a_negative_margin_are_dropped() {
        let (inf, nan) = (f64::INFINITY, f64::NAN);
        let candidates = [
            [0.1, -0.2, 0.3],
            [0.1, inf, 0.3],
            [nan, 0.0, 0.0],
            [f64::MAX, f64::MAX, -0.0],
            [0.0, 0.0, -inf],
            [0.5, 0.5, 0.5],
            [1.0, 2.0, 3.0],
        ];
        let margins = [0.0, 1.0, 1.0, 2.0, 1.0, -1e-300, 1.0];
        let got = IkBranches::from_candidates(candidates, margins);
        let kept: Vec<usize> = got.iter().map(|(k, _)| k).collect();
        assert_eq!(kept, [0, 3, 6]);
        assert_eq!(got.as_slice()[1], SVector::from([f64::MAX, f64::MAX, -0.0]));
    }

    /// What a dropped candidate held leaves no trace: two results with the same branches are
    /// equal (a NaN left behind would make a result unequal even to itself), and a result
    /// with every candidate kept lists them all, in order.
    #[test]
    fn the_branches_kept_are_the_whole_result() {
        let (x, y) = ([0.1, 0.2], [0.3, 0.4]);
        let with_nan = IkBranches::from_candidates([x, y, [f64::NAN, 0.0]], [1.0; 3]);
        let with_inf = IkBranches::from_candidates([x, y, [0.0, f64::INFINITY]], [1.0; 3]);
        let negative = IkBranches::from_candidates([x, y, [0.5, 0.5]], [1.0, 1.0, -1.0]);
        assert_eq!(with_nan, with_nan);
        assert_eq!(with_nan, with_inf);
        assert_eq!(with_nan, negative);
        let dropped_first = IkBranches::from_candidates([[f64::NAN, 0.0], x, y], [1.0; 3]);
        assert_eq!(dropped_first, dropped_first);
        assert_eq!(
            dropped_first.as_slice(),
            [SVector::from(x), SVector::from(y)]
        );
        let all = IkBranches::from_candidates([x, y, [0.5, 0.5]], [1.0; 3]);
        let kept: Vec<(usize, [f64; 2])> = all.iter().map(|(k, q)| (k, [q[0], q[1]])).collect();
        assert_eq!(kept, [(0, x), (1, y), (2, [0.5, 0.5])]);
    }
}
