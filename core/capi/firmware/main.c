/*
 * The C API on a Cortex-M4 (QEMU mps2-an386, -icount shift=0): the C firmware links the
 * thumbv7em-none-eabihf static library (libwaveslice_capi.a) with newlib-nano and prints,
 * through semihosting, the same digests as the Rust firmware (tests/firmware) and the
 * instructions of the same measurements, for ci-step.sh to compare with the goldens and with
 * tests/firmware/m4_counts.csv:
 *
 *   digest=, height_at_digest=, splash_digest=, ripple_digest=, whirlpool_digest=, disturbance_digest=
 *   instructions_per_frame= (the tiny surge's slowest set_clock + fill), instructions_per_query=,
 *   ripple_instructions_per_frame=, whirlpool_instructions_per_frame=, instructions_per_tick=
 *
 * SysTick runs on the 25 MHz processor clock; under -icount shift=0 one instruction is 1 ns, so
 * a tick is 40 instructions, measured here on a loop of known length as the Rust firmware does.
 */
#include <stdint.h>
#include <stdio.h>

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_COUNTFLAG (1u << 16)

static uint32_t timer_start;
static int timer_wrapped;

/* As the Rust firmware's `ticks`: restart the counter, wait for its reload, clear COUNTFLAG,
 * read; after the work read again and check it did not wrap. */
#define DIGEST_TIMER_BEGIN()                      \
    do {                                          \
        SYST_CVR = 0;                             \
        while (SYST_CVR == 0) {                   \
        }                                         \
        (void)SYST_CSR;                           \
        __asm volatile("" ::: "memory");          \
        timer_start = SYST_CVR;                   \
        __asm volatile("" ::: "memory");          \
    } while (0)
#define DIGEST_TIMER_END(ticks)                   \
    do {                                          \
        uint32_t end_;                            \
        __asm volatile("" ::: "memory");          \
        end_ = SYST_CVR;                          \
        __asm volatile("" ::: "memory");          \
        if (SYST_CSR & SYST_COUNTFLAG) {          \
            timer_wrapped = 1;                    \
        }                                         \
        (ticks) = timer_start - end_;             \
    } while (0)

#include "digests.h"

extern const uint8_t tiny_blob[], tiny_blob_end[];
extern const uint8_t ripple_blob[], ripple_blob_end[];
extern const uint8_t whirlpool_blob[], whirlpool_blob_end[];

/* Exactly 2 n instructions (subs, bne), plus the few that set it up. */
__attribute__((noinline)) static void counted_loop(uint32_t n) {
    __asm volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

#define CALIBRATION_ITERATIONS 1000000u

/* The stack's high-water mark: the 256 KiB below the top of RAM are painted at start (below
 * the caller's frame), and the deepest word no longer holding the paint is the peak. */
extern uint32_t _stack_top;
#define STACK_PAINT_WORDS (256u * 1024u / 4u)
#define STACK_PAINT 0xA5A5A5A5u

static uintptr_t stack_low(void) { return (uintptr_t)&_stack_top - 4u * STACK_PAINT_WORDS; }

/* Volatile stores: a call to memset would run on the stack being painted. */
__attribute__((noinline)) static void paint_stack(void) {
    uintptr_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (volatile uint32_t *p = (volatile uint32_t *)stack_low(); (uintptr_t)p < sp - 64; p++) {
        *p = STACK_PAINT;
    }
}

static uint32_t stack_peak_bytes(void) {
    const volatile uint32_t *p = (const volatile uint32_t *)stack_low();
    while ((uintptr_t)p < (uintptr_t)&_stack_top && *p == STACK_PAINT) {
        p++;
    }
    return (uint32_t)((uintptr_t)&_stack_top - (uintptr_t)p);
}

static uint32_t sub_floor(uint32_t a, uint32_t b) { return a > b ? a - b : 0; }

int main(void) {
    uint32_t empty, loop_ticks, per_tick, net, ticks;
    uint64_t digest;
    char hex[19];
    const size_t tiny_len = (size_t)(tiny_blob_end - tiny_blob);
    const size_t queries = QUERY_GRID * QUERY_GRID;

    paint_stack();
    SYST_CSR = 0;
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = (1u << 2) | 1u; /* processor clock, enabled, no interrupt */
    DIGEST_TIMER_BEGIN();
    DIGEST_TIMER_END(empty);
    DIGEST_TIMER_BEGIN();
    counted_loop(CALIBRATION_ITERATIONS);
    DIGEST_TIMER_END(loop_ticks);
    net = sub_floor(loop_ticks, empty);
    if (net == 0) {
        printf("FAIL: SysTick does not advance (run QEMU with -icount shift=0)\n");
        return 1;
    }
    per_tick = (2 * CALIBRATION_ITERATIONS + net / 2) / net;
    printf("systick: empty window %lu ticks; %lu loop instructions = %lu ticks\n", (unsigned long)empty,
           (unsigned long)(2 * CALIBRATION_ITERATIONS), (unsigned long)loop_ticks);
    printf("instructions_per_tick=%lu\n", (unsigned long)per_tick);
    printf("storage: surge %u bytes (uses %u), ripple %u (%u), whirlpool %u (%u), splashes %u (%u)\n",
           (unsigned)sizeof(WavesliceSurge), (unsigned)waveslice_surge_storage_used(),
           (unsigned)sizeof(WavesliceRipple), (unsigned)waveslice_ripple_storage_used(),
           (unsigned)sizeof(WavesliceWhirlpool), (unsigned)waveslice_whirlpool_storage_used(),
           (unsigned)sizeof(WavesliceSplashes), (unsigned)waveslice_splashes_storage_used());
    printf("fixture: %u bytes at %p\n", (unsigned)tiny_len, (const void *)tiny_blob);

    if (open_surge(tiny_blob, tiny_len) != 0 || heights_digest(&digest, &ticks) != 0) {
        return 1;
    }
    printf("instructions_per_frame=%lu\n", (unsigned long)(sub_floor(ticks, empty) * per_tick));
    printf("digest=%s\n", hex64(digest, hex));
    if (height_at_digest(&digest, &ticks) != 0) {
        return 1;
    }
    printf("instructions_per_query=%lu\n",
           (unsigned long)((sub_floor(ticks, empty) * per_tick + queries / 2) / queries));
    printf("height_at_digest=%s\n", hex64(digest, hex));
    if (splashes_digest(&digest) != 0) {
        return 1;
    }
    printf("splash_digest=%s\n", hex64(digest, hex));
    if (ripple_digest(ripple_blob, (size_t)(ripple_blob_end - ripple_blob), &digest, &ticks) != 0) {
        return 1;
    }
    printf("ripple_instructions_per_frame=%lu\n", (unsigned long)(sub_floor(ticks, empty) * per_tick));
    printf("ripple_digest=%s\n", hex64(digest, hex));
    if (whirlpool_digest(whirlpool_blob, (size_t)(whirlpool_blob_end - whirlpool_blob), &digest, &ticks) != 0) {
        return 1;
    }
    printf("whirlpool_instructions_per_frame=%lu\n", (unsigned long)(sub_floor(ticks, empty) * per_tick));
    printf("whirlpool_digest=%s\n", hex64(digest, hex));
    if (disturbance_digest(&digest) != 0) {
        return 1;
    }
    printf("disturbance_digest=%s\n", hex64(digest, hex));
    if (bad_input_checks(tiny_blob, tiny_len) != 0) {
        return 1;
    }
    if (timer_wrapped) {
        printf("FAIL: SysTick wrapped: a measured call ran longer than 2^24 ticks\n");
        return 1;
    }
    printf("stack_peak_bytes=%lu\n", (unsigned long)stack_peak_bytes());
    printf("OK: the C firmware ran every digest and bad-input check\n");
    return 0;
}
