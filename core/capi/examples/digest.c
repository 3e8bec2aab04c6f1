/*
 * The golden digests of the committed fixtures through the C API, on a host:
 *
 *   cc -std=c99 -Wall -Wextra -Werror -I core/capi/include core/capi/examples/digest.c \
 *       target/release/libwaveslice_capi.a -lpthread -ldl -lm -o digest   (ci-step.sh)
 *   ./digest tests/fixtures/tiny.wsb tests/fixtures/tiny-ripple.wsb tests/fixtures/tiny-whirlpool.wsb
 *
 * Prints `digest=0x…` (the tiny fixture's heights), `height_at_digest=0x…`, `splash_digest=0x…`,
 * `ripple_digest=0x…`, `whirlpool_digest=0x…` and `disturbance_digest=0x…` (the scripted
 * disturbance sequence), which must be GOLDEN_HEIGHTS, GOLDEN_HEIGHT_AT, GOLDEN_SPLASHES,
 * GOLDEN_RIPPLE, GOLDEN_WHIRLPOOL and GOLDEN_DISTURBANCE of tests/goldens (ci-step.sh compares),
 * and the storage each handle takes. Exit status 0 unless a call or a bad-input check failed.
 */
#include <stdio.h>
#include <stdlib.h>

#include "digests.h"

/* A whole file into memory that lives to the end (the handles borrow it); NULL on failure. */
static uint8_t *read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    uint8_t *bytes = NULL;
    long size;
    if (f == NULL) {
        printf("FAIL: cannot open %s\n", path);
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        printf("FAIL: cannot size %s\n", path);
        fclose(f);
        return NULL;
    }
    bytes = malloc(size > 0 ? (size_t)size : 1);
    if (bytes == NULL || fread(bytes, 1, (size_t)size, f) != (size_t)size) {
        printf("FAIL: cannot read %s\n", path);
        free(bytes);
        fclose(f);
        return NULL;
    }
    fclose(f);
    *len = (size_t)size;
    return bytes;
}

int main(int argc, char **argv) {
    size_t len[3];
    uint8_t *blob[3];
    uint64_t digest;
    uint32_t ticks;
    char hex[19];
    if (argc != 4) {
        fprintf(stderr, "usage: %s TINY.wsb TINY-RIPPLE.wsb TINY-WHIRLPOOL.wsb\n", argv[0]);
        return 2;
    }
    for (int i = 0; i < 3; i++) {
        if ((blob[i] = read_file(argv[1 + i], &len[i])) == NULL) {
            return 1;
        }
    }
    printf("storage: surge %zu bytes (uses %zu), ripple %zu (%zu), whirlpool %zu (%zu), splashes %zu (%zu)\n",
           sizeof(WavesliceSurge), waveslice_surge_storage_used(), sizeof(WavesliceRipple),
           waveslice_ripple_storage_used(), sizeof(WavesliceWhirlpool), waveslice_whirlpool_storage_used(),
           sizeof(WavesliceSplashes), waveslice_splashes_storage_used());
    if (open_surge(blob[0], len[0]) != 0 || heights_digest(&digest, &ticks) != 0) {
        return 1;
    }
    printf("digest=%s\n", hex64(digest, hex));
    if (height_at_digest(&digest, &ticks) != 0) {
        return 1;
    }
    printf("height_at_digest=%s\n", hex64(digest, hex));
    if (splashes_digest(&digest) != 0) {
        return 1;
    }
    printf("splash_digest=%s\n", hex64(digest, hex));
    if (ripple_digest(blob[1], len[1], &digest, &ticks) != 0) {
        return 1;
    }
    printf("ripple_digest=%s\n", hex64(digest, hex));
    if (whirlpool_digest(blob[2], len[2], &digest, &ticks) != 0) {
        return 1;
    }
    printf("whirlpool_digest=%s\n", hex64(digest, hex));
    if (disturbance_digest(&digest) != 0) {
        return 1;
    }
    printf("disturbance_digest=%s\n", hex64(digest, hex));
    if (bad_input_checks(blob[0], len[0]) != 0) {
        return 1;
    }
    printf("bad input: every check gave its code\n");
    for (int i = 0; i < 3; i++) {
        free(blob[i]);
    }
    return 0;
}
