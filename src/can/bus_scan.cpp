/// \file bus_scan.cpp
/// scan_bus: all node ids probed at once, one SdoClient per id (bus_scan.hpp).
#include "pkm/can/bus_scan.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "pkm/can/sdo_client.hpp"

namespace pkm::can {

namespace {

/// The reads of one node, in order; identity subs 1–4 are consecutive.
enum Step : int { kDeviceType = 0, kIdentity1, kIdentity2, kIdentity3, kIdentity4, kModes, kName, kDone };

constexpr std::uint32_t kHeartbeatBase = 0x700;
constexpr std::size_t kNameCapacity = 255;  ///< longest 0x1008 kept (a longer one aborts "out of memory")

struct Probe {
  SdoClient sdo;
  int step{kDeviceType};
  bool started{false};
  std::array<std::uint8_t, kNameCapacity> name{};
  ScannedNode node;
};

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

std::string abort_text(std::uint32_t code) {
  return std::string(describe_sdo_abort(code)) + ", " + hex32(code);
}

bool start_step(Probe& p, TimeUs now) {
  switch (p.step) {
    case kDeviceType: return p.sdo.start_read(0x1000, 0, now);
    case kIdentity1:
    case kIdentity2:
    case kIdentity3:
    case kIdentity4: return p.sdo.start_read(0x1018, static_cast<std::uint8_t>(p.step - kIdentity1 + 1), now);
    case kModes: return p.sdo.start_read(0x6502, 0, now);
    case kName: return p.sdo.start_upload(0x1008, 0, p.name.data(), p.name.size(), now);
    default: return false;
  }
}

/// Records the finished read of p.step and moves to the next step.
void finish_step(Probe& p) {
  ScannedNode& n = p.node;
  const bool done = p.sdo.status() == SdoStatus::kDone;
  const std::uint32_t code = done ? 0 : p.sdo.abort_code();
  if (!done && n.first_abort_code == 0) n.first_abort_code = code;
  p.started = false;
  switch (p.step) {
    case kDeviceType:
      if (done) n.device_type = p.sdo.value();
      n.device_type_abort = code;
      // No answer at all: nothing else to ask (heartbeats may still list it).
      p.step = !done && code == sdo_abort::kTimeout ? kDone : kIdentity1;
      return;
    case kIdentity1:
    case kIdentity2:
    case kIdentity3:
    case kIdentity4: {
      const int i = p.step - kIdentity1;
      if (done) n.identity[i] = p.sdo.value();
      n.identity_abort[i] = code;
      if (i == 0 && code == sdo_abort::kNoObject) {  // no 0x1018 at all
        for (int k = 1; k < 4; ++k) n.identity_abort[k] = code;
        p.step = kModes;
      } else {
        ++p.step;
      }
      return;
    }
    case kModes:
      if (done) n.supported_modes = p.sdo.value();
      n.modes_abort = code;
      p.step = kName;
      return;
    case kName:
      if (done) {
        std::size_t size = std::min(p.sdo.size(), p.name.size());
        while (size > 0 && p.name[size - 1] == 0) --size;  // VISIBLE_STRING padded with NULs
        n.device_name.assign(reinterpret_cast<const char*>(p.name.data()), size);
        n.has_device_name = true;
      }
      n.name_abort = code;
      p.step = kDone;
      return;
    default: p.step = kDone; return;
  }
}

/// Runs p's reads as far as they go without waiting. Throws BusScanError
/// when a request cannot be sent for another reason than a full TX queue.
void advance(Probe& p, TimeUs now) {
  while (p.step != kDone) {
    if (!p.started) {
      (void)start_step(p, now);
      p.started = true;
    }
    p.sdo.poll(now);
    switch (p.sdo.status()) {
      case SdoStatus::kBusy:
      case SdoStatus::kIdle: return;
      case SdoStatus::kTxFailed:
        if (p.sdo.tx_status() == TxStatus::kWouldBlock) {
          p.started = false;  // queue full: the same request again on the next pass
          return;
        }
        throw BusScanError("CAN scan: the SDO request to node " + std::to_string(p.node.node_id) +
                           " could not be sent: " + std::string(to_string(p.sdo.tx_status())));
      case SdoStatus::kDone:
      case SdoStatus::kAborted: finish_step(p); break;
    }
  }
}

/// Ends a transfer still running at the hard bound as timed out.
void give_up(Probe& p) {
  while (p.step != kDone) {
    ScannedNode& n = p.node;
    if (n.first_abort_code == 0) n.first_abort_code = sdo_abort::kTimeout;
    switch (p.step) {
      case kDeviceType: n.device_type_abort = sdo_abort::kTimeout; p.step = kDone; break;
      case kModes: n.modes_abort = sdo_abort::kTimeout; ++p.step; break;
      case kName: n.name_abort = sdo_abort::kTimeout; ++p.step; break;
      default: n.identity_abort[p.step - kIdentity1] = sdo_abort::kTimeout; ++p.step; break;
    }
  }
}

/// Bits of 0x6502 (CiA 402 §6.2.3; bit 1 vl, bit 4 reserved, bit 10 cstca).
struct ModeBit {
  int bit;
  const char* name;
};
constexpr ModeBit kModeOrder[] = {{7, "csp"}, {8, "csv"}, {9, "cst"}, {0, "pp"}, {1, "vl"},
                                  {2, "pv"},  {3, "tq"},  {5, "hm"},  {6, "ip"}, {10, "cstca"}};

}  // namespace

bool ScannedNode::answered_sdo() const { return device_type.has_value() || device_type_abort != sdo_abort::kTimeout; }

std::string describe_drive_modes(std::uint32_t modes) {
  std::string out;
  auto put = [&out](const std::string& word) {
    if (!out.empty()) out += ' ';
    out += word;
  };
  for (const ModeBit& m : kModeOrder)
    if (modes & (1u << m.bit)) put(m.name);
  for (int bit = 4; bit < 16; ++bit) {
    const bool named = std::any_of(std::begin(kModeOrder), std::end(kModeOrder),
                                   [bit](const ModeBit& m) { return m.bit == bit; });
    if (!named && (modes & (1u << bit))) put("bit" + std::to_string(bit));
  }
  if (modes & 0xFFFF0000u) put("vendor " + hex32(modes & 0xFFFF0000u));
  return out.empty() ? "none" : out;
}

std::string describe_device_type(std::uint32_t device_type) {
  // 0x1000 (CiA 301 §7.5.2.1): bits 0–15 device profile number, 16–31 additional information;
  // CiA 402: bits 16–23 type, bits 24–31 mode bits (manufacturer-specific).
  const unsigned profile = device_type & 0xFFFF;
  const unsigned extra = device_type >> 16;
  char buf[96];
  if (profile == 402) {
    const unsigned type = extra & 0xFF, mode_bits = extra >> 8;
    std::string out = "CiA 402 drive, ";
    switch (type) {
      case 0x01: out += "frequency converter"; break;
      case 0x02: out += "servo"; break;
      case 0x03: out += "stepper"; break;
      default:
        std::snprintf(buf, sizeof buf, "type 0x%02X", type);
        out += buf;
        break;
    }
    if (mode_bits != 0) {
      std::snprintf(buf, sizeof buf, ", mode bits 0x%02X", mode_bits);
      out += buf;
    }
    return out;
  }
  if (profile == 0) {
    std::snprintf(buf, sizeof buf, "no standard device profile, additional information 0x%04X", extra);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "CiA %u device, additional information 0x%04X", profile, extra);
  return buf;
}

std::string describe_nmt_state(std::uint8_t state) {
  switch (state) {
    case 0x00: return "boot-up";
    case 0x04: return "stopped";
    case 0x05: return "operational";
    case 0x7F: return "pre-operational";
    default: {
      char buf[40];
      std::snprintf(buf, sizeof buf, "state 0x%02X (not a CiA 301 state)", state);
      return buf;
    }
  }
}

std::string describe_node(const ScannedNode& n) {
  std::string out = "node " + std::to_string(n.node_id) + ": ";
  // NMT state. After its boot-up frame a node is pre-operational by itself (CiA 301 §7.3.2.2).
  if (n.nmt_state == 0xFF) {
    out += n.answered_sdo() ? "NMT state unknown (no heartbeat; SDO answers, so pre-operational or operational)"
                            : "NMT state unknown (no heartbeat)";
  } else if (n.nmt_state == 0x00) {
    out += "NMT pre-operational (boot-up seen)";
  } else {
    out += "NMT " + describe_nmt_state(n.nmt_state);
    if (n.boot_up_seen) out += " (boot-up seen)";
  }
  auto missing = [](const char* what, std::uint32_t code) {
    return std::string(what) + " missing (" + abort_text(code) + ")";
  };
  if (n.device_type) {
    out += ", device type " + hex32(*n.device_type) + " (" + describe_device_type(*n.device_type) + ")";
  } else {
    out += ", " + missing("device type 0x1000", n.device_type_abort);
  }
  if (!n.answered_sdo()) return out;  // heartbeats only: nothing more was asked
  static constexpr const char* kIdentityNames[4] = {"vendor", "product", "revision", "serial"};
  std::string identity;
  for (int i = 0; i < 4; ++i) {
    if (!n.identity[i]) continue;
    if (!identity.empty()) identity += ' ';
    identity += std::string(kIdentityNames[i]) + " " + hex32(*n.identity[i]);
  }
  if (identity.empty()) {
    out += ", " + missing("identity 0x1018", n.identity_abort[0]);
  } else {
    out += ", " + identity;
  }
  if (n.supported_modes) {
    out += ", modes " + describe_drive_modes(*n.supported_modes);
  } else {
    out += ", " + missing("modes 0x6502", n.modes_abort);
  }
  if (n.has_device_name) {
    std::string name;
    for (const char c : n.device_name) {
      const auto u = static_cast<unsigned char>(c);
      if (u >= 0x20 && u < 0x7F && c != '\'' && c != '\\') {
        name += c;
      } else {
        char esc[8];
        std::snprintf(esc, sizeof esc, "\\x%02X", u);
        name += esc;
      }
    }
    out += ", name '" + name + "'";
  } else {
    out += ", " + missing("name 0x1008", n.name_abort);
  }
  return out;
}

std::vector<ScannedNode> scan_bus(Transport& link, const BusScanOptions& o) {
  if (o.first_node < 1 || o.last_node > 127 || o.first_node > o.last_node) {
    throw std::invalid_argument("CAN scan: node range " + std::to_string(o.first_node) + "-" +
                                std::to_string(o.last_node) + " is not within 1-127 with first ≤ last");
  }
  if (o.sdo_timeout_us <= 0) throw std::invalid_argument("CAN scan: the SDO timeout must be positive");
  const ClockUs clock = o.clock != nullptr ? o.clock : &monotonic_us;
  const std::size_t count = static_cast<std::size_t>(o.last_node - o.first_node + 1);
  // Probes hold their SdoClient's buffers: one allocation, never moved afterwards.
  const std::unique_ptr<Probe[]> probes(new Probe[count]);
  for (std::size_t k = 0; k < count; ++k) {
    const auto id = static_cast<std::uint8_t>(o.first_node + k);
    probes[k].sdo = SdoClient(id, &link, o.sdo_timeout_us);
    probes[k].node.node_id = id;
  }
  auto probe_of = [&](std::uint32_t cob_id, std::uint32_t base) -> Probe* {
    if (cob_id < base + o.first_node || cob_id > base + o.last_node) return nullptr;
    return &probes[cob_id - base - o.first_node];
  };

  const TimeUs t0 = clock();
  int reported_percent = -1;
  for (;;) {
    TimeUs now = clock();
    Frame f;
    while (link.receive(f, nullptr)) {
      if (f.is_error() || f.is_rtr() || f.is_extended()) continue;
      if (Probe* p = probe_of(f.id, SdoClient::kResponseBase)) {
        (void)p->sdo.on_frame(f, now);
      } else if (Probe* h = probe_of(f.id, kHeartbeatBase); h != nullptr && f.len == 1) {
        h->node.nmt_state = f.data[0];
        if (f.data[0] == 0x00) h->node.boot_up_seen = true;
      }
    }
    now = clock();
    const bool out_of_time = now - t0 > o.max_scan_us;
    std::size_t finished = 0;
    for (std::size_t k = 0; k < count; ++k) {
      if (out_of_time) give_up(probes[k]);
      advance(probes[k], now);
      if (probes[k].step == kDone) ++finished;
    }
    const double listened = o.listen_us > 0 ? std::min(1.0, static_cast<double>(now - t0) / static_cast<double>(o.listen_us)) : 1.0;
    const bool all_done = finished == count;
    if ((all_done && listened >= 1.0) || out_of_time) break;
    if (o.progress) {
      const double fraction = std::min(static_cast<double>(finished) / static_cast<double>(count), listened);
      const int percent = static_cast<int>(fraction * 100);
      if (percent > reported_percent) {
        reported_percent = percent;
        o.progress(fraction);
      }
    }
    (void)link.wait_readable(1);
  }
  if (o.progress) o.progress(1.0);

  std::vector<ScannedNode> found;
  for (std::size_t k = 0; k < count; ++k) {
    const ScannedNode& n = probes[k].node;
    if (n.answered_sdo() || n.nmt_state != 0xFF) found.push_back(n);
  }
  return found;
}

}  // namespace pkm::can
