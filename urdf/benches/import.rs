//! How long importing a URDF takes: parsing, the chain, the DH frames, the lumped inertias and
//! the validated spec (the Panda with its hand: 13 links, 11 joints).

use criterion::{Criterion, criterion_group, criterion_main};
use dh_urdf::{ImportOptions, import_str};

fn import(c: &mut Criterion) {
    for (file, tip) in [
        ("panda.urdf", "panda_hand_tcp"),
        ("ur5_robot.urdf", "tool0"),
        ("so101.urdf", "gripper_frame_link"),
    ] {
        let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(path).unwrap();
        let options = ImportOptions {
            tip: Some(tip.to_string()),
            ..ImportOptions::default()
        };
        c.bench_function(&format!("import/{file}"), |b| {
            b.iter(|| import_str(std::hint::black_box(&text), &options).unwrap())
        });
    }
}

criterion_group!(benches, import);
criterion_main!(benches);
