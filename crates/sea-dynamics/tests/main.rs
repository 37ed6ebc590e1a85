//! sea-dynamics' integration tests, in one test binary (one build and one link instead of one
//! per file). Each file of `tests/` is a module; a file that needs a feature is compiled only
//! with it (what its `required-features` said when it was a test target of its own), so that
//! the binary builds under every feature set the tests run with (`tools/nostd_check.sh`:
//! `--no-default-features --features libm,alloc,serde`). Select one file's tests by its module,
//! e.g. `cargo test -p sea-dynamics --test integration mjcf::`.

mod common;

mod closed_form;
mod contact;
mod energy;
mod identities;
mod kinematics;
mod lagrangian;
#[cfg(feature = "alloc")]
mod mjcf;
mod plants;
mod readme;
#[cfg(feature = "serde")]
mod serde;
#[cfg(feature = "alloc")]
mod urdf;
mod validation;
