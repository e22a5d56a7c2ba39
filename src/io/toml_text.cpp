#include "toml_text.hpp"

#include <cmath>
#include <sstream>

namespace fxsmc::detail {

std::string toml_text(const toml::node& n) {
  if (n.is_floating_point()) return float_text(n.as_floating_point()->get());
  if (n.is_integer()) return fmt::format("{}", n.as_integer()->get());
  if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
  if (const toml::array* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + toml_text((*a)[i]);
    return s + "]";
  }
  std::ostringstream os;
  n.visit([&os](const auto& v) { os << v; });  // strings: toml++ quotes and escapes
  return os.str();
}

std::optional<double> finite_number(const toml::node* n) {
  if (n == nullptr || !(n->is_integer() || n->is_floating_point())) return std::nullopt;
  const double d = *n->value<double>();
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

}  // namespace fxsmc::detail
