//! A counting global allocator, compiled only with the `count-allocations` feature (CI builds
//! the wheel with it): `std::alloc::System` behind an atomic count of the allocations
//! (`alloc`, `alloc_zeroed`, `realloc`) of every Rust thread of the extension, read from
//! Python by `sea_impedance._native._rust_allocations()`. python/tests/test_allocations.py
//! checks with it that `Controller.step` on float64 arrays with `out=` allocates nothing on
//! the Rust side. Python's and NumPy's own allocations are not counted.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use pyo3::prelude::*;

/// The allocations made so far.
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

/// [`System`], counting.
struct Counting;

// SAFETY: every call is forwarded unchanged to `System`, which upholds `GlobalAlloc`'s
// contract; the count is an atomic and allocates nothing.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract (a non-zero-size layout) is `System`'s.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: `ptr` was allocated by this allocator, that is by `System`, with `layout`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The number of Rust heap allocations (including reallocations) the extension has made
/// since it was loaded; only in a build with the `count-allocations` feature.
#[pyfunction]
pub fn _rust_allocations() -> u64 {
    ALLOCATIONS.load(Ordering::Relaxed)
}
