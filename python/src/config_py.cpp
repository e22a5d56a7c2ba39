// fxsmc.Config, fxsmc.load_config, fxsmc.ConfigError.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include "bindings.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/schema.hpp"

namespace fxsmc::py_bind {

Config::Config(std::string text, std::string name, std::vector<std::string> overrides)
    : text_(std::move(text)),
      name_(std::move(name)),
      overrides_(std::move(overrides)),
      cfg_(parse_config(text_, name_, overrides_)) {}

Config Config::from_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) (void)load_config(path, overrides);  // throws the CLI's "(file) ... cannot be opened"
  std::ostringstream ss;
  ss << in.rdbuf();
  // load_config(path, o) is parse_config(contents, path, o): same messages, same result.
  return Config(ss.str(), path, overrides);
}

void Config::set_override(const std::string& key_value) {
  std::vector<std::string> o = overrides_;
  o.push_back(key_value);
  cfg_ = parse_config(text_, name_, o);  // throws before anything changes
  overrides_ = std::move(o);
}

Config Config::with_overrides(const std::vector<std::string>& more) const {
  std::vector<std::string> o = overrides_;
  o.insert(o.end(), more.begin(), more.end());
  return Config(text_, name_, o);
}

namespace {

/// The effective values under the same keys as the TOML file (defaults included): the
/// configuration echo of metrics.json "run" (io/schema.hpp), nested by section.
py::dict to_dict(const RunConfig& c) {
  nlohmann::json j = config_echo(c);
  return to_py(j).cast<py::dict>();
}

/// Config.get(key): the value used under a TOML key, or one element ("gains.a[0]").
py::object get_key(const RunConfig& c, const std::string& key) {
  std::string name = key;
  std::optional<std::size_t> index;
  if (const auto open = key.find('['); open != std::string::npos && key.back() == ']') {
    name = key.substr(0, open);
    const std::string digits = key.substr(open + 1, key.size() - open - 2);
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      throw py::key_error(key);
    }
    index = std::stoul(digits);
  }
  const ConfigKey* k = find_key(name, c);
  if (k == nullptr) {  // a section: its keys as a dict
    const nlohmann::json echo = config_echo(c);
    std::string pointer = "/" + name;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    const nlohmann::json::json_pointer p(pointer);
    if (index || !echo.contains(p) || !echo[p].is_object()) throw py::key_error(key);
    return to_py(echo[p]);
  }
  const nlohmann::json v =
      k->type == KeyType::kConstants ? config_echo(c)["constants"] : to_json(k->get(c));
  if (!index) return to_py(v);
  if (!v.is_array() || *index >= v.size()) throw py::key_error(key);
  return to_py(v[*index]);
}

}  // namespace

namespace {

/// fxsmc.ConfigError and fxsmc.ConfigTypeError (set by bind_config; live as long as the module).
PyObject* g_config_error = nullptr;
PyObject* g_config_type_error = nullptr;

/// An instance (not raised) of `cls` for the violations of `e`: str() is e.what() (one line per
/// violation), .violations the list of lines.
py::object make_error(PyObject* cls, const ConfigError& e) {
  py::list lines;
  for (const Violation& v : e.violations()) lines.append(v.message());
  py::object exc = py::handle(cls)(e.what());
  exc.attr("violations") = lines;
  return exc;
}

std::string short_repr(const py::handle& value) {
  std::string r = py::repr(value);
  constexpr std::size_t kMax = 80;
  if (r.size() > kMax) r = r.substr(0, kMax - 3) + "...";
  return r;
}

}  // namespace

py::object argument_error(const std::string& where, const std::string& name,
                          const py::handle& value, const std::string& rule, bool type_error) {
  const ConfigError e({Violation{name, short_repr(value), rule, where}});
  return make_error(type_error ? g_config_type_error : g_config_error, e);
}

void raise_argument_error(const std::string& where, const std::string& name,
                          const py::handle& value, const std::string& rule, bool type_error) {
  const py::object exc = argument_error(where, name, value, rule, type_error);
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(exc.ptr())), exc.ptr());
  throw py::error_already_set();
}

double real_arg(const py::handle& value, const std::string& where, const std::string& name) {
  const py::object real = py::module_::import("numbers").attr("Real");
  if (PyBool_Check(value.ptr()) || PyObject_IsInstance(value.ptr(), real.ptr()) != 1) {
    raise_argument_error(where, name, value, "must be a real number", true);
  }
  return py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(value)));
}

Config config_arg(const py::handle& cfg_or_path, const std::vector<std::string>& overrides,
                  const std::string& where) {
  if (py::isinstance<Config>(cfg_or_path)) {
    const Config& c = cfg_or_path.cast<const Config&>();
    return overrides.empty() ? c : c.with_overrides(overrides);
  }
  const py::module_ os = py::module_::import("os");
  if (!py::isinstance(cfg_or_path, os.attr("PathLike")) && !py::isinstance<py::str>(cfg_or_path) &&
      !py::isinstance<py::bytes>(cfg_or_path)) {
    raise_argument_error(where, "config", cfg_or_path,
                         "must be a fxsmc.Config or the path (str or os.PathLike) of a TOML file",
                         true);
  }
  const std::string path = py::str(os.attr("fsdecode")(cfg_or_path));
  return Config::from_file(path, overrides);
}

void bind_config(py::module_& m) {
  // ConfigError(ValueError): str(e) is the C++ message (one violation per line, each
  // "file: key = value rule"); e.violations is the list of those lines.
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  config_error.doc() =
      "A configuration (or an argument of the Python API) breaks one or more rules. str(e) is the "
      "C++ ConfigError message (one line per violation, 'FILE: KEY = VALUE RULE', or "
      "'fxsmc.FUNCTION: ARGUMENT = VALUE RULE'); e.violations lists the lines. The CLI prints the "
      "same lines, each after 'fxsmc: error: '.";
  g_config_error = config_error.ptr();
  // ConfigTypeError(ConfigError, TypeError): an argument of the wrong type (numpy's AxisError is
  // a ValueError and an IndexError the same way), so `except fxsmc.ConfigError` catches every bad
  // input and `except TypeError` still works.
  const py::tuple bases = py::make_tuple(config_error, py::handle(PyExc_TypeError));
  g_config_type_error = PyErr_NewExceptionWithDoc(
      "fxsmc._fxsmc.ConfigTypeError",
      "An argument of the Python API has the wrong type: a fxsmc.ConfigError that is also a "
      "TypeError (same message format and .violations).",
      bases.ptr(), nullptr);
  if (g_config_type_error == nullptr) throw py::error_already_set();
  m.add_object("ConfigTypeError", py::handle(g_config_type_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      const py::object exc = make_error(g_config_error, e);  // an instance, not yet raised
      PyErr_SetObject(g_config_error, exc.ptr());
    }
  });

  m.def(
      "_argument_error",
      [](const std::string& where, const std::string& name, const py::object& value,
         const std::string& rule,
         bool type_error) { return argument_error(where, name, value, rule, type_error); },
      py::arg("where"), py::arg("name"), py::arg("value"), py::arg("rule"), py::arg("type_error"),
      "The exception (not raised) for one bad argument: ConfigError, or ConfigTypeError.");

  py::class_<Config>(m, "Config", R"doc(
A validated run configuration (the TOML schema of configs/paper/*.toml).

Config()                                   all defaults (the paper's FFSMC case)
Config.from_toml(text, name="<string>", overrides=[])
fxsmc.load_config(path, overrides=[])      from a file

Changes go through the same parser and validator as the CLI's --set: cfg.set("gains.a",
[7, 7, 30, 10]) is `--set gains.a=[7, 7, 30, 10]`, and a violation raises fxsmc.ConfigError with
the CLI's message, leaving the configuration unchanged. Units are SI (s, rad, rad/s).)doc")
      .def(py::init<>(), "All defaults (messages are labelled '<python>').")
      .def_static(
          "_from_toml",
          [](const std::string& text, const std::string& name,
             const std::vector<std::string>& overrides) { return Config(text, name, overrides); },
          py::arg("text"), py::arg("name") = "<string>",
          py::arg("overrides") = std::vector<std::string>{},
          "Parse TOML text; `name` labels the error messages.")
      .def("_set_toml", &Config::set_override, py::arg("key_value"),
           "Apply one override 'key=value' (value in TOML syntax), exactly like the CLI's --set. "
           "Raises ConfigError (configuration unchanged) on a violation.")
      .def("_with_overrides", &Config::with_overrides, py::arg("overrides"),
           "A copy with more 'key=value' overrides applied.")
      .def(
          "to_dict", [](const Config& c) { return to_dict(c.run_config()); },
          "The effective values (defaults included) as a nested dict under the TOML keys (the "
          "configuration echo of metrics.json \"run\").")
      .def(
          "_get",
          [](const Config& c, const std::string& key) { return get_key(c.run_config(), key); },
          py::arg("key"),
          "The value used under a TOML key (defaults included), e.g. 'gains.a' or 'gains.a[0]'; "
          "a section name gives a dict. KeyError for an unknown key.")
      .def(py::pickle(  // (text, name, overrides): re-validated on load, e.g. for multiprocessing
          [](const Config& c) { return py::make_tuple(c.text(), c.name(), c.overrides()); },
          [](const py::tuple& t) {
            if (t.size() != 3) throw std::runtime_error("fxsmc.Config: bad pickle state");
            return Config(t[0].cast<std::string>(), t[1].cast<std::string>(),
                          t[2].cast<std::vector<std::string>>());
          }))
      .def("copy", [](const Config& c) { return c; })
      .def("__copy__", [](const Config& c) { return c; })
      .def(
          "__deepcopy__", [](const Config& c, py::dict) { return c; }, py::arg("memo"))
      .def_property_readonly("source", &Config::name,
                             "The file (or name) the configuration came from.")
      .def_property_readonly("text", &Config::text, "The TOML text it was parsed from.")
      .def_property_readonly("overrides", &Config::overrides,
                             "The 'key=value' overrides applied, in order.")
      .def_property_readonly(
          "method",
          [](const Config& c) { return std::string(to_string(c.run_config().controller.method)); })
      .def_property_readonly("derivatives",
                             [](const Config& c) {
                               return std::string(to_string(c.run_config().controller.derivatives));
                             })
      .def_property_readonly(
          "t_final", [](const Config& c) { return c.run_config().sim.t_final; }, "s")
      .def_property_readonly(
          "step", [](const Config& c) { return c.run_config().sim.step; }, "s")
      .def("__repr__", [](const Config& c) {
        const RunConfig& r = c.run_config();
        return fmt::format(
            "<fxsmc.Config {} ({}, {} derivatives, h = {:g} s, t_f = {:g} s, {} override{})>",
            c.name(), to_string(r.controller.method), to_string(r.controller.derivatives),
            r.sim.step, r.sim.t_final, c.overrides().size(), c.overrides().size() == 1 ? "" : "s");
      });

  m.def("_load_config", &Config::from_file, py::arg("path"),
        py::arg("overrides") = std::vector<std::string>{},
        R"doc(Load a TOML configuration file and validate it.

path       str, e.g. 'configs/paper/ffsmc.toml'
overrides  list of 'key=value' strings (value in TOML syntax), applied in order, exactly as the
           CLI's --set (e.g. ['simulation.t_final=20', 'method="ofsmc"'])
Returns a Config. Raises fxsmc.ConfigError with the CLI's messages on any violation.)doc");
}

}  // namespace fxsmc::py_bind
