/// @file
/// Errors for user input (validation) and the collected list of violations.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace fxsmc {

/// One rule broken by one key: "gains.p[0] = 100 must be odd".
struct Violation {
  std::string key;
  std::string value;
  std::string rule;
  std::string where;  ///< file (or other source) the key came from; may be empty
  [[nodiscard]] std::string message() const {
    return (where.empty() ? std::string() : where + ": ") + key + " = " + value + " " + rule;
  }
};

/// Thrown when input breaks one or more rules. what() lists every violation, one per line.
class ConfigError : public std::invalid_argument {
 public:
  explicit ConfigError(std::vector<Violation> v);
  [[nodiscard]] const std::vector<Violation>& violations() const noexcept { return violations_; }

 private:
  std::vector<Violation> violations_;
};

/// Collects violations and throws them all at once (one message per violation).
class Validator {
 public:
  void fail(std::string key, std::string value, std::string rule);
  void require(bool ok, const std::string& key, double value, const std::string& rule);
  void require_int(bool ok, const std::string& key, long long value, const std::string& rule);
  void throw_if_any() const;
  /// Sets the source named in every later and earlier message.
  void set_where(const std::string& w);
  [[nodiscard]] const std::vector<Violation>& violations() const noexcept { return v_; }
  [[nodiscard]] bool empty() const noexcept { return v_.empty(); }

 private:
  std::vector<Violation> v_;
  std::string where_;
};

/// Formats a double the way the messages print it (shortest round-trip form).
[[nodiscard]] std::string format_value(double v);

}  // namespace fxsmc
