#pragma once
/// \file status.hpp
/// Status values returned by real-time calls. Hot-path functions never throw;
/// they return one of these and leave their outputs in a documented state.

#include <cstdint>
#include <string_view>

namespace pkm {

enum class [[nodiscard]] KinematicsStatus : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,      ///< an input was NaN or infinite; outputs untouched
  kRodTooShort,         ///< the rod cannot span the horizontal distance (pose unreachable)
  kActuationSingular,   ///< a rod is (nearly) perpendicular to its column: ∂h/∂q unbounded
  kConstraintSingular,  ///< the plane constraints cannot fix the parasitic motion
  kNotConverged,        ///< forward kinematics did not reach tolerance in the iteration bound
};

constexpr std::string_view to_string(KinematicsStatus s) {
  switch (s) {
    case KinematicsStatus::kOk: return "ok";
    case KinematicsStatus::kNonFiniteInput: return "non-finite input";
    case KinematicsStatus::kRodTooShort: return "rod too short for this pose (unreachable)";
    case KinematicsStatus::kActuationSingular: return "actuation singularity (rod perpendicular to column)";
    case KinematicsStatus::kConstraintSingular: return "constraint singularity";
    case KinematicsStatus::kNotConverged: return "forward kinematics did not converge";
  }
  return "unknown";
}

}  // namespace pkm
