//! Criterion benchmarks live in `benches/`. This library holds the baselines they are
//! measured against.

pub mod naive_rbf;
