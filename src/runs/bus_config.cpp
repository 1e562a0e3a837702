/// \file bus_config.cpp
/// The bus-description loader (bus_config.hpp; docs/canopen.md §Bus
/// description): schema walk with unknown-key detection, per-field checks
/// with file:line, the master's own validation (mapping per mode, bus load)
/// as the last net, and the EDS/DCF checks.

#include "pkm/runs/bus_config.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>

#include "bus_config_yaml.hpp"
#include "pkm/can/eds.hpp"
#include "pkm/can/master.hpp"
#include "pkm/io/input_file.hpp"
#include "yaml_reader.hpp"

namespace pkm::runs {
namespace {

using detail::line_of;
using detail::Reader;

/// An integer written in decimal or 0x hex (YAML leaves 0x6040 a string for us to read).
long long integer(const Reader& rd, const YAML::Node& n, const std::string& key, long long lo, long long hi) {
  if (!n.IsScalar()) rd.fail(key, "must be a whole number (decimal or 0x hex)", n);
  const std::string text = n.Scalar();
  std::size_t used = 0;
  long long v = 0;
  // Decimal, or hex with 0x (a leading 0 is not octal here, as in YAML 1.2).
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const bool neg_hex = text.size() > 3 && text[0] == '-' && text[1] == '0' && (text[2] == 'x' || text[2] == 'X');
  try {
    v = std::stoll(text, &used, hex || neg_hex ? 16 : 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) rd.fail(key, "must be a whole number (decimal or 0x hex), got '" + text + "'", n);
  if (v < lo || v > hi)
    rd.fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + " (got " + text + ")", n);
  return v;
}

double finite_number(const Reader& rd, const YAML::Node& map, const std::string& name, const std::string& prefix,
                     double fallback, double lo, double hi) {
  const double v = rd.number(map, name, prefix, fallback);
  if (!std::isfinite(v) || v < lo || v > hi)
    rd.fail(prefix + name, "must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
            map[name] ? map[name] : map);
  return v;
}

can::DriveMode mode_of(const Reader& rd, const YAML::Node& n, const std::string& key) {
  const std::string m = n.IsScalar() ? n.Scalar() : "";
  if (m == "cst") return can::DriveMode::kCst;
  if (m == "csp") return can::DriveMode::kCsp;
  if (m == "csv") return can::DriveMode::kCsv;
  rd.fail(key, "must be cst (torque), csp (position) or csv (velocity), got '" + m + "'", n);
}

/// A PDO mapping: a list of object indices the master knows (sizes from their data types).
can::PdoMap pdo_of(const Reader& rd, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence() || n.size() == 0 || n.size() > 4) rd.fail(key, "must be a list of 1 to 4 object indices", n);
  can::PdoMap p;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const std::string ek = key + "[" + std::to_string(k) + "]";
    const auto index = static_cast<std::uint16_t>(integer(rd, n[k], ek, 0x1000, 0xFFFF));
    const std::uint8_t bits = can::pdo_object_bits(index);
    if (bits == 0)
      rd.fail(ek, "not an object the master maps (0x6040, 0x6041, 0x6061, 0x6064, 0x606C, 0x6071, 0x6077, 0x607A, "
                  "0x60B1, 0x60B2, 0x60F4, 0x60FF)", n[k]);
    if (p.contains(index)) rd.fail(ek, "mapped twice", n[k]);
    p.add({index, 0, bits});
  }
  if (p.bits() > 64) rd.fail(key, "maps " + std::to_string(p.bits()) + " bits: a CAN frame holds 64", n);
  return p;
}

/// The objects the master writes itself at start-up (or maps), with the key that sets them; null for the others.
const char* master_owned(std::uint16_t index) {
  switch (index) {
    case 0x1006: return "the SYNC period: the loop's rate";
    case 0x1016: return "master_heartbeat_timeout_ms";
    case 0x1017: return "heartbeat_ms";
    case 0x6007: return "abort_connection_option";
    case 0x6040: return "the controlword: the CiA 402 state machine";
    case 0x605A: return "quick_stop_option";
    case 0x6060: return "mode";
    case 0x6072: return "max_torque_permille";
    case 0x607D: return "software_limits_m";
    case 0x6080: return "max_motor_speed_rpm";
    case 0x6098:
    case 0x6099:
    case 0x609A:
    case 0x607C: return "homing";
    case 0x60C2: return "the interpolation period: the loop's rate";
    default: break;
  }
  if ((index >= 0x1400 && index <= 0x1BFF)) return "rpdo, tpdo1, tpdo2";
  return nullptr;
}

std::int8_t homing_method_of(const Reader& rd, const YAML::Node& n, const std::string& key) {
  if (n.IsScalar()) {
    const std::string m = n.Scalar();
    if (m == "current-position") return can::homing_method::kCurrentPosition;
    if (m == "home-switch-positive") return can::homing_method::kHomeSwitchPositive;
    if (m == "home-switch-negative") return can::homing_method::kHomeSwitchNegative;
    if (!m.empty() && (std::isdigit(static_cast<unsigned char>(m[0])) || m[0] == '-'))
      return static_cast<std::int8_t>(integer(rd, n, key, -128, 127));
  }
  rd.fail(key, "must be current-position, home-switch-positive, home-switch-negative or a 0x6098 method number", n);
}

std::string resolve_relative(const std::string& value, const std::string& base_dir) {
  namespace fs = std::filesystem;
  const fs::path p(value);
  return (p.is_absolute() || base_dir.empty() ? p : fs::path(base_dir) / p).lexically_normal().string();
}

/// Checks every object the master maps or writes for `axis` against its EDS.
can::EdsFile load_eds(const Reader& rd, const YAML::Node& at, const std::string& key, const std::string& path) {
  try {
    return can::EdsFile::load(path);
  } catch (const std::exception& e) {
    rd.fail(key, e.what(), at);
  }
}

void check_against_eds(const Reader& rd, const YAML::Node& at, const std::string& key, const can::DriveConfig& d,
                       const BusAxis& axis, const can::EdsFile& eds) {
  auto pdo = [&](const can::PdoMap& p, can::PdoDirection dir, const char* which) {
    for (int k = 0; k < p.count; ++k)
      if (const auto why = can::check_pdo_entry(eds, p.entries[k].index, p.entries[k].sub, p.entries[k].bits, dir))
        rd.fail(key, std::string(which) + ": " + *why, at);
  };
  pdo(d.rpdo_map(), can::PdoDirection::kRpdo, "rpdo");
  pdo(d.tpdo1_map(), can::PdoDirection::kTpdo, "tpdo1");
  pdo(d.tpdo2_map(), can::PdoDirection::kTpdo, "tpdo2");
  // Every read and write of the start-up script the master will run for this drive.
  can::MasterConfig one;
  one.drives[0] = d;
  std::array<can::StartupStep, can::kMaxStartupSteps> script;
  const int steps = can::build_startup_script(one, 0, script);
  for (int k = 0; k < steps; ++k) {
    const can::StartupStep& st = script[k];
    if (st.kind == can::StartupStepKind::kWrite) {
      if (const auto why = can::check_sdo_write(eds, st.index, st.sub, st.bytes)) rd.fail(key, "start-up write: " + *why, at);
    } else if (st.kind != can::StartupStepKind::kReadName) {  // 0x1008 is optional
      const can::EdsObject* o = eds.find(st.index, st.sub);
      if (o == nullptr || o->access == can::EdsAccess::kWo) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "0x%04X:%02X", st.index, st.sub);
        rd.fail(key, std::string("start-up read: ") + axis.eds_path + ": " + buf +
                         (o == nullptr ? " is not in the object dictionary" : " is write-only") +
                         ": the master reads it at start-up", at);
      }
    }
  }
  // The modes the EDS says the drive supports (0x6502's default).
  if (const auto modes = eds.default_integer(0x6502, 0, d.node_id)) {
    const auto need = can::supported_mode_bit(static_cast<std::int8_t>(d.mode)) |
                      (d.homing.method != 0 ? can::supported_mode_bit(can::kHomingModeOfOperation) : 0u);
    if ((static_cast<std::uint32_t>(*modes) & need) != need) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "the drive's EDS %s gives 0x6502 = 0x%08llX: no %s%s", axis.eds_path.c_str(),
                    static_cast<unsigned long long>(*modes), std::string(to_string(d.mode)).c_str(),
                    d.homing.method != 0 ? " or homing" : "");
      rd.fail(key, buf, at);
    }
  }
}

void read_axis(const Reader& rd, const YAML::Node& a, const std::string& key, const std::string& base_dir,
               const BusContext& context, can::DriveConfig& d, BusAxis& axis, int& slider) {
  rd.check_keys(a, key,
                {"node_id", "slider", "mode", "eds", "heartbeat_ms", "master_heartbeat_timeout_ms", "encoder",
                 "position_offset_m", "homing", "rated_torque_Nm", "max_torque_permille", "software_limits_m",
                 "max_motor_speed_rpm", "quick_stop_option", "abort_connection_option", "rpdo", "tpdo1", "tpdo2",
                 "tpdo2_every", "inner_loop", "sdo", "check_supported_modes"});
  const std::string p = key + ".";
  axis.line = line_of(a);
  if (!a["node_id"]) rd.fail(p + "node_id", "missing (1..127)", a);
  if (!a["slider"]) rd.fail(p + "slider", "missing (0, 1 or 2: which slider the drive moves)", a);
  if (!a["mode"]) rd.fail(p + "mode", "missing (cst, csp or csv)", a);
  d.node_id = static_cast<std::uint8_t>(integer(rd, a["node_id"], p + "node_id", 1, 127));
  slider = static_cast<int>(integer(rd, a["slider"], p + "slider", 0, 2));
  d.mode = mode_of(rd, a["mode"], p + "mode");
  d.heartbeat_ms = static_cast<std::uint16_t>(rd.whole(a, "heartbeat_ms", p, d.heartbeat_ms, 1, 65535));
  d.master_heartbeat_timeout_ms =
      static_cast<std::uint16_t>(rd.whole(a, "master_heartbeat_timeout_ms", p, d.master_heartbeat_timeout_ms, 0, 65535));
  d.quick_stop_option = static_cast<std::int16_t>(rd.whole(a, "quick_stop_option", p, d.quick_stop_option, -32768, 32767));
  d.abort_connection_option =
      static_cast<std::int16_t>(rd.whole(a, "abort_connection_option", p, d.abort_connection_option, -32768, 32767));
  d.check_supported_modes = rd.boolean(a, "check_supported_modes", p, true);

  // Drive units: the robot's actuator block, then the axis's own encoder and motor.
  axis.units = can::DriveUnits(context.actuator);
  if (const YAML::Node e = a["encoder"]) {
    rd.check_keys(e, p + "encoder", {"counts_per_rev", "direction", "type"});
    const double cpr = rd.positive(e, "counts_per_rev", p + "encoder.", context.actuator.encoder_counts_per_rev);
    const long long dir = rd.whole(e, "direction", p + "encoder.", 1, -1, 1);
    if (dir == 0) rd.fail(p + "encoder.direction", "must be 1 or -1", e["direction"]);
    axis.units.set_encoder(cpr, static_cast<int>(dir));
    const std::string type = rd.text(e, "type", p + "encoder.", a["homing"] ? "incremental" : "absolute");
    if (type == "absolute") axis.encoder = EncoderKind::kAbsolute;
    else if (type == "incremental") axis.encoder = EncoderKind::kIncremental;
    else rd.fail(p + "encoder.type", "must be absolute or incremental, got '" + type + "'", e["type"]);
  } else {
    axis.encoder = a["homing"] ? EncoderKind::kIncremental : EncoderKind::kAbsolute;
  }
  // rated_torque_Nm: a number, `eds` (0x6076 of the EDS), or absent (the robot file's actuator block).
  const bool rated_from_eds = a["rated_torque_Nm"] && a["rated_torque_Nm"].IsScalar() && a["rated_torque_Nm"].Scalar() == "eds";
  if (rated_from_eds && !a["eds"]) rd.fail(p + "rated_torque_Nm", "eds, but the axis names no eds: file", a["rated_torque_Nm"]);
  if (a["rated_torque_Nm"] && !rated_from_eds) axis.units.set_rated_torque(rd.positive(a, "rated_torque_Nm", p, 1));
  std::optional<can::EdsFile> eds;
  if (const YAML::Node e = a["eds"]) {
    if (!e.IsScalar()) rd.fail(p + "eds", "must be the path of the drive's EDS or DCF file", e);
    axis.eds_path = resolve_relative(e.Scalar(), base_dir);
    eds = load_eds(rd, e, p + "eds", axis.eds_path);
  }
  if (rated_from_eds) {  // the drive's 0x6076, mN·m
    const auto rated = eds->default_integer(0x6076, 0, d.node_id);
    if (!rated || *rated <= 0)
      rd.fail(p + "rated_torque_Nm", "eds, but " + axis.eds_path + " gives no 0x6076 default", a["rated_torque_Nm"]);
    axis.units.set_rated_torque(static_cast<double>(*rated) * 1e-3);
  }
  if (a["position_offset_m"] && a["homing"])
    rd.fail(p + "position_offset_m", "give position_offset_m (a stored offset) or homing, not both", a["position_offset_m"]);
  if (axis.encoder == EncoderKind::kIncremental && !a["homing"])
    rd.fail(p + "encoder.type", "an incremental encoder needs homing: its counts at power-on say nothing about the "
                                "slider height", a["encoder"]);
  axis.units.set_offset(finite_number(rd, a, "position_offset_m", p, 0, -100, 100));

  // 0x6072: `auto` (just above the loop's force limit) or ‰.
  std::uint16_t limit = axis.units.permille_limit_for(context.force_max_N);
  if (const YAML::Node m = a["max_torque_permille"]; m && !(m.IsScalar() && m.Scalar() == "auto"))
    limit = static_cast<std::uint16_t>(integer(rd, m, p + "max_torque_permille", 1, 32767));
  d.max_torque_permille = limit;
  axis.units.set_max_torque_permille(limit);

  if (const YAML::Node h = a["homing"]) {
    const std::string hp = p + "homing.";
    rd.check_keys(h, p + "homing",
                  {"method", "home_height_m", "home_offset_counts", "switch_speed_mps", "zero_speed_mps",
                   "acceleration_mps2", "timeout_s"});
    if (!h["method"]) rd.fail(hp + "method", "missing", h);
    if (!h["home_height_m"]) rd.fail(hp + "home_height_m", "missing: the slider height at the home position, m", h);
    d.homing.method = homing_method_of(rd, h["method"], hp + "method");
    if (d.homing.method == 0) rd.fail(hp + "method", "0 is no homing: drop the homing key", h["method"]);
    axis.home_height_m = finite_number(rd, h, "home_height_m", hp, 0, -100, 100);
    d.homing.home_offset_counts = static_cast<std::int32_t>(
        h["home_offset_counts"] ? integer(rd, h["home_offset_counts"], hp + "home_offset_counts", INT32_MIN, INT32_MAX) : 0);
    const double cpm = axis.units.counts_per_metre();
    // In counts (/s, /s²) as 0x6099/0x609A take them (UNSIGNED32: refused beyond, not wrapped).
    auto in_counts = [&](const char* name, double max_si) {
      const double counts = finite_number(rd, h, name, hp, 0, 0, max_si) * cpm;
      if (counts > 4294967295.0)
        rd.fail(hp + name, "is " + std::to_string(counts) + " counts: more than 0x6099/0x609A (UNSIGNED32) hold", h[name]);
      return static_cast<std::uint32_t>(std::llround(counts));
    };
    d.homing.switch_speed = in_counts("switch_speed_mps", 10);
    d.homing.zero_speed = in_counts("zero_speed_mps", 10);
    d.homing.acceleration = in_counts("acceleration_mps2", 1000);
    if (d.homing.method >= 17 && d.homing.method <= 30 && d.homing.switch_speed == 0)
      rd.fail(hp + "switch_speed_mps", "a home-switch method searches at this speed: give it (> 0, m/s)", h);
    d.homing.timeout_us = static_cast<can::TimeUs>(std::llround(finite_number(rd, h, "timeout_s", hp, 10, 0.001, 3600) * 1e6));
    // After homing the drive reports home_offset_counts at home_height_m.
    axis.units.set_offset(axis.home_height_m - axis.units.direction() * d.homing.home_offset_counts / cpm);
  }

  if (const YAML::Node l = a["software_limits_m"]) {
    if (!l.IsSequence() || l.size() != 2) rd.fail(p + "software_limits_m", "must be [min, max] in metres", l);
    const double lo = rd.number(l[0], p + "software_limits_m[0]"), hi = rd.number(l[1], p + "software_limits_m[1]");
    if (!(lo < hi)) rd.fail(p + "software_limits_m", "min must be below max", l);
    std::int32_t c0 = axis.units.counts_from_position(lo), c1 = axis.units.counts_from_position(hi);
    if (c0 > c1) std::swap(c0, c1);  // direction −1
    d.software_limits = true;
    d.min_position_counts = c0;
    d.max_position_counts = c1;
  }
  d.max_motor_speed = static_cast<std::uint32_t>(rd.whole(a, "max_motor_speed_rpm", p, 0, 0, 1'000'000));

  if (a["rpdo"]) d.rpdo = pdo_of(rd, a["rpdo"], p + "rpdo");
  if (a["tpdo1"]) d.tpdo1 = pdo_of(rd, a["tpdo1"], p + "tpdo1");
  if (a["tpdo2"]) d.tpdo2 = pdo_of(rd, a["tpdo2"], p + "tpdo2");
  d.tpdo2_every = static_cast<std::uint8_t>(rd.whole(a, "tpdo2_every", p, 1, 1, 240));

  if (const YAML::Node il = a["inner_loop"]) {
    if (d.mode == can::DriveMode::kCst)
      rd.fail(p + "inner_loop", "is the model of a CSP or CSV drive's own loop: a CST drive takes torque", il);
    rd.check_keys(il, p + "inner_loop", {"kp_N_per_m", "kd_N_s_per_m", "kv_N_s_per_m"});
    const std::string ip = p + "inner_loop.";
    axis.inner_loop.kp_N_per_m = finite_number(rd, il, "kp_N_per_m", ip, 0, 0, 1e12);
    axis.inner_loop.kd_N_s_per_m = finite_number(rd, il, "kd_N_s_per_m", ip, 0, 0, 1e12);
    axis.inner_loop.kv_N_s_per_m = finite_number(rd, il, "kv_N_s_per_m", ip, 0, 0, 1e12);
  }
  if (d.mode == can::DriveMode::kCsp && !(axis.inner_loop.kp_N_per_m > 0))
    rd.fail(p + "inner_loop.kp_N_per_m", "a csp drive needs its position loop gain (> 0, N/m) to turn the "
                                          "controller's force into a position set-point", a["inner_loop"] ? a["inner_loop"] : a);
  if (d.mode == can::DriveMode::kCsv && !(axis.inner_loop.kv_N_s_per_m > 0))
    rd.fail(p + "inner_loop.kv_N_s_per_m", "a csv drive needs its velocity loop gain (> 0, N·s/m) to turn the "
                                            "controller's force into a velocity set-point", a["inner_loop"] ? a["inner_loop"] : a);

  if (const YAML::Node s = a["sdo"]) {
    if (!s.IsSequence()) rd.fail(p + "sdo", "must be a list of {index, sub, bytes, value}", s);
    if (s.size() > can::kMaxSdoWrites) rd.fail(p + "sdo", "at most " + std::to_string(can::kMaxSdoWrites) + " writes", s);
    for (std::size_t k = 0; k < s.size(); ++k) {
      const std::string wk = p + "sdo[" + std::to_string(k) + "]";
      rd.check_keys(s[k], wk, {"index", "sub", "bytes", "value"});
      can::SdoWrite& w = d.sdo_writes[k];
      if (!s[k]["index"] || !s[k]["value"]) rd.fail(wk, "needs index and value", s[k]);
      w.index = static_cast<std::uint16_t>(integer(rd, s[k]["index"], wk + ".index", 0x1000, 0xFFFF));
      if (const char* owner = master_owned(w.index))
        rd.fail(wk + ".index", "the master writes this object itself (" + std::string(owner) + ")", s[k]["index"]);
      w.sub = static_cast<std::uint8_t>(s[k]["sub"] ? integer(rd, s[k]["sub"], wk + ".sub", 0, 255) : 0);
      w.bytes = static_cast<std::uint8_t>(s[k]["bytes"] ? integer(rd, s[k]["bytes"], wk + ".bytes", 1, 4) : 4);
      if (w.bytes == 3) rd.fail(wk + ".bytes", "must be 1, 2 or 4", s[k]["bytes"]);
      const long long v = integer(rd, s[k]["value"], wk + ".value", INT32_MIN, UINT32_MAX);
      const long long span = 1LL << (8 * w.bytes);
      if (v >= span || v < -(span / 2)) rd.fail(wk + ".value", "does not fit in " + std::to_string(w.bytes) + " bytes", s[k]["value"]);
      w.value = static_cast<std::uint32_t>(v) & static_cast<std::uint32_t>(span - 1);
      if (w.bytes == 4) w.value = static_cast<std::uint32_t>(v);
    }
    d.sdo_write_count = static_cast<int>(s.size());
  }

  if (eds) check_against_eds(rd, a["eds"], p + "eds", d, axis, *eds);
}

}  // namespace

BusDescription default_bus_description(const BusContext& context) {
  BusDescription b;
  b.master.cycle_us = context.cycle_us > 0 ? context.cycle_us : 1000;
  const can::DriveUnits units(context.actuator);
  const std::uint16_t limit = units.permille_limit_for(context.force_max_N);
  for (int i = 0; i < 3; ++i) {
    b.master.drives[i].max_torque_permille = limit;
    b.axes[i].units = can::DriveUnits(context.actuator, limit, 0.0);
  }
  return b;
}

namespace detail {

BusDescription read_bus_description(const YAML::Node& root, const std::string& file, const std::string& prefix,
                                    const std::string& base_dir, const BusContext& context) {
  const Reader rd(file);
  const std::string sect = prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1);
  rd.check_keys(root, sect,
                {"url", "bitrate", "sync_period_us", "master_node_id", "heartbeat_ms", "heartbeat_timeout_ms",
                 "sdo_timeout_ms", "startup", "axes"});
  BusDescription b = default_bus_description(context);
  b.source = file;
  can::MasterConfig& m = b.master;
  b.url = rd.text(root, "url", prefix, "");
  m.bitrate_bps = static_cast<std::uint32_t>(rd.whole(root, "bitrate", prefix, m.bitrate_bps, 10'000, 1'000'000));
  if (root["sync_period_us"]) {
    const auto sync = static_cast<std::uint32_t>(rd.whole(root, "sync_period_us", prefix, m.cycle_us, 100, 1'000'000));
    if (context.cycle_us == 0) m.cycle_us = sync;  // no loop to match (pkm drive-sim): the file's
    else if (sync != context.cycle_us)
      rd.fail(prefix + "sync_period_us",
              std::to_string(sync) + " us, but the loop runs every " + std::to_string(context.cycle_us) +
                  " us: one SYNC per cycle (drop the key to take the loop's)",
              root["sync_period_us"]);
  }
  m.master_node_id = static_cast<std::uint8_t>(
      root["master_node_id"] ? integer(rd, root["master_node_id"], prefix + "master_node_id", 1, 127) : m.master_node_id);
  m.heartbeat_ms = static_cast<std::uint16_t>(rd.whole(root, "heartbeat_ms", prefix, m.heartbeat_ms, 0, 65535));
  m.heartbeat_timeout_ms =
      static_cast<std::uint32_t>(rd.whole(root, "heartbeat_timeout_ms", prefix, m.heartbeat_timeout_ms, 1, 65535));
  m.sdo_timeout_us = rd.whole(root, "sdo_timeout_ms", prefix, m.sdo_timeout_us / 1000, 1, 10'000) * 1000;
  if (const YAML::Node s = root["startup"]) {
    rd.check_keys(s, prefix + "startup", {"max_position_error_m", "max_angle_error_rad", "max_angle_error_deg"});
    b.startup.max_position_error_m = rd.positive(s, "max_position_error_m", prefix + "startup.", b.startup.max_position_error_m);
    if (s["max_angle_error_deg"] && s["max_angle_error_rad"])
      rd.fail(prefix + "startup.max_angle_error_rad", "give max_angle_error_rad or max_angle_error_deg, not both", s);
    b.startup.max_angle_error_rad = s["max_angle_error_deg"]
                                        ? rd.positive(s, "max_angle_error_deg", prefix + "startup.", 1) * std::numbers::pi / 180
                                        : rd.positive(s, "max_angle_error_rad", prefix + "startup.", b.startup.max_angle_error_rad);
  }
  const YAML::Node axes = root["axes"];
  if (!axes) rd.fail(prefix + "axes", "missing: one entry per slider drive (node_id, slider, mode, ...)", root);
  if (!axes.IsSequence() || axes.size() != 3)
    rd.fail(prefix + "axes", "must list the three slider drives of the 3-PRS (got " +
                                 std::to_string(axes.IsSequence() ? axes.size() : 0) + ")", axes);
  std::array<int, 3> line_of_slider{0, 0, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string key = prefix + "axes[" + std::to_string(k) + "]";
    can::DriveConfig d;
    BusAxis axis;
    int slider = 0;
    read_axis(rd, axes[k], key, base_dir, context, d, axis, slider);
    if (line_of_slider[slider] != 0)
      rd.fail(key + ".slider", "slider " + std::to_string(slider) + " is already driven by the axis at line " +
                                   std::to_string(line_of_slider[slider]), axes[k]["slider"]);
    for (int s = 0; s < 3; ++s)
      if (line_of_slider[s] != 0 && m.drives[s].node_id == d.node_id)
        rd.fail(key + ".node_id", "node " + std::to_string(d.node_id) + " is already the axis at line " +
                                      std::to_string(line_of_slider[s]), axes[k]["node_id"]);
    if (d.node_id == m.master_node_id)
      rd.fail(key + ".node_id", "node " + std::to_string(d.node_id) + " is the master's (master_node_id)", axes[k]["node_id"]);
    line_of_slider[slider] = axis.line;
    m.drives[slider] = d;
    b.axes[slider] = axis;
  }
  // The master's own check: timeouts against producer times, the mapping per mode, the bus load.
  const can::ConfigCheck check = can::validate(m);
  if (!check.ok) {
    // validate() names drives by slider (check.drive, "drives[2]…"): name the axis entry and its line instead.
    std::string msg = check.message;
    int line = line_of(root);
    std::string key = sect.empty() ? "(bus)" : sect;
    if (check.drive >= 0 && check.drive < 3) {
      for (std::size_t k = 0; k < 3; ++k)
        if (line_of(axes[k]) == line_of_slider[check.drive]) key = prefix + "axes[" + std::to_string(k) + "]";
      line = line_of_slider[check.drive];
      const std::string head = "drives[" + std::to_string(check.drive) + "]";  // "drives[2].rpdo: …" → "rpdo: …"
      if (msg.rfind(head, 0) == 0) msg.erase(0, head.size());
      while (!msg.empty() && (msg[0] == '.' || msg[0] == ' ' || msg[0] == ':')) msg.erase(0, 1);
    }
    throw RunConfigError(rd.file(), key, "the master cannot run this bus: " + msg, line);
  }
  return b;
}

}  // namespace detail

BusDescription parse_bus_description(const std::string& yaml_text, const std::string& label,
                                     const std::string& base_dir, const BusContext& context) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw RunConfigError(label, "", "YAML syntax error: " + e.msg, e.mark.is_null() ? 0 : e.mark.line + 1);
  }
  if (!root || !root.IsMap()) throw RunConfigError(label, "", "a bus description must be a YAML mapping");
  return detail::read_bus_description(root, label, "", base_dir, context);
}

BusDescription load_bus_description(const std::string& path, const BusContext& context) {
  std::string text;
  try {
    text = io::read_input_file(path, io::kMaxYamlFileBytes);
  } catch (const io::InputFileError& e) {
    throw RunConfigError(path, "", "cannot read the bus file: " + e.reason());
  }
  return parse_bus_description(text, path, std::filesystem::path(path).parent_path().string(), context);
}

}  // namespace pkm::runs
