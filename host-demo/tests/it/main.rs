//! The CLI's and the pipeline's integration tests, one module per subject, in one test binary
//! (one link instead of one per file): `cargo test -p waveslice --test it <module>::` runs one.

mod bundled_animation;
mod cli_bake_forms;
mod cli_demo;
mod cli_external_frames;
mod cli_figures;
mod cli_hostile;
mod cli_implausible_blobs;
mod cli_messages;
mod cli_validate;
mod cli_values_props;
mod cli_view;
mod cli_view_hostile;
mod pipeline;
mod render_spray_and_foam;
