// GCC 12 reports a false -Wrestrict inside std::string's operator+(const char*, string&&)
// (GCC bug 105329); it must be disabled before the standard headers are included.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "fxsmc/study/settle.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/study/run.hpp"
#include "fxsmc/study/sweep.hpp"
#include "spec_toml.hpp"

namespace fxsmc {
namespace {

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  return fmt::format("{}", v);
}

std::string text_of(const toml::node& n) {
  std::ostringstream os;
  n.visit([&os](const auto& v) { os << v; });
  return os.str();
}

}  // namespace

SettleSpec load_settle_spec(const std::string& path) {
  Validator v;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    v.fail("(file)", "\"" + path + "\"", "cannot be opened for reading");
    v.throw_if_any();
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  const toml::table root = detail::parse_spec_toml(ss.str(), path);
  // A run configuration or a sweep spec given to settle: say so instead of listing its keys.
  if (!root.contains("methods")) {
    std::string what;
    for (const auto& [k, n] : root) {
      if (is_run_config_name(k.str()))
        what = "a run configuration (use `fxsmc simulate CONFIG --out DIR`)";
    }
    if (root.contains("base"))
      what = "a sweep spec (use `fxsmc sweep SPEC --out DIR`, docs/sweeps.md)";
    if (!what.empty()) {
      v.fail("(file)", "(no methods)",
             fmt::format("is {}, not a settle spec: a settle spec lists its configurations "
                         "(methods = [\"ffsmc.toml\", ...]) and the initial errors (e1; "
                         "docs/fixed-time.md)",
                         what));
      v.set_where(path);
      v.throw_if_any();
    }
  }
  SettleSpec s;
  s.source = path;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  for (const auto& [k, n] : root) {
    const std::string key(k.str());
    if (key != "methods" && key != "set" && key != "e1" && key != "e2_ratio" && key != "observer") {
      v.fail(key, text_of(n), "is not a settle spec key (methods, set, e1, e2_ratio, observer)");
    }
  }
  const toml::array* m = root["methods"].as_array();
  if (m == nullptr || m->empty()) {
    v.fail("methods", root.contains("methods") ? text_of(*root.get("methods")) : "(missing)",
           "must be a non-empty array of configuration paths (relative to the spec)");
  } else {
    for (const toml::node& e : *m) {
      if (!e.is_string()) {
        v.fail("methods", text_of(e), "must be a configuration path (string)");
        continue;
      }
      const std::string p = (dir / e.as_string()->get()).lexically_normal().string();
      if (!std::filesystem::exists(p))
        v.fail("methods", text_of(e), "names a file that does not exist");
      s.methods.push_back(p);
    }
  }
  if (const toml::array* a = root["set"].as_array()) {
    for (const toml::node& e : *a) {
      if (e.is_string())
        s.sets.push_back(e.as_string()->get());
      else
        v.fail("set", text_of(e), "must be a \"key=value\" string");
    }
  } else if (root.contains("set")) {
    v.fail("set", text_of(*root.get("set")), "must be an array of \"key=value\" strings");
  }
  if (const toml::table* e1 = root["e1"].as_table()) {
    const auto f = (*e1)["from"].value<double>(), t = (*e1)["to"].value<double>();
    const auto n = (*e1)["num"].value<int64_t>();
    if (!f || !(*f > 0.0) || !std::isfinite(*f))
      v.fail("e1.from", f ? num(*f) : "(missing)", "must be a positive number");
    if (!t || !(*t > (f ? *f : 0.0)) || !std::isfinite(*t)) {
      v.fail("e1.to", t ? num(*t) : "(missing)", "must be a finite number greater than e1.from");
    }
    if (!n || *n < 2 || *n > 10000)
      v.fail("e1.num", n ? fmt::format("{}", *n) : "(missing)",
             "must be an integer from 2 to 10000");
    if (f) s.e1_from = *f;
    if (t) s.e1_to = *t;
    if (n) s.num = static_cast<int>(*n);
  } else if (root.contains("e1")) {
    v.fail("e1", text_of(*root.get("e1")), "must be a table { from, to, num } (log spaced)");
  }
  if (const toml::node* r = root.get("e2_ratio")) {
    const auto d = r->value<double>();
    if (!d || !std::isfinite(*d))
      v.fail("e2_ratio", text_of(*r), "must be a finite number");
    else
      s.e2_ratio = *d;
  }
  if (const toml::node* o = root.get("observer")) {
    const auto str = o->value<std::string>();
    if (!str || (*str != "origin" && *str != "exact"))
      v.fail("observer", text_of(*o), "must be \"origin\" or \"exact\"");
    else
      s.observer_exact = *str == "exact";
  }
  v.set_where(path);
  v.throw_if_any();
  for (const std::string& p : s.methods) (void)load_config(p, s.sets);  // each base must be valid
  return s;
}

namespace {

/// "[a, b]" (TOML array) for several joints, "a" for one.
std::string value_of(const std::vector<double>& v) {
  if (v.size() == 1) return num(v[0]);
  std::string s = "[";
  for (std::size_t j = 0; j < v.size(); ++j) s += (j ? ", " : "") + num(v[j]);
  return s + "]";
}

}  // namespace

std::vector<SettleRow> run_settle(const SettleSpec& spec, int threads, const StopSource* stop,
                                  EngineKind engine) {
  const long npts = spec.num;
  std::vector<RunConfig> bases;
  for (const std::string& p : spec.methods) bases.push_back(load_config(p, spec.sets));
  // Rows method-major, E ascending, then joint (a multi-joint run gives one row per joint).
  std::vector<std::size_t> first_row;
  std::size_t nrows = 0;
  for (const RunConfig& b : bases) {
    first_row.push_back(nrows);
    nrows += static_cast<std::size_t>(npts) * static_cast<std::size_t>(joint_count(b));
  }
  std::vector<SettleRow> rows(nrows);
  std::vector<std::optional<RunConfig>> cfgs(bases.size() * static_cast<std::size_t>(npts));
  parallel_for(static_cast<long>(bases.size()) * npts, threads, [&](long idx) {
    const auto mi = static_cast<std::size_t>(idx / npts);
    const long k = idx % npts;
    const RunConfig& base = bases[mi];
    const bool multi = is_multi_joint(base);
    const auto nj = static_cast<std::size_t>(joint_count(base));
    const double f = static_cast<double>(k) / static_cast<double>(npts - 1);
    const double E = k == npts - 1 ? spec.e1_to
                                   : std::exp(std::log(spec.e1_from) +
                                              f * (std::log(spec.e1_to) - std::log(spec.e1_from)));
    // Every joint starts at e1(0) = E, e2(0) = e2_ratio E from its own reference (eq. 10).
    std::vector<double> x1(nj), x2(nj);
    SettleRow* row = &rows[first_row[mi] + static_cast<std::size_t>(k) * nj];
    for (std::size_t j = 0; j < nj; ++j) {
      const bool two = base.plant_kind == PlantKind::kTwoLink;
      const RefSample r = two     ? base.two_link.reference[j](base.sim.t0)
                          : multi ? joint_config(base, static_cast<int>(j)).reference(base.sim.t0)
                                  : base.reference(base.sim.t0);
      SettleRow& rj = row[j];
      rj.config = spec.methods[mi];
      rj.method = std::string(to_string(base.controller.method));
      rj.joint = multi ? static_cast<int>(j) + 1 : 0;
      rj.e1_0 = E;
      rj.e2_0 = spec.e2_ratio * E;
      rj.x1_0 = r.x1d + rj.e1_0;  // eq. (10): e1 = x1 - x1d
      rj.x2_0 = r.x2d + rj.e2_0;
      rj.x0_norm = std::hypot(rj.x1_0, rj.x2_0);
      rj.bounds = compute_bounds(base.controller.method,
                                 two ? base.two_link.gains[j] : base.controller.gains);
      rj.tol = base.metrics.convergence_tol;
      x1[j] = rj.x1_0;
      x2[j] = rj.x2_0;
    }
    std::vector<std::string> o = spec.sets;
    o.push_back("initial.x1=" + value_of(x1));
    o.push_back("initial.x2=" + value_of(x2));
    if (spec.observer_exact) {
      o.push_back("initial.xhat1=" + value_of(x1));
      o.push_back("initial.xhat2=" + value_of(x2));
      // plant.model = "urdf" has no initial.xhat11 key: its x-hat11(0) is x-hat2(0).
      if (base.plant_kind != PlantKind::kUrdf) o.push_back("initial.xhat11=" + value_of(x2));
    }
    try {
      cfgs[static_cast<std::size_t>(idx)] = load_config(spec.methods[mi], o);
    } catch (const ConfigError& e) {
      for (std::size_t j = 0; j < nj; ++j) row[j].status = "invalid: " + std::string(e.what());
    }
  });
  // The runs, in chunks batched by `engine` (study/batch.hpp); a lane never depends on its
  // neighbours, so the rows do not depend on the chunking or the threads.
  constexpr long kChunk = 16;
  const long total = static_cast<long>(bases.size()) * npts;
  parallel_for((total + kChunk - 1) / kChunk, threads, [&](long c) {
    std::vector<const RunConfig*> chunk;
    std::vector<long> at;
    for (long idx = c * kChunk; idx < std::min(total, (c + 1) * kChunk); ++idx) {
      if (!cfgs[static_cast<std::size_t>(idx)]) continue;
      chunk.push_back(&*cfgs[static_cast<std::size_t>(idx)]);
      at.push_back(idx);
    }
    const std::vector<RunSummary> sums = run_summaries(chunk, false, engine, stop);
    for (std::size_t q = 0; q < at.size(); ++q) {
      const long idx = at[q];
      const auto mi = static_cast<std::size_t>(idx / npts);
      const long k = idx % npts;
      const auto nj = static_cast<std::size_t>(joint_count(bases[mi]));
      SettleRow* row = &rows[first_row[mi] + static_cast<std::size_t>(k) * nj];
      const RunSummary& s = sums[q];
      for (std::size_t j = 0; j < nj; ++j) {
        SettleRow& rj = row[j];
        const Metrics& m = s.joints.at(j);
        rj.status = s.status.describe();
        rj.t_final = m.t_final;
        if (!s.status.ok()) continue;  // times of a diverged run mean nothing: left empty
        for (std::size_t i = 0; i < rj.T.size(); ++i) rj.T[i] = kSettleMetrics[i]->get(m);
        double mx = 0.0;
        bool all = true;
        for (const auto& t : rj.T) {
          if (!t)
            all = false;
          else
            mx = std::max(mx, *t);
        }
        if (all) rj.T_all = mx;
      }
    }
  });
  return rows;
}

std::string settle_csv(const std::vector<SettleRow>& rows) {
  const bool joints =
      std::any_of(rows.begin(), rows.end(), [](const SettleRow& r) { return r.joint > 0; });
  std::string s = joints ? "method,joint,config,e1_0,e2_0,x1_0,x2_0,x0_norm,status,t_end,tol"
                         : "method,config,e1_0,e2_0,x1_0,x2_0,x0_norm,status,t_end,tol";
  for (const std::string_view n : kSettleSignals) s += fmt::format(",T_{}", n);
  s += ",T_all,bound_T_paper,bound_T_exact,bound_T1_paper,bound_T1_exact\n";
  const auto opt = [](const std::optional<double>& x) { return x ? num(*x) : std::string(); };
  for (const SettleRow& r : rows) {
    s += r.method;
    if (joints) s += r.joint > 0 ? fmt::format(",{}", r.joint) : std::string(",");
    s += fmt::format(",{},{},{},{},{},{},{},{},{}", csv_cell(r.config), num(r.e1_0), num(r.e2_0),
                     num(r.x1_0), num(r.x2_0), num(r.x0_norm), csv_cell(r.status), num(r.t_final),
                     num(r.tol));
    for (const auto& t : r.T) s += "," + opt(t);
    s += "," + opt(r.T_all);
    if (r.bounds.applicable) {
      s += fmt::format(",{},{},{},{}\n", num(r.bounds.T), num(r.bounds.T_exact), num(r.bounds.T1),
                       num(r.bounds.T1_exact));
    } else {
      s += ",,,,\n";
    }
  }
  return s;
}

}  // namespace fxsmc
