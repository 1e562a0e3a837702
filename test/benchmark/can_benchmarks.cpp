// CANopen master benchmarks: the frame codecs, one master cycle for three
// drives (drain 3 TPDOs → supervisor → 402 steppers → 3 RPDOs + SYNC), and one
// CanDrives cycle per mode (the same plus the force → set-point conversion:
// ‰ in CST, through the inner-loop model in CSP/CSV), the drives answering
// in-process (their time is not measured).
#include <benchmark/benchmark.h>

#include <array>

#include "pkm/can/can_drives.hpp"
#include "pkm/can/loopback.hpp"
#include "pkm/can/master.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "pkm/can/socketcand_codec.hpp"

namespace {

using namespace pkm::can;

void BM_CanFrameCodec(benchmark::State& state) {
  Frame f = make_frame(0x181, 8);
  f.data = {0x37, 0x02, 0x10, 0x27, 0x00, 0x00, 0xF4, 0x01};
  char buf[socketcand::kMaxMessage];
  for (auto _ : state) {
    // CiA 402 TPDO decode + encode, then the socketcand line both ways.
    const std::uint16_t sw = get_u16(&f.data[0]);
    const auto pos = static_cast<std::int32_t>(get_u32(&f.data[2]));
    benchmark::DoNotOptimize(decode_statusword(sw));
    put_u32(&f.data[2], static_cast<std::uint32_t>(pos + 1));
    const std::size_t n = socketcand::format_frame(f, 1'234'567, buf);
    std::string_view inner;
    socketcand::next_message(buf, buf + n, inner);
    const socketcand::Message m = socketcand::parse(inner);
    benchmark::DoNotOptimize(m.frame);
  }
}
BENCHMARK(BM_CanFrameCodec);

void BM_CanMasterCycle3Drives(benchmark::State& state) {
  LoopbackBus<2, 512> bus;
  MasterConfig config;
  CanopenMaster master(config, bus.endpoint(0));
  std::array<SimulatedDrive, 3> drives;
  for (int i = 0; i < 3; ++i) {
    drives[i] = SimulatedDrive(static_cast<std::uint8_t>(i + 1), &bus.endpoint(1));
    drives[i].start(0);
  }
  Frame f;
  while (bus.endpoint(0).receive(f, nullptr)) {}
  master.start(0);
  TimeUs now = 0;
  auto drives_side = [&] {
    while (bus.endpoint(1).receive(f, nullptr))
      for (auto& d : drives) d.on_frame(f, now);
    for (auto& d : drives) d.poll(now);
  };
  for (int k = 0; k < 2000 && master.phase() != MasterPhase::kRunning; ++k) {
    now += 1000;
    while (bus.endpoint(0).receive(f, nullptr)) master.on_frame(f, now);
    master.poll(now);
    drives_side();
  }
  if (master.phase() != MasterPhase::kRunning) {
    state.SkipWithError("start-up failed");
    return;
  }
  std::int16_t pm = 0;
  for (auto _ : state) {
    now += 1000;
    while (bus.endpoint(0).receive(f, nullptr)) master.on_frame(f, now);
    master.update(now);
    for (int i = 0; i < 3; ++i) master.set_target_torque(i, pm);
    master.transmit(now);
    pm = static_cast<std::int16_t>((pm + 1) % 500);
    state.PauseTiming();
    drives_side();
    state.ResumeTiming();
  }
  if (master.phase() != MasterPhase::kRunning) state.SkipWithError("left running");
}
BENCHMARK(BM_CanMasterCycle3Drives);

/// read_sensors + write_forces of CanDrives, the mode (0x6060 value) as the argument.
void BM_CanDrivesCycle3Drives(benchmark::State& state) {
  const auto mode = static_cast<DriveMode>(state.range(0));
  LoopbackBus<2, 512> bus;
  MasterConfig config;
  for (int i = 0; i < 3; ++i) {
    config.drives[i].node_id = static_cast<std::uint8_t>(11 + i);
    config.drives[i].mode = mode;
  }
  const DriveUnits units{pkm::ActuatorParameters<double>{}};
  InnerLoopModel loop;
  loop.kp_N_per_m = 2e5;
  loop.kv_N_s_per_m = 500;
  CanDrives drives(config, bus.endpoint(0), {units, units, units}, {loop, loop, loop});
  std::array<SimulatedDrive, 3> sim;
  for (int i = 0; i < 3; ++i) {
    sim[i] = SimulatedDrive(config.drives[i].node_id, &bus.endpoint(1));
    sim[i].start(0);
  }
  Frame f;
  while (bus.endpoint(0).receive(f, nullptr)) {}
  TimeUs now = 0;
  std::int32_t raw = 100'000;
  auto drives_side = [&] {
    raw += 37;
    for (auto& d : sim) d.set_position_counts(raw);
    while (bus.endpoint(1).receive(f, nullptr))
      for (auto& d : sim) d.on_frame(f, now);
    for (auto& d : sim) d.poll(now);
  };
  DriveSensors sensors;
  drives.start(0);
  const pkm::Vec3<double> zero = pkm::Vec3<double>::Zero();
  for (int k = 0; k < 2000 && drives.master().phase() != MasterPhase::kRunning; ++k) {
    now += 1000;
    drives.read_sensors(now, sensors);
    drives.write_forces(zero, now);
    drives_side();
  }
  if (drives.master().phase() != MasterPhase::kRunning) {
    state.SkipWithError("start-up failed");
    return;
  }
  pkm::Vec3<double> F(10, -5, 3);
  for (auto _ : state) {
    now += 1000;
    drives.read_sensors(now, sensors);
    drives.write_forces(F, now);
    F[0] = -F[0];
    state.PauseTiming();
    drives_side();
    state.ResumeTiming();
  }
  if (drives.master().phase() != MasterPhase::kRunning) state.SkipWithError("left running");
}
BENCHMARK(BM_CanDrivesCycle3Drives)->Arg(10)->Arg(8)->Arg(9)->ArgName("mode");

}  // namespace
