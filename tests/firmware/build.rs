//! Puts `memory.x` on the linker search path, so `link.x` of cortex-m-rt finds it, and bakes
//! the paper-sized fixtures (`waveslice_bake::presets::paper_fixture`: the built-in synthetic
//! scene at Table 5's sizes, no simulation) into `OUT_DIR`, with the project's own baker.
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
}
