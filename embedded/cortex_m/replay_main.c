/* The test program on the emulated chip: the law ehs_params.h names, run sample by sample on a
 * recorded trajectory.
 *
 * Reads inputs.bin (per row the doubles y, dy/dt, p_L, y_d, dy_d/dt, d²y_d/dt², d³y_d/dt³:
 * `ehsctl replay --inputs`), writes outputs.bin (per row u, the fault flag and the law's
 * states, as doubles), through semihosting, in QEMU's working directory. Prints one line of
 * costs: the timer ticks of each update (QEMU's -icount makes a tick a fixed number of
 * instructions, which the program measures on a loop of known length) and the stack that init
 * and update used below main's frame (the stack is painted before each and read after). */
#include <stdint.h>
#include <string.h>

#include "ehs_mcu.h"
#include "semihosting.h"

#define CHUNK_ROWS 256
#define IN_COLS 7
#define OUT_COLS (2 + EHS_STATE_COUNT)

/* The CMSDK APB timer 0 of the MPS2 boards: counts down from RELOAD at the peripheral clock. */
#define TIMER_CTRL (*(volatile uint32_t*)0x40000000u)
#define TIMER_VALUE (*(volatile uint32_t*)0x40000004u)
#define TIMER_RELOAD (*(volatile uint32_t*)0x40000008u)

#define PAINT 0xC5A5C5A5u

extern uint32_t _sstack;

static ehs_mcu_controller controller;
static double in_rows[CHUNK_ROWS * IN_COLS];
static double out_rows[CHUNK_ROWS * OUT_COLS];

static void put_u32(const char* label, uint32_t x) {
  char buf[48];
  int n = 0;
  for (const char* p = label; *p != '\0' && n < 32; ++p) buf[n++] = *p;
  buf[n++] = ' ';
  char digits[12];
  int d = 0;
  do {
    digits[d++] = (char)('0' + x % 10u);
    x /= 10u;
  } while (x != 0u);
  while (d > 0) buf[n++] = digits[--d];
  buf[n++] = ' ';
  buf[n] = '\0';
  sh_puts(buf);
}

static inline uintptr_t stack_pointer(void) {
  uintptr_t sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}
/* Paints the free stack, from its bottom to a little below this function's own frame. */
static void __attribute__((noinline)) paint_stack(void) {
  uint32_t* const top = (uint32_t*)(stack_pointer() - 32u);
  for (uint32_t* p = &_sstack; p < top; ++p) *p = PAINT;
}
/* The bytes of stack below `sp` (the caller's stack pointer) written since the paint. */
static uint32_t stack_used(uintptr_t sp) {
  const uint32_t* p = &_sstack;
  while ((uintptr_t)p < sp && *p == PAINT) ++p;
  return (uint32_t)(sp - (uintptr_t)p);
}

/* Instructions per 1000 timer ticks, on a loop of two instructions an iteration. */
static uint32_t instructions_per_kilotick(void) {
  uint32_t n = 400000u;
  const uint32_t t0 = TIMER_VALUE;
  __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
  const uint32_t t1 = TIMER_VALUE;
  const uint32_t ticks = t0 - t1;
  return ticks == 0u ? 0u : (uint32_t)((2ull * 400000ull * 1000ull + ticks / 2u) / ticks);
}

int main(void) {
  TIMER_CTRL = 0u;
  TIMER_RELOAD = 0xFFFFFFFFu;
  TIMER_VALUE = 0xFFFFFFFFu;
  TIMER_CTRL = 1u;
  const uint32_t ipkt = instructions_per_kilotick();
  /* What two reads of the timer cost with nothing between them. */
  const uint32_t r0 = TIMER_VALUE;
  const uint32_t r1 = TIMER_VALUE;
  const uint32_t read_ticks = r0 - r1;

  const uintptr_t sp = stack_pointer();
  paint_stack();
  const uint32_t i0 = TIMER_VALUE;
  const ehs_mcu_status st = ehs_mcu_init(&controller, &ehs_scenario_params);
  const uint32_t i1 = TIMER_VALUE;
  const uint32_t init_stack = stack_used(sp);
  if (st != EHS_MCU_OK) {
    put_u32("ehs_mcu: init failed, status", (uint32_t)st);
    put_u32("param", (uint32_t)ehs_mcu_bad_param());
    sh_puts("\n");
    return 2;
  }
  const int32_t fin = sh_open("inputs.bin", 1);
  const int32_t fout = sh_open("outputs.bin", 5);
  if (fin < 0 || fout < 0) {
    sh_puts("ehs_mcu: cannot open inputs.bin or outputs.bin in the working directory\n");
    return 3;
  }
  uint32_t rows = 0, max_ticks = 0, update_stack = 0;
  uint64_t total_ticks = 0;
  for (;;) {
    const uint32_t want = (uint32_t)sizeof(in_rows);
    const int32_t left = sh_read(fin, in_rows, want);
    if (left < 0 || (uint32_t)left > want) {
      sh_puts("ehs_mcu: reading inputs.bin failed\n");
      return 4;
    }
    const uint32_t got = (want - (uint32_t)left) / (uint32_t)(IN_COLS * sizeof(double));
    if (got == 0u) break;
    paint_stack();
    for (uint32_t i = 0; i < got; ++i) {
      const double* x = &in_rows[i * IN_COLS];
      const ehs_mcu_sensors s = {x[0], x[1], x[2]};
      const ehs_mcu_reference r = {x[3], x[4], x[5], x[6]};
      const uint32_t t0 = TIMER_VALUE;
      const double u = ehs_mcu_update(&controller, &s, &r);
      const uint32_t t1 = TIMER_VALUE;
      const uint32_t ticks = (t0 - t1) - read_ticks;
      total_ticks += ticks;
      if (ticks > max_ticks) max_ticks = ticks;
      double* y = &out_rows[i * OUT_COLS];
      y[0] = u;
      y[1] = (double)ehs_mcu_fault(&controller);
      ehs_mcu_get_states(&controller, &y[2]);
    }
    const uint32_t used = stack_used(sp);
    if (used > update_stack) update_stack = used;
    sh_write(fout, out_rows, got * (uint32_t)(OUT_COLS * sizeof(double)));
    rows += got;
  }
  sh_close(fin);
  sh_close(fout);
  sh_puts("ehs_mcu: ");
  put_u32("rows", rows);
  put_u32("instructions_per_kilotick", ipkt);
  put_u32("init_ticks", i1 <= i0 ? i0 - i1 - read_ticks : 0u);
  put_u32("update_ticks_total_lo", (uint32_t)total_ticks);
  put_u32("update_ticks_total_hi", (uint32_t)(total_ticks >> 32));
  put_u32("update_ticks_max", max_ticks);
  put_u32("init_stack_bytes", init_stack);
  put_u32("update_stack_bytes", update_stack);
  put_u32("storage_bytes", (uint32_t)ehs_mcu_storage_bytes());
  sh_puts("\n");
  return 0;
}
