// Tests for pkm/can/cia402.hpp: the statusword decode against a decode
// written independently from the bit definitions, and the stepper against
// the drive-side state machine of SimulatedDrive (a separate implementation).
#include "pkm/can/cia402.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "pkm/can/loopback.hpp"
#include "pkm/can/simulated_drive.hpp"

namespace pkm::can {
namespace {

// Decode from the bit meanings (CiA 402 §6.3.2): rtso=0, so=1, oe=2, f=3,
// ve=4 (ignored), qs=5, sod=6.
Cia402State decode_from_bits(std::uint16_t sw) {
  const bool rtso = sw & 1, so = sw & 2, oe = sw & 4, f = sw & 8, qs = sw & 32, sod = sw & 64;
  if (!sod && !f && !oe && !so && !rtso) return Cia402State::kNotReadyToSwitchOn;
  if (sod && !f && !oe && !so && !rtso) return Cia402State::kSwitchOnDisabled;
  if (!sod && f && !oe && !so && !rtso) return Cia402State::kFault;
  if (!sod && f && oe && so && rtso) return Cia402State::kFaultReactionActive;
  if (!sod && !f && qs && !oe && !so && rtso) return Cia402State::kReadyToSwitchOn;
  if (!sod && !f && qs && !oe && so && rtso) return Cia402State::kSwitchedOn;
  if (!sod && !f && qs && oe && so && rtso) return Cia402State::kOperationEnabled;
  if (!sod && !f && !qs && oe && so && rtso) return Cia402State::kQuickStopActive;
  return Cia402State::kUnknown;
}

TEST(Cia402Decode, AgreesWithTheBitDefinitionsForEveryStatusword) {
  for (std::uint32_t sw = 0; sw <= 0xFFFF; ++sw) {
    ASSERT_EQ(decode_statusword(static_cast<std::uint16_t>(sw)), decode_from_bits(static_cast<std::uint16_t>(sw)))
        << "statusword 0x" << std::hex << sw;
  }
}

TEST(Cia402Decode, TypicalDriveWords) {
  EXPECT_EQ(decode_statusword(0x0250), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(decode_statusword(0x0221), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0223), Cia402State::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0237), Cia402State::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x0217), Cia402State::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x0208), Cia402State::kFault);
  EXPECT_EQ(decode_statusword(0x021F), Cia402State::kFaultReactionActive);
}

// One drive on a loopback bus, driven by SDO-free direct calls: the stepper's
// controlword goes into the drive as if by RPDO, then a SYNC applies it.
struct Bench {
  LoopbackBus<2> bus;
  SimulatedDrive drive{1, &bus.endpoint(1)};
  Cia402Stepper stepper{10'000, 1};
  TimeUs now{0};
  std::vector<std::uint16_t> words;

  Bench() {
    drive.start(0);
    Frame nmt = make_frame(0x000, 2);
    nmt.data[0] = 0x01;
    drive.on_frame(nmt, 0);
    // Map RPDO {0x6040} through SDO-free writes is not possible: use the
    // CANopen path below instead.
  }
  void cycle() {
    now += 1000;
    const std::uint16_t cw = stepper.step(drive.statusword(), now);
    words.push_back(cw);
    // Apply as an SDO write of 0x6040 would (expedited, immediate).
    Frame f = make_frame(0x601, 8);
    f.data[0] = 0x2B;
    put_u16(&f.data[1], 0x6040);
    f.data[3] = 0;
    put_u16(&f.data[4], cw);
    drive.on_frame(f, now);
    Frame sync = make_frame(0x080, 0);
    drive.on_frame(sync, now);  // automatic transitions (FRA → Fault)
  }
};

TEST(Cia402Stepper, EnablesThroughShutdownSwitchOnEnableOperation) {
  Bench b;
  b.stepper.set_target(Cia402Target::kOperationEnabled, 0);
  for (int k = 0; k < 10 && b.stepper.status() != Cia402StepStatus::kReached; ++k) b.cycle();
  EXPECT_EQ(b.stepper.status(), Cia402StepStatus::kReached);
  EXPECT_EQ(b.drive.state(), Cia402State::kOperationEnabled);
  ASSERT_GE(b.words.size(), 3u);
  EXPECT_EQ(b.words[0], controlword::kShutdown);
  EXPECT_EQ(b.words[1], controlword::kSwitchOn);
  EXPECT_EQ(b.words[2], controlword::kEnableOperation);
}

TEST(Cia402Stepper, QuickStopFromOperationEnabledSendsQuickStop) {
  Bench b;
  b.stepper.set_target(Cia402Target::kOperationEnabled, 0);
  for (int k = 0; k < 10; ++k) b.cycle();
  ASSERT_EQ(b.drive.state(), Cia402State::kOperationEnabled);
  b.stepper.set_target(Cia402Target::kQuickStop, b.now);
  b.words.clear();
  b.cycle();
  EXPECT_EQ(b.words[0], controlword::kQuickStop);
  // 0x605A default 2 in the simulated drive: QSA ends in Switch on disabled.
  for (int k = 0; k < 3; ++k) b.cycle();
  EXPECT_EQ(b.stepper.status(), Cia402StepStatus::kReached);
  EXPECT_NE(b.drive.state(), Cia402State::kOperationEnabled);
}

TEST(Cia402Stepper, FaultResetIsARisingEdgeOverTwoCycles) {
  Bench b;
  b.stepper.set_target(Cia402Target::kOperationEnabled, 0);
  for (int k = 0; k < 10; ++k) b.cycle();
  b.drive.inject_fault(0x2310);
  b.cycle();  // FRA → Fault on the SYNC
  ASSERT_EQ(b.drive.state(), Cia402State::kFault);
  b.stepper.set_target(Cia402Target::kDisableVoltage, b.now);
  b.cycle();
  b.stepper.set_target(Cia402Target::kOperationEnabled, b.now);
  b.words.clear();
  for (int k = 0; k < 10 && b.stepper.status() != Cia402StepStatus::kReached; ++k) b.cycle();
  ASSERT_GE(b.words.size(), 5u);
  EXPECT_EQ(b.words[0] & 0x80, 0);  // bit 7 low first …
  EXPECT_EQ(b.words[1], controlword::kFaultReset);  // … then high: the edge
  EXPECT_EQ(b.words[2], controlword::kShutdown);
  EXPECT_EQ(b.stepper.status(), Cia402StepStatus::kReached);
}

// fuzz_cia402_status found the stepper reporting kFault (no fault reset left)
// after the drive had left Fault, while it sent Enable operation from
// Switched on: kFault is the drive in Fault now, so the status follows the drive.
TEST(Cia402Stepper, FaultStatusEndsWhenTheDriveLeavesFault) {
  Cia402Stepper stepper(500'000, /*fault_resets=*/0);
  stepper.set_target(Cia402Target::kOperationEnabled, 0);
  EXPECT_EQ(stepper.step(0x0008, 1000), controlword::kDisableVoltage);  // Fault, no reset allowed
  ASSERT_EQ(stepper.status(), Cia402StepStatus::kFault);
  EXPECT_EQ(stepper.step(0x0033, 2000), controlword::kEnableOperation);  // Switched on (reset elsewhere)
  EXPECT_EQ(stepper.state(), Cia402State::kSwitchedOn);
  EXPECT_EQ(stepper.status(), Cia402StepStatus::kInProgress);
  EXPECT_EQ(stepper.step(0x0037, 3000), controlword::kEnableOperation);
  EXPECT_EQ(stepper.status(), Cia402StepStatus::kReached);
  EXPECT_EQ(stepper.step(0x0008, 4000), controlword::kDisableVoltage);  // a new fault: reported again
  EXPECT_EQ(stepper.status(), Cia402StepStatus::kFault);
}

TEST(Cia402Stepper, PersistentFaultEndsInFaultStatusNotAnEndlessLoop) {
  Bench b;
  b.drive.inject_fault(0x3210, /*persistent=*/true);
  b.cycle();
  b.stepper.set_target(Cia402Target::kOperationEnabled, b.now);
  for (int k = 0; k < 10; ++k) b.cycle();
  EXPECT_EQ(b.drive.state(), Cia402State::kFault);
  // One reset attempt allowed: afterwards the stepper reports, it does not retry forever.
  int edges = 0;
  for (std::size_t k = 1; k < b.words.size(); ++k)
    edges += (b.words[k] & 0x80) && !(b.words[k - 1] & 0x80);
  EXPECT_EQ(edges, 1);
  for (int k = 0; k < 20; ++k) b.cycle();
  EXPECT_EQ(b.stepper.status(), Cia402StepStatus::kTimeout);
}

TEST(Cia402Stepper, StuckTransitionTimesOutWithTheState) {
  Bench b;
  SimulatedDriveOptions o;
  o.ignore_switch_on = true;
  b.drive.set_options(o);
  b.stepper.set_target(Cia402Target::kOperationEnabled, b.now);
  for (int k = 0; k < 9; ++k) b.cycle();
  EXPECT_EQ(b.stepper.status(), Cia402StepStatus::kInProgress);  // 10 ms budget not yet used up
  for (int k = 0; k < 5; ++k) b.cycle();
  EXPECT_EQ(b.stepper.status(), Cia402StepStatus::kTimeout);
  EXPECT_EQ(b.stepper.stuck_state(), Cia402State::kReadyToSwitchOn);
}

}  // namespace
}  // namespace pkm::can
