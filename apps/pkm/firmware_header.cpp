/// \file firmware_header.cpp
/// `pkm firmware-header`: a run file as the C++ header a firmware image
/// compiles in (pkm::runs::firmware_header_source; examples/firmware/,
/// docs/firmware.md).

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "pkm/io/output_file.hpp"
#include "pkm/runs/firmware_header.hpp"
#include "pkm/runs/run_config.hpp"

namespace pkm::app {

namespace {
struct FirmwareHeaderArgs {
  std::string config;
  std::string out;
  std::string name_space{"pkm_fw_run"};
};
}  // namespace

Command add_firmware_header_command(CLI::App& pkm) {
  auto args = std::make_shared<FirmwareHeaderArgs>();
  CLI::App* app = pkm.add_subcommand(
      "firmware-header", "C++ header of a run file's parameters for a firmware image (examples/firmware/)");
  app->add_option("--config", args->config, "run file (docs/control.md)")->required()->check(CLI::ExistingFile);
  app->add_option("--out", args->out, "header to write (stdout when omitted or -)");
  app->add_option("--namespace", args->name_space, "C++ namespace of the constants (default pkm_fw_run)");
  return {app, [args]() {
            if (!args->out.empty() && args->out != "-") check_output_path("--out", args->out, true);
            const runs::RunConfig cfg = runs::load_run_config(args->config, shipped_robot_dirs());
            runs::FirmwareHeaderOptions options;
            options.generated_by = "`pkm firmware-header --config " + args->config + "`";
            options.namespace_name = args->name_space;
            const std::string text = runs::firmware_header_source(cfg, options);
            if (args->out.empty() || args->out == "-") {
              std::cout << text;
              std::cout.flush();
              return std::cout ? kExitOk : kExitUsage;
            }
            try {
              io::write_file_replacing(args->out, text);  // whole or not at all
            } catch (const std::runtime_error& e) {
              throw UsageError(e.what());
            }
            return kExitOk;
          }};
}

}  // namespace pkm::app
