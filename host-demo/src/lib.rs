//! The `waveslice` command line and what only it needs: the one-command demo, the paper's
//! figures, rendered animations with artificial splashes, and the validation report with
//! its charts. The pipeline stages are crates of their own (see `docs/architecture.md`):
//! `waveslice-frames`, `waveslice-mps`, `waveslice-bake`, `waveslice-render`.
pub mod demo;
pub mod figures;
pub mod showcase;
pub mod splashes;
pub mod validate;
