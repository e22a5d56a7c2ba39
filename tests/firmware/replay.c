/* Replays a recorded measurement sequence through an exported controller (fxsmc export) and
 * prints u for each tick, for the comparison with the library's SampledController on the host
 * (tests/test_export.cpp, scripts/firmware_check.sh).
 *
 *   replay Y_FILE U_FILE      one double per line in both, as its 16 hex digits (IEEE 754 bits:
 *                             exact, and newlib's printf has no %a)
 *
 * The same file runs on the host and on the emulated Cortex-M (semihosting: fopen/fprintf reach
 * the host's files through newlib's rdimon). On the MPS2 boards (FXSMC_MPS2) it also counts the
 * instructions of the updates with the CMSDK APB timer 0 under qemu's -icount shift=0 (one
 * instruction per ns; the timer runs at the 25 MHz system clock: 40 instructions per tick) and
 * prints them to stdout. With FXSMC_COUNT_ALLOC (the host test, linked with -Wl,--wrap=malloc)
 * it counts the allocations made inside fxsmc_ctrl_update: there must be none. It also checks
 * that fxsmc_ctrl_set_gains refuses a broken rule (an even p[0]) with its code and changes
 * nothing, and accepts the gains it reads back. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fxsmc_ctrl.h"

#ifdef FXSMC_COUNT_ALLOC
#include <stddef.h>
void* __real_malloc(size_t n);
void* __wrap_malloc(size_t n);
static int g_armed = 0;
static unsigned long g_allocs = 0;
void* __wrap_malloc(size_t n) {
  if (g_armed) ++g_allocs;
  return __real_malloc(n);
}
#define ARM_ALLOC(on) (g_armed = (on))
#else
#define ARM_ALLOC(on) ((void)0)
#endif

/* set_gains: a broken rule is refused with its code (> 0) and named; the gains in use are
 * accepted back. Returns 0 when both hold. */
static int check_set_gains(fxsmc_ctrl* c) {
  fxsmc_gains g;
  if (fxsmc_ctrl_get_gains(c, &g) != FXSMC_CTRL_OK) return 1;
  fxsmc_gains bad = g;
  bad.p[0] = 100;
  const int code = fxsmc_ctrl_set_gains(c, &bad);
  if (code <= 0) return 2;
  printf("{\"set_gains_refused\": %d, \"rule\": \"%s\"}\n", code, fxsmc_ctrl_rule(code));
  fxsmc_gains now;
  fxsmc_ctrl_get_gains(c, &now);
  if (now.p[0] != g.p[0]) return 3;
  return fxsmc_ctrl_set_gains(c, &g) == FXSMC_CTRL_OK ? 0 : 4;
}

/* What the controller does on a lost measurement and on an overrun, on a second object:
 * a NaN holds the last u and sets FXSMC_CTRL_HELD_NAN; ticks 0, 1, 5 set FXSMC_CTRL_TICK_GAP
 * and count 3 missed ticks; reset clears both. */
static int check_edges(double y0) {
  static fxsmc_ctrl c;
  if (fxsmc_ctrl_init(&c) != FXSMC_CTRL_OK) return 1;
  const fxsmc_real u0 = fxsmc_ctrl_update(&c, 0, (fxsmc_real)y0);
  const fxsmc_real nan = (fxsmc_real)NAN;
  const fxsmc_real u1 = fxsmc_ctrl_update(&c, 1, nan);
  if (!(u1 == u0) || (fxsmc_ctrl_status(&c) & FXSMC_CTRL_HELD_NAN) == 0u) return 2;
  if ((fxsmc_ctrl_status(&c) & FXSMC_CTRL_TICK_GAP) != 0u) return 3;
  (void)fxsmc_ctrl_update(&c, 5, (fxsmc_real)y0);
  if ((fxsmc_ctrl_status(&c) & FXSMC_CTRL_TICK_GAP) == 0u || fxsmc_ctrl_missed_ticks(&c) != 3u)
    return 4;
  fxsmc_ctrl_reset(&c);
  if (fxsmc_ctrl_status(&c) != 0u || fxsmc_ctrl_missed_ticks(&c) != 0u) return 5;
  if (!(fxsmc_ctrl_update(&c, 0, (fxsmc_real)y0) == u0)) return 6;
  printf("{\"nan_held\": true, \"missed_ticks\": 3}\n");
  return 0;
}

#ifdef FXSMC_MPS2
/* CMSDK APB timer 0 (ARM DDI 0479C, 4.4): CTRL +0x0, VALUE +0x4, RELOAD +0x8; counts down. */
static volatile uint32_t* const kTimer0 = (volatile uint32_t*)0x40000000u;
static uint32_t timer_now(void) { return kTimer0[1]; }
static void timer_start(void) {
  kTimer0[2] = 0xFFFFFFFFu;
  kTimer0[1] = 0xFFFFFFFFu;
  kTimer0[0] = 1u;
}
#endif

static double from_bits(unsigned long hi, unsigned long lo) {
  const uint64_t b = ((uint64_t)hi << 32) | (uint64_t)lo;
  double x;
  memcpy(&x, &b, sizeof x);
  return x;
}
static void to_bits(double x, unsigned long* hi, unsigned long* lo) {
  uint64_t b;
  memcpy(&b, &x, sizeof b);
  *hi = (unsigned long)(b >> 32);
  *lo = (unsigned long)(b & 0xFFFFFFFFu);
}

#define MAX_TICKS 20000
static double g_y[MAX_TICKS];
static double g_u[MAX_TICKS];

#ifdef FXSMC_MPS2
/* Stack high-water mark of the updates: the 8 KB below the current stack pointer painted before
 * them and scanned after (the callees' frames included, newlib's libm too). */
#define PAINT_WORDS 2048u
static uint32_t* g_paint_lo;
static uint32_t* stack_pointer(void) {
  uint32_t* sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}
static void paint_stack(void) {
  uint32_t* sp = stack_pointer();
  g_paint_lo = sp - PAINT_WORDS;
  for (volatile uint32_t* p = g_paint_lo; p < sp - 16; ++p) *p = 0xA5A5A5A5u;
}
static unsigned long stack_used(void) {
  uint32_t* sp = stack_pointer();
  uint32_t* p = g_paint_lo;
  while (p < sp && *p == 0xA5A5A5A5u) ++p;
  return (unsigned long)((uintptr_t)sp - (uintptr_t)p);
}
#endif

int main(int argc, char** argv) {
  const char* yname = argc > 1 ? argv[1] : "y.txt";
  const char* uname = argc > 2 ? argv[2] : "u.txt";
  FILE* fy = fopen(yname, "r");
  if (fy == NULL) {
    fprintf(stderr, "replay: cannot open %s\n", yname);
    return 2;
  }
  uint32_t n = 0;
  unsigned long hi, lo;
  while (n < MAX_TICKS && fscanf(fy, "%8lx%8lx", &hi, &lo) == 2) g_y[n++] = from_bits(hi, lo);
  fclose(fy);
  static fxsmc_ctrl ctrl;
  if (fxsmc_ctrl_init(&ctrl) != FXSMC_CTRL_OK) return 3;
  if (check_set_gains(&ctrl) != 0) {
    fprintf(stderr, "replay: fxsmc_ctrl_set_gains did not refuse an even p[0]\n");
    return 4;
  }
  if (n > 0 && check_edges(g_y[0]) != 0) {
    fprintf(stderr, "replay: the NaN / tick-gap behaviour is not as documented\n");
    return 5;
  }
#ifdef FXSMC_MPS2
  uint64_t ticks = 0;
  timer_start();
  paint_stack();
#endif
  for (uint32_t k = 0; k < n; ++k) {
#ifdef FXSMC_MPS2
    const uint32_t t0 = timer_now();
#endif
    ARM_ALLOC(1);
    g_u[k] = (double)fxsmc_ctrl_update(&ctrl, k, (fxsmc_real)g_y[k]);
    ARM_ALLOC(0);
#ifdef FXSMC_MPS2
    ticks += (uint32_t)(t0 - timer_now());
#endif
  }
#ifdef FXSMC_MPS2
  const unsigned long stack = stack_used();
#endif
  FILE* fu = fopen(uname, "w");
  if (fu == NULL) {
    fprintf(stderr, "replay: cannot open %s\n", uname);
    return 2;
  }
  for (uint32_t k = 0; k < n; ++k) {
    to_bits(g_u[k], &hi, &lo);
    fprintf(fu, "%08lx%08lx\n", hi, lo);
  }
  fclose(fu);
#ifdef FXSMC_MPS2
  /* 40 instructions per timer tick (see above), the timer reads included */
  printf("{\"updates\": %lu, \"instructions_per_update\": %.1f, \"stack_bytes\": %lu}\n",
         (unsigned long)n, n ? 40.0 * (double)ticks / (double)n : 0.0, stack);
#elif defined(FXSMC_COUNT_ALLOC)
  printf("{\"updates\": %lu, \"allocations_in_update\": %lu}\n", (unsigned long)n, g_allocs);
#else
  printf("{\"updates\": %lu}\n", (unsigned long)n);
#endif
  return 0;
}
