//! The exciting trajectory: Fourier coefficients chosen so that the base regressor stacked
//! over one period is as well conditioned as the optimiser finds, within the joints' ranges
//! and velocity and acceleration bounds, at rest at the start and end (Swevers, Ganseman,
//! Tükel, De Schutter & Van Brussel 1997).
//!
//! Each joint's motion is parametrised so that every candidate is feasible by construction:
//! free harmonics `2..K` (the first is set by [`Fourier::come_to_rest`]), then the whole
//! oscillation scaled to a share (25 to 100%, itself a variable) of the largest amplitude its
//! bounds allow, and placed within the joint's range (a variable again). The cost is the
//! logarithm of the condition number of the base regressor stacked over `samples` instants
//! of a period; the covariance matrix adaptation evolution strategy (CMA-ES, `search.rs`)
//! minimises it from the best of several random trajectories. The random trajectories' median
//! condition number is reported beside the optimised one, for comparison.

use std::io::Write;

use faer::Mat;

use super::fourier::Fourier;
use super::search;
use super::simulate::Gaussian;
use super::{Identifiable, IdentificationError};

/// A joint's bounds, kept with a margin: positions within 0.5% of the range inside its ends,
/// speeds and accelerations within 99% of theirs.
const MARGIN: f64 = 0.99;

/// What the trajectory must stay within.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// Each joint's range `(lowest, highest)`.
    pub ranges: Vec<(f64, f64)>,
    /// Each joint's largest speed.
    pub speed: Vec<f64>,
    /// Each joint's largest acceleration.
    pub acceleration: Vec<f64>,
}

/// How the search runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// The period (s).
    pub period: f64,
    /// Harmonics per joint (at least 2: one is spent on starting at rest).
    pub harmonics: usize,
    /// Instants of a period the cost stacks the regressor over.
    pub samples: usize,
    /// Cost evaluations of the search, at most (spent a generation at a time, the random
    /// trajectories among them; fewer where it converges first).
    pub evaluations: usize,
    /// Random trajectories drawn before the search (the best starts it).
    pub random_trials: usize,
    /// The seed.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            period: 10.0,
            harmonics: 5,
            samples: 100,
            evaluations: 3000,
            random_trials: 20,
            seed: 1,
        }
    }
}

/// The search's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// The trajectory.
    pub trajectory: Fourier,
    /// Its stacked base regressor's condition number, over `samples` instants of a period.
    pub condition_number: f64,
    /// The median condition number of the random trajectories drawn first (same bounds).
    pub random_condition_number: f64,
    /// Cost evaluations spent.
    pub evaluations: usize,
}

/// The search's first steps, in the variables' units (the random points are drawn with a
/// standard deviation of one). On the Puma 560 with its motors, 3000 evaluations, seeds 1–3,
/// steps of 0.1, 0.3, 0.6 and 1 ended at condition numbers 37–46, 38–42, 37–39 and 39–42 in
/// a first version of the search, 37.6–41.9 for 0.6 in this one: the seed moves them as much
/// as the step.
const SEARCH_STEP: f64 = 0.6;

/// Instants per period at which the bounds are enforced while searching (per harmonic).
const BOUND_CHECKS_PER_HARMONIC: usize = 40;

/// The trajectory of the variables `theta` (2K per joint: place, share, sines 2..K, cosines
/// 2..K), scaled and placed within `bounds` checked at `checks` instants of a period.
fn trajectory(
    theta: &[f64],
    bounds: &Bounds,
    period: f64,
    harmonics: usize,
    checks: usize,
) -> Fourier {
    let n = bounds.ranges.len();
    let k = harmonics;
    let mut f = Fourier::at_rest(n, k, period);
    for j in 0..n {
        let v = &theta[j * 2 * k..(j + 1) * 2 * k];
        for l in 2..=k {
            f.sines[j][l - 1] = v[l];
            f.cosines[j][l - 1] = v[k + l - 1];
        }
    }
    f.come_to_rest();
    let extremes = f.extremes(checks);
    for (j, e) in extremes.iter().enumerate() {
        let v = &theta[j * 2 * k..(j + 1) * 2 * k];
        let (lo, hi) = bounds.ranges[j];
        let margin = (1.0 - MARGIN) / 2.0 * (hi - lo);
        let (lo, hi) = (lo + margin, hi - margin);
        let span = e.highest - e.lowest;
        let mut scale = f64::INFINITY;
        if span > 0.0 {
            scale = scale.min((hi - lo) / span);
        }
        if e.speed > 0.0 {
            scale = scale.min(MARGIN * bounds.speed[j] / e.speed);
        }
        if e.acceleration > 0.0 {
            scale = scale.min(MARGIN * bounds.acceleration[j] / e.acceleration);
        }
        if !scale.is_finite() {
            // A joint that does not move stays at the middle of its range.
            f.centres[j] = (lo + hi) / 2.0;
            continue;
        }
        let scale = scale * (0.25 + 0.75 * logistic(v[1]));
        for l in 0..k {
            f.sines[j][l] *= scale;
            f.cosines[j][l] *= scale;
        }
        let (low, high) = (scale * e.lowest, scale * e.highest);
        f.centres[j] = lo - low + logistic(v[0]) * ((hi - high) - (lo - low)).max(0.0);
    }
    f
}

fn logistic(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// The condition number of `model`'s base regressor stacked over `samples` instants of a
/// period of `f` (infinite if it is singular).
pub fn condition_number(model: &Identifiable, f: &Fourier, samples: usize) -> f64 {
    let (n, b) = (model.dof(), model.base_count());
    let mut evaluator = model.evaluator();
    let mut y = vec![0.0; n * b];
    let mut w = Mat::<f64>::zeros(samples * n, b);
    for (k, s) in f.samples(samples).iter().enumerate() {
        evaluator.evaluate(&s.q, &s.qd, &s.qdd, &mut y);
        for i in 0..n {
            for c in 0..b {
                w[(k * n + i, c)] = y[i * b + c];
            }
        }
    }
    // The singular values of the small triangular factor are those of the stack.
    let qr = w.qr();
    let r = qr.thin_R();
    let singular = match r.singular_values() {
        Ok(s) => s,
        Err(_) => return f64::INFINITY,
    };
    let c = singular[0] / singular[b - 1];
    if c.is_nan() { f64::INFINITY } else { c }
}

/// Checks the settings and bounds against `model`.
fn check(
    model: &Identifiable,
    bounds: &Bounds,
    settings: &Settings,
) -> Result<(), IdentificationError> {
    let bad = |m: String| Err(IdentificationError::Option(m));
    let n = model.dof();
    if settings.harmonics < 2 {
        return bad(format!(
            "--harmonics {}: one harmonic is spent on starting and ending at rest; accepted: 2 or more",
            settings.harmonics
        ));
    }
    if !(settings.period > 0.0 && settings.period.is_finite()) {
        return bad(format!(
            "--period {}: accepted: a positive number of seconds",
            settings.period
        ));
    }
    let rows = settings.samples * n;
    if rows <= model.base_count() {
        return bad(format!(
            "--samples {}: {rows} equations for {} base parameters; accepted: more than {}",
            settings.samples,
            model.base_count(),
            model.base_count().div_ceil(n)
        ));
    }
    for j in 0..n {
        let (lo, hi) = bounds.ranges[j];
        if !(lo < hi && lo.is_finite() && hi.is_finite()) {
            return bad(format!(
                "joint {}: range [{lo}, {hi}]; accepted: a finite range, lowest first",
                j + 1
            ));
        }
        for (what, v) in [
            ("--max-velocity", bounds.speed[j]),
            ("--max-acceleration", bounds.acceleration[j]),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(format!(
                    "{what}: joint {}: {v}; accepted: a positive number",
                    j + 1
                ));
            }
        }
    }
    Ok(())
}

/// Searches an exciting trajectory; see the module documentation.
pub fn excite(
    model: &Identifiable,
    bounds: &Bounds,
    settings: &Settings,
) -> Result<Excitation, IdentificationError> {
    check(model, bounds, settings)?;
    let (n, k) = (model.dof(), settings.harmonics);
    let checks = BOUND_CHECKS_PER_HARMONIC * k;
    let build = |theta: &[f64]| trajectory(theta, bounds, settings.period, k, checks);
    let cost = |theta: &[f64]| condition_number(model, &build(theta), settings.samples).ln();
    let mut gaussian = Gaussian::new(settings.seed);
    let mut random = Vec::new();
    let (mut best, mut best_cost) = (Vec::new(), f64::INFINITY);
    for _ in 0..settings.random_trials.max(1) {
        // A random point of the search space: a random trajectory within the bounds.
        let theta: Vec<f64> = (0..n * 2 * k).map(|_| gaussian.sample()).collect();
        let c = cost(&theta);
        random.push(c.exp());
        if c < best_cost {
            (best, best_cost) = (theta, c);
        }
    }
    random.sort_by(f64::total_cmp);
    let random_condition_number = random[random.len() / 2];
    let budget = settings.evaluations.saturating_sub(random.len());
    let found = search::minimise(cost, &best, best_cost, SEARCH_STEP, budget, &mut gaussian);
    let spent = random.len() + found.evaluations;
    let best = found.point;
    // The bounds, enforced on a fine grid for the result.
    let result = trajectory(&best, bounds, settings.period, k, 2000 * k);
    Ok(Excitation {
        condition_number: condition_number(model, &result, settings.samples),
        trajectory: result,
        random_condition_number,
        evaluations: spent,
    })
}

/// Writes `periods` periods of `f` sampled at `rate` Hz: `t, q1..qn, qd1..qdn, qdd1..qddn`,
/// after comment lines holding the coefficients.
pub fn write_trajectory<W: Write>(
    f: &Fourier,
    rate: f64,
    periods: usize,
    mut out: W,
) -> std::io::Result<usize> {
    let n = f.dof();
    writeln!(
        out,
        "# Fourier trajectory: period {} s, {} harmonics; q_j = c_j + sum_l (a_jl sin(l w t) + b_jl cos(l w t)), w = 2 pi / period",
        f.period,
        f.harmonics()
    )?;
    for j in 0..n {
        writeln!(
            out,
            "# joint {}: c = {:?}, a = {:?}, b = {:?}",
            j + 1,
            f.centres[j],
            f.sines[j],
            f.cosines[j]
        )?;
    }
    let mut header = vec!["t".to_string()];
    for prefix in ["q", "qd", "qdd"] {
        header.extend((1..=n).map(|j| format!("{prefix}{j}")));
    }
    writeln!(out, "{}", header.join(","))?;
    let count = (f.period * rate * periods as f64).round() as usize + 1;
    let mut line = String::new();
    for i in 0..count {
        let t = i as f64 / rate;
        let s = f.state(t);
        line.clear();
        line.push_str(&t.to_string());
        for v in s.q.iter().chain(&s.qd).chain(&s.qdd) {
            line.push(',');
            line.push_str(&v.to_string());
        }
        writeln!(out, "{line}")?;
    }
    Ok(count)
}
