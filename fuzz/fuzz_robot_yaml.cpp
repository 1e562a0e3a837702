/// \file fuzz_robot_yaml.cpp
/// libFuzzer target: robot files (io::load_robot_from_string, the parser that
/// io::load_robot runs on a file's text). The input is the YAML text; it is
/// labelled as a file in config/robots/, so `urdf: huang2025.urdf` reaches the
/// shipped URDF and the URDF route is fuzzed through the YAML too.
///
/// A normal outcome is a robot or io::RobotFileError (the loader's documented
/// error). Anything else escaping — another exception, a crash, a sanitizer
/// report, a hang — is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "pkm/io/robot_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const pkm::io::RobotDescription robot =
        pkm::io::load_robot_from_string(text, PKM_FUZZ_SOURCE_DIR "/config/robots/fuzz.yaml");
    // A robot that loads has a name and a known mechanism.
    if (robot.name != "fuzz") __builtin_trap();
  } catch (const pkm::io::RobotFileError& e) {
    // Every error names the file it came from (the YAML or its URDF).
    if (e.file().empty()) __builtin_trap();
  }
  return 0;
}
