// export: the deployable controller of a sampled-mode configuration as a folder for firmware.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/export.hpp"
#include "interrupt.hpp"

namespace fxsmc::cli {
Command add_export(CLI::App& app) {
  auto config = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto scalar = std::make_shared<std::string>("double");
  auto force = std::make_shared<bool>(false);
  auto joint = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write the deployable controller of a sampled-mode configuration as C/C++ sources for "
      "firmware (docs/deploy.md)");
  sub->add_option("config", *config,
                  "TOML configuration (simulation.controller_mode = "
                  "\"sampled\")")
      ->required();
  sub->add_option("--set", *sets,
                  "Override a key: --set simulation.sample_time=0.002 (TOML value syntax)");
  sub->add_option("--out", *out, "Output folder (fxsmc_ctrl.h, fxsmc_ctrl.cpp, include/, ...)")
      ->required();
  sub->add_option("--scalar", *scalar, "The controller's arithmetic on the target")
      ->check(CLI::IsMember({"double", "float"}))
      ->capture_default_str();
  sub->add_option("--joint", *joint,
                  "The joint of a multi-joint configuration (two-link, urdf) to export: its "
                  "name or number 1..N");
  sub->add_flag("--force", *force,
                "Write into a non-empty folder that is not an fxsmc output folder");
  return {sub, [config, sets, out, scalar, force, joint] {
            const RunConfig cfg = load_config(*config, *sets);
            ExportOptions opt;
            opt.scalar = *scalar == "float" ? ExportScalar::kFloat : ExportScalar::kDouble;
            opt.joint = *joint;
            const ExportResult r = export_controller(cfg, opt);  // refusals before any file
            prepare_output_dir(*out, *force);
            for (const std::string& w : r.warnings)
              std::cerr << "fxsmc: export: warning: " << w << "\n";
            FileSet files;
            for (const ExportFile& f : r.files) files.add(*out + "/" + f.path, f.content);
            files.commit(&cli_stop());
            fmt::print("exported {} ({} arithmetic): {} files in {}\n", cfg.source, *scalar,
                       r.files.size(), *out);
            if (const auto& fc = r.float_check) {
              fmt::print(
                  "  float controller in the closed loop (host simulation): max|du|/max|u| = "
                  "{:.3g}, IAE_e1 {:.6g} (float) / {:.6g} (double), max|e1| after {} s {:.3g} / "
                  "{:.3g} rad{}\n",
                  fc->max_du_rel, fc->iae_e1_float, fc->iae_e1_double, cfg.metrics.steady_from,
                  fc->max_e1_float, fc->max_e1_double,
                  fc->note.empty() ? "" : "; a run stopped early: " + fc->note);
            }
            return 0;
          }};
}
}  // namespace fxsmc::cli
