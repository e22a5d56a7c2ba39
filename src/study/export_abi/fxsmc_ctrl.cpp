// fxsmc exported controller: the C interface over the library's SampledController
// (fxsmc/control/sampled_controller.hpp, the class `fxsmc simulate` runs in sampled mode).
// SPDX-License-Identifier: BSD-3-Clause (LICENSE in this folder).
//
// Freestanding: no heap, no exceptions, no RTTI, no I/O. The configuration was validated on the
// host by `fxsmc export`; fxsmc_ctrl_set_gains checks the gains' rules here (check_gains, the
// rules' one declaration) and returns the first broken one as a code.
#include "fxsmc_ctrl.h"

#include <cmath>
#include <cstring>
#include <new>

#include "fxsmc_ctrl_config.hpp"

namespace {

using Scalar = fxsmc_export::Scalar;
using Ctrl = fxsmc_export::Controller;

struct Box {
  Ctrl ctrl;
  fxsmc::Gains gains;  // the gains in use (set_gains), double: the rules are checked on these
  Scalar u_held;
  std::uint32_t status;
  bool ready;
  bool started;          // an update has run since init/reset
  std::uint32_t next;    // the tick expected next
  std::uint32_t missed;  // ticks skipped
};
static_assert(sizeof(Box) <= FXSMC_CTRL_STATE_SIZE,
              "fxsmc_ctrl: FXSMC_CTRL_STATE_SIZE is smaller than the controller's state");
static_assert(alignof(Box) <= alignof(double), "fxsmc_ctrl: the state needs a larger alignment");

Box* box(fxsmc_ctrl* c) noexcept { return std::launder(reinterpret_cast<Box*>(c->opaque.bytes)); }
const Box* box(const fxsmc_ctrl* c) noexcept {
  return std::launder(reinterpret_cast<const Box*>(c->opaque.bytes));
}

void build(fxsmc_ctrl* c, const fxsmc::Gains& g) noexcept {
  fxsmc::SampledControllerConfig cfg = fxsmc_export::config();
  cfg.controller.gains = g;
  ::new (static_cast<void*>(c->opaque.bytes))
      Box{fxsmc_export::make_controller(cfg), g, Scalar(0), 0U, true, false, 0U, 0U};
}

}  // namespace

extern "C" {

int fxsmc_ctrl_init(fxsmc_ctrl* c) {
  if (c == nullptr) return FXSMC_CTRL_ERR_NULL;
  build(c, fxsmc_export::config().controller.gains);
  return FXSMC_CTRL_OK;
}

fxsmc_real fxsmc_ctrl_update(fxsmc_ctrl* c, uint32_t k, fxsmc_real y) {
  if (c == nullptr) return fxsmc_real(0);
  Box* b = box(c);
  if (!b->ready) return fxsmc_real(0);
  if (b->started && k != b->next) {
    b->status |= FXSMC_CTRL_TICK_GAP;
    if (k > b->next) b->missed += k - b->next;
  }
  b->started = true;
  b->next = k + 1U;
  if ((b->status & FXSMC_CTRL_NONFINITE) != 0U) return fxsmc_real(0);
  if (!std::isfinite(y)) {
    // A lost measurement: hold the last u and leave the observers as they are.
    b->status |= FXSMC_CTRL_HELD_NAN;
    return b->u_held;
  }
  // t = k Ts in double: a float time would lose the millisecond after a few hours.
  const double t = static_cast<double>(k) * fxsmc_export::kSampleTime;
  Scalar u = b->ctrl.update(t, static_cast<Scalar>(y));
  if (!std::isfinite(u)) {
    b->status |= FXSMC_CTRL_NONFINITE;
    b->u_held = Scalar(0);
    return fxsmc_real(0);
  }
  // The actuator's limit of the configuration ([actuator] u_max; 0 = none), as the simulation
  // applies it after the controller.
  if (fxsmc_export::kUMax > 0.0) {
    const auto lim = static_cast<Scalar>(fxsmc_export::kUMax);
    if (u > lim || u < -lim) {
      b->status |= FXSMC_CTRL_SATURATED;
      u = u > lim ? lim : -lim;
    }
  }
  b->u_held = u;
  return u;
}

void fxsmc_ctrl_reset(fxsmc_ctrl* c) {
  if (c == nullptr || !box(c)->ready) return;
  const fxsmc::Gains g = box(c)->gains;
  box(c)->~Box();
  build(c, g);
}

int fxsmc_ctrl_set_gains(fxsmc_ctrl* c, const fxsmc_gains* in) {
  if (c == nullptr || in == nullptr) return FXSMC_CTRL_ERR_NULL;
  if (!box(c)->ready) return FXSMC_CTRL_ERR_NOT_INIT;
  fxsmc::Gains g = box(c)->gains;
  for (int j = 0; j < 4; ++j) {
    const auto u = static_cast<std::size_t>(j);
    g.a[u] = in->a[j];
    g.b[u] = in->b[j];
    g.p[u] = in->p[j];
    g.q[u] = in->q[j];
    g.m[u] = in->m[j];
    g.n[u] = in->n[j];
  }
  for (std::size_t i = 0; i < 2; ++i) {
    g.iota[i] = in->iota[i];
    g.r[i] = in->r[i];
  }
  for (std::size_t i = 0; i < 5; ++i) g.c[i] = in->c[i];
  g.beta1 = in->beta1;
  g.beta2 = in->beta2;
  g.singularity_eps = in->singularity_eps;
  const int code = fxsmc::gain_rule_code(g);
  if (code != 0) return code;
  // The new gains and the model that goes with them (c1 = c[0] enters delta2, eq. 36); the
  // internal states and the derivative source's state are kept.
  Box* b = box(c);
  b->ctrl.set_gains(g, fxsmc_export::model_for(g));
  b->gains = g;
  return FXSMC_CTRL_OK;
}

int fxsmc_ctrl_get_gains(const fxsmc_ctrl* c, fxsmc_gains* out) {
  if (c == nullptr || out == nullptr) return FXSMC_CTRL_ERR_NULL;
  if (!box(c)->ready) return FXSMC_CTRL_ERR_NOT_INIT;
  const fxsmc::Gains& g = box(c)->gains;
  for (int j = 0; j < 4; ++j) {
    const auto u = static_cast<std::size_t>(j);
    out->a[j] = static_cast<fxsmc_real>(g.a[u]);
    out->b[j] = static_cast<fxsmc_real>(g.b[u]);
    out->p[j] = g.p[u];
    out->q[j] = g.q[u];
    out->m[j] = g.m[u];
    out->n[j] = g.n[u];
  }
  for (std::size_t i = 0; i < 2; ++i) {
    out->iota[i] = static_cast<fxsmc_real>(g.iota[i]);
    out->r[i] = static_cast<fxsmc_real>(g.r[i]);
  }
  for (std::size_t i = 0; i < 5; ++i) out->c[i] = static_cast<fxsmc_real>(g.c[i]);
  out->beta1 = static_cast<fxsmc_real>(g.beta1);
  out->beta2 = static_cast<fxsmc_real>(g.beta2);
  out->singularity_eps = static_cast<fxsmc_real>(g.singularity_eps);
  return FXSMC_CTRL_OK;
}

const char* fxsmc_ctrl_rule(int code) {
  if (code == 0) return "";
  if (code < 0 || code > fxsmc_export::kRuleCount) return "unknown rule";
  return fxsmc_export::kRuleText[code - 1];
}

uint32_t fxsmc_ctrl_status(const fxsmc_ctrl* c) {
  return c == nullptr || !box(c)->ready ? 0U : box(c)->status;
}

uint32_t fxsmc_ctrl_missed_ticks(const fxsmc_ctrl* c) {
  return c == nullptr || !box(c)->ready ? 0U : box(c)->missed;
}

}  // extern "C"
