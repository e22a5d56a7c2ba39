/* fxsmc exported controller: the C interface (fxsmc export, docs/deploy.md).
 * SPDX-License-Identifier: BSD-3-Clause (LICENSE in this folder).
 *
 * One controller per fxsmc_ctrl object, sampled at FXSMC_CTRL_SAMPLE_TIME seconds:
 *   fxsmc_ctrl c;
 *   fxsmc_ctrl_init(&c);                      // the exported configuration's gains and state
 *   every tick k = 0, 1, 2, ...:  u = fxsmc_ctrl_update(&c, k, y);   // y: measured x1, rad
 * u is held until the next tick (zero-order hold). No heap, no exceptions, no I/O. */
#ifndef FXSMC_CTRL_H
#define FXSMC_CTRL_H

#include <stdint.h>

#include "fxsmc_ctrl_config.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The controller's state: opaque, FXSMC_CTRL_STATE_SIZE bytes, 8-byte aligned (the C++ side
 * checks the size with static_assert). */
typedef struct fxsmc_ctrl {
  union {
    unsigned char bytes[FXSMC_CTRL_STATE_SIZE];
    double align_;
  } opaque;
} fxsmc_ctrl;

/* The gains of Table 1 (eq. 12-15), in the configuration's names: a[j], b[j], p[j], q[j], m[j],
 * n[j] (j = 0..3: the surfaces of s1, s2, sigma, xi), iota[2], r[2], c[5], beta1, beta2,
 * singularity_eps. */
typedef struct fxsmc_gains {
  fxsmc_real a[4], b[4];
  int32_t p[4], q[4], m[4], n[4];
  fxsmc_real iota[2], r[2], c[5];
  fxsmc_real beta1, beta2, singularity_eps;
} fxsmc_gains;

/* Return codes: 0 = done; < 0 = an argument error; > 0 (fxsmc_ctrl_set_gains) = the rule of
 * the gains that is broken, fxsmc_ctrl_rule(code) names it. */
enum { FXSMC_CTRL_OK = 0, FXSMC_CTRL_ERR_NULL = -1, FXSMC_CTRL_ERR_NOT_INIT = -2 };

/* Status bits of fxsmc_ctrl_status(). */
enum {
  FXSMC_CTRL_HELD_NAN = 1,   /* a measurement was NaN or infinite: u was held, the state kept */
  FXSMC_CTRL_SATURATED = 2,  /* the last u was clipped to +-FXSMC_CTRL_U_MAX */
  FXSMC_CTRL_NONFINITE = 4,  /* the laws produced a non-finite u: u = 0 held until reset */
  FXSMC_CTRL_TICK_GAP = 8    /* a tick was not the previous one + 1 (an overrun skipped ticks,
                                or a repeated/backward tick): fxsmc_ctrl_missed_ticks counts */
};

/* Builds the exported controller in *c (its gains, sample time, reference and initial state). */
int fxsmc_ctrl_init(fxsmc_ctrl* c);
/* One sample: tick k (t = k Ts for the reference), measured x1 y (rad); returns u (N m for the
 * manipulator), to be held until tick k + 1. The internal states advance by one Ts per call:
 * after an overrun (ticks skipped) the reference is at the right time, the observers are behind
 * by the missed ticks (FXSMC_CTRL_TICK_GAP; docs/deploy.md). */
fxsmc_real fxsmc_ctrl_update(fxsmc_ctrl* c, uint32_t k, fxsmc_real y);
/* Back to the state of fxsmc_ctrl_init, keeping the gains set since. */
void fxsmc_ctrl_reset(fxsmc_ctrl* c);
/* New gains from the next update on (the internal states are kept). Checks every rule of the
 * gains on the target first; on a broken rule returns its code (> 0) and changes nothing. */
int fxsmc_ctrl_set_gains(fxsmc_ctrl* c, const fxsmc_gains* g);
/* The gains in use. */
int fxsmc_ctrl_get_gains(const fxsmc_ctrl* c, fxsmc_gains* g);
/* What fxsmc_ctrl_set_gains' code > 0 means, e.g. "gains.p[0]: must be odd (Remark 7)"; "" for
 * 0, "unknown rule" past the last. */
const char* fxsmc_ctrl_rule(int code);
/* FXSMC_CTRL_* status bits since init/reset. */
uint32_t fxsmc_ctrl_status(const fxsmc_ctrl* c);
/* Ticks skipped since init/reset (the sum of k - (previous k + 1) over the updates where k ran
 * ahead). */
uint32_t fxsmc_ctrl_missed_ticks(const fxsmc_ctrl* c);

#ifdef __cplusplus
}
#endif

#endif /* FXSMC_CTRL_H */
