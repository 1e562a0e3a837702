#pragma once
/// \file run_config.hpp
/// Run files (config/runs/*.yaml, format in docs/control.md), the first part
/// of the run-assembly layer pkm::runs (run_assembly.hpp): which robot
/// (plant and controller model, with inertial mismatch factors), the
/// controller and its gains, the trajectory, duration, rate, the plant
/// (method ida|ode, encoder noise, disturbance), limits and timing. Setup
/// only: allocates and throws RunConfigError ("<file>:<line>: key '<key>': <reason>").

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pkm/core/types.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/runs/bus_config.hpp"
#include "pkm/runs/config_error.hpp"
#include "pkm/rt/control_loop.hpp"
#include "pkm/rt/cycle_scheduler.hpp"
#include "pkm/rt/linux_runner.hpp"
#include "pkm/sim/end_stop.hpp"

namespace pkm::runs {


/// Multipliers on the plant's inertial parameters relative to its robot file
/// (plant.robot, else the top-level robot; the controller's model always uses
/// the top-level robot file as is).
struct InertiaMismatch {
  double platform_mass{1}, platform_inertia{1}, rod_mass{1}, rod_inertia{1}, slider_mass{1}, rotor_inertia{1};
};

enum class PlantMethod { kIda, kOde };

/// The scalar the controller step computes in (`controller.scalar`): double,
/// or float, the arithmetic of a single-precision MCU (docs/firmware.md).
enum class ControllerScalar : std::uint8_t { kDouble, kFloat };
enum class Disturbance { kNone, kMinh2020 };

struct PlantSection {
  /// plant.robot: the simulated plant's robot (3-PRS), e.g. the nominal file
  /// with a payload and friction the controller does not know; its geometry
  /// and drive units equal the controller's (check_same_geometry). Empty: the
  /// plant is the top-level robot. The mismatch factors apply on top.
  std::optional<io::RobotDescription> robot;
  PlantMethod method{PlantMethod::kIda};
  double encoder_noise_counts{0};  ///< standard deviation, counts
  bool friction{false};
  InertiaMismatch mismatch{};
  Disturbance disturbance{Disturbance::kNone};
  double disturbance_scale{1};
  int substeps{1};                 ///< delta plant: RK4 steps per period
  /// The CAN path modelled in process on the simulated 3-PRS (runs::DrivePathModel):
  bool permille_torque{false};     ///< torque set-points in ‰ of the rated torque (INT16)
  bool feedback_latency{false};    ///< feedback one period old (the TPDO of the previous SYNC)
  /// plant.end_stops: the compliant end stops at the robot's stroke (sim/end_stop.hpp).
  sim::EndStopParameters end_stops{};
  std::uint64_t seed{1};
};

struct RunConfig {
  std::string source_path;
  std::string name;                ///< file stem
  io::RobotDescription robot;
  double duration_s{1};
  double rate_hz{1000};
  Vec3<double> initial_pose{Vec3<double>::Zero()};  ///< (z, α, β) or (x, y, z)
  std::string trajectory_type;     ///< as written
  rt::LoopConfig loop{};
  bool delta_model2{false};        ///< linear delta: controller on Model 2 (default Model 1)
  ControllerScalar controller_scalar{ControllerScalar::kDouble};  ///< controller.scalar
  PlantSection plant{};
  rt::ScheduleConfig schedule{};
  rt::RealtimeOptions realtime{};
  /// Lock-step fault injection (timing.inject_overrun_every): every N-th cycle
  /// overruns into the next slot (rt::SessionOptions::lockstep_overrun_every).
  std::uint32_t inject_overrun_every{0};
  /// The `can:` section (a bus description inline, or the name of a bus file
  /// relative to the run file): the drives `pkm run --plant can` talks to.
  /// Empty: today's three CST drives at nodes 1–3 (default_bus_description);
  /// `--bus FILE` overrides either.
  std::optional<BusDescription> bus;
};

/// The most cycles a run may have (duration × rate): 1e8, 27.8 h at 1 kHz. A
/// longer run is refused at load time, not left to overflow the cycle count
/// (issue #18, defect 4).
inline constexpr double kMaxRunCycles = 1e8;

/// Why a run of `duration_s` at `rate_hz` cannot run (not finite, ≤ 0, more
/// than kMaxRunCycles cycles), or an empty string.
std::string run_length_problem(double duration_s, double rate_hz);

/// Reads a run file; the robot is resolved relative to the run file, then as
/// a name in `robot_dirs` (e.g. config/robots). Throws RunConfigError / io::RobotFileError.
RunConfig load_run_config(const std::string& path, const std::vector<std::string>& robot_dirs = {});

/// Parses run YAML text; `file_label` names it in errors, `base_dir` resolves the robot.
RunConfig load_run_config_from_string(const std::string& yaml_text, const std::string& file_label,
                                      const std::string& base_dir, const std::vector<std::string>& robot_dirs = {});

}  // namespace pkm::runs
