// TOML values as text and as numbers, one way for every file fxsmc reads (private: toml++ is a
// private dependency of the library).
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>

#include "number_text.hpp"

namespace fxsmc::detail {

/// A TOML value as TOML text: what a "key=TEXT" override reads back (io/config.hpp) and how the
/// spec messages show a value. Strings quoted and escaped by toml++, floats as float_text,
/// arrays on one line ("[1, 2.5]"), tables as toml++ writes them.
[[nodiscard]] std::string toml_text(const toml::node& n);

/// A TOML integer or float that is finite, as a double; nullopt for anything else (or none).
[[nodiscard]] std::optional<double> finite_number(const toml::node* n);

}  // namespace fxsmc::detail
