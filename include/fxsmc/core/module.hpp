/// @file
/// fxsmc's optional back-ends, built as modules and loaded on first use (docs/design.md,
/// "Modules"): fxsmc_urdf.so (DART, plant.model = "urdf") and fxsmc_pagmo.so (pagmo2,
/// `fxsmc tune`). A process that never reads a URDF or tunes does not load DART, pagmo or their
/// ~60 libraries, which cost ~70 ms of start-up per process (measured, docs/design.md).
///
/// A module is looked for in $FXSMC_MODULE_DIR alone when that is set; otherwise, in this order,
/// beside the binary that holds fxsmc's code (the executable, or the Python extension), in
/// ../<libdir>/fxsmc from there, in this build's lib/fxsmc, in the install prefix's
/// <libdir>/fxsmc. A module is built with the
/// library (same compiler, same ABI version) and is never unloaded.
#pragma once

#include <string>
#include <string_view>

namespace fxsmc::detail {

/// The file of module `name` ("fxsmc_urdf" -> .../fxsmc_urdf.so) on the search path, without
/// loading it; "" when there is none (`looked` then lists the folders searched).
[[nodiscard]] std::string find_module(std::string_view name, std::string& looked);

/// The address of `symbol` in module `name` ("fxsmc_urdf"), loading the module on first use
/// (thread-safe). nullptr when it cannot be found or loaded; `error` then says where it looked and
/// what failed.
[[nodiscard]] void* module_symbol(std::string_view name, std::string_view symbol,
                                  std::string& error);

}  // namespace fxsmc::detail
