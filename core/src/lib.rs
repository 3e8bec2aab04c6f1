//! # waveslice-core
//!
//! The run-time half of the *stochastic extension method* of Tsedendorj & Chiba: a 2D water
//! simulation, baked into a [`blob`] on a PC, is extended into an animated 3D height field by
//! giving each of K transverse slices its own simulation frame, shifted in time by fBm noise
//! (eq. 5, 6), and reconstructing the surface with a Gaussian filter (eq. 7).
//!
//! `#![no_std]`, no `alloc`, no `unsafe`, no panics on any input. The per-frame path uses
//! integers only, so results are bit-exact on every target (x86-64 and a Cortex-M4 model are compared in CI).
//!
//! ## Layers
//!
//! | module | owns | uses |
//! |---|---|---|
//! | [`limits`] | every size and range limit, with the range texts errors quote | — |
//! | [`fixed_point`] | the documented integer helpers and formats | — |
//! | [`rng`] | SplitMix64, the one seeded generator (SPEC §4) | — |
//! | `invariant` (private) | the fallback for a state an earlier check rules out: loud in debug builds | — |
//! | [`error`] | one small error type per operation | `fixed_point`, `limits` |
//! | [`blob`] | the binary format: checked zero-copy parse and in-place emit | `error`, `fixed_point`, `invariant`, `limits` |
//! | [`kernel`] | the integer Gaussian weights | `fixed_point`, `limits` |
//! | [`profile`] | bake time: particles → integer column profiles (SPEC §3) | `blob`, `error`, `fixed_point`, `kernel`, `limits` |
//! | [`noise`] | the Q1.14 fBm table: bilinear periodic lookup, monotonicity check | `fixed_point`, `invariant` |
//! | [`sampler`] | eq. (5)/(6): the frame each slice shows at clock τ | `blob`, `fixed_point`, `noise` |
//! | [`query`] | points (locate, bilinear blend), slope scales and integer normals | `blob`, `fixed_point` |
//! | [`height_field`] | the one interface of the three scenes and its vocabulary ([`Settings`], [`RowReport`], [`RowOutOfRange`]) | `blob`, `error`, `invariant`, `query` |
//! | [`surge`] | eq. (7): per-row reconstruction in fixed point (z kernel, line window, row sums), splashes per slice, point heights | `blob`, `error`, `fixed_point`, `height_field`, `invariant`, `kernel`, `limits`, `noise`, `query`, `sampler` |
//! | [`ripple`] | Algorithm 2b: D rotated surging fields, streamed through a ring of rows, averaged | `blob`, `error`, `fixed_point`, `height_field`, `surge` |
//! | [`whirlpool`] | log-spiral slices: the parameter plane (whole, or in tiles held from their first use to their last: [`LeanWhirlpool`]), sampled through the baked per-cell map | `blob`, `error`, `fixed_point`, `height_field`, `invariant`, `surge` |
//! | [`splashes`] | artificial splashes around the real ones: seeded spawn, ballistic flight, lifetime | `error`, `limits`, `rng`, `surge` |
//! | [`foam`] | foam intensity on a coarse grid: steep crests of any height field's rows and splash particles as sources, decay, upsampled rows | `error`, `height_field`, `invariant`, `limits`, `query`, `surge` |
//! | [`disturbance`] | the disturbance layer (a damped integer wave equation on a coarse grid, impulses, moving sources), [`Disturbed`] over any scene, the tick clock, `velocity_at` and `footprint_height` | `blob`, `error`, `fixed_point`, `height_field`, `invariant`, `query` |
//!
//! Each module uses only those above it, so the imports form no circle. The scenes build on
//! the [`Surge`]: a ripple direction and the whirlpool's parameter plane are each one.
//!
//! ## Determinism
//!
//! The core never reads a clock or an entropy source: the caller passes the time (τ, in noise
//! rows) and the blob carries the noise. No cargo feature changes a numeric result.
//!
//! ## Features
//!
//! - `serde` (off): `Serialize`/`Deserialize` for [`FramePolicy`] and
//!   [`NoiseFilter`](blob::NoiseFilter) by their names (`"clamp"`, `"lpf"`, …), without `std`,
//!   for the host's animation files. The firmware builds without it.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// The panic-free claim above, enforced: tests may unwrap and index.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::indexing_slicing)
)]

pub mod blob;
pub mod disturbance;
pub mod error;
pub mod fixed_point;
pub mod foam;
pub mod height_field;
mod invariant;
pub mod kernel;
pub mod limits;
pub mod noise;
pub mod profile;
pub mod query;
pub mod ripple;
pub mod rng;
pub mod sampler;
pub mod splashes;
pub mod surge;
pub mod whirlpool;

pub use blob::{Blob, FramePolicy};
pub use disturbance::{Disturbance, Disturbed, TickClock};
pub use error::{BlobError, EmitError, Found, ProfileError, SettingsError, SplashError, UnknownName};
pub use fixed;
pub use foam::{Foam, FoamError, FoamMesh, FoamSettings};
pub use height_field::{HeightField, RowOutOfRange, RowReport, Settings};
pub use query::{QueryError, QueryPoint, SlopeScale};
pub use ripple::Ripple;
pub use splashes::{ArtificialSplash, ArtificialSplashes, SpawnReport, SplashSettings};
#[allow(deprecated)]
pub use surge::Animator;
pub use surge::{KERNEL_CAPACITY, PlacedSplash, Surge};
pub use whirlpool::{LeanWhirlpool, Whirlpool};

#[cfg(test)]
mod tests {
    extern crate std;
    use std::string::String;
    use std::vec::Vec;

    /// Each module's files, by the name the layers table gives it.
    const SOURCES: &[(&str, &[&str])] = &[
        ("limits", &[include_str!("limits.rs")]),
        ("fixed_point", &[include_str!("fixed_point.rs")]),
        ("rng", &[include_str!("rng.rs")]),
        ("invariant", &[include_str!("invariant.rs")]),
        ("error", &[include_str!("error.rs")]),
        (
            "blob",
            &[
                include_str!("blob/mod.rs"),
                include_str!("blob/emit.rs"),
                include_str!("blob/header.rs"),
                include_str!("blob/parse.rs"),
                include_str!("blob/scene.rs"),
            ],
        ),
        ("kernel", &[include_str!("kernel.rs")]),
        ("profile", &[include_str!("profile.rs")]),
        ("noise", &[include_str!("noise.rs")]),
        ("sampler", &[include_str!("sampler.rs")]),
        ("query", &[include_str!("query.rs")]),
        ("height_field", &[include_str!("height_field.rs")]),
        (
            "surge",
            &[
                include_str!("surge/mod.rs"),
                include_str!("surge/cells.rs"),
                include_str!("surge/kernel.rs"),
                include_str!("surge/sums.rs"),
                include_str!("surge/window.rs"),
            ],
        ),
        (
            "ripple",
            &[
                include_str!("ripple/mod.rs"),
                include_str!("ripple/geometry.rs"),
                include_str!("ripple/sample.rs"),
            ],
        ),
        (
            "whirlpool",
            &[
                include_str!("whirlpool/mod.rs"),
                include_str!("whirlpool/lean.rs"),
                include_str!("whirlpool/tiles.rs"),
            ],
        ),
        ("splashes", &[include_str!("splashes.rs")]),
        ("foam", &[include_str!("foam.rs")]),
        (
            "disturbance",
            &[
                include_str!("disturbance/mod.rs"),
                include_str!("disturbance/clock.rs"),
                include_str!("disturbance/disturbed.rs"),
                include_str!("disturbance/error.rs"),
                include_str!("disturbance/sample.rs"),
                include_str!("disturbance/source.rs"),
            ],
        ),
    ];

    /// The modules a file's code (not its comments or its test module) names as `crate::…`.
    fn uses(file: &str, into: &mut Vec<String>) {
        let code = file.split("\n#[cfg(test)]\nmod tests").next().unwrap_or(file);
        for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
            for (i, _) in line.match_indices("crate::") {
                let name: String =
                    line[i + 7..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
                if !into.contains(&name) {
                    into.push(name);
                }
            }
        }
    }

    #[test]
    fn the_layers_table_is_the_import_graph_and_it_has_no_circle() {
        // Rows of the table: "//! | [`name`] | owns | `a`, `b` |" (or "`name` (private)").
        let mut rows: Vec<(String, Vec<String>)> = Vec::new();
        for line in
            include_str!("lib.rs").lines().filter(|l| l.starts_with("//! | [`") || l.starts_with("//! | `"))
        {
            let cells: Vec<&str> = line.split(" | ").collect();
            let name = cells[1].split('`').nth(1).unwrap();
            let listed = cells.last().unwrap().trim_end_matches(" |").split(", ");
            let listed = listed.filter(|u| *u != "—").map(|u| String::from(u.trim_matches('`'))).collect();
            rows.push((String::from(name), listed));
        }
        let names: Vec<&str> = rows.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, SOURCES.iter().map(|(n, _)| *n).collect::<Vec<_>>(), "the table's modules");
        for (i, ((name, listed), (_, files))) in rows.iter().zip(SOURCES).enumerate() {
            let mut used = Vec::new();
            for file in *files {
                uses(file, &mut used);
            }
            used.retain(|u| u != name);
            used.sort();
            let mut listed = listed.clone();
            listed.sort();
            assert_eq!(used, listed, "what `{name}` uses, against its row of the layers table");
            for u in &used {
                let at = names.iter().position(|n| n == u);
                assert!(at.is_some_and(|at| at < i), "`{name}` uses `{u}`, which is not above it");
            }
        }
    }
}
