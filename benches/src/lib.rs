//! Criterion benchmarks live in `benches/`: `rbf.rs` (the network against the baselines
//! below, the batch path, the pulp pass) and `controller_step.rs` (the whole
//! `ImpedanceController::step` against the network's own step). `cargo xtask bench` runs both
//! and writes `docs/performance.md`. This library holds the baselines they are measured
//! against: the straightforward implementation ([`naive_rbf`]) and, on x86-64, the C
//! intrinsics floor of the same algorithms (`floor`), and the weight pass written with pulp
//! ([`pulp_pass`]). [`paper_step`] holds what the step benchmarks and the `nn_steps` example
//! step on; [`paired`] times two benchmarks interleaved, for the ratios both programs report.

#[cfg(target_arch = "x86_64")]
pub mod floor;
pub mod naive_rbf;
pub mod paired;
pub mod paper_step;
pub mod pulp_pass;
