//! Steps per second of RK4 and DP45 on a 50-state linear oscillator chain.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vdyn_integrate::{DormandPrince45, Options, Rk4};

const M: usize = 25;
type State = [f64; 2 * M];

/// 25 unit masses in a chain of springs (k = 1000) and dampers (c = 2), fixed at one end.
fn chain(_t: f64, x: &State, dx: &mut State) {
    let (k, c) = (1000.0, 2.0);
    for i in 0..M {
        let (q, v) = (x[i], x[M + i]);
        let (ql, vl) = if i == 0 {
            (0.0, 0.0)
        } else {
            (x[i - 1], x[M + i - 1])
        };
        let (qr, vr) = if i + 1 == M {
            (q, v)
        } else {
            (x[i + 1], x[M + i + 1])
        };
        dx[i] = v;
        dx[M + i] = k * (ql - 2.0 * q + qr) + c * (vl - 2.0 * v + vr);
    }
}

fn initial() -> State {
    let mut x = [0.0; 2 * M];
    for (i, xi) in x.iter_mut().take(M).enumerate() {
        *xi = 0.01 * (i as f64 * 0.3).sin();
    }
    x
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("chain50");
    g.throughput(Throughput::Elements(1000));
    g.bench_function("rk4_1000_steps", |b| {
        b.iter(|| {
            let mut x = initial();
            let mut rk = Rk4::new();
            for k in 0..1000 {
                rk.step(chain, k as f64 * 1e-3, &mut x, 1e-3);
            }
            black_box(x)
        })
    });
    g.bench_function("dp45_fixed_1000_steps", |b| {
        let mut dp = DormandPrince45::new(Options::default()).expect("valid options");
        b.iter(|| {
            let mut x = initial();
            for k in 0..1000 {
                let _ = dp.step_fixed(chain, k as f64 * 1e-3, &mut x, 1e-3);
            }
            black_box(x)
        })
    });
    g.finish();
    // Adaptive: report time per accepted step via the printed stats.
    let mut dp = DormandPrince45::new(Options::with_tolerances(1e-6, 1e-9)).expect("valid options");
    let (mut t, mut x) = (0.0, initial());
    let stats = dp
        .advance_to(chain, &mut t, &mut x, 1.0)
        .expect("integrates");
    println!("dp45 adaptive, 1 s of the chain at rtol 1e-6: {stats:?}");
    c.bench_function("chain50/dp45_adaptive_1s", |b| {
        b.iter(|| {
            let mut dp =
                DormandPrince45::new(Options::with_tolerances(1e-6, 1e-9)).expect("valid options");
            let (mut t, mut x) = (0.0, initial());
            black_box(dp.advance_to(chain, &mut t, &mut x, 1.0))
        })
    });
}

criterion_group!(benches, steps);
criterion_main!(benches);
