//! Puts `memory.x` on the linker search path and bakes every core variant of the benches' chart
//! (`waveslice_benches::CORE_VARIANTS`, the same function the chart and the criterion benches
//! call) into `OUT_DIR`, with `variants.rs` listing them for `include!`.
use std::fmt::Write as _;
use std::{env, fs, path::PathBuf};

use waveslice_benches::{CORE_VARIANTS, scene};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    fs::write(out.join("memory.x"), include_bytes!("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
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
