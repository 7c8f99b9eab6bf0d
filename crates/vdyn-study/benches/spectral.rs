//! The spectral study of the default pair (leaf and air, roads A–F × 20–100 km/h: 108
//! model cells, 162 ΔDLC cells), on one core, and its parts: one air cell (statistical
//! linearisation to the fixed point) and one leaf speed (six roads, one pass).
//!
//! `cargo bench -p vdyn-study --features bench --bench spectral`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use vdyn_model::ParamSet;
use vdyn_road::{RoadClass, RoadSpec};
use vdyn_spectral::{RoadSpectrum, SpectralModel};
use vdyn_study::{spectral_study, Catalog, StudyConfig, AIR_MODEL, LEAF_MODEL};

fn bench(c: &mut Criterion) {
    let catalog = Catalog::new(vdyn_kernels::MODELS).expect("distinct names");
    let config = StudyConfig::default();
    let mut g = c.benchmark_group("spectral");
    g.sample_size(10);
    g.bench_function("default_pair_162_cells", |b| {
        b.iter(|| black_box(spectral_study(&catalog, black_box(&config)).map(|o| o.cells.len())))
    });
    let model = |name: &str| {
        let m = catalog.get(name).expect("shipped").0;
        SpectralModel::new(&ParamSet::new(m).expect("defaults")).expect("linearisable")
    };
    let roads: Vec<RoadSpectrum> = RoadClass::ALL[..6]
        .iter()
        .map(|&k| RoadSpectrum::of(&config.road_spec(k, 1)).expect("valid road"))
        .collect();
    let air = model(AIR_MODEL);
    let c_road = RoadSpectrum::of(&RoadSpec {
        n_min: config.n_min,
        n_max: config.n_max,
        ..RoadSpec::new(RoadClass::C, 1)
    })
    .expect("valid road");
    g.bench_function("air_cell_C_60kmh", |b| {
        b.iter(|| black_box(air.cell(&c_road, 60.0 / 3.6, None).map(|x| x.iterations)))
    });
    let leaf = model(LEAF_MODEL);
    g.bench_function("leaf_six_roads_60kmh", |b| {
        b.iter(|| black_box(leaf.cells(&roads, 60.0 / 3.6).map(|x| x.len())))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
