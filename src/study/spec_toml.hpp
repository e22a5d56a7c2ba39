// The TOML of a study spec (sweep, settle, tune), parsed once the same way (private: toml++ is a
// private dependency of the library).
#pragma once

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fxsmc/core/error.hpp"

namespace fxsmc::detail {

/// The spec's table; a syntax error throws ConfigError `(syntax) = "line L, column C" is not
/// valid TOML: ...` in `name`.
inline toml::table parse_spec_toml(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    Validator v;
    v.fail("(syntax)", fmt::format("line {}, column {}", b.line, b.column),
           fmt::format("is not valid TOML: {}", e.description()));
    v.set_where(name);
    v.throw_if_any();
  }
  return {};
}

/// A spec table's values by dotted key ("gains.a[0]" stays one key: toml++ quotes it), in the
/// order the spec writes them (toml++ iterates tables in key order). `leaf` says which nested
/// tables are values (a sweep's `{ from = ... }` range, a tune's `{ low, high }` bounds), not
/// nesting.
using SpecLeaves = std::vector<std::pair<std::string, const toml::node*>>;
inline void spec_leaves_into(const toml::table& t, const std::string& prefix,
                             const std::function<bool(const toml::table&)>& leaf, SpecLeaves& out) {
  for (const auto& [k, n] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (n.is_table() && !leaf(*n.as_table())) {
      spec_leaves_into(*n.as_table(), key, leaf, out);
    } else {
      out.emplace_back(key, &n);
    }
  }
}
inline SpecLeaves spec_leaves(const toml::table& t,
                              const std::function<bool(const toml::table&)>& leaf) {
  SpecLeaves out;
  spec_leaves_into(t, "", leaf, out);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto& x = a.second->source().begin;
    const auto& y = b.second->source().begin;
    return x.line != y.line ? x.line < y.line : x.column < y.column;
  });
  return out;
}

}  // namespace fxsmc::detail
