//! The `waveslice` command line and what only it needs: the one-command demo, the gallery of
//! every scene, the paper's figures, rendered animations with artificial splashes and foam, and the
//! validation report with its charts, and [`pipeline::scene_to_blob`], the one scene-to-blob
//! orchestration they share.
//! The pipeline stages are crates of their own (see `docs/architecture.md`):
//! `waveslice-frames`, `waveslice-mps`, `waveslice-bake`, `waveslice-render`.
pub mod blob_render;
pub mod cli_values;
pub mod demo;
pub mod figures;
/// Foam for rendering (shared with the browser viewer through the player crate).
pub use waveslice_player::foam;
pub mod gallery;
pub mod pipeline;
pub mod splashes;
pub mod validate;
