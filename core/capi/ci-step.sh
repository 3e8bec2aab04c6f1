#!/usr/bin/env bash
# The C API from C, end to end (core/capi/README.md, "From C"):
#
#   1. the host static library (release) and the C example examples/digest.c built with plain
#      `cc` against it, run on the committed fixtures: its digests must be the Rust goldens
#      (tests/goldens, printed by `cargo run -p waveslice-goldens --bin goldens`); the same
#      example linked against the shared library must print the same;
#   2. the thumbv7em-none-eabihf static library (profile capi-firmware: the Rust firmware's
#      code generation) and the C firmware firmware/*.c built with arm-none-eabi-gcc and
#      newlib-nano, run under QEMU mps2-an386 with -icount shift=0: the same digests, and its
#      instructions per frame against the Rust firmware's (tests/firmware/m4_counts.csv): the
#      surge's frame must be within 2 % (the Rust firmware's own count moves by up to 1.4 % when
#      code elsewhere in it changes its layout); the others are reported;
#   0. the committed header is what cbindgen generates now (the test `header::`, feature
#      `header-check`, which the README's `cargo test --workspace` leaves out);
#   3. the flash each handle kind's API takes (arm-none-eabi-size of one firmware per kind,
#      less one without any) and the RAM (its storage struct), printed as a table.
#
# Installs what it lacks with apt-get (a C compiler, gcc-arm-none-eabi,
# libnewlib-arm-none-eabi, qemu-system-arm). Needs cargo and the target thumbv7em-none-eabihf
# (rust-toolchain.toml lists it). Writes into CARGO_TARGET_DIR (default: the workspace's
# target/) and $CARGO_TARGET_DIR/capi-c/. Exit status 0 only if every check passed.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
name=capi-c

die() {
    echo "$name: FAIL: $*" >&2
    exit 1
}
note() { echo "$name: $*"; }

# --- tools --------------------------------------------------------------------------------
missing=()
command -v cc > /dev/null || missing+=(gcc libc6-dev)
command -v arm-none-eabi-gcc > /dev/null || missing+=(gcc-arm-none-eabi)
# newlib-nano: the hard-float multilib's libc_nano.a (absent without libnewlib-arm-none-eabi).
if ! command -v arm-none-eabi-gcc > /dev/null ||
    [[ ! -f "$(arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
        -print-file-name=libc_nano.a)" ]]; then
    missing+=(libnewlib-arm-none-eabi)
fi
command -v qemu-system-arm > /dev/null || missing+=(qemu-system-arm)
if [[ ${#missing[@]} -gt 0 ]]; then
    note "installing ${missing[*]} with apt-get"
    command -v apt-get > /dev/null || die "missing ${missing[*]} and no apt-get to install them"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq || die "apt-get update failed (installing ${missing[*]})"
    apt-get install -y -qq "${missing[@]}" > /dev/null || die "apt-get install ${missing[*]} failed"
fi
command -v cargo > /dev/null || die "cargo not found on PATH"
if command -v rustup > /dev/null && ! rustup target list --installed | grep -qx thumbv7em-none-eabihf; then
    die "rust target thumbv7em-none-eabihf missing (run rustup toolchain install in the repository: rust-toolchain.toml lists it)"
fi

case "${CARGO_TARGET_DIR:-}" in
    "") target_dir="$root/target" ;;
    /*) target_dir="$CARGO_TARGET_DIR" ;;
    *) target_dir="$(pwd)/$CARGO_TARGET_DIR" ;;
esac
export CARGO_TARGET_DIR="$target_dir"
out="$target_dir/capi-c"
mkdir -p "$out"
fixtures="$root/tests/fixtures"
blobs=("$fixtures/tiny.wsb" "$fixtures/tiny-ripple.wsb" "$fixtures/tiny-whirlpool.wsb")

# --- the header -----------------------------------------------------------------------------
note "checking include/waveslice.h against cbindgen (cargo test -p waveslice-capi --features header-check --test it header::)"
header_log="$out/header-check.log"
(cd "$root" && cargo test -p waveslice-capi --features header-check --test it header::) > "$header_log" 2>&1 ||
    { cat "$header_log" >&2; die "include/waveslice.h is stale or the header check failed (regenerate: WAVESLICE_BLESS=1 cargo test -p waveslice-capi --features header-check --test it header::)"; }
grep -q "test result: ok. [1-9]" "$header_log" || { cat "$header_log" >&2; die "the header check ran no test"; }
note "OK: the committed header is current"

# --- the goldens --------------------------------------------------------------------------
goldens="$(cd "$root" && cargo run --quiet --profile test -p waveslice-goldens --bin goldens)" ||
    die "cannot run the goldens binary (cargo run --profile test -p waveslice-goldens --bin goldens)"
golden_of() {
    local value
    value="$(printf '%s\n' "$goldens" | sed -n "s/^$1=\(0x[0-9a-f]\{16\}\)$/\1/p")"
    [[ -n "$value" ]] || die "the goldens binary printed no $1"
    echo "$value"
}
# The value of KEY in `KEY=value` lines of $2.
printed() { printf '%s\n' "$2" | sed -n "s/^$1=\([0-9a-fx]*\)$/\1/p" | head -1; }
check_digests() { # $1: what, $2: its output
    local pair line want got
    for pair in digest:GOLDEN_HEIGHTS height_at_digest:GOLDEN_HEIGHT_AT splash_digest:GOLDEN_SPLASHES \
        ripple_digest:GOLDEN_RIPPLE whirlpool_digest:GOLDEN_WHIRLPOOL disturbance_digest:GOLDEN_DISTURBANCE; do
        line="${pair%%:*}"
        want="$(golden_of "${pair##*:}")"
        got="$(printed "$line" "$2")"
        [[ -n "$got" ]] || die "$1 printed no $line= line"
        [[ "$got" == "$want" ]] || die "$1: $line $got differs from ${pair##*:} = $want (tests/goldens)"
    done
}

# --- 1. host: static and shared library, the C example -----------------------------------
note "building the host library (cargo build --release -p waveslice-capi)"
build_log="$out/host-build.log"
(cd "$root" && cargo rustc --release -p waveslice-capi --lib -- --print native-static-libs) > "$build_log" 2>&1 ||
    { cat "$build_log" >&2; die "cargo build of the host library failed"; }
# The system libraries Rust's std needs beside the static library (rustc prints them).
native="$(sed -n 's/.*native-static-libs: //p' "$build_log" | tail -1)"
[[ -n "$native" ]] || native="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"
lib="$target_dir/release/libwaveslice_capi.a"
[[ -f "$lib" ]] || die "no static library at $lib"
# The digests' settings, from the Rust goldens (their one home).
(cd "$root" && cargo run --quiet --profile test -p waveslice-goldens --bin goldens -- --c-header) \
    > "$out/digest_settings.h" || die "cannot write digest_settings.h with the goldens binary"
cflags=(-std=c99 -O2 -Wall -Wextra -Werror -pedantic -I "$here/include" -I "$here/examples" -I "$out")
# shellcheck disable=SC2086 # $native is a list of linker flags.
cc "${cflags[@]}" "$here/examples/digest.c" "$lib" $native -o "$out/digest" ||
    die "cc could not build examples/digest.c against $lib"
set +e
host_output="$("$out/digest" "${blobs[@]}" 2>&1)"
status=$?
set -e
printf '%s\n' "$host_output"
[[ $status -eq 0 ]] || die "examples/digest.c (static) exited with status $status"
check_digests "examples/digest.c" "$host_output"
note "OK: the C example (static library) prints the golden digests"

so="$target_dir/release/libwaveslice_capi.so"
if [[ -f "$so" ]]; then
    cc "${cflags[@]}" "$here/examples/digest.c" -L "$target_dir/release" -lwaveslice_capi \
        -Wl,-rpath,"$target_dir/release" -o "$out/digest-shared" ||
        die "cc could not build examples/digest.c against $so"
    shared_output="$("$out/digest-shared" "${blobs[@]}" 2>&1)" ||
        die "examples/digest.c (shared library) failed: $shared_output"
    check_digests "examples/digest.c (shared library)" "$shared_output"
    note "OK: the C example (shared library) prints the golden digests"
fi

# --- 2. firmware: the thumbv7em static library, the C firmware under QEMU ------------------
note "building the Cortex-M4 library (cargo rustc --profile capi-firmware --target thumbv7em-none-eabihf --crate-type staticlib)"
# `--crate-type staticlib`: the target has no dynamic linking, so not the cdylib of Cargo.toml.
(cd "$root" && cargo rustc --quiet --profile capi-firmware --target thumbv7em-none-eabihf \
    -p waveslice-capi --lib --crate-type staticlib) ||
    die "cargo rustc of the thumbv7em-none-eabihf library failed"
m4lib="$target_dir/thumbv7em-none-eabihf/capi-firmware/libwaveslice_capi.a"
[[ -f "$m4lib" ]] || die "no static library at $m4lib"
fw="$here/firmware"
m4flags=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -std=c99 -O2 -g -Wall -Wextra -Werror
    -ffunction-sections -fdata-sections --specs=nano.specs --specs=rdimon.specs -nostartfiles
    -I "$here/include" -I "$here/examples" -I "$out")
m4link=(-T "$fw/link.ld" -Wl,--gc-sections -Wl,-z,noexecstack "$m4lib" -lc_nano -lrdimon_nano -lgcc)
arm-none-eabi-gcc "${m4flags[@]}" -Wa,-I,"$fixtures" "$fw/startup.c" "$fw/main.c" "$fw/fixtures.S" \
    "${m4link[@]}" -o "$out/firmware.elf" || die "arm-none-eabi-gcc could not build the C firmware"
set +e
fw_output="$(timeout 120 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$out/firmware.elf" < /dev/null 2>&1)"
status=$?
set -e
printf '%s\n' "$fw_output"
[[ $status -ne 124 ]] || die "QEMU timed out after 120 s"
[[ $status -eq 0 ]] || die "QEMU / the C firmware exited with status $status"
check_digests "the C firmware" "$fw_output"
note "OK: the C firmware prints the golden digests"
[[ "$(printed instructions_per_tick "$fw_output")" == 40 ]] ||
    echo "$name: warning: SysTick did not count 40 instructions per tick" >&2

counts="$root/tests/firmware/m4_counts.csv"
[[ -f "$counts" ]] || die "no $counts (tests/firmware/run.sh writes it)"
rust_count() { sed -n "s/^$1,\([0-9]*\)$/\1/p" "$counts"; }
echo "instructions, C firmware against the Rust firmware ($counts):"
worst_surge=""
for key in instructions_per_frame ripple_instructions_per_frame whirlpool_instructions_per_frame \
    instructions_per_query; do
    c="$(printed "$key" "$fw_output")"
    r="$(rust_count "$key")"
    [[ -n "$c" ]] || die "the C firmware printed no $key= line"
    [[ -n "$r" ]] || die "$counts has no $key"
    ratio="$(awk -v c="$c" -v r="$r" 'BEGIN { printf "%.4f", c / r }')"
    printf '  %-34s C %8s  Rust %8s  ratio %s\n' "$key" "$c" "$r" "$ratio"
    [[ "$key" != instructions_per_frame ]] || worst_surge="$ratio"
done
awk -v q="$worst_surge" 'BEGIN { exit !(q >= 0.98 && q <= 1.02) }' ||
    die "the C firmware's instructions per frame (the tiny surge) are $worst_surge times the Rust firmware's: more than 2 % apart"
note "OK: the C firmware's instructions per frame are within 2 % of the Rust firmware's (ratio $worst_surge)"

# --- 3. flash and RAM of each handle kind ------------------------------------------------
flash_of() { # text + data of a footprint build: $1 kind, $2 messages
    local elf="$out/footprint-$1-$2.elf"
    arm-none-eabi-gcc "${m4flags[@]}" -DFOOTPRINT_KIND="$1" -DFOOTPRINT_MESSAGES="$2" "$fw/startup.c" \
        "$fw/footprint.c" "${m4link[@]}" -o "$elf" || die "arm-none-eabi-gcc could not build footprint.c ($1, $2)"
    arm-none-eabi-size "$elf" | awk 'NR == 2 { print $1 + $2 }'
}
storage_of() { printf '%s\n' "$fw_output" | sed -n "s/^storage: .*$1 \([0-9]*\) [a-z]* *(\(uses \)\{0,1\}\([0-9]*\)).*/\1 (\3 used)/p"; }
base="$(flash_of 0 0)"
echo "flash (arm-none-eabi-size, text + data, less a firmware without the library: $base bytes) and RAM per handle kind:"
printf '  %-28s %8s %16s %20s\n' kind flash "with messages" "RAM (storage, used)"
for row in "1 surge" "2 ripple" "3 whirlpool"; do
    kind="${row%% *}" label="${row#* }"
    plain="$(flash_of "$kind" 0)" full="$(flash_of "$kind" 1)"
    printf '  %-28s %8s %16s %20s\n' "$label" "$((plain - base))" "$((full - base))" "$(storage_of "$label")"
done
# The splash store beside a surge: what it adds to the surge's.
plain="$(flash_of 4 0)" full="$(flash_of 4 1)"
printf '  %-28s %8s %16s %20s\n' "splash store (beside a surge)" "$((plain - $(flash_of 1 0)))" \
    "$((full - $(flash_of 1 1)))" "$(storage_of splashes)"
note "OK: digests, instructions and footprint checked; peak stack of the C firmware $(printed stack_peak_bytes "$fw_output") bytes"
