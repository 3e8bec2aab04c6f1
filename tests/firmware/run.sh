#!/usr/bin/env bash
# Builds the Cortex-M4 firmware (release; its build script bakes the paper-sized fixtures) and
# runs it under QEMU mps2-an386 with -icount shift=0; fails unless it exits successfully and
# prints every one of the host's golden digests.
#
# Installs nothing. Needs: qemu-system-arm, and the rustup target thumbv7em-none-eabihf.
# CARGO_TARGET_DIR defaults to tests/firmware/target.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

# A relative CARGO_TARGET_DIR means relative to the caller's directory.
target_dir="${CARGO_TARGET_DIR:-$here/target}"
case "$target_dir" in
    /*) ;;
    *) target_dir="$(pwd)/$target_dir" ;;
esac
export CARGO_TARGET_DIR="$target_dir"

die() {
    echo "firmware: FAIL: $*" >&2
    exit 1
}

command -v qemu-system-arm > /dev/null ||
    die "qemu-system-arm not found on PATH (Debian/Ubuntu: apt-get install -y qemu-system-arm)"
command -v cargo > /dev/null || die "cargo not found on PATH"
if command -v rustup > /dev/null && ! rustup target list --installed | grep -qx thumbv7em-none-eabihf; then
    die "rust target thumbv7em-none-eabihf missing (rustup target add thumbv7em-none-eabihf)"
fi

# The golden digest is the host test's: read it from there so the two cannot drift apart
# silently (the firmware also compiles it in and exits with failure on a mismatch).
determinism="$here/../tests/determinism.rs"
golden="$(sed -n 's/.*GOLDEN_HEIGHTS: u64 = 0x\([0-9a-fA-F_]*\);.*/\1/p' "$determinism" | tr -d _ | tr A-F a-f)"
[[ -n "$golden" ]] || die "could not read GOLDEN_HEIGHTS from $determinism"
golden="0x$golden"
golden_splashes="$(sed -n 's/.*GOLDEN_SPLASHES: u64 = 0x\([0-9a-fA-F_]*\);.*/\1/p' "$determinism" | tr -d _ | tr A-F a-f)"
[[ -n "$golden_splashes" ]] || die "could not read GOLDEN_SPLASHES from $determinism"
golden_splashes="0x$golden_splashes"

golden_of() {
    local value
    value="$(sed -n "s/.*const $1: u64 = 0x\([0-9a-fA-F_]*\);.*/\1/p" "$determinism" | tr -d _ | tr A-F a-f)"
    [[ -n "$value" ]] || die "could not read $1 from $determinism"
    echo "0x$value"
}
golden_ripple="$(golden_of GOLDEN_RIPPLE)"
golden_whirlpool="$(golden_of GOLDEN_WHIRLPOOL)"
golden_paper_surge="$(golden_of GOLDEN_PAPER_SURGE)"
golden_paper_ripple="$(golden_of GOLDEN_PAPER_RIPPLE)"
golden_paper_whirlpool="$(golden_of GOLDEN_PAPER_WHIRLPOOL)"

cd "$here"
cargo build --release || die "cargo build --release failed"
elf="$CARGO_TARGET_DIR/thumbv7em-none-eabihf/release/waveslice-firmware"
[[ -f "$elf" ]] || die "no firmware at $elf"

set +e
output="$(timeout 300 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" < /dev/null 2>&1)"
status=$?
set -e
printf '%s\n' "$output"

[[ $status -ne 124 ]] || die "QEMU timed out after 300 s"
[[ $status -eq 0 ]] || die "QEMU / firmware exited with status $status"
digest="$(printf '%s\n' "$output" | sed -n 's/^digest=\(0x[0-9a-f]*\)$/\1/p')"
[[ -n "$digest" ]] || die "firmware printed no digest= line"
[[ "$digest" == "$golden" ]] || die "digest $digest differs from golden $golden (tests/tests/determinism.rs)"
splash_digest="$(printf '%s\n' "$output" | sed -n 's/^splash_digest=\(0x[0-9a-f]*\)$/\1/p')"
[[ -n "$splash_digest" ]] || die "firmware printed no splash_digest= line"
[[ "$splash_digest" == "$golden_splashes" ]] ||
    die "splash digest $splash_digest differs from golden $golden_splashes (tests/tests/determinism.rs)"
golden_height_at="$(golden_of GOLDEN_HEIGHT_AT)"
height_at_digest="$(printf '%s\n' "$output" | sed -n 's/^height_at_digest=\(0x[0-9a-f]*\)$/\1/p')"
[[ -n "$height_at_digest" ]] || die "firmware printed no height_at_digest= line"
[[ "$height_at_digest" == "$golden_height_at" ]] ||
    die "height_at digest $height_at_digest differs from golden $golden_height_at (tests/tests/determinism.rs)"
for scene in ripple whirlpool paper_surge paper_ripple paper_whirlpool; do
    want="golden_$scene"
    got="$(printf '%s\n' "$output" | sed -n "s/^${scene}_digest=\(0x[0-9a-f]*\)$/\1/p")"
    [[ -n "$got" ]] || die "firmware printed no ${scene}_digest= line"
    [[ "$got" == "${!want}" ]] || die "$scene digest $got differs from golden ${!want} (tests/tests/determinism.rs)"
done
# The measured table `waveslice inspect` quotes (waveslice_bake::blob_info::CORTEX_M4_INSTRUCTIONS):
# warn, not fail, when it no longer says what this run printed (instruction counts are not a
# correctness check; the digests are).
table="$here/../../host-demo/bake/src/blob_info.rs"
stale=0
while read -r name want; do
    got="$(printf '%s\n' "$output" | sed -n "s/.*\b${name}=\([0-9]*\)$/\1/p" | head -1)"
    if [[ "$got" != "$want" ]]; then
        echo "firmware: warning: $name printed ${got:-nothing}, CORTEX_M4_INSTRUCTIONS in $table says $want" >&2
        stale=1
    fi
done < <(sed -n 's/^ *("\([a-z_]*instructions_per_frame\)", "[^"]*", [0-9]*, [0-9]*, [0-9]*, \([0-9_]*\)),$/\1 \2/p' "$table" | awk '{ gsub("_", "", $2); print $1, $2 }')
if [[ $stale -eq 0 ]]; then
    echo "firmware: the measured table in $table is current"
fi
# The README's measured table quotes the same figures, digits grouped by spaces: warn when one
# of them is missing there (so that no stale copy survives a change of the core).
readme="$here/../../README.md"
grouped() { printf '%s' "$1" | rev | sed 's/\([0-9]\{3\}\)/\1 /g; s/ $//' | rev; }
for name in instructions_per_frame ripple_instructions_per_frame whirlpool_instructions_per_frame \
    paper_surge_instructions_per_frame paper_ripple_instructions_per_frame \
    paper_whirlpool_instructions_per_frame paper_surge_fast_instructions_per_frame instructions_per_query; do
    got="$(printf '%s\n' "$output" | sed -n "s/.*\b${name}=\([0-9]*\)$/\1/p" | head -1)"
    [[ -n "$got" ]] || continue
    grep -qF "$(grouped "$got")" "$readme" ||
        echo "firmware: warning: $name printed $got, which $readme does not quote (as $(grouped "$got"))" >&2
done
printf '%s\n' "$output" | grep -q '^instructions_per_tick=40$' ||
    echo "firmware: warning: SysTick did not count 40 instructions per tick (see instructions_per_tick above)" >&2
echo "firmware: OK: digests $digest, $height_at_digest (height_at) and $splash_digest, the tiny ripple's and whirlpool's $golden_ripple and $golden_whirlpool, and the paper-sized surge's, ripple's and whirlpool's $golden_paper_surge, $golden_paper_ripple and $golden_paper_whirlpool match the host's golden digests"
