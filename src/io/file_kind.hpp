// The kind of a TOML file fxsmc reads (a run configuration, a sweep, settle or tune spec),
// decided in one place from its top-level keys, and the one message for a file given to the
// wrong command (private: toml++ is a private dependency of the library).
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace fxsmc::detail {

enum class FileKind { kRunConfig, kSweepSpec, kSettleSpec, kTuneSpec, kUnknown };

/// The kind whose top-level keys hold the most of the file's top-level keys; kUnknown when none
/// holds any, or two hold as many. A run configuration's are the schema's sections and keys
/// (is_run_config_name, io/schema.hpp); each spec's are listed once, in file_kind.cpp.
[[nodiscard]] FileKind file_kind(const toml::table& root);

/// True when `key` is a top-level key of a spec of kind k (a sweep, settle or tune spec).
[[nodiscard]] bool is_spec_key(FileKind k, std::string_view key);

/// The rule for another top-level key in a spec of kind k: "is not a sweep spec key (base, set,
/// seed, runs, hf_share, [grid], [random])".
[[nodiscard]] std::string not_a_spec_key(FileKind k);

/// Throws ConfigError when `root` is recognisably another kind of file than `expected`, one
/// violation: "NAME: (file) = (keys base, grid) is a sweep spec, not a run configuration: run it
/// with `fxsmc sweep NAME --out DIR` (docs/sweeps.md)".
void require_file_kind(const toml::table& root, FileKind expected, const std::string& name);

}  // namespace fxsmc::detail
