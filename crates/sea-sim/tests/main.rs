//! sea-sim's integration tests, in one test binary (one build and one link of the crate's
//! generic numeric code instead of one per file). Each file of `tests/` is a module; select one
//! file's tests by its module, e.g. `cargo test -p sea-sim --test integration sweep_cli::`. The
//! binary has one global allocator, counting per thread (`allocation-counter`'s).

mod common;

mod cli_run;
mod closed_loop;
mod exact_rig;
mod family;
mod integrators;
mod loop_allocation;
mod model_cli;
mod open_loop;
mod rig;
mod robust_inputs;
mod robust_outputs;
mod scenario;
mod simulate_cli;
mod stability;
mod sweep_cli;
mod sweep_overrides;
mod sweep_plan;
