#!/usr/bin/env bash
# The browser viewer's CI step, for .ci/run to call in one line (after `cargo test --workspace`,
# whose `test`-profile waveslice binary it reuses):
#
#     host-demo/viewer/ci-step.sh
#
# Installs what the test needs when it is missing (the wasm32-unknown-unknown target with rustup;
# Debian's chromium and python3 with apt-get), then runs test-in-browser.sh: the module built
# for wasm32, the page served by `waveslice view`, checked in headless Chromium. About a minute
# after the installs (the module's cold release build is most of it).
set -euo pipefail
cd "$(dirname "$0")/../.."

step() { printf '\n==> %s\n' "$*"; }
fail() { printf 'CI FAILED: %s\n' "$*" >&2; exit 1; }

step "browser viewer: the wasm32-unknown-unknown target"
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown || fail "cannot install the wasm32-unknown-unknown target with rustup"
fi

step "browser viewer: chromium and python3 (Debian packages)"
missing=()
command -v chromium >/dev/null || missing+=(chromium)
command -v python3 >/dev/null || missing+=(python3)
if [ "${#missing[@]}" -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || fail "apt-get update failed"
  apt-get install -y -qq "${missing[@]}" >/dev/null || fail "cannot install ${missing[*]} with apt-get"
fi

step "browser viewer: host-demo/viewer/test-in-browser.sh"
host-demo/viewer/test-in-browser.sh || fail "the browser viewer's test failed (rerun: host-demo/viewer/test-in-browser.sh; logs in target/viewer-test)"
