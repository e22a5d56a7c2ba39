// fxsmc.tune: `fxsmc tune SPEC --out DIR` from Python (study/tune.hpp), the front as NumPy arrays.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "bindings.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/tune.hpp"

namespace fxsmc::py_bind {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// pareto.csv as {column: float64 array} (its columns hold numbers only; an empty cell is NaN).
py::dict read_front(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> cols = split(line);
  std::vector<std::vector<double>> data(cols.size());
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      data[k].push_back(k < cells.size() && !cells[k].empty()
                            ? std::strtod(cells[k].c_str(), nullptr)
                            : std::numeric_limits<double>::quiet_NaN());
    }
  }
  py::dict d;
  for (std::size_t k = 0; k < cols.size(); ++k) {
    py::array_t<double> a(static_cast<py::ssize_t>(data[k].size()));
    std::copy(data[k].begin(), data[k].end(), a.mutable_data());
    d[py::str(cols[k])] = a;
  }
  return d;
}

}  // namespace

void bind_tune(py::module_& m) {
  m.def(
      "tune",
      [](const std::string& spec_path, const std::string& out, int threads, bool force, bool resume,
         const std::string& engine) {
        EngineKind e = EngineKind::kSimd;
        if (!parse_enum(std::string_view(engine), e)) {
          throw ConfigError({Violation{"engine", "'" + engine + "'",
                                       "must be \"simd\" or \"scalar\"", "fxsmc.tune"}});
        }
        if (threads < 1) {
          throw ConfigError({Violation{"threads", fmt::format("{}", threads), "must be at least 1",
                                       "fxsmc.tune"}});
        }
        const TuneSpec spec = load_tune_spec(spec_path);
        check_output_writable(out);
        TuneOptions o;
        o.out = out;
        o.threads = threads;
        o.force = force;
        o.resume = resume;
        o.engine = e;
        TuneSummary s;
        {
          py::gil_scoped_release nogil;
          SpecEvaluator eval(spec, e, threads);
          s = run_tune(spec, eval, o);
        }
        py::dict r;
        std::vector<std::string> params, objectives;
        for (const TuneParam& p : spec.params) params.push_back(p.key);
        for (const TuneObjective& ob : spec.objectives) objectives.push_back(ob.metric);
        r["front"] = read_front(s.written.front());
        r["parameters"] = params;
        r["objectives"] = objectives;
        r["constraints"] = spec.constraint_columns();
        r["paths"] = s.written;
        r["evaluations"] = s.evaluations;
        r["feasible"] = s.feasible;
        r["infeasible"] = s.infeasible + s.invalid + s.diverged;
        r["seconds"] = s.seconds;
        return r;
      },
      py::arg("spec_path"), py::kw_only(), py::arg("out"), py::arg("threads") = 1,
      py::arg("force") = false, py::arg("resume") = false, py::arg("engine") = "simd",
      "Runs `fxsmc tune SPEC --out OUT` (docs/tuning.md; no figure): writes pareto.csv, "
      "history.csv, tune.json and best/*.toml into `out` and returns a dict: 'front' "
      "({column: NumPy array} of pareto.csv: every parameter, objective and constraint), "
      "'parameters', 'objectives', 'constraints' (column names), 'paths' (the files written), "
      "'evaluations', 'feasible', 'infeasible', 'seconds'. A bad spec raises fxsmc.ConfigError.");
}

}  // namespace fxsmc::py_bind
