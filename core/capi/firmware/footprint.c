/*
 * The flash one handle kind's API takes in a firmware: built once per FOOTPRINT_KIND
 * (0: none, 1: surge, 2: ripple, 3: whirlpool, 4: surge and splash store) by ci-step.sh,
 * which reports each build's text + data (arm-none-eabi-size) less the build without a handle.
 * Each build calls every function of its kind (but the message functions unless
 * FOOTPRINT_MESSAGES is 1), so that the linker keeps all of its code; the
 * blob is not included (its bytes are the scene's data, in flash or RAM as the caller puts it):
 * a one-byte stand-in takes its place. Not run: only linked.
 */
#include <stddef.h>
#include <stdint.h>

#include "waveslice.h"

/* FOOTPRINT_MESSAGES 0 leaves the `*_last_error_message` functions out: the formatting of the
 * core's messages (core::fmt, with its float printing) is then not linked. */
#if FOOTPRINT_MESSAGES
#define MESSAGE(call) (call)
#else
#define MESSAGE(call) ((void)text, 0)
#endif

#if FOOTPRINT_KIND != 0
static const uint8_t tiny_blob[1];
#define tiny_blob_end (tiny_blob + sizeof tiny_blob)
#endif

#define SCENE_CALLS(kind, COLUMNS, ROWS)                                                          \
    do {                                                                                          \
        static Waveslice##kind handle;                                                            \
        static int16_t field[COLUMNS * ROWS];                                                     \
        static int16_t normals[3 * COLUMNS];                                                      \
        WavesliceSettings settings;                                                               \
        WavesliceInfo info;                                                                       \
        int16_t h;                                                                                \
        char text[64];                                                                            \
        status |= waveslice_##kind##_open(&handle, sizeof handle, tiny_blob,                      \
                                          (size_t)(tiny_blob_end - tiny_blob), NULL);             \
        status |= waveslice_##kind##_settings(&handle, &settings);                                \
        status |= waveslice_##kind##_set_settings(&handle, &settings);                            \
        status |= waveslice_##kind##_info(&handle, &info);                                        \
        status |= waveslice_##kind##_set_clock(&handle, 0);                                       \
        status |= waveslice_##kind##_fill(&handle, field, COLUMNS * ROWS, NULL);                  \
        status |= waveslice_##kind##_row(&handle, 0, field, COLUMNS, NULL);                       \
        status |= waveslice_##kind##_height_at(&handle, 0, 0, &h);                                \
        status |= waveslice_##kind##_normals_row(&handle, 0, normals, 3 * COLUMNS, NULL);         \
        status |= waveslice_##kind##_last_error(&handle);                                         \
        status |= (int32_t)MESSAGE(waveslice_##kind##_last_error_message(&handle, text, sizeof text)); \
        status |= (int32_t)waveslice_##kind##_storage_used();                                     \
    } while (0)

/* The lowercase names the function prefixes use. */
#define waveslice_Surge_open waveslice_surge_open
#define waveslice_Surge_settings waveslice_surge_settings
#define waveslice_Surge_set_settings waveslice_surge_set_settings
#define waveslice_Surge_info waveslice_surge_info
#define waveslice_Surge_set_clock waveslice_surge_set_clock
#define waveslice_Surge_fill waveslice_surge_fill
#define waveslice_Surge_row waveslice_surge_row
#define waveslice_Surge_height_at waveslice_surge_height_at
#define waveslice_Surge_normals_row waveslice_surge_normals_row
#define waveslice_Surge_last_error waveslice_surge_last_error
#define waveslice_Surge_last_error_message waveslice_surge_last_error_message
#define waveslice_Surge_storage_used waveslice_surge_storage_used
#define waveslice_Ripple_open waveslice_ripple_open
#define waveslice_Ripple_settings waveslice_ripple_settings
#define waveslice_Ripple_set_settings waveslice_ripple_set_settings
#define waveslice_Ripple_info waveslice_ripple_info
#define waveslice_Ripple_set_clock waveslice_ripple_set_clock
#define waveslice_Ripple_fill waveslice_ripple_fill
#define waveslice_Ripple_row waveslice_ripple_row
#define waveslice_Ripple_height_at waveslice_ripple_height_at
#define waveslice_Ripple_normals_row waveslice_ripple_normals_row
#define waveslice_Ripple_last_error waveslice_ripple_last_error
#define waveslice_Ripple_last_error_message waveslice_ripple_last_error_message
#define waveslice_Ripple_storage_used waveslice_ripple_storage_used
#define waveslice_Whirlpool_open waveslice_whirlpool_open
#define waveslice_Whirlpool_settings waveslice_whirlpool_settings
#define waveslice_Whirlpool_set_settings waveslice_whirlpool_set_settings
#define waveslice_Whirlpool_info waveslice_whirlpool_info
#define waveslice_Whirlpool_set_clock waveslice_whirlpool_set_clock
#define waveslice_Whirlpool_fill waveslice_whirlpool_fill
#define waveslice_Whirlpool_row waveslice_whirlpool_row
#define waveslice_Whirlpool_height_at waveslice_whirlpool_height_at
#define waveslice_Whirlpool_normals_row waveslice_whirlpool_normals_row
#define waveslice_Whirlpool_last_error waveslice_whirlpool_last_error
#define waveslice_Whirlpool_last_error_message waveslice_whirlpool_last_error_message
#define waveslice_Whirlpool_storage_used waveslice_whirlpool_storage_used

int main(void) {
    int32_t status = 0;
#if FOOTPRINT_KIND == 1 || FOOTPRINT_KIND == 4
    SCENE_CALLS(Surge, WAVESLICE_SURGE_COLUMNS, WAVESLICE_SURGE_ROWS);
#elif FOOTPRINT_KIND == 2
    SCENE_CALLS(Ripple, WAVESLICE_RIPPLE_COLUMNS, WAVESLICE_RIPPLE_ROWS);
#elif FOOTPRINT_KIND == 3
    SCENE_CALLS(Whirlpool, WAVESLICE_WHIRLPOOL_COLUMNS, WAVESLICE_WHIRLPOOL_ROWS);
#endif
#if FOOTPRINT_KIND == 4
    {
        static WavesliceSurge surge;
        static WavesliceSplashes store;
        static WavesliceSplashPosition positions[WAVESLICE_SPLASH_CAPACITY];
        static WavesliceSplash reals[64];
        const WavesliceSplashSettings settings = {2, 200, 5000, 1u << 14, 98100, 7};
        uint32_t live, dropped;
        size_t count;
        char text[64];
        status |= waveslice_splashes_open(&store, sizeof store, &settings);
        status |= waveslice_splashes_advance(&store, 1u << 13, NULL);
        status |= waveslice_splashes_spawn(&store, &surge, 0, NULL);
        status |= waveslice_splashes_count(&store, &live, &dropped);
        status |= waveslice_splashes_positions(&store, positions, WAVESLICE_SPLASH_CAPACITY, &count);
        status |= waveslice_splashes_clear(&store);
        status |= waveslice_splashes_last_error(&store);
        status |= (int32_t)MESSAGE(waveslice_splashes_last_error_message(&store, text, sizeof text));
        status |= (int32_t)waveslice_splashes_storage_used();
        status |= waveslice_surge_splashes(&surge, reals, 64, &count);
    }
#endif
    status |= (int32_t)(uintptr_t)waveslice_error_message(status);
    return status == 0;
}
