#include "file_kind.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/schema.hpp"

namespace fxsmc::detail {
namespace {

/// One kind of file: what it is called, the command that runs it, its page, and (a spec) its
/// top-level keys as the messages list them, a table in brackets.
struct KindInfo {
  FileKind kind;
  std::string_view name, command, doc;
  std::vector<std::string_view> keys;
};

const std::array<KindInfo, 4>& kinds() {
  static const std::array<KindInfo, 4> k = {{
      {FileKind::kRunConfig, "run configuration", "simulate", "docs/config.md", {}},
      {FileKind::kSweepSpec,
       "sweep spec",
       "sweep",
       "docs/sweeps.md",
       {"base", "set", "seed", "runs", "hf_share", "[grid]", "[random]"}},
      {FileKind::kSettleSpec,
       "settle spec",
       "settle",
       "docs/fixed-time.md",
       {"methods", "set", "e1", "e2_ratio", "observer"}},
      {FileKind::kTuneSpec,
       "tune spec",
       "tune",
       "docs/tuning.md",
       {"base", "seed", "[optimizer]", "[parameters]", "[[scenario]]", "[objectives]",
        "[constraints]"}},
  }};
  return k;
}

const KindInfo& info(FileKind k) {
  return *std::find_if(kinds().begin(), kinds().end(),
                       [k](const KindInfo& i) { return i.kind == k; });
}

std::string_view bare(std::string_view shown) {
  while (!shown.empty() && shown.front() == '[') shown.remove_prefix(1);
  while (!shown.empty() && shown.back() == ']') shown.remove_suffix(1);
  return shown;
}

bool has_key(const KindInfo& i, std::string_view key) {
  if (i.kind == FileKind::kRunConfig) return is_run_config_name(key);
  return std::any_of(i.keys.begin(), i.keys.end(),
                     [key](std::string_view k) { return bare(k) == key; });
}

}  // namespace

FileKind file_kind(const toml::table& root) {
  FileKind best = FileKind::kUnknown;
  std::size_t most = 0;
  bool tie = false;
  for (const KindInfo& i : kinds()) {
    const auto n = static_cast<std::size_t>(std::count_if(
        root.begin(), root.end(), [&](const auto& kv) { return has_key(i, kv.first.str()); }));
    if (n > most) {
      best = i.kind;
      most = n;
      tie = false;
    } else if (n == most && n > 0) {
      tie = true;
    }
  }
  return tie ? FileKind::kUnknown : best;
}

bool is_spec_key(FileKind k, std::string_view key) { return has_key(info(k), key); }

std::string not_a_spec_key(FileKind k) {
  const KindInfo& i = info(k);
  std::string list;
  for (const std::string_view s : i.keys) list += fmt::format("{}{}", list.empty() ? "" : ", ", s);
  return fmt::format("is not a {} key ({})", i.name, list);
}

void require_file_kind(const toml::table& root, FileKind expected, const std::string& name) {
  const FileKind found = file_kind(root);
  if (found == FileKind::kUnknown || found == expected) return;
  const KindInfo& is = info(found);
  // The keys that tell, in the order the file writes them.
  std::vector<std::pair<toml::source_position, std::string_view>> keys;
  for (const auto& [k, n] : root) {
    if (has_key(is, k.str())) keys.emplace_back(n.source().begin, k.str());
  }
  std::stable_sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    return a.first.line != b.first.line ? a.first.line < b.first.line
                                        : a.first.column < b.first.column;
  });
  std::string list;
  for (const auto& [_, k] : keys) list += fmt::format("{}{}", list.empty() ? "" : ", ", k);
  Validator v;
  v.fail("(file)", "(keys " + list + ")",
         fmt::format("is a {}, not a {}: run it with `fxsmc {} {} --out DIR` ({})", is.name,
                     info(expected).name, is.command, name, is.doc));
  v.set_where(name);
  v.throw_if_any();
}

}  // namespace fxsmc::detail
