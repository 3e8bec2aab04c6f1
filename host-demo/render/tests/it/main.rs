//! The renderer's integration tests, one module per subject, in one test binary (one link
//! instead of one per file): `cargo test -p waveslice-render --test it <module>::` runs one.

mod render_edge_cases;
mod render_extremes;
mod render_files;
mod render_flat_surface;
mod render_fresnel;
mod render_paper_view;
mod render_projection_mock;
mod render_top_down_uniformity;
