//! Weighted least squares on the stacked base regressor, streamed: rows are folded into a
//! triangular factor block by block (faer's Householder QR), so that memory stays
//! `O(B²)` however long the log, and the normal equations are never formed.
//!
//! Each joint keeps its own factor of `[W_j | τ_j]`: `R_j = [[R, z], [0, ρ]]` with
//! `‖W_j x - τ_j‖² = ‖R x - z‖² + ρ²` for every `x`. Stacking the joints' factors gives the
//! ordinary least-squares estimate and each joint's residual, hence its noise level `σ_j`;
//! stacking them again scaled by `1 / σ_j` gives the weighted estimate (Gautier's weighting by
//! joint), all from one pass over the data. The estimate's covariance is
//! `s² (W̃ᵀ W̃)⁻¹ = s² R̃⁻¹ R̃⁻ᵀ` of the weighted factor `R̃`, with `s²` the weighted residual
//! per degree of freedom.

use faer::Mat;

/// Rows folded into a factor at once.
const BLOCK: usize = 1024;

/// A singular value below this share of the largest one is zero: the trajectory leaves a
/// combination of base parameters unexcited.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// One joint's rows, folded as they come.
#[derive(Debug, Clone)]
struct JointFactor {
    /// The triangular factor so far, `(B + 1)²` (empty before the first block).
    r: Option<Mat<f64>>,
    /// Rows not yet folded.
    pending: Mat<f64>,
    filled: usize,
    rows: usize,
}

impl JointFactor {
    fn new(width: usize) -> JointFactor {
        JointFactor {
            r: None,
            pending: Mat::zeros(BLOCK, width),
            filled: 0,
            rows: 0,
        }
    }

    fn push(&mut self, row: &[f64], y: f64) {
        let width = self.pending.ncols();
        for (c, &v) in row.iter().enumerate() {
            self.pending[(self.filled, c)] = v;
        }
        self.pending[(self.filled, width - 1)] = y;
        self.filled += 1;
        self.rows += 1;
        if self.filled == BLOCK {
            self.fold();
        }
    }

    /// Folds the pending rows into the factor.
    fn fold(&mut self) {
        if self.filled == 0 {
            return;
        }
        let width = self.pending.ncols();
        let own = self.r.as_ref().map_or(0, Mat::nrows);
        let mut stack = Mat::<f64>::zeros(own + self.filled, width);
        if let Some(r) = &self.r {
            stack.as_mut().subrows_mut(0, own).copy_from(r.as_ref());
        }
        stack
            .as_mut()
            .subrows_mut(own, self.filled)
            .copy_from(self.pending.as_ref().subrows(0, self.filled));
        self.r = Some(triangular_factor(stack));
        self.filled = 0;
    }

    fn factor(&mut self) -> Option<&Mat<f64>> {
        self.fold();
        self.r.as_ref()
    }
}

/// The `R` of `a = Q R`, as many rows as it has (at most the columns).
fn triangular_factor(a: Mat<f64>) -> Mat<f64> {
    let qr = a.qr();
    let r = qr.thin_R();
    let mut out = Mat::<f64>::zeros(r.nrows(), r.ncols());
    out.copy_from(r);
    out
}

/// Rows of every joint, streamed; see the module documentation.
#[derive(Debug, Clone)]
pub struct Accumulator {
    base: usize,
    joints: Vec<JointFactor>,
}

/// The result of a weighted least-squares fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The estimated base parameters.
    pub estimate: Vec<f64>,
    /// Their standard deviations.
    pub standard_deviation: Vec<f64>,
    /// The condition number of the stacked (unweighted) base regressor.
    pub condition_number: f64,
    /// Per joint: the residual's root mean square under the estimate.
    pub residual_rms: Vec<f64>,
    /// Per joint: the noise level the weighting used (the ordinary fit's residual per degree
    /// of freedom).
    pub noise: Vec<f64>,
    /// Per base parameter: the size of its part of the torques, `|x_b| ‖W_b‖ / ‖τ‖` over all
    /// rows (below about 1e-12, an estimate is rounding).
    pub torque_share: Vec<f64>,
    /// Whether joints were weighted (not when the residuals are at rounding level).
    pub weighted: bool,
    /// Rows per joint that reached the fit (a joint's rows near zero speed may be left out).
    pub rows: Vec<usize>,
}

impl Fit {
    /// Base parameter `b`'s relative standard deviation, in percent (infinite for an estimate
    /// of zero).
    pub fn relative_sd_percent(&self, b: usize) -> f64 {
        100.0 * self.standard_deviation[b] / self.estimate[b].abs()
    }
}

/// Why a fit has no answer.
#[derive(Debug, Clone, PartialEq)]
pub enum FitError {
    /// No more equations than unknowns.
    TooFewSamples {
        /// Equations (rows over all joints).
        rows: usize,
        /// Base parameters.
        base: usize,
    },
    /// The trajectory leaves a combination unexcited.
    RankDeficient {
        /// The condition number.
        condition_number: f64,
        /// The unexcited combination's largest components: `(parameter, weight)`.
        direction: Vec<(usize, f64)>,
    },
}

impl Accumulator {
    /// An empty accumulator for `dof` joints and `base` base parameters.
    pub fn new(dof: usize, base: usize) -> Accumulator {
        Accumulator {
            base,
            joints: (0..dof).map(|_| JointFactor::new(base + 1)).collect(),
        }
    }

    /// Adds one sample: `regressor` is `Y_b` at it (`n × B`, row-major), `tau` the torques.
    pub fn push(&mut self, regressor: &[f64], tau: &[f64]) {
        self.push_rows(regressor, tau, |_| true);
    }

    /// Adds the rows of one sample whose joints `keep` accepts.
    pub fn push_rows(&mut self, regressor: &[f64], tau: &[f64], keep: impl Fn(usize) -> bool) {
        let b = self.base;
        for (j, joint) in self.joints.iter_mut().enumerate() {
            if keep(j) {
                joint.push(&regressor[j * b..(j + 1) * b], tau[j]);
            }
        }
    }

    /// Rows per joint so far.
    pub fn rows(&self) -> Vec<usize> {
        self.joints.iter().map(|j| j.rows).collect()
    }

    /// Adds another accumulator's rows (from another thread's share of the data).
    pub fn merge(&mut self, mut other: Accumulator) {
        for (mine, theirs) in self.joints.iter_mut().zip(&mut other.joints) {
            mine.fold();
            let samples = theirs.rows;
            let Some(r) = theirs.factor() else { continue };
            for i in 0..r.nrows() {
                let row: Vec<f64> = (0..r.ncols()).map(|c| r[(i, c)]).collect();
                let width = row.len();
                mine.push(&row[..width - 1], row[width - 1]);
            }
            // Their factor's rows are not samples: count theirs.
            mine.rows += samples - r.nrows();
        }
    }

    /// The weighted least-squares fit; see the module documentation.
    pub fn fit(mut self) -> Result<Fit, FitError> {
        let (n, b) = (self.joints.len(), self.base);
        let rows = self.rows();
        let total: usize = rows.iter().sum();
        if total <= b {
            return Err(FitError::TooFewSamples {
                rows: total,
                base: b,
            });
        }
        // A joint without rows contributes an empty factor.
        let factors: Vec<Mat<f64>> = self
            .joints
            .iter_mut()
            .map(|j| j.factor().cloned().unwrap_or_else(|| Mat::zeros(0, b + 1)))
            .collect();
        // The ordinary fit, its conditioning and each joint's noise.
        let ones = vec![1.0; n];
        let (r, z) = combine(&factors, &ones, b);
        let singular = r
            .singular_values()
            .expect("the SVD of a small triangular matrix converges");
        let condition_number = singular[0] / singular[b - 1];
        if singular[b - 1].is_nan() || singular[b - 1] <= RANK_TOLERANCE * singular[0] {
            let svd = r.thin_svd().expect("the SVD of a small matrix converges");
            let v = svd.V();
            let mut direction: Vec<(usize, f64)> = (0..b).map(|i| (i, v[(i, b - 1)])).collect();
            direction.sort_by(|x, y| y.1.abs().total_cmp(&x.1.abs()));
            direction.truncate(3);
            return Err(FitError::RankDeficient {
                condition_number,
                direction,
            });
        }
        let ordinary = back_substitute(&r, &z);
        // Each joint's share of the degrees of freedom the fit uses up.
        let noise: Vec<f64> = factors
            .iter()
            .zip(&rows)
            .map(|(f, &m)| {
                let dof = (m as f64 * (1.0 - b as f64 / total as f64)).max(1.0);
                (squared_residual(f, &ordinary) / dof).sqrt()
            })
            .collect();
        // Residuals at rounding level (noise-free data) carry no weights worth using.
        let scale: Vec<f64> = factors
            .iter()
            .zip(&rows)
            .map(|(f, &m)| column_norm(f, b) / (m.max(1) as f64).sqrt())
            .collect();
        let weighted = noise
            .iter()
            .zip(&scale)
            .zip(&rows)
            .all(|((&s, &y), &m)| m == 0 || s > 1e-9 * y.max(f64::MIN_POSITIVE));
        let weights: Vec<f64> = if weighted {
            noise
                .iter()
                .map(|&s| if s > 0.0 { 1.0 / s } else { 1.0 })
                .collect()
        } else {
            ones
        };
        let (rw, zw) = combine(&factors, &weights, b);
        let estimate = back_substitute(&rw, &zw);
        let weighted_residual: f64 = factors
            .iter()
            .zip(&weights)
            .map(|(f, w)| w * w * squared_residual(f, &estimate))
            .sum();
        let s2 = weighted_residual / (total - b) as f64;
        let inverse = upper_inverse(&rw);
        let standard_deviation = (0..b)
            .map(|i| (s2 * (i..b).map(|k| inverse[(i, k)].powi(2)).sum::<f64>()).sqrt())
            .collect();
        let norm = |c: usize| {
            factors
                .iter()
                .map(|f| column_norm(f, c).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let torques = norm(b);
        let torque_share = (0..b)
            .map(|c| estimate[c].abs() * norm(c) / torques)
            .collect();
        let residual_rms = factors
            .iter()
            .zip(&rows)
            .map(|(f, &m)| (squared_residual(f, &estimate) / m.max(1) as f64).sqrt())
            .collect();
        Ok(Fit {
            estimate,
            standard_deviation,
            condition_number,
            residual_rms,
            noise,
            torque_share,
            weighted,
            rows,
        })
    }
}

/// The joints' factors stacked, each scaled by its weight, refactored: `(R, z)`.
fn combine(factors: &[Mat<f64>], weights: &[f64], b: usize) -> (Mat<f64>, Vec<f64>) {
    let rows: usize = factors.iter().map(Mat::nrows).sum();
    let mut stack = Mat::<f64>::zeros(rows, b + 1);
    let mut at = 0;
    for (f, &w) in factors.iter().zip(weights) {
        for i in 0..f.nrows() {
            for c in 0..=b {
                stack[(at + i, c)] = w * f[(i, c)];
            }
        }
        at += f.nrows();
    }
    let full = triangular_factor(stack);
    let mut r = Mat::<f64>::zeros(b, b);
    r.copy_from(full.as_ref().submatrix(0, 0, b, b));
    let z = (0..b).map(|i| full[(i, b)]).collect();
    (r, z)
}

/// `‖W x - τ‖²` of the rows a factor `[[R, z], [0, ρ]]` stands for.
fn squared_residual(f: &Mat<f64>, x: &[f64]) -> f64 {
    let b = x.len();
    (0..f.nrows())
        .map(|i| {
            let rx: f64 = (0..b).map(|c| f[(i, c)] * x[c]).sum();
            (rx - f[(i, b)]).powi(2)
        })
        .sum()
}

/// The norm of a factor's column `c`: the norm of the data column it stands for.
fn column_norm(f: &Mat<f64>, c: usize) -> f64 {
    (0..f.nrows())
        .map(|i| f[(i, c)].powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Solves `R x = z`, `R` upper triangular.
fn back_substitute(r: &Mat<f64>, z: &[f64]) -> Vec<f64> {
    let b = z.len();
    let mut x = vec![0.0; b];
    for i in (0..b).rev() {
        let s: f64 = (i + 1..b).map(|k| r[(i, k)] * x[k]).sum();
        x[i] = (z[i] - s) / r[(i, i)];
    }
    x
}

/// `R⁻¹` of an upper triangular `R` (itself upper triangular).
fn upper_inverse(r: &Mat<f64>) -> Mat<f64> {
    let b = r.nrows();
    let mut inv = Mat::<f64>::zeros(b, b);
    for c in 0..b {
        let mut e = vec![0.0; b];
        e[c] = 1.0;
        let x = back_substitute(r, &e);
        for (i, v) in x.into_iter().enumerate() {
            inv[(i, c)] = v;
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line fit `y = 2 + 3x` on one joint, against the closed form.
    #[test]
    fn streamed_fit_equals_the_closed_form_line() {
        let mut acc = Accumulator::new(1, 2);
        let mut noise = 0.7f64;
        let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
        let count = 3 * BLOCK + 17;
        for k in 0..count {
            let x = k as f64 / count as f64;
            noise = (noise * 3.7 * (1.0 - noise)).clamp(0.01, 0.99);
            let y = 2.0 + 3.0 * x + 0.01 * (noise - 0.5);
            acc.push(&[1.0, x], &[y]);
            (sx, sy, sxx, sxy) = (sx + x, sy + y, sxx + x * x, sxy + x * y);
        }
        let m = count as f64;
        let slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
        let intercept = (sy - slope * sx) / m;
        let fit = acc.fit().unwrap();
        assert!((fit.estimate[0] - intercept).abs() < 1e-12, "{fit:?}");
        assert!((fit.estimate[1] - slope).abs() < 1e-12, "{fit:?}");
        assert_eq!(fit.rows, vec![count]);
    }

    #[test]
    fn merging_two_halves_equals_one_pass() {
        let rows: Vec<([f64; 2], f64)> = (0..2500)
            .map(|k| {
                let x = (k as f64 * 0.37).sin();
                ([x, x * x], 1.0 + x + (k as f64 * 1.3).cos() * 0.1)
            })
            .collect();
        let mut whole = Accumulator::new(1, 2);
        let (mut first, mut second) = (Accumulator::new(1, 2), Accumulator::new(1, 2));
        for (k, (r, y)) in rows.iter().enumerate() {
            whole.push(r, &[*y]);
            if k < 1300 { &mut first } else { &mut second }.push(r, &[*y]);
        }
        first.merge(second);
        let (a, b) = (whole.fit().unwrap(), first.fit().unwrap());
        for k in 0..2 {
            assert!((a.estimate[k] - b.estimate[k]).abs() < 1e-12);
            assert!(
                (a.standard_deviation[k] - b.standard_deviation[k]).abs()
                    < 1e-12 * a.standard_deviation[k].max(1.0)
            );
        }
        assert_eq!(a.rows, b.rows);
    }

    #[test]
    fn an_unexcited_column_is_rank_deficient_and_too_few_rows_are_named() {
        let mut acc = Accumulator::new(1, 2);
        for k in 0..50 {
            acc.push(&[1.0 + k as f64, 0.0], &[k as f64]);
        }
        match acc.fit() {
            Err(FitError::RankDeficient { direction, .. }) => assert_eq!(direction[0].0, 1),
            other => panic!("{other:?}"),
        }
        let mut acc = Accumulator::new(1, 2);
        acc.push(&[1.0, 2.0], &[1.0]);
        assert!(matches!(
            acc.fit(),
            Err(FitError::TooFewSamples { rows: 1, .. })
        ));
    }
}
