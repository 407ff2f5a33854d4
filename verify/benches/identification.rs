//! The per-sample costs of `dh-verify identify`, which bound its time on a long log: the base
//! regressor from its tape, and the fold of its rows into the least-squares factors, for the
//! Puma 560 with its motors (6 joints, 58 base parameters).
//!
//! `cargo bench -p dh-verify --bench identification`. The whole run on an hour of 1 kHz data
//! is measured with the command line (docs/performance.md, "Identification").

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dh_model::ValidSpec;
use dh_verify::identification::Identifiable;
use dh_verify::identification::least_squares::Accumulator;
use dh_verify::states::States;

const STATES: usize = 256;

fn benches(c: &mut Criterion) {
    let spec = ValidSpec::from_toml_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/robots/puma560-motors.toml"
    ))
    .unwrap();
    let model = Identifiable::new(&spec).unwrap();
    let (n, b) = (model.dof(), model.base_count());
    let mut x = States(0x2545_F491_4F6C_DD1D);
    let states: Vec<Vec<f64>> = (0..STATES)
        .map(|_| (0..3 * n).map(|_| x.uniform() * 4.0 - 2.0).collect())
        .collect();
    let mut group = c.benchmark_group("identification/puma560-motors");
    let mut evaluator = model.evaluator();
    let mut y = vec![0.0; n * b];
    let mut i = 0usize;
    group.bench_function("base regressor (tape), per sample", |bench| {
        bench.iter(|| {
            i = (i + 1) & (STATES - 1);
            let s = black_box(&states[i]);
            evaluator.evaluate(&s[..n], &s[n..2 * n], &s[2 * n..], &mut y);
            black_box(&y);
        })
    });
    let rows: Vec<Vec<f64>> = states
        .iter()
        .map(|s| {
            evaluator.evaluate(&s[..n], &s[n..2 * n], &s[2 * n..], &mut y);
            y.clone()
        })
        .collect();
    let tau = vec![1.0; n];
    let mut acc = Accumulator::new(n, b);
    let mut k = 0usize;
    group.bench_function("fold into the QR factors, per sample", |bench| {
        bench.iter(|| {
            k = (k + 1) & (STATES - 1);
            acc.push(black_box(&rows[k]), &tau);
        })
    });
    group.finish();
}

criterion_group!(group, benches);
criterion_main!(group);
