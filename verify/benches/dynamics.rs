//! Generated code against the numeric reference model, per function and robot, over 256
//! pre-drawn states (uniform in [-2, 2], as the Pinocchio anchor benchmark draws them).
//!
//! `cargo bench -p dh-verify --bench dynamics`; compare with Pinocchio only as ratios within one
//! run on one machine (docs/performance.md). `DH_DISPATCH=0` times each generated function's
//! instance for the build's own target, without the run-time dispatch.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dh_derive::DhRobot;
use dh_generated::{Panda, Puma560, Puma560Motors, Stanford, TwoLink};
use dh_model::nalgebra::SVector;
use dh_model::{BaseParameters, NumericModel};

mod common;
use common::{STATES, states};

/// The UR5 as `dh-verify import` writes it from example-robot-data's URDF (tip `tool0`), for
/// #18's UR5-class row; `anchors/ur5_reference.py` gives both anchors the same arm.
#[derive(DhRobot)]
#[dh(spec = "benches/ur5.toml")]
struct Ur5;

fn bench_robot<const N: usize, const P: usize, const B: usize, R: BaseParameters<N, P, B>>(
    c: &mut Criterion,
    robot: R,
) {
    let name = R::NAME;
    let s = states::<N>();
    let model = NumericModel::new(&robot.spec()).unwrap();
    let mut group = c.benchmark_group(name);
    let mut k = 0usize;
    let mut pick = || {
        k = (k + 1) & (STATES - 1);
        &s[k]
    };
    // The generated functions return their matrices by value; `black_box(&result)` keeps each
    // result alive in place, as a caller using it would. `black_box(result)` would add a
    // copy of the whole matrix (a memmove call for the 6×6 and larger; docs/performance.md,
    // "How to reproduce") that no caller pays.
    group.bench_function("generated/inverse_dynamics", |b| {
        b.iter(|| {
            let [q, qd, qdd] = pick();
            black_box(&robot.inverse_dynamics(black_box(q), black_box(qd), black_box(qdd)));
        })
    });
    group.bench_function("generated/mass_matrix", |b| {
        b.iter(|| {
            black_box(&robot.mass_matrix(black_box(&pick()[0])));
        })
    });
    group.bench_function("generated/coriolis_matrix", |b| {
        b.iter(|| {
            let [q, qd, _] = pick();
            black_box(&robot.coriolis_matrix(black_box(q), black_box(qd)));
        })
    });
    group.bench_function("generated/gravity_torques", |b| {
        b.iter(|| {
            black_box(&robot.gravity_torques(black_box(&pick()[0])));
        })
    });
    group.bench_function("generated/fk_jacobian", |b| {
        b.iter(|| {
            let q = black_box(&pick()[0]);
            black_box(&robot.forward_kinematics_and_jacobian(q));
        })
    });
    group.bench_function("generated/forward_dynamics", |b| {
        b.iter(|| {
            let [q, qd, tau] = pick();
            black_box(&robot.forward_dynamics(black_box(q), black_box(qd), black_box(tau)));
        })
    });
    group.bench_function("generated/regressor", |b| {
        b.iter(|| {
            let [q, qd, qdd] = pick();
            black_box(&robot.regressor(black_box(q), black_box(qd), black_box(qdd)));
        })
    });
    group.bench_function("generated/base_regressor", |b| {
        b.iter(|| {
            let [q, qd, qdd] = pick();
            black_box(&robot.base_regressor(black_box(q), black_box(qd), black_box(qdd)));
        })
    });
    let beta = robot.base_parameters();
    group.bench_function("generated/inverse_dynamics_with", |b| {
        b.iter(|| {
            let [q, qd, qdd] = pick();
            black_box(&robot.inverse_dynamics_with(
                black_box(q),
                black_box(qd),
                black_box(qdd),
                black_box(&beta),
            ));
        })
    });
    let sl = |v: &SVector<f64, N>| v.as_slice().to_vec();
    let ns: Vec<[Vec<f64>; 3]> = s.iter().map(|[a, b, c]| [sl(a), sl(b), sl(c)]).collect();
    let mut j = 0usize;
    let mut pick_n = || {
        j = (j + 1) & (STATES - 1);
        &ns[j]
    };
    group.bench_function("numeric/inverse_dynamics", |b| {
        b.iter(|| {
            let [q, qd, qdd] = pick_n();
            black_box(model.inverse_dynamics(q, qd, qdd))
        })
    });
    group.bench_function("numeric/mass_matrix", |b| {
        b.iter(|| black_box(model.mass_matrix(&pick_n()[0])))
    });
    group.bench_function("numeric/coriolis_matrix", |b| {
        b.iter(|| {
            let [q, qd, _] = pick_n();
            black_box(model.coriolis_matrix(q, qd))
        })
    });
    group.bench_function("numeric/gravity_torques", |b| {
        b.iter(|| black_box(model.gravity_torques(&pick_n()[0])))
    });
    group.bench_function("numeric/fk_jacobian", |b| {
        b.iter(|| {
            let q = &pick_n()[0];
            black_box((model.forward_kinematics(q), model.jacobian(q)))
        })
    });
    group.bench_function("numeric/forward_dynamics", |b| {
        b.iter(|| {
            let [q, qd, tau] = pick_n();
            black_box(model.forward_dynamics(q, qd, tau).ok())
        })
    });
    group.finish();
}

fn dynamics(c: &mut Criterion) {
    // `DH_DISPATCH=0` times the build's own instance of each generated function, without the
    // run-time choice of `dh_model::__private::dispatch` (dh-runtime).
    match std::env::var("DH_DISPATCH").as_deref() {
        Err(_) | Ok("1") => {}
        Ok("0") => dh_model::set_dispatch(false),
        Ok(other) => panic!(
            "DH_DISPATCH={other:?}: accepted are 0 (the build's own instance) and 1 (the \
             run-time dispatch, the default)"
        ),
    }
    bench_robot(c, TwoLink);
    bench_robot(c, Puma560);
    bench_robot(c, Puma560Motors);
    bench_robot(c, Stanford);
    bench_robot(c, Panda);
    bench_robot(c, Ur5);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(1));
    targets = dynamics
}
criterion_main!(benches);
