// The master side of the interop test (canopen_peer.py starts it): the pkm
// CANopen master over SocketcandTransport against python canopen LocalNodes.
// usage: pkm_can_interop_master PORT CYCLES. Prints what it checked; exit 0 = pass.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "pkm/can/master.hpp"
#include "pkm/can/socketcand_transport.hpp"

using namespace pkm::can;

namespace {
TimeUs now_us() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return TimeUs(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}
int failures = 0;
void check(bool ok, const char* what) {
  std::printf("%s %s\n", ok ? "  ok  " : "  FAIL", what);
  failures += ok ? 0 : 1;
}
/// Runs an SDO transfer to completion on the real clock (setup-time helper).
SdoStatus finish(SdoClient& sdo, SocketcandTransport& t) {
  Frame f;
  while (sdo.status() == SdoStatus::kBusy) {
    t.wait_readable(5);
    while (t.receive(f, nullptr)) sdo.on_frame(f, now_us());
    sdo.poll(now_us());
  }
  return sdo.status();
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const auto port = static_cast<std::uint16_t>(std::atoi(argv[1]));
  const int cycles = std::atoi(argv[2]);
  auto t = SocketcandTransport::connect("127.0.0.1", port, "can0");

  // SDO services on node 1 before start-up: segmented download + upload, an abort.
  SdoClient sdo(1, t.get(), 500'000);
  std::uint8_t pattern[40], back[64]{};
  for (int i = 0; i < 40; ++i) pattern[i] = static_cast<std::uint8_t>(7 * i + 3);
  sdo.start_download(0x2000, 0, pattern, sizeof pattern, now_us());
  check(finish(sdo, *t) == SdoStatus::kDone, "segmented download of 40 bytes to 0x2000");
  sdo.start_upload(0x2000, 0, back, sizeof back, now_us());
  check(finish(sdo, *t) == SdoStatus::kDone && sdo.size() == 40 && std::equal(pattern, pattern + 40, back),
        "segmented upload of 0x2000 returns the same 40 bytes");
  sdo.start_read(0x5555, 0, now_us());
  check(finish(sdo, *t) == SdoStatus::kAborted && sdo.abort_code() == sdo_abort::kNoObject,
        "read of 0x5555 aborted with 0x06020000");

  MasterConfig config;
  config.sdo_timeout_us = 500'000;
  config.mode_timeout_us = 2'000'000;
  config.enable_timeout_us = 3'000'000;
  config.heartbeat_timeout_ms = 1000;  // python heartbeats on a 2-vCPU box
  config.tpdo_timeout_cycles = 0;      // lock-step below checks every TPDO
  config.stale_limit_cycles = 0;
  CanopenMaster master(config, *t);
  master.start(now_us());
  Frame f;
  // Start-up on the real clock (SDO scripts, NMT start, enabling in lock-step).
  const TimeUs deadline = now_us() + 20'000'000;
  auto lockstep = [&](int k) {
    std::uint32_t before[3];
    for (int i = 0; i < 3; ++i) before[i] = master.feedback(i).tpdos;
    master.transmit(now_us());  // RPDOs + SYNC
    const TimeUs wait_until = now_us() + 200'000;
    bool all = false;
    while (!all && now_us() < wait_until) {
      t->wait_readable(2);
      while (t->receive(f, nullptr)) master.on_frame(f, now_us());
      all = true;
      for (int i = 0; i < 3; ++i) all = all && master.feedback(i).tpdos > before[i];
    }
    (void)k;
    return all;
  };
  while (master.phase() == MasterPhase::kConfiguring && now_us() < deadline) {
    t->wait_readable(2);
    while (t->receive(f, nullptr)) master.on_frame(f, now_us());
    master.poll(now_us());
  }
  while (master.phase() == MasterPhase::kEnabling && now_us() < deadline) {
    master.update(now_us());
    if (master.phase() != MasterPhase::kEnabling) break;
    lockstep(0);
  }
  char text[256];
  format_error(master.error(), text, sizeof text);
  check(master.phase() == MasterPhase::kRunning, master.phase() == MasterPhase::kRunning ? "start-up reached Operation enabled on 3 drives" : text);
  if (master.phase() != MasterPhase::kRunning) return 1;
  check(std::string(master.feedback(0).device_name) == "PySim CiA402 drive v1", "0x1008 read by segmented upload");

  // A TPDO still in flight from start-up (the python peer answers the last
  // enabling SYNCs late on a slow machine) would be counted as the answer to
  // the first SYNC below and shift every later comparison by one SYNC until
  // two TPDOs happen to arrive together (seen 2026-12-17: 33–151 of 6000
  // comparisons one SYNC behind, from k = 0). Drain the bus for 50 ms first.
  for (const TimeUs quiet_until = now_us() + 50'000; now_us() < quiet_until;) {
    t->wait_readable(2);
    while (t->receive(f, nullptr)) master.on_frame(f, now_us());
  }
  // Lock-step cycles: target torque k → torque actual k in the TPDO of the same SYNC.
  int missing = 0, mismatched = 0;
  const TimeUs t0 = now_us();
  for (int k = 0; k < cycles; ++k) {
    master.update(now_us());
    std::int16_t pm[3];
    for (int i = 0; i < 3; ++i) {
      pm[i] = static_cast<std::int16_t>(std::lround(500 * std::sin(0.01 * k + i)));
      master.set_target_torque(i, pm[i]);
    }
    if (!lockstep(k)) ++missing;
    for (int i = 0; i < 3; ++i) {
      const bool mismatch = master.feedback(i).torque_actual_permille != pm[i];
      if (mismatch && mismatched == 0) {
        std::printf("  first mismatch: cycle %d axis %d sent %d, torque actual %d\n", k, i, pm[i],
                    master.feedback(i).torque_actual_permille);
      }
      mismatched += mismatch ? 1 : 0;
    }
    if (master.phase() != MasterPhase::kRunning) break;
  }
  const double per_cycle_ms = (now_us() - t0) / 1000.0 / cycles;
  std::printf("  %d lock-step cycles, %.2f ms per cycle (python peer), %d missing TPDO sets, %d torque mismatches\n",
              cycles, per_cycle_ms, missing, mismatched);
  check(master.phase() == MasterPhase::kRunning, "still running after the cycles (no fault, no heartbeat loss)");
  check(missing == 0, "every SYNC answered by 3 TPDOs");
  check(mismatched == 0, "torque actual equals the target sent at the same SYNC");
  bool hb = true;
  for (int i = 0; i < 3; ++i) hb = hb && master.feedback(i).nmt_state == 0x05;
  check(hb, "heartbeats report Operational (0x05) for all drives");
  master.request_quick_stop(now_us());
  for (int k = 0; k < 5; ++k) {
    master.update(now_us());
    lockstep(k);
  }
  bool qsa = true;
  for (int i = 0; i < 3; ++i) qsa = qsa && master.state(i) == Cia402State::kQuickStopActive;
  check(qsa, "quick stop: all drives in Quick stop active (0x605A = 6)");
  return failures == 0 ? 0 : 1;
}
