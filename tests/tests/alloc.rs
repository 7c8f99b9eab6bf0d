//! The generated kernels never touch the heap: a counting global allocator sees zero
//! allocations over 10^5 calls of `derivatives` and `outputs` of every model.

use vdyn_alloc_count::count_allocations;
use vdyn_kernels::{
    quarter_car, tractor_semitrailer_air, tractor_semitrailer_air_4axle, tractor_semitrailer_leaf,
};
use vdyn_model::{Model, Vector};

#[global_allocator]
static GLOBAL: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;

/// Allocations made while running `f` on this thread.
fn count(f: impl FnOnce()) -> usize {
    count_allocations(f).0
}

fn calls<M: Model>(n: usize) -> (usize, f64) {
    let p = M::default_params();
    let mut x = M::equilibrium(&p);
    let mut u = M::Input::zeros();
    let mut dx = M::State::zeros();
    let mut y = M::Output::zeros();
    let mut checksum = 0.0;
    let allocations = count(|| {
        for i in 0..n {
            let s = (i as f64 * 1e-3).sin();
            u.as_mut()[0] = 0.01 * s;
            x.as_mut()[M::N_COORD] = 0.1 * s;
            M::derivatives(i as f64, &x, &u, &p, &mut dx);
            M::outputs(i as f64, &x, &u, &p, &mut y);
            checksum += dx.as_ref()[M::N_STATE - 1] + y.as_ref()[0];
        }
    });
    (allocations, checksum)
}

#[test]
fn kernels_do_not_allocate() {
    for (name, (allocations, checksum)) in [
        ("quarter_car", calls::<quarter_car::Kernel>(100_000)),
        ("leaf", calls::<tractor_semitrailer_leaf::Kernel>(100_000)),
        ("air", calls::<tractor_semitrailer_air::Kernel>(100_000)),
        (
            "air_4axle",
            calls::<tractor_semitrailer_air_4axle::Kernel>(100_000),
        ),
    ] {
        assert!(checksum.is_finite(), "{name}: non-finite results");
        assert_eq!(
            allocations, 0,
            "{name}: {allocations} allocations in 1e5 kernel calls"
        );
    }
}

#[test]
fn setting_a_parameter_does_not_allocate_either() {
    // Params::set re-derives and re-solves the statics in fixed-size arrays.
    let mut p = tractor_semitrailer_air::Params::new();
    let allocations = count(|| {
        p.set("c_tyre", 3000.0).unwrap();
    });
    assert_eq!(allocations, 0);
}

#[test]
fn the_counter_counts() {
    let allocations = count(|| {
        let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
        assert_eq!(v.len(), 3);
    });
    assert!(allocations > 0, "the counting allocator saw no allocation");
}
