//! rbfnn's integration tests, in one test binary (one build and one link of the crate's
//! generic numeric code instead of one per file). Each file of `tests/` is a module; a file
//! that needs a feature is compiled only with it (what its `required-features` said when it
//! was a test target of its own), so that the binary builds under every feature set the
//! tests run with (`tools/nostd_check.sh`: `--no-default-features --features libm`, and with
//! `alloc,serde`). Select one file's tests by its module, e.g.
//! `cargo test -p rbfnn --test integration adapt::`.

mod common;

#[cfg(all(feature = "fit", feature = "serde"))]
mod adapt;
#[cfg(feature = "alloc")]
mod alloc;
#[cfg(feature = "batch")]
mod basis;
#[cfg(feature = "batch")]
mod errors;
mod exp;
#[cfg(feature = "fit")]
mod fit;
#[cfg(feature = "alloc")]
mod grid;
#[cfg(feature = "alloc")]
mod limits;
mod no_alloc;
#[cfg(feature = "serde")]
mod serde;
// The staged step's tests build the paper's grid on the heap (`common::paper_grid`); they
// never ran without `alloc`.
#[cfg(feature = "alloc")]
mod staged;
