//! Numeric inverse kinematics, per solve: 10 000 random reachable poses per arm (the forward
//! kinematics of joint values drawn uniformly within the limits, seed 7), each solved from the
//! zero configuration to 1e-10 m and 1e-10 rad; prints the share solved (checked to 1e-9 by the
//! arm's own forward kinematics) and the median and 90th percentile time per solve.
//!
//! `cargo bench -p dh-verify --bench ik` writes the joint values to `target/dh-ik-poses.json`
//! (or `$DH_IK_POSES`) for `anchors/rtb_ik.py`, which times the Robotics Toolbox's `ik_LM` on
//! the same joint values' poses: run the two back to back and compare their medians.

use std::time::Instant;

use dh_derive::DhRobot;
use dh_generated::{Panda, Puma560};
use dh_model::ik::{IkOptions, IkTarget, solve};
use dh_model::nalgebra::{Matrix3, SVector};
use dh_model::{JointKind, Robot};

/// The UR5 as `dh-verify import` writes it from example-robot-data's URDF (tip `tool0`).
#[derive(DhRobot)]
#[dh(spec = "benches/ur5.toml")]
struct Ur5;

/// The angle between two rotations from the Frobenius norm of their difference,
/// `|R - R'| = 2√2 sin(θ/2)`: precise for small angles, unlike the trace's `acos`.
fn turn(r: &Matrix3<f64>, rt: &Matrix3<f64>) -> f64 {
    2.0 * ((r - rt).norm() / (2.0 * 2f64.sqrt())).min(1.0).asin()
}

const POSES: usize = 10_000;

struct SplitMix(u64);

impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn joint_values<R: Robot<N>, const N: usize>(robot: &R) -> Vec<SVector<f64, N>> {
    let spec = robot.spec();
    let mut rng = SplitMix(7);
    (0..POSES)
        .map(|_| {
            SVector::from_fn(|i, _| {
                let (lo, hi) = spec.links[i].limits.unwrap_or(match spec.links[i].joint {
                    JointKind::Revolute => (-std::f64::consts::PI, std::f64::consts::PI),
                    JointKind::Prismatic => (0.0, 0.5),
                });
                lo + (hi - lo) * rng.unit()
            })
        })
        .collect()
}

fn run<R: Robot<N>, const N: usize>(robot: &R, out: &mut Vec<String>) {
    let qs = joint_values(robot);
    let options = IkOptions::default();
    let mut times = Vec::with_capacity(POSES);
    let mut solved = 0;
    for q in &qs {
        let want = robot.forward_kinematics(q);
        let target = IkTarget::Pose(want);
        let start = Instant::now();
        let result = solve(robot, &target, &SVector::zeros(), &options);
        times.push(start.elapsed().as_secs_f64() * 1e6);
        if let Ok(s) = result {
            let got = robot.forward_kinematics(&s.q);
            let dp = (got.fixed_view::<3, 1>(0, 3) - want.fixed_view::<3, 1>(0, 3)).norm();
            let r: Matrix3<f64> = got.fixed_view::<3, 3>(0, 0).into_owned();
            let rt: Matrix3<f64> = want.fixed_view::<3, 3>(0, 0).into_owned();
            let angle = turn(&r, &rt);
            if dp <= 1e-9 && angle <= 1e-9 {
                solved += 1;
            }
        }
    }
    times.sort_by(f64::total_cmp);
    println!(
        "ik/{:<10} solved {:>6.2}%  median {:>7.2} µs  p90 {:>7.2} µs  max {:>9.1} µs",
        R::NAME,
        100.0 * solved as f64 / POSES as f64,
        times[POSES / 2],
        times[POSES * 9 / 10],
        times[POSES - 1]
    );
    let rows: Vec<String> = qs
        .iter()
        .map(|q| {
            let v: Vec<String> = q.iter().map(|x| format!("{x:?}")).collect();
            format!("[{}]", v.join(", "))
        })
        .collect();
    out.push(format!("\"{}\": [{}]", R::NAME, rows.join(", ")));
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument is not used here.
    let mut poses = Vec::new();
    run(&Puma560, &mut poses);
    run(&Ur5, &mut poses);
    run(&Panda, &mut poses);
    let path = std::env::var("DH_IK_POSES")
        .unwrap_or_else(|_| format!("{}/../target/dh-ik-poses.json", env!("CARGO_MANIFEST_DIR")));
    std::fs::write(&path, format!("{{{}}}\n", poses.join(",\n"))).expect("the poses file");
    println!("joint values written to {path}");
}
