#pragma once
/// \file bus_config.hpp
/// Bus descriptions (config/buses/*.yaml; format in docs/canopen.md §Bus
/// description): what a machine's CAN bus differs in, as data — the link,
/// bitrate, master node id and heartbeats, and per slider drive its node id,
/// mode of operation (CST, CSP, CSV), PDO mapping, encoder (counts per
/// revolution, direction, absolute with a stored offset or incremental with
/// CiA 402 homing), rated torque, the limits written to the drive (0x6072,
/// 0x607D, 0x6080), the model of its inner loop (CSP/CSV, can/inner_loop.hpp),
/// extra start-up SDO writes, and optionally its EDS/DCF file, against which
/// every mapped object and every start-up write is checked
/// (can/eds.hpp). Everything is validated when the file is read, before
/// anything is sent: field ranges, the mapping per mode, and the bus load
/// (can::validate). A run file names one in its `can:` key (or holds it
/// inline); `pkm run --bus FILE` and `pkm drive-sim --bus FILE` read one.
/// Setup only: allocates and throws RunConfigError ("<file>:<line>: key
/// '<key>': <reason>").

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "pkm/can/inner_loop.hpp"
#include "pkm/can/master_config.hpp"
#include "pkm/can/units.hpp"
#include "pkm/core/actuator.hpp"

namespace pkm::runs {

/// What a bus description is read against: the robot's actuator block (the
/// default drive units), the loop's force limit (0x6072 `auto`) and period
/// (the SYNC period; 0: no loop to match — `pkm drive-sim` —, the file's
/// `sync_period_us` or 1000 µs).
struct BusContext {
  ActuatorParameters<double> actuator{};
  double force_max_N{std::numeric_limits<double>::infinity()};
  std::uint32_t cycle_us{1000};
};

enum class EncoderKind : std::uint8_t {
  kAbsolute,     ///< the counts at power-on are the slider height: h = offset + d · counts · lead / cpr
  kIncremental,  ///< the counts start anywhere: CiA 402 homing establishes the offset
};

/// One slider's drive, beyond what the master sends (can::DriveConfig).
struct BusAxis {
  int line{0};                       ///< the axis entry in the file, for messages
  can::DriveUnits units{};           ///< encoder, direction, rated torque, offset, 0x6072
  can::InnerLoopModel inner_loop{};  ///< CSP/CSV: the drive's own loop as the master models it
  EncoderKind encoder{EncoderKind::kAbsolute};
  double home_height_m{0};           ///< homing: the slider height at the home position (switch or rest)
  std::string eds_path;              ///< the EDS/DCF it was checked against (resolved), or empty
};

/// The start-up check of the first positions (runs/can_rig.hpp): the heights
/// must be an assembled pose of the robot within this of the run's initial pose.
struct StartupPolicy {
  double max_position_error_m{0.002};
  double max_angle_error_rad{0.02};
};

struct BusDescription {
  std::string source;         ///< the file it was read from ("" for the built-in default)
  std::string url;            ///< the link, or empty (then `--can URL`)
  can::MasterConfig master{}; ///< drives[i] drives slider i (the file may list them in any order)
  std::array<BusAxis, 3> axes{};
  StartupPolicy startup{};

  /// Any axis homes at start-up.
  bool homes() const {
    for (int i = 0; i < 3; ++i)
      if (master.drives[i].homing.method != 0) return true;
    return false;
  }
};

/// Today's bus without a file (and what config/buses/drive-sim.yaml
/// spells out): nodes 1–3 on sliders 0–2, CST, the robot's drive units, 0x6072
/// just above the force limit, absolute encoders with offset 0.
BusDescription default_bus_description(const BusContext& context);

/// Reads a bus file; an `eds:` path is relative to the file. Throws RunConfigError.
BusDescription load_bus_description(const std::string& path, const BusContext& context);

/// Parses bus YAML text; `label` names it in errors, `base_dir` resolves `eds:`.
BusDescription parse_bus_description(const std::string& yaml_text, const std::string& label,
                                     const std::string& base_dir, const BusContext& context);

}  // namespace pkm::runs
