//! Identification end to end, on data this project simulates: recovery of every base
//! parameter from noise-free data, the honesty of the standard deviations under noise, the
//! prediction of a second trajectory, the filter against a Fourier trajectory's analytic
//! derivatives, and the estimates file read back.

use std::path::{Path, PathBuf};

use dh_model::{NumericModel, ValidSpec};
use dh_verify::identification::excitation::{self, Bounds};
use dh_verify::identification::filter::{Differentiator, LowPass};
use dh_verify::identification::fourier::Fourier;
use dh_verify::identification::identify::{self, Settings};
use dh_verify::identification::simulate::{self, Noise, Torques};
use dh_verify::identification::{Identifiable, estimates};

fn puma() -> ValidSpec {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/robots/puma560-motors.toml");
    ValidSpec::from_toml_file(path).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dh-identification-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn bounds(model: &Identifiable) -> Bounds {
    let n = model.dof();
    Bounds {
        ranges: model
            .joint_ranges()
            .into_iter()
            .map(Option::unwrap)
            .collect(),
        speed: vec![2.0; n],
        acceleration: vec![6.0; n],
    }
}

/// A short search: the tests need a well-posed trajectory, not the best one.
fn exciting(model: &Identifiable, seed: u64) -> Fourier {
    let settings = excitation::Settings {
        evaluations: 40,
        random_trials: 8,
        samples: 40,
        seed,
        ..excitation::Settings::default()
    };
    excitation::excite(model, &bounds(model), &settings)
        .unwrap()
        .trajectory
}

fn write_trajectory(f: &Fourier, rate: f64, name: &str) -> PathBuf {
    let path = scratch(name);
    let file = std::fs::File::create(&path).unwrap();
    excitation::write_trajectory(f, rate, 1, std::io::BufWriter::new(file)).unwrap();
    path
}

fn simulate_log(
    spec: &ValidSpec,
    model: &Identifiable,
    trajectory: &Path,
    noise: &Noise,
    derivatives: bool,
    name: &str,
) -> PathBuf {
    let numeric = NumericModel::new(spec).unwrap();
    let path = scratch(name);
    let out = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    let input = std::io::BufReader::new(std::fs::File::open(trajectory).unwrap());
    simulate::simulate(
        &Torques::Description(&numeric),
        model.dof(),
        input,
        "trajectory",
        noise,
        derivatives,
        out,
    )
    .unwrap();
    path
}

/// The Puma with every base parameter nonzero: products of inertia and centre-of-mass
/// offsets on every link, so that a relative error means something for each one.
fn puma_without_zeros() -> ValidSpec {
    let mut spec = puma().into_inner();
    for (k, link) in spec.links.iter_mut().enumerate() {
        let s = 0.01 * (k as f64 + 1.0);
        link.com += dh_model::nalgebra::Vector3::new(s, -0.5 * s, 0.7 * s);
        for i in 0..3 {
            link.inertia[(i, i)] += 0.01 * (k as f64 + 1.0);
        }
        let off = 0.1
            * (0..3)
                .map(|i| link.inertia[(i, i)])
                .fold(f64::INFINITY, f64::min);
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            link.inertia[(i, j)] += off * (1.0 + i as f64) / 3.0;
            link.inertia[(j, i)] = link.inertia[(i, j)];
        }
        link.lumped_inertia = true;
        if link.mass == 0.0 {
            link.mass = 1.0;
        }
    }
    spec.validated().unwrap()
}

#[test]
fn noise_free_data_recover_every_base_parameter_to_1e_8() {
    let spec = puma_without_zeros();
    let model = Identifiable::new(&spec).unwrap();
    for (b, v) in model.spec_values().iter().enumerate() {
        assert!(
            v.abs() > 1e-6,
            "{} is {v}: the test needs every value nonzero",
            model.names()[b]
        );
    }
    let trajectory = write_trajectory(&exciting(&model, 3), 100.0, "exact-trajectory.csv");
    let log = simulate_log(
        &spec,
        &model,
        &trajectory,
        &Noise::none(6),
        true,
        "exact.csv",
    );
    let found = identify::identify(&model, &log, Settings::default()).unwrap();
    for b in 0..model.base_count() {
        let (got, want) = (found.fit.estimate[b], model.spec_values()[b]);
        assert!(
            (got - want).abs() <= 1e-8 * want.abs(),
            "{}: {got:e} against {want:e} (relative {:e})",
            model.names()[b],
            (got - want).abs() / want.abs()
        );
    }
    assert!(
        !found.fit.weighted,
        "noise-free residuals are at rounding level"
    );
}

/// Noise a real log has: an encoder behind the gearbox (steps of 1e-6 rad), a little
/// position noise, and torque noise of 0.05 N·m.
fn noise(seed: u64) -> Noise {
    Noise {
        position: 1e-6,
        torque: vec![0.05; 6],
        resolution: Some(1e-6),
        seed,
    }
}

#[test]
fn standard_deviations_are_honest_and_the_validation_torques_are_within_the_noise() {
    let spec = puma();
    let model = Identifiable::new(&spec).unwrap();
    let trajectory = write_trajectory(&exciting(&model, 5), 200.0, "noisy-trajectory.csv");
    let validation_trajectory =
        write_trajectory(&exciting(&model, 6), 200.0, "validation-trajectory.csv");
    let (mut inside, mut total) = (0, 0);
    let seeds = 6;
    for seed in 0..seeds {
        let log = simulate_log(
            &spec,
            &model,
            &trajectory,
            &noise(seed),
            false,
            &format!("noisy-{seed}.csv"),
        );
        let found = identify::identify(&model, &log, Settings::default()).unwrap();
        assert!(found.fit.weighted);
        for b in 0..model.base_count() {
            let error = (found.fit.estimate[b] - model.spec_values()[b]).abs();
            inside += usize::from(error <= 3.0 * found.fit.standard_deviation[b]);
            total += 1;
        }
        if seed == 0 {
            let other = simulate_log(
                &spec,
                &model,
                &validation_trajectory,
                &noise(100 + seed),
                false,
                "validation.csv",
            );
            let v = identify::validate(&model, &found.fit.estimate, &other, Settings::default())
                .unwrap();
            for j in 0..6 {
                assert!(
                    v.error_rms[j] <= 1.2 * 0.05,
                    "joint {}: {:e}",
                    j + 1,
                    v.error_rms[j]
                );
            }
        }
    }
    let share = inside as f64 / total as f64;
    // 99.7% for a normal estimate; below 97% over these seeds the %σ would not be honest.
    assert!(share >= 0.97, "{inside} of {total} estimates within 3σ");
}

/// The honesty target at full size: over 100 seeds, each base parameter within 3 of its
/// standard deviations in at least 99% of the cases, and the validation torques within 1.2×
/// the noise for every seed. Run with
/// `cargo test --release -p dh-verify --test identification -- --ignored`.
#[test]
#[ignore = "the 100-seed run takes a minute in release; CI runs the 6-seed version"]
fn hundred_seeds_honest_standard_deviations() {
    let spec = puma();
    let model = Identifiable::new(&spec).unwrap();
    let trajectory = write_trajectory(&exciting(&model, 5), 1000.0, "hundred-trajectory.csv");
    let validation_trajectory =
        write_trajectory(&exciting(&model, 6), 1000.0, "hundred-validation.csv");
    let (mut inside, mut total, mut worst) = (0, 0, 0.0f64);
    for seed in 0..100 {
        let log = simulate_log(
            &spec,
            &model,
            &trajectory,
            &noise(seed),
            false,
            "hundred.csv",
        );
        let found = identify::identify(&model, &log, Settings::default()).unwrap();
        for b in 0..model.base_count() {
            let error = (found.fit.estimate[b] - model.spec_values()[b]).abs();
            inside += usize::from(error <= 3.0 * found.fit.standard_deviation[b]);
            total += 1;
        }
        let other = simulate_log(
            &spec,
            &model,
            &validation_trajectory,
            &noise(1000 + seed),
            false,
            "hundred-validation-log.csv",
        );
        let v =
            identify::validate(&model, &found.fit.estimate, &other, Settings::default()).unwrap();
        worst = v.error_rms.iter().fold(worst, |w, e| w.max(e / 0.05));
    }
    let share = inside as f64 / total as f64;
    println!(
        "{inside} of {total} estimates within 3σ ({:.3}%); worst validation error {worst:.4}× the noise",
        100.0 * share
    );
    assert!(share >= 0.99, "{inside} of {total} within 3σ");
    assert!(worst <= 1.2, "validation error {worst}× the noise");
}

/// The filter and central differences against the analytic derivatives of a Fourier
/// trajectory, sampled at 1 kHz.
#[test]
fn filtered_derivatives_match_the_analytic_ones() {
    let mut f = Fourier::at_rest(2, 5, 10.0);
    f.centres = vec![0.2, -0.4];
    f.sines = vec![
        vec![0.0, 0.3, -0.2, 0.1, 0.05],
        vec![0.0, -0.25, 0.15, 0.05, -0.1],
    ];
    f.cosines = vec![
        vec![0.0, 0.2, 0.1, -0.1, 0.04],
        vec![0.0, 0.1, -0.2, 0.08, 0.03],
    ];
    f.come_to_rest();
    let rate = 1000.0;
    let mut d = Differentiator::new(LowPass::new(10.0, rate).unwrap(), 2, 1.0 / rate);
    let (mut q_err, mut qd_err, mut qdd_err, mut count) = (0.0f64, 0.0f64, 0.0f64, 0);
    for k in 0..20_000 {
        let t = k as f64 / rate;
        let s = f.state(t);
        if let Some(out) = d.push(k + 2, t, &s.q, &[0.0, 0.0]).unwrap() {
            let exact = f.state(out.t);
            for j in 0..2 {
                q_err = q_err.max((out.q[j] - exact.q[j]).abs());
                qd_err = qd_err.max((out.qd[j] - exact.qd[j]).abs());
                qdd_err = qdd_err.max((out.qdd[j] - exact.qdd[j]).abs());
            }
            assert_eq!(
                out.line,
                ((out.t * rate).round() as usize) + 2,
                "aligned with its line"
            );
            count += 1;
        }
    }
    assert_eq!(count, 20_000 - 2 * d.edge());
    // Amplitudes: about 1 rad, 1 rad/s, 2 rad/s².
    assert!(q_err < 3e-6, "q: {q_err:e}");
    assert!(qd_err < 3e-6, "q̇: {qd_err:e}");
    assert!(qdd_err < 1e-5, "q̈: {qdd_err:e}");
}

#[test]
fn exciting_trajectories_keep_their_bounds_and_beat_random_ones() {
    let model = Identifiable::new(&puma()).unwrap();
    let b = bounds(&model);
    let settings = excitation::Settings {
        evaluations: 120,
        random_trials: 10,
        samples: 40,
        ..excitation::Settings::default()
    };
    let found = excitation::excite(&model, &b, &settings).unwrap();
    let f = &found.trajectory;
    for (j, e) in f.extremes(20_000).iter().enumerate() {
        let (lo, hi) = b.ranges[j];
        assert!(
            e.lowest >= lo && e.highest <= hi,
            "joint {}: [{}, {}] outside [{lo}, {hi}]",
            j + 1,
            e.lowest,
            e.highest
        );
        assert!(
            e.speed <= b.speed[j] && e.acceleration <= b.acceleration[j],
            "joint {}: {e:?}",
            j + 1
        );
    }
    let start = f.state(0.0);
    assert!(
        start.qd.iter().chain(&start.qdd).all(|v| v.abs() < 1e-12),
        "at rest at t = 0"
    );
    assert!(
        found.condition_number < found.random_condition_number,
        "{found:?}"
    );
    assert!(found.condition_number < 100.0, "{}", found.condition_number);
    // The condition number reported is the one recomputed from the trajectory.
    let again = excitation::condition_number(&model, f, settings.samples);
    assert!((again - found.condition_number).abs() < 1e-9 * again);
}

#[test]
fn estimates_written_are_read_back_and_simulate_the_same_torques() {
    let spec = puma();
    let model = Identifiable::new(&spec).unwrap();
    let values = model.spec_values().to_vec();
    let percent = vec![0.5; values.len()];
    let text = estimates::to_toml(&model, &values, &percent, "a test");
    assert_eq!(
        estimates::from_toml(&model, &text, "est.toml").unwrap(),
        values
    );
    // The base parameters' torques are the description's own, through the numeric model.
    let trajectory = write_trajectory(&exciting(&model, 9), 50.0, "roundtrip-trajectory.csv");
    let numeric = NumericModel::new(&spec).unwrap();
    let mut from_base = Vec::new();
    let input = std::io::BufReader::new(std::fs::File::open(&trajectory).unwrap());
    simulate::simulate(
        &Torques::BaseParameters(&model, &values),
        6,
        input,
        "t",
        &Noise::none(6),
        true,
        &mut from_base,
    )
    .unwrap();
    let text = String::from_utf8(from_base).unwrap();
    let mut rows = 0;
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (q, qd, qdd, tau) = (&v[1..7], &v[7..13], &v[13..19], &v[19..25]);
        let want = numeric.inverse_dynamics(q, qd, qdd);
        for j in 0..6 {
            assert!(
                (tau[j] - want[j]).abs() < 1e-9 * want.amax().max(1.0),
                "joint {}",
                j + 1
            );
        }
        rows += 1;
    }
    assert!(rows > 100);
    for (bad, says) in [
        ("robot = \"other\"\n[base_parameters]\n", "key `robot`"),
        ("[base_parameters]\nYYR1 = 1.0\n", "is missing"),
        ("[base_parameters]\nNOPE = 1.0\n", "not a base parameter"),
        ("[extra]\n", "unknown key `extra`"),
    ] {
        let e = estimates::from_toml(&model, bad, "est.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(says) && e.starts_with("est.toml: "), "{e}");
    }
}

/// The estimates file's order is the compiled robot's `BASE_PARAMETER_NAMES`, so its values
/// go straight into `inverse_dynamics_with`.
#[test]
fn the_estimates_order_is_the_compiled_robots() {
    use dh_generated::Puma560Motors;
    use dh_model::BaseParameters;
    let spec = puma();
    let model = Identifiable::new(&spec).unwrap();
    assert_eq!(
        model.names(),
        Puma560Motors::BASE_PARAMETER_NAMES.as_slice()
    );
    let text = estimates::to_toml(
        &model,
        model.spec_values(),
        &vec![1.0; model.base_count()],
        "test",
    );
    let beta = estimates::from_toml(&model, &text, "est.toml").unwrap();
    let beta = dh_model::nalgebra::SVector::<f64, 58>::from_column_slice(&beta);
    let numeric = NumericModel::new(&spec).unwrap();
    let (q, qd, qdd) = (
        [0.1, -0.4, 0.7, 0.2, -1.1, 0.5],
        [0.3, -0.2, 0.5, 1.0, -0.7, 0.4],
        [1.0, 0.5, -0.8, 0.3, 0.2, -1.2],
    );
    let v = |x: [f64; 6]| dh_model::nalgebra::SVector::<f64, 6>::from(x);
    let got = Puma560Motors.inverse_dynamics_with(&v(q), &v(qd), &v(qdd), &beta);
    let want = numeric.inverse_dynamics(&q, &qd, &qdd);
    for j in 0..6 {
        assert!(
            (got[j] - want[j]).abs() < 1e-9 * want.amax(),
            "joint {}: {} vs {}",
            j + 1,
            got[j],
            want[j]
        );
    }
}
