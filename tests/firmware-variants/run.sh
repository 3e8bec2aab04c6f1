#!/usr/bin/env bash
# Builds the variants firmware (release; its build script bakes every core variant of the
# benches' chart, waveslice_benches::CORE_VARIANTS) and runs it under QEMU mps2-an386 with
# -icount shift=0; writes benches/out/m4_variants.csv (criterion_id,m4_instructions_per_frame),
# which `cargo run --release -p waveslice-benches --bin speed_accuracy` reads. Fails unless the
# firmware exits successfully and reports every variant.
#
# Installs nothing. Needs: qemu-system-arm, and the rustup target thumbv7em-none-eabihf.
# CARGO_TARGET_DIR defaults to tests/firmware-variants/target.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
target_dir="${CARGO_TARGET_DIR:-$here/target}"
case "$target_dir" in
    /*) ;;
    *) target_dir="$(pwd)/$target_dir" ;;
esac
export CARGO_TARGET_DIR="$target_dir"

die() {
    echo "firmware-variants: FAIL: $*" >&2
    exit 1
}

command -v qemu-system-arm > /dev/null || die "qemu-system-arm not found on PATH"
command -v cargo > /dev/null || die "cargo not found on PATH"

cd "$here"
cargo build --release || die "cargo build --release failed"
elf="$CARGO_TARGET_DIR/thumbv7em-none-eabihf/release/waveslice-firmware-variants"
[[ -f "$elf" ]] || die "no firmware at $elf"

set +e
output="$(timeout 600 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" < /dev/null 2>&1)"
status=$?
set -e
printf '%s\n' "$output"
[[ $status -ne 124 ]] || die "QEMU timed out after 600 s"
[[ $status -eq 0 ]] || die "QEMU / firmware exited with status $status"
done_count="$(printf '%s\n' "$output" | sed -n 's/^variants_done=\([0-9]*\)$/\1/p')"
[[ -n "$done_count" ]] || die "firmware printed no variants_done= line"
rows="$(printf '%s\n' "$output" | sed -n 's/^variant=\([^|]*\)|bytes=[0-9]*|instructions_per_frame=\([0-9]*\)$/"\1",\2/p')"
[[ "$(printf '%s\n' "$rows" | grep -c .)" -eq "$done_count" ]] || die "expected $done_count variant lines"
csv="$here/../../benches/out/m4_variants.csv"
{
    echo "criterion_id,m4_instructions_per_frame"
    printf '%s\n' "$rows"
} > "$csv"
echo "firmware-variants: OK: wrote $csv ($done_count variants)"
