#include "fxsmc/io/output.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "fxsmc/core/error.hpp"
#include "fxsmc/core/interrupt.hpp"

namespace fxsmc {

namespace {
/// Writes `content` next to `path` under a temporary name; returns that name.
std::string write_temporary(const std::string& path, const std::string& content) {
  std::string tmp = fmt::format("{}.tmp-{}", path, static_cast<long>(::getpid()));
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + tmp);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.flush();
  if (!out) {
    out.close();
    std::remove(tmp.c_str());
    throw std::runtime_error("error while writing " + tmp);
  }
  return tmp;
}
}  // namespace

void atomic_write(const std::string& path, const std::string& content) {
  const std::string tmp = fmt::format("{}.tmp-{}", path, static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("error while writing " + tmp);
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot rename {} to {}: {}", tmp, path, ec.message()));
  }
}

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> cols = {
      "t",     "x1",     "x2",      "x1d",     "x2d",     "xhat1",   "xhat11", "xhat2",
      "d",     "dhat",   "dtilde",  "u",       "u1",      "e1",      "e2",     "ehat1",
      "ehat2", "xtilde1", "xtilde2", "s1",     "s2",      "sigma",   "Z",      "xi"};
  return cols;
}

std::string timeseries_csv(const std::vector<Signals>& log, int decimation, bool oracle,
                           const SimStatus& status) {
  std::string out;
  out.reserve(log.size() / static_cast<std::size_t>(decimation) * 24 * 14 + 256);
  const auto& cols = timeseries_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + cols[i];
  if (oracle) out += ",ORACLE_DIAGNOSTIC";
  const bool diverged = status.diverged();
  if (diverged) out += ",status";  // partial series: "ok" rows, then the bad sample "diverged"
  out += '\n';
  const auto row = [&](std::size_t k) {
    const Signals& s = log[k];
    fmt::format_to(std::back_inserter(out),
                   "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", s.t, s.x1,
                   s.x2, s.x1d, s.x2d, s.xhat1, s.xhat11, s.xhat2, s.d, s.dhat, s.dtilde, s.u, s.u1,
                   s.e1, s.e2, s.ehat1, s.ehat2, s.xtilde1, s.xtilde2, s.s1, s.s2, s.sigma, s.Z, s.xi);
    if (oracle) out += ",1";
    if (diverged) out += k + 1 == log.size() ? ",diverged" : ",ok";
    out += '\n';
  };
  const auto stride = static_cast<std::size_t>(decimation);
  for (std::size_t k = 0; k < log.size(); k += stride) row(k);
  // A partial series always ends with the bad sample, whatever the decimation.
  if (diverged && !log.empty() && (log.size() - 1) % stride != 0) row(log.size() - 1);
  return out;
}

namespace {
nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
nlohmann::json chatter(const ChatterIndex& c) { return {{"tv_per_s", c.tv_per_s}, {"hf_share", c.hf_share}}; }
}  // namespace

nlohmann::json metrics_json(const Metrics& m) {
  nlohmann::json j;
  j["t_final"] = m.t_final;
  j["ISV_u"] = m.ISV_u;
  j["IAE_e1"] = m.IAE_e1;
  j["IAE_e2"] = m.IAE_e2;
  j["IAE_ehat1"] = m.IAE_ehat1;
  j["IAE_ehat2"] = m.IAE_ehat2;
  j["IAE_xtilde1"] = m.IAE_xtilde1;
  j["IAE_xtilde2"] = m.IAE_xtilde2;
  j["IAE_Z"] = m.IAE_Z;
  j["IAE_dtilde"] = m.IAE_dtilde;
  j["convergence"] = {{"xhat1_to_x1", opt(m.conv_xtilde1)}, {"xhat2_to_x2", opt(m.conv_xtilde2)},
                      {"e1", opt(m.conv_e1)},           {"e2", opt(m.conv_e2)},
                      {"Z", opt(m.conv_Z)},             {"dhat_to_d", opt(m.conv_dtilde)}};
  j["chattering"] = {{"u", chatter(m.chatter_u)}, {"dhat", chatter(m.chatter_dhat)}};
  j["partial"] = m.partial;  // true: the run diverged, every index above covers [t0, t_final] only
  return j;
}

nlohmann::json bounds_json(const Bounds& b) {
  nlohmann::json j;
  if (!b.applicable) {
    j["T1"] = nullptr;
    j["T2"] = nullptr;
    j["T"] = nullptr;
    j["note"] = "finite-time method (eq. 25-28): no fixed-time bound; settling time depends on x(0)";
    return j;
  }
  j["T1"] = b.T1;
  j["T2"] = b.T2;
  j["T"] = b.T;
  j["omega1"] = b.omega1;
  j["omega1_from"] = b.omega1_from;
  j["omega2"] = b.omega2;
  j["omega2_from"] = b.omega2_from;
  j["rho"] = {b.rho1, b.rho2, b.rho3, b.rho4};
  j["T1_exact"] = b.T1_exact;
  j["T2_terms"] = b.T2_terms;
  j["T2_terms_corrected"] = b.T2_terms_corrected;
  j["T2_terms_exact"] = b.T2_terms_exact;
  j["T2_exact_cascade"] = b.T2_exact_cascade;
  j["T_exact"] = b.T_exact;
  return j;
}

nlohmann::json run_json(const RunConfig& cfg, const RunOutput& out) {
  nlohmann::json j = metrics_json(out.metrics);
  j["bounds"] = bounds_json(out.bounds);
  const bool oracle = cfg.controller.derivatives == DerivativeSource::kOracle;
  j["status"] = out.sim.status.ok() ? "ok" : "diverged";
  if (!out.sim.status.ok()) {
    j["diverged"] = {{"t", out.sim.status.t}, {"signal", out.sim.status.signal},
                     {"message", out.sim.status.describe()}};
    j["partial"] = true;
    j["partial_note"] = fmt::format(
        "{}: every index covers t in [{}, {}] only (the samples before the bad one); convergence "
        "times are null; timeseries.csv has a status column, its last row is the bad sample",
        out.sim.status.describe(), cfg.sim.t0, out.metrics.t_final);
  } else {
    j["partial"] = false;
  }
  j["run"] = {{"method", std::string(to_string(cfg.controller.method))},
              {"derivatives", std::string(to_string(cfg.controller.derivatives))},
              {"integrator", std::string(to_string(cfg.sim.integrator))},
              {"controller_mode", "continuous"},
              {"step", cfg.sim.step},
              {"t_final", cfg.sim.t_final},
              {"convergence_tol", cfg.metrics.convergence_tol},
              {"config", cfg.source},
              {"version", FXSMC_VERSION}};
  if (oracle) {
    j["ORACLE_DIAGNOSTIC"] =
        "derivatives = oracle reads the true x2 and d: not a realisable controller";
  }
  return j;
}

void stage_run(FileSet& files, const std::string& dir, const RunConfig& cfg, const RunOutput& out) {
  const bool oracle = cfg.controller.derivatives == DerivativeSource::kOracle;
  files.add(dir + "/timeseries.csv", timeseries_csv(out.sim.log, cfg.output.decimation, oracle, out.sim.status));
  files.add(dir + "/metrics.json", run_json(cfg, out).dump(2) + "\n");
}

void write_run(const std::string& dir, const RunConfig& cfg, const RunOutput& out) {
  // Build everything first, then write: nothing half-written on a formatting error.
  FileSet files;
  stage_run(files, dir, cfg, out);
  files.commit();
}

// ---- Output folders, staged writes ----

void FileSet::add(std::string path, std::string content) {
  files_.emplace_back(std::move(path), std::move(content));
}

void FileSet::commit() {
  namespace fs = std::filesystem;
  std::vector<std::string> tmps;
  const auto discard = [&] {
    for (const auto& t : tmps) std::remove(t.c_str());
  };
  try {
    for (const auto& [path, content] : files_) {
      const fs::path dir = fs::path(path).parent_path();
      if (!dir.empty()) {
        fs::create_directories(dir);
        mark_output_dir(dir.string());
      }
      tmps.push_back(write_temporary(path, content));
    }
  } catch (...) {
    discard();
    throw;
  }
  if (interrupt_requested()) {  // nothing renamed yet: the previous files stay as they were
    discard();
    throw Interrupted(interrupt_signal());
  }
  // Renames only from here on (a signal merely sets the flag, so they all happen).
  for (std::size_t i = 0; i < files_.size(); ++i) {
    std::error_code ec;
    fs::rename(tmps[i], files_[i].first, ec);
    if (ec) {
      for (std::size_t k = i; k < tmps.size(); ++k) std::remove(tmps[k].c_str());
      throw std::runtime_error(fmt::format("cannot rename {} to {}: {}", tmps[i], files_[i].first, ec.message()));
    }
  }
  files_.clear();
}

Interrupted::Interrupted(int signo)
    : std::runtime_error(fmt::format("interrupted by {}", signal_name(signo))), signo_(signo) {}

void mark_output_dir(const std::string& dir) {
  const std::string marker = dir + "/" + kOutputMarker;
  if (std::filesystem::exists(marker)) return;
  atomic_write(marker, fmt::format("fxsmc {} output folder: files here may be replaced by fxsmc.\n",
                                   FXSMC_VERSION));
}

bool is_fxsmc_output_dir(const std::string& dir) {
  return std::filesystem::is_regular_file(std::filesystem::path(dir) / kOutputMarker);
}

void prepare_output_dir(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  const auto refuse = [&](const std::string& rule) {
    Validator v;
    v.fail("--out", "\"" + dir + "\"", rule);
    v.throw_if_any();
  };
  if (dir.empty()) refuse("must name a folder");
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) refuse("exists and is not a folder");
    const bool empty = fs::is_empty(dir, ec);
    if (!empty && !is_fxsmc_output_dir(dir) && !force) {
      refuse(fmt::format("is a non-empty folder that is not an fxsmc output folder (no {} file); "
                         "choose another folder or pass --force to write into it",
                         kOutputMarker));
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create the output folder {}: {}", dir, ec.message()));
  mark_output_dir(dir);
}

}  // namespace fxsmc
