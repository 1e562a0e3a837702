#pragma once
/// \file status.hpp
/// Status values of the simulation layer (integrators and the simulated
/// plant). Stepping never throws: it returns one of these and leaves the state
/// documented per value.

#include <cstdint>
#include <string_view>

namespace pkm::sim {

enum class [[nodiscard]] SimStatus : std::uint8_t {
  kOk = 0,
  kSliderEndStop,        ///< a slider crossed slider_min/max during the step (IDA root); state valid,
                         ///< the stop is reported, not modelled as an impact
  kNotInitialized,       ///< step before initialize(); nothing done
  kInvalidArgument,      ///< dt ≤ 0 or a non-finite command; nothing done
  kInconsistentStart,    ///< the start pose is unreachable or singular (initialize only)
  kIntegratorError,      ///< IDA returned an error (convergence, error test, residual failure)
  kConstraintViolation,  ///< the loop-closure residual exceeded the plant's bound after the step
  kNonFinite,            ///< the state became NaN/inf
  kKinematicsFailure,    ///< the minimal-coordinate path left the workspace (rod too short, singular)
};

constexpr std::string_view to_string(SimStatus s) {
  switch (s) {
    case SimStatus::kOk: return "ok";
    case SimStatus::kSliderEndStop: return "slider end stop reached";
    case SimStatus::kNotInitialized: return "not initialized";
    case SimStatus::kInvalidArgument: return "invalid argument (dt <= 0 or non-finite command)";
    case SimStatus::kInconsistentStart: return "start pose unreachable or singular";
    case SimStatus::kIntegratorError: return "IDA integrator error";
    case SimStatus::kConstraintViolation: return "loop-closure residual above bound";
    case SimStatus::kNonFinite: return "state became non-finite";
    case SimStatus::kKinematicsFailure: return "kinematics failure (pose left the workspace)";
  }
  return "unknown";
}

/// True when the state after the step can be used (kOk or a reported event).
constexpr bool is_usable(SimStatus s) { return s == SimStatus::kOk || s == SimStatus::kSliderEndStop; }

}  // namespace pkm::sim
