//! The wasm module's stack: 1 MiB by default on wasm32-unknown-unknown, less than the core's
//! largest animator the viewer builds (`Ripple<256, 256, K, 8, 256>` holds a 1 MiB ring and
//! is constructed by value before it is boxed). 16 MiB of linear memory is reserved for it.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_ARCH").as_deref() == Ok("wasm32") {
        println!("cargo:rustc-link-arg-cdylib=-zstack-size={}", 16 << 20);
    }
}
