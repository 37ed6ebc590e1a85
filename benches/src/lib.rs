//! Criterion benchmarks live in `benches/`. This library holds the baselines they are
//! measured against: the straightforward implementation ([`naive_rbf`]) and, on x86-64, the
//! C intrinsics floor of the same algorithms (`floor`), and the weight pass written with pulp
//! ([`pulp_pass`]).

#[cfg(target_arch = "x86_64")]
pub mod floor;
pub mod naive_rbf;
pub mod pulp_pass;
