//! No step allocates: 10⁵ RK4 steps and 10⁵ adaptive DP45 steps with sampled output.

use core::ops::ControlFlow;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use vdyn_integrate::{integrate_fixed, DormandPrince45, Options};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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

// One test only, so no other test thread allocates while this one counts.
#[test]
fn integrators_do_not_allocate() {
    let mut x0 = [0.0; 2 * M];
    x0[M - 1] = 0.01;
    let mut dp = DormandPrince45::new(Options::with_tolerances(1e-9, 1e-12)).unwrap();
    let mut samples = 0u64;

    let before = ALLOCS.load(Ordering::SeqCst);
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
    let after = ALLOCS.load(Ordering::SeqCst);

    assert_eq!(fixed.stats.accepted, 100_000);
    assert!(adaptive.stats.accepted >= 100_000, "{:?}", adaptive.stats);
    assert_eq!(samples, 100_000);
    assert_eq!(after - before, 0, "integration allocated");
}
