// GCC 12 reports a false -Wrestrict inside std::string's operator+(const char*, string&&)
// (GCC bug 105329); it must be disabled before the standard headers are included.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "fxsmc/study/sweep.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/run.hpp"

#include "../io/file_kind.hpp"
#include "../io/toml_text.hpp"
#include "comm.hpp"
#include "spec_toml.hpp"

#ifdef FXSMC_HAVE_MPI
#include <mpi.h>
#endif

namespace fxsmc {

std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

double uniform01(std::uint64_t seed, std::uint64_t stream, std::uint64_t draw) noexcept {
  // Counter = mix(mix(seed) + stream) + draw: independent streams per random key.
  const std::uint64_t key = splitmix64(splitmix64(seed) + stream);
  const std::uint64_t bits = splitmix64(key + 0x632BE59BD9B4E019ULL * draw) >> 11;
  return static_cast<double>(bits) * 0x1.0p-53;
}

namespace {

constexpr const char* kResults = "results.csv";
constexpr const char* kPartial = "results.partial.csv";
constexpr const char* kMeta = "sweep.json";

std::string hex64(std::uint64_t v) { return fmt::format("{:016x}", v); }

std::uint64_t fnv1a(std::uint64_t h, const std::string& s) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001B3ULL;
  }
  return h;
}

using detail::finite_number;
using detail::number_text;
using detail::toml_text;

std::string node_label(const toml::node& n) {
  return n.is_string() ? n.as_string()->get() : toml_text(n);
}

void read_text(const std::string& path, std::string& out, Validator& v, const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    v.fail(key, "\"" + path + "\"", "cannot be opened for reading");
    return;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
}

/// A sweep table holding `from` is a value (a range), not nesting.
bool is_range(const toml::table& t) { return t.contains("from"); }

SweepAxis grid_axis(const std::string& key, const toml::node& n, Validator& v) {
  SweepAxis ax;
  ax.name = key;
  ax.keys = {key};
  const std::string gk = "grid." + key;
  if (const toml::array* a = n.as_array()) {
    if (a->empty()) v.fail(gk, "[]", "must list at least one value");
    for (const toml::node& e : *a) {
      ax.values.push_back({toml_text(e)});
      ax.labels.push_back(node_label(e));
    }
    return ax;
  }
  const toml::table* t = n.as_table();
  if (t == nullptr) {
    v.fail(gk, toml_text(n), "must be an array of values or a range { from, to, num, scale }");
    return ax;
  }
  for (const auto& [k, _] : *t) {
    const std::string s(k.str());
    if (s != "from" && s != "to" && s != "num" && s != "scale") {
      v.fail(fmt::format("{}.{}", gk, s), "", "is not a range key (from, to, num, scale)");
    }
  }
  const auto from = finite_number(t->get("from"));
  const auto to = finite_number(t->get("to"));
  const toml::node* numn = t->get("num");
  std::string scale = "lin";
  if (const toml::node* sc = t->get("scale")) {
    if (!sc->is_string() || (sc->as_string()->get() != "lin" && sc->as_string()->get() != "log")) {
      v.fail(gk + ".scale", toml_text(*sc), "must be \"lin\" or \"log\"");
    } else {
      scale = sc->as_string()->get();
    }
  }
  if (!from)
    v.fail(gk + ".from", t->get("from") ? toml_text(*t->get("from")) : "(missing)",
           "must be a finite number");
  if (!to)
    v.fail(gk + ".to", t->get("to") ? toml_text(*t->get("to")) : "(missing)",
           "must be a finite number");
  long count = 0;
  if (numn == nullptr || !numn->is_integer() || numn->as_integer()->get() < 1 ||
      numn->as_integer()->get() > 100000000) {
    v.fail(gk + ".num", numn ? toml_text(*numn) : "(missing)", "must be an integer from 1 to 1e8");
  } else {
    count = static_cast<long>(numn->as_integer()->get());
  }
  if (!from || !to || count == 0) return ax;
  if (scale == "log" && !(*from > 0.0 && *to > 0.0)) {
    v.fail(gk, toml_text(n), "with scale = \"log\" needs from > 0 and to > 0");
    return ax;
  }
  for (long i = 0; i < count; ++i) {
    const double f = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    double x = scale == "log" ? std::exp(std::log(*from) + f * (std::log(*to) - std::log(*from)))
                              : *from + f * (*to - *from);
    if (i == count - 1) x = *to;
    if (i == 0) x = *from;
    ax.values.push_back({detail::float_text(x)});
    ax.labels.push_back(number_text(x));
  }
  return ax;
}

/// A parsed-and-checked configuration of run i's overrides (throws ConfigError).
RunConfig config_of(const SweepSpec& spec, const RunPoint& p) {
  return spec.bases[p.base].with(p.overrides);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(cur);
  return cells;
}

bool g_mpi_inited = false;

enum class RowKind { kOk, kDiverged, kGFailure, kInvalid };

/// The kind of a row from its status cell (SimStatus::describe() or "invalid: ...").
RowKind kind_of_status(const std::string& s) {
  if (s == "ok") return RowKind::kOk;
  if (s.rfind("diverged", 0) == 0) return RowKind::kDiverged;
  if (s.rfind("g(t, x1) = ", 0) == 0) return RowKind::kGFailure;
  return RowKind::kInvalid;
}

void append_all(int fd, const std::string& data) {
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t w = ::write(fd, data.data() + off, data.size() - off);
    if (w < 0) throw std::runtime_error(fmt::format("cannot append to {}", kPartial));
    off += static_cast<std::size_t>(w);
  }
}

}  // namespace

long SweepSpec::runs() const {
  long g = 1;  // several bases are the first grid axis ("base"): counted there
  for (const SweepAxis& a : grid) g *= static_cast<long>(a.labels.size());
  return g * draws;
}

SweepSpec parse_sweep_spec(const std::string& text, const std::string& name,
                           const std::string& dir) {
  Validator v;
  const toml::table root = detail::parse_spec_toml(text, name);
  detail::require_file_kind(root, detail::FileKind::kSweepSpec, name);
  SweepSpec spec;
  spec.source = name;
  for (const auto& [k, n] : root) {
    if (!detail::is_spec_key(detail::FileKind::kSweepSpec, k.str()))
      v.fail(std::string(k.str()), toml_text(n),
             detail::not_a_spec_key(detail::FileKind::kSweepSpec));
  }
  // base: one path or several (then a `base` grid axis)
  const toml::node* base = root.get("base");
  std::vector<std::string> base_labels;
  if (base == nullptr) {
    v.fail("base", "(missing)", "must name the base configuration (a path relative to the spec)");
  } else if (base->is_string()) {
    base_labels.push_back(base->as_string()->get());
  } else if (const toml::array* a = base->as_array(); a != nullptr && !a->empty()) {
    for (const toml::node& e : *a) {
      if (e.is_string())
        base_labels.push_back(e.as_string()->get());
      else
        v.fail("base", toml_text(*base), "must be a string or an array of strings");
    }
  } else {
    v.fail("base", toml_text(*base), "must be a string or a non-empty array of strings");
  }
  for (const std::string& l : base_labels) {
    SweepBase b;
    b.label = l;
    b.path = (std::filesystem::path(dir) / l).lexically_normal().string();
    read_text(b.path, b.text, v, "base");
    spec.bases.push_back(std::move(b));
  }
  if (const toml::node* s = root.get("set")) {
    const toml::array* a = s->as_array();
    if (a == nullptr)
      v.fail("set", toml_text(*s), "must be an array of \"key=value\" strings");
    else
      for (const toml::node& e : *a) {
        if (e.is_string())
          spec.sets.push_back(e.as_string()->get());
        else
          v.fail("set", toml_text(e), "must be a \"key=value\" string");
      }
  }
  if (const toml::node* s = root.get("seed")) {
    if (!s->is_integer() || s->as_integer()->get() < 0)
      v.fail("seed", toml_text(*s), "must be a non-negative integer");
    else
      spec.seed = static_cast<std::uint64_t>(s->as_integer()->get());
  }
  if (const toml::node* s = root.get("hf_share")) {
    if (!s->is_boolean())
      v.fail("hf_share", toml_text(*s), "must be true or false");
    else
      spec.hf_share = s->as_boolean()->get();
  }
  std::vector<std::string> varied;
  if (const toml::node* r = root.get("random")) {
    if (!r->is_table()) {
      v.fail("random", toml_text(*r), "must be a table of key = [lo, hi]");
    } else {
      const detail::SpecLeaves keys = detail::spec_leaves(*r->as_table(), is_range);
      for (const auto& [k, n] : keys) {
        const toml::array* a = n->as_array();
        const auto lo = a && a->size() == 2 ? finite_number(a->get(0)) : std::nullopt;
        const auto hi = a && a->size() == 2 ? finite_number(a->get(1)) : std::nullopt;
        if (!lo || !hi || *lo > *hi) {
          v.fail("random." + k, toml_text(*n), "must be [lo, hi] with finite numbers lo <= hi");
          continue;
        }
        spec.random.push_back({k, *lo, *hi});
        varied.push_back(k);
      }
    }
  }
  if (base_labels.size() > 1) {
    SweepAxis ax;
    ax.name = "base";
    for (const std::string& l : base_labels) {
      ax.values.emplace_back();
      ax.labels.push_back(l);
    }
    spec.grid.push_back(std::move(ax));
  }
  if (const toml::node* g = root.get("grid")) {
    if (!g->is_table()) {
      v.fail("grid", toml_text(*g),
             "must be a table of key = [values] or { from, to, num, scale }");
    } else {
      const detail::SpecLeaves keys = detail::spec_leaves(*g->as_table(), is_range);
      for (const auto& [k, n] : keys) {
        spec.grid.push_back(grid_axis(k, *n, v));
        varied.push_back(k);
      }
    }
  }
  if (const toml::node* r = root.get("runs")) {
    if (!r->is_integer() || r->as_integer()->get() < 1 || r->as_integer()->get() > 100000000) {
      v.fail("runs", toml_text(*r),
             "must be an integer from 1 to 1e8 (random draws per grid point)");
    } else {
      spec.draws = static_cast<long>(r->as_integer()->get());
      if (spec.random.empty() && spec.draws != 1) {
        v.fail("runs", toml_text(*r),
               "must be 1 (or absent) without a [random] table: the runs would be identical");
      }
    }
  } else if (!spec.random.empty()) {
    v.fail("runs", "(missing)", "must give the number of random draws when [random] is present");
  }
  for (std::size_t i = 0; i < varied.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (varied[i] == varied[j])
        v.fail(varied[i], "", "is varied twice (in [grid] and [random], or twice)");
    }
  }
  v.set_where(name);
  v.throw_if_any();
  if (spec.runs() > 100000000) {
    v.fail("runs", fmt::format("{}", spec.runs()), "gives more than 1e8 runs in all");
    v.throw_if_any();
  }
  // The base configuration(s) with the fixed overrides must be valid on their own; each is
  // parsed here once, and every run reads a copy of it (issue 31, "parse once").
  for (SweepBase& b : spec.bases) {
    b.parsed = std::make_shared<const ParsedConfig>(b.text, b.path);
    (void)b.with(spec.sets);
  }
  // Every varied key must be a configuration key (probe with its first value).
  const auto probe = [&](const std::string& key, const std::string& value,
                         const std::string& where) {
    std::vector<std::string> o = spec.sets;
    o.push_back(key + "=" + value);
    try {
      (void)spec.bases.front().with(o);
    } catch (const ConfigError& e) {
      for (const Violation& x : e.violations()) {
        if (x.key == key && x.rule.find("not a known") != std::string::npos)
          v.fail(where, value, x.rule);
        if (x.key.rfind("--set", 0) == 0) v.fail(where, value, x.rule);
      }
    }
  };
  for (const RandomKey& r : spec.random) probe(r.key, number_text(r.lo), "random." + r.key);
  for (const SweepAxis& a : spec.grid) {
    if (a.keys.empty() || a.values.empty()) continue;
    probe(a.keys[0], a.values[0][0], "grid." + a.keys[0]);
  }
  v.set_where(name);
  v.throw_if_any();
  std::uint64_t h = fnv1a(0xCBF29CE484222325ULL, text);
  for (const SweepBase& b : spec.bases) h = fnv1a(fnv1a(h, b.label), b.text);
  spec.hash = hex64(h);
  return spec;
}

SweepSpec load_sweep_spec(const std::string& path) {
  Validator v;
  std::string text;
  read_text(path, text, v, "(file)");
  v.throw_if_any();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_sweep_spec(text, path, dir.empty() ? "." : dir);
}

RunPoint run_point(const SweepSpec& spec, long i) {
  RunPoint p;
  p.overrides = spec.sets;
  long g = i / spec.draws;
  const long r = i % spec.draws;
  // Decode the grid point, last axis fastest.
  std::vector<std::size_t> level(spec.grid.size());
  for (std::size_t a = spec.grid.size(); a-- > 0;) {
    const long n = static_cast<long>(spec.grid[a].labels.size());
    level[a] = static_cast<std::size_t>(g % n);
    g /= n;
  }
  for (std::size_t a = 0; a < spec.grid.size(); ++a) {
    const SweepAxis& ax = spec.grid[a];
    if (ax.name == "base" && ax.keys.empty() && a == 0 && spec.bases.size() > 1) p.base = level[a];
    for (std::size_t k = 0; k < ax.keys.size(); ++k)
      p.overrides.push_back(ax.keys[k] + "=" + ax.values[level[a]][k]);
    p.cells.push_back(ax.labels[level[a]]);
  }
  for (std::size_t k = 0; k < spec.random.size(); ++k) {
    const RandomKey& rk = spec.random[k];
    const double u = uniform01(spec.seed, k, static_cast<std::uint64_t>(r));
    double x = rk.lo + (rk.hi - rk.lo) * u;
    if (x > rk.hi) x = rk.hi;
    const std::string s = number_text(x);
    p.overrides.push_back(rk.key + "=" + s);
    p.cells.push_back(s);
  }
  return p;
}

int sweep_joints(const SweepSpec& spec) {
  int n = 1;
  for (const SweepBase& b : spec.bases) {
    try {
      n = std::max(n, joint_count(b.with(spec.sets)));
    } catch (const ConfigError&) {
      // an invalid base gives invalid rows; it has no joints to add columns for
    }
  }
  return n;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c == '\n' || c == '\r' ? ' ' : c;
  }
  return q + "\"";
}

namespace {

/// Run i's point and configuration, or the row of an invalid run.
struct PreparedRun {
  RunPoint point;
  RunConfig cfg;
  std::string invalid_row;  ///< non-empty: the whole row of a run whose configuration is invalid
};

PreparedRun prepare_run(const SweepSpec& spec, long i) {
  PreparedRun r;
  r.point = run_point(spec, i);
  try {
    r.cfg = config_of(spec, r.point);
  } catch (const ConfigError& e) {
    const auto joints = static_cast<std::size_t>(sweep_joints(spec));
    std::string msg;
    for (const Violation& x : e.violations()) {
      // the base file name is the same on every row; keep key, value and rule
      Violation y = x;
      y.where.clear();
      msg += (msg.empty() ? "" : "; ") + y.message();
    }
    std::string row = fmt::format("{}", i);
    for (const std::string& c : r.point.cells) row += "," + csv_cell(c);
    row += "," + csv_cell("invalid: " + msg);
    // partial, derivatives and every metric cell empty: nothing ran
    row.append(2 + joints * kMetricTable.size(), ',');
    r.invalid_row = row;
  }
  return r;
}

std::string format_row(const SweepSpec& spec, long i, const PreparedRun& r, const RunSummary& s) {
  std::string row = fmt::format("{}", i);
  for (const std::string& c : r.point.cells) row += "," + csv_cell(c);
  const auto joints = static_cast<std::size_t>(sweep_joints(spec));
  row += "," + csv_cell(s.status.describe());
  // The one partial-run rule (finish_run): a run that stopped early keeps the indexes of the
  // samples before the stop, and says so here.
  row += s.status.partial() ? ",true" : ",false";
  row += fmt::format(",{}", to_string(r.cfg.controller.derivatives));
  for (std::size_t j = 0; j < joints; ++j) {
    for (const MetricDef& d : kMetricTable) {
      row += ',';
      if (j >= s.joints.size()) continue;  // a single-joint base in a sweep with a two-link one
      const std::optional<double> v = d.get(s.joints[j]);
      if (v) row += number_text(*v);
    }
  }
  return row;
}

}  // namespace

std::vector<std::string> sweep_rows(const SweepSpec& spec, const std::vector<long>& runs,
                                    EngineKind engine) {
  std::vector<PreparedRun> prep;
  prep.reserve(runs.size());
  std::vector<const RunConfig*> cfgs;
  std::vector<std::size_t> at;
  for (const long i : runs) prep.push_back(prepare_run(spec, i));
  for (std::size_t k = 0; k < prep.size(); ++k) {
    if (!prep[k].invalid_row.empty()) continue;
    cfgs.push_back(&prep[k].cfg);
    at.push_back(k);
  }
  const std::vector<RunSummary> sums = run_summaries(cfgs, spec.hf_share, engine);
  std::vector<std::string> rows(runs.size());
  for (std::size_t k = 0; k < prep.size(); ++k) {
    if (!prep[k].invalid_row.empty()) rows[k] = prep[k].invalid_row;
  }
  for (std::size_t m = 0; m < at.size(); ++m) {
    rows[at[m]] = format_row(spec, runs[at[m]], prep[at[m]], sums[m]);
  }
  return rows;
}

std::string sweep_row(const SweepSpec& spec, long i, EngineKind engine) {
  return sweep_rows(spec, {i}, engine).front();
}

SweepSummary run_sweep(const SweepSpec& spec, const SweepOptions& opts, const StopSource* stop) {
  namespace fs = std::filesystem;
  const auto t_start = std::chrono::steady_clock::now();
  const detail::Comm comm = detail::world();
  SweepSummary sum;
  sum.writer = comm.root();
  sum.ranks = comm.size;
  sum.total = spec.runs();
  const long total = sum.total;
  const fs::path out(opts.out);
  const std::vector<std::string> columns = sweep_columns(spec);
  std::vector<std::string> rows(static_cast<std::size_t>(total));
  std::vector<char> have(static_cast<std::size_t>(total), 0);
  std::vector<long> pending;
  std::string error;  // set on rank 0, broadcast: every rank stops the same way
  int fd = -1;
  const auto meta = [&](bool complete) {
    nlohmann::json j = {
        {"fxsmc", "sweep"},
        {"spec", spec.source},
        {"spec_hash", spec.hash},
        {"runs", total},
        {"columns", columns},
        {"complete", complete},
        {"ok", sum.ok},
        {"diverged", sum.diverged},
        {"g_failure", sum.g_failure},
        {"invalid", sum.invalid},
        {"engine", to_string(opts.engine)},
        {"simd_level",
         to_string(opts.engine == EngineKind::kSimd ? simd_level() : SimdLevel::kScalar)}};
    atomic_write((out / kMeta).string(), j.dump(2) + "\n");
  };
  if (comm.root()) {
    try {
      const bool exists = fs::exists(out);
      const bool has_meta = fs::exists(out / kMeta);
      const bool nonempty = exists && fs::is_directory(out) && !fs::is_empty(out);
      if (exists && !fs::is_directory(out)) {
        error = "is a file, not a folder";
      } else if (opts.force) {
        for (const char* f : {kResults, kPartial, kMeta}) fs::remove(out / f);
      } else if (opts.resume) {
        if (has_meta) {
          const nlohmann::json j = nlohmann::json::parse(std::ifstream(out / kMeta));
          if (j.value("spec_hash", "") != spec.hash || j.value("runs", -1L) != total) {
            error = fmt::format(
                "holds a sweep of a different spec (hash {} there, {} now); "
                "use --force to start over",
                j.value("spec_hash", "?"), spec.hash);
          }
        } else if (nonempty) {
          error = fmt::format(
              "is not empty and holds no fxsmc sweep (no {}), so there is nothing to resume; "
              "use --force to write into it anyway",
              kMeta);
        }
      } else if (has_meta) {
        error = "already holds a sweep; use --resume to continue it or --force to start over";
      } else if (nonempty) {
        error = "is not empty and holds no fxsmc sweep; use --force to write into it";
      }
      if (error.empty()) {
        fs::create_directories(out);
        // Finished rows of an earlier (interrupted) attempt: whole lines only.
        const fs::path part = out / kPartial;
        for (const fs::path& f : {out / kResults, part}) {
          if (!opts.resume || !error.empty() || !fs::exists(f)) continue;
          const bool is_results = f.filename() == kResults;
          std::ifstream in(f, std::ios::binary);
          std::stringstream ss;
          ss << in.rdbuf();
          const std::string data = ss.str();
          const std::size_t keep = data.rfind('\n') == std::string::npos ? 0 : data.rfind('\n') + 1;
          std::size_t pos = is_results ? data.find('\n') + 1 : 0;  // results.csv: skip the header
          while (pos < keep) {
            const std::size_t nl = data.find('\n', pos);
            const std::string line = data.substr(pos, nl - pos);
            pos = nl + 1;
            char* end = nullptr;
            const long idx = std::strtol(line.c_str(), &end, 10);
            if (end == line.c_str() || *end != ',' || idx < 0 || idx >= total) {
              error = fmt::format(
                  "has a line in {} that is not a row of this sweep (\"{}\"); use --force to "
                  "start over",
                  f.filename().string(), line.substr(0, 60));
              break;
            }
            if (have[static_cast<std::size_t>(idx)] ==
                0) {  // a duplicate can only repeat the same row
              rows[static_cast<std::size_t>(idx)] = line;
              have[static_cast<std::size_t>(idx)] = 1;
              ++sum.done_before;
            }
          }
          if (error.empty() && !is_results && keep != data.size())
            fs::resize_file(part, keep);  // a torn last line
        }
      }
      if (error.empty()) {
        meta(false);
        fd = ::open((out / kPartial).c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) error = fmt::format("cannot open {} for appending", kPartial);
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
    for (long i = 0; i < total; ++i) {
      if (have[static_cast<std::size_t>(i)] == 0) pending.push_back(i);
    }
  }
  comm.bcast_string(error);
  if (!error.empty()) {
    if (fd >= 0) ::close(fd);
    if (comm.root()) throw ConfigError({Violation{"--out", "\"" + opts.out + "\"", error, ""}});
    sum.writer = false;
    return sum;
  }
  comm.bcast_longs(pending);
  constexpr long kChunk = 16;  // two 8-lane batches
  const long batch_per_rank = std::max<long>(opts.threads * 32L, 32L);
  const long batch = batch_per_rank * comm.size;
  const long npend = static_cast<long>(pending.size());
  if (comm.root() && opts.progress) opts.progress(sum.done_before, total, 0.0);
  for (long pos = 0; pos < npend; pos += batch) {
    const long end = std::min(npend, pos + batch);
    // Round-robin within the batch: rank r takes positions pos + r, pos + r + size, ...
    std::vector<long> mine;
    for (long q = pos + comm.rank; q < end; q += comm.size)
      mine.push_back(pending[static_cast<std::size_t>(q)]);
    // Chunks of kChunk runs per task, batched within the chunk (study/batch.hpp). Every lane is
    // computed on its own, so the rows do not depend on the chunking, threads or ranks.
    std::vector<std::string> local(mine.size());
    const long nchunks = (static_cast<long>(mine.size()) + kChunk - 1) / kChunk;
    parallel_for(nchunks, opts.threads, [&](long c) {
      const auto from = static_cast<std::size_t>(c * kChunk);
      const std::size_t to = std::min(mine.size(), from + static_cast<std::size_t>(kChunk));
      const std::vector<long> runs(mine.begin() + static_cast<std::ptrdiff_t>(from),
                                   mine.begin() + static_cast<std::ptrdiff_t>(to));
      const std::vector<std::string> chunk_rows = sweep_rows(spec, runs, opts.engine);
      for (std::size_t k = 0; k < chunk_rows.size(); ++k) local[from + k] = chunk_rows[k];
    });
    std::string packed;
    for (const std::string& r : local) packed += r + "\n";
    const std::vector<std::string> all = comm.gather(packed);
    if (comm.root()) {
      // Unpack: rank r's k-th row is batch position pos + r + k size.
      std::vector<std::string> lines(static_cast<std::size_t>(end - pos));
      for (std::size_t r = 0; r < all.size(); ++r) {
        std::size_t off = 0;
        for (long q = pos + static_cast<long>(r); q < end; q += comm.size) {
          const std::size_t nl = all[r].find('\n', off);
          lines[static_cast<std::size_t>(q - pos)] = all[r].substr(off, nl - off);
          off = nl + 1;
        }
      }
      std::string chunk;
      for (std::size_t k = 0; k < lines.size(); ++k) {
        const long idx = pending[static_cast<std::size_t>(pos) + k];
        rows[static_cast<std::size_t>(idx)] = lines[k];
        have[static_cast<std::size_t>(idx)] = 1;
        chunk += lines[k] + "\n";
      }
      append_all(fd, chunk);  // whole lines, in one write per batch
      sum.computed += end - pos;
      if (opts.progress) {
        opts.progress(
            sum.done_before + sum.computed, total,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
      }
    } else {
      sum.computed += static_cast<long>(mine.size());
    }
    if (comm.any(stop_requested(stop)) && end < npend) {
      sum.interrupted = true;
      break;
    }
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!comm.root()) return sum;
  ::close(fd);
  const std::size_t status_col = 1 + spec.grid.size() + spec.random.size();  // run, varied, status
  for (long i = 0; i < total; ++i) {
    if (have[static_cast<std::size_t>(i)] == 0) continue;
    const std::vector<std::string> cells = split_csv(rows[static_cast<std::size_t>(i)]);
    switch (kind_of_status(cells.size() > status_col ? cells[status_col] : "")) {
      case RowKind::kOk:
        ++sum.ok;
        break;
      case RowKind::kDiverged:
        ++sum.diverged;
        break;
      case RowKind::kGFailure:
        ++sum.g_failure;
        break;
      case RowKind::kInvalid: {
        ++sum.invalid;
        if (sum.invalid_runs.size() < kInvalidListed) {
          std::string why = cells.size() > status_col ? cells[status_col] : "(no status)";
          if (why.rfind("invalid: ", 0) == 0) why.erase(0, 9);
          sum.invalid_runs.emplace_back(i, why);
        }
        break;
      }
    }
  }
  if (sum.interrupted) {
    meta(false);
    return sum;
  }
  std::string csv;
  for (std::size_t k = 0; k < columns.size(); ++k) csv += (k ? "," : "") + csv_cell(columns[k]);
  csv += "\n";
  for (const std::string& r : rows) csv += r + "\n";
  atomic_write((out / kResults).string(), csv);
  meta(true);
  fs::remove(out / kPartial);  // every row is in results.csv now
  sum.complete = true;
  return sum;
}

bool init_mpi_if_launched(int* argc, char*** argv) {
#ifdef FXSMC_HAVE_MPI
  // Only under a launcher: a plain `fxsmc sweep` must not start an MPI singleton.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                        std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_SIZE") != nullptr;
  if (!launched) return false;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  g_mpi_inited = true;
  return true;
#else
  (void)argc;
  (void)argv;
  return false;
#endif
}

void finalize_mpi() {
#ifdef FXSMC_HAVE_MPI
  if (g_mpi_inited) {
    MPI_Finalize();
    g_mpi_inited = false;
  }
#endif
}

bool mpi_active() { return g_mpi_inited; }

}  // namespace fxsmc
