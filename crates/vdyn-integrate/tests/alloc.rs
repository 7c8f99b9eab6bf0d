//! No step allocates: 10⁵ RK4 steps and 10⁵ adaptive DP45 steps with sampled output.

use core::ops::ControlFlow;

use vdyn_integrate::{integrate_fixed, DormandPrince45, Options};

#[global_allocator]
static GLOBAL: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;

const M: usize = 25;

/// A 50-state damped spring chain.
fn chain(_t: f64, x: &[f64; 2 * M], dx: &mut [f64; 2 * M]) {
    for i in 0..M {
        let ql = if i == 0 { 0.0 } else { x[i - 1] };
        let qr = if i + 1 == M { x[i] } else { x[i + 1] };
        dx[i] = x[M + i];
        dx[M + i] = 100.0 * (ql - 2.0 * x[i] + qr) - 0.5 * x[M + i];
    }
}

#[test]
fn integrators_do_not_allocate() {
    let mut x0 = [0.0; 2 * M];
    x0[M - 1] = 0.01;
    let mut dp = DormandPrince45::new(Options::with_tolerances(1e-9, 1e-12)).unwrap();
    let mut samples = 0u64;

    let before = vdyn_alloc_count::thread_allocations();
    let fixed = integrate_fixed(chain, 0.0, x0, 1e-3, 100_000, |_, _| {
        ControlFlow::Continue(())
    })
    .unwrap();
    let times = (0..100_000).map(|k| k as f64 * 1e-3);
    let adaptive = dp
        .solve_at(chain, 0.0, x0, times, |_, _| {
            samples += 1;
            ControlFlow::Continue(())
        })
        .unwrap();
    let after = vdyn_alloc_count::thread_allocations();

    assert_eq!(fixed.stats.accepted, 100_000);
    assert!(adaptive.stats.accepted >= 100_000, "{:?}", adaptive.stats);
    assert_eq!(samples, 100_000);
    assert_eq!(after - before, 0, "integration allocated");
}
