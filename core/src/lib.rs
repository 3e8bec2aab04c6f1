//! waveslice core.
#![no_std]
