// timeseries.mat: the CSV's columns as named double column vectors in a MAT v5 file (libmatio),
// readable by MATLAB load() and scipy.io.loadmat. Written to a temporary name and renamed.
#include <fmt/format.h>
#include <matio.h>
#include <unistd.h>
#include <fstream>
#include <sstream>

#include <array>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "fxsmc/io/output.hpp"

namespace fxsmc {
namespace {

void write_var(mat_t* mat, const std::string& name, std::vector<double>& data,
               const std::string& file) {
  std::array<std::size_t, 2> dims = {data.size(), 1};
  matvar_t* v = Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims.data(), data.data(),
                              MAT_F_DONT_COPY_DATA);
  if (v == nullptr)
    throw std::runtime_error(fmt::format("matio: cannot create variable {} for {}", name, file));
  const int rc = Mat_VarWrite(mat, v, MAT_COMPRESSION_ZLIB);
  Mat_VarFree(v);
  if (rc != 0)
    throw std::runtime_error(fmt::format("matio: cannot write variable {} to {}", name, file));
}

}  // namespace

void write_timeseries_mat(const std::string& path, const std::vector<Signals>& log, int decimation,
                          bool oracle) {
  const auto& cols = timeseries_columns();
  const auto step = static_cast<std::size_t>(decimation);
  const std::size_t n = log.empty() ? 0 : (log.size() - 1) / step + 1;
  const std::string tmp = fmt::format("{}.tmp-{}", path, static_cast<long>(::getpid()));
  mat_t* mat = Mat_CreateVer(
      tmp.c_str(), "fxsmc timeseries (one column vector per timeseries.csv column)", MAT_FT_MAT5);
  if (mat == nullptr) throw std::runtime_error("cannot create " + tmp);
  try {
    std::vector<double> col(n);
    for (std::size_t c = 0; c < cols.size(); ++c) {
      for (std::size_t k = 0; k < n; ++k) col[k] = log[k * step].*kSignalColumns[c].member;
      write_var(mat, cols[c], col, path);
    }
    if (oracle) {  // the same label the CSV carries as its ORACLE_DIAGNOSTIC column
      std::vector<double> flag(n, 1.0);
      write_var(mat, "ORACLE_DIAGNOSTIC", flag, path);
    }
  } catch (...) {
    Mat_Close(mat);
    std::remove(tmp.c_str());
    throw;
  }
  if (Mat_Close(mat) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("error while closing " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot rename {} to {}: {}", tmp, path, ec.message()));
  }
}

std::string timeseries_mat_bytes(const std::vector<Signals>& log, int decimation, bool oracle) {
  namespace fs = std::filesystem;
  const fs::path tmp =
      fs::temp_directory_path() / fmt::format("fxsmc-mat-{}-{}.mat", static_cast<long>(::getpid()),
                                              static_cast<const void*>(&log));
  write_timeseries_mat(tmp.string(), log, decimation, oracle);
  std::ifstream in(tmp, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  std::error_code ec;
  fs::remove(tmp, ec);
  if (!in && !in.eof()) throw std::runtime_error("cannot read back " + tmp.string());
  return ss.str();
}

}  // namespace fxsmc
