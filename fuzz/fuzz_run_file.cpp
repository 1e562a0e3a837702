/// \file fuzz_run_file.cpp
/// libFuzzer target: run files (runs::load_run_config_from_string, what
/// runs::load_run_config runs on a file's text). The input is the YAML text,
/// labelled as a file in test/apps/data/ (where the CLI tests' run files and
/// their CSV trajectories are); `robot:` resolves against that directory and
/// config/robots/ as in `pkm run`, and a CSV trajectory's `file:` against
/// test/apps/data/, so the robot files and the CSV reader are reached through
/// the run file too.
///
/// A normal outcome is a configuration or one of the loader's documented
/// errors: runs::RunConfigError, or io::RobotFileError from the robot file it
/// names (run_config.hpp). Anything else escaping is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pkm/io/robot_file.hpp"
#include "pkm/runs/run_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::vector<std::string> robot_dirs{PKM_FUZZ_SOURCE_DIR "/config/robots"};
  try {
    const pkm::runs::RunConfig cfg = pkm::runs::load_run_config_from_string(
        text, PKM_FUZZ_SOURCE_DIR "/test/apps/data/fuzz.yaml", PKM_FUZZ_SOURCE_DIR "/test/apps/data", robot_dirs);
    // What the loader promises about a configuration it returns
    // (runs::run_length_problem, the prefault bound).
    if (!(cfg.duration_s > 0 && std::isfinite(cfg.duration_s))) __builtin_trap();
    if (!(cfg.rate_hz > 0 && std::isfinite(cfg.rate_hz))) __builtin_trap();
    if (!(cfg.duration_s * cfg.rate_hz <= pkm::runs::kMaxRunCycles)) __builtin_trap();
    if (cfg.realtime.prefault_stack_bytes > 4096u * 1024u) __builtin_trap();
  } catch (const pkm::runs::RunConfigError&) {
  } catch (const pkm::io::RobotFileError&) {
  }
  return 0;
}
