//! Closed-form inverse kinematics, per call: every branch at once, and one branch alone; the
//! Puma 560 and the UR5 (from its URDF) on 256 poses of random joint values, and the paper's 2R
//! arm on 256 positions.
//! The numeric solver's time on the same arms is in the `ik` bench.
//!
//! `cargo bench -p dh-verify --bench closed_form_ik`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dh_derive::DhRobot;
use dh_generated::{Paper2R, Puma560};
use dh_model::nalgebra::{Matrix4, SVector, Vector3};
use dh_model::{ClosedFormIk, ClosedFormPositionIk, Robot};

/// The UR5 as `dh-verify import` writes it from example-robot-data's URDF (tip `tool0`).
#[derive(DhRobot)]
#[dh(spec = "benches/ur5.toml")]
struct Ur5;

const POSES: usize = 256;

/// Joint values uniform in [-3, 3], a fixed sequence.
fn joints<const N: usize>() -> Vec<SVector<f64, N>> {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
    };
    (0..POSES)
        .map(|_| SVector::from_fn(|_, _| next()))
        .collect()
}

fn poses<R: Robot<6>>(robot: &R) -> Vec<Matrix4<f64>> {
    joints::<6>()
        .iter()
        .map(|q| robot.forward_kinematics(q))
        .collect()
}

fn bench_pose<R: ClosedFormIk<6>>(c: &mut Criterion, robot: R) {
    let targets = poses(&robot);
    let mut k = 0usize;
    c.bench_function(&format!("{}/closed_form_ik", R::NAME), |b| {
        b.iter(|| {
            k = (k + 1) & (POSES - 1);
            black_box(&robot.closed_form_ik(black_box(&targets[k])));
        })
    });
}

/// One branch alone (branch 0, the shoulder, elbow and wrist each at its first solution).
fn bench_one_branch<R: ClosedFormIk<6>>(c: &mut Criterion, robot: R) {
    let targets = poses(&robot);
    let mut k = 0usize;
    c.bench_function(&format!("{}/closed_form_ik_branch", R::NAME), |b| {
        b.iter(|| {
            k = (k + 1) & (POSES - 1);
            black_box(&robot.closed_form_ik_branch(black_box(&targets[k]), black_box(0)));
        })
    });
}

fn bench(c: &mut Criterion) {
    bench_one_branch(c, Puma560);
    bench_one_branch(c, Ur5);
    bench_pose(c, Puma560);
    bench_pose(c, Ur5);
    let robot = Paper2R;
    let targets: Vec<Vector3<f64>> = joints::<2>()
        .iter()
        .map(|q| {
            robot
                .forward_kinematics(q)
                .fixed_view::<3, 1>(0, 3)
                .into_owned()
        })
        .collect();
    let mut k = 0usize;
    c.bench_function("paper-2r/closed_form_position_ik", |b| {
        b.iter(|| {
            k = (k + 1) & (POSES - 1);
            black_box(&robot.closed_form_position_ik(black_box(&targets[k])));
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
