//! What users compare: ns per `derivatives` call and per RK4 step of every compiled-in
//! model, the cost of the RK4 stability check run before every scenario (linearisation,
//! eigenvalues, the limiting mode's shape), and scenarios per second of a short study scenario (200 m at 80 km/h, 1 s
//! transient: 10 000 recorded steps with road, outputs and DLC statistics).
//!
//! `cargo bench -p vdyn-study --bench kernels`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vdyn_integrate::Rk4;
use vdyn_model::{Model, Vector};
use vdyn_study::{check_rk4_step, run_scenario, scenarios, StudyConfig, Variants};

fn per_model<M: Model>(c: &mut Criterion) {
    let p = M::default_params();
    let x = M::equilibrium(&p);
    let u = M::Input::zeros();
    let mut g = c.benchmark_group(M::NAME);
    g.throughput(Throughput::Elements(1));
    g.bench_function("derivatives", |b| {
        let mut dx = M::State::zeros();
        b.iter(|| {
            M::derivatives(0.0, black_box(&x), black_box(&u), &p, &mut dx);
            black_box(&dx);
        })
    });
    g.bench_function("rk4_step_1ms", |b| {
        let mut rk = Rk4::new();
        let mut s = x;
        b.iter(|| {
            rk.step(
                |t, x, dx| M::derivatives(t, x, &u, &p, dx),
                0.0,
                &mut s,
                1e-3,
            );
            black_box(&s);
        })
    });
    g.bench_function("rk4_step_check", |b| {
        b.iter(|| black_box(check_rk4_step::<M>(black_box(&p), &[], 1e-3)))
    });
    g.finish();
}

fn kernels(c: &mut Criterion) {
    for name in vdyn_kernels::MODEL_NAMES {
        vdyn_kernels::with_model!(name, |M| per_model::<M>(c));
    }
}

fn scenario(c: &mut Criterion) {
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
    let Ok(variants) = Variants::of::<vdyn_kernels::Models>(&cfg) else {
        return;
    };
    for key in scenarios(&cfg, &variants) {
        g.bench_function(key.model.as_str(), |b| {
            b.iter(|| {
                black_box(run_scenario::<vdyn_kernels::Models>(&cfg, &key).map(|r| r.samples))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, kernels, scenario);
criterion_main!(benches);
