/// \file fuzz_urdf.cpp
/// libFuzzer target: the URDF route of a robot description
/// (io::read_prs3_urdf on URDF text: TinyXML for <loop_joint> and
/// <transmission>, urdfdom for the tree, then the 3-PRS convention checks).
///
/// A normal outcome is parameters or io::RobotFileError. On an error the
/// parameters passed in must be left as they were (urdf.hpp).

#include <console_bridge/console.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "pkm/io/robot_file.hpp"
#include "pkm/io/urdf.hpp"

namespace {

pkm::prs3::Parameters<double> g_start{};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // urdfdom reports through console_bridge on stderr; thousands of lines a
  // second would slow the fuzzer down and bury its own report.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  // Start from a real robot, as the YAML route does (the URDF leaves actuator,
  // limits and chart as given).
  g_start = pkm::io::load_robot(PKM_FUZZ_SOURCE_DIR "/config/robots/huang2025.yaml").prs3;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pkm::prs3::Parameters<double> parameters = g_start;
  pkm::io::UrdfReadInfo info;
  try {
    pkm::io::read_prs3_urdf(text, "fuzz.urdf", parameters, info);
  } catch (const pkm::io::RobotFileError& e) {
    if (e.file() != "fuzz.urdf") __builtin_trap();
    // Untouched on error: the values a URDF carries are still the start's.
    if (parameters.base_radius_m != g_start.base_radius_m || parameters.rod_length_m != g_start.rod_length_m ||
        parameters.slider_mass_kg != g_start.slider_mass_kg || parameters.rod.mass_kg != g_start.rod.mass_kg ||
        parameters.platform.mass_kg != g_start.platform.mass_kg)
      __builtin_trap();
  }
  return 0;
}
