// Loading of the optional back-end modules (core/module.hpp).
#include "fxsmc/core/module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#ifndef FXSMC_MODULE_DIR_BUILD
#define FXSMC_MODULE_DIR_BUILD ""
#endif
#ifndef FXSMC_MODULE_DIR_INSTALL
#define FXSMC_MODULE_DIR_INSTALL ""
#endif
#ifndef FXSMC_LIBDIR
#define FXSMC_LIBDIR "lib"
#endif

namespace fxsmc::detail {
namespace {

namespace fs = std::filesystem;

/// The folder of the binary (executable or shared object) this function was linked into.
fs::path own_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&own_folder), &info) == 0 || info.dli_fname == nullptr)
    return {};
  std::error_code ec;
  const fs::path p = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path(info.dli_fname).parent_path() : p.parent_path();
}

std::vector<fs::path> search_path() {
  std::vector<fs::path> dirs;
  // $FXSMC_MODULE_DIR, when set, is the only place (a deployment, or a test, says where).
  if (const char* env = std::getenv("FXSMC_MODULE_DIR"); env != nullptr && *env != '\0') {
    dirs.emplace_back(env);
    return dirs;
  }
  if (const fs::path own = own_folder(); !own.empty()) {
    dirs.push_back(own);
    dirs.push_back(own.parent_path() / FXSMC_LIBDIR / "fxsmc");
  }
  for (const char* d : {FXSMC_MODULE_DIR_BUILD, FXSMC_MODULE_DIR_INSTALL}) {
    if (*d != '\0') dirs.emplace_back(d);
  }
  return dirs;
}

struct Loaded {
  void* handle{nullptr};
  std::string error;
};

}  // namespace

std::string find_module(std::string_view name, std::string& looked) {
  const std::string file = std::string(name) + ".so";
  looked.clear();
  for (const fs::path& d : search_path()) {
    looked += (looked.empty() ? "" : ", ") + d.string();
    std::error_code ec;
    if (fs::is_regular_file(d / file, ec)) return (d / file).string();
  }
  return {};
}

void* module_symbol(std::string_view name, std::string_view symbol, std::string& error) {
  static std::mutex m;
  static std::map<std::string, Loaded, std::less<>> modules;
  const std::lock_guard<std::mutex> lock(m);
  auto it = modules.find(name);
  if (it == modules.end()) {
    Loaded l;
    std::string looked;
    const std::string p = find_module(name, looked);
    if (p.empty()) {
      l.error = "fxsmc's module " + std::string(name) + ".so was not found (looked in: " + looked +
                "; FXSMC_MODULE_DIR names the folder to use)";
    } else {
      // RTLD_LOCAL: the module's libraries stay out of the global scope; RTLD_NODELETE: never
      // unloaded (objects it made may outlive any handle).
      l.handle = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
      if (l.handle == nullptr) {
        const char* why = dlerror();
        l.error = "could not load " + p + ": " + (why != nullptr ? why : "unknown error");
      }
    }
    it = modules.emplace(std::string(name), std::move(l)).first;
  }
  if (it->second.handle == nullptr) {
    error = it->second.error;
    return nullptr;
  }
  void* s = dlsym(it->second.handle, std::string(symbol).c_str());
  if (s == nullptr) {
    error = "fxsmc's module " + std::string(name) + ".so has no " + std::string(symbol) +
            " (built by another version of fxsmc?)";
  }
  return s;
}

}  // namespace fxsmc::detail
