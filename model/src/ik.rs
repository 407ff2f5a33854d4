//! Numeric inverse kinematics over any [`Robot`]: Levenberg–Marquardt (damped least squares
//! with adaptive damping) on the generated pose and Jacobian, inside the joint limits, with
//! random restarts.
//!
//! The error is the tool point's position error and, for a full pose, the rotation vector
//! `log(R_target Rᵀ)`, both in the world frame, which is what [`Robot::jacobian`]'s rows
//! `[v; w]` are the derivative of. Each step solves `(JᵀJ + λ I) Δq = Jᵀ e`, is clipped into
//! the limits, and is kept only if it lowers `|e|`; `λ` shrinks tenfold after a kept step and
//! grows tenfold after a refused one.
//!
//! ```
//! use dh_model::ik::{IkOptions, IkTarget, solve};
//! use dh_model::nalgebra::SVector;
//! use dh_model::{Robot, RobotSpec};
//! # use dh_model::nalgebra::{Matrix4, RealField, SMatrix};
//! # // A two-link planar arm written by hand, to keep the example self-contained.
//! # struct Arm;
//! # impl Arm {
//! #     fn fk<T: RealField + Copy>(q: &SVector<T, 2>) -> (Matrix4<T>, SMatrix<T, 6, 2>) {
//! #         let (c1, s1) = (q[0].cos(), q[0].sin());
//! #         let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
//! #         let (o, z) = (T::one(), T::zero());
//! #         let x = c1 + c12;
//! #         let y = s1 + s12;
//! #         let t = Matrix4::new(c12, -s12, z, x, s12, c12, z, y, z, z, o, z, z, z, z, o);
//! #         let mut j = SMatrix::<T, 6, 2>::zeros();
//! #         j[(0, 0)] = -y; j[(1, 0)] = x; j[(5, 0)] = o;
//! #         j[(0, 1)] = -s12; j[(1, 1)] = c12; j[(5, 1)] = o;
//! #         (t, j)
//! #     }
//! # }
//! # impl dh_model::ik::Kinematics<2> for Arm {
//! #     fn spec(&self) -> RobotSpec {
//! #         RobotSpec::from_toml_str("name = \"arm\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n[[link]]\na = 1.0\nmass = 1.0\n[[link]]\na = 1.0\nmass = 1.0\n").unwrap()
//! #     }
//! #     fn pose_and_jacobian(&self, q: &SVector<f64, 2>) -> (Matrix4<f64>, SMatrix<f64, 6, 2>) { Arm::fk(q) }
//! # }
//! let target = IkTarget::Position([1.2, 0.7, 0.0].into());
//! let solution = solve(&Arm, &target, &SVector::zeros(), &IkOptions::default()).unwrap();
//! let (pose, _) = Arm::fk(&solution.q);
//! assert!((pose[(0, 3)] - 1.2).abs() < 1e-10 && (pose[(1, 3)] - 0.7).abs() < 1e-10);
//! // Beyond the arm's reach of 2 m: an error, not a wrong answer.
//! assert!(solve(&Arm, &IkTarget::Position([2.5, 0.0, 0.0].into()), &SVector::zeros(), &IkOptions::default()).is_err());
//! ```

use nalgebra::{Matrix3, Matrix4, Rotation3, SMatrix, SVector, Vector3};

use crate::robot::Robot;
use crate::spec::{JointKind, RobotSpec};

/// What [`solve`] needs of a robot: its description (for the limits and the reach) and the
/// tool's pose with the Jacobian at `q`. Every [`Robot`] has it, through its generated
/// `forward_kinematics_and_jacobian`.
pub trait Kinematics<const N: usize> {
    /// The validated description.
    fn spec(&self) -> RobotSpec;
    /// The tool's pose in the world frame and the tool point's Jacobian, rows `[v; w]`.
    fn pose_and_jacobian(&self, q: &SVector<f64, N>) -> (Matrix4<f64>, SMatrix<f64, 6, N>);
}

impl<R: Robot<N>, const N: usize> Kinematics<N> for R {
    fn spec(&self) -> RobotSpec {
        Robot::spec(self)
    }
    fn pose_and_jacobian(&self, q: &SVector<f64, N>) -> (Matrix4<f64>, SMatrix<f64, 6, N>) {
        self.forward_kinematics_and_jacobian(q)
    }
}

/// What the tool should reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkTarget {
    /// The tool point's position in the world frame (m), any orientation.
    Position(Vector3<f64>),
    /// The tool's whole pose in the world frame.
    Pose(Matrix4<f64>),
}

/// The solver's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    /// The largest position error accepted (m).
    pub position_tolerance: f64,
    /// The largest orientation error accepted (rad), for [`IkTarget::Pose`].
    pub orientation_tolerance: f64,
    /// Iterations per start.
    pub max_iterations: usize,
    /// Random starts after the given one.
    pub restarts: usize,
    /// The seed of the random starts: the same seed, the same answer.
    pub seed: u64,
}

impl Default for IkOptions {
    /// 1e-10 m and 1e-10 rad, 100 iterations, 50 restarts, seed 1.
    fn default() -> Self {
        IkOptions {
            position_tolerance: 1e-10,
            orientation_tolerance: 1e-10,
            max_iterations: 30,
            restarts: 100,
            seed: 1,
        }
    }
}

/// A solution: the joint values, within the limits, and what it took.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution<const N: usize> {
    /// The joint values.
    pub q: SVector<f64, N>,
    /// The tool point's remaining position error (m).
    pub position_error: f64,
    /// The remaining orientation error (rad), 0 for a position target.
    pub orientation_error: f64,
    /// Iterations, summed over the starts.
    pub iterations: usize,
    /// The start that converged: 0 the given one, `k` the `k`-th random one.
    pub start: usize,
}

/// Why there is no solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The target lies beyond the arm's reach, or every start settled at a nonzero error with
    /// no step left that lowers it: most likely out of the workspace.
    #[error(
        "the target is unreachable: {reason}; the closest found is {} away",
        Distance(*position_error, *orientation_error)
    )]
    Unreachable {
        /// Why it is taken for unreachable.
        reason: String,
        /// The best position error found (m).
        position_error: f64,
        /// The best orientation error found (rad).
        orientation_error: f64,
    },
    /// The best start settled against joint limits: reachable, maybe, but not within them.
    #[error(
        "no solution within the joint limits: the closest found ({} away) has joints {joints:?} (1-based) at their limits",
        Distance(*position_error, *orientation_error)
    )]
    Limits {
        /// The joints at a limit.
        joints: Vec<usize>,
        /// The best position error found (m).
        position_error: f64,
        /// The best orientation error found (rad).
        orientation_error: f64,
    },
    /// Every start used its iterations while still improving.
    #[error(
        "no convergence in {iterations} iterations over {starts} starts; the closest found is {} away (raise max_iterations or restarts)",
        Distance(*position_error, *orientation_error)
    )]
    NoConvergence {
        /// Iterations, summed.
        iterations: usize,
        /// Starts tried.
        starts: usize,
        /// The best position error found (m).
        position_error: f64,
        /// The best orientation error found (rad).
        orientation_error: f64,
    },
    /// The target has a non-finite number or a rotation that is not one.
    #[error("the target is not a pose: {0}")]
    InvalidTarget(String),
}

/// An error's distance from the target as a message says it: three significant digits, and
/// no orientation part where there is none (a position target, or the orientation reached).
struct Distance(f64, f64);

impl core::fmt::Display for Distance {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        fn short(x: f64) -> String {
            if x == 0.0 {
                "0".into()
            } else if (1e-3..1e4).contains(&x.abs()) {
                let decimals = (2 - x.abs().log10().floor() as i32).max(0) as usize;
                format!("{x:.decimals$}")
            } else {
                format!("{x:.2e}")
            }
        }
        write!(f, "{} m", short(self.0))?;
        if self.1 != 0.0 {
            write!(f, " and {} rad", short(self.1))?;
        }
        Ok(())
    }
}

/// How one start ended.
#[derive(Debug, Clone, Copy, PartialEq)]
enum End {
    Converged,
    /// No step lowered the error however damped.
    Stalled,
    Exhausted,
}

/// The joint range the solver keeps to: the limits, or a whole turn either way for a revolute
/// joint without them, the arm's reach either way for a prismatic one.
fn ranges(spec: &RobotSpec) -> Vec<(f64, f64, bool)> {
    let reach = spec.reach().max(1.0);
    spec.links
        .iter()
        .map(|l| match (l.limits, l.joint) {
            (Some((lo, hi)), _) => (lo, hi, true),
            (None, JointKind::Revolute) => (-core::f64::consts::PI, core::f64::consts::PI, false),
            (None, JointKind::Prismatic) => (-reach, reach, false),
        })
        .collect()
}

/// The error `[p_target - p; log(R_target Rᵀ)]` (orientation rows zero for a position target).
fn error(target: &IkTarget, pose: &Matrix4<f64>) -> SVector<f64, 6> {
    let p: Vector3<f64> = pose.fixed_view::<3, 1>(0, 3).into_owned();
    let mut e = SVector::<f64, 6>::zeros();
    match target {
        IkTarget::Position(t) => e.fixed_rows_mut::<3>(0).copy_from(&(t - p)),
        IkTarget::Pose(t) => {
            let pt: Vector3<f64> = t.fixed_view::<3, 1>(0, 3).into_owned();
            e.fixed_rows_mut::<3>(0).copy_from(&(pt - p));
            let r: Matrix3<f64> = pose.fixed_view::<3, 3>(0, 0).into_owned();
            let rt: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
            e.fixed_rows_mut::<3>(3)
                .copy_from(&rotation_vector(&(rt * r.transpose())));
        }
    }
    e
}

/// `log(R)` as a rotation vector, accurate for small angles: the angle from `atan2` of the
/// skew part's size and the trace (an `acos` of the trace alone cannot resolve angles below
/// about 1e-8), the axis from the skew part, or near a half turn from the symmetric part.
fn rotation_vector(r: &Matrix3<f64>) -> Vector3<f64> {
    let skew = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let (s, c) = (skew.norm(), (r.trace() - 1.0) * 0.5);
    if c > -0.9 {
        let angle = s.atan2(c);
        if s == 0.0 {
            return Vector3::zeros();
        }
        skew * (angle / s)
    } else {
        Rotation3::from_matrix_unchecked(*r).scaled_axis()
    }
}

fn norms(e: &SVector<f64, 6>) -> (f64, f64) {
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}

/// A start's outcome.
struct Run<const N: usize> {
    q: SVector<f64, N>,
    e: SVector<f64, 6>,
    iterations: usize,
    end: End,
}

/// Levenberg–Marquardt from `q`.
fn run<K: Kinematics<N>, const N: usize>(
    robot: &K,
    target: &IkTarget,
    mut q: SVector<f64, N>,
    ranges: &[(f64, f64, bool)],
    options: &IkOptions,
) -> Run<N> {
    let position_only = matches!(target, IkTarget::Position(_));
    let converged = |e: &SVector<f64, 6>| {
        let (p, o) = norms(e);
        p <= options.position_tolerance && (position_only || o <= options.orientation_tolerance)
    };
    let clamp = |q: &mut SVector<f64, N>| {
        for (v, &(lo, hi, limited)) in q.iter_mut().zip(ranges) {
            if limited {
                *v = v.clamp(lo, hi);
            }
        }
    };
    clamp(&mut q);
    let (pose, mut jac) = robot.pose_and_jacobian(&q);
    let mut e = error(target, &pose);
    let mut lambda = 1e-3;
    for iteration in 0..options.max_iterations {
        if converged(&e) {
            return Run {
                q,
                e,
                iterations: iteration,
                end: End::Converged,
            };
        }
        if position_only {
            jac.fixed_rows_mut::<3>(3).fill(0.0);
        }
        let cost = e.norm_squared();
        let mut improved = false;
        // Joints held at a limit that the step would push past are left out of the step, so
        // that the others move along the limit instead of the step being cut short.
        let mut held = [false; N];
        while lambda < 1e12 {
            let mut free = jac;
            for (i, h) in held.iter().enumerate() {
                if *h {
                    free.column_mut(i).fill(0.0);
                }
            }
            let a = free.transpose() * free;
            let g = free.transpose() * e;
            // Sugihara's damping: the error's energy plus a bias that shrinks after kept steps.
            let damped = a + SMatrix::<f64, N, N>::identity() * (0.5 * cost + lambda);
            let Some(step) = damped.cholesky().map(|c| c.solve(&g)) else {
                lambda *= 10.0;
                continue;
            };
            let mut pushed = false;
            for (i, h) in held.iter_mut().enumerate() {
                let (lo, hi, limited) = ranges[i];
                if !*h
                    && limited
                    && ((q[i] <= lo && step[i] < 0.0) || (q[i] >= hi && step[i] > 0.0))
                {
                    *h = true;
                    pushed = true;
                }
            }
            if pushed {
                continue;
            }
            let mut trial = q + step;
            clamp(&mut trial);
            let (trial_pose, trial_jac) = robot.pose_and_jacobian(&trial);
            let trial_e = error(target, &trial_pose);
            if trial_e.norm_squared() < cost {
                (q, jac, e) = (trial, trial_jac, trial_e);
                lambda = (lambda * 0.1).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            let end = if converged(&e) {
                End::Converged
            } else {
                End::Stalled
            };
            return Run {
                q,
                e,
                iterations: iteration + 1,
                end,
            };
        }
    }
    let end = if converged(&e) {
        End::Converged
    } else {
        End::Exhausted
    };
    Run {
        q,
        e,
        iterations: options.max_iterations,
        end,
    }
}

/// SplitMix64: the random starts' generator, small and reproducible.
struct SplitMix(u64);

impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Joint values that put the tool at `target`, starting from `initial` and then from random
/// joint values within the limits.
///
/// Returns the first start that converges within the tolerances. When none does, the reason:
/// [`IkError::Unreachable`] when the target is beyond the arm's reach bound or every start
/// settled at a nonzero error, [`IkError::Limits`] when the best one settled against joint
/// limits, [`IkError::NoConvergence`] when starts ran out of iterations still improving.
pub fn solve<K: Kinematics<N>, const N: usize>(
    robot: &K,
    target: &IkTarget,
    initial: &SVector<f64, N>,
    options: &IkOptions,
) -> Result<IkSolution<N>, IkError> {
    let spec = robot.spec();
    let position = match target {
        IkTarget::Position(p) => *p,
        IkTarget::Pose(t) => {
            let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
            if !t.iter().all(|v| v.is_finite())
                || (r.transpose() * r - Matrix3::identity()).abs().max() > 1e-9
                || r.determinant() < 0.0
            {
                return Err(IkError::InvalidTarget(
                    "its rotation block is not orthonormal with determinant 1".into(),
                ));
            }
            t.fixed_view::<3, 1>(0, 3).into_owned()
        }
    };
    if !position.iter().all(|v| v.is_finite()) {
        return Err(IkError::InvalidTarget(
            "a position entry is not finite".into(),
        ));
    }
    // Beyond the reach bound from the base's origin no joint values can do.
    let distance = (position - spec.base.xyz).norm();
    let reach = spec.reach();
    if distance > reach * (1.0 + 1e-12) + 1e-12 {
        return Err(IkError::Unreachable {
            reason: format!(
                "it is {distance} m from the base, beyond the arm's reach bound of {reach} m"
            ),
            position_error: distance - reach,
            orientation_error: 0.0,
        });
    }
    let ranges = ranges(&spec);
    let mut rng = SplitMix(options.seed);
    let mut best: Option<Run<N>> = None;
    let mut iterations = 0;
    for start in 0..=options.restarts {
        let q0 = if start == 0 {
            *initial
        } else {
            SVector::<f64, N>::from_fn(|i, _| {
                let (lo, hi, _) = ranges[i];
                lo + (hi - lo) * rng.unit()
            })
        };
        let r = run(robot, target, q0, &ranges, options);
        iterations += r.iterations;
        if r.end == End::Converged {
            let (position_error, orientation_error) = norms(&r.e);
            return Ok(IkSolution {
                q: r.q,
                position_error,
                orientation_error,
                iterations,
                start,
            });
        }
        if best
            .as_ref()
            .is_none_or(|b| r.e.norm_squared() < b.e.norm_squared())
        {
            best = Some(r);
        }
    }
    let best = best.expect("at least one start");
    let (position_error, orientation_error) = norms(&best.e);
    let at_limits: Vec<usize> = best
        .q
        .iter()
        .zip(&ranges)
        .enumerate()
        .filter(|(_, (v, (lo, hi, limited)))| *limited && (**v <= *lo || **v >= *hi))
        .map(|(i, _)| i + 1)
        .collect();
    Err(match best.end {
        End::Exhausted => IkError::NoConvergence {
            iterations,
            starts: options.restarts + 1,
            position_error,
            orientation_error,
        },
        _ if !at_limits.is_empty() => IkError::Limits {
            joints: at_limits,
            position_error,
            orientation_error,
        },
        _ => IkError::Unreachable {
            reason: format!(
                "all {} starts settled at a nonzero error",
                options.restarts + 1
            ),
            position_error,
            orientation_error,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::Distance;

    #[test]
    fn distances_read_with_three_significant_digits() {
        assert_eq!(Distance(1.9127106968827734, 0.0).to_string(), "1.91 m");
        assert_eq!(
            Distance(0.0123456, 0.5).to_string(),
            "0.0123 m and 0.500 rad"
        );
        assert_eq!(
            Distance(1.2224e-12, 3.0e-5).to_string(),
            "1.22e-12 m and 3.00e-5 rad"
        );
        assert_eq!(Distance(0.0, 2.0).to_string(), "0 m and 2.00 rad");
        assert_eq!(Distance(123.4, 0.0).to_string(), "123 m");
    }
}
