//! Property tests for a robot derived with dhrobot, run in its own crate's tests: the code the
//! crate compiles, checked against an independent numeric model (recursive Newton–Euler, a
//! Lagrangian by finite differences) and the physics' own invariants, over states proptest
//! draws within the description's joint limits, shrunk to a small failing one.
//!
//! ```
//! // In a crate's tests/my_arm.rs, `MyArm` being its `#[derive(DhRobot)]` type; here a
//! // robot bundled with dhrobot stands in for it.
//! use dh_generated::Planar3R as MyArm;
//!
//! dh_check::assert_parameters_hold(MyArm, &dh_check::Config::default());
//! ```
//!
//! Three entry points, by what the robot implements: [`assert_robot_holds`] ([`Robot`]),
//! [`assert_parameters_hold`] ([`Parameters`], which the derive emits by default: adds the
//! regressor's properties) and [`assert_base_parameters_hold`] ([`BaseParameters`], with the
//! derive's `base-parameters` feature). [`check`] returns the outcome instead of panicking.
//!
//! `PROPTEST_CASES` sets the number of states ([`Config::default`]); a failure prints the
//! property, the shrunk state, the two values and their difference, and the command that
//! replays that one state (`DH_CHECK_STATE`).
//!
//! This crate depends on dh-model, nalgebra, proptest and num-dual only: none of the command
//! line's dependencies.

#![warn(missing_docs)]

pub mod properties;
#[cfg(feature = "symbolic")]
mod symbolic;

use std::fmt;

use dh_model::{BaseParameters, JointKind, NumericModel, Parameters, Robot, RobotSpec};
use proptest::prelude::*;
use proptest::test_runner::{Config as RunnerConfig, TestError, TestRunner};

pub use properties::{
    Compiled, CompiledParameters, CompiledRobot, Dynamics, Report, check_degenerate_state,
    check_state,
};

/// The environment variable that replays one state: `q=[..];qd=[..];qdd=[..]`, as a failure
/// prints it.
pub const REPLAY: &str = "DH_CHECK_STATE";

/// How states are drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// States to check (default: `PROPTEST_CASES`, else 256).
    pub cases: u32,
    /// A revolute joint without limits turns within `±revolute_range` (rad).
    pub revolute_range: f64,
    /// A prismatic joint without limits slides within `±prismatic_range` (length units).
    pub prismatic_range: f64,
    /// Joint speeds within `±max_velocity`.
    pub max_velocity: f64,
    /// Joint accelerations within `±max_acceleration`.
    pub max_acceleration: f64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            // proptest's own default reads PROPTEST_CASES.
            cases: RunnerConfig::default().cases,
            revolute_range: std::f64::consts::PI,
            prismatic_range: 0.5,
            max_velocity: 2.0,
            max_acceleration: 3.0,
        }
    }
}

/// A joint state `(q, q̇, q̈)`.
pub type State = (Vec<f64>, Vec<f64>, Vec<f64>);

/// States of `spec` as `config` says: within each joint's limits where the description has
/// them.
pub fn states(spec: &RobotSpec, config: &Config) -> impl Strategy<Value = State> + use<> {
    let n = spec.dof();
    let q: Vec<BoxedStrategy<f64>> = spec
        .links
        .iter()
        .map(|l| match (l.limits, l.joint) {
            (Some((lo, hi)), _) if lo < hi => (lo..=hi).boxed(),
            (Some((lo, _)), _) => Just(lo).boxed(),
            (None, JointKind::Revolute) => (-config.revolute_range..=config.revolute_range).boxed(),
            (None, JointKind::Prismatic) => {
                (-config.prismatic_range..=config.prismatic_range).boxed()
            }
        })
        .collect();
    let (v, a) = (config.max_velocity, config.max_acceleration);
    (
        q,
        prop::collection::vec(-v..=v, n),
        prop::collection::vec(-a..=a, n),
    )
}

/// What a check covered.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// States checked.
    pub cases: u32,
    /// Properties checked at each state.
    pub properties: usize,
    /// Where the model is legal but degenerate (`M` singular everywhere), why; the properties
    /// that still apply were checked.
    pub degenerate: Option<String>,
}

/// A property that failed, at the smallest state proptest shrank to.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// The robot's name.
    pub robot: String,
    /// Every property that failed there, with the values.
    pub failures: Vec<(&'static str, String)>,
    /// The state.
    pub state: State,
    /// The command that checks that state alone.
    pub replay: String,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (q, qd, qdd) = &self.state;
        writeln!(
            f,
            "{}: {} propert{} failed at the state (shrunk):",
            self.robot,
            self.failures.len(),
            if self.failures.len() == 1 { "y" } else { "ies" }
        )?;
        writeln!(f, "  q   = {q:?}\n  qd  = {qd:?}\n  qdd = {qdd:?}")?;
        for (property, message) in &self.failures {
            writeln!(f, "- {property}: {message}")?;
        }
        write!(f, "replay: {}", self.replay)
    }
}

impl std::error::Error for Failure {}

/// `q=[..];qd=[..];qdd=[..]`: a state as [`REPLAY`] takes it.
fn encode((q, qd, qdd): &State) -> String {
    format!("q={q:?};qd={qd:?};qdd={qdd:?}")
}

/// Reads [`REPLAY`]'s value back; `None` if it is not a state of `n` joints.
fn decode(text: &str, n: usize) -> Option<State> {
    let mut parts = [Vec::new(), Vec::new(), Vec::new()];
    for (k, (name, part)) in ["q", "qd", "qdd"].iter().zip(text.split(';')).enumerate() {
        let list = part.trim().strip_prefix(name)?.strip_prefix('=')?.trim();
        let list = list.strip_prefix('[')?.strip_suffix(']')?;
        parts[k] = list
            .split(',')
            .map(|x| x.trim().parse::<f64>().ok())
            .collect::<Option<Vec<f64>>>()?;
        if parts[k].len() != n {
            return None;
        }
    }
    let [q, qd, qdd] = parts;
    Some((q, qd, qdd))
}

/// Checks every property of [`properties`] on `model` (the code under test) against the
/// numeric model of `spec` (the description it was derived from), over `config.cases` states.
///
/// # Panics
/// If `spec` is not a valid description, or [`REPLAY`] is set to something that is not a
/// state of this robot.
pub fn check(
    model: &dyn Dynamics,
    spec: &RobotSpec,
    config: &Config,
) -> Result<Summary, Box<Failure>> {
    let numeric = NumericModel::new(spec).expect("the description of a derived robot is valid");
    let degenerate = numeric.degeneracy().map(|d| d.to_string());
    let at = |(q, qd, qdd): &State| {
        if degenerate.is_some() {
            check_degenerate_state(model, &numeric, q, qd, qdd)
        } else {
            check_state(model, &numeric, q, qd, qdd)
        }
    };
    let test = std::thread::current()
        .name()
        .filter(|name| *name != "main")
        .map_or_else(|| "<the test>".to_string(), str::to_string);
    let failure = |state: State, report: Report| Failure {
        robot: spec.name.clone(),
        replay: format!("{REPLAY}='{}' cargo test {test} -- --exact", encode(&state)),
        failures: report.failures,
        state,
    };
    if let Ok(text) = std::env::var(REPLAY) {
        let state = decode(&text, spec.dof()).unwrap_or_else(|| {
            panic!(
                "{REPLAY}={text}: accepted: q=[..];qd=[..];qdd=[..] with {} values each, as a failure prints it",
                spec.dof()
            )
        });
        let report = at(&state);
        return if report.ok() {
            Ok(Summary {
                cases: 1,
                properties: report.checked,
                degenerate,
            })
        } else {
            Err(Box::new(failure(state, report)))
        };
    }
    let mut runner = TestRunner::new(RunnerConfig {
        cases: config.cases,
        failure_persistence: None,
        ..RunnerConfig::default()
    });
    let properties = std::cell::Cell::new(0);
    let outcome = runner.run(&states(spec, config), |state| {
        let report = at(&state);
        properties.set(properties.get().max(report.checked));
        if report.ok() {
            Ok(())
        } else {
            Err(TestCaseError::fail(report.failures[0].0))
        }
    });
    match outcome {
        Ok(()) => Ok(Summary {
            cases: config.cases,
            properties: properties.get(),
            degenerate,
        }),
        Err(TestError::Fail(_, state)) => {
            let report = at(&state);
            Err(Box::new(failure(state, report)))
        }
        Err(TestError::Abort(reason)) => panic!("the property run stopped: {reason}"),
    }
}

fn assert_summary(outcome: Result<Summary, Box<Failure>>) {
    match outcome {
        Ok(summary) => {
            if let Some(why) = summary.degenerate {
                eprintln!("note: {why}");
            }
        }
        Err(failure) => panic!("{failure}"),
    }
}

/// Checks a [`Robot`] (every property but the regressor's); panics with the [`Failure`].
pub fn assert_robot_holds<R: Robot<N>, const N: usize>(robot: R, config: &Config) {
    let spec = robot.spec();
    assert_summary(check(&CompiledRobot::<R, N>(robot), &spec, config));
}

/// Checks a robot with its [`Parameters`] (the derive's default): the regressor's properties
/// too; panics with the [`Failure`].
pub fn assert_parameters_hold<R: Parameters<N, P>, const N: usize, const P: usize>(
    robot: R,
    config: &Config,
) {
    let spec = robot.spec();
    assert_summary(check(&CompiledParameters::<R, N, P>(robot), &spec, config));
}

/// Checks a robot with its [`BaseParameters`] (the derive's `base-parameters` feature): every
/// property; panics with the [`Failure`].
pub fn assert_base_parameters_hold<
    R: BaseParameters<N, P, B>,
    const N: usize,
    const P: usize,
    const B: usize,
>(
    robot: R,
    config: &Config,
) {
    let spec = robot.spec();
    assert_summary(check(&Compiled::<R, N, P, B>(robot), &spec, config));
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::strategy::ValueTree;

    #[test]
    fn states_keep_the_joint_limits_and_the_configured_ranges() {
        use dh_model::Robot;
        let spec = dh_generated::Puma560.spec();
        assert!(spec.links.iter().all(|l| l.limits.is_some()));
        let config = Config {
            max_velocity: 0.5,
            ..Config::default()
        };
        let strategy = states(&spec, &config);
        let mut runner = TestRunner::deterministic();
        for _ in 0..500 {
            let (q, qd, qdd) = strategy.new_tree(&mut runner).unwrap().current();
            for (j, link) in spec.links.iter().enumerate() {
                let (lo, hi) = link.limits.unwrap();
                assert!(
                    lo <= q[j] && q[j] <= hi,
                    "joint {}: {} outside [{lo}, {hi}]",
                    j + 1,
                    q[j]
                );
                assert!(qd[j].abs() <= 0.5 && qdd[j].abs() <= 3.0);
            }
        }
        // Without limits, the configured range.
        let free = dh_generated::Paper2R.spec();
        assert!(free.links.iter().all(|l| l.limits.is_none()));
        let strategy = states(
            &free,
            &Config {
                revolute_range: 0.1,
                ..Config::default()
            },
        );
        for _ in 0..200 {
            let (q, _, _) = strategy.new_tree(&mut runner).unwrap().current();
            assert!(q.iter().all(|x| x.abs() <= 0.1), "{q:?}");
        }
    }

    #[test]
    fn a_replayed_state_reads_back() {
        let state = (vec![0.1, -2.5e-3], vec![1.0, 0.0], vec![-0.25, 3.0]);
        assert_eq!(decode(&encode(&state), 2), Some(state.clone()));
        assert_eq!(decode(&encode(&state), 3), None);
        assert_eq!(decode("q=[1];qd=[x];qdd=[1]", 1), None);
    }
}
