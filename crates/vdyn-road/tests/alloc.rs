//! `RoadInput::fill` and profile look-ups allocate nothing.

use vdyn_model::Track;
use vdyn_road::{RoadClass, RoadInput, RoadSpec};

#[global_allocator]
static GLOBAL: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;

#[test]
fn fill_allocates_nothing() {
    let road = RoadSpec::new(RoadClass::C, 1).generate().unwrap();
    let input = RoadInput::new(
        road,
        25.0,
        vec![0.0, 5.0, 6.3],
        vec![Track::Left, Track::Right, Track::Left],
    )
    .unwrap();
    let mut u = [0.0; 6];
    let mut acc = 0.0;
    let before = vdyn_alloc_count::thread_allocations();
    for k in 0..100_000 {
        input.fill(k as f64 * 1e-3, &mut u);
        acc += u[0] + u[5];
    }
    let after = vdyn_alloc_count::thread_allocations();
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "fill allocated");
}
