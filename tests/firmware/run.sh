#!/usr/bin/env bash
# Builds a Cortex-M4 firmware binary (release) and runs it under QEMU mps2-an386 with
# -icount shift=0.
#
#   run.sh            the digests check: the build script bakes the paper-sized fixtures; fails
#                     unless the firmware exits successfully and prints every one of the host's
#                     golden digests (waveslice_goldens, read from its `goldens` binary); writes
#                     the instruction counts it printed to m4_counts.csv, which the host test
#                     `m4_counts` checks blob_info::CORTEX_M4_INSTRUCTIONS and the README against.
#   run.sh variants   instructions per frame of every core variant of the benches' chart
#                     (waveslice_benches::CORE_VARIANTS, baked by the build script with the
#                     `variants` feature); writes benches/out/m4_variants.csv
#                     (criterion_id,m4_instructions_per_frame), which
#                     `cargo run --release -p waveslice-benches --bin speed_accuracy` reads.
#
# Installs nothing. Needs: qemu-system-arm, and the target thumbv7em-none-eabihf of
# rust-toolchain.toml (rustup installs it on first use, or `rustup toolchain install`).
# CARGO_TARGET_DIR defaults to tests/firmware/target for the firmware; the goldens binary is
# built in the workspace's own target directory (test profile: what `cargo test` built).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
mode="${1:-digests}"
case "$mode" in
    digests) name=firmware bin=waveslice-firmware features=() qemu_timeout=300 ;;
    variants) name=firmware-variants bin=waveslice-firmware-variants features=(--features variants) qemu_timeout=600 ;;
    *) echo "usage: $0 [digests|variants]" >&2; exit 2 ;;
esac

die() {
    echo "$name: FAIL: $*" >&2
    exit 1
}

# A relative CARGO_TARGET_DIR means relative to the caller's directory.
caller_target_dir="${CARGO_TARGET_DIR:-}"
case "$caller_target_dir" in
    "" | /*) ;;
    *) caller_target_dir="$(pwd)/$caller_target_dir" ;;
esac
target_dir="${caller_target_dir:-$here/target}"

command -v qemu-system-arm > /dev/null ||
    die "qemu-system-arm not found on PATH (Debian/Ubuntu: apt-get install -y qemu-system-arm)"
command -v cargo > /dev/null || die "cargo not found on PATH"
if command -v rustup > /dev/null && ! rustup target list --installed | grep -qx thumbv7em-none-eabihf; then
    die "rust target thumbv7em-none-eabihf missing (run rustup toolchain install in the repository: rust-toolchain.toml lists it)"
fi

(cd "$here" && CARGO_TARGET_DIR="$target_dir" cargo build --release --bin "$bin" "${features[@]}") ||
    die "cargo build --release failed"
elf="$target_dir/thumbv7em-none-eabihf/release/$bin"
[[ -f "$elf" ]] || die "no firmware at $elf"

set +e
output="$(timeout "$qemu_timeout" qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" < /dev/null 2>&1)"
status=$?
set -e
printf '%s\n' "$output"
[[ $status -ne 124 ]] || die "QEMU timed out after $qemu_timeout s"
[[ $status -eq 0 ]] || die "QEMU / firmware exited with status $status"

# The value of KEY in the firmware's `KEY=value` lines.
printed() { printf '%s\n' "$output" | sed -n "s/^$1=\([0-9a-fx]*\)$/\1/p" | head -1; }

if [[ "$mode" == variants ]]; then
    done_count="$(printed variants_done)"
    [[ -n "$done_count" ]] || die "firmware printed no variants_done= line"
    rows="$(printf '%s\n' "$output" | sed -n 's/^variant=\([^|]*\)|bytes=[0-9]*|instructions_per_frame=\([0-9]*\)$/"\1",\2/p')"
    [[ "$(printf '%s\n' "$rows" | grep -c .)" -eq "$done_count" ]] || die "expected $done_count variant lines"
    csv="$root/benches/out/m4_variants.csv"
    {
        echo "criterion_id,m4_instructions_per_frame"
        printf '%s\n' "$rows"
    } > "$csv"
    echo "$name: OK: wrote $csv ($done_count variants)"
    exit 0
fi

# The goldens, from the one copy the firmware compiled in too (waveslice_goldens), printed by
# its host binary: the firmware checks them itself, this checks what it printed.
goldens_target=()
[[ -z "$caller_target_dir" ]] || goldens_target=(--target-dir "$caller_target_dir")
goldens="$(cd "$root" && cargo run --quiet --profile test -p waveslice-goldens --bin goldens "${goldens_target[@]}")" ||
    die "cannot run the goldens binary (cargo run --profile test -p waveslice-goldens)"
golden_of() {
    local value
    value="$(printf '%s\n' "$goldens" | sed -n "s/^$1=\(0x[0-9a-f]\{16\}\)$/\1/p")"
    [[ -n "$value" ]] || die "the goldens binary printed no $1"
    echo "$value"
}
# Printed line, golden (disturbance_digest: the scripted disturbance sequence, replayed by the
# firmware's own build of waveslice_goldens::disturbance_digest).
for pair in digest:GOLDEN_HEIGHTS height_at_digest:GOLDEN_HEIGHT_AT splash_digest:GOLDEN_SPLASHES \
    ripple_digest:GOLDEN_RIPPLE whirlpool_digest:GOLDEN_WHIRLPOOL paper_surge_digest:GOLDEN_PAPER_SURGE \
    paper_ripple_digest:GOLDEN_PAPER_RIPPLE paper_whirlpool_digest:GOLDEN_PAPER_WHIRLPOOL \
    lean_whirlpool_digest:GOLDEN_WHIRLPOOL paper_lean_whirlpool_digest:GOLDEN_PAPER_WHIRLPOOL \
    paper_surge_fast_digest:GOLDEN_PAPER_SURGE_FAST paper_height_at_digest:GOLDEN_PAPER_HEIGHT_AT \
    normals_digest:GOLDEN_NORMALS disturbance_digest:GOLDEN_DISTURBANCE; do
    line="${pair%%:*}"
    want="$(golden_of "${pair##*:}")"
    got="$(printed "$line")"
    [[ -n "$got" ]] || die "firmware printed no $line= line"
    [[ "$got" == "$want" ]] || die "$line $got differs from ${pair##*:} = $want (tests/goldens)"
done

# The disturbance layer's budgets at the paper's 128 x 128 mesh (issue 25): reported, not failed,
# like every instruction count; its RAM is a size, fixed by the types.
ram="$(printed disturbance_ram_bytes)"
[[ -n "$ram" && "$ram" -le 16384 ]] || echo "$name: warning: the disturbance layer takes ${ram:-?} bytes of RAM (budget 16384)" >&2
per_frame="$(printed disturbance_instructions_per_frame)"
[[ -n "$per_frame" && "$per_frame" -le 176000 ]] ||
    echo "$name: warning: the disturbance layer takes ${per_frame:-?} instructions per frame (budget 176000)" >&2

printf '%s\n' "$output" | grep -q '^instructions_per_tick=40$' ||
    echo "$name: warning: SysTick did not count 40 instructions per tick (see instructions_per_tick above)" >&2

# The measured instruction counts, one data file: the host test `m4_counts` (tests/tests) fails
# when blob_info::CORTEX_M4_INSTRUCTIONS or the README's table no longer quote it. Instruction
# counts are not a correctness check (the digests are): a change is reported, not a failure.
counts="$here/m4_counts.csv"
previous="$(cat "$counts" 2>/dev/null || true)"
{
    echo "name,instructions"
    for key in instructions_per_frame ripple_instructions_per_frame whirlpool_instructions_per_frame \
        paper_surge_instructions_per_frame paper_ripple_instructions_per_frame \
        paper_whirlpool_instructions_per_frame paper_lean_whirlpool_instructions_per_frame \
        paper_surge_fast_instructions_per_frame instructions_per_query paper_instructions_per_query \
        normals_instructions_per_frame disturbance_instructions_per_frame disturbance_step_instructions \
        disturbance_rows_instructions velocity_instructions_per_query footprint_instructions_per_query \
        disturbed_height_at_instructions_per_query disturbance_ram_bytes; do
        value="$(printf '%s\n' "$output" | sed -n "s/.*\b${key}=\([0-9]*\)$/\1/p" | head -1)"
        [[ -n "$value" ]] || die "firmware printed no $key= line"
        echo "$key,$value"
    done
} > "$counts"
if [[ "$(cat "$counts")" == "$previous" ]]; then
    echo "$name: the counts in $counts are unchanged"
else
    echo "$name: warning: the counts changed; wrote $counts (commit it, then cargo test -p waveslice-tests m4_counts names the tables to update)" >&2
    diff <(printf '%s\n' "$previous") "$counts" >&2 || true
fi
echo "$name: OK: digests $(printed digest), $(printed height_at_digest) (height_at), $(printed normals_digest) (normals) and $(printed splash_digest), the tiny ripple's and whirlpool's $(printed ripple_digest) and $(printed whirlpool_digest) (the lean whirlpool's too), the paper-sized surge's, ripple's and whirlpool's $(printed paper_surge_digest), $(printed paper_ripple_digest) and $(printed paper_whirlpool_digest) (the lean whirlpool's too), the paper-sized surge's without shared frames $(printed paper_surge_fast_digest) and its height_at $(printed paper_height_at_digest) match the host's golden digests"
