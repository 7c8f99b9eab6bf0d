//! What users compare: ns per `derivatives` call and per RK4 step of every compiled-in
//! model, the cost of the RK4 stability check run before every scenario (linearisation,
//! eigenvalues, the limiting mode's shape), and scenarios per second of a short study scenario (200 m at 80 km/h, 1 s
//! transient: 10 000 recorded steps with road, outputs and DLC statistics).
//!
//! `cargo bench -p vdyn-study --features bench --bench kernels`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vdyn_integrate::Rk4;
use vdyn_model::{ModelAbi, ParamSet};
use vdyn_sim::check_rk4_step;
use vdyn_study::{run_scenario, scenarios, Catalog, StudyConfig, Variants};

fn per_model(c: &mut Criterion, m: &'static ModelAbi) {
    let Ok(p) = ParamSet::new(m) else {
        return;
    };
    let x = p.equilibrium().to_vec();
    let u = vec![0.0; m.n_input()];
    let v = p.values();
    let mut g = c.benchmark_group(m.name);
    g.throughput(Throughput::Elements(1));
    g.bench_function("derivatives", |b| {
        let mut dx = vec![0.0; m.n_state];
        b.iter(|| {
            let r = m.derivatives(0.0, black_box(&x), black_box(&u), v, &mut dx);
            black_box((&dx, r.is_ok()));
        })
    });
    g.bench_function("rk4_step_1ms", |b| {
        let mut rk = Rk4::new();
        let mut s = x.clone();
        b.iter(|| {
            rk.step(
                |t, x, dx| {
                    let r = m.derivatives(t, x, &u, v, dx);
                    black_box(r.is_ok());
                },
                0.0,
                &mut s,
                1e-3,
            );
            black_box(&s);
        })
    });
    g.bench_function("rk4_step_check", |b| {
        b.iter(|| black_box(check_rk4_step(black_box(&p), &[], 1e-3)))
    });
    g.finish();
}

fn kernels(c: &mut Criterion) {
    for m in vdyn_kernels::MODELS {
        per_model(c, m);
    }
}

fn scenario(c: &mut Criterion) {
    let Ok(catalog) = Catalog::new(vdyn_kernels::MODELS) else {
        return;
    };
    let cfg = StudyConfig {
        roads: vec!["C".into()],
        speeds_kmh: vec![80.0],
        length_m: 200.0,
        transient_s: 1.0,
        ramp_s: 1.0,
        ..StudyConfig::default()
    };
    let mut g = c.benchmark_group("scenario_200m_80kmh");
    g.sample_size(10);
    g.throughput(Throughput::Elements(1));
    let Ok(variants) = Variants::of(&catalog, &cfg) else {
        return;
    };
    for key in scenarios(&cfg, &variants) {
        g.bench_function(key.model.as_str(), |b| {
            b.iter(|| black_box(run_scenario(&catalog, &cfg, &key).map(|r| r.samples)))
        });
    }
    g.finish();
}

criterion_group!(benches, kernels, scenario);
criterion_main!(benches);
