//! The C API's tests: its header is current, its bad-input checks, and the goldens through it.
mod header;
