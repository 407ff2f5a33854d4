//! The generator's cost against the number of joints: planar chains of 2 to 12 revolute joints
//! (every function derived, compacted and formatted), and the bundled Panda.
//!
//! `cargo bench -p dh-verify --bench expansion`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use dh_model::ValidSpec;

/// A planar chain of `n` unit links with point-ish masses and small inertias.
fn planar_chain(n: usize) -> ValidSpec {
    let mut text =
        String::from("name = \"planar\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\n");
    for i in 0..n {
        text += &format!(
            "[[link]]\na = {}\nmass = {}\ncom = [-0.4, 0.01, 0.0]\ninertia = [0.001, 0.01, 0.01, 0.0, 0.0, 0.0]\n",
            0.5 + 0.05 * i as f64,
            1.0 + 0.1 * i as f64
        );
    }
    ValidSpec::from_toml_str(&text).expect("a valid chain")
}

fn expansion(c: &mut Criterion) {
    let mut group = c.benchmark_group("expand_planar_chain");
    group.sample_size(10);
    for n in [2, 3, 4, 6, 8, 10, 12] {
        let spec = planar_chain(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &spec, |b, spec| {
            b.iter(|| black_box(dh_codegen::expand_pretty(spec, "Chain").unwrap()))
        });
    }
    group.finish();
    let panda = ValidSpec::from_toml_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/robots/panda.toml"
    ))
    .unwrap();
    c.bench_function("expand_panda", |b| {
        b.iter(|| black_box(dh_codegen::expand_pretty(&panda, "Panda").unwrap()))
    });
}

criterion_group!(benches, expansion);
criterion_main!(benches);
