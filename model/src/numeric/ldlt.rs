//! `M⁻¹ b` by an `L D Lᵀ` factorisation, under the rule the generated code applies
//! ([`crate::PIVOT_TOLERANCE`]), so that the judge and the code it judges agree on which states
//! have a forward dynamics.

use nalgebra::{DMatrix, DVector};

use crate::PIVOT_TOLERANCE;

/// The share of the terms a diagonal entry of `M` is computed from below which a pivot is
/// rounding, not inertia: this model computes `M` numerically, so where the generated code's
/// is exactly zero (a joint that moves nothing) this one's is a few units of rounding of those
/// terms, and must be refused as the exact zero is.
pub(crate) const ROUNDING: f64 = 64.0 * f64::EPSILON;

/// The `L D Lᵀ` factors of a symmetric `m` (`L` unit lower triangular, `D` its diagonal), or
/// the first pivot `D_j` not above `PIVOT_TOLERANCE · m_jj`, nor above [`ROUNDING`] of
/// `term_sizes[j]`, the size of the terms `m_jj` was computed from
/// (`NumericModel::mass_matrix_term_sizes`), or not a number.
pub(crate) fn factor(
    m: &DMatrix<f64>,
    term_sizes: &[f64],
) -> Result<(DMatrix<f64>, DVector<f64>), usize> {
    let n = m.nrows();
    let mut l = DMatrix::<f64>::identity(n, n);
    let mut d = DVector::<f64>::zeros(n);
    for j in 0..n {
        let mut dj = m[(j, j)];
        for k in 0..j {
            dj -= l[(j, k)] * l[(j, k)] * d[k];
        }
        // A NaN pivot fails too: it is not greater.
        let floor = (PIVOT_TOLERANCE * m[(j, j)]).max(ROUNDING * term_sizes[j]);
        if dj.partial_cmp(&floor) != Some(core::cmp::Ordering::Greater) {
            return Err(j);
        }
        d[j] = dj;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)] * d[k];
            }
            l[(i, j)] = s / dj;
        }
    }
    Ok((l, d))
}

/// The solution of `m x = b` for a symmetric `m`, or `None` where [`factor`] fails.
pub(crate) fn solve(
    m: &DMatrix<f64>,
    b: &DVector<f64>,
    term_sizes: &[f64],
) -> Option<DVector<f64>> {
    let n = m.nrows();
    let (l, d) = factor(m, term_sizes).ok()?;
    // L y = b, D z = y, Lᵀ x = z.
    let mut x = b.clone();
    for i in 0..n {
        for k in 0..i {
            x[i] -= l[(i, k)] * x[k];
        }
    }
    for i in 0..n {
        x[i] /= d[i];
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            x[i] -= l[(k, i)] * x[k];
        }
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_positive_definite_system() {
        let m = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let b = DVector::from_row_slice(&[1.0, -2.0, 0.5]);
        let x = solve(&m, &b, &[4.0, 3.0, 2.0]).unwrap();
        assert!((&m * x - b).amax() < 1e-14);
    }

    #[test]
    fn refuses_singular_and_nearly_singular_matrices() {
        // Each diagonal entry computed from terms of its own size.
        let sizes = [1.0, 1.0];
        // Rank one: the second pivot is 0.
        let singular = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(solve(&singular, &DVector::from_row_slice(&[1.0, 1.0]), &sizes).is_none());
        // The second pivot is 1e-14 of its diagonal: positive, but below the tolerance.
        let nearly = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + 1e-14]);
        assert!(solve(&nearly, &DVector::from_row_slice(&[1.0, 1.0]), &sizes).is_none());
        // 1e-9 of its diagonal is well above it.
        let fine = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + 1e-9]);
        assert!(solve(&fine, &DVector::from_row_slice(&[1.0, 1.0]), &sizes).is_some());
        // A massless joint: a zero row and column, or one of rounding errors only (as the
        // numeric M of a joint that moves nothing is).
        let massless = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
        assert!(solve(&massless, &DVector::from_row_slice(&[1.0, 1.0]), &sizes).is_none());
        let rounding = DMatrix::from_row_slice(2, 2, &[1.0, 1e-18, 1e-18, 3e-17]);
        assert!(solve(&rounding, &DVector::from_row_slice(&[1.0, 1.0]), &sizes).is_none());
        let nan = DMatrix::from_row_slice(1, 1, &[f64::NAN]);
        assert!(solve(&nan, &DVector::from_row_slice(&[1.0]), &[1.0]).is_none());
    }

    #[test]
    fn a_light_joint_is_not_rounding() {
        // A diagonal entry 1e-20 of the other: rounding if it was computed from terms of the
        // other's size, inertia if from terms of its own (a link that light).
        let light = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1e-20]);
        let b = DVector::from_row_slice(&[1.0, 1.0]);
        assert!(solve(&light, &b, &[1.0, 1.0]).is_none());
        let x = solve(&light, &b, &[1.0, 1e-20]).expect("regular");
        assert_eq!(x[1], 1e20);
    }
}
