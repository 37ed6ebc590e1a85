//! The no_std controllers on the host: each closed-loop run finite, and its control step
//! allocation-free (a counting allocator: a run of 4,000 periods allocates exactly as often as
//! one of 10, so no period allocates; the runs' construction and their one output buffer
//! are all there is).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use impedance_ctrl_embedded_check::{Run, closed_loop};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` (the tests of this file run one at a time: `allocations_of` is
/// called by one test only).
fn allocations_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let out = f();
    (out, ALLOCATIONS.load(Ordering::Relaxed) - before)
}

#[test]
fn every_run_is_finite_and_its_steps_allocate_nothing() {
    for run in Run::ALL {
        let (short, few) = allocations_of(|| closed_loop(run, 10));
        let (long, many) = allocations_of(|| closed_loop(run, 4_000));
        let long = long.unwrap_or_else(|e| panic!("{run:?}: {e:?}"));
        assert!(short.is_ok(), "{run:?}");
        assert_eq!(long.len(), 8_000, "{run:?}");
        assert!(
            long.iter().all(|v| v.is_finite()),
            "{run:?}: a non-finite command"
        );
        assert_eq!(
            few, many,
            "{run:?}: 10 periods allocate {few} times, 4,000 periods {many}"
        );
    }
}
