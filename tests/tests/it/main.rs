//! The cross-crate integration tests, one module per subject, in one test binary (one link
//! instead of one per file): `cargo test -p waveslice-tests --test it <module>::` runs one.

mod blob_format;
mod blob_messages;
mod core_query;
mod core_sampling;
mod core_scenes;
mod core_scenes_vs_reference;
mod core_vs_reference;
mod determinism;
mod disturbance;
mod m4_counts;
