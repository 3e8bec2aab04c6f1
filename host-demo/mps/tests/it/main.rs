//! The MPS solver's integration tests, one module per subject, in one test binary (one link
//! instead of one per file): `cargo test -p waveslice-mps --test it <module>::` runs one.

mod docs_table;
mod mps_determinism;
mod mps_docs_keys;
mod mps_docs_setups;
mod mps_guards;
mod mps_scene;
mod mps_stabilised;
mod mps_throughput;
mod mps_validation;
mod mps_wavemaker;
