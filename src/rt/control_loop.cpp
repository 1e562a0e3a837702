/// \file control_loop.cpp
#include "pkm/rt/control_loop.hpp"

namespace pkm::rt {

std::string_view to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kJointPid: return "joint_pid";
    case ControllerKind::kComputedTorque: return "computed_torque";
    case ControllerKind::kSlidingMode: return "sliding_mode";
    case ControllerKind::kDecoupling: return "decoupling";
  }
  return "unknown";
}

std::string_view stop_reason_name(std::uint16_t bit) {
  switch (bit) {
    case kStopNone: return "none";
    case kStopNonFiniteInput: return "non-finite sensor value";
    case kStopNonFiniteOutput: return "non-finite controller output";
    case kStopEstimator: return "state estimator (forward kinematics) failed";
    case kStopWatchdog: return "watchdog: loop stalled";
    case kStopOverrun: return "overrun (policy stop)";
    case kStopPlant: return "plant fault";
    case kStopRequested: return "stop requested";
    default: return "several reasons";
  }
}

}  // namespace pkm::rt
