//! The excitation's optimiser: the covariance matrix adaptation evolution strategy (CMA-ES,
//! Hansen & Ostermeier 2001; the settings of Hansen's tutorial, "The CMA Evolution Strategy",
//! 2016), which needs no gradient and learns the cost's scaling and correlations as it goes.
//!
//! The excitation's cost (the logarithm of a condition number, a ratio of singular values) has
//! kinks wherever the largest or the smallest singular value changes hands, and its 60
//! variables for a six-joint arm are correlated through the regressor. A (1+1) strategy with
//! one step size for every variable, tried first, ended its 3000 evaluations at condition
//! numbers 49–60 on the Puma 560 with its motors; this one at 38–42 (docs/identification.md).

use faer::{Mat, Side};

use super::simulate::Gaussian;

/// The best point found, its cost, and the evaluations spent.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Minimum {
    /// The point.
    pub point: Vec<f64>,
    /// Its cost.
    pub cost: f64,
    /// Cost evaluations spent (at most the budget; the start's is not among them).
    pub evaluations: usize,
}

/// The search stops once every step it takes is below this (the variables' own units), or
/// when the budget would be exceeded by one more generation.
const SMALLEST_STEP: f64 = 1e-9;

/// Minimises `cost` from `start` (whose cost is `start_cost`) with steps of about `step` at
/// first, within `budget` evaluations, drawing from `gaussian`.
pub(super) fn minimise(
    cost: impl Fn(&[f64]) -> f64,
    start: &[f64],
    start_cost: f64,
    step: f64,
    budget: usize,
    gaussian: &mut Gaussian,
) -> Minimum {
    let n = start.len();
    let mut best = Minimum {
        point: start.to_vec(),
        cost: start_cost,
        evaluations: 0,
    };
    if n == 0 {
        return best;
    }
    let s = Strategy::new(n);
    let mut mean = start.to_vec();
    let mut sigma = step;
    // The evolution paths of the step size and of the covariance.
    let (mut path_sigma, mut path_c) = (vec![0.0; n], vec![0.0; n]);
    // The covariance `C = B D² Bᵀ`: B's columns its eigenvectors, `scales` (D) the square
    // roots of its eigenvalues.
    let mut c = Mat::<f64>::identity(n, n);
    let mut b = Mat::<f64>::identity(n, n);
    let mut scales = vec![1.0; n];
    let mut generation = 0;
    while best.evaluations + s.lambda <= budget {
        // λ points `mean + σ B D z`, each with its step `y = B D z`, best first.
        let mut offspring: Vec<(f64, Vec<f64>)> = (0..s.lambda)
            .map(|_| {
                let z: Vec<f64> = (0..n).map(|j| scales[j] * gaussian.sample()).collect();
                let y: Vec<f64> = (0..n)
                    .map(|i| (0..n).map(|j| b[(i, j)] * z[j]).sum())
                    .collect();
                let x: Vec<f64> = mean.iter().zip(&y).map(|(m, y)| m + sigma * y).collect();
                let f = cost(&x);
                if f < best.cost {
                    best.point = x;
                    best.cost = f;
                }
                (f, y)
            })
            .collect();
        best.evaluations += s.lambda;
        generation += 1;
        offspring.sort_by(|a, b| a.0.total_cmp(&b.0));
        let parents = &offspring[..s.weights.len()];
        // The mean moves by the weighted step of the best half.
        let step_w: Vec<f64> = (0..n)
            .map(|i| s.weights.iter().zip(parents).map(|(w, p)| w * p.1[i]).sum())
            .collect();
        for (m, y) in mean.iter_mut().zip(&step_w) {
            *m += sigma * y;
        }
        // The step size's path takes that step whitened, `C^(-1/2) y_w = B D⁻¹ Bᵀ y_w`.
        let whitened: Vec<f64> = {
            let inner: Vec<f64> = (0..n)
                .map(|j| (0..n).map(|i| b[(i, j)] * step_w[i]).sum::<f64>() / scales[j])
                .collect();
            (0..n)
                .map(|i| (0..n).map(|j| b[(i, j)] * inner[j]).sum())
                .collect()
        };
        let gain = (s.c_sigma * (2.0 - s.c_sigma) * s.mu_eff).sqrt();
        for (p, w) in path_sigma.iter_mut().zip(&whitened) {
            *p = (1.0 - s.c_sigma) * *p + gain * w;
        }
        let length = path_sigma.iter().map(|p| p * p).sum::<f64>().sqrt();
        // The covariance's path stalls while the step size's is long (Hansen's h_σ), so that
        // a fast-growing step does not also stretch the covariance.
        let settled = length / (1.0 - (1.0 - s.c_sigma).powi(2 * generation)).sqrt() / s.chi_n
            < 1.4 + 2.0 / (n as f64 + 1.0);
        let h = if settled { 1.0 } else { 0.0 };
        let gain = (s.c_c * (2.0 - s.c_c) * s.mu_eff).sqrt();
        for (p, y) in path_c.iter_mut().zip(&step_w) {
            *p = (1.0 - s.c_c) * *p + h * gain * y;
        }
        // Rank one (the path) and rank μ (the parents' steps) updates.
        let keep = 1.0 - s.c_1 - s.c_mu + (1.0 - h) * s.c_1 * s.c_c * (2.0 - s.c_c);
        for i in 0..n {
            for j in 0..=i {
                let rank_mu: f64 = s
                    .weights
                    .iter()
                    .zip(parents)
                    .map(|(w, p)| w * p.1[i] * p.1[j])
                    .sum();
                let v = keep * c[(i, j)] + s.c_1 * path_c[i] * path_c[j] + s.c_mu * rank_mu;
                c[(i, j)] = v;
                c[(j, i)] = v;
            }
        }
        sigma *= ((s.c_sigma / s.damping) * (length / s.chi_n - 1.0)).exp();
        match c.self_adjoint_eigen(Side::Lower) {
            Ok(e) => {
                let (values, vectors) = (e.S().column_vector(), e.U());
                for j in 0..n {
                    // Rounding can leave an eigenvalue just below zero.
                    scales[j] = values[j].max(0.0).sqrt();
                    for i in 0..n {
                        b[(i, j)] = vectors[(i, j)];
                    }
                }
            }
            // Not expected of a symmetric matrix of numbers; the search ends with its best.
            Err(_) => break,
        }
        let largest = scales.iter().fold(0.0_f64, |a, &d| a.max(d));
        // A NaN step (a cost that broke the statistics) ends the search too.
        if sigma * largest < SMALLEST_STEP || !sigma.is_finite() {
            break;
        }
    }
    best
}

/// The strategy's constants for `n` variables (Hansen's defaults).
struct Strategy {
    /// Points per generation.
    lambda: usize,
    /// The best half's weights, decreasing, summing to one.
    weights: Vec<f64>,
    /// The variance-effective size of that half, `1 / Σ wᵢ²`.
    mu_eff: f64,
    /// Learning rates: the step size's path, the covariance's path, rank one, rank μ.
    c_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    /// The step size's damping.
    damping: f64,
    /// The expected length of a standard normal vector of `n` components.
    chi_n: f64,
}

impl Strategy {
    fn new(n: usize) -> Strategy {
        let nf = n as f64;
        let lambda = 4 + (3.0 * nf.ln()).floor() as usize;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| (mu as f64 + 0.5).ln() - (i as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        Strategy {
            lambda,
            mu_eff,
            c_sigma,
            c_c: (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf),
            c_1,
            c_mu: (1.0 - c_1)
                .min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff)),
            damping: 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma,
            chi_n: nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf)),
            weights,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// An ellipsoid with axes from 1 to 10³ (condition 10⁶), rotated so that no variable is
    /// an axis. With its covariance update taken out (one step size for every direction),
    /// the search misses both minima below within the same budgets.
    fn rotated_ellipsoid(x: &[f64]) -> f64 {
        let n = x.len();
        // The rotation: the Householder reflection `I − 2 v vᵀ / vᵀv`, v = (1, 2, …, n).
        let v: Vec<f64> = (1..=n).map(|i| i as f64).collect();
        let vx: f64 = v.iter().zip(x).map(|(v, x)| v * x).sum();
        let vv: f64 = v.iter().map(|v| v * v).sum();
        (0..n)
            .map(|i| {
                let u = x[i] - 2.0 * v[i] * vx / vv;
                let scale = 1e3_f64.powf(i as f64 / (n - 1) as f64);
                (scale * u).powi(2)
            })
            .sum()
    }

    #[test]
    fn it_finds_the_minimum_of_an_ill_conditioned_rotated_ellipsoid() {
        let start = vec![1.0; 10];
        let mut g = Gaussian::new(7);
        let found = minimise(
            rotated_ellipsoid,
            &start,
            rotated_ellipsoid(&start),
            0.5,
            20_000,
            &mut g,
        );
        assert!(found.cost < 1e-12, "{found:?}");
        assert!(rotated_ellipsoid(&found.point) == found.cost);
        assert!(found.point.iter().all(|x| x.abs() < 1e-5), "{found:?}");
    }

    #[test]
    fn it_finds_the_rosenbrock_valley_floor() {
        let rosenbrock = |x: &[f64]| {
            x.windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
                .sum::<f64>()
        };
        let mut g = Gaussian::new(3);
        let found = minimise(rosenbrock, &[0.0; 6], 6.0, 0.3, 30_000, &mut g);
        assert!(
            found.point.iter().all(|x| (x - 1.0).abs() < 1e-6),
            "{found:?}"
        );
    }

    #[test]
    fn it_keeps_to_its_budget_and_reports_what_it_spent() {
        let calls = Cell::new(0);
        let cost = |x: &[f64]| {
            calls.set(calls.get() + 1);
            x.iter().map(|v| v.abs()).sum::<f64>()
        };
        for budget in [0, 5, 17, 40, 1000] {
            calls.set(0);
            let mut g = Gaussian::new(1);
            let found = minimise(cost, &[1.0; 60], 60.0, 0.3, budget, &mut g);
            assert_eq!(found.evaluations, calls.get());
            assert!(found.evaluations <= budget, "{budget}: {found:?}");
            assert!(found.cost <= 60.0);
        }
    }

    #[test]
    fn the_same_seed_finds_the_same_point() {
        let run = |seed| {
            let mut g = Gaussian::new(seed);
            minimise(
                rotated_ellipsoid,
                &[1.0; 8],
                f64::INFINITY,
                0.5,
                500,
                &mut g,
            )
        };
        assert_eq!(run(4), run(4));
        assert_ne!(run(4).point, run(5).point);
    }
}
