//! `dh-verify`: the dhrobot command line. With no arguments it runs `report`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};

/// `println!` to standard output, ending the program quietly where the reader has gone
/// (`dh-verify expand … | head`): a closed pipe is the reader's choice, not an error, and
/// `println!` would panic on it.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($arg)*) {
            $crate::stdout_failed(e)
        }
    }};
}

/// `print!` as [`say!`] is `println!`.
macro_rules! say_text {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = write!(std::io::stdout(), $($arg)*) {
            $crate::stdout_failed(e)
        }
    }};
}

/// Where writing to standard output failed: exit 0 when the reader closed the pipe (as
/// `head` does once it has its lines), 2 with the reason otherwise (a full disk, say).
fn stdout_failed(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    eprintln!("cannot write to standard output: {e}");
    std::process::exit(2)
}

#[path = "cli/identification.rs"]
mod identification;
use dh_codegen::SymbolicModel;
use dh_generated::{
    Panda, Paper2R, Paper2RPointMass, Planar3R, Puma560, Puma560Motors, Stanford, TwoLink,
};
use dh_model::{BaseParameters, NumericModel, RobotSpec, ValidSpec};
use dh_verify::properties::{Compiled, Dynamics, Report, check_degenerate_state, check_state};
use dh_verify::states::{LARGE_ANGLE_EVERY, LARGE_ANGLE_TURNS, States};
use indicatif::{ProgressBar, ProgressStyle};

/// Check robot kinematics and dynamics generated from Denavit-Hartenberg tables, against an
/// independent Newton-Euler model, a finite-difference Lagrangian and the physics' invariants.
///
/// Run with no command to check every bundled robot and reproduce the paper (`report`).
#[derive(Parser)]
#[command(name = "dh-verify", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Check every bundled robot's generated code on random states, reproduce the paper into
    /// target/dh-report/, print a summary; exit 0 only if everything holds.
    Report {
        /// Random states per robot (at least 1).
        #[arg(long, default_value_t = 2000, value_parser = at_least_one)]
        cases: usize,
        /// Where the paper's reproduction goes.
        #[arg(long, default_value = "target/dh-report")]
        out: PathBuf,
    },
    /// Check any spec's symbolic model against the numeric reference, no compilation needed:
    /// exit 0 if every property holds at every state, 1 if not, 2 if the spec is invalid.
    Check {
        /// The robot description (TOML).
        spec: PathBuf,
        /// Random states to check (at least 1).
        #[arg(long, default_value_t = 500, value_parser = at_least_one)]
        cases: usize,
    },
    /// Print the formatted Rust that `#[derive(DhRobot)]` emits for a spec file.
    Expand {
        /// The robot description (TOML).
        spec: PathBuf,
        /// The type the impl is for.
        #[arg(long, default_value = "Robot")]
        type_name: String,
        /// Print how long the derivation and formatting took to stderr.
        #[arg(long)]
        timing: bool,
    },
    /// Operation counts (add, mul, div, sqrt, sin/cos) of every emitted function.
    Ops {
        /// The robot description (TOML).
        spec: PathBuf,
        /// Print JSON: {"<function>": {"add": n, "mul": n, "div": n, "sqrt": n, "trig": n}, ...}.
        #[arg(long)]
        json: bool,
    },
    /// Write an exciting trajectory for identification: a Fourier series per joint, at rest at
    /// the start and end, its coefficients searched to make the stacked base regressor well
    /// conditioned within the joint ranges and the velocity and acceleration bounds.
    Excite(identification::ExciteOptions),
    /// Simulate the log of an arm along a trajectory: inverse dynamics with rotors and
    /// friction (or identified base parameters), with seeded noise and encoder steps.
    Simulate(identification::SimulateOptions),
    /// Identify the base parameters from a log (t, q1..qn, tau1..taun; qd, qdd optional) by
    /// weighted least squares, with each one's relative standard deviation.
    Identify(identification::IdentifyOptions),
    /// A URDF's serial chain as a DH spec (TOML) with base and tool: the chain from the root
    /// to the tip, other joints locked at 0 and lumped, the joint variables the URDF's.
    Import {
        /// The URDF file.
        urdf: PathBuf,
        /// The chain's last link (default: the URDF's one leaf).
        #[arg(long)]
        tip: Option<String>,
        /// The table's convention: modified (proximal, Craig) or standard (distal).
        #[arg(long, default_value = "modified", value_parser = convention)]
        convention: dh_model::Convention,
        /// Gravity in the URDF's root frame, m/s², as x,y,z.
        #[arg(long, default_value = "0,0,-9.81", value_parser = three_numbers)]
        gravity: [f64; 3],
        /// Where the TOML goes; standard output without it.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Inverse kinematics of any spec (through the symbolic model's evaluator): joint values,
    /// within the limits, that put the tool at a position or pose; exit 0 solved, 1 no
    /// solution (the reason is printed), 2 bad input.
    Ik {
        /// The robot description (TOML).
        spec: PathBuf,
        /// The target in the world frame: x,y,z (m; position only) or x,y,z,roll,pitch,yaw (m,
        /// rad; URDF's fixed-axis angles).
        #[arg(long, value_parser = pose_numbers, allow_hyphen_values = true)]
        pose: PoseArg,
        /// The first guess, one value per joint (default: all zero).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        from: Option<Vec<f64>>,
        /// Position tolerance (m) and orientation tolerance (rad).
        #[arg(long, default_value_t = 1e-10)]
        tolerance: f64,
        /// Every branch of the generated closed form instead (a pose for a six-joint arm, a
        /// position for a planar two-link one); `--from` and `--tolerance` do not apply.
        #[arg(long)]
        closed_form: bool,
    },
    /// Reproduce the paper's experiments and its audit: SVG plots and report.md in DIR.
    Paper {
        /// The output folder.
        #[arg(long, default_value = "target/dh-report")]
        out: PathBuf,
    },
}

/// `--cases`: a number of states to check, of which there must be one at least, or a check
/// that checked nothing would say that all holds.
fn at_least_one(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) => Err("0 states would check nothing; accepted: 1 or more".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!(
            "{e}; accepted: a whole number of states, 1 or more"
        )),
    }
}

/// `--pose`'s numbers: a position, or a position and roll, pitch, yaw.
#[derive(Debug, Clone)]
struct PoseArg(Vec<f64>);

/// `--pose`: 3 or 6 finite numbers separated by commas.
fn pose_numbers(text: &str) -> Result<PoseArg, String> {
    let parts: Result<Vec<f64>, _> = text.split(',').map(|p| p.trim().parse::<f64>()).collect();
    match parts {
        Ok(v) if (v.len() == 3 || v.len() == 6) && v.iter().all(|x| x.is_finite()) => {
            Ok(PoseArg(v))
        }
        _ => Err(format!(
            "`{text}` is not a position or a pose; accepted: x,y,z (m) or x,y,z,roll,pitch,yaw (m, rad)"
        )),
    }
}

/// The symbolic model as inverse kinematics sees it, for a spec of `N` joints.
struct Evaluated<'a>(&'a SymbolicModel, &'a RobotSpec);

impl<const N: usize> dh_model::ik::Kinematics<N> for Evaluated<'_> {
    fn spec(&self) -> RobotSpec {
        self.1.clone()
    }
    fn pose_and_jacobian(
        &self,
        q: &dh_model::nalgebra::SVector<f64, N>,
    ) -> (
        dh_model::nalgebra::Matrix4<f64>,
        dh_model::nalgebra::SMatrix<f64, 6, N>,
    ) {
        let (t, j) = self.0.forward_kinematics_and_jacobian(q.as_slice());
        (
            t,
            dh_model::nalgebra::SMatrix::<f64, 6, N>::from_column_slice(j.as_slice()),
        )
    }
}

/// The most joints `ik` on the command line takes: the solver is compiled per joint count.
const IK_MAX_JOINTS: usize = 12;

/// `ik`: solves for `N` joints and prints the joint values.
fn ik_solve<const N: usize>(
    model: &SymbolicModel,
    spec: &RobotSpec,
    target: &dh_model::ik::IkTarget,
    from: &[f64],
    options: &dh_model::ik::IkOptions,
) -> ExitCode {
    let initial = dh_model::nalgebra::SVector::<f64, N>::from_column_slice(from);
    match dh_model::ik::solve(&Evaluated(model, spec), target, &initial, options) {
        Ok(s) => {
            let q: Vec<String> = s.q.iter().map(|v| format!("{v:?}")).collect();
            say!("q = [{}]", q.join(", "));
            say!(
                "position error {:e} m, orientation error {:e} rad, {} iterations, start {}",
                s.position_error,
                s.orientation_error,
                s.iterations,
                s.start
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{}: no solution: {e}", spec.name);
            ExitCode::from(1)
        }
    }
}

/// The pose `--pose x,y,z,roll,pitch,yaw` names (m, rad; URDF's fixed-axis angles).
fn pose_of(xyz: [f64; 3], rpy: [f64; 3]) -> dh_model::nalgebra::Matrix4<f64> {
    dh_model::Placement {
        xyz: xyz.into(),
        rpy: rpy.into(),
    }
    .transform()
}

/// `dh-verify ik --closed-form`: every branch, one line each; exit 1 if none reaches, 2 if the
/// arm has no closed form or the target is not the kind its closed form takes.
fn ik_closed_form(spec: &ValidSpec, path: &std::path::Path, target: &[f64]) -> ExitCode {
    let model = SymbolicModel::new(spec).expect("a valid spec");
    let Some(structure) = model.generated().closed_form_structure() else {
        eprintln!(
            "{}: no closed form: the structures solved in closed form are two revolute joints with parallel axes, and six revolute joints with a spherical wrist or three parallel axes (docs/guide.md); without --closed-form the numeric solver takes any arm",
            path.display()
        );
        return ExitCode::from(2);
    };
    let branches = match (structure, target) {
        (dh_codegen::Structure::PlanarTwoLink, [x, y, z]) => {
            model.closed_form_position_ik(&[*x, *y, *z].into())
        }
        (dh_codegen::Structure::PlanarTwoLink, _) => {
            eprintln!(
                "--pose: the closed form of a planar two-link arm takes a position; accepted: x,y,z (m)"
            );
            return ExitCode::from(2);
        }
        (_, [x, y, z, roll, pitch, yaw]) => model.closed_form_ik(
            &pose_of([*x, *y, *z], [*roll, *pitch, *yaw]),
        ),
        _ => {
            eprintln!(
                "--pose: the closed form of a six-joint arm takes a pose; accepted: x,y,z,roll,pitch,yaw (m, rad)"
            );
            return ExitCode::from(2);
        }
    }
    .expect("the structure's closed form is derived");
    say!("{}", structure.describe());
    if branches.is_empty() {
        eprintln!(
            "{}: no branch reaches the target (out of reach, or singular: the numeric solver takes singular poses)",
            spec.name
        );
        return ExitCode::from(1);
    }
    for (k, q) in branches {
        let q: Vec<String> = q.iter().map(|v| format!("{v:?}")).collect();
        say!("branch {k}: q = [{}]", q.join(", "));
    }
    ExitCode::SUCCESS
}

/// `--convention`: `modified` or `standard`.
fn convention(text: &str) -> Result<dh_model::Convention, String> {
    match text {
        "modified" => Ok(dh_model::Convention::Modified),
        "standard" => Ok(dh_model::Convention::Standard),
        other => Err(format!(
            "`{other}` is not a convention; accepted: modified (proximal, Craig), standard (distal)"
        )),
    }
}

/// `--gravity`: three finite numbers separated by commas.
fn three_numbers(text: &str) -> Result<[f64; 3], String> {
    let parts: Vec<Result<f64, _>> = text.split(',').map(|p| p.trim().parse::<f64>()).collect();
    match parts.as_slice() {
        [Ok(x), Ok(y), Ok(z)] if [x, y, z].iter().all(|v| v.is_finite()) => Ok([*x, *y, *z]),
        _ => Err(format!(
            "`{text}` is not three numbers; accepted: x,y,z in m/s², e.g. 0,0,-9.81"
        )),
    }
}

/// `import`: the URDF's chain as TOML, to `out` or standard output; exit 2 on bad input.
fn import(urdf: &Path, options: &dh_urdf::ImportOptions, out: Option<&Path>) -> ExitCode {
    let imported = match dh_urdf::import_file(urdf, options) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("{}: {e}", urdf.display());
            return ExitCode::from(2);
        }
    };
    for note in &imported.notes {
        eprintln!("note: {}: {note}", urdf.display());
    }
    let text = imported.to_toml();
    match out {
        Some(path) => match std::fs::write(path, &text) {
            Ok(()) => {
                eprintln!(
                    "wrote {} ({} joints: {})",
                    path.display(),
                    imported.spec.dof(),
                    imported
                        .rows
                        .iter()
                        .map(|r| r.joint.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("--out {}: cannot write it ({e})", path.display());
                ExitCode::from(2)
            }
        },
        None => {
            say_text!("{text}");
            ExitCode::SUCCESS
        }
    }
}

/// `--out`: the folder exists or can be made, and a file can be written in it. Checked before
/// any work, so that a bad folder is bad input (exit 2) found at once, not after every check.
fn writable_folder(out: &Path) -> Result<(), ExitCode> {
    let probe = out.join(".dh-verify-write-probe");
    std::fs::create_dir_all(out)
        .and_then(|()| std::fs::write(&probe, b""))
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| {
            eprintln!(
                "--out {}: cannot write there ({e}); accepted: a folder that exists or can be created, and can be written",
                out.display()
            );
            ExitCode::from(2)
        })
}

fn load(path: &Path) -> Result<ValidSpec, ExitCode> {
    ValidSpec::from_toml_file(path).map_err(|e| {
        eprintln!("{e}");
        ExitCode::from(2)
    })
}

fn progress(len: usize, label: &str) -> ProgressBar {
    let bar = ProgressBar::new(len as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix:>20} [{bar:30}] {pos}/{len} {msg}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix(label.to_string());
    // Shown only if the work lasts longer than a second.
    bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    bar
}

/// The outcome of checking one model on many states.
struct Outcome {
    name: String,
    dof: usize,
    states: usize,
    properties: usize,
    failures: Vec<String>,
    elapsed: Duration,
}

/// Checks `model` on `cases` states; its progress bar shows once the command has run for more
/// than a second (`since` is when it started).
fn check_model(
    name: &str,
    model: &dyn Dynamics,
    spec: &RobotSpec,
    cases: usize,
    since: Instant,
) -> Outcome {
    let numeric = NumericModel::new(spec).expect("a validated spec");
    // A legal but degenerate model is explained once; the properties that still apply are
    // checked, and it is not a failure.
    let degeneracy = numeric.degeneracy();
    if let Some(d) = degeneracy {
        eprintln!("note: {name}: {d}");
    }
    let check = if degeneracy.is_some() {
        check_degenerate_state
    } else {
        check_state
    };
    let mut states = States(0x2545_F491_4F6C_DD1D);
    let start = Instant::now();
    let bar = progress(cases, name);
    // Off a terminal (a CI log, a pipe) the bar never shows: a line says what runs instead.
    if !std::io::stderr().is_terminal() {
        eprintln!("checking {name}: {cases} states");
    }
    let mut properties = 0;
    let mut failures = Vec::new();
    for k in 0..cases {
        if since.elapsed() > Duration::from_secs(1) && bar.is_hidden() {
            bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        }
        let [q, qd, qdd] = if k % LARGE_ANGLE_EVERY == LARGE_ANGLE_EVERY - 1 {
            states.state_with_turns(spec, LARGE_ANGLE_TURNS)
        } else {
            states.state(spec)
        };
        let r: Report = check(model, &numeric, &q, &qd, &qdd);
        properties = properties.max(r.checked);
        for (property, message) in r.failures {
            if failures.len() < 5 {
                failures.push(format!(
                    "state {k} (q = {q:?}, qd = {qd:?}, qdd = {qdd:?}): {property}: {message}"
                ));
            }
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    Outcome {
        name: name.to_string(),
        dof: spec.dof(),
        states: cases,
        properties,
        failures,
        elapsed: start.elapsed(),
    }
}

fn compiled<const N: usize, const P: usize, const B: usize, R: BaseParameters<N, P, B>>(
    robot: R,
    cases: usize,
    since: Instant,
) -> Outcome {
    let spec = robot.spec();
    check_model(R::NAME, &Compiled::<R, N, P, B>(robot), &spec, cases, since)
}

fn print_outcomes(outcomes: &[Outcome]) -> bool {
    say!(
        "{:<22} {:>3} {:>7} {:>11} {:>9}  result",
        "robot",
        "dof",
        "states",
        "properties",
        "time"
    );
    let mut ok = true;
    for o in outcomes {
        let pass = o.failures.is_empty();
        ok &= pass;
        say!(
            "{:<22} {:>3} {:>7} {:>11} {:>8.2}s  {}",
            o.name,
            o.dof,
            o.states,
            o.properties,
            o.elapsed.as_secs_f64(),
            if pass { "all hold" } else { "FAILED" }
        );
        for f in &o.failures {
            say!("    {f}");
        }
    }
    ok
}

fn paper(out: &Path) -> Result<bool, ExitCode> {
    match dh_verify::reproduce::write_report(out) {
        Ok(summary) => {
            say!(
                "\nThe paper (Biswal, Samnam, Mohanty 2020), reproduced into {}:",
                out.display()
            );
            for line in &summary.lines {
                say!("  {line}");
            }
            say!(
                "  {} of {} audited claims fail; details and numbers in {}",
                summary.failing_claims,
                summary.claims,
                out.join("report.md").display()
            );
            Ok(true)
        }
        Err(e) => {
            eprintln!("cannot write the paper's reproduction: {e}");
            Err(ExitCode::from(1))
        }
    }
}

fn report(cases: usize, out: &Path) -> ExitCode {
    if let Err(code) = writable_folder(out) {
        return code;
    }
    let since = Instant::now();
    say!("Checking every bundled robot's generated code on {cases} random states each:\n");
    let outcomes = vec![
        compiled(Paper2R, cases, since),
        compiled(Paper2RPointMass, cases, since),
        compiled(TwoLink, cases, since),
        compiled(Planar3R, cases, since),
        compiled(Puma560, cases, since),
        compiled(Puma560Motors, cases, since),
        compiled(Stanford, cases, since),
        compiled(Panda, cases, since),
    ];
    let ok = print_outcomes(&outcomes);
    match paper(out) {
        Ok(_) if ok => ExitCode::SUCCESS,
        Ok(_) => ExitCode::from(1),
        Err(code) => code,
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command.unwrap_or(Command::Report {
        cases: 2000,
        out: PathBuf::from("target/dh-report"),
    }) {
        Command::Report { cases, out } => report(cases, &out),
        Command::Check { spec: path, cases } => {
            let spec = match load(&path) {
                Ok(s) => s,
                Err(code) => return code,
            };
            let model = SymbolicModel::new(&spec).expect("a valid spec");
            let outcome = check_model(&spec.name, &model, &spec, cases, Instant::now());
            if print_outcomes(&[outcome]) {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Command::Expand {
            spec,
            type_name,
            timing,
        } => {
            let spec = match load(&spec) {
                Ok(s) => s,
                Err(code) => return code,
            };
            let start = Instant::now();
            let code = match dh_codegen::expand_pretty(&spec, &type_name) {
                Ok(code) => code,
                Err(e) => {
                    eprintln!("--type-name: {e}");
                    return ExitCode::from(2);
                }
            };
            if timing {
                eprintln!(
                    "expanded {} in {:.3} s",
                    spec.name,
                    start.elapsed().as_secs_f64()
                );
            }
            say_text!("{code}");
            ExitCode::SUCCESS
        }
        Command::Import {
            urdf,
            tip,
            convention,
            gravity,
            out,
        } => {
            let options = dh_urdf::ImportOptions {
                tip,
                convention,
                gravity,
            };
            import(&urdf, &options, out.as_deref())
        }
        Command::Ik {
            spec: path,
            pose,
            from,
            tolerance,
            closed_form,
        } => {
            let spec = match load(&path) {
                Ok(s) => s,
                Err(code) => return code,
            };
            if closed_form {
                return ik_closed_form(&spec, &path, &pose.0);
            }
            let n = spec.dof();
            let from = from.unwrap_or_else(|| vec![0.0; n]);
            if from.len() != n || from.iter().any(|v| !v.is_finite()) {
                eprintln!(
                    "--from: {} values given; accepted: {n} finite joint values, comma-separated",
                    from.len()
                );
                return ExitCode::from(2);
            }
            if !(tolerance.is_finite() && tolerance > 0.0) {
                eprintln!("--tolerance {tolerance}: accepted: a positive number");
                return ExitCode::from(2);
            }
            let target = match pose.0.as_slice() {
                [x, y, z] => dh_model::ik::IkTarget::Position([*x, *y, *z].into()),
                [x, y, z, roll, pitch, yaw] => {
                    dh_model::ik::IkTarget::Pose(pose_of([*x, *y, *z], [*roll, *pitch, *yaw]))
                }
                _ => {
                    eprintln!(
                        "--pose: required; accepted: x,y,z (m) or x,y,z,roll,pitch,yaw (m, rad)"
                    );
                    return ExitCode::from(2);
                }
            };
            let options = dh_model::ik::IkOptions {
                position_tolerance: tolerance,
                orientation_tolerance: tolerance,
                ..dh_model::ik::IkOptions::default()
            };
            let model = SymbolicModel::new(&spec).expect("a valid spec");
            macro_rules! dispatch {
                ($($k:literal)*) => {
                    match n {
                        $($k => ik_solve::<$k>(&model, &spec, &target, &from, &options),)*
                        _ => {
                            eprintln!("{}: {n} joints; `ik` on the command line takes at most {IK_MAX_JOINTS} (the library's dh_model::ik::solve takes any)", path.display());
                            ExitCode::from(2)
                        }
                    }
                };
            }
            dispatch!(1 2 3 4 5 6 7 8 9 10 11 12)
        }
        Command::Ops { spec, json } => {
            let spec = match load(&spec) {
                Ok(s) => s,
                Err(code) => return code,
            };
            let counts = dh_codegen::Generated::new(&spec).op_counts();
            if json {
                let map: serde_json::Map<String, serde_json::Value> = counts
                    .iter()
                    .map(|(method, o)| {
                        (
                            method.name().to_string(),
                            serde_json::json!({"add": o.add, "mul": o.mul, "div": o.div, "sqrt": o.sqrt, "trig": o.trig, "sign": o.sign, "atan2": o.atan2}),
                        )
                    })
                    .collect();
                say!(
                    "{}",
                    serde_json::to_string_pretty(&map).expect("plain JSON")
                );
            } else {
                say!(
                    "{:<32} {:>6} {:>6} {:>5} {:>5} {:>5} {:>5} {:>5}",
                    "function",
                    "add",
                    "mul",
                    "div",
                    "sqrt",
                    "trig",
                    "sign",
                    "atan2"
                );
                for (method, o) in counts {
                    let name = method.name();
                    say!(
                        "{name:<32} {:>6} {:>6} {:>5} {:>5} {:>5} {:>5} {:>5}",
                        o.add,
                        o.mul,
                        o.div,
                        o.sqrt,
                        o.trig,
                        o.sign,
                        o.atan2
                    );
                }
            }
            ExitCode::SUCCESS
        }
        Command::Excite(options) => identification::excite(options),
        Command::Simulate(options) => identification::simulate(options),
        Command::Identify(options) => identification::identify(options),
        Command::Paper { out } => match writable_folder(&out).and_then(|()| paper(&out)) {
            Ok(_) => ExitCode::SUCCESS,
            Err(code) => code,
        },
    }
}
