//! The C API's tests: its header is current, the goldens through it, its bad-input checks.
mod api;
mod bad_input;
mod disturbance;
mod goldens;
mod header;
