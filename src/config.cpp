#include "fxsmc/io/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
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

/// toml++ recurses once per dotted-key part (and so does destroying the nested tables): a key of
/// tens of thousands of parts overflows the stack. No fxsmc key has more than 3 parts, so a line
/// whose keys have more than kMaxKeyParts parts in total is refused before parsing. Dots inside
/// strings, comments and numbers (digit.digit) do not count. Returns the 1-based line, or 0.
constexpr std::size_t kMaxKeyParts = 128;
std::size_t overly_dotted_line(const std::string& text) {
  std::size_t line = 1, dots = 0;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n') {
      ++line;
      dots = 0;
      comment = false;
      quote = 0;  // only multi-line strings continue; they hold no keys, and this only counts
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (ch == '\\' && quote == '"') ++i;
      else if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '#') comment = true;
    else if (ch == '"' || ch == '\'') quote = ch;
    else if (ch == '.') {
      const bool in_number = i > 0 && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i - 1])) != 0 &&
                             std::isdigit(static_cast<unsigned char>(text[i + 1])) != 0;
      if (!in_number && ++dots >= kMaxKeyParts) return line;
    }
  }
  return 0;
}

std::string node_text_full(const toml::node& n);

/// The value as the messages show it, cut to a readable length.
std::string node_text(const toml::node& n) {
  constexpr std::size_t kMax = 80;
  std::string s = node_text_full(n);
  if (s.size() > kMax) {
    s.resize(kMax);
    s += n.is_array() ? fmt::format(" ... ] ({} elements)", n.as_array()->size()) : std::string(" ...");
  }
  return s;
}

std::string node_text_full(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) {
    os << '"' << n.as_string()->get() << '"';
  } else if (n.is_table()) {
    os << "{table}";
  } else if (n.is_array()) {  // one line, "[ 7, 7, 30 ]" (stops early for long arrays)
    const toml::array& a = *n.as_array();
    std::string s = "[ ";
    for (std::size_t i = 0; i < a.size() && s.size() <= 100; ++i) s += (i ? ", " : "") + node_text_full(a[i]);
    os << s << (a.empty() ? "]" : " ]");
  } else if (n.is_floating_point()) {
    os << format_value(n.as_floating_point()->get());  // shortest round-trip form: 0.1, not 0.1000...01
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
    if (n->is_floating_point() || n->is_integer()) {
      const double x = as_double(*n);
      if (std::isfinite(x)) {
        out = x;
      } else {  // keep the default so the later rules do not repeat the complaint
        v_.fail(key, node_text(*n), "must be a finite number");
      }
    } else {
      v_.fail(key, node_text(*n), "must be a number" + type_hint(*n));
    }
  }

  void integer(const std::string& key, int& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (!n->is_integer()) {
      v_.fail(key, node_text(*n), "must be an integer" + type_hint(*n));
      return;
    }
    const auto x = n->as_integer()->get();
    if (x < -1000000000LL || x > 1000000000LL) {
      v_.fail(key, node_text(*n), "must be an integer of magnitude at most 1e9");
      return;
    }
    out = static_cast<int>(x);
  }

  template <class T, std::size_t N>
  void arr(const std::string& key, std::array<T, N>& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    const toml::array* a = n->as_array();
    if (a == nullptr) {
      const std::string hint = n->is_integer() || n->is_floating_point()
                                   ? fmt::format(" (got a single value; write [v1, ..., v{}])", N)
                                   : type_hint(*n);
      v_.fail(key, node_text(*n), fmt::format("must be an array of {} {}{}", N, kind<T>(), hint));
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
        if (!e.is_integer()) { v_.fail(ek, node_text(e), "must be an integer" + type_hint(e)); continue; }
        const auto x = e.as_integer()->get();
        if (x < -1000000000LL || x > 1000000000LL) {
          v_.fail(ek, node_text(e), "must be an integer of magnitude at most 1e9");
          continue;
        }
        out[i] = static_cast<int>(x);
      } else {
        if (!(e.is_floating_point() || e.is_integer())) {
          v_.fail(ek, node_text(e), "must be a number" + type_hint(e));
          continue;
        }
        const double x = as_double(e);
        if (std::isfinite(x)) {
          out[i] = x;
        } else {
          v_.fail(ek, node_text(e), "must be a finite number");
        }
      }
    }
  }

  bool str(const std::string& key, std::string& out, const std::vector<std::string>& allowed) {
    const toml::node* n = find(key);
    if (n == nullptr) return false;
    if (!n->is_string()) {
      v_.fail(key, node_text(*n), "must be a quoted string:" + one_of(allowed));
      return false;
    }
    const std::string s = n->as_string()->get();
    if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      v_.fail(key, node_text(*n), "must be" + one_of(allowed));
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

  /// A TOML integer or float as double (integers beyond 2^53 round to the nearest double).
  static double as_double(const toml::node& n) {
    return n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get();
  }

  /// What the user probably meant when a value has the wrong type.
  static std::string type_hint(const toml::node& n) {
    if (n.is_string()) {
      const std::string& s = n.as_string()->get();
      double d = 0.0;
      std::istringstream is(s);
      if (is >> d && is.eof()) return " (write it without quotes)";
      return " (got a string)";
    }
    if (n.is_table()) return " (got a table; a [section] or dotted key has this name)";
    if (n.is_array()) return " (got an array)";
    if (n.is_boolean()) return " (got a boolean)";
    if (n.is_date() || n.is_time() || n.is_date_time()) return " (got a date/time)";
    return "";
  }

  static std::string one_of(const std::vector<std::string>& allowed) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + ("\"" + a + "\"");
    return (allowed.size() == 1 ? " " : " one of ") + list;
  }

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
      const bool names_section = std::any_of(known_.begin(), known_.end(), [&](const std::string& s) {
        return s.rfind(key + ".", 0) == 0;
      });
      if (names_section) {
        v_.fail(key, node_text(n), fmt::format("must be a table (the section [{}]){}", key, type_hint(n)));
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
  if (overly_dotted_line(key) != 0 || overly_dotted_line(value) != 0 ||
      value.find('\n') != std::string::npos) {
    v.fail("--set " + key.substr(0, 60), "(value)",
           fmt::format("must be one line with keys of at most {} dotted parts", kMaxKeyParts));
    return;
  }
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
  if (r.str("simulation.derivatives", s, {"backward-difference", "observer", "oracle"})) {
    (void)parse_derivative_source(s, c.controller.derivatives);
  }
  r.str("simulation.controller_mode", s, {"continuous"});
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
  r.check_unknown();
}

/// Upper bound on the number of steps of one run (the log is kept in memory).
constexpr double kMaxSteps = 1e7;

void validate_into(const RunConfig& c, Validator& v) {
  validate(c.controller.gains, v, "gains");
  const SimSettings& s = c.sim;
  v.require(s.step > 0.0, "simulation.step", s.step, "must be positive");
  v.require(s.t_final > s.t0, "simulation.t_final", s.t_final,
            fmt::format("must be greater than simulation.t0 = {}", s.t0));
  v.require(s.t_final <= s.t0 || s.t_final > 0.0, "simulation.t_final", s.t_final, "must be positive (t_f > 0)");
  if (s.step > 0.0 && s.t_final > s.t0) {
    const double span = s.t_final - s.t0;
    v.require(s.step <= span, "simulation.step", s.step, fmt::format("must not exceed t_final - t0 = {}", span));
    const double n = std::round(span / s.step);
    v.require(std::abs(n * s.step - span) <= 1e-9 * span, "simulation.step", s.step,
              fmt::format("must divide t_final - t0 = {} into a whole number of steps", span));
    // Every sample is kept in memory (about 200 bytes each): cap the run at 1e7 steps (~2 GB).
    v.require(n <= kMaxSteps, "simulation.step", s.step,
              fmt::format("gives {:.3g} steps over t_final - t0 = {}; at most {:g} are allowed", n, span,
                          kMaxSteps));
  }
  v.require(s.max_abs > 0.0, "simulation.max_abs", s.max_abs, "must be positive");
  // Initial conditions (eq. 34): finite (checked by the reader) and inside the divergence bound,
  // or the run would stop at t0.
  const InitialConditions& ic = c.initial;
  for (const auto& [name, x] : {std::pair{"initial.x1", ic.x1}, std::pair{"initial.x2", ic.x2},
                                std::pair{"initial.xhat1", ic.xhat1}, std::pair{"initial.xhat2", ic.xhat2},
                                std::pair{"initial.h", ic.h}, std::pair{"initial.xhat11", ic.xhat11},
                                std::pair{"initial.u1", ic.u1}}) {
    v.require(std::abs(x) <= s.max_abs, name, x,
              fmt::format("must not exceed simulation.max_abs = {} in magnitude", s.max_abs));
  }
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
  v.require(std::abs(c.reference.amplitude) <= s.max_abs, "reference.amplitude", c.reference.amplitude,
            fmt::format("must not exceed simulation.max_abs = {} in magnitude", s.max_abs));
  v.require_int(c.output.decimation >= 1, "output.decimation", c.output.decimation, "must be at least 1");
}

RunConfig parse_table(toml::table root, const std::string& name, const std::vector<std::string>& overrides) {
  Validator v;
  // An empty (or comment-only) file would silently run every default: refuse it.
  if (root.empty()) {
    v.fail("(file)", "(empty)", "has no settings; a configuration needs at least `method` "
                                "(start from configs/paper/ffsmc.toml)");
  }
  for (const auto& kv : overrides) apply_override(root, kv, v);
  RunConfig c;
  c.source = name;
  read_all(root, c, v);
  validate_into(c, v);
  v.set_where(name);
  v.throw_if_any();
  return c;
}

/// A hint for the commonest TOML slip of a new user: an unquoted string value (method = ffsmc).
std::string syntax_hint(const std::string& text, std::size_t line) {
  std::istringstream is(text);
  std::string l;
  for (std::size_t i = 0; i < line && std::getline(is, l); ++i) {
  }
  const auto eq = l.find('=');
  if (eq == std::string::npos) return "";
  std::string value = l.substr(eq + 1);
  if (const auto hash = value.find('#'); hash != std::string::npos) value.resize(hash);
  const auto b = value.find_first_not_of(" \t");
  const auto e = value.find_last_not_of(" \t\r");
  if (b == std::string::npos) return " (the value is missing)";
  value = value.substr(b, e - b + 1);
  const bool word = std::isalpha(static_cast<unsigned char>(value[0])) != 0 &&
                    std::all_of(value.begin(), value.end(), [](char ch) {
                      return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '-' || ch == '_';
                    });
  if (!word || value == "true" || value == "false" || value == "inf" || value == "nan") return "";
  return fmt::format(" (strings need quotes: \"{}\")", value);
}

[[noreturn]] void throw_parse_error(const toml::parse_error& e, const std::string& name,
                                    const std::string& text) {
  Validator v;
  const auto& b = e.source().begin;
  v.fail("(syntax)", fmt::format("line {}, column {}", b.line, b.column),
         fmt::format("is not valid TOML: {}{}", e.description(), syntax_hint(text, b.line)));
  v.set_where(name);
  v.throw_if_any();
  throw ConfigError({});
}

}  // namespace

RunConfig parse_config(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  if (const std::size_t line = overly_dotted_line(text); line != 0) {
    Validator v;
    v.fail("(syntax)", fmt::format("line {}", line),
           fmt::format("has a key of more than {} dotted parts (fxsmc keys have at most 3)", kMaxKeyParts));
    v.set_where(name);
    v.throw_if_any();
  }
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw_parse_error(e, name, text);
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
