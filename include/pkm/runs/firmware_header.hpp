#pragma once
/// \file firmware_header.hpp
/// A run file compiled into a firmware image: C++ source with the run's
/// parameters as aggregate initialisers — the controller's robot
/// (prs3::Parameters<double>), the plant's robot as the simulated plant builds
/// it (plant.robot or robot, mismatch factors and payload applied, encoder
/// noise), the controller configuration (control::ControllerConfig: law,
/// gains, estimator, limits, encoder offsets), the trajectory, the start pose,
/// duration and rate, and the plant's seed and end stops. examples/firmware/
/// includes the generated header, so a firmware run and `pkm run` of the same
/// file share every number (docs/firmware.md). `pkm firmware-header` writes
/// it. Setup only: allocates, throws RunSetupError for a run the firmware
/// image cannot reproduce (a linear delta, a CSV trajectory, plant features
/// its RK4 plant does not model).

#include <string>

#include "pkm/runs/run_config.hpp"

namespace pkm::runs {

struct FirmwareHeaderOptions {
  /// Recorded in the header's first comment (how to regenerate it), e.g.
  /// "pkm firmware-header --config config/runs/huang2025-smc.yaml --out …".
  std::string generated_by;
  /// The C++ namespace of the generated constants.
  std::string namespace_name{"pkm_fw_run"};
};

/// The header's text. Every real number is written with 17 significant digits
/// (it reads back as the same double). Deterministic: the same run file gives
/// the same text (no paths beyond the ones in `options`, no time stamps).
std::string firmware_header_source(const RunConfig& config, const FirmwareHeaderOptions& options = {});

}  // namespace pkm::runs
