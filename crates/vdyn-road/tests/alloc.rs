//! `RoadInput::fill` and profile look-ups allocate nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use vdyn_model::Track;
use vdyn_road::{RoadClass, RoadInput, RoadSpec};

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
    let before = ALLOCS.load(Ordering::SeqCst);
    for k in 0..100_000 {
        input.fill(k as f64 * 1e-3, &mut u);
        acc += u[0] + u[5];
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "fill allocated");
}
