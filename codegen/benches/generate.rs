//! Code-generation time per shipped spec: parse, assemble, solve, check, emit and format.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};

fn generate(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs");
    let mut group = c.benchmark_group("generate");
    group.sample_size(10);
    for name in [
        "quarter_car",
        "tractor_semitrailer_leaf",
        "tractor_semitrailer_air",
    ] {
        let path = dir.join(format!("{name}.toml"));
        group.bench_function(name, |b| {
            b.iter(|| {
                vdyn_codegen::generate_file(&path)
                    .map(|g| g.pretty().len())
                    .unwrap_or(0)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, generate);
criterion_main!(benches);
