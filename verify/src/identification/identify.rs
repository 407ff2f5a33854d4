//! The whole identification: a log in, the weighted least-squares estimates of the base
//! parameters out, with their standard deviations, the regressor's conditioning, the
//! residuals, warnings for values no physical arm has, and the prediction of a second log.
//!
//! The log is read once, one line at a time. Samples go in batches to two threads, each
//! evaluating the base regressor and folding its rows into its own factor; the factors are
//! merged at the end ([`super::least_squares`]). Memory does not grow with the log's length.

use std::fmt::Write as _;
use std::fs::File;
use std::io::BufReader;
use std::path::Path;
use std::sync::mpsc::{Receiver, sync_channel};

use super::data::{DataError, Needs, Reader, Row};
use super::filter::{Differentiator, LowPass};
use super::least_squares::{Accumulator, Fit, FitError};
use super::{Identifiable, IdentificationError};

/// A base parameter whose part of the torques is below this share is rounding.
const ROUNDING_SHARE: f64 = 1e-12;

/// Samples handed to a worker at once.
const BATCH: usize = 512;
/// Threads that evaluate the regressor and fold its rows.
const WORKERS: usize = 2;

/// How the log is turned into states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The low-pass filter's cut-off (Hz), used when the log has no velocities and
    /// accelerations.
    pub cutoff: f64,
    /// A joint with Coulomb friction whose speed is below this (rad/s or length units/s)
    /// gives no equation at that sample: near rest, the friction's sign is decided by noise
    /// (and a real joint sticks), so the model does not hold there.
    pub min_speed: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            cutoff: 10.0,
            min_speed: 0.01,
        }
    }
}

/// How the states were obtained from a log.
#[derive(Debug, Clone, PartialEq)]
pub enum Derivatives {
    /// The log's own `qd` and `qdd` columns.
    Logged,
    /// Filtered and differentiated: the cut-off (Hz), the taps, the samples dropped at each end.
    Filtered {
        /// Cut-off (Hz).
        cutoff: f64,
        /// The filter's length.
        taps: usize,
        /// Samples dropped at each end of the log.
        dropped: usize,
    },
}

/// Reads `path` and calls `each` with every sample, its derivatives logged or filtered.
pub fn for_each_sample(
    path: &Path,
    dof: usize,
    settings: Settings,
    mut each: impl FnMut(&Row),
) -> Result<Derivatives, IdentificationError> {
    let file = path.display().to_string();
    let opened = File::open(path)
        .map_err(|e| IdentificationError::Io(format!("{file}: cannot open: {e}")))?;
    let mut reader = Reader::new(
        BufReader::with_capacity(1 << 20, opened),
        &file,
        dof,
        Needs::Measurements,
    )?;
    if !reader.ignored.is_empty() {
        eprintln!(
            "note: {file}: columns not used: {}",
            reader.ignored.join(", ")
        );
    }
    let mut row = Row::default();
    if reader.has_derivatives() {
        while reader.next_into(&mut row)? {
            each(&row);
        }
        return Ok(Derivatives::Logged);
    }
    // The sampling step from the first two samples; the filter needs the rate.
    let mut first = Row::default();
    if !reader.next_into(&mut first)? || !reader.next_into(&mut row)? {
        // Too short to filter: no samples, which the fit reports as too few.
        return Ok(Derivatives::Filtered {
            cutoff: settings.cutoff,
            taps: 0,
            dropped: 0,
        });
    }
    let step = row.t - first.t;
    let filter = LowPass::new(settings.cutoff, 1.0 / step)
        .map_err(|m| IdentificationError::Option(format!("--cutoff: {m}")))?;
    let taps = filter.len();
    let mut diff = Differentiator::new(filter, dof, step);
    let dropped = diff.edge();
    let mut push = |row: &Row, diff: &mut Differentiator| -> Result<(), DataError> {
        let out = diff
            .push(row.line, row.t, &row.q, &row.tau)
            .map_err(|message| DataError {
                file: file.clone(),
                line: Some(row.line),
                message,
            })?;
        if let Some(smoothed) = out {
            each(&smoothed);
        }
        Ok(())
    };
    push(&first, &mut diff)?;
    push(&row, &mut diff)?;
    while reader.next_into(&mut row)? {
        push(&row, &mut diff)?;
    }
    Ok(Derivatives::Filtered {
        cutoff: settings.cutoff,
        taps,
        dropped,
    })
}

/// An identification's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// The file identified from.
    pub file: String,
    /// Samples read (after the filter's edges).
    pub samples: usize,
    /// The fit.
    pub fit: Fit,
    /// Where the velocities and accelerations came from.
    pub derivatives: Derivatives,
}

/// A worker: evaluates the regressor of each sample of its batches and folds the rows.
fn work(model: &Identifiable, min_speed: f64, batches: Receiver<Vec<f64>>) -> Accumulator {
    let (n, b) = (model.dof(), model.base_count());
    let coulomb: Vec<bool> = (0..n).map(|j| model.has_coulomb(j)).collect();
    let mut evaluator = model.evaluator();
    let mut acc = Accumulator::new(n, b);
    let mut regressor = vec![0.0; n * b];
    for batch in batches {
        for s in batch.chunks_exact(4 * n) {
            let (q, rest) = s.split_at(n);
            let (qd, rest) = rest.split_at(n);
            let (qdd, tau) = rest.split_at(n);
            evaluator.evaluate(q, qd, qdd, &mut regressor);
            acc.push_rows(&regressor, tau, |j| !coulomb[j] || qd[j].abs() >= min_speed);
        }
    }
    acc
}

/// Identifies `model`'s base parameters from the log at `path`.
pub fn identify(
    model: &Identifiable,
    path: &Path,
    settings: Settings,
) -> Result<Identification, IdentificationError> {
    let file = path.display().to_string();
    let n = model.dof();
    let (derivatives, accumulators) = std::thread::scope(|scope| {
        let mut senders = Vec::new();
        let mut workers = Vec::new();
        for _ in 0..WORKERS {
            let (send, receive) = sync_channel::<Vec<f64>>(4);
            senders.push(send);
            workers.push(scope.spawn(move || work(model, settings.min_speed, receive)));
        }
        let mut batch = Vec::with_capacity(BATCH * 4 * n);
        let mut next = 0;
        let mut samples = 0usize;
        let read = for_each_sample(path, n, settings, |s| {
            samples += 1;
            batch.extend_from_slice(&s.q);
            batch.extend_from_slice(&s.qd);
            batch.extend_from_slice(&s.qdd);
            batch.extend_from_slice(&s.tau);
            if batch.len() == BATCH * 4 * n {
                let full = std::mem::replace(&mut batch, Vec::with_capacity(BATCH * 4 * n));
                senders[next]
                    .send(full)
                    .expect("a worker runs until its sender is dropped");
                next = (next + 1) % WORKERS;
            }
        });
        if !batch.is_empty() {
            senders[next]
                .send(batch)
                .expect("a worker runs until its sender is dropped");
        }
        drop(senders);
        let accumulators: Vec<Accumulator> = workers
            .into_iter()
            .map(|w| w.join().expect("a worker does not panic"))
            .collect();
        (read.map(|d| (d, samples)), accumulators)
    });
    let (derivatives, samples) = derivatives?;
    let mut total = Accumulator::new(n, model.base_count());
    for acc in accumulators {
        total.merge(acc);
    }
    let fit = total.fit().map_err(|e| match e {
        FitError::TooFewSamples { rows, base } => IdentificationError::TooFewSamples {
            file: file.clone(),
            rows,
            base,
        },
        FitError::RankDeficient {
            condition_number,
            direction,
        } => IdentificationError::RankDeficient {
            file: file.clone(),
            condition_number,
            direction: direction
                .iter()
                .map(|&(k, w)| format!("{} ({w:+.2})", model.names()[k]))
                .collect(),
        },
    })?;
    Ok(Identification {
        file,
        samples,
        fit,
        derivatives,
    })
}

impl Identification {
    /// The report: the conditions of the fit, a table of every base parameter (name,
    /// estimate, %σ, the description's value, expression), the residuals, and warnings.
    pub fn table(&self, model: &Identifiable) -> String {
        let fit = &self.fit;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "identified the {} base parameters of `{}` from {}: {} samples of {} joints",
            model.base_count(),
            model.spec().name,
            self.file,
            self.samples,
            model.dof()
        );
        let left_out: Vec<String> = fit
            .rows
            .iter()
            .enumerate()
            .filter(|&(_, &m)| m < self.samples)
            .map(|(j, &m)| format!("joint {} {}", j + 1, self.samples - m))
            .collect();
        if !left_out.is_empty() {
            let _ = writeln!(
                out,
                "rows left out near zero speed (Coulomb friction's sign is unreliable there): {}",
                left_out.join(", ")
            );
        }
        match &self.derivatives {
            Derivatives::Logged => {
                let _ = writeln!(out, "velocities and accelerations: the log's own columns");
            }
            Derivatives::Filtered {
                cutoff,
                taps,
                dropped,
            } => {
                let _ = writeln!(
                    out,
                    "velocities and accelerations: zero-phase low-pass at {cutoff} Hz ({taps} taps), central differences; {dropped} samples dropped at each end"
                );
            }
        }
        let _ = writeln!(
            out,
            "condition number of the stacked base regressor: {:.4}",
            fit.condition_number
        );
        let noise: Vec<String> = fit.noise.iter().map(|s| format!("{s:.4e}")).collect();
        if fit.weighted {
            let _ = writeln!(
                out,
                "weighted least squares, each joint by its noise level: {}",
                noise.join(", ")
            );
        } else {
            let _ = writeln!(
                out,
                "ordinary least squares: the residuals are at rounding level ({})",
                noise.join(", ")
            );
        }
        let _ = writeln!(out);
        let width = model
            .names()
            .iter()
            .map(String::len)
            .max()
            .unwrap_or(4)
            .max(4);
        let _ = writeln!(
            out,
            "{:<width$}  {:>14}  {:>10}  {:>14}  expression",
            "name", "estimate", "%σ", "description"
        );
        for b in 0..model.base_count() {
            let _ = writeln!(
                out,
                "{:<width$}  {:>14.6e}  {:>10.4}  {:>14.6e}  {}",
                model.names()[b],
                fit.estimate[b],
                fit.relative_sd_percent(b),
                model.spec_values()[b],
                model.expressions()[b]
            );
        }
        let _ = writeln!(out);
        let rms: Vec<String> = fit
            .residual_rms
            .iter()
            .enumerate()
            .map(|(j, r)| format!("tau{} {r:.4e}", j + 1))
            .collect();
        let _ = writeln!(out, "residual RMS per joint: {}", rms.join(", "));
        for w in self.warnings(model) {
            let _ = writeln!(out, "warning: {w}");
        }
        out
    }

    /// Estimates no physical arm could have: a value more than three standard deviations
    /// below zero of a base parameter that is a positive sum of masses, armatures, friction
    /// coefficients and diagonal inertias. An estimate negative within its uncertainty, or
    /// whose part of the torques is at rounding level (a parameter that is zero, fitted to
    /// noise-free data), is not one.
    pub fn warnings(&self, model: &Identifiable) -> Vec<String> {
        (0..model.base_count())
            .filter(|&b| {
                model.must_be_nonnegative(b)
                    && self.fit.estimate[b] + 3.0 * self.fit.standard_deviation[b] < 0.0
                    && self.fit.torque_share[b] > ROUNDING_SHARE
            })
            .map(|b| {
                format!(
                    "{} = {} is estimated {:.4e} (%σ {:.3}), but it is a sum of quantities no physical arm has negative (masses, armatures, friction coefficients, inertias' diagonal): the data or the model are wrong here",
                    model.names()[b],
                    model.expressions()[b],
                    self.fit.estimate[b],
                    self.fit.relative_sd_percent(b)
                )
            })
            .collect()
    }
}

/// Torques predicted along a second log, against the logged ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    /// The file.
    pub file: String,
    /// Samples read.
    pub samples: usize,
    /// Per joint: rows compared (those near zero speed are left out, as in the fit).
    pub rows: Vec<usize>,
    /// Per joint: RMS of measured minus predicted.
    pub error_rms: Vec<f64>,
    /// Per joint: RMS of the measured torque.
    pub measured_rms: Vec<f64>,
    /// Up to [`PLOTTED`] evenly spread samples, for the plots.
    pub points: Vec<Point>,
}

/// One sample of a validation, kept for the plots.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Time (s).
    pub t: f64,
    /// The logged torques.
    pub measured: Vec<f64>,
    /// The predicted torques.
    pub predicted: Vec<f64>,
}

/// Samples a validation keeps for its plots.
pub const PLOTTED: usize = 4000;

/// Predicts the torques of the log at `path` with base parameters `estimate`.
pub fn validate(
    model: &Identifiable,
    estimate: &[f64],
    path: &Path,
    settings: Settings,
) -> Result<Validation, IdentificationError> {
    let (n, b) = (model.dof(), model.base_count());
    let mut evaluator = model.evaluator();
    let mut regressor = vec![0.0; n * b];
    let mut error = vec![0.0; n];
    let mut measured = vec![0.0; n];
    let mut rows = vec![0usize; n];
    let mut samples = 0usize;
    let coulomb: Vec<bool> = (0..n).map(|j| model.has_coulomb(j)).collect();
    let mut all_points = Vec::new();
    let mut every = 1usize;
    for_each_sample(path, n, settings, |s| {
        evaluator.evaluate(&s.q, &s.qd, &s.qdd, &mut regressor);
        let predicted: Vec<f64> = (0..n)
            .map(|j| (0..b).map(|k| regressor[j * b + k] * estimate[k]).sum())
            .collect();
        for j in 0..n {
            if coulomb[j] && s.qd[j].abs() < settings.min_speed {
                continue;
            }
            error[j] += (s.tau[j] - predicted[j]).powi(2);
            measured[j] += s.tau[j].powi(2);
            rows[j] += 1;
        }
        if samples.is_multiple_of(every) {
            all_points.push(Point {
                t: s.t,
                measured: s.tau.clone(),
                predicted,
            });
            // Keep the memory bounded: halve the points kept whenever they double.
            if all_points.len() == 2 * PLOTTED {
                let kept = std::mem::take(&mut all_points);
                all_points = kept.into_iter().step_by(2).collect();
                every *= 2;
            }
        }
        samples += 1;
    })?;
    let rms = |v: Vec<f64>| {
        v.into_iter()
            .zip(&rows)
            .map(|(x, &m)| (x / m.max(1) as f64).sqrt())
            .collect()
    };
    Ok(Validation {
        file: path.display().to_string(),
        samples,
        rows: rows.clone(),
        error_rms: rms(error),
        measured_rms: rms(measured),
        points: all_points,
    })
}
