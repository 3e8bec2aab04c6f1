/*
 * Start-up of the C firmware (Cortex-M4F, QEMU mps2-an386): the vector table, the FPU on,
 * .data copied and .bss zeroed, newlib's semihosting handles, then main; main's result is the
 * exit status (semihosting SYS_EXIT, which ends QEMU). A fault prints its name and exits 1.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _stack_top;
extern int main(void);
extern void initialise_monitor_handles(void);

void Reset_Handler(void);
static void fault(const char *name);
static void HardFault_Handler(void) { fault("HardFault"); }
static void MemManage_Handler(void) { fault("MemManage"); }
static void BusFault_Handler(void) { fault("BusFault"); }
static void UsageFault_Handler(void) { fault("UsageFault"); }
static void Other_Handler(void) { fault("an unexpected exception"); }

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_stack_top),
    Reset_Handler,
    Other_Handler, /* NMI */
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0, 0, 0, 0,
    Other_Handler, /* SVCall */
    Other_Handler, /* DebugMonitor */
    0,
    Other_Handler, /* PendSV */
    Other_Handler, /* SysTick (its interrupt stays off: the counter is only read) */
};

void Reset_Handler(void) {
    /* CP10 and CP11 (the FPU) full access: the library is built for eabihf. */
    volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
    for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0;
    }
    initialise_monitor_handles();
    exit(main());
}

static void fault(const char *name) {
    printf("FAIL: %s\n", name);
    exit(1);
}
