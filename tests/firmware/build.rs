//! Puts `memory.x` on the linker search path, so `link.x` of cortex-m-rt finds it, and bakes
//! into `OUT_DIR`, with the project's own code:
//!
//! - the paper-sized fixtures (`waveslice_bake::presets::paper_fixture`: the built-in synthetic
//!   scene at Table 5's sizes, no simulation), for the digests binary;
//! - with the `variants` feature, every core variant of the benches' chart
//!   (`waveslice_benches::CORE_VARIANTS`, the same function the chart and the criterion benches
//!   call), with `variants.rs` listing them for the variants binary's `include!`.
use std::{env, fs, path::PathBuf};

use waveslice_bake::animation::SceneKind;
use waveslice_bake::baker::bake_sequence;
use waveslice_bake::presets::paper_fixture;

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    fs::write(out.join("memory.x"), include_bytes!("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    for (kind, name) in [
        (SceneKind::Surge, "paper-surge.wsb"),
        (SceneKind::Ripple, "paper-ripple.wsb"),
        (SceneKind::Whirlpool, "paper-whirlpool.wsb"),
    ] {
        let (sequence, settings) = paper_fixture(kind);
        let (bytes, _) = bake_sequence(&sequence, &settings).unwrap_or_else(|e| panic!("baking {name}: {e}"));
        fs::write(out.join(name), bytes).unwrap();
    }
    #[cfg(feature = "variants")]
    bake_variants(&out);
}

#[cfg(feature = "variants")]
fn bake_variants(out: &std::path::Path) {
    use std::fmt::Write as _;

    use waveslice_benches::{CORE_VARIANTS, scene};

    let (_, sequence) = scene();
    let mut list = String::from("/// `(criterion id, K, blob)` of every chart variant, in table order.\n");
    list.push_str("static VARIANTS: &[(&str, u32, &[u8])] = &[\n");
    for (i, v) in CORE_VARIANTS.iter().enumerate() {
        let name = format!("variant-{i}.wsb");
        fs::write(out.join(&name), v.blob(&sequence)).unwrap();
        writeln!(
            list,
            "    ({:?}, {}, include_bytes!(concat!(env!(\"OUT_DIR\"), \"/{name}\"))),",
            v.id, v.slices
        )
        .unwrap();
    }
    list.push_str("];\n");
    fs::write(out.join("variants.rs"), list).unwrap();
}
