//! The batched sines and cosines of generated code (`dh_runtime::trig::sin_cos`) against the
//! platform's `sin_cos` called once per angle, for 1 to 8 angles in [-2, 2].
//!
//! `cargo bench -p dh-verify --bench trig`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dh_verify::states::States;

const STATES: usize = 256;

fn angles<const K: usize>() -> Vec<[f64; K]> {
    let mut x = States(0x2545_F491_4F6C_DD1D);
    (0..STATES)
        .map(|_| core::array::from_fn(|_| x.uniform() * 4.0 - 2.0))
        .collect()
}

fn bench_k<const K: usize>(c: &mut Criterion) {
    let a = angles::<K>();
    let mut group = c.benchmark_group(format!("trig/{K}"));
    let mut i = 0usize;
    group.bench_function("dh_runtime::trig::sin_cos", |b| {
        b.iter(|| {
            i = (i + 1) & (STATES - 1);
            black_box(&dh_runtime::trig::sin_cos(*black_box(&a[i])));
        })
    });
    let mut j = 0usize;
    group.bench_function("platform sin_cos", |b| {
        b.iter(|| {
            j = (j + 1) & (STATES - 1);
            black_box(&black_box(&a[j]).map(f64::sin_cos));
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_k::<1>(c);
    bench_k::<2>(c);
    bench_k::<4>(c);
    bench_k::<6>(c);
    bench_k::<7>(c);
    bench_k::<8>(c);
}

criterion_group!(trig, benches);
criterion_main!(trig);
