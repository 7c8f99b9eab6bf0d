//! No step allocates: 10⁵ RK4 steps and 10⁵ adaptive DP45 steps with sampled output over
//! arrays; over run-time sized vectors, none after the first step.

use core::ops::ControlFlow;

use vdyn_integrate::{integrate_fixed, DormandPrince45, Options, Rk4};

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

/// The chain over a run-time sized state (the integrators' `&S` for `S = Vec<f64>`).
#[allow(clippy::ptr_arg)]
fn chain_vec(t: f64, x: &Vec<f64>, dx: &mut Vec<f64>) {
    let (mut a, mut b) = ([0.0; 2 * M], [0.0; 2 * M]);
    a.copy_from_slice(x);
    chain(t, &a, &mut b);
    dx.copy_from_slice(&b);
}

#[test]
fn run_time_sized_states_allocate_only_at_the_first_step() {
    let mut x = vec![0.0; 2 * M];
    x[M - 1] = 0.01;
    let mut rk = Rk4::new();
    let mut dp = DormandPrince45::new(Options::with_tolerances(1e-9, 1e-12)).unwrap();
    let (mut t, mut y) = (0.0, x.clone());
    rk.step(chain_vec, 0.0, &mut x, 1e-3);
    dp.advance_to(chain_vec, &mut t, &mut y, 1e-3).unwrap();

    let before = vdyn_alloc_count::thread_allocations();
    for k in 1..10_000 {
        rk.step(chain_vec, k as f64 * 1e-3, &mut x, 1e-3);
        dp.advance_to(chain_vec, &mut t, &mut y, (k + 1) as f64 * 1e-3)
            .unwrap();
    }
    let after = vdyn_alloc_count::thread_allocations();
    assert_eq!(after - before, 0, "a step allocated");
    // The same numbers as over arrays.
    let mut a = [0.0; 2 * M];
    a[M - 1] = 0.01;
    let mut rk_a = Rk4::new();
    for k in 0..10_000 {
        rk_a.step(chain, k as f64 * 1e-3, &mut a, 1e-3);
    }
    assert_eq!(a.as_slice(), x.as_slice());
}
