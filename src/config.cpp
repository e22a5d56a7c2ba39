#include "fxsmc/io/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "fxsmc/core/error.hpp"

namespace fxsmc {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string node_text(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) {
    os << '"' << n.as_string()->get() << '"';
  } else if (n.is_table()) {
    os << "{table}";
  } else if (n.is_array()) {
    os << *n.as_array();
  } else {
    n.visit([&](const auto& v) { os << v; });
  }
  return os.str();
}

/// Reads known keys from the table, records type errors, and remembers every key it knows.
class Reader {
 public:
  Reader(const toml::table& root, Validator& v) : root_(root), v_(v) {}

  const toml::node* find(const std::string& key) {
    known_.insert(key);
    return root_.at_path(key).node();
  }

  void num(const std::string& key, double& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (auto d = n->value<double>(); d && (n->is_floating_point() || n->is_integer())) {
      out = *d;
      if (!std::isfinite(out)) v_.fail(key, node_text(*n), "must be a finite number");
    } else {
      v_.fail(key, node_text(*n), "must be a number");
    }
  }

  void integer(const std::string& key, int& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (!n->is_integer()) {
      v_.fail(key, node_text(*n), "must be an integer");
      return;
    }
    const auto x = n->as_integer()->get();
    if (x < -1000000000LL || x > 1000000000LL) {
      v_.fail(key, node_text(*n), "must be an integer of magnitude at most 1e9");
      return;
    }
    out = static_cast<int>(x);
  }

  void boolean(const std::string& key, bool& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (!n->is_boolean()) {
      v_.fail(key, node_text(*n), "must be true or false");
      return;
    }
    out = n->as_boolean()->get();
  }

  template <class T, std::size_t N>
  void arr(const std::string& key, std::array<T, N>& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    const toml::array* a = n->as_array();
    if (a == nullptr) {
      v_.fail(key, node_text(*n), fmt::format("must be an array of {} {}", N, kind<T>()));
      return;
    }
    if (a->size() != N) {
      v_.fail(key, node_text(*n), fmt::format("must have exactly {} elements (has {})", N, a->size()));
      return;
    }
    for (std::size_t i = 0; i < N; ++i) {
      const toml::node& e = (*a)[i];
      const std::string ek = fmt::format("{}[{}]", key, i);
      if constexpr (std::is_same_v<T, int>) {
        if (!e.is_integer()) { v_.fail(ek, node_text(e), "must be an integer"); continue; }
        const auto x = e.as_integer()->get();
        if (x < -1000000000LL || x > 1000000000LL) {
          v_.fail(ek, node_text(e), "must be an integer of magnitude at most 1e9");
          continue;
        }
        out[i] = static_cast<int>(x);
      } else {
        if (!(e.is_floating_point() || e.is_integer())) { v_.fail(ek, node_text(e), "must be a number"); continue; }
        out[i] = *e.value<double>();
        if (!std::isfinite(out[i])) v_.fail(ek, node_text(e), "must be a finite number");
      }
    }
  }

  bool str(const std::string& key, std::string& out, const std::vector<std::string>& allowed) {
    const toml::node* n = find(key);
    if (n == nullptr) return false;
    if (!n->is_string()) {
      v_.fail(key, node_text(*n), "must be a string");
      return false;
    }
    const std::string s = n->as_string()->get();
    if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + ("\"" + a + "\"");
      v_.fail(key, node_text(*n), "must be one of " + list);
      return false;
    }
    out = s;
    return true;
  }

  /// Unknown keys -> errors with a "did you mean" suggestion.
  void check_unknown() {
    walk(root_, "");
  }

 private:
  template <class T>
  static const char* kind() { return std::is_same_v<T, int> ? "integers" : "numbers"; }

  void walk(const toml::table& t, const std::string& prefix) {
    for (const auto& [k, n] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (known_.count(key) != 0) continue;
      const bool is_section = n.is_table() && std::any_of(known_.begin(), known_.end(), [&](const std::string& s) {
        return s.rfind(key + ".", 0) == 0;
      });
      if (is_section) {
        walk(*n.as_table(), key);
        continue;
      }
      std::set<std::string> candidates = known_;
      for (const auto& s : known_) {
        for (auto dot = s.find('.'); dot != std::string::npos; dot = s.find('.', dot + 1)) {
          candidates.insert(s.substr(0, dot));
        }
      }
      std::string best;
      std::size_t best_d = 1000;
      for (const auto& s : candidates) {
        const std::size_t d = edit_distance(key, s);
        if (d < best_d) { best_d = d; best = s; }
      }
      const std::string hint = best_d <= std::max<std::size_t>(3, key.size() / 2)
                                   ? fmt::format(" (did you mean \"{}\"?)", best) : "";
      v_.fail(key, node_text(n), (n.is_table() ? "is not a known section" : "is not a known key") + hint);
    }
  }

  const toml::table& root_;
  Validator& v_;
  std::set<std::string> known_;
};

void apply_override(toml::table& root, const std::string& kv, Validator& v) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) {
    v.fail("--set", "\"" + kv + "\"", "must have the form key=value");
    return;
  }
  std::string key = kv.substr(0, eq);
  std::string value = kv.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // a bare word is a string: --set method=ftsmc
  }
  toml::table* t = &root;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) {
      v.fail("--set " + key, value, "has an empty key component");
      return;
    }
    if (dot == std::string::npos) {
      t->insert_or_assign(part, *parsed.get("v"));
      return;
    }
    toml::node* child = t->get(part);
    if (child == nullptr) {
      t->insert(part, toml::table{});
      child = t->get(part);
    }
    if (!child->is_table()) {
      v.fail("--set " + key, value, "descends into \"" + part + "\", which is not a table");
      return;
    }
    t = child->as_table();
    start = dot + 1;
  }
}

void read_all(const toml::table& root, RunConfig& c, Validator& v) {
  Reader r(root, v);
  std::string s;
  if (r.str("method", s, {"ffsmc", "ftsmc", "ofsmc"})) (void)parse_method(s, c.controller.method);
  // [simulation]
  r.num("simulation.t0", c.sim.t0);
  r.num("simulation.t_final", c.sim.t_final);
  r.num("simulation.step", c.sim.step);
  r.num("simulation.max_abs", c.sim.max_abs);
  if (r.str("simulation.integrator", s, {"rk4", "euler"})) (void)parse_integrator(s, c.sim.integrator);
  if (r.str("simulation.derivatives", s, {"backward-difference", "observer", "oracle", "levant"})) {
    (void)parse_derivative_source(s, c.controller.derivatives);
  }
  // Simulation mode (issue 8): "continuous" (default, Simulink parity) or "sampled" at
  // simulation.sample_time (a whole multiple of simulation.step; default = step).
  if (r.str("simulation.controller_mode", s, {"continuous", "sampled"})) {
    c.sim.mode = s == "sampled" ? ControllerMode::kSampled : ControllerMode::kContinuous;
  }
  r.num("simulation.sample_time", c.sim.sample_time);
  // [gains]
  Gains& g = c.controller.gains;
  r.arr("gains.a", g.a);
  r.arr("gains.b", g.b);
  r.arr("gains.p", g.p);
  r.arr("gains.q", g.q);
  r.arr("gains.m", g.m);
  r.arr("gains.n", g.n);
  r.arr("gains.iota", g.iota);
  r.arr("gains.r", g.r);
  r.arr("gains.c", g.c);
  r.num("gains.beta1", g.beta1);
  r.num("gains.beta2", g.beta2);
  r.num("gains.singularity_eps", g.singularity_eps);
  // [plant]
  r.str("plant.model", s, {"manipulator"});
  r.num("plant.J", c.plant.J);
  r.num("plant.B", c.plant.B);
  r.num("plant.MGL", c.plant.MGL);
  r.num("plant.eta", c.plant.eta);
  r.num("plant.d_dot_bound", c.plant.d_dot_bound);
  r.num("plant.d_norm_gain", c.plant.d_norm_gain);
  r.num("plant.d_sin_amp", c.plant.d_sin_amp);
  r.num("plant.d_sin_freq", c.plant.d_sin_freq);
  if (r.str("plant.disturbance_entry", s, {"eq33", "eq31"})) {
    c.plant.entry = s == "eq33" ? DisturbanceEntry::kEq33 : DisturbanceEntry::kEq31;
  }
  // [reference]
  r.str("reference.model", s, {"paper"});
  r.num("reference.amplitude", c.reference.amplitude);
  r.num("reference.omega", c.reference.omega);
  r.num("reference.phase", c.reference.phase);
  // [initial]
  bool xhat11_given = false;
  r.num("initial.x1", c.initial.x1);
  r.num("initial.x2", c.initial.x2);
  r.num("initial.xhat1", c.initial.xhat1);
  r.num("initial.xhat2", c.initial.xhat2);
  r.num("initial.h", c.initial.h);
  if (r.find("initial.xhat11") != nullptr) xhat11_given = true;
  r.num("initial.xhat11", c.initial.xhat11);
  r.num("initial.u1", c.initial.u1);
  if (!xhat11_given) c.initial.xhat11 = c.initial.xhat2;
  // [metrics]
  r.num("metrics.convergence_tol", c.metrics.convergence_tol);
  r.num("metrics.hf_cutoff_hz", c.metrics.hf_cutoff_hz);
  r.num("metrics.steady_from", c.metrics.steady_from);
  // [output]
  r.integer("output.decimation", c.output.decimation);
  // [levant] (issue 8): Levant's robust exact differentiator, simulation.derivatives = "levant".
  r.integer("levant.order", c.extras.levant.order);
  r.num("levant.lipschitz", c.extras.levant.lipschitz);
  r.num("levant.lipschitz_q", c.extras.levant.lipschitz_q);
  if (r.str("levant.discretisation", s, {"homogeneous", "euler"})) {
    (void)parse_levant_discretisation(s, c.extras.levant.discretisation);
  }
  // [measurement] (issue 8): the x1 sensor; all off by default.
  if (r.str("measurement.noise", s, {"none", "gaussian", "uniform"})) {
    (void)parse_noise_kind(s, c.extras.measurement.noise);
  }
  r.num("measurement.noise_std", c.extras.measurement.noise_std);
  r.num("measurement.noise_bound", c.extras.measurement.noise_bound);
  {
    int seed = 1;
    if (r.find("measurement.seed") != nullptr) {
      r.integer("measurement.seed", seed);
      v.require_int(seed >= 0, "measurement.seed", seed, "must be non-negative");
      c.extras.measurement.seed = static_cast<std::uint64_t>(seed < 0 ? 0 : seed);
    }
    int cpr = 0;
    r.integer("measurement.counts_per_rev", cpr);
    c.extras.measurement.counts_per_rev = cpr;
  }
  r.integer("measurement.delay_samples", c.extras.measurement.delay_samples);
  // [actuator] (issue 8): saturation |u| <= u_max; 0 or absent = off.
  r.num("actuator.u_max", c.extras.actuator.u_max);
  // [output] MATLAB file: output.mat = true also writes timeseries.mat (libmatio, MAT v5, one
  // double column vector per CSV column; MATLAB load() and scipy.io.loadmat read it).
  r.boolean("output.mat", c.output.mat);
  r.check_unknown();
}

void validate_into(const RunConfig& c, Validator& v) {
  validate(c.controller.gains, v, "gains");
  const SimSettings& s = c.sim;
  v.require(s.step > 0.0, "simulation.step", s.step, "must be positive");
  v.require(s.t_final > s.t0, "simulation.t_final", s.t_final,
            fmt::format("must be greater than simulation.t0 = {}", s.t0));
  if (s.step > 0.0 && s.t_final > s.t0) {
    const double span = s.t_final - s.t0;
    v.require(s.step <= span, "simulation.step", s.step, fmt::format("must not exceed t_final - t0 = {}", span));
    const double n = std::round(span / s.step);
    v.require(std::abs(n * s.step - span) <= 1e-9 * span, "simulation.step", s.step,
              fmt::format("must divide t_final - t0 = {} into a whole number of steps", span));
    v.require(n <= 1e8, "simulation.step", s.step, "gives more than 1e8 steps (t_final/step too large)");
  }
  v.require(s.max_abs > 0.0, "simulation.max_abs", s.max_abs, "must be positive");
  const ManipulatorParams& p = c.plant;
  v.require(p.J > 0.0, "plant.J", p.J, "must be positive (g = 1/J must not vanish, eq. 8)");
  v.require(p.B >= 0.0, "plant.B", p.B, "must be non-negative");
  v.require(p.eta > 0.0, "plant.eta", p.eta, "must be positive (Assumption 1)");
  v.require(p.d_dot_bound >= 0.0, "plant.d_dot_bound", p.d_dot_bound, "must be non-negative (eq. 36)");
  v.require(p.d_sin_freq >= 0.0, "plant.d_sin_freq", p.d_sin_freq, "must be non-negative");
  v.require(c.reference.omega >= 0.0, "reference.omega", c.reference.omega, "must be non-negative");
  v.require(c.metrics.convergence_tol > 0.0, "metrics.convergence_tol", c.metrics.convergence_tol, "must be positive");
  v.require(c.metrics.hf_cutoff_hz > 0.0, "metrics.hf_cutoff_hz", c.metrics.hf_cutoff_hz, "must be positive");
  v.require(c.metrics.steady_from >= 0.0, "metrics.steady_from", c.metrics.steady_from, "must be non-negative");
  v.require_int(c.output.decimation >= 1, "output.decimation", c.output.decimation, "must be at least 1");
  // Issue 8: sampled mode, [levant], [measurement], [actuator].
  if (s.mode == ControllerMode::kSampled) {
    const double ts = s.sample_time == 0.0 ? s.step : s.sample_time;
    v.require(ts > 0.0, "simulation.sample_time", s.sample_time, "must be positive (s)");
    if (ts > 0.0 && s.step > 0.0) {
      const double m = std::round(ts / s.step);
      v.require(m >= 1.0 && std::abs(m * s.step - ts) <= 1e-9 * ts, "simulation.sample_time", s.sample_time,
                fmt::format("must be a whole multiple of simulation.step = {}", format_value(s.step)));
    }
    if (c.controller.derivatives == DerivativeSource::kOracle) {
      v.fail("simulation.derivatives", "\"oracle\"",
             "is not allowed with simulation.controller_mode = \"sampled\" (the deployable controller never reads x2 or d)");
    }
  } else {
    v.require(s.sample_time == 0.0, "simulation.sample_time", s.sample_time,
              "is only used with simulation.controller_mode = \"sampled\"");
  }
  if (c.controller.derivatives == DerivativeSource::kLevant) {
    validate(c.extras.levant, v, "levant");
    v.require_int(c.extras.levant.order >= 2, "levant.order", c.extras.levant.order,
                  "must be at least 2 for simulation.derivatives = \"levant\" (s2 needs x1'')");
  }
  validate(c.extras.measurement, v);
  validate(c.extras.actuator, v);
}

RunConfig parse_table(toml::table root, const std::string& name, const std::vector<std::string>& overrides) {
  Validator v;
  for (const auto& kv : overrides) apply_override(root, kv, v);
  RunConfig c;
  c.source = name;
  read_all(root, c, v);
  validate_into(c, v);
  v.set_where(name);
  v.throw_if_any();
  return c;
}

[[noreturn]] void throw_parse_error(const toml::parse_error& e, const std::string& name) {
  Validator v;
  const auto& b = e.source().begin;
  v.fail("(syntax)", fmt::format("line {}, column {}", b.line, b.column),
         fmt::format("is not valid TOML: {}", e.description()));
  v.set_where(name);
  v.throw_if_any();
  throw ConfigError({});
}

}  // namespace

RunConfig parse_config(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw_parse_error(e, name);
  }
  return parse_table(std::move(root), name, overrides);
}

RunConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Validator v;
    v.fail("(file)", "\"" + path + "\"", "cannot be opened for reading");
    v.throw_if_any();
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), path, overrides);
}

void validate(const RunConfig& cfg) {
  Validator v;
  validate_into(cfg, v);
  v.set_where(cfg.source);
  v.throw_if_any();
}

State initial_state(const RunConfig& cfg) {
  State x = State::Zero();
  const InitialConditions& i = cfg.initial;
  x[kX1] = i.x1;
  x[kX2] = i.x2;
  x[kNPlant + kXh1] = i.xhat1;
  x[kNPlant + kXh11] = i.xhat11;
  x[kNPlant + kXh2] = i.xhat2;
  x[kNPlant + kU1] = i.u1;
  x[kNPlant + kH] = i.h;
  return x;
}

}  // namespace fxsmc
