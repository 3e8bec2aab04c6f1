//! The baker's integration tests, one module per subject, in one test binary (one link instead
//! of one per file): `cargo test -p waveslice-bake --test it <module>::` runs one.

mod animation_docs_keys;
mod fbm_oracles;
mod loop_bake;
mod reference_oracles;
mod scene_bake;
mod settings_rounding;
