/*
 * The determinism digests of tests/goldens, computed through the C API: shared by the host
 * example (digest.c) and the C firmware (../firmware/main.c), which print them for
 * ci-step.sh to compare with the Rust goldens (`cargo run -p waveslice-goldens --bin goldens`).
 *
 * The clocks, the query grid and the splash settings come from digest_settings.h, which
 * ci-step.sh generates from tests/goldens/src/lib.rs (`cargo run -p waveslice-goldens --bin
 * goldens -- --c-header`): the Rust goldens are their one home.
 *
 * A includer that times frames defines DIGEST_TIMER_BEGIN() and DIGEST_TIMER_END(ticks)
 * before including this file (the firmware's SysTick); otherwise nothing is timed.
 * C99; every function returns 0 or prints what failed and returns -1.
 */
#ifndef WAVESLICE_DIGESTS_H
#define WAVESLICE_DIGESTS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "digest_settings.h"
#include "waveslice.h"

#ifndef DIGEST_TIMER_BEGIN
#define DIGEST_TIMER_BEGIN() ((void)0)
#define DIGEST_TIMER_END(ticks) ((void)((ticks) = 0))
#endif

#define FNV_PRIME 0x00000100000001B3ull

static uint64_t fnv1a64(uint64_t h, const void *bytes, size_t len) {
    const uint8_t *p = (const uint8_t *)bytes;
    for (size_t i = 0; i < len; i++) {
        h = (h ^ p[i]) * FNV_PRIME;
    }
    return h;
}

/* Little-endian bytes of each value, whatever the host's byte order. */
static uint64_t fnv_i16(uint64_t h, int16_t v) {
    uint8_t b[2] = {(uint8_t)((uint16_t)v & 0xff), (uint8_t)((uint16_t)v >> 8)};
    return fnv1a64(h, b, 2);
}
static uint64_t fnv_u32(uint64_t h, uint32_t v) {
    uint8_t b[4] = {(uint8_t)v, (uint8_t)(v >> 8), (uint8_t)(v >> 16), (uint8_t)(v >> 24)};
    return fnv1a64(h, b, 4);
}

/* "0x" and 16 lower-case hex digits (newlib-nano's printf has no %llx). */
static const char *hex64(uint64_t v, char out[19]) {
    static const char digits[] = "0123456789abcdef";
    out[0] = '0';
    out[1] = 'x';
    for (int i = 0; i < 16; i++) {
        out[2 + i] = digits[(v >> (60 - 4 * i)) & 0xf];
    }
    out[18] = '\0';
    return out;
}

/* Prints a failed call: its code, the code's text and the handle's message (core's text). */
static int report(const char *what, WavesliceStatus status, const char *message) {
    printf("FAIL: %s: status %d (%s): %s\n", what, (int)status, waveslice_error_message(status), message);
    return -1;
}

#define CHECK(call, what, message_fn, handle)                                  \
    do {                                                                       \
        WavesliceStatus status_ = (call);                                      \
        if (status_ != WAVESLICE_STATUS_OK) {                                  \
            char text_[256];                                                   \
            (void)message_fn((handle), text_, sizeof text_);                   \
            return report((what), status_, text_);                             \
        }                                                                      \
    } while (0)

/* The handles and buffers, static: nothing allocates. */
static WavesliceSurge surge;
static WavesliceRipple ripple;
static WavesliceWhirlpool whirlpool;
static WavesliceSplashes splashes;
static int16_t surge_field[WAVESLICE_SURGE_COLUMNS * WAVESLICE_SURGE_ROWS];
static int16_t ripple_field[WAVESLICE_RIPPLE_COLUMNS * WAVESLICE_RIPPLE_ROWS];
static int16_t whirlpool_field[WAVESLICE_WHIRLPOOL_COLUMNS * WAVESLICE_WHIRLPOOL_ROWS];
static WavesliceSplashPosition splash_positions[WAVESLICE_SPLASH_CAPACITY];

/* Opens the surge handle on the tiny fixture with the blob's settings. */
static int open_surge(const uint8_t *blob, size_t len) {
    CHECK(waveslice_surge_open(&surge, sizeof surge, blob, len, NULL), "waveslice_surge_open",
          waveslice_surge_last_error_message, &surge);
    return 0;
}

/* GOLDEN_HEIGHTS: `fill` at every clock, row-major; the slowest frame's ticks (set_clock +
 * fill) into *slowest. */
static int heights_digest(uint64_t *digest, uint32_t *slowest) {
    uint64_t h = FNV_OFFSET;
    *slowest = 0;
    for (int c = 0; c < DIGEST_CLOCK_COUNT; c++) {
        uint32_t ticks;
        WavesliceStatus clock, fill;
        DIGEST_TIMER_BEGIN();
        clock = waveslice_surge_set_clock(&surge, DIGEST_CLOCKS[c]);
        fill = waveslice_surge_fill(&surge, surge_field, sizeof surge_field / sizeof surge_field[0], NULL);
        DIGEST_TIMER_END(ticks);
        CHECK(clock, "waveslice_surge_set_clock", waveslice_surge_last_error_message, &surge);
        CHECK(fill, "waveslice_surge_fill", waveslice_surge_last_error_message, &surge);
        if (ticks > *slowest) {
            *slowest = ticks;
        }
        for (size_t i = 0; i < sizeof surge_field / sizeof surge_field[0]; i++) {
            h = fnv_i16(h, surge_field[i]);
        }
    }
    *digest = h;
    return 0;
}

/* GOLDEN_HEIGHT_AT: the QUERY_GRID x QUERY_GRID points at every clock (z outer, x inner); the
 * slowest clock's ticks of its grid of queries (after its set_clock) into *slowest. */
static int height_at_digest(uint64_t *digest, uint32_t *slowest) {
    static int16_t grid[QUERY_GRID * QUERY_GRID];
    uint64_t h = FNV_OFFSET;
    *slowest = 0;
    for (int c = 0; c < DIGEST_CLOCK_COUNT; c++) {
        uint32_t ticks;
        WavesliceStatus failed = WAVESLICE_STATUS_OK;
        CHECK(waveslice_surge_set_clock(&surge, DIGEST_CLOCKS[c]), "waveslice_surge_set_clock",
              waveslice_surge_last_error_message, &surge);
        DIGEST_TIMER_BEGIN();
        for (int j = 0; j < QUERY_GRID; j++) {
            for (int i = 0; i < QUERY_GRID; i++) {
                WavesliceStatus s = waveslice_surge_height_at(&surge, i * QUERY_GRID_STEP_Q16,
                                                              j * QUERY_GRID_STEP_Q16, &grid[j * QUERY_GRID + i]);
                if (s != WAVESLICE_STATUS_OK) {
                    failed = s;
                }
            }
        }
        DIGEST_TIMER_END(ticks);
        CHECK(failed, "waveslice_surge_height_at", waveslice_surge_last_error_message, &surge);
        if (ticks > *slowest) {
            *slowest = ticks;
        }
        for (int i = 0; i < QUERY_GRID * QUERY_GRID; i++) {
            h = fnv_i16(h, grid[i]);
        }
    }
    *digest = h;
    return 0;
}

/* GOLDEN_SPLASHES: at each clock (tick c) advance by 1/8 s, spawn around every slice's real
 * splashes, hash the live and dropped counts and every particle's slice (16 bits) and position. */
static int splashes_digest(uint64_t *digest) {
    const WavesliceSplashSettings settings = {
        .per_spawn = DIGEST_SPLASH_PER_SPAWN,
        .radius = DIGEST_SPLASH_RADIUS,
        .velocity_jitter = DIGEST_SPLASH_VELOCITY_JITTER,
        .lifetime_q16 = DIGEST_SPLASH_LIFETIME_Q16,
        .gravity = DIGEST_SPLASH_GRAVITY,
        .seed = DIGEST_SPLASH_SEED,
    };
    uint64_t h = FNV_OFFSET;
    CHECK(waveslice_splashes_open(&splashes, sizeof splashes, &settings), "waveslice_splashes_open",
          waveslice_splashes_last_error_message, &splashes);
    for (int c = 0; c < DIGEST_CLOCK_COUNT; c++) {
        uint32_t live, dropped;
        size_t count;
        CHECK(waveslice_surge_set_clock(&surge, DIGEST_CLOCKS[c]), "waveslice_surge_set_clock",
              waveslice_surge_last_error_message, &surge);
        CHECK(waveslice_splashes_advance(&splashes, DIGEST_SPLASH_STEP_Q16, NULL), "waveslice_splashes_advance",
              waveslice_splashes_last_error_message, &splashes);
        CHECK(waveslice_splashes_spawn(&splashes, &surge, (uint32_t)c, NULL), "waveslice_splashes_spawn",
              waveslice_splashes_last_error_message, &splashes);
        CHECK(waveslice_splashes_count(&splashes, &live, &dropped), "waveslice_splashes_count",
              waveslice_splashes_last_error_message, &splashes);
        CHECK(waveslice_splashes_positions(&splashes, splash_positions, WAVESLICE_SPLASH_CAPACITY, &count),
              "waveslice_splashes_positions", waveslice_splashes_last_error_message, &splashes);
        h = fnv_u32(h, live);
        h = fnv_u32(h, dropped);
        for (size_t i = 0; i < count; i++) {
            const WavesliceSplashPosition *p = &splash_positions[i];
            h = fnv_i16(h, (int16_t)(uint16_t)p->slice);
            h = fnv_u32(h, (uint32_t)p->x);
            h = fnv_u32(h, (uint32_t)p->y);
            h = fnv_u32(h, (uint32_t)p->z);
        }
    }
    *digest = h;
    return 0;
}

/* GOLDEN_RIPPLE: every row at every clock; the slowest frame's ticks (set_clock + fill). */
static int ripple_digest(const uint8_t *blob, size_t len, uint64_t *digest, uint32_t *slowest) {
    const size_t cells = sizeof ripple_field / sizeof ripple_field[0];
    uint64_t h = FNV_OFFSET;
    *slowest = 0;
    CHECK(waveslice_ripple_open(&ripple, sizeof ripple, blob, len, NULL), "waveslice_ripple_open",
          waveslice_ripple_last_error_message, &ripple);
    for (int c = 0; c < DIGEST_CLOCK_COUNT; c++) {
        uint32_t ticks;
        WavesliceStatus clock, fill;
        DIGEST_TIMER_BEGIN();
        clock = waveslice_ripple_set_clock(&ripple, DIGEST_CLOCKS[c]);
        fill = waveslice_ripple_fill(&ripple, ripple_field, cells, NULL);
        DIGEST_TIMER_END(ticks);
        CHECK(clock, "waveslice_ripple_set_clock", waveslice_ripple_last_error_message, &ripple);
        CHECK(fill, "waveslice_ripple_fill", waveslice_ripple_last_error_message, &ripple);
        if (ticks > *slowest) {
            *slowest = ticks;
        }
        for (size_t i = 0; i < cells; i++) {
            h = fnv_i16(h, ripple_field[i]);
        }
    }
    *digest = h;
    return 0;
}

/* GOLDEN_WHIRLPOOL: as the ripple's. */
static int whirlpool_digest(const uint8_t *blob, size_t len, uint64_t *digest, uint32_t *slowest) {
    const size_t cells = sizeof whirlpool_field / sizeof whirlpool_field[0];
    uint64_t h = FNV_OFFSET;
    *slowest = 0;
    CHECK(waveslice_whirlpool_open(&whirlpool, sizeof whirlpool, blob, len, NULL), "waveslice_whirlpool_open",
          waveslice_whirlpool_last_error_message, &whirlpool);
    for (int c = 0; c < DIGEST_CLOCK_COUNT; c++) {
        uint32_t ticks;
        WavesliceStatus clock, fill;
        DIGEST_TIMER_BEGIN();
        clock = waveslice_whirlpool_set_clock(&whirlpool, DIGEST_CLOCKS[c]);
        fill = waveslice_whirlpool_fill(&whirlpool, whirlpool_field, cells, NULL);
        DIGEST_TIMER_END(ticks);
        CHECK(clock, "waveslice_whirlpool_set_clock", waveslice_whirlpool_last_error_message, &whirlpool);
        CHECK(fill, "waveslice_whirlpool_fill", waveslice_whirlpool_last_error_message, &whirlpool);
        if (ticks > *slowest) {
            *slowest = ticks;
        }
        for (size_t i = 0; i < cells; i++) {
            h = fnv_i16(h, whirlpool_field[i]);
        }
    }
    *digest = h;
    return 0;
}

/* GOLDEN_DISTURBANCE: the scripted disturbance sequence (DISTURB_SCRIPT of tests/goldens) on
 * the open surge with a disturbance layer on top, hashed as waveslice_goldens'
 * disturbance_digest does: per tick the step's saturated cells and movers that left (from
 * tick 1), each input's cells and saturated cells (0xffffffff and 0 when refused), every
 * disturbed row, and every 8 ticks velocity_at and footprint_height at DISTURB_PROBES. */
static WavesliceDisturbance layer;
static int disturbance_digest(uint64_t *digest) {
    WavesliceInfo info;
    WavesliceSettings settings;
    int16_t row[WAVESLICE_SURGE_COLUMNS];
    uint64_t h = FNV_OFFSET;
    int next = 0;
    CHECK(waveslice_surge_info(&surge, &info), "waveslice_surge_info", waveslice_surge_last_error_message, &surge);
    CHECK(waveslice_surge_settings(&surge, &settings), "waveslice_surge_settings",
          waveslice_surge_last_error_message, &surge);
    CHECK(waveslice_disturbance_open(&layer, sizeof layer, &info, &settings, DISTURB_TAU_PER_TICK_Q16,
                                     DISTURB_DAMPING_Q16),
          "waveslice_disturbance_open", waveslice_disturbance_last_error_message, &layer);
    CHECK(waveslice_surge_set_clock(&surge, 0), "waveslice_surge_set_clock", waveslice_surge_last_error_message,
          &surge);
    for (uint32_t tick = 0; tick <= DISTURB_TICKS; tick++) {
        if (tick > 0) {
            WavesliceLayerReport r;
            uint32_t tau;
            CHECK(waveslice_disturbance_step(&layer, &r), "waveslice_disturbance_step",
                  waveslice_disturbance_last_error_message, &layer);
            CHECK(waveslice_disturbance_tick(&layer, 0, NULL, &tau), "waveslice_disturbance_tick",
                  waveslice_disturbance_last_error_message, &layer);
            CHECK(waveslice_surge_set_clock(&surge, tau), "waveslice_surge_set_clock",
                  waveslice_surge_last_error_message, &surge);
            h = fnv_u32(h, r.saturated);
            h = fnv_u32(h, r.movers_left);
        }
        for (; next < DISTURB_SCRIPT_COUNT && DISTURB_SCRIPT[next].tick == tick; next++) {
            const DisturbInput *in = &DISTURB_SCRIPT[next];
            WavesliceLayerReport r = {0, 0, 0};
            WavesliceStatus status;
            if (in->kind == DISTURB_IMPULSE) {
                status = waveslice_disturbance_impulse(&layer, in->x_q16, in->z_q16, in->radius_q16, in->strength, &r);
            } else if (in->kind == DISTURB_MOVER) {
                WavesliceMover m = {in->x_q16, in->z_q16, in->vx_q16, in->vz_q16, in->radius_q16, in->strength};
                status = waveslice_disturbance_set_mover(&layer, in->slot, &m);
            } else {
                status = waveslice_disturbance_set_mover(&layer, in->slot, NULL);
            }
            h = fnv_u32(h, status == WAVESLICE_STATUS_OK ? r.cells : 0xffffffffu);
            h = fnv_u32(h, status == WAVESLICE_STATUS_OK ? r.saturated : 0u);
        }
        for (uint32_t m = 0; m < WAVESLICE_SURGE_ROWS; m++) {
            CHECK(waveslice_surge_disturbed_row(&surge, &layer, m, row, WAVESLICE_SURGE_COLUMNS, NULL),
                  "waveslice_surge_disturbed_row", waveslice_surge_last_error_message, &surge);
            for (int n = 0; n < WAVESLICE_SURGE_COLUMNS; n++) {
                h = fnv_i16(h, row[n]);
            }
        }
        if (tick % 8 == 0) {
            for (int p = 0; p < DISTURB_PROBE_COUNT; p++) {
                int32_t v = 0;
                int16_t f = 0;
                int32_t x = DISTURB_PROBES[p][0], z = DISTURB_PROBES[p][1];
                if (waveslice_surge_velocity_at(&surge, &layer, x, z, &v) != WAVESLICE_STATUS_OK) {
                    v = INT32_MIN;
                }
                if (waveslice_surge_footprint_height(&surge, &layer, x, z, DISTURB_FOOTPRINT_RX_Q16,
                                                     DISTURB_FOOTPRINT_RZ_Q16, &f) != WAVESLICE_STATUS_OK) {
                    f = INT16_MIN;
                }
                h = fnv_u32(h, (uint32_t)v);
                h = fnv_i16(h, f);
            }
        }
    }
    *digest = h;
    return 0;
}

/* Bad input through the API from C: each is a code, never a crash. Returns the number of
 * checks that did not give the expected code. */
static int bad_input_checks(const uint8_t *blob, size_t len) {
    static WavesliceSurge scratch;
    int16_t row[WAVESLICE_SURGE_COLUMNS];
    int16_t h;
    char text[160];
    int failures = 0;
#define EXPECT(call, code)                                                                   \
    do {                                                                                     \
        WavesliceStatus got_ = (call);                                                       \
        if (got_ != (code)) {                                                                \
            printf("FAIL: %s gave %d, expected %d (%s)\n", #call, (int)got_, (int)(code), #code); \
            failures++;                                                                      \
        }                                                                                    \
    } while (0)
    EXPECT(waveslice_surge_open(NULL, sizeof scratch, blob, len, NULL), WAVESLICE_STATUS_NULL_POINTER);
    EXPECT(waveslice_surge_open(&scratch, sizeof scratch - 8, blob, len, NULL), WAVESLICE_STATUS_STORAGE_SIZE);
    EXPECT(waveslice_surge_open(&scratch, sizeof scratch, blob, len - 1, NULL), WAVESLICE_STATUS_BLOB_TRUNCATED);
    (void)waveslice_surge_last_error_message(&scratch, text, sizeof text);
    printf("bad input: a blob one byte short: %s\n", text);
    EXPECT(waveslice_surge_row(&scratch, 0, row, WAVESLICE_SURGE_COLUMNS, NULL), WAVESLICE_STATUS_NOT_OPEN);
    EXPECT(waveslice_surge_row(&surge, 0, row, WAVESLICE_SURGE_COLUMNS - 1, NULL), WAVESLICE_STATUS_BUFFER_TOO_SHORT);
    EXPECT(waveslice_surge_row(&surge, WAVESLICE_SURGE_ROWS, row, WAVESLICE_SURGE_COLUMNS, NULL),
           WAVESLICE_STATUS_ROW_OUT_OF_RANGE);
    (void)waveslice_surge_last_error_message(&surge, text, sizeof text);
    printf("bad input: a row past the mesh: %s\n", text);
    EXPECT(waveslice_surge_height_at(&surge, -1, 0, &h), WAVESLICE_STATUS_OUTSIDE_MESH);
    EXPECT(waveslice_surge_height_at(&surge, 0, 0, NULL), WAVESLICE_STATUS_NULL_POINTER);
    EXPECT(waveslice_ripple_open(&ripple, sizeof ripple, blob, len, NULL), WAVESLICE_STATUS_SCENE_MISMATCH);
    (void)waveslice_ripple_last_error_message(&ripple, text, sizeof text);
    printf("bad input: a surge blob in a ripple handle: %s\n", text);
#undef EXPECT
    return failures;
}

#endif /* WAVESLICE_DIGESTS_H */
