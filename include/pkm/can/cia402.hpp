#pragma once
/// \file cia402.hpp
/// CiA 402 (IEC 61800-7-201) drive state machine, master side: statusword
/// 0x6041 decode, the controlword 0x6040 commands, and a non-blocking stepper
/// that is called once per cycle with the latest statusword and returns the
/// controlword to send. It never waits: a transition that does not happen in
/// its time budget is reported (status kTimeout + the state it is stuck in).
///
/// Decode masks/values: python canopen profiles/p402.py State402.SW_MASK and
/// ros2_canopen canopen_402_driver/src/state.cpp (docs/canopen.md §402).

#include <cstdint>
#include <string_view>

#include "pkm/can/frame.hpp"

namespace pkm::can {

enum class Cia402State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,  ///< no statusword received yet, or a bit pattern outside the table
};

constexpr std::string_view to_string(Cia402State s) {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn: return "Not ready to switch on";
    case Cia402State::kSwitchOnDisabled: return "Switch on disabled";
    case Cia402State::kReadyToSwitchOn: return "Ready to switch on";
    case Cia402State::kSwitchedOn: return "Switched on";
    case Cia402State::kOperationEnabled: return "Operation enabled";
    case Cia402State::kQuickStopActive: return "Quick stop active";
    case Cia402State::kFaultReactionActive: return "Fault reaction active";
    case Cia402State::kFault: return "Fault";
    case Cia402State::kUnknown: return "unknown";
  }
  return "unknown";
}

/// Statusword 0x6041 → state (CiA 402 table; mask 0x4F for the states with
/// bit 5 "quick stop" don't-care, mask 0x6F for the others).
constexpr Cia402State decode_statusword(std::uint16_t sw) {
  switch (sw & 0x4F) {
    case 0x00: return Cia402State::kNotReadyToSwitchOn;
    case 0x40: return Cia402State::kSwitchOnDisabled;
    case 0x08: return Cia402State::kFault;
    case 0x0F: return Cia402State::kFaultReactionActive;
    default: break;
  }
  switch (sw & 0x6F) {
    case 0x21: return Cia402State::kReadyToSwitchOn;
    case 0x23: return Cia402State::kSwitchedOn;
    case 0x27: return Cia402State::kOperationEnabled;
    case 0x07: return Cia402State::kQuickStopActive;
    default: break;
  }
  return Cia402State::kUnknown;
}

/// Controlword 0x6040 commands (bits 0 switch on, 1 enable voltage,
/// 2 quick stop (active low), 3 enable operation, 7 fault reset).
namespace controlword {
inline constexpr std::uint16_t kShutdown = 0x0006;         ///< transitions 2, 6, 8
inline constexpr std::uint16_t kSwitchOn = 0x0007;         ///< 3 (also 5: disable operation)
inline constexpr std::uint16_t kEnableOperation = 0x000F;  ///< 4, 16
inline constexpr std::uint16_t kDisableVoltage = 0x0000;   ///< 7, 9, 10, 12 (torque off)
inline constexpr std::uint16_t kQuickStop = 0x0002;        ///< 7, 10, 11
inline constexpr std::uint16_t kFaultReset = 0x0080;       ///< 15, on a 0→1 edge of bit 7
}  // namespace controlword

/// What the master wants an axis to do.
enum class Cia402Target : std::uint8_t {
  kDisableVoltage,    ///< torque off: Switch on disabled
  kQuickStop,         ///< stop on the quick-stop ramp (0x605A decides the end state)
  kOperationEnabled,  ///< the torque loop runs; resets a fault (edge over two cycles)
};

enum class [[nodiscard]] Cia402StepStatus : std::uint8_t {
  kInProgress,  ///< still moving towards the target
  kReached,     ///< the drive is in the target state
  kTimeout,     ///< no progress for longer than the budget: see stuck_state()
  kFault,       ///< the drive is in Fault and the target does not reset it
};

/// One axis. Call step() every cycle; it returns the controlword to send.
class Cia402Stepper {
 public:
  /// `transition_budget_us`: time allowed in one state before kTimeout while
  /// the target is not reached; `fault_resets`: fault-reset attempts allowed
  /// for one kOperationEnabled request.
  explicit Cia402Stepper(TimeUs transition_budget_us = 500'000, int fault_resets = 1)
      : budget_us_(transition_budget_us), fault_resets_allowed_(fault_resets) {}

  /// A new target; restarts the budget and the fault-reset allowance.
  void set_target(Cia402Target target, TimeUs now) {
    if (target == target_ && has_target_) return;
    target_ = target;
    has_target_ = true;
    since_us_ = now;
    fault_resets_left_ = fault_resets_allowed_;
    reset_phase_ = 0;
    status_ = Cia402StepStatus::kInProgress;
  }

  /// `statusword` is the latest 0x6041 (from the TPDO); returns 0x6040.
  std::uint16_t step(std::uint16_t statusword, TimeUs now) {
    const Cia402State s = decode_statusword(statusword);
    if (s != state_) {
      state_ = s;
      since_us_ = now;
    }
    std::uint16_t cw = controlword::kDisableVoltage;
    bool reached = false;
    switch (target_) {
      case Cia402Target::kDisableVoltage:
        reached = s == Cia402State::kSwitchOnDisabled || s == Cia402State::kNotReadyToSwitchOn ||
                  s == Cia402State::kFault;
        cw = controlword::kDisableVoltage;
        break;
      case Cia402Target::kQuickStop:
        reached = s == Cia402State::kQuickStopActive || s == Cia402State::kSwitchOnDisabled ||
                  s == Cia402State::kNotReadyToSwitchOn || s == Cia402State::kFault;
        // From Operation enabled/QSA: Quick stop (11); from the others the
        // drive produces no torque, so Disable voltage (7, 10) is the same.
        cw = (s == Cia402State::kOperationEnabled || s == Cia402State::kQuickStopActive)
                 ? controlword::kQuickStop
                 : controlword::kDisableVoltage;
        break;
      case Cia402Target::kOperationEnabled:
        cw = enable_step(s, now, reached);
        break;
    }
    if (reached) {
      status_ = Cia402StepStatus::kReached;
    } else if (status_ != Cia402StepStatus::kFault) {
      status_ = (now - since_us_ > budget_us_) ? Cia402StepStatus::kTimeout
                                               : Cia402StepStatus::kInProgress;
    }
    controlword_ = cw;
    return cw;
  }

  Cia402State state() const { return state_; }
  Cia402Target target() const { return target_; }
  Cia402StepStatus status() const { return status_; }
  /// The state the drive sits in when status() is kTimeout.
  Cia402State stuck_state() const { return state_; }
  std::uint16_t last_controlword() const { return controlword_; }

 private:
  std::uint16_t enable_step(Cia402State s, TimeUs now, bool& reached) {
    using namespace controlword;
    // kFault means the drive is in Fault now: once it has left Fault (reset by
    // someone else, or a statusword that had it wrong), the status follows
    // the new state instead of staying kFault while the stepper enables.
    if (s != Cia402State::kFault && status_ == Cia402StepStatus::kFault) status_ = Cia402StepStatus::kInProgress;
    switch (s) {
      case Cia402State::kFault:
        // Fault reset needs a 0→1 edge of bit 7: one cycle with bit 7 clear,
        // then bit 7 set until the drive leaves Fault (transition 15).
        if (fault_resets_left_ <= 0 && reset_phase_ == 0) {
          status_ = Cia402StepStatus::kFault;
          return kDisableVoltage;
        }
        if (reset_phase_ == 0) {
          reset_phase_ = 1;
          --fault_resets_left_;
          return kDisableVoltage;
        }
        reset_phase_ = 2;
        return kFaultReset;
      case Cia402State::kOperationEnabled:
        reached = true;
        reset_phase_ = 0;
        return kEnableOperation;
      case Cia402State::kSwitchedOn: reset_phase_ = 0; return kEnableOperation;  // 4
      case Cia402State::kReadyToSwitchOn: reset_phase_ = 0; return kSwitchOn;     // 3
      case Cia402State::kSwitchOnDisabled: reset_phase_ = 0; return kShutdown;    // 2
      case Cia402State::kQuickStopActive: return kDisableVoltage;                 // 12, then 2-3-4
      case Cia402State::kFaultReactionActive:                                     // 14 is automatic
      case Cia402State::kNotReadyToSwitchOn:                                      // 1 is automatic
      case Cia402State::kUnknown: break;
    }
    (void)now;
    return kDisableVoltage;
  }

  TimeUs budget_us_;
  int fault_resets_allowed_;
  int fault_resets_left_{0};
  int reset_phase_{0};
  bool has_target_{false};
  Cia402Target target_{Cia402Target::kDisableVoltage};
  Cia402State state_{Cia402State::kUnknown};
  Cia402StepStatus status_{Cia402StepStatus::kInProgress};
  TimeUs since_us_{0};
  std::uint16_t controlword_{0};
};

}  // namespace pkm::can
