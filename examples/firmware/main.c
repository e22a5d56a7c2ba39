/* A firmware main loop around an exported fxsmc controller (docs/deploy.md): a timer interrupt
 * at 1/Ts counts the sample ticks; the loop samples the encoder at each new tick, runs one
 * update and writes the torque command, which the drive holds until the next one (zero-order
 * hold). The board functions are yours. SPDX-License-Identifier: BSD-3-Clause.
 *
 *   fxsmc export out/tune_deploy/best/knee.toml --out fw --scalar float
 *   make -C fw CXX=arm-none-eabi-g++ AR=arm-none-eabi-ar CPUFLAGS="-mcpu=cortex-m4 -mthumb \
 *        -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
 *   arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Ifw -c main.c */
#include <stdint.h>

#include "fxsmc_ctrl.h"

/* The board: the joint angle (rad), the torque command (N m), a fault line, a sleep. */
extern float board_read_encoder_rad(void);
extern void board_write_torque(float tau);
extern void board_fault(uint32_t status);
extern void board_wait_for_interrupt(void);

static fxsmc_ctrl g_ctrl;
static volatile uint32_t g_tick; /* ticks since start: written by the timer interrupt only */

/* The timer interrupt at 1/FXSMC_CTRL_SAMPLE_TIME Hz (e.g. SysTick with
 * SysTick_Config(SystemCoreClock * FXSMC_CTRL_SAMPLE_TIME)). */
void SysTick_Handler(void) { ++g_tick; }

int main(void) {
  if (fxsmc_ctrl_init(&g_ctrl) != FXSMC_CTRL_OK) board_fault(0u);
  uint32_t done = 0u; /* ticks handled */
  /* start the timer here */
  for (;;) {
    while (g_tick == done) board_wait_for_interrupt();
    /* The newest tick. When an update overran Ts the timer has counted past done + 1: the
     * controller is told the true tick (the reference stays on time), sets FXSMC_CTRL_TICK_GAP
     * and counts the skipped samples (fxsmc_ctrl_missed_ticks); the drive held the last u. */
    const uint32_t k = g_tick - 1u;
    done = k + 1u;
    /* A NaN reading (a lost encoder frame) holds the last u (FXSMC_CTRL_HELD_NAN). */
    const fxsmc_real u = fxsmc_ctrl_update(&g_ctrl, k, (fxsmc_real)board_read_encoder_rad());
    /* u is clipped to +-FXSMC_CTRL_U_MAX when the configuration has an actuator limit
     * (FXSMC_CTRL_SATURATED); the drive holds it until the next update. */
    board_write_torque((float)u);
    const uint32_t s = fxsmc_ctrl_status(&g_ctrl);
    if ((s & FXSMC_CTRL_NONFINITE) != 0u) board_fault(s); /* u = 0 until fxsmc_ctrl_reset */
  }
}
