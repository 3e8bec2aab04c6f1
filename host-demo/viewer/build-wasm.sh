#!/usr/bin/env bash
# Builds the viewer's WebAssembly module (release, wasm32-unknown-unknown) and copies it next to
# the page: host-demo/viewer/page/waveslice_viewer.wasm, where `waveslice view` and
# `waveslice demo` find it at run time (or set WAVESLICE_VIEWER_WASM to another file).
#
# Needs the target: rustup target add wasm32-unknown-unknown
# Honours CARGO_TARGET_DIR (default: the workspace's target/).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
target_dir="${CARGO_TARGET_DIR:-$root/target}"

if command -v rustup >/dev/null && ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  echo "build-wasm.sh: the wasm32-unknown-unknown target is not installed; run: rustup target add wasm32-unknown-unknown" >&2
  exit 1
fi

# No debug info in the module (the release profile keeps line tables for the host's tools).
(cd "$root" && RUSTFLAGS="${RUSTFLAGS:-} -C target-feature=+simd128" CARGO_PROFILE_RELEASE_DEBUG=false CARGO_PROFILE_RELEASE_STRIP=debuginfo \
  cargo build --release --target wasm32-unknown-unknown -p waveslice-viewer --lib)

built="$target_dir/wasm32-unknown-unknown/release/waveslice_viewer.wasm"
cp "$built" "$here/page/waveslice_viewer.wasm"
echo "wrote $here/page/waveslice_viewer.wasm ($(wc -c <"$here/page/waveslice_viewer.wasm") bytes)"
