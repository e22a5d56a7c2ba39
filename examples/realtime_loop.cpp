// A real control loop at 1 kHz: the deployable SampledController (FFSMC by default) against the
// paper's manipulator, integrated by RK4 between samples (10 sub-steps of 0.1 ms) with u held.
// The controller gets only the encoder's x1 (optionally noisy); it never sees x2 or d.
//
//   realtime_loop [CONFIG] [--derivatives backward-difference|observer|levant] [--noise STD]
//
// Checks its own result: |e1| <= 0.02 rad for t >= 3 s.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/measurement.hpp"
#include "fxsmc/sim/rk4.hpp"

int main(int argc, char** argv) {
  using namespace fxsmc;
  std::string path = std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml";
  std::string src = "levant";
  double noise = 1e-4;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--derivatives") == 0 && i + 1 < argc)
      src = argv[++i];
    else if (std::strcmp(argv[i], "--noise") == 0 && i + 1 < argc)
      noise = std::atof(argv[++i]);
    else
      path = argv[i];
  }
  try {
    const RunConfig cfg = load_config(path, {"simulation.derivatives=\"" + src + "\""});
    const double ts = 1e-3;  // 1 kHz
    const int sub = 10;      // plant RK4 sub-steps per sample
    SampledControllerConfig sc;
    sc.controller = cfg.controller;
    sc.sample_time = ts;
    sc.levant = cfg.extras.levant;
    sc.initial = initial_state(cfg).segment<kNCtrl>(kNPlant);
    const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
    SampledController<ManipulatorModel, SinusoidReference> ctrl(sc, plant.model(), cfg.reference);
    MeasurementParams mp;
    mp.noise = noise > 0 ? NoiseKind::kGaussian : NoiseKind::kNone;
    mp.noise_std = noise;
    mp.seed = 1;
    Sensor encoder(mp);

    Eigen::Vector2d x(cfg.initial.x1, cfg.initial.x2);
    double u = 0.0, worst = 0.0, isv = 0.0;
    const long n = 10000;  // 10 s
    for (long k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) * ts;
      u = ctrl.update(t, encoder.sample(x[0]));  // the whole controller: one call per sample
      const double e1 = x[0] - cfg.reference(t).x1d;
      if (t >= 3.0) worst = std::max(worst, std::abs(e1));
      isv += u * u * ts;
      if (k % 2000 == 0)
        fmt::print("t = {:5.2f} s  x1 = {:+.5f}  e1 = {:+.2e}  u = {:+8.4f}  dhat = {:+.4f}\n", t,
                   x[0], e1, u, ctrl.last().dhat);
      const auto f = [&](double tt, const Eigen::Vector2d& z) {
        return Eigen::Vector2d(z[1], plant.accel(tt, z[0], z[1], u));  // eq. (33), u held
      };
      for (int j = 0; j < sub; ++j) x = rk4_step(f, t + j * ts / sub, x, ts / sub);
    }
    fmt::print(
        "{} with {} derivatives at 1 kHz, noise std {:g} rad: ISV_u ~ {:.4g}, max |e1| (t >= 3 s) "
        "= {:.3g} rad\n",
        to_string(cfg.controller.method), src, noise, isv, worst);
    return worst <= 0.02 ? EXIT_SUCCESS : EXIT_FAILURE;
  } catch (const ConfigError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 2;
  }
}
