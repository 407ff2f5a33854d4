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
pub struct ExciteOptions {
    /// The description.
    pub spec: PathBuf,
    /// Per-joint ranges overriding the description's limits.
    pub joint_limits: Option<String>,
    /// Per-joint speed bounds.
    pub max_velocity: String,
    /// Per-joint acceleration bounds.
    pub max_acceleration: String,
    /// The search's settings.
    pub settings: excitation::Settings,
    /// The sampling rate of the file written (Hz).
    pub rate: f64,
    /// Periods written.
    pub periods: usize,
    /// The file written.
    pub out: PathBuf,
}

/// `excite`.
pub fn excite(o: ExciteOptions) -> ExitCode {
    let model = match model(&o.spec) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let n = model.dof();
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
        excitation::excite(&model, &bounds, &o.settings)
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
            println!(
                "condition number of the stacked base regressor over one period: {:.4} ({} instants)",
                found.condition_number, o.settings.samples
            );
            println!(
                "random Fourier trajectories of the same bounds: median {:.4} over {} ({:.1}× worse)",
                found.random_condition_number,
                o.settings.random_trials,
                found.random_condition_number / found.condition_number
            );
            println!(
                "{} evaluations; wrote {} samples ({} s at {} Hz) to {}",
                found.evaluations,
                count,
                o.settings.period * o.periods as f64,
                o.rate,
                o.out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => fail(format!("--out {}: cannot write: {e}", o.out.display())),
    }
}

/// The options of `simulate`.
pub struct SimulateOptions {
    /// The description.
    pub spec: PathBuf,
    /// The trajectory.
    pub trajectory: PathBuf,
    /// Position noise (standard deviation).
    pub position_noise: f64,
    /// Torque noise, per joint.
    pub torque_noise: String,
    /// The encoder's step.
    pub resolution: Option<f64>,
    /// The seed.
    pub seed: u64,
    /// Write the exact velocities and accelerations too.
    pub derivatives: bool,
    /// Base parameters to simulate with instead of the description's dynamics.
    pub parameters: Option<PathBuf>,
    /// The file written.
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
            println!("wrote {count} samples to {}", o.out.display());
            ExitCode::SUCCESS
        }
        Err(e) => fail(e),
    }
}

/// The options of `identify`.
pub struct IdentifyOptions {
    /// The description.
    pub spec: PathBuf,
    /// The log.
    pub data: PathBuf,
    /// The filter's cut-off (Hz).
    pub cutoff: f64,
    /// The speed below which a joint with Coulomb friction gives no equation.
    pub min_speed: f64,
    /// Where the estimates go.
    pub out: Option<PathBuf>,
    /// A second log to predict.
    pub validate: Option<PathBuf>,
    /// Where the plots go (of the validation log, else of the identification log).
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
    print!("{}", found.table(&model));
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
        println!("wrote the estimates to {}", out.display());
    }
    // The plots show the validation log, or without one the identification log itself.
    let predicted = o.validate.as_ref().or(o.plots.as_ref().map(|_| &o.data));
    if let Some(path) = predicted {
        let v = match identify::validate(&model, &found.fit.estimate, path, settings) {
            Ok(v) => v,
            Err(e) => return fail(e),
        };
        if o.validate.is_some() {
            println!("\nvalidation on {}: {} samples", v.file, v.samples);
            println!(
                "{:<6} {:>14} {:>14} {:>9} {:>9}",
                "joint", "error RMS", "torque RMS", "error %", "rows"
            );
            for j in 0..model.dof() {
                println!(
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
            println!(
                "plots: {} and {}",
                folder.join("torques.svg").display(),
                folder.join("residuals.svg").display()
            );
        }
    }
    ExitCode::SUCCESS
}
