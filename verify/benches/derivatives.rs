//! The dynamics' generated partial derivatives against what a user has without them: the
//! generated inverse dynamics evaluated on dual numbers, one pass per direction (`Dual64`, 2n
//! passes) or all 2n directions in one pass (`DualSVec64<2n>`). Over 256 pre-drawn states,
//! uniform in [-2, 2] as the Pinocchio anchor draws them, so that
//! `computeRNEADerivatives` and `computeABADerivatives` there compare as ratios within one run
//! (docs/performance.md, "Derivatives").
//!
//! `cargo bench -p dh-verify --bench derivatives`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dh_generated::{Panda, Puma560, Puma560Motors, Stanford, TwoLink};
use dh_model::Robot;
use dh_model::nalgebra::{SMatrix, SVector};
use num_dual::{Derivative, Dual64, DualSVec64};

mod common;
use common::{STATES, states};

/// The partial derivatives of `f(q, qd)` in `q` and in `qd`, by 2n passes of `Dual64`;
/// `None` where `f` is.
fn by_dual<const N: usize>(
    f: impl Fn(&SVector<Dual64, N>, &SVector<Dual64, N>) -> Option<SVector<Dual64, N>>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Option<(SMatrix<f64, N, N>, SMatrix<f64, N, N>)> {
    let mut dq = SMatrix::<f64, N, N>::zeros();
    let mut dqd = SMatrix::<f64, N, N>::zeros();
    let constant = |v: &SVector<f64, N>| v.map(Dual64::from);
    for j in 0..N {
        let seeded = |v: &SVector<f64, N>| {
            SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(v[i], if i == j { 1.0 } else { 0.0 }))
        };
        dq.set_column(j, &f(&seeded(q), &constant(qd))?.map(|x| x.eps));
        dqd.set_column(j, &f(&constant(q), &seeded(qd))?.map(|x| x.eps));
    }
    Some((dq, dqd))
}

/// `(∂τ/∂q, ∂τ/∂q̇)` by one pass of `DualSVec64<W>` (`W = 2n` directions).
fn by_dual_vector<const N: usize, const W: usize, R: Robot<N>>(
    robot: &R,
    [q, qd, qdd]: &[SVector<f64, N>; 3],
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let seeded = |v: &SVector<f64, N>, offset: usize| {
        SVector::<DualSVec64<W>, N>::from_fn(|i, _| {
            let unit = SVector::<f64, W>::from_fn(|r, _| if r == offset + i { 1.0 } else { 0.0 });
            DualSVec64::new(v[i], Derivative::some(unit))
        })
    };
    let t = robot.inverse_dynamics(&seeded(q, 0), &seeded(qd, N), &qdd.map(DualSVec64::from));
    let mut dq = SMatrix::<f64, N, N>::zeros();
    let mut dqd = SMatrix::<f64, N, N>::zeros();
    for i in 0..N {
        if let Some(eps) = &t[i].eps.0 {
            for j in 0..N {
                dq[(i, j)] = eps[j];
                dqd[(i, j)] = eps[N + j];
            }
        }
    }
    (dq, dqd)
}

fn bench_robot<const N: usize, const W: usize, R: Robot<N>>(c: &mut Criterion, robot: R) {
    let s = states::<N>();
    let mut group = c.benchmark_group(R::NAME);
    let mut k = 0usize;
    let mut pick = || {
        k = (k + 1) & (STATES - 1);
        &s[k]
    };
    group.bench_function("generated/inverse_dynamics_derivatives", |b| {
        b.iter(|| {
            let [q, qd, qdd] = pick();
            black_box(&robot.inverse_dynamics_derivatives(
                black_box(q),
                black_box(qd),
                black_box(qdd),
            ));
        })
    });
    group.bench_function("generated/forward_dynamics_derivatives", |b| {
        b.iter(|| {
            let [q, qd, tau] = pick();
            black_box(&robot.forward_dynamics_derivatives(
                black_box(q),
                black_box(qd),
                black_box(tau),
            ));
        })
    });
    // `J̇ q̇`, the drift term of operational-space control, derived beside the derivatives
    // for the same users.
    group.bench_function("generated/jacobian_drift", |b| {
        b.iter(|| {
            let [q, qd, _] = pick();
            black_box(&robot.jacobian_drift(black_box(q), black_box(qd)));
        })
    });
    // The same three matrices from three generated functions and a Cholesky factorisation:
    // what a user could compose today, and a measure of what one monolithic function costs.
    group.bench_function("composed/forward_dynamics_derivatives", |b| {
        b.iter(|| {
            let [q, qd, tau] = pick();
            let (q, qd, tau) = (black_box(q), black_box(qd), black_box(tau));
            black_box(&robot.forward_dynamics(q, qd, tau).and_then(|qdd| {
                let (dq, dqd) = robot.inverse_dynamics_derivatives(q, qd, &qdd);
                let m_inv = robot.mass_matrix(q).cholesky()?.inverse();
                Some((-(m_inv * dq), -(m_inv * dqd), m_inv))
            }));
        })
    });
    group.bench_function("dual/inverse_dynamics_2n_passes", |b| {
        b.iter(|| {
            let [q, qd, qdd] = black_box(pick());
            let qdd = qdd.map(Dual64::from);
            black_box(&by_dual(
                |q, qd| Some(robot.inverse_dynamics(q, qd, &qdd)),
                q,
                qd,
            ));
        })
    });
    group.bench_function("dual/inverse_dynamics_one_pass", |b| {
        b.iter(|| {
            black_box(&by_dual_vector::<N, W, R>(&robot, black_box(pick())));
        })
    });
    group.bench_function("dual/forward_dynamics_2n_passes", |b| {
        b.iter(|| {
            let [q, qd, tau] = black_box(pick());
            let tau = tau.map(Dual64::from);
            black_box(&by_dual(|q, qd| robot.forward_dynamics(q, qd, &tau), q, qd));
        })
    });
    group.finish();
}

fn derivatives(c: &mut Criterion) {
    bench_robot::<2, 4, _>(c, TwoLink);
    bench_robot::<6, 12, _>(c, Puma560);
    bench_robot::<6, 12, _>(c, Puma560Motors);
    bench_robot::<6, 12, _>(c, Stanford);
    bench_robot::<7, 14, _>(c, Panda);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(1));
    targets = derivatives
}
criterion_main!(benches);
