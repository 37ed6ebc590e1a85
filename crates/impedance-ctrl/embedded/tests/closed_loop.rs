//! The no_std controllers on the host: each closed-loop run finite, and its control step
//! allocation-free (a counting allocator: a run of 4,000 periods allocates exactly as often as
//! one of 10, so no period allocates; the runs' construction and their one output buffer
//! are all there is).

use impedance_ctrl_embedded_check::{Run, closed_loop};

/// Allocations made on the calling thread by `f`, counted by the global allocator that the
/// `allocation-counter` dev-dependency installs. Other threads' are not seen: a count of all
/// threads' allocations saw four made by another thread (the harness's; this binary has one
/// test) inside the two runs in 23 of 40 runs of the binary on a loaded host, and failed
/// there.
fn allocations_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let mut out = None;
    let count = allocation_counter::measure(|| out = Some(f())).count_total;
    let out = out.unwrap_or_else(|| unreachable!("measure runs its closure"));
    (out, usize::try_from(count).unwrap_or(usize::MAX))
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
