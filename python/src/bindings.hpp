// Shared pieces of the fxsmc Python bindings (one binding file per public module, Pinocchio's
// expose-*.cpp layout). Only this folder includes Python headers; the core library never does.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"

namespace fxsmc::py_bind {

namespace py = pybind11;

/// nlohmann::json -> Python (None, bool, int, float, str, list, dict), so Python sees exactly
/// what the CLI writes into metrics.json / table2.json.
[[nodiscard]] py::object to_py(const nlohmann::json& j);

/// A validated configuration that remembers where it came from: the TOML text, the name that
/// labels messages (the file path) and the overrides applied so far. Every change re-parses
/// text + overrides through fxsmc::parse_config, the same path as the CLI's `--set`, so the
/// validation messages are identical.
class Config {
 public:
  /// All defaults: the paper's FFSMC case (an empty TOML text is refused by the loader).
  Config() : Config("method = \"ffsmc\"\n", "<python>", {}) {}
  Config(std::string text, std::string name, std::vector<std::string> overrides);
  /// Reads `path` (a file that cannot be opened raises the same message as the CLI).
  static Config from_file(const std::string& path, const std::vector<std::string>& overrides);

  /// Applies "key=value" (value in TOML syntax); on error throws ConfigError, unchanged.
  void set_override(const std::string& key_value);
  /// A copy with more overrides.
  [[nodiscard]] Config with_overrides(const std::vector<std::string>& more) const;

  [[nodiscard]] const RunConfig& run_config() const noexcept { return cfg_; }
  [[nodiscard]] const std::string& text() const noexcept { return text_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::vector<std::string>& overrides() const noexcept { return overrides_; }

 private:
  std::string text_, name_;
  std::vector<std::string> overrides_;
  RunConfig cfg_;
};

/// One finished run: its configuration and the C++ output (the log the NumPy views point into).
struct Result {
  Config config;
  RunOutput out;
  std::string plant;             ///< "manipulator" (built in) or "python" (callables)
  std::string engine{"scalar"};  ///< the engine used (study/run.hpp onerun_engine_note)
};

/// The exception (not yet raised) for one bad argument of the Python API: a fxsmc.ConfigError
/// whose message is "WHERE: NAME = repr(VALUE) RULE", the format of every configuration message
/// (core/error.hpp Violation). `type_error`: a fxsmc.ConfigTypeError, which is also a TypeError.
[[nodiscard]] py::object argument_error(const std::string& where, const std::string& name,
                                        const py::handle& value, const std::string& rule,
                                        bool type_error);
/// Raises argument_error(...).
[[noreturn]] void raise_argument_error(const std::string& where, const std::string& name,
                                       const py::handle& value, const std::string& rule,
                                       bool type_error);
/// A real number argument (int, float, NumPy number; not bool, not str), else ConfigTypeError.
[[nodiscard]] double real_arg(const py::handle& value, const std::string& where,
                              const std::string& name);
/// A Config argument: a fxsmc.Config (with `overrides` applied) or a path (str, os.PathLike)
/// to load; anything else raises ConfigTypeError naming `where`'s argument `config`.
[[nodiscard]] Config config_arg(const py::handle& cfg_or_path,
                                const std::vector<std::string>& overrides,
                                const std::string& where);

void bind_config(py::module_& m);
void bind_simulate(py::module_& m);
void bind_bounds(py::module_& m);
void bind_controller(py::module_& m);
void bind_tune(py::module_& m);

}  // namespace fxsmc::py_bind
