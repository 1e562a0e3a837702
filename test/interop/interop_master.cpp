// The master side of the interop test (canopen_peer.py starts it): the pkm
// CANopen master over SocketcandTransport against python canopen LocalNodes.
// usage: pkm_can_interop_master PORT CYCLES [--mode cst|csp|csv] [--nodes 1,2,3]
//                               [--homing METHOD] [--expect-refusal NODE]
// Prints what it checked, and one line "sent NODE SYNC TARGET" per axis and
// lock-step cycle (the peer compares them with the targets its drives
// applied at that SYNC); exit 0 = pass.
//
// Per cycle it checks the TPDO of the same SYNC against the peer's stated
// inner loop (canopen_peer.py docstring), with x, v the peer's 0x6064, 0x606C
// before the SYNC and clamp = ±0x6072:
//   CST  0x6077 = target
//   CSP  0x6064 = target, 0x6077 = clamp(target − x)
//   CSV  0x6077 = clamp(floor((target − v) / 16)), 0x6064 = x0 + floor(Σ target / 1000)
// --expect-refusal NODE: the start-up must fail on NODE's 0x6502 (kModeNotSupported).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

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
void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "  ok  " : "  FAIL", what.c_str());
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
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
std::int32_t clamp(std::int64_t v, std::int64_t lim) { return static_cast<std::int32_t>(std::clamp(v, -lim, lim)); }

struct Args {
  std::uint16_t port{0};
  int cycles{0};
  DriveMode mode{DriveMode::kCst};
  std::vector<int> nodes{1, 2, 3};
  int homing{0};
  int expect_refusal{0};
};
bool parse(int argc, char** argv, Args& a) {
  if (argc < 3) return false;
  a.port = static_cast<std::uint16_t>(std::atoi(argv[1]));
  a.cycles = std::atoi(argv[2]);
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--mode") {
      if (value == "cst") a.mode = DriveMode::kCst;
      else if (value == "csp") a.mode = DriveMode::kCsp;
      else if (value == "csv") a.mode = DriveMode::kCsv;
      else return false;
    } else if (key == "--nodes") {
      a.nodes.clear();
      std::size_t start = 0;
      while (start <= value.size()) {
        const std::size_t comma = std::min(value.find(',', start), value.size());
        const std::string item = value.substr(start, comma - start);
        char* end = nullptr;
        const long id = std::strtol(item.c_str(), &end, 0);
        if (item.empty() || *end != '\0' || id < 1 || id > 127) return false;
        a.nodes.push_back(static_cast<int>(id));
        start = comma + 1;
      }
    } else if (key == "--homing") {
      a.homing = std::atoi(value.c_str());
    } else if (key == "--expect-refusal") {
      a.expect_refusal = std::atoi(value.c_str());
    } else {
      return false;
    }
  }
  return !a.nodes.empty() && static_cast<int>(a.nodes.size()) <= kMaxDrives;
}

/// The home offset of axis i (0x607C): beyond 24 bits and negative, so a truncated 0x6064 shows.
std::int32_t home_offset(int i) { return -20'000'000 - 1'000'003 * i; }

/// The known set-point of axis i at lock-step cycle k, in the units of the mode (integers only).
std::int32_t target_of(DriveMode mode, int i, int k, int cycles, std::int32_t x0) {
  const int period = 200, phase = k % period, up = phase < period / 2 ? phase : period - phase;  // 0..100..0
  switch (mode) {
    case DriveMode::kCst: return static_cast<std::int16_t>(std::lround(500 * std::sin(0.01 * k + i)));
    case DriveMode::kCsp:  // a triangle of ±37·(i+1) counts per cycle, a 5000-count step half-way (torque clamps)
      return x0 + 37 * (i + 1) * up + k % 5 + (k >= cycles / 2 ? 5000 : 0);
    case DriveMode::kCsv:  // ±200 000·(i+1) counts/s, 4000·(i+1) counts/s per cycle (beyond 16 bits)
      return 4000 * (i + 1) * (up - period / 4) + 3 * (k % 7);
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) {
    std::fprintf(stderr, "usage: %s PORT CYCLES [--mode cst|csp|csv] [--nodes 1,2,3] [--homing METHOD] "
                         "[--expect-refusal NODE]\n", argv[0]);
    return 2;
  }
  const int n = static_cast<int>(args.nodes.size());
  const int cycles = args.cycles;
  const DriveMode mode = args.mode;
  const std::string mode_text(to_string(mode));
  auto t = SocketcandTransport::connect("127.0.0.1", args.port, "can0");

  // SDO services on the first node before start-up: segmented download + upload, an abort.
  SdoClient sdo(static_cast<std::uint8_t>(args.nodes[0]), t.get(), 500'000);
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
  config.drive_count = n;
  for (int i = 0; i < n; ++i) {
    DriveConfig& d = config.drives[i];
    d.node_id = static_cast<std::uint8_t>(args.nodes[i]);
    d.mode = mode;
    if (args.homing != 0) {
      d.homing.method = static_cast<std::int8_t>(args.homing);
      d.homing.home_offset_counts = home_offset(i);
      d.homing.timeout_us = 3'000'000;
    }
  }
  const ConfigCheck valid = validate(config);
  check(valid.ok, valid.ok ? "configuration valid (" + mode_text + ", default PDO mappings)" : valid.message);
  if (!valid.ok) return 1;
  CanopenMaster master(config, *t);
  master.start(now_us());
  Frame f;
  // Start-up on the real clock (SDO scripts, NMT start, enabling in lock-step).
  const TimeUs deadline = now_us() + 20'000'000;
  auto lockstep = [&]() {
    std::uint32_t before[kMaxDrives];
    for (int i = 0; i < n; ++i) before[i] = master.feedback(i).tpdos;
    master.transmit(now_us());  // RPDOs + SYNC
    const TimeUs wait_until = now_us() + 200'000;
    bool all = false;
    while (!all && now_us() < wait_until) {
      t->wait_readable(2);
      while (t->receive(f, nullptr)) master.on_frame(f, now_us());
      all = true;
      for (int i = 0; i < n; ++i) all = all && master.feedback(i).tpdos > before[i];
    }
    return all;
  };
  while (master.phase() == MasterPhase::kConfiguring && now_us() < deadline) {
    t->wait_readable(2);
    while (t->receive(f, nullptr)) master.on_frame(f, now_us());
    master.poll(now_us());
  }
  char text[256];
  format_error(master.error(), text, sizeof text);

  if (args.expect_refusal != 0) {
    // The refusal: NODE's 0x6502 lacks the mode → the start-up stops before NMT start.
    const int axis = static_cast<int>(std::find(args.nodes.begin(), args.nodes.end(), args.expect_refusal) -
                                      args.nodes.begin());
    const MasterError& e = master.error();
    const std::uint32_t bit = supported_mode_bit(static_cast<std::int8_t>(mode));
    std::printf("  start-up error: %s\n", text);
    check(master.phase() == MasterPhase::kStartupFailed, "start-up failed (phase '" +
                                                             std::string(to_string(master.phase())) + "')");
    check(e.code == MasterErrorCode::kModeNotSupported && e.axis == axis && e.node_id == args.expect_refusal,
          "error kModeNotSupported on axis " + std::to_string(axis) + " (node " +
              std::to_string(args.expect_refusal) + ")");
    check(e.index == 0x6502 && (e.value & bit) == 0 && e.abort_code == static_cast<std::uint32_t>(mode),
          "the error holds 0x6502 = its value without the " + mode_text + " bit, and the mode");
    char want[200];
    std::snprintf(want, sizeof want,
                  "axis %d (node %d): mode of operation not supported by the drive: 0x6502 = 0x%08X lacks bit %d "
                  "(%s, 0x6060 = %d)",
                  axis, args.expect_refusal, e.value, static_cast<int>(mode) - 1,
                  mode_name(static_cast<std::int8_t>(mode)), static_cast<int>(mode));
    check(std::string(text) == want, std::string("format_error names the node and 0x6502: \"") + want + "\"");
    check(master.feedback(axis).supported_modes == e.value, "feedback.supported_modes = 0x6502 as read");
    check(master.counters().syncs == 0, "no SYNC sent (the drives stay pre-operational)");
    return failures == 0 ? 0 : 1;
  }

  while (master.phase() == MasterPhase::kEnabling && now_us() < deadline) {
    master.update(now_us());
    if (master.phase() != MasterPhase::kEnabling) break;
    lockstep();
  }
  format_error(master.error(), text, sizeof text);
  const bool running = master.phase() == MasterPhase::kRunning;
  check(running, running ? "start-up reached Operation enabled on " + std::to_string(n) + " drives in " + mode_text +
                               (args.homing ? " after homing method " + std::to_string(args.homing) : "")
                         : std::string(text));
  if (!running) return 1;
  check(std::string(master.feedback(0).device_name) == "PySim CiA402 drive v1", "0x1008 read by segmented upload");
  bool modes_read = true;
  for (int i = 0; i < n; ++i)
    modes_read = modes_read && (master.feedback(i).supported_modes & supported_mode_bit(static_cast<std::int8_t>(mode)));
  check(modes_read, "0x6502 read at start-up has the " + mode_text + " bit on every drive");

  // A TPDO still in flight from start-up (the python peer answers the last
  // enabling SYNCs late on a slow machine) would be counted as the answer to
  // the first SYNC below and shift every later comparison by one SYNC until
  // two TPDOs happen to arrive together (seen 2026-12-17: 33–151 of 6000
  // comparisons one SYNC behind, from k = 0). Drain the bus for 50 ms first.
  for (const TimeUs quiet_until = now_us() + 50'000; now_us() < quiet_until;) {
    t->wait_readable(2);
    while (t->receive(f, nullptr)) master.on_frame(f, now_us());
  }
  // 0x6061 by SDO once running (the application's SDO client; frames go through the master).
  bool display = true;
  for (int i = 0; i < n; ++i) {
    SdoClient& s = master.sdo(i);
    s.start_read(0x6061, 0, now_us());
    while (s.status() == SdoStatus::kBusy) {
      t->wait_readable(2);
      while (t->receive(f, nullptr)) master.on_frame(f, now_us());
      s.poll(now_us());
    }
    display = display && s.status() == SdoStatus::kDone &&
              static_cast<std::int8_t>(s.value() & 0xFF) == static_cast<std::int8_t>(mode);
  }
  check(display, "0x6061 (SDO) shows mode " + std::to_string(int(mode)) + " (" + mode_text + ") on every drive");

  std::vector<std::int32_t> x0(n), last_x(n);
  std::vector<std::int64_t> last_v(n, 0), sum(n, 0);
  bool homed = true;
  for (int i = 0; i < n; ++i) {
    x0[i] = last_x[i] = master.feedback(i).position_counts;
    homed = homed && x0[i] == home_offset(i);
  }
  if (args.homing != 0) check(homed, "0x6064 = 0x607C (home offset, e.g. " + std::to_string(home_offset(0)) +
                                         ") after homing on the current position");
  const std::int64_t lim = 1000;  // 0x6072 (DriveConfig default)

  // Lock-step cycles: the set-point of cycle k → the TPDO of the same SYNC (file comment).
  int missing = 0, torque_bad = 0, position_bad = 0;
  const TimeUs t0 = now_us();
  std::vector<std::int32_t> sent(n);
  for (int k = 0; k < cycles; ++k) {
    master.update(now_us());
    for (int i = 0; i < n; ++i) {
      sent[i] = target_of(mode, i, k, cycles, x0[i]);
      master.set_target(i, sent[i]);
    }
    if (!lockstep()) ++missing;
    const std::uint64_t sync = master.counters().syncs;
    for (int i = 0; i < n; ++i) {
      std::printf("sent %d %llu %d\n", args.nodes[i], static_cast<unsigned long long>(sync), sent[i]);
      const AxisFeedback& fb = master.feedback(i);
      std::int32_t want_torque = 0, want_position = fb.position_counts;
      switch (mode) {
        case DriveMode::kCst: want_torque = sent[i]; break;
        case DriveMode::kCsp:
          want_torque = clamp(std::int64_t{sent[i]} - last_x[i], lim);
          want_position = last_x[i] = sent[i];
          break;
        case DriveMode::kCsv:
          want_torque = clamp(floor_div(sent[i] - last_v[i], 16), lim);
          last_v[i] = sent[i];
          sum[i] += sent[i];
          want_position = static_cast<std::int32_t>(x0[i] + floor_div(sum[i], 1000));
          break;
      }
      const bool tb = fb.torque_actual_permille != want_torque, pb = fb.position_counts != want_position;
      if ((tb || pb) && torque_bad + position_bad == 0)
        std::printf("  first mismatch: cycle %d axis %d sent %d: torque actual %d (expected %d), position %d "
                    "(expected %d)\n", k, i, sent[i], fb.torque_actual_permille, want_torque, fb.position_counts,
                    want_position);
      torque_bad += tb ? 1 : 0;
      position_bad += pb ? 1 : 0;
    }
    if (master.phase() != MasterPhase::kRunning) break;
  }
  const double per_cycle_ms = (now_us() - t0) / 1000.0 / std::max(cycles, 1);
  std::printf("  %d lock-step cycles, %.2f ms per cycle (python peer), %d missing TPDO sets, %d torque and %d "
              "position mismatches\n", cycles, per_cycle_ms, missing, torque_bad, position_bad);
  check(master.phase() == MasterPhase::kRunning, "still running after the cycles (no fault, no heartbeat loss)");
  check(missing == 0, "every SYNC answered by " + std::to_string(n) + " TPDOs");
  const char* loop = mode == DriveMode::kCst   ? "torque actual equals the target torque sent at the same SYNC"
                     : mode == DriveMode::kCsp ? "position actual equals the target position sent at the same SYNC, "
                                                 "torque actual = clamp(target - previous position)"
                                               : "torque actual = clamp(floor((target - previous velocity) / 16)), "
                                                 "position actual = x0 + floor(sum of target velocities / 1000)";
  check(torque_bad == 0 && position_bad == 0, loop);
  bool hb = true;
  for (int i = 0; i < n; ++i) hb = hb && master.feedback(i).nmt_state == 0x05;
  check(hb, "heartbeats report Operational (0x05) for all drives");
  master.request_quick_stop(now_us());
  for (int k = 0; k < 5; ++k) {
    master.update(now_us());
    lockstep();
  }
  bool qsa = true;
  for (int i = 0; i < n; ++i) qsa = qsa && master.state(i) == Cia402State::kQuickStopActive;
  check(qsa, "quick stop: all drives in Quick stop active (0x605A = 6)");
  return failures == 0 ? 0 : 1;
}
