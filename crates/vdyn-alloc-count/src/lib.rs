//! A counting global allocator for allocation-freedom tests.
//!
//! Install it in a test binary and count what the current thread allocates (tests run in
//! parallel threads; each sees only its own count):
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOC: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;
//!
//! let (allocations, _) = vdyn_alloc_count::count_allocations(|| kernel_calls());
//! assert_eq!(allocations, 0);
//! ```
#![warn(missing_docs)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Forwards to the system allocator and counts the allocations and reallocations of each
/// thread.
pub struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    ALLOCATIONS.with(|a| a.set(a.get() + 1));
}

/// Allocations and reallocations made so far by the current thread.
pub fn thread_allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: every call forwards to `System` with the caller's arguments unchanged.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Run `f` and return the number of allocations it made on this thread, with its result.
/// Counts only where [`CountingAllocator`] is the global allocator.
pub fn count_allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = thread_allocations();
    let r = f();
    (thread_allocations() - before, r)
}
