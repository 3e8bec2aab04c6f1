//! The files crate's integration tests, one module per subject, in one test binary:
//! `cargo test -p waveslice-files --test it <module>::` runs one.

mod inputs;
mod outputs;
