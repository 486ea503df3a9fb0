//! A counting global allocator: the proof that a per-tick call allocates
//! nothing (construction may allocate, a control tick may not).
//!
//! The test binary installs it once and wraps the per-tick calls in
//! [`allocations_in`]:
//!
//! ```
//! #[global_allocator]
//! static ALLOC: balance_testkit::CountingAlloc = balance_testkit::CountingAlloc;
//!
//! fn main() {
//!     let mut buf = Vec::with_capacity(8);
//!     let (n, _) = balance_testkit::allocations_in(|| buf.extend([1.0f64; 8]));
//!     assert_eq!(n, 0, "the capacity was reserved before");
//!     let (n, _) = balance_testkit::allocations_in(|| buf.push(2.0));
//!     assert_eq!(n, 1, "growing reallocates");
//! }
//! ```
//!
//! Counting is per thread, so tests running in parallel do not disturb each
//! other. Without the allocator installed nothing is counted (every count
//! is zero), which is why `tests/alloc` checks that it counts.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: the thread-local may already be gone while a thread exits.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// A global allocator that forwards to the system allocator and counts
/// allocations (and reallocations, which may move) per thread.
pub struct CountingAlloc;

// SAFETY: forwards every call unchanged to the system allocator.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// Runs `f` and returns how many allocations it made on this thread, with
/// its result.
pub fn allocations_in<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = f();
    let after = ALLOCATIONS.with(Cell::get);
    (after - before, r)
}
