//! impedance-ctrl's integration tests, in one test binary (one build and one link of the
//! crate's generic numeric code instead of one per file). Each file of `tests/` is a module;
//! select one file's tests by its module, e.g.
//! `cargo test -p impedance-ctrl --test integration estimation_choice -- --nocapture`. The
//! binary has one global allocator, counting per thread (`allocation-counter`'s).

mod common;
mod estimation_support;

mod allocation;
mod config;
mod contact;
mod contact_onset;
mod estimation_allocation;
mod estimation_choice;
mod estimation_closed_forms;
mod estimation_contact;
mod estimation_controller;
mod estimation_model_observer;
mod estimation_stage;
mod gravity_baseline;
mod joint_sea;
mod joint_space;
mod lyapunov;
mod math_doc;
mod nn_fit;
mod output_limits;
mod regressor_noise;
mod robustness;
mod spec;
mod staged;
mod step_fuzz;
