// Tests for pkm/runs/bus_config.hpp: the shipped bus files as the master
// will run them, the default bus equal to today's setup (and to
// config/buses/drive-sim.yaml), the `can:` key of a run file, and every class
// of error a bus file can have, each named with its file, line and key.
#include "pkm/runs/bus_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "pkm/io/robot_file.hpp"
#include "pkm/runs/run_config.hpp"
#include "test_data.hpp"

namespace pkm::runs {
namespace {

BusContext huang_context() {
  BusContext c;
  c.actuator = io::load_robot(test::source_path("config/robots/huang2025.yaml")).prs3.actuator;
  c.force_max_N = 1000;
  c.cycle_us = 1000;
  return c;
}

std::string buses() { return test::source_path("config/buses"); }

TEST(BusDescription, DriveSimFileIsTodaysSetup) {
  const BusDescription file = load_bus_description(buses() + "/drive-sim.yaml", huang_context());
  const BusDescription builtin = default_bus_description(huang_context());
  for (int i = 0; i < 3; ++i) {
    const can::DriveConfig& a = file.master.drives[i];
    const can::DriveConfig& b = builtin.master.drives[i];
    EXPECT_EQ(a.node_id, i + 1);
    EXPECT_EQ(a.node_id, b.node_id);
    EXPECT_EQ(a.mode, can::DriveMode::kCst);
    EXPECT_EQ(a.mode, b.mode);
    EXPECT_EQ(a.max_torque_permille, b.max_torque_permille);
    EXPECT_EQ(a.heartbeat_ms, b.heartbeat_ms);
    EXPECT_EQ(a.rpdo_map().bits(), 32);
    EXPECT_EQ(a.tpdo1_map().bits(), 64);
    EXPECT_EQ(a.homing.method, 0);
    EXPECT_EQ(file.axes[i].units.metres_per_count(), builtin.axes[i].units.metres_per_count());
    EXPECT_EQ(file.axes[i].units.rated_torque_Nm(), builtin.axes[i].units.rated_torque_Nm())
        << "the robot file's rated torque, not the EDS default, when both are there";
    EXPECT_EQ(file.axes[i].units.h_offset_m(), 0.0);
    EXPECT_NE(file.axes[i].eds_path.find("pkm-sim-drive.eds"), std::string::npos);
  }
  EXPECT_EQ(file.master.master_node_id, builtin.master.master_node_id);
  EXPECT_EQ(file.master.bitrate_bps, builtin.master.bitrate_bps);
  // 0x6072 just above the loop's force limit (1000 N): ⌈1000 τ(F)/τ_rated⌉.
  const can::DriveUnits u(huang_context().actuator);
  EXPECT_EQ(file.master.drives[0].max_torque_permille, u.permille_limit_for(1000));
}

TEST(BusDescription, CspFileHasNodes11To13InSliderOrder) {
  const BusDescription b = load_bus_description(buses() + "/drive-sim-csp.yaml", huang_context());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(b.master.drives[i].node_id, 11 + i) << "listed out of order, stored by slider";
    EXPECT_EQ(b.master.drives[i].mode, can::DriveMode::kCsp);
    EXPECT_EQ(b.master.drives[i].rpdo_map().entries[1].index, 0x607A);
    EXPECT_EQ(b.axes[i].inner_loop.kp_N_per_m, 2e5);
    EXPECT_EQ(b.master.drives[i].max_motor_speed, 6000u);
    EXPECT_TRUE(b.master.drives[i].software_limits);
  }
  EXPECT_EQ(b.axes[2].units.direction(), -1);
  EXPECT_EQ(b.axes[0].units.direction(), 1);
  // Slider 2 counts downwards: its limit counts swap, the slider range does not.
  const can::DriveUnits& u2 = b.axes[2].units;
  EXPECT_NEAR(u2.position_from_counts_m(b.master.drives[2].min_position_counts), 1.0, 1e-6);
  EXPECT_NEAR(u2.position_from_counts_m(b.master.drives[2].max_position_counts), -0.2, 1e-6);
  EXPECT_NEAR(b.axes[0].units.position_from_counts_m(b.master.drives[0].min_position_counts), -0.2, 1e-6);
  EXPECT_NEAR(b.startup.max_angle_error_rad, 1.0 * M_PI / 180, 1e-15);
  // A force and a position round-trip through a reversed axis.
  EXPECT_LT(u2.torque_from_force_Nm(10), 0);
  EXPECT_NEAR(u2.force_from_permille(u2.permille_from_force(10)), 10, std::abs(u2.force_from_permille(1)));
  EXPECT_NEAR(u2.position_from_counts_m(u2.counts_from_position(0.3)), 0.3, u2.metres_per_count());
}

TEST(BusDescription, CsvHomingFileHomesIncrementalEncoders) {
  const BusDescription b = load_bus_description(buses() + "/drive-sim-csv-homing.yaml", huang_context());
  EXPECT_TRUE(b.homes());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(b.master.drives[i].node_id, 21 + i);
    EXPECT_EQ(b.master.drives[i].mode, can::DriveMode::kCsv);
    EXPECT_EQ(b.axes[i].encoder, EncoderKind::kIncremental);
    EXPECT_EQ(b.master.drives[i].homing.method, can::homing_method::kHomeSwitchPositive);
    EXPECT_EQ(b.master.drives[i].homing.timeout_us, 5'000'000);
    // 2 mm/s in counts/s; after homing 0 counts read as the home height.
    EXPECT_EQ(b.master.drives[i].homing.switch_speed,
              static_cast<std::uint32_t>(std::llround(0.002 * b.axes[i].units.counts_per_metre())));
    EXPECT_DOUBLE_EQ(b.axes[i].units.position_from_counts_m(0), 0.254772);
  }
}

TEST(BusDescription, RunFileNamesABusFileOrHoldsOneInline) {
  const std::string robots = test::source_path("config/robots");
  const std::string by_name = "robot: huang2025\nduration: 0.1\ntrajectory: {type: huang2025_smc}\ncontroller: {type: joint_pid, kp: 1, ki: 0, kd: 1}\ncan: " + buses() + "/drive-sim-csp.yaml\n";
  const RunConfig a = load_run_config_from_string(by_name, "a.yaml", buses(), {robots});
  ASSERT_TRUE(a.bus.has_value());
  EXPECT_EQ(a.bus->master.drives[0].node_id, 11);
  const std::string inline_bus =
      "robot: huang2025\nduration: 0.1\ntrajectory: {type: huang2025_smc}\ncontroller: {type: joint_pid, kp: 1, ki: 0, kd: 1}\ncan:\n  axes:\n"
      "    - {node_id: 5, slider: 0, mode: cst}\n    - {node_id: 6, slider: 1, mode: cst}\n"
      "    - {node_id: 7, slider: 2, mode: csv, inner_loop: {kv_N_s_per_m: 300}}\n";
  const RunConfig b = load_run_config_from_string(inline_bus, "b.yaml", buses(), {robots});
  ASSERT_TRUE(b.bus.has_value());
  EXPECT_EQ(b.bus->master.drives[2].node_id, 7);
  EXPECT_EQ(b.bus->master.drives[2].mode, can::DriveMode::kCsv);
  const RunConfig none = load_run_config_from_string("robot: huang2025\nduration: 0.1\ntrajectory: {type: huang2025_smc}\ncontroller: {type: joint_pid, kp: 1, ki: 0, kd: 1}\n", "c.yaml", buses(), {robots});
  EXPECT_FALSE(none.bus.has_value());
  // An error inside the inline section names the run file, its line and the can. key.
  try {
    (void)load_run_config_from_string(inline_bus + "  bitrate: 5\n", "d.yaml", buses(), {robots});
    FAIL() << "bitrate 5 accepted";
  } catch (const RunConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("d.yaml:10: key 'can.bitrate'"), std::string::npos) << e.what();
  }
  try {
    (void)load_run_config_from_string("robot: minh2020\nduration: 0.1\ntrajectory: {type: minh2020_circle, radius: 0.05, frequency: 1.0, z: -0.2}\ncontroller: {type: joint_pid, kp: 1, ki: 0, kd: 1}\ncan: {axes: []}\n", "e.yaml", buses(), {robots});
    FAIL() << "a delta with CAN drives accepted";
  } catch (const RunConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("3-PRS"), std::string::npos) << e.what();
  }
}

/// The error a bus text gives, or "" when it loads.
std::string error_of(const std::string& yaml, const BusContext& context = huang_context()) {
  try {
    (void)parse_bus_description(yaml, "bus.yaml", buses(), context);
  } catch (const RunConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kAxes12 =
    "axes:\n"
    "  - {node_id: 1, slider: 0, mode: cst}\n"
    "  - {node_id: 2, slider: 1, mode: cst}\n";

struct BadBus {
  const char* what;
  std::string yaml;
  std::string expected;  ///< a substring of the message, with file:line and key
};

TEST(BusDescription, EveryErrorNamesTheFileTheLineAndTheKey) {
  const BadBus cases[] = {
      {"syntax", "axes: [\n", "bus.yaml:2: YAML syntax error"},
      {"not a mapping", "- 1\n", "bus.yaml: a bus description must be a YAML mapping"},
      {"unknown top key", "bitrat: 5\n" + kAxes12, "bus.yaml:1: key 'bitrat': unknown key"},
      {"no axes", "bitrate: 1000000\n", "key 'axes': missing"},
      {"two axes", kAxes12, "bus.yaml:2: key 'axes': must list the three slider drives"},
      {"unknown axis key", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, nodeid: 3}\n",
       "bus.yaml:4: key 'axes[2].nodeid': unknown key"},
      {"missing node id", kAxes12 + "  - {slider: 2, mode: cst}\n", "bus.yaml:4: key 'axes[2].node_id': missing"},
      {"node id range", kAxes12 + "  - {node_id: 128, slider: 2, mode: cst}\n",
       "bus.yaml:4: key 'axes[2].node_id': must be in 1..127"},
      {"node id text", kAxes12 + "  - {node_id: three, slider: 2, mode: cst}\n",
       "key 'axes[2].node_id': must be a whole number"},
      {"bad mode", kAxes12 + "  - {node_id: 3, slider: 2, mode: pp}\n",
       "bus.yaml:4: key 'axes[2].mode': must be cst (torque), csp (position) or csv (velocity)"},
      {"slider twice", kAxes12 + "  - {node_id: 3, slider: 1, mode: cst}\n",
       "bus.yaml:4: key 'axes[2].slider': slider 1 is already driven by the axis at line 3"},
      {"node twice", kAxes12 + "  - {node_id: 2, slider: 2, mode: cst}\n",
       "bus.yaml:4: key 'axes[2].node_id': node 2 is already the axis at line 3"},
      {"node is the master", "master_node_id: 3\n" + kAxes12 + "  - {node_id: 3, slider: 2, mode: cst}\n",
       "key 'axes[2].node_id': node 3 is the master's"},
      {"csp without its loop", kAxes12 + "  - {node_id: 3, slider: 2, mode: csp}\n",
       "key 'axes[2].inner_loop.kp_N_per_m': a csp drive needs its position loop gain"},
      {"csv without its loop", kAxes12 + "  - {node_id: 3, slider: 2, mode: csv, inner_loop: {kp_N_per_m: 5}}\n",
       "key 'axes[2].inner_loop.kv_N_s_per_m': a csv drive needs its velocity loop gain"},
      {"a loop on cst", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, inner_loop: {kp_N_per_m: 5}}\n",
       "key 'axes[2].inner_loop': is the model of a CSP or CSV drive's own loop"},
      {"incremental without homing",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, encoder: {type: incremental}}\n",
       "key 'axes[2].encoder.type': an incremental encoder needs homing"},
      {"offset and homing",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, position_offset_m: 0.1, "
                 "homing: {method: current-position, home_height_m: 0.2}}\n",
       "key 'axes[2].position_offset_m': give position_offset_m (a stored offset) or homing, not both"},
      {"homing without height", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, homing: {method: 37}}\n",
       "key 'axes[2].homing.home_height_m': missing"},
      {"unknown homing method",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, homing: {method: index-pulse, home_height_m: 0.2}}\n",
       "key 'axes[2].homing.method': must be current-position, home-switch-positive"},
      {"switch without speed",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, homing: {method: home-switch-negative, home_height_m: 0.2}}\n",
       "key 'axes[2].homing.switch_speed_mps': a home-switch method searches at this speed"},
      {"direction", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, encoder: {direction: 0}}\n",
       "key 'axes[2].encoder.direction': must be 1 or -1"},
      {"pdo object", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, tpdo1: [0x6041, 0x6064, 0x1234]}\n",
       "key 'axes[2].tpdo1[2]': not an object the master maps"},
      {"pdo too long", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, tpdo1: [0x6041, 0x6064, 0x606C]}\n",
       "key 'axes[2].tpdo1': maps 80 bits: a CAN frame holds 64"},
      {"pdo without target", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, rpdo: [0x6040, 0x607A]}\n",
       "bus.yaml:4: key 'axes[2]': the master cannot run this bus: rpdo: mode cst needs its target 0x6071 mapped"},
      {"drive watches a silent master", "heartbeat_ms: 0\n" + kAxes12 + "  - {node_id: 3, slider: 2, mode: cst}\n",
       "key 'axes[0]': the master cannot run this bus: master_heartbeat_timeout_ms 300: the master's heartbeat comes "
       "every 0 ms (never)"},
      {"homing without the master watched",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, master_heartbeat_timeout_ms: 0, "
                 "homing: {method: current-position, home_height_m: 0.2}}\n",
       "bus.yaml:4: key 'axes[2]': the master cannot run this bus: homing needs the drive to watch the master"},
      {"homing speed overflow",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, encoder: {counts_per_rev: 1e9}, "
                 "homing: {method: home-switch-positive, home_height_m: 0.2, switch_speed_mps: 9}}\n",
       "key 'axes[2].homing.switch_speed_mps': is "},
      {"extra write to a master object",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, sdo: [{index: 0x1017, bytes: 2, value: 50}]}\n",
       "key 'axes[2].sdo[0].index': the master writes this object itself (heartbeat_ms)"},

      {"limits", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, software_limits_m: [0.5, 0.1]}\n",
       "key 'axes[2].software_limits_m': min must be below max"},
      {"sdo value", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, sdo: [{index: 0x2001, bytes: 1, value: 300}]}\n",
       "key 'axes[2].sdo[0].value': does not fit in 1 bytes"},
      {"sync period", "sync_period_us: 500\n" + kAxes12 + "  - {node_id: 3, slider: 2, mode: cst}\n",
       "bus.yaml:1: key 'sync_period_us': 500 us, but the loop runs every 1000 us"},
      {"heartbeats", "heartbeat_timeout_ms: 50\n" + kAxes12 + "  - {node_id: 3, slider: 2, mode: cst}\n",
       "the master cannot run this bus: heartbeat_timeout_ms 50"},
      {"bus load", "bitrate: 250000\n" + kAxes12 + "  - {node_id: 3, slider: 2, mode: cst}\n",
       "the master cannot run this bus: bus load"},
      {"eds missing", kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, eds: nothere.eds}\n",
       "key 'axes[2].eds':"},
      {"eds lacks the mapped object",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, eds: ../eds/pkm-position-drive.eds}\n",
       "key 'axes[2].eds': rpdo: "},
      {"eds lacks the mode",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: csv, eds: ../eds/pkm-position-drive.eds, tpdo1: [0x6041, 0x6064],"
                 " inner_loop: {kv_N_s_per_m: 10}}\n",
       "key 'axes[2].eds': "},
      {"eds refuses an extra write",
       kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, eds: ../eds/pkm-sim-drive.eds, sdo: [{index: 0x1000, value: 1}]}\n",
       "key 'axes[2].eds': start-up write: "},
  };
  for (const BadBus& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string e = error_of(c.yaml);
    EXPECT_NE(e.find(c.expected), std::string::npos) << "message: " << e;
  }
}

TEST(BusDescription, NumbersAreDecimalOrHexNeverOctal) {
  const BusDescription b = parse_bus_description(kAxes12 + "  - {node_id: 010, slider: 2, mode: cst}\n", "b", buses(),
                                                 huang_context());
  EXPECT_EQ(b.master.drives[2].node_id, 10) << "YAML 1.2 reads 010 as ten";
  const BusDescription h = parse_bus_description(kAxes12 + "  - {node_id: 0x1A, slider: 2, mode: cst}\n", "b", buses(),
                                                 huang_context());
  EXPECT_EQ(h.master.drives[2].node_id, 26);
}

TEST(BusDescription, EdsChecksNameTheObjectAndTheFile) {
  const std::string e = error_of(kAxes12 + "  - {node_id: 3, slider: 2, mode: cst, eds: ../eds/pkm-position-drive.eds}\n");
  EXPECT_NE(e.find("0x6071"), std::string::npos) << e;
  EXPECT_NE(e.find("pkm-position-drive.eds"), std::string::npos) << e;
  const std::string m = error_of(kAxes12 + "  - {node_id: 3, slider: 2, mode: csv, eds: ../eds/pkm-position-drive.eds,"
                                           " tpdo1: [0x6041, 0x6064], inner_loop: {kv_N_s_per_m: 10}}\n");
  // Either the velocity target is absent from the position drive's dictionary, or 0x6502 lacks csv.
  EXPECT_TRUE(m.find("0x60FF") != std::string::npos || m.find("0x6502") != std::string::npos) << m;
  // A position drive in CSP with a mapping it has loads.
  EXPECT_EQ(error_of(kAxes12 + "  - {node_id: 3, slider: 2, mode: csp, eds: ../eds/pkm-position-drive.eds,"
                               " tpdo1: [0x6041, 0x6064], inner_loop: {kp_N_per_m: 1e5}}\n"),
            "");
}

TEST(BusDescription, RatedTorqueComesFromTheBusFileThenTheEdsThenTheRobot) {
  const std::string base = kAxes12 + "  - {node_id: 3, slider: 2, mode: cst";
  const BusDescription own = parse_bus_description(base + ", rated_torque_Nm: 0.64}\n", "b", buses(), huang_context());
  EXPECT_DOUBLE_EQ(own.axes[2].units.rated_torque_Nm(), 0.64);
  const BusDescription robot = parse_bus_description(base + "}\n", "b", buses(), huang_context());
  EXPECT_DOUBLE_EQ(robot.axes[2].units.rated_torque_Nm(), huang_context().actuator.rated_torque_Nm);
  const BusDescription eds =
      parse_bus_description(base + ", eds: ../eds/pkm-sim-drive.eds, rated_torque_Nm: eds}\n", "b", buses(), huang_context());
  EXPECT_DOUBLE_EQ(eds.axes[2].units.rated_torque_Nm(), 1.0) << "0x6076 = 1000 mN·m in pkm-sim-drive.eds";
  EXPECT_NE(error_of(base + ", rated_torque_Nm: eds}\n").find("names no eds"), std::string::npos);
  // 0x6072 'auto' follows the axis's rated torque.
  EXPECT_LT(own.master.drives[2].max_torque_permille, robot.master.drives[2].max_torque_permille);
}

}  // namespace
}  // namespace pkm::runs
