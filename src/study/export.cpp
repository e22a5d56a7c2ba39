#include "fxsmc/study/export.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/plant/expression.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/plant/reference.hpp"
#include "fxsmc/sim/sampled.hpp"
#include "fxsmc/study/arm_controller.hpp"
#include "fxsmc/study/export_expr.hpp"
#include "fxsmc/study/float_check.hpp"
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

/// What the exported folder bakes in besides the controller's configuration: the model and the
/// reference as C++ (each defines a type and a factory), and how they were obtained.
struct Deployment {
  SampledControllerConfig scfg;
  /// Defines `using Model = ...;` and `inline Model model(double c1)`.
  std::string model_code;
  /// Defines `using Reference = ...;` and `inline Reference reference()`.
  std::string reference_code;
  /// The argument make_controller gives model(): the gains' c1 where the model's delta2 follows
  /// the gains (a single-joint plant), a constant where it does not (a URDF joint).
  std::string model_c1;
  std::string what;  ///< the plant and joint, for the README
};

/// The manipulator-form model of eq. (33), (36) from a host model's coefficients; delta1 /
/// delta2 replaced by translated expressions where given.
std::string manipulator_model_code(const ManipulatorCoefficients& k, const std::string& delta1,
                                   const std::string& delta2, const ExprConstants& constants) {
  std::string coeffs = fmt::format(
      "  fxsmc::ManipulatorCoefficients k{{}};\n"
      "  k.theta1 = {};  // -B/J\n  k.theta2 = {};  // -MGL/J\n  k.inv_j = {};  // 1/J\n"
      "  k.eta = {};\n  k.d_dot_bound = {};\n  k.c1 = c1;\n",
      lit(k.theta1), lit(k.theta2), lit(k.inv_j), lit(k.eta), lit(k.d_dot_bound));
  if (delta1.empty() && delta2.empty()) {
    return "/// The designer's model of eq. (33), (36) (the host model's coefficients).\n"
           "using Model = fxsmc::BasicManipulatorModel<Scalar>;\n"
           "inline Model model(double c1) {\n" +
           coeffs + "  return Model(k);\n}\n";
  }
  const std::vector<std::string> vars{"t", "x1", "xhat2"};
  const auto body = [&](const std::string& text, const char* own, const char* key) {
    if (text.empty()) return std::string(own);
    try {
      return "using V = Scalar;\n    return " + expr_to_cpp(text, vars, constants) + ";";
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(key) + ": " + e.what());
    }
  };
  return fmt::format(
      "/// The designer's model: f, g of eq. (33) from the host model's coefficients; delta1,\n"
      "/// delta2 the configuration's expressions (plant.delta1 = \"{}\", plant.delta2 = \"{}\"),\n"
      "/// translated by fxsmc export.\n"
      "struct Model {{\n"
      "  fxsmc::BasicManipulatorModel<Scalar> m;\n"
      "  [[nodiscard]] Scalar f(double t, Scalar x1, Scalar x2) const noexcept {{\n"
      "    return m.f(t, x1, x2);\n  }}\n"
      "  [[nodiscard]] Scalar g(double t, Scalar x1) const noexcept {{ return m.g(t, x1); }}\n"
      "  [[nodiscard]] Scalar delta1([[maybe_unused]] double t, [[maybe_unused]] Scalar x1,\n"
      "                              [[maybe_unused]] Scalar xhat2) const noexcept {{\n"
      "    {}\n  }}\n"
      "  [[nodiscard]] Scalar delta2([[maybe_unused]] double t, [[maybe_unused]] Scalar x1,\n"
      "                              [[maybe_unused]] Scalar xhat2) const noexcept {{\n"
      "    {}\n  }}\n"
      "  [[nodiscard]] Scalar eta() const noexcept {{ return m.eta(); }}\n"
      "}};\n"
      "inline Model model(double c1) {{\n{}  return "
      "Model{{fxsmc::BasicManipulatorModel<Scalar>(k)}};\n}}\n",
      delta1, delta2, body(delta1, "return m.delta1(t, x1, xhat2);", "plant.delta1"),
      body(delta2, "return m.delta2(t, x1, xhat2);", "plant.delta2"), coeffs);
}

std::string sinusoid_reference_code(const SinusoidReference& r) {
  return fmt::format(
      "/// The reference x1d = offset + amplitude cos(omega t + phase) (eq. 34), its\n"
      "/// trigonometry in Scalar (fxsmc::SinusoidReference::at).\n"
      "using Reference = fxsmc::SinusoidReferenceIn<Scalar>;\n"
      "inline Reference reference() {{\n"
      "  Reference r{{}};\n"
      "  r.r.amplitude = {};\n  r.r.omega = {};\n  r.r.phase = {};\n  r.r.offset = {};\n"
      "  return r;\n}}\n",
      lit(r.amplitude), lit(r.omega), lit(r.phase), lit(r.offset));
}

std::string cpp_config(const Deployment& d, ExportScalar scalar, double u_max,
                       const std::string& source) {
  const bool f = scalar == ExportScalar::kFloat;
  std::string rules;
  const std::vector<std::string> texts = rule_texts();
  for (const std::string& t : texts) rules += fmt::format("    \"{}\",\n", t);
  return fmt::format(
      "// fxsmc exported controller: the exported configuration, baked in as the library's own\n"
      "// structs (the values `fxsmc simulate` runs). Generated by `fxsmc export` from {} - do\n"
      "// not edit (export again). SPDX-License-Identifier: BSD-3-Clause (LICENSE).\n"
      "// plant: {}\n"
      "#pragma once\n\n"
      "#include <cmath>\n\n"
      "#include \"fxsmc/control/sampled_controller.hpp\"\n"
      "#include \"fxsmc/plant/manipulator.hpp\"\n"
      "#include \"fxsmc/plant/reference.hpp\"\n\n"
      "namespace fxsmc_export {{\n\n"
      "using Scalar = {};\n\n"
      "{}\n{}\n"
      "using Controller = fxsmc::BasicSampledController<Model, Reference, Scalar>;\n\n"
      "inline constexpr double kSampleTime = {};  // Ts, s\n"
      "inline constexpr double kUMax = {};  // [actuator] u_max (0: none)\n\n"
      "/// The controller's configuration (method, gains, Ts, derivative source, initial state).\n"
      "inline fxsmc::SampledControllerConfig config() {{\n"
      "  fxsmc::SampledControllerConfig c{{}};\n{}"
      "  return c;\n}}\n\n"
      "/// The model the controller with gains g uses (c1 enters delta2, eq. 36).\n"
      "inline Model model_for([[maybe_unused]] const fxsmc::Gains& g) {{ return model({}); }}\n\n"
      "/// The controller of cfg, checked on the host by fxsmc export (no exception here).\n"
      "inline Controller make_controller(const fxsmc::SampledControllerConfig& cfg) {{\n"
      "  return Controller(cfg, model_for(cfg.controller.gains), reference(), "
      "fxsmc::Unchecked{{}});\n}}\n\n"
      "/// fxsmc_ctrl_rule(code): the rules of the gains in fxsmc::check_gains' order.\n"
      "inline constexpr int kRuleCount = {};\n"
      "inline constexpr const char* kRuleText[kRuleCount] = {{\n{}}};\n\n"
      "}}  // namespace fxsmc_export\n",
      source, d.what, f ? "float" : "double", d.model_code, d.reference_code,
      lit(d.scfg.sample_time), lit(u_max), config_body(d.scfg), d.model_c1, texts.size(), rules);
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

/// The README's "Measured" section: what fxsmc export measured for this configuration.
std::string measured_section(const std::optional<FloatCheck>& fc, ExportScalar scalar,
                             const std::string& no_check) {
  std::string m =
      "## Measured\n\n"
      "- **Against the simulation.** Built with the host's compiler and this folder's flags, the "
      "double controller returns the u of `fxsmc simulate`'s controller to the bit on a "
      "recorded measurement sequence (fxsmc's tests/test_export.cpp, every method x derivative "
      "source x switching mode). On a target the libm differs (newlib): fxsmc's CI runs the "
      "exported paper case on emulated Cortex-M4F and M7 (qemu) against the host; docs/deploy.md "
      "of fxsmc gives the measured max |du| / max |u|, instructions per update, stack and code "
      "size.\n";
  if (scalar == ExportScalar::kFloat) {
    if (fc) {
      m += fmt::format(
          "- **Single precision in the closed loop** (this configuration, simulated on the host "
          "by fxsmc export: the float controller and the double one each in the loop of the "
          "double plant, the same sensor noise): max |u_float - u_double| / max |u_double| = "
          "{:.3g} ({:.3g} of {:.4g}); IAE_e1 {:.6g} (float) against {:.6g} (double); max |e1| "
          "after metrics.steady_from {:.3g} rad (float) against {:.3g} rad (double).{}\n",
          fc->max_du_rel, fc->max_du, fc->max_u, fc->iae_e1_float, fc->iae_e1_double,
          fc->max_e1_float, fc->max_e1_double,
          fc->note.empty() ? "" : " A run stopped early: " + fc->note + ".");
    } else {
      m += "- **Single precision in the closed loop:** not simulated for this configuration (" +
           no_check + ").\n";
    }
  }
  return m + "\n";
}

std::string readme(const RunConfig& cfg, const Deployment& d, ExportScalar scalar,
                   std::size_t state_size, const std::string& measured) {
  const SampledControllerConfig& s = d.scfg;
  return fmt::format(
      "# fxsmc exported controller\n\n"
      "Written by `fxsmc export` from `{}`: the deployable controller of fxsmc's sampled mode "
      "(the library's own `SampledController`, its headers under `include/`), with the "
      "configuration's gains, sample time, reference and derivative source baked in "
      "(`fxsmc_ctrl_config.hpp`). BSD-3-Clause (`LICENSE`).\n\n"
      "| | |\n|---|---|\n"
      "| plant | {} |\n"
      "| method | {} |\n| derivative source | {} |\n| switching | {} |\n"
      "| sample time Ts | {} s |\n| arithmetic | {} |\n| state | {} bytes (`fxsmc_ctrl`) |\n\n"
      "## Use\n\n```c\n#include \"fxsmc_ctrl.h\"\nstatic fxsmc_ctrl ctrl;\n"
      "fxsmc_ctrl_init(&ctrl);\n/* every Ts, tick k = 0, 1, 2, ... */\n"
      "fxsmc_real u = fxsmc_ctrl_update(&ctrl, k, measured_x1);  /* hold u until the next tick */\n"
      "```\n\n"
      "- **Ticks.** k is the sample index (uint32: 49.7 days at 1 kHz); the reference is "
      "evaluated at t = k Ts in double. The internal states advance by one Ts per call. After an "
      "overrun, pass the true tick: the reference stays on time, the observers are behind by "
      "the skipped samples, and the status says so (FXSMC_CTRL_TICK_GAP, "
      "fxsmc_ctrl_missed_ticks). examples/firmware/main.c of fxsmc shows a main loop.\n"
      "- **A NaN or infinite measurement** holds the last u and leaves the state unchanged "
      "(status bit FXSMC_CTRL_HELD_NAN). A non-finite u from the laws sets "
      "FXSMC_CTRL_NONFINITE and the output is 0 until fxsmc_ctrl_reset.\n"
      "- **Saturation.** u is clipped to +-FXSMC_CTRL_U_MAX when the configuration has an "
      "actuator limit; the laws' own anti-windup is the configuration's `actuator.anti_windup`.\n"
      "- **Gains** can be changed at run time with fxsmc_ctrl_set_gains; every rule of the "
      "gains is checked on the target and a broken one is returned as a code "
      "(fxsmc_ctrl_rule names it).\n\n"
      "## What it assumes\n\n"
      "- One call per sample time Ts, with the measured position x1 (rad) of the joint; the "
      "command u is applied by the drive and held until the next call (zero-order hold). The "
      "controller's derivative source and observers are discretised for exactly this Ts.\n"
      "- The designer's model and bounds of the configuration (f, g, delta1, delta2, eta; the "
      "derivative source's bounds) hold for the real plant: the controller was validated "
      "against them, not against the hardware.\n"
      "- Only x1 is measured: the controller never needs the velocity or the disturbance.\n"
      "- A C++20 compiler with IEEE-754 arithmetic; the flags of the Makefile (no fused "
      "multiply-add, no fast-math) for the results fxsmc measured.\n\n"
      "{}"
      "## Build\n\n"
      "It needs a C++20 compiler and Eigen 3.4's headers (header-only; `EIGEN=` / "
      "`FXSMC_EIGEN_DIR`). No heap, exceptions, RTTI or I/O is used.\n\n"
      "```\nmake CXX=arm-none-eabi-g++ AR=arm-none-eabi-ar "
      "CPUFLAGS=\"-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard\"\n```\n"
      "or `add_subdirectory()` this folder and link `fxsmc_ctrl`.\n",
      cfg.source, d.what, to_string(s.controller.method), to_string(s.controller.derivatives),
      to_string(s.switching), lit(s.sample_time), to_string(scalar), state_size, measured);
}

}  // namespace

namespace {

/// The single-joint controller of cfg as the one builder makes it (study/system.hpp).
template <class P>
SampledControllerConfig built_config(const P& plant, const RunConfig& cfg,
                                     ManipulatorCoefficients* coefficients) {
  std::optional<SampledControllerConfig> scfg;
  with_system(plant, cfg, [&](auto& sys, const auto& /*x0*/) {
    if constexpr (IsSampledSystem<std::decay_t<decltype(sys)>>::value) {
      scfg = sys.controller().config();
      if constexpr (std::is_same_v<P, Manipulator>) {
        if (coefficients != nullptr) *coefficients = sys.controller().model().coefficients();
      }
    }
  });
  if (!scfg) throw std::logic_error("fxsmc export: no sampled controller was built");
  return *scfg;
}

/// Index of the joint `--joint` names (a name of plant.joints / the arm's joints, or 1..N).
int pick_joint(const RunConfig& cfg, const std::string& joint,
               const std::vector<std::string>& names) {
  const auto n = static_cast<int>(names.size());
  const std::string list = fmt::format("{}", fmt::join(names, ", "));
  if (joint.empty()) {
    if (n == 1) return 0;
    throw ConfigError({{"--joint", "(not given)",
                        fmt::format("is required for a {}-joint configuration: the exported "
                                    "controller is one joint's (one drive's microcontroller); "
                                    "name one of {} or give its number 1..{}",
                                    n, list, n),
                        cfg.source}});
  }
  for (int i = 0; i < n; ++i) {
    if (names[static_cast<std::size_t>(i)] == joint) return i;
  }
  int k = 0;
  const char* end = joint.data() + joint.size();
  const auto [ptr, ec] = std::from_chars(joint.data(), end, k);
  if (ec == std::errc{} && ptr == end && k >= 1 && k <= n) return k - 1;
  throw ConfigError({{"--joint", quoted(joint),
                      fmt::format("is not a joint of this configuration: name one of {} or give "
                                  "its number 1..{}",
                                  list, n),
                      cfg.source}});
}

/// f() with a translation failure (std::invalid_argument "plant.<key>: <why>", or a bare
/// reason) as a ConfigError naming the key: an expression muParser accepted that the translator
/// does not (none of muParser's default functions, tests/test_export_expr.cpp).
template <class F>
std::string translated(const RunConfig& cfg, const std::string& table, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    std::string key = table;
    if (what.rfind(table + ".", 0) == 0) {
      const std::size_t colon = what.find(':');
      key = what.substr(0, colon);
      what = colon == std::string::npos ? what : what.substr(colon + 1);
      if (!what.empty() && what.front() == ' ') what.erase(0, 1);
    }
    throw ConfigError(
        {{key, "(expression)",
          "cannot be exported: fxsmc export does not translate it to C++ (" + what + ")",
          cfg.source}});
  }
}

Deployment single_joint(const RunConfig& cfg) {
  Deployment d;
  switch (cfg.plant_kind) {
    case PlantKind::kManipulator: {
      const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
      ManipulatorCoefficients k;
      d.scfg = built_config(plant, cfg, &k);
      d.model_code = manipulator_model_code(k, "", "", {});
      d.what = "the built-in manipulator (eq. 31-36)";
      break;
    }
    case PlantKind::kExpression: {
      const ExpressionPlantSpec& e = cfg.expression_plant;
      d.scfg = built_config(make_expression_plant(e, expression_probe(cfg)), cfg, nullptr);
      d.model_code =
          translated(cfg, "plant", [&] { return expression_model_cpp(e, "ExprModel"); }) +
          "using Model = ExprModel<Scalar>;\n"
          "inline Model model(double /*c1*/) { return Model{}; }\n";
      d.what =
          "the configuration's expressions (plant.f, plant.g, plant.delta1, "
          "plant.delta2), translated";
      break;
    }
    default:
      throw std::logic_error("fxsmc export: not a single-joint plant");
  }
  d.model_c1 = "g.c[0]";
  if (cfg.reference_kind == ReferenceKind::kExpression) {
    d.reference_code =
        translated(
            cfg, "reference",
            [&] { return expression_reference_cpp(cfg.expression_reference, "Reference"); }) +
        "inline Reference reference() { return Reference{}; }\n";
  } else {
    d.reference_code = sinusoid_reference_code(cfg.reference);
  }
  return d;
}

Deployment arm_joint(const RunConfig& cfg, const std::string& joint) {
  std::vector<std::string> names;
  if (cfg.plant_kind == PlantKind::kUrdf) {
    if (cfg.urdf.nominal != UrdfNominal::kFixed) {
      refuse(cfg, "plant.nominal", quoted(to_string(cfg.urdf.nominal)),
             "cannot be exported: its input map evaluates the robot's mass matrix and bias "
             "forces with DART at every sample, and DART does not run on a microcontroller; "
             "export the per-joint model plant.nominal = \"fixed\"");
    }
    names = cfg.urdf.names;
  } else {
    names = {"joint1", "joint2"};
  }
  const int i = pick_joint(cfg, joint, names);
  const std::unique_ptr<ArmController> arm = make_arm_controller(cfg);
  const JointDeployment j = arm->deployment(i);
  Deployment d;
  d.scfg = j.config;
  d.model_code = translated(cfg, "plant", [&] {
    return manipulator_model_code(j.model, j.delta1, j.delta2, cfg.expression_plant.constants);
  });
  // the model's c1 is the one the arm's model was built with (study/run_urdf.cpp: [gains].c1;
  // the two-link arm: the joint's), whatever gains set_gains brings
  d.model_c1 = lit(j.model.c1);
  d.reference_code = sinusoid_reference_code(j.reference);
  d.what = fmt::format("joint {} ({} of {}) of {}, its per-joint fixed model",
                       names[static_cast<std::size_t>(i)], i + 1, names.size(),
                       cfg.plant_kind == PlantKind::kUrdf ? cfg.urdf.file : "the two-link arm");
  return d;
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
  const bool multi = is_multi_joint(cfg);
  if (!multi && !opt.joint.empty() && opt.joint != "1") {
    throw ConfigError({{"--joint", quoted(opt.joint),
                        "applies to a multi-joint configuration (plant.model = \"two-link\" or "
                        "\"urdf\"); this one has one joint",
                        cfg.source}});
  }
  ExportResult res;
  const bool noisy = cfg.extras.measurement.noise != NoiseKind::kNone;
  if (cfg.controller.derivatives == DerivativeSource::kBackwardDifference && noisy) {
    res.warnings.emplace_back(
        "simulation.derivatives = \"backward-difference\" with sensor noise: the differences "
        "amplify the noise by 1/Ts (x1') and 1/Ts^2 (x1''), and u chatters with it "
        "(docs/tuning.md); \"known-input\" or \"levant\" is the deployable choice");
  }
  const Deployment d = multi ? arm_joint(cfg, opt.joint) : single_joint(cfg);
  // The C state holds the controller, its gains (double), u held, status and a flag; rounded up
  // to 16 bytes with room for a target whose alignment differs. The manipulator-form model and
  // the sinusoid are the largest a controller holds (translated expressions hold no data).
  const std::size_t state_size = sizeof(SampledController<ManipulatorModel, SinusoidReference>);
  const std::size_t size = (state_size + sizeof(Gains) + 64 + 15) / 16 * 16;
  const double u_max = cfg.extras.actuator.u_max;
  const std::string src = cfg.source.empty() ? "a configuration" : cfg.source;
  res.files.push_back(
      {"fxsmc_ctrl_config.h", c_header_config(d.scfg, opt.scalar, size, u_max, src)});
  res.files.push_back({"fxsmc_ctrl_config.hpp", cpp_config(d, opt.scalar, u_max, src)});
  res.files.push_back({"CMakeLists.txt", cmake_lists()});
  res.files.push_back({"Makefile", makefile()});
  // Single precision: the float controller in the closed loop of the host simulation, against
  // the double one (study/float_check.hpp), reported on stdout and in the README.
  std::optional<FloatCheck> fc;
  std::string no_check;
  if (opt.scalar == ExportScalar::kFloat) {
    if (multi) {
      no_check = "a joint of a multi-joint arm; fxsmc's tests measure it by replay";
    } else {
      fc = check_float_controller(cfg);
      res.float_check = fc;
    }
  }
  res.files.push_back(
      {"README.md", readme(cfg, d, opt.scalar, size, measured_section(fc, opt.scalar, no_check))});
  for (const EmbeddedFile& e : embedded_controller_sources()) {
    std::string path(e.path);
    // the ABI's own files sit at the top of the folder, the library's keep their include paths
    const std::string abi = "src/study/export_abi/";
    if (path.rfind(abi, 0) == 0) path = path.substr(abi.size());
    res.files.push_back({path, std::string(e.text)});
  }
  return res;
}

}  // namespace fxsmc
