//! Shared fixtures for the benchmarks live in `waveslice::synthetic`; this crate only hosts `benches/`.
