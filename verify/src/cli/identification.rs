//! The identification commands: `excite`, `simulate`, `identify`.

use std::fs::File;
use std::io::{BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use dh_model::NumericModel;
use dh_verify::identification::excitation::{self, Bounds};
use dh_verify::identification::identify::{self, Settings};
use dh_verify::identification::simulate::{self, Noise, Torques};
use dh_verify::identification::{Identifiable, IdentificationError, estimates, plot};

/// Bad input: the message, exit 2.
fn fail(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("{e}");
    ExitCode::from(2)
}

fn model(spec: &Path) -> Result<Identifiable, ExitCode> {
    let spec = dh_model::ValidSpec::from_toml_file(spec).map_err(fail)?;
    Identifiable::new(&spec).map_err(fail)
}

/// A per-joint list: one value for every joint, or one per joint, comma-separated.
pub fn per_joint(option: &str, text: &str, dof: usize) -> Result<Vec<f64>, IdentificationError> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
    let bad = || {
        IdentificationError::Option(format!(
            "{option} {text}: accepted: one number for every joint, or {dof} comma-separated numbers, one per joint"
        ))
    };
    let values = values.map_err(|_| bad())?;
    match values.len() {
        1 => Ok(vec![values[0]; dof]),
        n if n == dof => Ok(values),
        _ => Err(bad()),
    }
}

/// `--joint-limits lo:hi,lo:hi,…`: one range per joint.
fn ranges(text: &str, dof: usize) -> Result<Vec<(f64, f64)>, IdentificationError> {
    let bad = |why: &str| {
        IdentificationError::Option(format!(
            "--joint-limits {text}: {why}; accepted: {dof} comma-separated ranges lowest:highest, such as -1.5:1.5"
        ))
    };
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != dof {
        return Err(bad(&format!("{} ranges for {dof} joints", parts.len())));
    }
    parts
        .iter()
        .map(|p| {
            let (lo, hi) = p
                .split_once(':')
                .ok_or_else(|| bad(&format!("`{p}` has no `:`")))?;
            let lo: f64 = lo
                .trim()
                .parse()
                .map_err(|_| bad(&format!("`{lo}` is not a number")))?;
            let hi: f64 = hi
                .trim()
                .parse()
                .map_err(|_| bad(&format!("`{hi}` is not a number")))?;
            Ok((lo, hi))
        })
        .collect()
}

/// The options of `excite`.
#[derive(clap::Args)]
pub struct ExciteOptions {
    /// The robot description (TOML).
    pub spec: PathBuf,
    /// Each joint's range, overriding the description's limits: `lo:hi,lo:hi,…`
    /// (default: the limits, or ±π for a revolute joint without).
    #[arg(long)]
    pub joint_limits: Option<String>,
    /// The period (s).
    #[arg(long, default_value_t = 10.0)]
    pub period: f64,
    /// Harmonics per joint (at least 2).
    #[arg(long, default_value_t = 5)]
    pub harmonics: usize,
    /// Largest joint speed: one value, or one per joint, comma-separated (rad/s or
    /// length units/s).
    #[arg(long, default_value = "2")]
    pub max_velocity: String,
    /// Largest joint acceleration: one value, or one per joint (rad/s² or length units/s²).
    #[arg(long, default_value = "6")]
    pub max_acceleration: String,
    /// Cost evaluations of the search, at most: it spends them a generation at a time
    /// (the random trajectories among them) and stops early once it has converged.
    #[arg(long, default_value_t = 3000)]
    pub evaluations: usize,
    /// Instants of a period the condition number is taken over.
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// Random trajectories drawn first (the median is reported, the best starts the search).
    #[arg(long, default_value_t = 20, value_parser = super::at_least_one)]
    pub random_trials: usize,
    /// The search's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The sampling rate of the file written (Hz).
    #[arg(long, default_value_t = 1000.0)]
    pub rate: f64,
    /// Periods written.
    #[arg(long, default_value_t = 1)]
    pub periods: usize,
    /// The trajectory file written: t, q1..qn, qd1..qdn, qdd1..qddn.
    #[arg(long)]
    pub out: PathBuf,
}

/// `excite`.
pub fn excite(o: ExciteOptions) -> ExitCode {
    let model = match model(&o.spec) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let n = model.dof();
    let settings = excitation::Settings {
        period: o.period,
        harmonics: o.harmonics,
        samples: o.samples,
        evaluations: o.evaluations,
        random_trials: o.random_trials,
        seed: o.seed,
    };
    let run = || -> Result<excitation::Excitation, IdentificationError> {
        let ranges = match &o.joint_limits {
            Some(text) => ranges(text, n)?,
            None => model
                .joint_ranges()
                .into_iter()
                .enumerate()
                .map(|(j, r)| {
                    r.ok_or_else(|| {
                        IdentificationError::Option(format!(
                            "joint {} is prismatic without limits: give its range with --joint-limits",
                            j + 1
                        ))
                    })
                })
                .collect::<Result<_, _>>()?,
        };
        let bounds = Bounds {
            ranges,
            speed: per_joint("--max-velocity", &o.max_velocity, n)?,
            acceleration: per_joint("--max-acceleration", &o.max_acceleration, n)?,
        };
        if !(o.rate > 0.0 && o.rate.is_finite()) || o.periods == 0 {
            return Err(IdentificationError::Option(format!(
                "--rate {} --periods {}: accepted: a positive rate (Hz) and at least one period",
                o.rate, o.periods
            )));
        }
        excitation::excite(&model, &bounds, &settings)
    };
    let found = match run() {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    let written = File::create(&o.out).and_then(|f| {
        let mut w = BufWriter::new(f);
        let count = excitation::write_trajectory(&found.trajectory, o.rate, o.periods, &mut w)?;
        w.flush()?;
        Ok(count)
    });
    match written {
        Ok(count) => {
            say!(
                "condition number of the stacked base regressor over one period: {:.4} ({} instants)",
                found.condition_number,
                settings.samples
            );
            say!(
                "random Fourier trajectories of the same bounds: median {:.4} over {} ({:.1}× worse)",
                found.random_condition_number,
                settings.random_trials,
                found.random_condition_number / found.condition_number
            );
            say!(
                "{} evaluations; wrote {} samples ({} s at {} Hz) to {}",
                found.evaluations,
                count,
                settings.period * o.periods as f64,
                o.rate,
                o.out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => fail(format!("--out {}: cannot write: {e}", o.out.display())),
    }
}

/// The options of `simulate`.
#[derive(clap::Args)]
pub struct SimulateOptions {
    /// The robot description (TOML).
    pub spec: PathBuf,
    /// The trajectory (t, q, qd, qdd columns, as `excite` writes).
    pub trajectory: PathBuf,
    /// Standard deviation of the position noise (rad or length units).
    #[arg(long, default_value_t = 0.0)]
    pub position_noise: f64,
    /// Standard deviation of the torque noise: one value, or one per joint.
    #[arg(long, default_value = "0")]
    pub torque_noise: String,
    /// The encoder's step: positions are logged as whole multiples of it.
    #[arg(long)]
    pub resolution: Option<f64>,
    /// The noise's seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Also write the trajectory's exact velocities and accelerations (qd, qdd columns).
    #[arg(long)]
    pub derivatives: bool,
    /// Torques from these base parameters (a file `identify --out` wrote) instead of the
    /// description's dynamics.
    #[arg(long)]
    pub parameters: Option<PathBuf>,
    /// The log written: t, q1..qn, tau1..taun.
    #[arg(long)]
    pub out: PathBuf,
}

/// `simulate`.
pub fn simulate(o: SimulateOptions) -> ExitCode {
    let model = match model(&o.spec) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let n = model.dof();
    let run = || -> Result<usize, IdentificationError> {
        let noise = Noise {
            position: o.position_noise,
            torque: per_joint("--torque-noise", &o.torque_noise, n)?,
            resolution: o.resolution,
            seed: o.seed,
        };
        if !(noise.position >= 0.0 && noise.position.is_finite())
            || noise.torque.iter().any(|s| !(*s >= 0.0 && s.is_finite()))
            || o.resolution.is_some_and(|r| !(r > 0.0 && r.is_finite()))
        {
            return Err(IdentificationError::Option(
                "--position-noise, --torque-noise, --resolution: accepted: standard deviations of 0 or more, a resolution above 0".into(),
            ));
        }
        let input = File::open(&o.trajectory).map_err(|e| {
            IdentificationError::Io(format!("{}: cannot open: {e}", o.trajectory.display()))
        })?;
        let out = File::create(&o.out).map_err(|e| {
            IdentificationError::Io(format!("--out {}: cannot write: {e}", o.out.display()))
        })?;
        let numeric = NumericModel::new(model.spec()).expect("a validated description");
        let beta;
        let torques = match &o.parameters {
            None => Torques::Description(&numeric),
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    IdentificationError::Io(format!("{}: cannot read: {e}", path.display()))
                })?;
                beta = estimates::from_toml(&model, &text, &path.display().to_string())?;
                Torques::BaseParameters(&model, &beta)
            }
        };
        let mut w = BufWriter::new(out);
        let count = simulate::simulate(
            &torques,
            n,
            BufReader::new(input),
            &o.trajectory.display().to_string(),
            &noise,
            o.derivatives,
            &mut w,
        )?;
        w.flush()
            .map_err(|e| IdentificationError::Io(format!("--out {}: {e}", o.out.display())))?;
        Ok(count)
    };
    match run() {
        Ok(count) => {
            say!("wrote {count} samples to {}", o.out.display());
            ExitCode::SUCCESS
        }
        Err(e) => fail(e),
    }
}

/// The options of `identify`.
#[derive(clap::Args)]
pub struct IdentifyOptions {
    /// The robot description (TOML): the model whose parameters are identified.
    pub spec: PathBuf,
    /// The log (CSV with a header).
    pub data: PathBuf,
    /// The cut-off of the low-pass filter before differentiating positions (Hz), when the
    /// log has no qd and qdd columns.
    #[arg(long, default_value_t = 10.0)]
    pub cutoff: f64,
    /// A joint with Coulomb friction gives no equation where its speed is below this
    /// (rad/s or length units/s): there the friction's sign is noise, and a real joint sticks.
    #[arg(long, default_value_t = 0.01)]
    pub min_speed: f64,
    /// Write the estimates here (TOML), for `simulate --parameters` and for
    /// `BaseParameters::inverse_dynamics_with`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Predict the torques of this second log with the estimates and report the error.
    #[arg(long)]
    pub validate: Option<PathBuf>,
    /// Write torques.svg and residuals.svg here (of the validation log, else of the log).
    #[arg(long)]
    pub plots: Option<PathBuf>,
}

/// `identify`.
pub fn identify(o: IdentifyOptions) -> ExitCode {
    let model = match model(&o.spec) {
        Ok(m) => m,
        Err(code) => return code,
    };
    if !(o.min_speed >= 0.0 && o.min_speed.is_finite()) {
        return fail(format!(
            "--min-speed {}: accepted: a speed of 0 or more",
            o.min_speed
        ));
    }
    let settings = Settings {
        cutoff: o.cutoff,
        min_speed: o.min_speed,
    };
    let found = match identify::identify(&model, &o.data, settings) {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    say_text!("{}", found.table(&model));
    if let Some(out) = &o.out {
        let percent: Vec<f64> = (0..model.base_count())
            .map(|b| found.fit.relative_sd_percent(b))
            .collect();
        let provenance = format!(
            "Base parameters of `{}`, identified by `dh-verify identify` from {}:\n{} samples, condition number {:.4}.",
            model.spec().name,
            found.file,
            found.samples,
            found.fit.condition_number
        );
        let text = estimates::to_toml(&model, &found.fit.estimate, &percent, &provenance);
        if let Err(e) = std::fs::write(out, text) {
            return fail(format!("--out {}: cannot write: {e}", out.display()));
        }
        say!("wrote the estimates to {}", out.display());
    }
    // The plots show the validation log, or without one the identification log itself.
    let predicted = o.validate.as_ref().or(o.plots.as_ref().map(|_| &o.data));
    if let Some(path) = predicted {
        let v = match identify::validate(&model, &found.fit.estimate, path, settings) {
            Ok(v) => v,
            Err(e) => return fail(e),
        };
        if o.validate.is_some() {
            say!("\nvalidation on {}: {} samples", v.file, v.samples);
            say!(
                "{:<6} {:>14} {:>14} {:>9} {:>9}",
                "joint",
                "error RMS",
                "torque RMS",
                "error %",
                "rows"
            );
            for j in 0..model.dof() {
                say!(
                    "tau{:<3} {:>14.6e} {:>14.6e} {:>9.4} {:>9}",
                    j + 1,
                    v.error_rms[j],
                    v.measured_rms[j],
                    100.0 * v.error_rms[j] / v.measured_rms[j],
                    v.rows[j]
                );
            }
        }
        if let Some(folder) = &o.plots {
            if let Err(e) = plot::validation_plots(&v, model.dof(), folder) {
                return fail(format!("--plots {}: {e}", folder.display()));
            }
            say!(
                "plots: {} and {}",
                folder.join("torques.svg").display(),
                folder.join("residuals.svg").display()
            );
        }
    }
    ExitCode::SUCCESS
}
