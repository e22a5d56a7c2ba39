#include "fxsmc/study/export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/plant/reference.hpp"
#include "fxsmc/sim/sampled.hpp"
#include "fxsmc/study/system.hpp"

namespace fxsmc {
namespace {

template <class S>
struct IsSampledSystem : std::false_type {};
template <class P, class R>
struct IsSampledSystem<SampledSystem<P, R>> : std::true_type {};

/// A double as a C++ literal that reads back to the same double (17 significant digits).
std::string lit(double v) {
  if (v == 0.0) return std::signbit(v) ? "-0.0" : "0.0";
  std::string s = fmt::format("{:.17g}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

template <std::size_t N>
std::string lits(const std::array<double, N>& a) {
  std::string s = "{";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + lit(a[i]);
  return s + "}";
}
template <std::size_t N>
std::string ints(const std::array<int, N>& a) {
  std::string s = "{";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + std::to_string(a[i]);
  return s + "}";
}

std::string enum_lit(Method m) {
  switch (m) {
    case Method::kFfsmc:
      return "fxsmc::Method::kFfsmc";
    case Method::kFtsmc:
      return "fxsmc::Method::kFtsmc";
    case Method::kOfsmc:
      return "fxsmc::Method::kOfsmc";
  }
  return "";
}
std::string enum_lit(DerivativeSource d) {
  switch (d) {
    case DerivativeSource::kBackwardDifference:
      return "fxsmc::DerivativeSource::kBackwardDifference";
    case DerivativeSource::kObserver:
      return "fxsmc::DerivativeSource::kObserver";
    case DerivativeSource::kLevant:
      return "fxsmc::DerivativeSource::kLevant";
    case DerivativeSource::kKnownInput:
      return "fxsmc::DerivativeSource::kKnownInput";
    case DerivativeSource::kOracle:
      return "fxsmc::DerivativeSource::kOracle";
  }
  return "";
}
std::string enum_lit(Switching s) {
  return s == Switching::kImplicit ? "fxsmc::Switching::kImplicit" : "fxsmc::Switching::kExplicit";
}
std::string enum_lit(LevantDiscretisation d) {
  return d == LevantDiscretisation::kEuler ? "fxsmc::LevantDiscretisation::kEuler"
                                           : "fxsmc::LevantDiscretisation::kHomogeneous";
}

/// The statements that fill `c` (a SampledControllerConfig) with scfg's values, field by field.
std::string config_body(const SampledControllerConfig& s) {
  const Gains& g = s.controller.gains;
  std::string b;
  const auto line = [&b](const std::string& l) { b += "  " + l + "\n"; };
  line("c.controller.method = " + enum_lit(s.controller.method) + ";");
  line("c.controller.derivatives = " + enum_lit(s.controller.derivatives) + ";");
  line("c.controller.u_limit = " + lit(s.controller.u_limit) + ";");
  line("c.controller.gains.a = " + lits(g.a) + ";");
  line("c.controller.gains.b = " + lits(g.b) + ";");
  line("c.controller.gains.p = " + ints(g.p) + ";");
  line("c.controller.gains.q = " + ints(g.q) + ";");
  line("c.controller.gains.m = " + ints(g.m) + ";");
  line("c.controller.gains.n = " + ints(g.n) + ";");
  line("c.controller.gains.iota = " + lits(g.iota) + ";");
  line("c.controller.gains.r = " + lits(g.r) + ";");
  line("c.controller.gains.c = " + lits(g.c) + ";");
  line("c.controller.gains.beta1 = " + lit(g.beta1) + ";");
  line("c.controller.gains.beta2 = " + lit(g.beta2) + ";");
  line("c.controller.gains.singularity_eps = " + lit(g.singularity_eps) + ";");
  line("c.sample_time = " + lit(s.sample_time) + ";");
  line("c.levant.order = " + std::to_string(s.levant.order) + ";");
  line("c.levant.lipschitz = " + lit(s.levant.lipschitz) + ";");
  line("c.levant.lipschitz_q = " + lit(s.levant.lipschitz_q) + ";");
  line("c.levant.noise = " + lit(s.levant.noise) + ";");
  line("c.levant.discretisation = " + enum_lit(s.levant.discretisation) + ";");
  std::string init;
  for (int i = 0; i < kNCtrl; ++i) init += (i ? ", " : "") + lit(s.initial[i]);
  line("c.initial << " + init + ";");
  line("c.switching = " + enum_lit(s.switching) + ";");
  line("c.known_input.lipschitz = " + lit(s.known_input.lipschitz) + ";");
  line("c.known_input.noise = " + lit(s.known_input.noise) + ";");
  line("c.known_input.accuracy = " + lit(s.known_input.accuracy) + ";");
  return b;
}

/// Every rule of the gains as "gains.KEY: TEXT", in check_gains' order (fxsmc_ctrl_rule).
std::vector<std::string> rule_texts() {
  std::vector<std::string> out;
  check_gains(Gains{}, [&](bool, GainField f, double, GainRule r, long long) {
    const std::string key = f.index < 0 ? fmt::format("gains.{}", f.name)
                                        : fmt::format("gains.{}[{}]", f.name, f.index);
    std::string text = gain_rule_text(r, 0);
    // the rules whose text names another gain's value: named, not valued, on the target
    if (r == GainRule::kPBelowQ) text = "must satisfy 0 < p < q (eq. 12)";
    if (r == GainRule::kMBetween) text = "must satisfy 0 < n < m < 2n (eq. 12)";
    out.push_back(key + ": " + text);
  });
  return out;
}

[[noreturn]] void refuse(const RunConfig& cfg, const std::string& key, const std::string& value,
                         const std::string& rule) {
  throw ConfigError({{key, value, rule, cfg.source}});
}

std::string quoted(std::string_view s) { return fmt::format("\"{}\"", s); }

std::string c_header_config(const SampledControllerConfig& s, ExportScalar scalar,
                            std::size_t state_size, double u_max, const std::string& source) {
  const bool f = scalar == ExportScalar::kFloat;
  return fmt::format(
      "/* fxsmc exported controller: the exported configuration's constants for C.\n"
      " * Generated by `fxsmc export` from {} - do not edit (export again).\n"
      " * SPDX-License-Identifier: BSD-3-Clause (LICENSE in this folder). */\n"
      "#ifndef FXSMC_CTRL_CONFIG_H\n#define FXSMC_CTRL_CONFIG_H\n\n"
      "/* the controller's arithmetic: fxsmc export --scalar {} */\n"
      "typedef {} fxsmc_real;\n"
      "#define FXSMC_CTRL_SCALAR_{} 1\n"
      "/* Ts, s: call fxsmc_ctrl_update once per Ts */\n"
      "#define FXSMC_CTRL_SAMPLE_TIME {}\n"
      "/* the actuator limit |u| <= U_MAX the output is clipped to ([actuator] u_max; 0 = none) "
      "*/\n"
      "#define FXSMC_CTRL_U_MAX {}\n"
      "/* bytes of fxsmc_ctrl (checked against the C++ state by static_assert) */\n"
      "#define FXSMC_CTRL_STATE_SIZE {}\n\n"
      "#endif /* FXSMC_CTRL_CONFIG_H */\n",
      source, f ? "float" : "double", f ? "float" : "double", f ? "FLOAT" : "DOUBLE",
      lit(s.sample_time), lit(u_max), state_size);
}

std::string cpp_config(const SampledControllerConfig& s, const ManipulatorParams& p,
                       const SinusoidReference& r, ExportScalar scalar, double u_max,
                       const std::string& source) {
  const bool f = scalar == ExportScalar::kFloat;
  std::string rules;
  const std::vector<std::string> texts = rule_texts();
  for (const std::string& t : texts) rules += fmt::format("    \"{}\",\n", t);
  return fmt::format(
      "// fxsmc exported controller: the exported configuration, baked in as the library's own\n"
      "// structs (the values `fxsmc simulate` runs). Generated by `fxsmc export` from {} - do\n"
      "// not edit (export again). SPDX-License-Identifier: BSD-3-Clause (LICENSE).\n"
      "#pragma once\n\n"
      "#include \"fxsmc/control/sampled_controller.hpp\"\n"
      "#include \"fxsmc/plant/manipulator.hpp\"\n"
      "#include \"fxsmc/plant/reference.hpp\"\n\n"
      "namespace fxsmc_export {{\n\n"
      "using Scalar = {};\n"
      "using Model = fxsmc::BasicManipulatorModel<Scalar>;\n"
      "using Reference = fxsmc::SinusoidReference;\n"
      "using Controller = fxsmc::BasicSampledController<Model, Reference, Scalar>;\n\n"
      "inline constexpr double kSampleTime = {};  // Ts, s\n"
      "inline constexpr double kUMax = {};  // [actuator] u_max (0: none)\n\n"
      "/// The controller's configuration (method, gains, Ts, derivative source, initial state).\n"
      "inline fxsmc::SampledControllerConfig config() {{\n"
      "  fxsmc::SampledControllerConfig c{{}};\n{}"
      "  return c;\n}}\n\n"
      "/// The designer's model of eq. (33), (36): the nominal J, B, MGL, eta, |d'| bound; c1\n"
      "/// (gains.c[0]).\n"
      "inline Model model(double c1) {{\n"
      "  fxsmc::ManipulatorParams p{{}};\n"
      "  p.J = {};\n  p.B = {};\n  p.MGL = {};\n  p.eta = {};\n  p.d_dot_bound = {};\n"
      "  return Model(p, c1);\n}}\n\n"
      "/// The reference x1d = offset + amplitude cos(omega t + phase) (eq. 34).\n"
      "inline Reference reference() {{\n"
      "  Reference r{{}};\n"
      "  r.amplitude = {};\n  r.omega = {};\n  r.phase = {};\n  r.offset = {};\n"
      "  return r;\n}}\n\n"
      "/// The controller of cfg, checked on the host by fxsmc export (no exception here).\n"
      "inline Controller make_controller(const fxsmc::SampledControllerConfig& cfg) {{\n"
      "  return Controller(cfg, model(cfg.controller.gains.c[0]), reference(),\n"
      "                    fxsmc::Unchecked{{}});\n}}\n\n"
      "/// fxsmc_ctrl_rule(code): the rules of the gains in fxsmc::check_gains' order.\n"
      "inline constexpr int kRuleCount = {};\n"
      "inline constexpr const char* kRuleText[kRuleCount] = {{\n{}}};\n\n"
      "}}  // namespace fxsmc_export\n",
      source, f ? "float" : "double", lit(s.sample_time), lit(u_max), config_body(s), lit(p.J),
      lit(p.B), lit(p.MGL), lit(p.eta), lit(p.d_dot_bound), lit(r.amplitude), lit(r.omega),
      lit(r.phase), lit(r.offset), texts.size(), rules);
}

/// The folder's CMakeLists.txt: a static library of the controller (host or cross compiler).
std::string cmake_lists() {
  return R"cm(# fxsmc exported controller (fxsmc export). SPDX-License-Identifier: BSD-3-Clause.
# add_subdirectory(this folder) in a firmware project, or build it alone:
#   cmake -B build -DCMAKE_TOOLCHAIN_FILE=<your arm-none-eabi toolchain> && cmake --build build
cmake_minimum_required(VERSION 3.16)
project(fxsmc_ctrl CXX)
set(FXSMC_EIGEN_DIR "/usr/include/eigen3" CACHE PATH "Eigen 3.4 headers (header-only)")
add_library(fxsmc_ctrl STATIC fxsmc_ctrl.cpp)
target_include_directories(fxsmc_ctrl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(fxsmc_ctrl SYSTEM PRIVATE ${FXSMC_EIGEN_DIR})
target_compile_features(fxsmc_ctrl PRIVATE cxx_std_20)
# Freestanding: no exceptions, no RTTI; no fused multiply-add the host simulation does not do;
# Eigen without its own vectorisation or asserts (bit-for-bit with the host build).
target_compile_options(fxsmc_ctrl PRIVATE -fno-exceptions -fno-rtti -ffp-contract=off
                       -fno-math-errno)
target_compile_definitions(fxsmc_ctrl PRIVATE EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE
                           EIGEN_DONT_ALIGN_STATICALLY)
)cm";
}

/// The folder's plain Makefile (the same flags).
std::string makefile() {
  return "# fxsmc exported controller (fxsmc export). SPDX-License-Identifier: BSD-3-Clause.\n"
         "#   make                                   # the host's c++\n"
         "#   make CXX=arm-none-eabi-g++ AR=arm-none-eabi-ar CPUFLAGS=\"-mcpu=cortex-m4 "
         "-mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard\"\n"
         "CXX ?= c++\nAR ?= ar\nEIGEN ?= /usr/include/eigen3\nCPUFLAGS ?=\n"
         "CXXFLAGS ?= -O2\n"
         "FLAGS = -std=c++20 -fno-exceptions -fno-rtti -ffp-contract=off -fno-math-errno "
         "-DEIGEN_NO_DEBUG -DEIGEN_DONT_VECTORIZE -DEIGEN_DONT_ALIGN_STATICALLY -I. -Iinclude "
         "-isystem $(EIGEN)\n\n"
         "libfxsmc_ctrl.a: fxsmc_ctrl.o\n\t$(AR) rcs $@ $^\n\n"
         "fxsmc_ctrl.o: fxsmc_ctrl.cpp fxsmc_ctrl.h fxsmc_ctrl_config.h fxsmc_ctrl_config.hpp\n"
         "\t$(CXX) $(CPUFLAGS) $(CXXFLAGS) $(FLAGS) -c $< -o $@\n\n"
         "clean:\n\trm -f fxsmc_ctrl.o libfxsmc_ctrl.a\n\n.PHONY: clean\n";
}

std::string readme(const RunConfig& cfg, const SampledControllerConfig& s, ExportScalar scalar,
                   std::size_t state_size) {
  return fmt::format(
      "# fxsmc exported controller\n\n"
      "Written by `fxsmc export` from `{}`: the deployable controller of fxsmc's sampled mode "
      "(the library's own `SampledController`, its headers under `include/`), with the "
      "configuration's gains, sample time, reference and derivative source baked in "
      "(`fxsmc_ctrl_config.hpp`). BSD-3-Clause (`LICENSE`).\n\n"
      "| | |\n|---|---|\n"
      "| method | {} |\n| derivative source | {} |\n| switching | {} |\n"
      "| sample time Ts | {} s |\n| arithmetic | {} |\n| state | {} bytes (`fxsmc_ctrl`) |\n\n"
      "## Use\n\n```c\n#include \"fxsmc_ctrl.h\"\nstatic fxsmc_ctrl ctrl;\n"
      "fxsmc_ctrl_init(&ctrl);\n/* every Ts, tick k = 0, 1, 2, ... */\n"
      "fxsmc_real u = fxsmc_ctrl_update(&ctrl, k, measured_x1);  /* hold u until the next tick */\n"
      "```\n\n"
      "- **Ticks.** k is the sample index (uint32: 49.7 days at 1 kHz); the reference is "
      "evaluated at t = k Ts in double. The internal states advance by one Ts per call: call "
      "it exactly once per tick. On an overrun, call it once for each missed tick.\n"
      "- **A NaN or infinite measurement** holds the last u and leaves the state unchanged "
      "(status bit FXSMC_CTRL_HELD_NAN). A non-finite u from the laws sets "
      "FXSMC_CTRL_NONFINITE and the output is 0 until fxsmc_ctrl_reset.\n"
      "- **Saturation.** u is clipped to +-FXSMC_CTRL_U_MAX when the configuration has an "
      "actuator limit; the laws' own anti-windup is the configuration's `actuator.anti_windup`.\n"
      "- **Gains** can be changed at run time with fxsmc_ctrl_set_gains; every rule of the "
      "gains is checked on the target and a broken one is returned as a code "
      "(fxsmc_ctrl_rule names it).\n\n"
      "## Build\n\n"
      "It needs a C++20 compiler and Eigen 3.4's headers (header-only; `EIGEN=` / "
      "`FXSMC_EIGEN_DIR`). No heap, exceptions, RTTI or I/O is used.\n\n"
      "```\nmake CXX=arm-none-eabi-g++ AR=arm-none-eabi-ar "
      "CPUFLAGS=\"-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard\"\n```\n"
      "or `add_subdirectory()` this folder and link `fxsmc_ctrl`.\n",
      cfg.source, to_string(s.controller.method), to_string(s.controller.derivatives),
      to_string(s.switching), lit(s.sample_time), to_string(scalar), state_size);
}

}  // namespace

ExportResult export_controller(const RunConfig& cfg, const ExportOptions& opt) {
  if (cfg.sim.mode != ControllerMode::kSampled) {
    refuse(cfg, "simulation.controller_mode", quoted(to_string(cfg.sim.mode)),
           "cannot be exported: fxsmc export writes the deployable controller of sampled mode "
           "(set simulation.controller_mode = \"sampled\" and its sample_time)");
  }
  if (cfg.controller.derivatives == DerivativeSource::kOracle) {
    refuse(cfg, "simulation.derivatives", "\"oracle\"",
           "cannot be exported: the oracle reads the true x2 and d, which a target does not have");
  }
  if (cfg.plant_kind != PlantKind::kManipulator) {
    refuse(cfg, "plant.model", quoted(to_string(cfg.plant_kind)),
           "cannot be exported yet: fxsmc export writes the built-in manipulator's controller "
           "(plant.model = \"manipulator\")");
  }
  if (cfg.reference_kind != ReferenceKind::kPaper) {
    refuse(cfg, "reference.model", quoted(to_string(cfg.reference_kind)),
           "cannot be exported yet: fxsmc export writes the sinusoid reference "
           "(reference.model = \"paper\")");
  }
  ExportResult res;
  const bool noisy = cfg.extras.measurement.noise != NoiseKind::kNone;
  if (cfg.controller.derivatives == DerivativeSource::kBackwardDifference && noisy) {
    res.warnings.push_back(
        "simulation.derivatives = \"backward-difference\" with sensor noise: the differences "
        "amplify the noise by 1/Ts (x1') and 1/Ts^2 (x1''), and u chatters with it "
        "(docs/tuning.md); \"known-input\" or \"levant\" is the deployable choice");
  }
  // The controller the simulation builds for cfg (the one builder, study/system.hpp): its laws,
  // Ts = M h, the derivative source's parameters, its initial state and the switching.
  std::optional<SampledControllerConfig> scfg;
  std::size_t state_size = 0;
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  with_system(plant, cfg, [&](auto& sys, const auto& /*x0*/) {
    if constexpr (IsSampledSystem<std::decay_t<decltype(sys)>>::value) {
      scfg = sys.controller().config();
      state_size = sizeof(sys.controller());
    }
  });
  if (!scfg) throw std::logic_error("fxsmc export: no sampled controller was built");
  // The C state holds the controller, its gains (double), u held, status and a flag; rounded up
  // to 16 bytes with room for a target whose alignment differs.
  const std::size_t size = (state_size + sizeof(Gains) + 64 + 15) / 16 * 16;
  const double u_max = cfg.extras.actuator.u_max;
  const std::string src = cfg.source.empty() ? "a configuration" : cfg.source;
  res.files.push_back(
      {"fxsmc_ctrl_config.h", c_header_config(*scfg, opt.scalar, size, u_max, src)});
  res.files.push_back({"fxsmc_ctrl_config.hpp",
                       cpp_config(*scfg, cfg.plant, cfg.reference, opt.scalar, u_max, src)});
  res.files.push_back({"CMakeLists.txt", cmake_lists()});
  res.files.push_back({"Makefile", makefile()});
  res.files.push_back({"README.md", readme(cfg, *scfg, opt.scalar, size)});
  for (const EmbeddedFile& e : embedded_controller_sources()) {
    std::string path(e.path);
    // the ABI's own files sit at the top of the folder, the library's keep their include paths
    const std::string abi = "src/study/export_abi/";
    if (path.rfind(abi, 0) == 0) path = path.substr(abi.size());
    if (path == "LICENSE") path = "LICENSE";
    res.files.push_back({path, std::string(e.text)});
  }
  return res;
}

}  // namespace fxsmc
