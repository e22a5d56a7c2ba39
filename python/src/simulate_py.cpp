// fxsmc.simulate, fxsmc.Result (NumPy views of the C++ log), fxsmc.Plant (Python callables as
// the plant), fxsmc.reproduce (the three runs of Section 5 and the Table 2 dict).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <exception>
#include <iterator>
#include <limits>
#include <memory>
#include <tuple>
#include <type_traits>
#include <vector>

#include "bindings.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/plant/concepts.hpp"
#include "fxsmc/study/json.hpp"
#include "fxsmc/study/reproduce.hpp"

namespace fxsmc::py_bind {
namespace {

// ---- The log as NumPy views -------------------------------------------------------------
// Signals is a standard-layout struct of doubles only, so log[k].field sits at
// data + k sizeof(Signals) + offsetof(field): every column is a strided view into the log.
static_assert(std::is_standard_layout_v<Signals>);
constexpr std::size_t kNSignals = sizeof(Signals) / sizeof(double);
static_assert(sizeof(Signals) == kNSignals * sizeof(double), "Signals must hold doubles only");

struct Column {
  const char* name;
  std::size_t offset;
  const char* doc;
};
/// kSignalColumns (sim/signals.hpp) in the struct's memory order (the 2-D `table` view has these
/// columns), with each field's byte offset.
const std::vector<Column>& columns() {
  static const std::vector<Column> cols = [] {
    std::vector<Column> c;
    const Signals probe{};
    const auto* base = reinterpret_cast<const char*>(&probe);
    for (const SignalColumn& k : kSignalColumns) {
      const auto off =
          static_cast<std::size_t>(reinterpret_cast<const char*>(&(probe.*k.member)) - base);
      c.push_back({k.name, off, k.doc});
    }
    std::sort(c.begin(), c.end(),
              [](const Column& x, const Column& y) { return x.offset < y.offset; });
    return c;
  }();
  return cols;
}

py::array view(const py::object& self, std::size_t offset, bool two_d) {
  const Result& r = self.cast<const Result&>();
  const auto& log = r.out.sim.log;
  const auto n = static_cast<py::ssize_t>(log.size());
  const char* base = reinterpret_cast<const char*>(log.data()) + offset;
  const auto* ptr = reinterpret_cast<const double*>(base);
  constexpr auto row = static_cast<py::ssize_t>(sizeof(Signals));
  // `self` is the base object: the array keeps the Result (and its log) alive; no copy.
  py::array a = two_d ? py::array(py::dtype::of<double>(), {n, static_cast<py::ssize_t>(kNSignals)},
                                  {row, static_cast<py::ssize_t>(sizeof(double))}, ptr, self)
                      : py::array(py::dtype::of<double>(), {n}, {row}, ptr, self);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// ---- A plant from Python callables --------------------------------------------------------
/// The callables and the first exception any of them raised. The ClosedLoop API is noexcept, so
/// an exception is stored here, the call returns NaN (which stops the run at the next check) and
/// simulate() re-raises it.
struct Callables {
  py::object f, g, d, delta1, delta2;
  double eta{1.0};
  std::exception_ptr error;

  template <class... A>
  double call(const char* name, const py::object& fn, A... args) noexcept {
    if (error) return std::numeric_limits<double>::quiet_NaN();
    try {
      const py::object r = fn(args...);
      const double v = PyFloat_AsDouble(r.ptr());  // float, int, NumPy scalar, __float__
      if (v == -1.0 && PyErr_Occurred() != nullptr) {
        PyErr_Clear();
        throw py::type_error(fmt::format("Plant.{} returned {}, which is not a real number", name,
                                         std::string(py::repr(r))));
      }
      return v;
    } catch (...) {
      error = std::current_exception();
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
};

/// NominalModel from callables: f, g, delta1, delta2, eta only (no d: the controller's view).
class PyModel {
 public:
  explicit PyModel(std::shared_ptr<Callables> c) : c_(std::move(c)) {}
  [[nodiscard]] double f(double t, double x1, double x2) const noexcept {
    return c_->call("f", c_->f, t, x1, x2);
  }
  [[nodiscard]] double g(double t, double x1) const noexcept { return c_->call("g", c_->g, t, x1); }
  [[nodiscard]] double delta1(double t, double x1, double xh2) const noexcept {
    return c_->call("delta1", c_->delta1, t, x1, xh2);
  }
  [[nodiscard]] double delta2(double t, double x1, double xh2) const noexcept {
    return c_->call("delta2", c_->delta2, t, x1, xh2);
  }
  [[nodiscard]] double eta() const noexcept { return c_->eta; }

 private:
  std::shared_ptr<Callables> c_;
};

/// Plant: the model plus the true d (simulator only), x2' = f + g u + d (eq. 8).
class PyPlant {
 public:
  using Model = PyModel;
  explicit PyPlant(std::shared_ptr<Callables> c) : c_(c), model_(std::move(c)) {}
  [[nodiscard]] const Model& model() const noexcept { return model_; }
  [[nodiscard]] double accel(double t, double x1, double x2, double u) const noexcept {
    return model_.f(t, x1, x2) + model_.g(t, x1) * u + d_effective(t, x1, x2);
  }
  [[nodiscard]] double d_effective(double t, double x1, double x2) const noexcept {
    return c_->call("d", c_->d, t, x1, x2);
  }
  [[nodiscard]] const std::shared_ptr<Callables>& callables() const noexcept { return c_; }

 private:
  std::shared_ptr<Callables> c_;
  Model model_;
};

static_assert(NominalModel<PyModel>);
static_assert(Plant<PyPlant>);
template <class M>
concept ExposesD = requires(const M& m) {
  m.d(0.0, 0.0, 0.0);
};
static_assert(!ExposesD<PyModel>, "the model (the controller's view) must not expose d");

/// fxsmc::run's composition (study/run.hpp) with the Python plant: every mode, [measurement],
/// [actuator] and reference the configuration asks for. An exception raised by a callable wins
/// over what its NaN did to the run.
RunOutput run_python_plant(const PyPlant& plant, const RunConfig& cfg) {
  if (is_multi_joint(cfg)) {
    throw ConfigError({Violation{"plant.model", "\"two-link\"",
                                 "fxsmc.Plant is one joint (x1, x2); a multi-joint configuration "
                                 "cannot take it (leave plant= out to run the two-link arm)",
                                 cfg.source}});
  }
  try {
    RunOutput out = run_with_plant(plant, cfg);
    if (plant.callables()->error) std::rethrow_exception(plant.callables()->error);
    return out;
  } catch (const ConfigError&) {
    if (plant.callables()->error) std::rethrow_exception(plant.callables()->error);
    throw;
  }
}

py::dict metrics_dict(const Result& r) {
  nlohmann::json j = run_json(r.config.run_config(), r.out);
  if (r.plant == "python") j["run"]["plant"] = "python callables";
  if (r.engine != "scalar") j["engine"] = r.engine;  // engine="simd": the engine used
  return to_py(j).cast<py::dict>();
}

constexpr const char* kSimulateDoc =
    R"doc(simulate(config, overrides=(), plant=None, engine='scalar') -> Result

Run one closed-loop simulation (the CLI's `fxsmc simulate`, without writing files).

config     a path (str / os.PathLike) to a TOML file such as 'configs/paper/ffsmc.toml', or a
           fxsmc.Config
overrides  list of 'key=value' strings (TOML value syntax), as the CLI's --set
plant      None: the plant chosen by the configuration (the built-in manipulator of eq. 31-36,
           run in C++ with the GIL released). Or a fxsmc.Plant of Python callables (slow: 30
           Python calls per step, see docs/python.md); the configuration then supplies gains, reference,
           initial state and simulation settings, and its [plant] section is not used.
engine     'scalar' (default, the reference) or 'simd': the single-run SIMD engine (the laws'
           powers in SIMD lanes; one joint of a built-in plant, continuous mode; agrees with
           'scalar' to 1e-10 relative on the integrals, docs/performance.md). result.metrics
           ['engine'] says which engine ran ('simd (avx2)', or 'scalar (...)' without SIMD).

Returns a Result: NumPy views of the log (result.t, result.x1, ... shape (n,), n = t_final/step
+ 1 samples; result.table shape (n, len(result.names))), result.metrics (dict, the keys and values of
metrics.json) and result.status. SI units throughout (s, rad, rad/s, N m).

A run that stops early is not an exception: a diverging run, or one whose g broke eq. (8),
returns the samples computed so far, with result.status == 'diverged' or 'g-failure' and
result.metrics['partial'] == True (the CLI exits with 3 there);
fxsmc.simulate also issues a fxsmc.DivergenceWarning. Raises fxsmc.ConfigError on a bad
configuration, with the CLI's messages.)doc";

}  // namespace

void bind_simulate(py::module_& m) {
  py::class_<Callables, std::shared_ptr<Callables>>(m, "Plant", R"doc(
Plant(f, g, d, delta1, delta2, eta) - a plant of the class (8) given by Python callables:

    x1' = x2,   x2' = f(t, x1, x2) + g(t, x1) u + d(t, x1, x2)

f(t, x1, x2) -> float        nominal drift (rad/s^2); the controller calls it as f(t, x1, x̂2)
g(t, x1) -> float            input gain (rad/s^2 per N m), must not vanish
d(t, x1, x2) -> float        the true disturbance (rad/s^2): the simulator's truth only, never
                             handed to the controller or observers
delta1(t, x1, xhat2) -> float, delta2(t, x1, xhat2) -> float   the bounds of Assumption 2
eta: float                   the bound |x2| <= eta of Assumption 1 (rad/s)

All arguments are floats (t in s, x1 in rad, x2 in rad/s). This is slow: each step makes 30 Python
calls (4 RK4 stages x 7, the first shared with the logged sample, plus d for the log and g for the
eq. (8) check; docs/python.md gives the measured cost). An exception raised by a
callable stops the run and is re-raised by fxsmc.simulate.)doc")
      .def(py::init([](py::object f, py::object g, py::object d, py::object delta1,
                       py::object delta2, const py::object& eta_arg) {
             for (const auto& [name, fn, args] :
                  {std::tuple{"f", &f, "(t, x1, x2)"}, std::tuple{"g", &g, "(t, x1)"},
                   std::tuple{"d", &d, "(t, x1, x2)"},
                   std::tuple{"delta1", &delta1, "(t, x1, xhat2)"},
                   std::tuple{"delta2", &delta2, "(t, x1, xhat2)"}}) {
               if (!PyCallable_Check(fn->ptr())) {
                 raise_argument_error("fxsmc.Plant", name, *fn,
                                      fmt::format("must be callable as {}{} -> float", name, args),
                                      true);
               }
             }
             const double eta = real_arg(eta_arg, "fxsmc.Plant", "eta");
             if (!(eta > 0.0) || !std::isfinite(eta)) {  // the rule of plant.eta (Assumption 1)
               raise_argument_error("fxsmc.Plant", "eta", eta_arg,
                                    "must be positive and finite (Assumption 1: |x2| <= eta)",
                                    false);
             }
             auto c = std::make_shared<Callables>();
             c->f = std::move(f);
             c->g = std::move(g);
             c->d = std::move(d);
             c->delta1 = std::move(delta1);
             c->delta2 = std::move(delta2);
             c->eta = eta;
             return c;
           }),
           py::arg("f"), py::arg("g"), py::arg("d"), py::arg("delta1"), py::arg("delta2"),
           py::arg("eta"))
      .def_readonly("f", &Callables::f)
      .def_readonly("g", &Callables::g)
      .def_readonly("d", &Callables::d)
      .def_readonly("delta1", &Callables::delta1)
      .def_readonly("delta2", &Callables::delta2)
      .def_readonly("eta", &Callables::eta);

  auto result_cls = py::class_<Result>(m, "Result", R"doc(
The outcome of one run. Every signal is a read-only NumPy view (float64, shape (n,)) into the
C++ log: no copy is made, the view keeps the Result alive, and all columns of one Result share
one buffer (the stride is one logged row, len(names) doubles). `table` is the whole log as an
(n, len(names)) view with columns in the order of `names`. np.array(result.x1) makes an owned
copy.)doc");
  for (const Column& c : columns()) {
    const std::size_t off = c.offset;
    result_cls.def_property_readonly(
        c.name, [off](const py::object& self) { return view(self, off, false); },
        fmt::format("{}; float64 view, shape (n,)", c.doc).c_str());
  }
  result_cls
      .def_property_readonly(
          "table", [](const py::object& self) { return view(self, 0, true); },
          "The whole log, float64 view of shape (n, len(names)), columns as `names`.")
      .def_property_readonly_static(
          "names",
          [](const py::object&) {
            py::tuple t(kNSignals);
            for (std::size_t i = 0; i < kNSignals; ++i) t[i] = columns()[i].name;
            return t;
          },
          "Column names of `table`, in order.")
      .def(
          "__getitem__",
          [](const py::object& self, const py::object& name) {
            if (!py::isinstance<py::str>(name)) {
              raise_argument_error("fxsmc.Result", "name", name,
                                   "must be a signal name (one of Result.names); row k of the log "
                                   "is result.table[k]",
                                   true);
            }
            const auto s = name.cast<std::string>();
            for (const Column& c : columns()) {
              if (s == c.name) return view(self, c.offset, false);
            }
            throw py::key_error(fmt::format("no signal '{}' (Result.names lists them)", s));
          },
          py::arg("name"), "result['x1'] is result.x1.")
      .def(
          "__len__", [](const Result& r) { return r.out.sim.log.size(); }, "Number of samples n.")
      .def_property_readonly(
          "metrics", &metrics_dict,
          "dict with the keys and values of the CLI's metrics.json (Table 2 indexes at top level, "
          "convergence, chattering, bounds, status, run).")
      .def_property_readonly(
          "status", [](const Result& r) { return std::string(r.out.sim.status.word()); },
          "'ok', 'diverged' or 'g-failure' (g broke eq. 8): how the run ended (metrics.json "
          "\"status\").")
      .def_property_readonly("ok", [](const Result& r) { return r.out.sim.status.ok(); })
      .def_property_readonly(
          "warnings",
          [](const Result& r) {
            const py::dict d = metrics_dict(r);  // the item must outlive the dict it is read from
            return py::object(d["warnings"]);
          },
          "list of dicts {t, signal, value, bound, message}: what the run's own bounds promised "
          "and it did not keep (metrics.json \"warnings\"; docs/discretisation.md, "
          "\"Warnings\"); empty for a plain 'ok'.")
      .def_property_readonly(
          "message",
          [](const Result& r) { return stop_message(r.config.run_config(), r.out.sim.status); },
          "'ok' or why the run stopped early (time and signal; for a g-failure the plant.g rule).")
      .def_property_readonly(
          "config", [](const Result& r) { return r.config; }, "The Config that was run.")
      .def_property_readonly(
          "method",
          [](const Result& r) {
            return std::string(to_string(r.config.run_config().controller.method));
          })
      .def_property_readonly("plant", [](const Result& r) { return r.plant; })
      .def_property_readonly(
          "step", [](const Result& r) { return r.out.sim.step; }, "s")
      .def("__repr__", [](const Result& r) {
        return fmt::format("<fxsmc.Result {} {} samples, {}>",
                           to_string(r.config.run_config().controller.method), r.out.sim.log.size(),
                           r.out.sim.status.describe());
      });

  m.def(
      "_simulate",
      [](const py::object& cfg_or_path, const std::vector<std::string>& overrides,
         const py::object& plant, const std::string& engine) {
        Result r{config_arg(cfg_or_path, overrides, "fxsmc.simulate"), {}, "manipulator"};
        if (engine != "scalar" && engine != "simd") {
          raise_argument_error("fxsmc.simulate", "engine", py::str(engine),
                               "must be 'scalar' or 'simd'", false);
        }
        const EngineKind ek = engine == "simd" ? EngineKind::kSimd : EngineKind::kScalar;
        const RunConfig& rc = r.config.run_config();
        if (plant.is_none() && is_multi_joint(rc)) {  // a Result is one joint's log
          throw ConfigError({Violation{
              "plant.model", fmt::format("\"{}\"", to_string(rc.plant_kind)),
              "is not supported by fxsmc.simulate (a Result holds one joint; run it with the CLI, "
              "fxsmc simulate, which writes one folder per joint)",
              rc.source}});
        }
        if (ek == EngineKind::kSimd) {
          std::string why = onerun_mismatch(rc);
          if (why.empty() && !plant.is_none()) {
            why = "the single-run SIMD engine covers the built-in plants, not a fxsmc.Plant";
          }
          if (!why.empty()) {
            raise_argument_error("fxsmc.simulate", "engine", py::str(engine),
                                 why + "; use engine='scalar'", false);
          }
        }
        r.engine = onerun_engine_note(ek);
        if (plant.is_none()) {
          py::gil_scoped_release nogil;
          r.out = run(r.config.run_config(), nullptr, ek);
        } else {
          if (!py::isinstance<Callables>(plant)) {
            raise_argument_error("fxsmc.simulate", "plant", plant, "must be a fxsmc.Plant or None",
                                 true);
          }
          auto c = plant.cast<std::shared_ptr<Callables>>();
          c->error = nullptr;
          r.plant = "python";
          r.out = run_python_plant(PyPlant(c), r.config.run_config());
        }
        return r;
      },
      py::arg("config"), py::arg("overrides") = std::vector<std::string>{},
      py::arg("plant") = py::none(), py::arg("engine") = "scalar", kSimulateDoc);

  m.def(
      "metric_table",
      [] {
        py::list out;
        for (const MetricDef& d : kMetricTable) {
          static constexpr std::array<const char*, 4> kKinds = {"time", "integral", "convergence",
                                                                "chattering"};
          py::dict e;
          e["name"] = std::string(d.name);
          e["kind"] = kKinds.at(static_cast<std::size_t>(d.kind));
          e["json"] = d.json.empty() ? py::object(py::none()) : py::str(std::string(d.json));
          e["equation"] = std::string(d.equation);
          e["unit"] = std::string(d.unit);
          e["paper_table2_row"] =
              d.table2_row < 0 ? py::object(py::none()) : py::int_(d.table2_row);
          out.append(e);
        }
        return out;
      },
      "The indexes of Section 5 (include/fxsmc/metrics/metric_table.hpp), in the sweep CSV's "
      "order: name (CSV column), kind, json (path in result.metrics, '/'-separated; None: CSV "
      "only), equation, unit, paper_table2_row (row of the paper's Table 2, or None).");

  m.def(
      "_reproduce",
      [](const std::string& dir, double t_final, const std::vector<double>& at,
         const std::vector<std::string>& sets) {
        // The composition of the CLI's `reproduce` (study/reproduce.hpp) -> table2.json.
        ReproduceSettings rs;
        rs.config_dir = dir;
        rs.t_final = t_final;
        rs.at = at;
        rs.sets = sets;
        const std::vector<std::string> o = reproduce_overrides(rs);
        std::vector<Result> res;
        std::array<RunConfig, 3> cfgs;
        for (std::size_t i = 0; i < kPaperMethods.size(); ++i) {
          res.push_back({Config::from_file(paper_config_path(rs, i), o), {}, "manipulator"});
          cfgs[i] = res[i].config.run_config();
        }
        ReproduceRuns runs;
        {
          py::gil_scoped_release nogil;
          runs = run_reproduce(cfgs);
        }
        const nlohmann::json table2 = table2_json(rs, cfgs, runs.runs);
        for (std::size_t i = 0; i < 3; ++i) res[i].out = std::move(runs.runs[i]);
        py::dict results;
        for (std::size_t i = 0; i < 3; ++i) results[kPaperMethods[i]] = py::cast(std::move(res[i]));
        return py::make_tuple(to_py(table2), results);
      },
      py::arg("config_dir"), py::arg("t_final"), py::arg("at"), py::arg("overrides"));
}

}  // namespace fxsmc::py_bind
