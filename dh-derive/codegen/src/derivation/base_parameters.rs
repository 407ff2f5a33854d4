//! The base parameters: the combinations of the dynamic parameters that the torques determine,
//! found numerically at expansion time. The regressor is evaluated at many random states and
//! stacked; a column that lies in the span of the columns before it (in the layout's order)
//! adds nothing the torques can tell apart, and its parameter is folded into those columns'.
//! So each base parameter is a kept column's parameter plus a combination of later ones,
//! `β = π_b + K π_d` with `Y_d = Y_b K`: earlier joints absorb later ones, as in Khalil and
//! Gautier's regrouping rules (`parameters::regroup`), which apply the same idea symbolically
//! to the inertial parameters alone.
//!
//! The columns are scaled to unit length and taken in order, each kept where its distance from
//! the span of those kept before it exceeds `DEPENDENT` (Gram–Schmidt, twice over for
//! accuracy). A QR factorisation without pivoting would give the same distances on its diagonal
//! for a matrix of full rank, but on a rank-deficient one its reflectors for the dependent
//! columns are arbitrary and the later diagonal entries lose that meaning. faer gives the rest:
//! the rank by the singular values, found independently of the selection, and `K` by a
//! least-squares solve on the kept columns, which have full rank.
//!
//! The computation needs the `base-parameters` feature (faer in the build); without it the
//! derive emits no `BaseParameters` impl.

use dh_model::parameters::{PARAMETER_KINDS, PER_JOINT};

use super::Model;
use crate::graph::Id;
#[cfg(feature = "base-parameters")]
use {
    crate::graph::{Graph, Var, VarKind},
    dh_model::JointKind,
    faer::Mat,
    faer::linalg::solvers::SolveLstsq,
};

/// The base parameters of one robot.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseParameters {
    /// The regressor's columns kept, in the layout's order: base parameter `b` is column
    /// `columns[b]`'s parameter plus what it absorbs.
    pub columns: Vec<usize>,
    /// For each base parameter, its expression in the full parameters: `(parameter, coefficient)`,
    /// its own column first with coefficient 1.
    pub combinations: Vec<Vec<(usize, f64)>>,
    /// The numerical rank of the stacked regressor by its singular values: the same number,
    /// found independently.
    pub rank: usize,
}

#[cfg(feature = "base-parameters")]
/// States the regressor is stacked over, per parameter and joint: rows = 3 × parameters.
const ROWS_PER_PARAMETER: usize = 3;
#[cfg(feature = "base-parameters")]
/// The share of the joints' velocities drawn as exactly zero in the stacked states.
const AT_REST: f64 = 0.125;
#[cfg(feature = "base-parameters")]
/// A unit column closer than this to the span of the columns before it is dependent.
const DEPENDENT: f64 = 1e-8;
#[cfg(feature = "base-parameters")]
/// A coefficient of `K` whose term is below this share of its column's size is rounding. The
/// rounding in `K` is of the order of 1e-15 (at most 1.4e-15 on the bundled robots); true
/// terms can be far smaller than 1e-9: on two axes 0.0009 rad from parallel, terms of 1e-10 to
/// 1e-9 carry the tilt, and dropping them put `M(β)` 2.6e-9 away from `M`.
const NEGLIGIBLE: f64 = 1e-12;
#[cfg(feature = "base-parameters")]
/// A coefficient this close to an integer is that integer (`ZZ2`'s coefficient 1 in `ZZR1`):
/// rounding leaves such coefficients within 2.3e-15 of it on the bundled robots.
const INTEGER: f64 = 1e-12;

#[cfg(feature = "base-parameters")]
/// A small deterministic generator (SplitMix64): the same states in every expansion.
struct States(u64);

#[cfg(feature = "base-parameters")]
impl States {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

#[cfg(feature = "base-parameters")]
/// The columns of `unit` (each of length 1 or 0) that are not in the span of the columns
/// before them, in order.
fn independent_in_order(unit: &Mat<f64>) -> Vec<usize> {
    let m = unit.nrows();
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut kept = Vec::new();
    for k in 0..unit.ncols() {
        let mut v: Vec<f64> = (0..m).map(|r| unit[(r, k)]).collect();
        // Twice: one pass leaves an error of the order of ε times the basis' size.
        for _ in 0..2 {
            for b in &basis {
                let dot: f64 = b.iter().zip(&v).map(|(x, y)| x * y).sum();
                for (vi, bi) in v.iter_mut().zip(b) {
                    *vi -= dot * bi;
                }
            }
        }
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > DEPENDENT {
            basis.push(v.into_iter().map(|x| x / norm).collect());
            kept.push(k);
        }
    }
    kept
}

#[cfg(feature = "base-parameters")]
impl BaseParameters {
    /// The base parameters of the robot with joints `kinds` whose regressor is `regressor`
    /// (n × 14n row-major, nodes of `graph`).
    pub(crate) fn new(kinds: &[JointKind], graph: &Graph, regressor: &[Id]) -> Self {
        let n = kinds.len();
        let width = PER_JOINT * n;
        let states = (ROWS_PER_PARAMETER * width).div_ceil(n);
        let mut random = States(0x5DEE_CE66_D1CE_4E5B);
        let mut w = Mat::<f64>::zeros(states * n, width);
        for s in 0..states {
            let q: Vec<f64> = kinds
                .iter()
                .map(|kind| match kind {
                    JointKind::Revolute => random.uniform(-3.1, 3.1),
                    JointKind::Prismatic => random.uniform(-0.5, 0.5),
                })
                .collect();
            // Some joints at rest: Coulomb friction's even part, `sign(q̇)²`, is 1 at every
            // moving state, so without them its column would be taken for the constant a
            // gravity load along a prismatic axis of fixed direction also is (a SCARA's
            // vertical joint, a gantry's), and `τ(β)` would keep that friction at rest.
            let qd: Vec<f64> = (0..n)
                .map(|_| {
                    if random.next() < AT_REST {
                        0.0
                    } else {
                        random.uniform(-2.0, 2.0)
                    }
                })
                .collect();
            let qdd: Vec<f64> = (0..n).map(|_| random.uniform(-2.0, 2.0)).collect();
            let values = graph.evaluate(regressor, &|v: Var| match v.kind {
                VarKind::Q => q[v.index],
                VarKind::Qd => qd[v.index],
                VarKind::Qdd => qdd[v.index],
                VarKind::Tau
                | VarKind::Base
                | VarKind::Pose
                | VarKind::Position
                | VarKind::Branch => 0.0,
            });
            for i in 0..n {
                for k in 0..width {
                    w[(s * n + i, k)] = values[i * width + k];
                }
            }
        }
        let norms: Vec<f64> = (0..width).map(|k| w.col(k).norm_l2()).collect();
        let largest = norms.iter().fold(0.0_f64, |a, &b| a.max(b));
        // Columns scaled to unit length (zero columns stay zero): their distances from each
        // other's spans are then comparable whatever the parameters' units.
        let unit = Mat::<f64>::from_fn(w.nrows(), width, |r, k| {
            if norms[k] > DEPENDENT * largest {
                w[(r, k)] / norms[k]
            } else {
                0.0
            }
        });
        let columns = independent_in_order(&unit);
        let singular = unit
            .singular_values()
            .expect("the SVD of a finite matrix converges");
        let rank = singular
            .iter()
            .filter(|&&s| s > DEPENDENT * singular[0])
            .count();
        let dropped: Vec<usize> = (0..width).filter(|k| !columns.contains(k)).collect();
        let kept = Mat::<f64>::from_fn(w.nrows(), columns.len(), |r, b| w[(r, columns[b])]);
        let rest = Mat::<f64>::from_fn(w.nrows(), dropped.len(), |r, d| w[(r, dropped[d])]);
        let k = kept.qr().solve_lstsq(&rest);
        let combinations = columns
            .iter()
            .enumerate()
            .map(|(b, &column)| {
                let mut terms = vec![(column, 1.0)];
                for (d, &parameter) in dropped.iter().enumerate() {
                    let mut c = k[(b, d)];
                    if (c * norms[column]).abs() <= NEGLIGIBLE * norms[parameter] {
                        continue;
                    }
                    if (c - c.round()).abs() < INTEGER {
                        c = c.round();
                    }
                    terms.push((parameter, c));
                }
                terms
            })
            .collect();
        BaseParameters {
            columns,
            combinations,
            rank,
        }
    }
}

impl Model {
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
}

impl BaseParameters {
    /// The base parameters' names: the kept column's name, with an `R` before the joint
    /// number where it absorbs others (`ZZR1`, Khalil's spelling), else as it is (`Fv1`).
    pub fn names(&self) -> Vec<String> {
        self.columns
            .iter()
            .zip(&self.combinations)
            .map(|(&c, terms)| {
                let (joint, kind) = (c / PER_JOINT + 1, PARAMETER_KINDS[c % PER_JOINT]);
                if terms.len() > 1 {
                    format!("{kind}R{joint}")
                } else {
                    format!("{kind}{joint}")
                }
            })
            .collect()
    }

    /// `β = T π`: the base parameters of a full parameter vector.
    pub fn to_base(&self, p: &[f64]) -> Vec<f64> {
        self.combinations
            .iter()
            .map(|terms| terms.iter().map(|&(k, c)| c * p[k]).sum())
            .collect()
    }
}

#[cfg(all(test, feature = "base-parameters"))]
mod tests {
    use dh_model::Convention;
    use dh_model::parameters::PER_JOINT;
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        /// On random robots (1 to 6 joints, both conventions, prismatic joints, motors): the
        /// selection keeps as many columns as the singular values count; at fresh states,
        /// `Y_b T π = Y π` for random parameters `π`; and Khalil's rule holds where the link
        /// frame is the joint frame (modified DH): a revolute joint's `YY`, `MZ` and `M` are
        /// never kept, since regrouping carries them to the link before. Inverse dynamics with
        /// `β = T π` as its inputs gives the same torques.
        #[test]
        fn base_parameters_reproduce_the_regressor(
            spec in dh_model::arbitrary::robot_spec(1..=6),
            seed in any::<u64>(),
        ) {
            let spec = spec.validated().unwrap();
            let mut model = Model::new(&spec);
            let y = model.regressor();
            let base = model.base_parameters().expect("the feature is on");
            let with = model.inverse_dynamics_with();
            prop_assert_eq!(base.columns.len(), base.rank);
            let n = spec.dof();
            let width = PER_JOINT * n;
            let mut random = States(seed);
            for s in 0..4 {
                let mut state: Vec<f64> = (0..3 * n).map(|_| random.uniform(-2.0, 2.0)).collect();
                // One state at rest, where Coulomb friction is zero.
                if s == 0 {
                    state[n..2 * n].fill(0.0);
                }
                let values = model.graph.evaluate(&y, &|v: Var| match v.kind {
                    VarKind::Q => state[v.index],
                    VarKind::Qd => state[n + v.index],
                    VarKind::Qdd => state[2 * n + v.index],
                    VarKind::Tau | VarKind::Base | VarKind::Pose | VarKind::Position | VarKind::Branch => 0.0,
                });
                let p: Vec<f64> = (0..width).map(|_| random.uniform(-1.0, 1.0)).collect();
                let beta = base.to_base(&p);
                // Inverse dynamics with these base parameters as inputs: the same torques.
                let torques = model.graph.evaluate(&with, &|v: Var| match v.kind {
                    VarKind::Q => state[v.index],
                    VarKind::Qd => state[n + v.index],
                    VarKind::Qdd => state[2 * n + v.index],
                    VarKind::Base => beta[v.index],
                    VarKind::Tau | VarKind::Pose | VarKind::Position | VarKind::Branch => 0.0,
                });
                for i in 0..n {
                    let row = &values[i * width..(i + 1) * width];
                    let full: f64 = row.iter().zip(&p).map(|(a, b)| a * b).sum();
                    let reduced: f64 = base.columns.iter().zip(&beta).map(|(&c, b)| row[c] * b).sum();
                    let scale = row.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
                    prop_assert!((full - reduced).abs() <= 1e-9 * scale * width as f64,
                        "joint {i}: Y π = {full}, Y_b T π = {reduced}");
                    prop_assert!((full - torques[i]).abs() <= 1e-9 * scale * width as f64,
                        "joint {i}: Y π = {full}, τ(β) = {}", torques[i]);
                }
            }
            if spec.convention == Convention::Modified {
                for (j, link) in spec.links.iter().enumerate() {
                    if link.joint == JointKind::Revolute {
                        for k in [3, 8, 9] {
                            prop_assert!(!base.columns.contains(&(PER_JOINT * j + k)),
                                "joint {} keeps {}", j + 1, PARAMETER_KINDS[k]);
                        }
                    }
                }
            }
        }
    }
}
