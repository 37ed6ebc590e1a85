//! The estimation stage's step allocates nothing, with every part on: a counting global
//! allocator watches it (as `allocation.rs` does for the controller's step).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use impedance_ctrl::estimation::{
    ContactConfig, EstimationConfig, EstimationStage, ForceSource, RawActuator, RawSample,
    VelocitySource,
};
use nalgebra::Vector2;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only allocations of the thread under test count (the test harness runs others).
    static WATCHED: Cell<bool> = const { Cell::new(false) };
}

/// Allocations made by `f` on this thread.
fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    WATCHED.with(|w| w.set(true));
    f();
    WATCHED.with(|w| w.set(false));
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHED.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Three blocks of 100 steps through a contact (tare, observers, detector all on): the
/// fewest allocations a block made is zero (the best of three tolerates a rare one-off
/// allocation outside the stage, as in `allocation.rs`).
#[test]
fn stage_step_allocates_nothing() {
    let mut stage = EstimationStage::new(EstimationConfig {
        velocities: VelocitySource::Observed { bandwidth: 100.0 },
        actuator_velocities: None,
        force: ForceSource::Observed { bandwidth: 25.0 },
        tare_window: Some(0.01),
        contact: Some(ContactConfig {
            on: 0.5,
            off: 0.2,
            dwell: 0.002,
            time_constant: 0.005,
        }),
        gate_force: false,
    })
    .unwrap();
    let sample = |k: usize| {
        let t = k as f64 * 1e-3;
        RawSample {
            position: Vector2::new(t.cos(), t.sin()),
            velocity: None,
            actuator: Some(RawActuator {
                position: Vector2::new(t, 0.0),
                velocity: None,
                transmission: None,
            }),
            force: Vector2::new(0.0, if (k / 30) % 2 == 1 { 2.0 } else { 0.0 }),
        }
    };
    stage.step(&sample(0), 1e-3).unwrap();
    let mut contacts = 0;
    let fewest = (0..3)
        .map(|b| {
            allocations_in(|| {
                for k in 1..=100 {
                    let e = std::hint::black_box(stage.step(&sample(b * 100 + k), 1e-3).unwrap());
                    contacts += usize::from(e.contact == Some(0.0));
                }
            })
        })
        .min()
        .unwrap();
    assert!(contacts > 0, "the run passes through contact onsets");
    assert_eq!(fewest, 0);
}
