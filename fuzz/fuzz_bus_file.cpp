/// \file fuzz_bus_file.cpp
/// libFuzzer target: bus descriptions (runs::parse_bus_description, what
/// runs::load_bus_description runs on a file's text; docs/canopen.md §Bus
/// description). The input is the YAML text, labelled as a file in
/// config/buses/, so an `eds:` key reaches the shipped EDS files (and the EDS
/// reader) through it.
///
/// A normal outcome is a description or the loader's documented error,
/// runs::RunConfigError. What it promises about a description it returns —
/// the master's own validate() passes, three distinct sliders with distinct
/// node ids, CSP/CSV axes with a usable inner-loop model — is checked too;
/// anything else escaping is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "pkm/runs/bus_config.hpp"
#include "pkm/runs/config_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pkm::runs::BusContext context;
  context.force_max_N = 1000;
  try {
    const pkm::runs::BusDescription b = pkm::runs::parse_bus_description(
        text, PKM_FUZZ_SOURCE_DIR "/config/buses/fuzz.yaml", PKM_FUZZ_SOURCE_DIR "/config/buses", context);
    if (!pkm::can::validate(b.master).ok) __builtin_trap();
    for (int i = 0; i < 3; ++i) {
      const pkm::can::DriveConfig& d = b.master.drives[i];
      for (int k = 0; k < i; ++k)
        if (b.master.drives[k].node_id == d.node_id) __builtin_trap();
      const pkm::can::InnerLoopModel& m = b.axes[i].inner_loop;
      if (d.mode == pkm::can::DriveMode::kCsp && !(m.kp_N_per_m > 0 && std::isfinite(m.kp_N_per_m))) __builtin_trap();
      if (d.mode == pkm::can::DriveMode::kCsv && !(m.kv_N_s_per_m > 0 && std::isfinite(m.kv_N_s_per_m))) __builtin_trap();
      if (!(b.axes[i].units.metres_per_count() > 0)) __builtin_trap();
    }
  } catch (const pkm::runs::RunConfigError&) {
  }
  return 0;
}
