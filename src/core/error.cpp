#include "fxsmc/core/error.hpp"

#include <fmt/format.h>

#include <utility>

namespace fxsmc {
namespace {
std::string join(const std::vector<Violation>& v) {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += '\n';
    s += x.message();
  }
  return s;
}
}  // namespace

ConfigError::ConfigError(std::vector<Violation> v)
    : std::invalid_argument(join(v)), violations_(std::move(v)) {}

void Validator::fail(std::string key, std::string value, std::string rule) {
  v_.push_back({std::move(key), std::move(value), std::move(rule), where_});
}

void Validator::require(bool ok, const std::string& key, double value, const std::string& rule) {
  if (!ok) fail(key, format_value(value), rule);
}

void Validator::require_int(bool ok, const std::string& key, long long value,
                            const std::string& rule) {
  if (!ok) fail(key, std::to_string(value), rule);
}

void Validator::set_where(const std::string& w) {
  for (auto& x : v_) x.where = w;
  where_ = w;
}

void Validator::throw_if_any() const {
  if (!v_.empty()) throw ConfigError(v_);
}

std::string format_value(double v) { return fmt::format("{}", v); }

}  // namespace fxsmc
