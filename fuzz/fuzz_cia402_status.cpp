/// \file fuzz_cia402_status.cpp
/// libFuzzer target: CiA 402 statusword decoding and the master-side stepper
/// (can::decode_statusword, can::Cia402Stepper::step) on a sequence of
/// statuswords as a drive (or a corrupted TPDO) might report them, with
/// target changes and time steps chosen by the input.
///
/// Decoding and stepping return values and never throw. Checked, as safety
/// properties of the controlword the master would send: only the commands of
/// the CiA 402 table come out; Enable operation only from Switched on or
/// Operation enabled; a fault reset only while the drive is in Fault; towards
/// kDisableVoltage always Disable voltage; towards kQuickStop never a command
/// that enables the drive; kReached only in a state that is the target; and
/// decode_statusword is a function of the bits its masks look at.

#include <cstddef>
#include <cstdint>

#include "pkm/can/cia402.hpp"

namespace {

using namespace pkm::can;

/// Reads the input front to back; zeros when it runs out.
struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  bool empty() const { return n == 0; }
  std::uint8_t next() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
};

bool is_command(std::uint16_t cw) {
  using namespace controlword;
  return cw == kShutdown || cw == kSwitchOn || cw == kEnableOperation || cw == kDisableVoltage ||
         cw == kQuickStop || cw == kFaultReset;
}

bool reached_target(Cia402Target target, Cia402State s) {
  switch (target) {
    case Cia402Target::kDisableVoltage:
      return s == Cia402State::kSwitchOnDisabled || s == Cia402State::kNotReadyToSwitchOn || s == Cia402State::kFault;
    case Cia402Target::kQuickStop:
      return s == Cia402State::kQuickStopActive || s == Cia402State::kSwitchOnDisabled ||
             s == Cia402State::kNotReadyToSwitchOn || s == Cia402State::kFault;
    case Cia402Target::kOperationEnabled: return s == Cia402State::kOperationEnabled;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  const TimeUs budget = 1000 * (1 + in.next());
  Cia402Stepper stepper(budget, in.next() % 4);
  TimeUs now = 0;
  while (!in.empty()) {
    const std::uint8_t op = in.next();
    const std::uint16_t sw = static_cast<std::uint16_t>(in.next() | (in.next() << 8));
    now += (op & 0x0F) * 1000;  // 0…15 ms per cycle: some steps run out of budget
    if (op & 0x30) stepper.set_target(static_cast<Cia402Target>(((op >> 4) & 0x03) % 3), now);

    const Cia402State s = decode_statusword(sw);
    if (static_cast<std::uint8_t>(s) > static_cast<std::uint8_t>(Cia402State::kUnknown)) __builtin_trap();
    if (to_string(s).empty()) __builtin_trap();
    // Only bits 0–3, 5, 6 decide the state (the masks 0x4F and 0x6F).
    if (decode_statusword(static_cast<std::uint16_t>(sw & 0x6F)) != s) __builtin_trap();

    const std::uint16_t cw = stepper.step(sw, now);
    if (cw != stepper.last_controlword() || stepper.state() != s) __builtin_trap();
    if (!is_command(cw)) __builtin_trap();
    if (cw == controlword::kEnableOperation && s != Cia402State::kSwitchedOn && s != Cia402State::kOperationEnabled)
      __builtin_trap();
    if (cw == controlword::kFaultReset && s != Cia402State::kFault) __builtin_trap();
    switch (stepper.target()) {
      case Cia402Target::kDisableVoltage:
        if (cw != controlword::kDisableVoltage) __builtin_trap();
        break;
      case Cia402Target::kQuickStop:
        if (cw != controlword::kQuickStop && cw != controlword::kDisableVoltage) __builtin_trap();
        break;
      case Cia402Target::kOperationEnabled: break;
    }
    const Cia402StepStatus status = stepper.status();
    if (status == Cia402StepStatus::kReached && !reached_target(stepper.target(), s)) __builtin_trap();
    if (status == Cia402StepStatus::kFault &&
        (stepper.target() != Cia402Target::kOperationEnabled || s != Cia402State::kFault))
      __builtin_trap();
  }
  return 0;
}
