/// \file run_config.cpp
/// The run-file loader (docs/control.md §Run files): schema walk with
/// unknown-key detection; every error names file, line and key.

#include "pkm/runs/run_config.hpp"

#include "pkm/io/csv.hpp"
#include "pkm/io/input_file.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/io/robot_names.hpp"
#include "pkm/prs3/parameter_check.hpp"
#include "bus_config_yaml.hpp"
#include "yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

namespace pkm::runs {

namespace {

using detail::line_of;
using detail::Reader;
using io::CsvError;
using io::CsvTable;
using io::Mechanism;
using io::load_robot;
using io::read_csv;

std::string compose(const std::string& file, const std::string& key, const std::string& reason, int line) {
  std::string m = file;
  if (line > 0) m += ":" + std::to_string(line);
  m += ": ";
  if (!key.empty()) m += "key '" + key + "': ";
  // Keys and values come from the file: nothing but printable text reaches
  // the terminal (docs/robustness.md, echoes).
  return printable(m + reason, 4096);
}

constexpr double kDeg = std::numbers::pi / 180.0;

/// Angles: `alpha` in rad or `alpha_deg` in degrees.
double angle(const Reader& rd, const YAML::Node& map, const std::string& name, const std::string& prefix,
             double fallback) {
  if (map[name] && map[name + "_deg"]) rd.fail(prefix + name, "give " + name + " or " + name + "_deg, not both", map[name]);
  if (map[name + "_deg"]) return rd.number(map[name + "_deg"], prefix + name + "_deg") * kDeg;
  return rd.number(map, name, prefix, fallback);
}

std::string resolve_robot(const std::string& value, const std::string& base_dir,
                          const std::vector<std::string>& dirs) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates{fs::path(base_dir) / value, fs::path(value)};
  for (const auto& d : dirs) {
    candidates.push_back(fs::path(d) / value);
    candidates.push_back(fs::path(d) / (value + ".yaml"));
  }
  for (const auto& c : candidates) {
    // The error_code form: a name the file system refuses (too long, …) is
    // just not a candidate; load_robot then names it (fuzz_run_file: the
    // throwing form let std::filesystem::filesystem_error escape the loader).
    std::error_code error;
    if (fs::is_regular_file(c, error)) return c.string();
  }
  return value;
}

/// A bare robot name (no '/') that resolve_robot found nowhere: a robot file
/// error (as load_robot's would be) at the run file's key, naming what exists
/// (issue #16: the closest name, the list).
void check_robot_found(const Reader& rd, const std::string& key, const std::string& value,
                       const std::string& resolved, const std::vector<std::string>& dirs, const YAML::Node& at) {
  if (resolved != value || value.find('/') != std::string::npos) return;
  std::error_code error;
  if (std::filesystem::exists(value, error)) return;  // a file here: load_robot reads or names it
  throw io::RobotFileError(rd.file(), key, io::unknown_robot_message(value, dirs), line_of(at));
}

/// The given rate columns of a CSV trajectory agree with its positions
/// (issue #18, defect 1: a `ddz` column that contradicted `z` drove the
/// slider out of its stroke): at every row the finite difference of the
/// positions (of the velocities) must match the velocity (acceleration)
/// column to 5 % of the column's scale, max |given| + max |difference|, plus
/// a floor of 1e-6 (1e-4 for accelerations) in SI units. Interior rows use
/// the central difference, the first and the last row the second-order
/// one-sided one (the table's end values are what the reference holds after
/// it ends); a two-row table, the one difference for both rows. A smooth
/// table sampled at ≥ 10 samples per period of its fastest harmonic passes
/// (the central difference's error is (ωΔt)²/6 of the amplitude: 6.6 % at
/// 10, 0.07 % at 100; the one-sided one's twice that); `pkm excite` writes
/// 1000. A difference that overflows (rows 1e-310 s apart) is refused too.
/// Throws CsvError naming the row and column.
void check_rates_match_positions(const std::string& path, const std::vector<std::string>& axes,
                                 const std::vector<double>& time, const std::vector<control::TrajectorySample>& s) {
  const std::size_t n = time.size();
  if (n < 2) return;
  for (int order = 1; order <= 2; ++order) {
    for (int i = 0; i < 3; ++i) {
      const auto value = [&](std::size_t k) { return order == 1 ? s[k].q[i] : s[k].qd[i]; };
      const auto given = [&](std::size_t k) { return order == 1 ? s[k].qd[i] : s[k].qdd[i]; };
      // The derivative of `value` at row k from its neighbours.
      const auto difference = [&](std::size_t k) {
        if (n == 2) return (value(1) - value(0)) / (time[1] - time[0]);
        if (k > 0 && k + 1 < n) return (value(k + 1) - value(k - 1)) / (time[k + 1] - time[k - 1]);
        // Second-order one-sided, on rows a, b, c (k = a) or c, b, a (k = a, the last).
        const std::size_t a = k, b = k == 0 ? 1 : n - 2, c = k == 0 ? 2 : n - 3;
        const double h1 = time[b] - time[a], h2 = time[c] - time[b];  // both negative at the last row
        return -(2 * h1 + h2) / (h1 * (h1 + h2)) * value(a) + (h1 + h2) / (h1 * h2) * value(b) -
               h1 / (h2 * (h1 + h2)) * value(c);
      };
      const std::string column = (order == 1 ? "d" : "dd") + axes[static_cast<std::size_t>(i)];
      const std::string from = (order == 1 ? "" : "d") + axes[static_cast<std::size_t>(i)];
      double scale = 0, worst = -1, worst_difference = 0;
      std::size_t worst_row = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const double d = difference(k);
        if (!std::isfinite(d)) {
          throw CsvError(path, "data row " + std::to_string(k + 1) + ": the difference of '" + from +
                                   "' over the neighbouring rows is not finite (rows too close in t?)");
        }
        scale = std::max({scale, std::abs(given(k)), std::abs(d)});
        const double error = std::abs(given(k) - d);
        if (error > worst) {
          worst = error;
          worst_row = k;
          worst_difference = d;
        }
      }
      const double tolerance = 0.05 * scale + (order == 1 ? 1e-6 : 1e-4);
      if (!(worst <= tolerance)) {
        throw CsvError(path, "data row " + std::to_string(worst_row + 1) + ": column '" + column + "' = " +
                                 io::format_csv_number(given(worst_row)) + " contradicts '" + from +
                                 "' (its finite difference is " + io::format_csv_number(worst_difference) +
                                 "; tolerance 5 % of the column's scale): fix the rates or leave all six out");
      }
    }
  }
}

/// trajectory {type: csv, file}: a table with t and the three task
/// coordinates ((z, alpha, beta) or (x, y, z)), optionally their rates d* and
/// accelerations dd* (else central differences, TableTrajectory::from_positions);
/// other columns are ignored, so a `pkm excite` output is used as written.
control::TableTrajectory read_csv_trajectory(const Reader& rd, const YAML::Node& t, bool is_delta,
                                             const std::string& base_dir) {
  const std::string value = rd.text(t, "file", "trajectory.", "");
  if (value.empty()) rd.fail("trajectory.file", "missing (a CSV file, relative to the run file)", t);
  const std::filesystem::path relative = std::filesystem::path(base_dir) / value;
  std::error_code missing;
  const std::string path = std::filesystem::path(value).is_absolute() || !std::filesystem::exists(relative, missing)
                               ? value
                               : relative.string();
  const std::vector<std::string> axes =
      is_delta ? std::vector<std::string>{"x", "y", "z"} : std::vector<std::string>{"z", "alpha", "beta"};
  try {
    const CsvTable table = read_csv(path);
    std::vector<std::string> q_names{"t"};
    q_names.insert(q_names.end(), axes.begin(), axes.end());
    const std::vector<std::size_t> q_cols = table.columns_of(q_names);
    auto all = [&](const std::string& prefix) {
      for (const std::string& a : axes) {
        if (!table.find_column(prefix + a)) return false;
      }
      return true;
    };
    auto any = [&](const std::string& prefix) {
      for (const std::string& a : axes) {
        if (table.find_column(prefix + a)) return true;
      }
      return false;
    };
    const bool rates = all("d") && all("dd");
    // Rates are all given or none (issue #18, defect 11: velocity columns
    // without accelerations were silently ignored, even NaN).
    if (!rates && (any("d") || any("dd"))) {
      throw CsvError(path, "has some of the rate columns d" + axes[0] + ", d" + axes[1] + ", d" + axes[2] + ", dd" +
                               axes[0] + ", dd" + axes[1] + ", dd" + axes[2] +
                               " but not all six: give every velocity and acceleration, or none (then central "
                               "differences of the positions)");
    }
    std::vector<std::size_t> d_cols, dd_cols;
    if (rates) {
      d_cols = table.columns_of({"d" + axes[0], "d" + axes[1], "d" + axes[2]});
      dd_cols = table.columns_of({"dd" + axes[0], "dd" + axes[1], "dd" + axes[2]});
    }
    const std::size_t n = table.row_count();
    if (n < 2) throw CsvError(path, "a trajectory table needs at least 2 rows, got " + std::to_string(n));
    std::vector<double> time(n);
    std::vector<Vec3<double>> q(n);
    std::vector<control::TrajectorySample> samples(n);
    for (std::size_t r = 0; r < n; ++r) {
      const std::vector<double>& row = table.rows[r];
      time[r] = row[q_cols[0]];
      if (r > 0 && !(time[r] > time[r - 1])) {
        throw CsvError(path, "data row " + std::to_string(r + 1) + ": t must increase");
      }
      for (int i = 0; i < 3; ++i) {
        q[r][i] = row[q_cols[static_cast<std::size_t>(1 + i)]];
        samples[r].q[i] = q[r][i];
        if (rates) {
          samples[r].qd[i] = row[d_cols[static_cast<std::size_t>(i)]];
          samples[r].qdd[i] = row[dd_cols[static_cast<std::size_t>(i)]];
        }
      }
      const bool finite = std::isfinite(time[r]) && q[r].allFinite() &&
                          (!rates || (samples[r].qd.allFinite() && samples[r].qdd.allFinite()));
      if (!finite) throw CsvError(path, "data row " + std::to_string(r + 1) + ": a value is not finite");
    }
    if (rates) check_rates_match_positions(path, axes, time, samples);
    return rates ? control::TableTrajectory(std::move(time), std::move(samples))
                 : control::TableTrajectory::from_positions(std::move(time), q);
  } catch (const CsvError& e) {
    rd.fail("trajectory.file", e.what(), t["file"]);
  }
}

control::Trajectory read_trajectory(const Reader& rd, const YAML::Node& t, bool is_delta, std::string& type,
                                    const std::string& base_dir) {
  const std::string p = "trajectory.";
  type = rd.text(t, "type", p, "");
  control::Trajectory out;
  std::set<std::string> common{"type", "offset"};
  auto keys = [&](std::set<std::string> extra) {
    extra.insert(common.begin(), common.end());
    rd.check_keys(t, "trajectory", extra);
  };
  if (type == "hold") {
    keys({"pose"});
    out.kind = control::HoldPose{rd.vec3(t, "pose", p, Vec3<double>::Zero())};
  } else if (type == "huang2025_smc") {
    keys({"z_gain"});
    control::Huang2025SlidingMode k;
    k.z_gain_m_s2 = rd.number(t, "z_gain", p, k.z_gain_m_s2);
    out.kind = k;
  } else if (type == "huang2025_exp54") {
    keys({});
    out.kind = control::Huang2025Experiment54{};
  } else if (type == "huang2025_exp55") {
    keys({});
    out.kind = control::Huang2025Experiment55{};
  } else if (type == "chen2021_cone") {
    keys({"amplitude", "amplitude_deg", "omega", "z"});
    control::Chen2021Cone k;
    k.amplitude_rad = angle(rd, t, "amplitude", p, k.amplitude_rad);
    k.omega_rad_s = rd.number(t, "omega", p, k.omega_rad_s);
    k.z_m = rd.number(t, "z", p, k.z_m);
    out.kind = k;
  } else if (type == "minh2020_circle") {
    keys({"radius", "frequency", "z"});
    control::Minh2020Circle k;
    k.radius_m = rd.number(t, "radius", p, k.radius_m);
    k.frequency_hz = rd.positive(t, "frequency", p, k.frequency_hz);
    k.z_m = rd.number(t, "z", p, k.z_m);
    out.kind = k;
  } else if (type == "quintic") {
    keys({"start", "goal", "t0", "duration"});
    control::QuinticMove k;
    k.start = rd.vec3(t, "start", p, k.start);
    k.goal = rd.vec3(t, "goal", p, k.goal);
    k.t0_s = rd.number(t, "t0", p, 0);
    k.duration_s = rd.positive(t, "duration", p, 1);
    out.kind = k;
  } else if (type == "csv") {
    keys({"file"});
    out.kind = read_csv_trajectory(rd, t, is_delta, base_dir);
  } else if (type.empty()) {
    rd.fail("trajectory.type", "missing", t);
  } else {
    rd.fail("trajectory.type", "unknown trajectory '" + type +
                                   "' (hold, huang2025_smc, huang2025_exp54, huang2025_exp55, chen2021_cone, "
                                   "minh2020_circle, quintic, csv)",
            t["type"]);
  }
  out.offset = rd.vec3(t, "offset", p, Vec3<double>::Zero());
  return out;
}

void read_controller(const Reader& rd, const YAML::Node& c, RunConfig& cfg, bool is_delta) {
  const std::string p = "controller.";
  rt::LoopConfig& L = cfg.loop;
  const std::string type = rd.text(c, "type", p, "");
  const std::set<std::string> common{"type",          "gravity_feedforward", "friction_feedforward",
                                     "estimator_bandwidth", "watchdog_timeout", "model",
                                     "disturbance_compensation", "scalar"};
  auto keys = [&](std::set<std::string> extra) {
    extra.insert(common.begin(), common.end());
    rd.check_keys(c, "controller", extra);
  };
  if (type == "joint_pid") {
    keys({"kp", "ki", "kd", "derivative_filter", "output_limit", "integral_limit"});
    L.controller = rt::ControllerKind::kJointPid;
    const Vec3<double> kp = rd.vec3(c, "kp", p, Vec3<double>::Zero());
    const Vec3<double> ki = rd.vec3(c, "ki", p, Vec3<double>::Zero());
    const Vec3<double> kd = rd.vec3(c, "kd", p, Vec3<double>::Zero());
    const Vec3<double> tf = rd.vec3(c, "derivative_filter", p, Vec3<double>::Constant(0.002));
    const Vec3<double> ol = rd.vec3(c, "output_limit", p, Vec3<double>::Constant(INFINITY));
    const Vec3<double> il = rd.vec3(c, "integral_limit", p, Vec3<double>::Constant(INFINITY));
    for (int i = 0; i < 3; ++i) L.pid[i] = {kp[i], ki[i], kd[i], tf[i], ol[i], il[i]};
  } else if (type == "computed_torque") {
    keys({"kp", "ki", "kd", "integral_limit"});
    L.controller = rt::ControllerKind::kComputedTorque;
    L.computed_torque.kp = rd.vec3(c, "kp", p, L.computed_torque.kp);
    L.computed_torque.kd = rd.vec3(c, "kd", p, L.computed_torque.kd);
    L.computed_torque.ki = rd.vec3(c, "ki", p, L.computed_torque.ki);
    L.computed_torque.integral_limit_m_s = rd.number(c, "integral_limit", p, INFINITY);
  } else if (type == "sliding_mode") {
    keys({"c", "epsilon", "kappa", "c_integral", "boundary_layer"});
    L.controller = rt::ControllerKind::kSlidingMode;
    auto& g = L.sliding_mode;
    g.c = rd.vec3(c, "c", p, g.c);
    g.epsilon = rd.vec3(c, "epsilon", p, g.epsilon);
    g.kappa = rd.vec3(c, "kappa", p, g.kappa);
    g.c_integral = rd.vec3(c, "c_integral", p, g.c_integral);
    g.boundary_layer = rd.vec3(c, "boundary_layer", p, g.boundary_layer);
  } else if (type == "decoupling") {
    keys({"virtual_input", "virtual_input_deg"});
    L.controller = rt::ControllerKind::kDecoupling;
    if (c["virtual_input_deg"]) {
      // z̈ in m/s², α̈ and β̈ in deg/s².
      const Vec3<double> v = rd.vec3(c, "virtual_input_deg", p, Vec3<double>::Zero());
      L.virtual_input << v[0], v[1] * kDeg, v[2] * kDeg;
    } else {
      L.virtual_input = rd.vec3(c, "virtual_input", p, Vec3<double>::Zero());
    }
  } else if (type.empty()) {
    rd.fail("controller.type", "missing", c);
  } else {
    rd.fail("controller.type", "unknown controller '" + type + "' (joint_pid, computed_torque, sliding_mode, decoupling)",
            c["type"]);
  }
  if (is_delta && (type == "sliding_mode" || type == "decoupling")) {
    rd.fail("controller.type", "'" + type + "' is implemented for the 3-PRS only", c["type"]);
  }
  L.gravity_feedforward = rd.boolean(c, "gravity_feedforward", p, false);
  L.friction_feedforward = rd.boolean(c, "friction_feedforward", p, false);
  L.disturbance_compensation = rd.boolean(c, "disturbance_compensation", p, false);
  L.estimator.bandwidth_rad_s = rd.positive(c, "estimator_bandwidth", p, L.estimator.bandwidth_rad_s);
  const double watchdog_s = rd.positive(c, "watchdog_timeout", p, 0.01);
  if (watchdog_s > 3600) rd.fail("controller.watchdog_timeout", "must be at most 3600 s", c["watchdog_timeout"]);
  L.stall_timeout_ns = static_cast<rt::Nanoseconds>(watchdog_s * 1e9);
  const std::string model = rd.text(c, "model", p, "model1");
  if (model != "model1" && model != "model2") rd.fail("controller.model", "must be model1 or model2", c["model"]);
  cfg.delta_model2 = model == "model2";
  const std::string scalar = rd.text(c, "scalar", p, "double");
  if (scalar != "double" && scalar != "float") {
    rd.fail("controller.scalar", "must be double or float (got '" + scalar + "')", c["scalar"]);
  }
  cfg.controller_scalar = scalar == "float" ? ControllerScalar::kFloat : ControllerScalar::kDouble;
}

/// The state estimator: `estimator: {type: alpha_beta | model_observer, bandwidth,
/// disturbance, latency_periods}` (docs/control.md, "State estimation").
void read_estimator(const Reader& rd, const YAML::Node& e, control::EstimatorConfig& est) {
  const std::string p = "estimator.";
  rd.check_keys(e, "estimator", {"type", "bandwidth", "disturbance", "latency_periods"});
  const std::string type = rd.text(e, "type", p, "alpha_beta");
  if (type == "alpha_beta") {
    est.kind = control::EstimatorKind::kAlphaBeta;
    for (const char* key : {"disturbance", "latency_periods"}) {
      if (e[key]) rd.fail(p + key, "applies to type model_observer only", e[key]);
    }
  } else if (type == "model_observer") {
    est.kind = control::EstimatorKind::kModelObserver;
  } else {
    rd.fail("estimator.type", "unknown estimator '" + type + "' (alpha_beta, model_observer)", e["type"]);
  }
  est.bandwidth_rad_s = rd.positive(e, "bandwidth", p, est.bandwidth_rad_s);
  est.estimate_disturbance = rd.boolean(e, "disturbance", p, false);
  const double latency = rd.number(e, "latency_periods", p, 0);
  if (latency != 0 && latency != 1) rd.fail("estimator.latency_periods", "must be 0 or 1", e["latency_periods"]);
  est.latency_periods = static_cast<int>(latency);
}

}  // namespace

std::string run_length_problem(double duration_s, double rate_hz) {
  if (!std::isfinite(duration_s) || !(duration_s > 0)) return "the duration must be a finite number > 0 (s)";
  if (!std::isfinite(rate_hz) || !(rate_hz > 0)) return "the rate must be a finite number > 0 (Hz)";
  if (duration_s * rate_hz > kMaxRunCycles) {
    return "duration × rate = " + std::to_string(duration_s * rate_hz) + " cycles, more than the " +
           std::to_string(static_cast<long long>(kMaxRunCycles)) + " a run may have";
  }
  return {};
}

RunConfigError::RunConfigError(std::string file, std::string key, std::string reason, int line)
    : std::runtime_error(compose(file, key, reason, line)), key_(std::move(key)) {}

RunConfig load_run_config_from_string(const std::string& yaml_text, const std::string& file_label,
                                      const std::string& base_dir, const std::vector<std::string>& robot_dirs) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw RunConfigError(file_label, "", "YAML syntax error: " + e.msg, e.mark.is_null() ? 0 : e.mark.line + 1);
  }
  const Reader rd(file_label);
  if (!root || !root.IsMap()) throw RunConfigError(file_label, "", "a run file must be a YAML mapping");
  rd.check_keys(root, "", {"robot", "duration", "rate", "initial_pose", "trajectory", "controller", "estimator",
                           "plant", "limits", "timing", "description", "can"});
  RunConfig cfg;
  cfg.source_path = file_label;
  cfg.name = std::filesystem::path(file_label).stem().string();
  if (!root["robot"]) rd.fail("robot", "missing (a robot file path or a name in config/robots)", root);
  const std::string robot = rd.text(root, "robot", "", "");
  const std::string robot_path = resolve_robot(robot, base_dir, robot_dirs);
  check_robot_found(rd, "robot", robot, robot_path, robot_dirs, root["robot"]);
  cfg.robot = load_robot(robot_path);
  const bool is_delta = cfg.robot.mechanism == Mechanism::kLinearDelta3;

  cfg.duration_s = rd.positive(root, "duration", "", 1.0);
  cfg.rate_hz = rd.positive(root, "rate", "", 1000.0);
  if (const std::string why = run_length_problem(cfg.duration_s, cfg.rate_hz); !why.empty()) {
    rd.fail("duration", why, root["duration"] ? root["duration"] : root);
  }
  cfg.loop.period_ns = rt::period_from_rate(cfg.rate_hz);
  cfg.schedule.period_ns = cfg.loop.period_ns;

  if (const YAML::Node ip = root["initial_pose"]) {
    if (is_delta) {
      rd.check_keys(ip, "initial_pose", {"x", "y", "z"});
      // Read first, then assign: an error thrown inside an Eigen comma
      // initializer (<< a, b, c) aborts on its "too few coefficients" assert.
      const double x = rd.number(ip, "x", "initial_pose.", 0);
      const double y = rd.number(ip, "y", "initial_pose.", 0);
      cfg.initial_pose = Vec3<double>(x, y, rd.number(ip, "z", "initial_pose.", 0));
    } else {
      rd.check_keys(ip, "initial_pose", {"z", "alpha", "alpha_deg", "beta", "beta_deg"});
      const double z = rd.number(ip, "z", "initial_pose.", 0);
      const double alpha = angle(rd, ip, "alpha", "initial_pose.", 0);
      cfg.initial_pose = Vec3<double>(z, alpha, angle(rd, ip, "beta", "initial_pose.", 0));
    }
  }
  if (!root["trajectory"]) rd.fail("trajectory", "missing", root);
  cfg.loop.trajectory = read_trajectory(rd, root["trajectory"], is_delta, cfg.trajectory_type, base_dir);
  if (!root["controller"]) rd.fail("controller", "missing", root);
  read_controller(rd, root["controller"], cfg, is_delta);
  if (const YAML::Node e = root["estimator"]) {
    if (root["controller"]["estimator_bandwidth"]) {
      rd.fail("estimator", "controller.estimator_bandwidth is given too (use estimator.bandwidth)", e);
    }
    read_estimator(rd, e, cfg.loop.estimator);
  }

  // Limits: default to the robot file's.
  const double robot_force = is_delta ? cfg.robot.delta.limits.force_max_N : cfg.robot.prs3.limits.force_max_N;
  cfg.loop.limits.force_max_N = robot_force;
  cfg.loop.limits.slider_min_m = is_delta ? cfg.robot.delta.limits.slider_min_m : cfg.robot.prs3.limits.slider_min_m;
  cfg.loop.limits.slider_max_m = is_delta ? cfg.robot.delta.limits.slider_max_m : cfg.robot.prs3.limits.slider_max_m;
  const double robot_speed =
      is_delta ? cfg.robot.delta.limits.slider_speed_max_m_s : cfg.robot.prs3.limits.slider_speed_max_m_s;
  cfg.loop.limits.slider_speed_max_m_s = robot_speed;
  if (const YAML::Node l = root["limits"]) {
    rd.check_keys(l, "limits", {"force_max", "slew_rate", "slider_min", "slider_max", "slider_speed_max"});
    cfg.loop.limits.force_max_N = rd.number(l, "force_max", "limits.", robot_force);
    if (!(cfg.loop.limits.force_max_N > 0)) rd.fail("limits.force_max", "must be > 0 (N)", l["force_max"]);
    cfg.loop.limits.slew_rate_max_N_per_s = rd.number(l, "slew_rate", "limits.", INFINITY);
    if (!(cfg.loop.limits.slew_rate_max_N_per_s > 0)) rd.fail("limits.slew_rate", "must be > 0 (N/s)", l["slew_rate"]);
    cfg.loop.limits.slider_min_m = rd.number(l, "slider_min", "limits.", cfg.loop.limits.slider_min_m);
    cfg.loop.limits.slider_max_m = rd.number(l, "slider_max", "limits.", cfg.loop.limits.slider_max_m);
    if (!(cfg.loop.limits.slider_min_m < cfg.loop.limits.slider_max_m)) {
      rd.fail("limits.slider_min", "must be < limits.slider_max", l);
    }
    // A run may narrow the machine's stroke, not widen it: the robot file's
    // stroke is what the encoder-width check (0x6064) and the end stops hold to.
    const double robot_min = is_delta ? cfg.robot.delta.limits.slider_min_m : cfg.robot.prs3.limits.slider_min_m;
    const double robot_max = is_delta ? cfg.robot.delta.limits.slider_max_m : cfg.robot.prs3.limits.slider_max_m;
    if (cfg.loop.limits.slider_min_m < robot_min) {
      rd.fail("limits.slider_min", "is below the robot file's slider_min (" + io::format_csv_number(robot_min) +
                                       " m): a run may narrow the stroke, not widen it", l["slider_min"]);
    }
    if (cfg.loop.limits.slider_max_m > robot_max) {
      rd.fail("limits.slider_max", "is above the robot file's slider_max (" + io::format_csv_number(robot_max) +
                                       " m): a run may narrow the stroke, not widen it", l["slider_max"]);
    }
    cfg.loop.limits.slider_speed_max_m_s = rd.number(l, "slider_speed_max", "limits.", robot_speed);
    if (!(cfg.loop.limits.slider_speed_max_m_s > 0 && cfg.loop.limits.slider_speed_max_m_s <= robot_speed)) {
      rd.fail("limits.slider_speed_max", "must be > 0 m/s and at most the robot file's slider_speed_max",
              l["slider_speed_max"]);
    }
  }

  if (const YAML::Node pl = root["plant"]) {
    const std::string p = "plant.";
    rd.check_keys(pl, "plant",
                  {"robot", "method", "encoder_noise", "friction", "mismatch", "disturbance", "substeps", "seed",
                   "drive_path", "end_stops"});
    if (const YAML::Node es = pl["end_stops"]) {
      rd.check_keys(es, "plant.end_stops", {"enabled", "stiffness", "damping"});
      sim::EndStopParameters& stops = cfg.plant.end_stops;  // defaults: sim::EndStopParameters
      stops.enabled = rd.boolean(es, "enabled", "plant.end_stops.", stops.enabled);
      stops.stiffness_N_per_m = rd.number(es, "stiffness", "plant.end_stops.", stops.stiffness_N_per_m);
      stops.damping_s_per_m = rd.number(es, "damping", "plant.end_stops.", stops.damping_s_per_m);
      if (!(stops.stiffness_N_per_m > 0 && stops.stiffness_N_per_m <= 1e9)) {
        rd.fail("plant.end_stops.stiffness", "must be in (0, 1e9] N/m", es["stiffness"] ? es["stiffness"] : es);
      }
      if (!(stops.damping_s_per_m >= 0 && stops.damping_s_per_m <= 100)) {
        rd.fail("plant.end_stops.damping", "must be in [0, 100] s/m", es["damping"] ? es["damping"] : es);
      }
    }
    if (const YAML::Node dp = pl["drive_path"]) {
      if (is_delta) rd.fail("plant.drive_path", "is modelled for the 3-PRS plant only", dp);
      rd.check_keys(dp, "plant.drive_path", {"permille_torque", "feedback_latency"});
      cfg.plant.permille_torque = rd.boolean(dp, "permille_torque", "plant.drive_path.", false);
      cfg.plant.feedback_latency = rd.boolean(dp, "feedback_latency", "plant.drive_path.", false);
    }
    if (pl["robot"]) {
      // Resolved like the top-level robot; the same machine up to inertia,
      // payload and friction, so the controller's kinematics and encoder
      // decoding stay right (docs/control.md, plant.robot).
      if (is_delta) rd.fail("plant.robot", "a plant robot is implemented for the 3-PRS only", pl["robot"]);
      const std::string value = rd.text(pl, "robot", p, "");
      const std::string plant_path = resolve_robot(value, base_dir, robot_dirs);
      check_robot_found(rd, "plant.robot", value, plant_path, robot_dirs, pl["robot"]);
      io::RobotDescription plant_robot = load_robot(plant_path);
      if (plant_robot.mechanism != Mechanism::kPrs3) {
        rd.fail("plant.robot", "'" + value + "' is not a 3-PRS robot file", pl["robot"]);
      }
      if (const auto problem = check_same_geometry(plant_robot.prs3, cfg.robot.prs3)) {
        rd.fail("plant.robot", "'" + value + "' differs from the controller's robot '" + cfg.robot.name + "' in " +
                                   problem->key + " (" + problem->reason +
                                   "); a plant robot may differ in inertia, payload, friction and drive force only",
                pl["robot"]);
      }
      cfg.plant.robot = std::move(plant_robot);
    }
    const std::string method = rd.text(pl, "method", p, "ida");
    if (method == "ida") {
      cfg.plant.method = PlantMethod::kIda;
    } else if (method == "ode") {
      cfg.plant.method = PlantMethod::kOde;
    } else {
      rd.fail("plant.method", "must be ida or ode (got '" + method + "')", pl["method"]);
    }
    cfg.plant.encoder_noise_counts = rd.number(pl, "encoder_noise", p, 0);
    if (cfg.plant.encoder_noise_counts < 0) rd.fail("plant.encoder_noise", "must be >= 0", pl["encoder_noise"]);
    cfg.plant.friction = rd.boolean(pl, "friction", p, false);
    cfg.plant.substeps = static_cast<int>(rd.whole(pl, "substeps", p, 1, 1, 10000));
    cfg.plant.seed = static_cast<std::uint64_t>(rd.whole(pl, "seed", p, 1, 0, 1LL << 53));  // exact in a double
    if (const YAML::Node m = pl["mismatch"]) {
      const std::string mp = "plant.mismatch.";
      rd.check_keys(m, "plant.mismatch", {"inertia", "platform_mass", "platform_inertia", "rod_mass", "rod_inertia",
                                          "slider_mass", "rotor_inertia"});
      const double all = rd.positive(m, "inertia", mp, 1.0);
      auto& mm = cfg.plant.mismatch;
      mm.platform_mass = rd.positive(m, "platform_mass", mp, all);
      mm.platform_inertia = rd.positive(m, "platform_inertia", mp, all);
      mm.rod_mass = rd.positive(m, "rod_mass", mp, all);
      mm.rod_inertia = rd.positive(m, "rod_inertia", mp, all);
      mm.slider_mass = rd.positive(m, "slider_mass", mp, all);
      mm.rotor_inertia = rd.positive(m, "rotor_inertia", mp, all);
    }
    if (const YAML::Node d = pl["disturbance"]) {
      rd.check_keys(d, "plant.disturbance", {"type", "scale"});
      const std::string type = rd.text(d, "type", "plant.disturbance.", "none");
      if (type == "none") {
        cfg.plant.disturbance = Disturbance::kNone;
      } else if (type == "minh2020") {
        if (!is_delta) rd.fail("plant.disturbance.type", "minh2020 is defined for the linear delta only", d["type"]);
        cfg.plant.disturbance = Disturbance::kMinh2020;
      } else {
        rd.fail("plant.disturbance.type", "must be none or minh2020 (got '" + type + "')", d["type"]);
      }
      cfg.plant.disturbance_scale = rd.number(d, "scale", "plant.disturbance.", 1.0);
    }
  }

  if (const YAML::Node t = root["timing"]) {
    const std::string p = "timing.";
    rd.check_keys(t, "timing", {"overrun", "max_catch_up", "fifo_priority", "lock_memory", "prefault_stack_kib", "cpu",
                                "inject_overrun_every"});
    const double every = rd.number(t, "inject_overrun_every", p, 0);
    if (!(every >= 0 && every <= 1e9) || every != std::floor(every)) {
      rd.fail("timing.inject_overrun_every", "must be a whole number of cycles >= 0 (0: off)", t["inject_overrun_every"]);
    }
    cfg.inject_overrun_every = static_cast<std::uint32_t>(every);
    const std::string policy = rd.text(t, "overrun", p, "skip");
    if (policy == "skip") {
      cfg.schedule.policy = rt::OverrunPolicy::kSkip;
    } else if (policy == "catch_up") {
      cfg.schedule.policy = rt::OverrunPolicy::kCatchUp;
    } else if (policy == "stop") {
      cfg.schedule.policy = rt::OverrunPolicy::kStop;
    } else {
      rd.fail("timing.overrun", "must be skip, catch_up or stop (got '" + policy + "')", t["overrun"]);
    }
    cfg.schedule.max_catch_up = static_cast<int>(rd.whole(t, "max_catch_up", p, 10, 0, 1'000'000));
    cfg.realtime.fifo_priority = static_cast<int>(rd.whole(t, "fifo_priority", p, 0, 0, 99));  // 0: no SCHED_FIFO
    cfg.realtime.lock_memory = rd.boolean(t, "lock_memory", p, false);
    // Bounded: the loop thread's stack is 8 MiB; prefaulting beyond it (or a
    // negative size) crashed the run (issue #18, defect 3).
    const double prefault_kib = rd.number(t, "prefault_stack_kib", p, 0);
    if (!(prefault_kib >= 0 && prefault_kib <= 4096)) {
      rd.fail("timing.prefault_stack_kib", "must be in 0..4096 KiB (half the 8 MiB thread stack)", t["prefault_stack_kib"]);
    }
    cfg.realtime.prefault_stack_bytes = static_cast<std::size_t>(prefault_kib * 1024);
    cfg.realtime.cpu = static_cast<int>(rd.whole(t, "cpu", p, -1, -1, 1023));  // -1: no pinning; CPU_SETSIZE
  }
  // can: the bus description (inline) or a bus file relative to the run file (docs/canopen.md).
  if (const YAML::Node c = root["can"]) {
    if (cfg.robot.mechanism != Mechanism::kPrs3)
      rd.fail("can", "the CAN drives are the three sliders of a 3-PRS; " + cfg.robot.name + " is not one", c);
    BusContext context;
    context.actuator = cfg.robot.prs3.actuator;
    context.force_max_N = cfg.loop.limits.force_max_N;
    context.cycle_us = static_cast<std::uint32_t>(std::llround(static_cast<double>(cfg.loop.period_ns) * 1e-3));
    if (c.IsScalar()) {
      namespace fs = std::filesystem;
      const fs::path bus = fs::path(c.Scalar()).is_absolute() ? fs::path(c.Scalar()) : fs::path(base_dir) / c.Scalar();
      std::error_code ec;  // the non-throwing form: a name the file system refuses is an error, not an escape
      if (!fs::is_regular_file(bus, ec)) rd.fail("can", "no bus file " + bus.string(), c);
      cfg.bus = load_bus_description(bus.lexically_normal().string(), context);
    } else if (c.IsMap()) {
      cfg.bus = detail::read_bus_description(c, file_label, "can.", base_dir, context);
    } else {
      rd.fail("can", "must be a bus file name or a bus description (docs/canopen.md)", c);
    }
  }
  return cfg;
}

RunConfig load_run_config(const std::string& path, const std::vector<std::string>& robot_dirs) {
  std::string text;
  try {
    text = io::read_input_file(path, io::kMaxYamlFileBytes);
  } catch (const io::InputFileError& e) {
    throw RunConfigError(path, "", "cannot read the run file: " + e.reason());
  }
  return load_run_config_from_string(text, path, std::filesystem::path(path).parent_path().string(), robot_dirs);
}

}  // namespace pkm::runs
