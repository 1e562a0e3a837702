/// \file pkmcore.cpp
/// The Python module `pkmcore` (docs/python.md): robot files, kinematics,
/// Jacobians, workspace and ICI maps, inverse dynamics with reactions and
/// friction, and a lock-step closed-loop run from a run file, NumPy in and
/// out; dynamics.cpp, simulation.cpp and identification.cpp add the dynamics
/// terms, open-loop simulation and identification (bindings.hpp). Every batch
/// goes through the library's own batch functions (io::compute_ik_table and
/// friends, runs::assemble_run / execute_run), the ones `pkm ik`, `pkm id`,
/// `pkm run` call, so the numbers equal the CLI's and C++'s bit for bit. The
/// GIL is released while the library computes; library errors become
/// pkmcore.Error subclasses carrying the library's message.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pkm/core/status.hpp"
#include "pkm/delta/inverse_kinematics.hpp"
#include "pkm/delta/velocity_kinematics.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/dynamics_table.hpp"
#include "pkm/io/kinematics_table.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/io/robot_names.hpp"
#include "pkm/io/robot_writer.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"
#include "pkm/rt/control_loop.hpp"
#include "pkm/rt/cycle_record.hpp"
#include "pkm/rt/session.hpp"
#include "pkm/rt/telemetry_csv.hpp"
#include "pkm/rt/tracking_summary.hpp"
#include "pkm/runs/config_error.hpp"
#include "pkm/runs/run_assembly.hpp"
#include "pkm/runs/run_config.hpp"
#include "pkm/runs/run_setup_error.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace pkm::python {

namespace {

// ---- exceptions ---------------------------------------------------------

PyObject* g_error = nullptr;
PyObject* g_robot_file_error = nullptr;
PyObject* g_csv_error = nullptr;
PyObject* g_run_config_error = nullptr;
PyObject* g_run_setup_error = nullptr;

PyObject* add_exception(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("pkmcore.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module takes its own reference; ours stays for the translator
  return type;
}

void translate_exceptions(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const io::RobotFileError& e) {
    PyErr_SetString(g_robot_file_error, e.what());
  } catch (const io::CsvError& e) {
    PyErr_SetString(g_csv_error, e.what());
  } catch (const runs::RunConfigError& e) {
    PyErr_SetString(g_run_config_error, e.what());
  } catch (const runs::RunSetupError& e) {
    PyErr_SetString(g_run_setup_error, e.what());
  } catch (const std::runtime_error& e) {
    // pybind11's own error types (error_already_set, builtin_exception) are
    // not runtime_errors of the library: they pass through.
    if (dynamic_cast<const py::builtin_exception*>(&e) != nullptr) throw;
    if (dynamic_cast<const py::error_already_set*>(&e) != nullptr) throw;
    PyErr_SetString(g_error, e.what());
  }
}

/// A path as given, or a robot name ("huang2025") looked up in the shipped robot
/// directories, as the `pkm` command line resolves --robot.
std::string resolve_robot_path(const std::string& robot) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(robot, ec) || robot.find('/') != std::string::npos) return robot;
  const std::string file = robot.ends_with(".yaml") ? robot : robot + ".yaml";
  for (const std::string& dir : robot_directories()) {
    if (std::filesystem::is_regular_file(dir + "/" + file, ec)) return dir + "/" + file;
  }
  return robot;
}

}  // namespace

// ---- robot --------------------------------------------------------------

/// `pkm ik` on the rows of q.
Table Robot::inverse_kinematics(const Array& q) const {
  auto rows = rows_of(q, 3, "inverse_kinematics: q");
  Columns c = compute(io::ik_input_columns(d_.mechanism), std::move(rows),
                      [this](const io::CsvTable& t) { return io::compute_ik_table(d_, t); });
  return Table(std::move(c), groups());
}

/// `pkm fk [--guess z,alpha,beta]` on the rows of h.
Table Robot::forward_kinematics(const Array& h, std::optional<std::array<double, 3>> guess) const {
  auto rows = rows_of(h, 3, "forward_kinematics: h");
  io::FkTableOptions options;
  if (guess) {
    if (d_.mechanism != io::Mechanism::kPrs3) {
      throw py::value_error("forward_kinematics: guess: a linear delta's forward kinematics is closed form");
    }
    for (double v : *guess) {
      if (!std::isfinite(v)) throw py::value_error("forward_kinematics: guess: every value must be finite");
    }
    options.guess = Vec3<double>((*guess)[0], (*guess)[1], (*guess)[2]);
  }
  Columns c = compute(io::fk_input_columns(d_.mechanism), std::move(rows),
                      [this, &options](const io::CsvTable& t) { return io::compute_fk_table(d_, t, options); });
  return Table(std::move(c), groups());
}

/// `pkm id` on the rows of (q, qd, qdd).
Table Robot::inverse_dynamics(const Array& q, const Array& qd, const Array& qdd, bool friction,
                       std::optional<double> payload_mass, int max_iterations, double tolerance) const {
  if (is_delta()) throw py::value_error(d_.source_path + " is a linear_delta3: inverse_dynamics supports prs3 robots only");
  auto rq = rows_of(q, 3, "inverse_dynamics: q");
  auto rqd = rows_of(qd, 3, "inverse_dynamics: qd");
  auto rqdd = rows_of(qdd, 3, "inverse_dynamics: qdd");
  if (rq.size() != rqd.size() || rq.size() != rqdd.size()) {
    throw py::value_error("inverse_dynamics: q, qd and qdd must have the same number of rows (" +
                          std::to_string(rq.size()) + ", " + std::to_string(rqd.size()) + ", " +
                          std::to_string(rqdd.size()) + ")");
  }
  std::vector<std::vector<double>> rows(rq.size());
  for (std::size_t r = 0; r < rq.size(); ++r) {
    rows[r] = rq[r];
    rows[r].insert(rows[r].end(), rqd[r].begin(), rqd[r].end());
    rows[r].insert(rows[r].end(), rqdd[r].begin(), rqdd[r].end());
  }
  io::InverseDynamicsOptions o;
  o.friction = friction;
  o.payload_mass_kg = payload_mass;
  o.max_iterations = max_iterations;
  o.tolerance_N = tolerance;
  Columns c = compute(io::inverse_dynamics_input_columns(), std::move(rows), [this, &o](const io::CsvTable& t) {
    return io::compute_inverse_dynamics_table(d_, t, o);
  });
  auto g = groups();
  g["force"] = numbered("F");
  g["torque"] = numbered("tau");
  g["qd"] = {"dz", "dalpha", "dbeta"};
  g["qdd"] = {"ddz", "ddalpha", "ddbeta"};
  return Table(std::move(c), std::move(g));
}

/// An angle grid (start, stop, n) in rad: an end beyond a full turn is refused,
/// as `pkm` refuses it (docs/cli.md: almost certainly degrees; np.radians converts).
void check_angle_grid(const std::tuple<double, double, int>& grid, const char* what) {
  for (const double a : {std::get<0>(grid), std::get<1>(grid)}) {
    if (std::abs(a) > 2 * std::numbers::pi) {
      throw py::value_error(std::string(what) + ": " + std::to_string(a) +
                            " is more than a full turn; angles are rad (np.radians(...) for degrees)");
    }
  }
}

/// `pkm workspace`: the map at height z over the grid (first, second).
Table Robot::workspace(std::optional<double> z, std::optional<std::tuple<double, double, int>> first,
                std::optional<std::tuple<double, double, int>> second) const {
  io::WorkspaceScan scan = io::default_workspace_scan(d_);
  if (z) scan.z_m = *z;
  if (d_.mechanism == io::Mechanism::kPrs3) {  // (alpha, beta) in rad; the delta's (x, y) are lengths
    if (first) check_angle_grid(*first, "workspace: first (alpha)");
    if (second) check_angle_grid(*second, "workspace: second (beta)");
  }
  if (first) scan.first = {std::get<0>(*first), std::get<1>(*first), std::get<2>(*first)};
  if (second) scan.second = {std::get<0>(*second), std::get<1>(*second), std::get<2>(*second)};
  Columns c;
  {
    py::gil_scoped_release release;
    c = columns_of(io::compute_workspace_map(d_, scan));
  }
  const auto index = [&c](const char* name) {
    return static_cast<std::size_t>(std::find(c.names.begin(), c.names.end(), name) - c.names.begin());
  };
  const std::size_t reason = index("reason");
  if (reason < c.names.size()) {
    for (std::size_t r = 0; r < c.rows; ++r) {
      const double code = c.values[reason][r];
      if (code != 0.0) c.reasons[r] = io::reachability_name(d_.mechanism, static_cast<int>(code));
    }
  }
  return Table(std::move(c), groups());
}

/// `pkm ici`: the inertia-coupling map over (alpha, beta, z).
Table Robot::ici(std::tuple<double, double, int> alpha, std::tuple<double, double, int> beta,
          std::tuple<double, double, int> z) const {
  check_angle_grid(alpha, "ici: alpha");
  check_angle_grid(beta, "ici: beta");
  io::IciScan scan;
  scan.alpha = {std::get<0>(alpha), std::get<1>(alpha), std::get<2>(alpha)};
  scan.beta = {std::get<0>(beta), std::get<1>(beta), std::get<2>(beta)};
  scan.z = {std::get<0>(z), std::get<1>(z), std::get<2>(z)};
  Columns c;
  {
    py::gil_scoped_release release;
    c = columns_of(io::compute_ici_map(d_, scan));
  }
  auto g = groups();
  g["ici"] = numbered("ici");
  return Table(std::move(c), std::move(g));
}

/// ∂h/∂q (3-PRS, J_h_q) or ∂h/∂p (delta, J_h_p) at each row; NaN where the
/// inverse kinematics or the Jacobian fails (status says why).
py::tuple Robot::jacobian(const Array& q) const {
  auto rows = rows_of(q, 3, "jacobian: q");
  const std::size_t n = rows.size();
  std::vector<double> J(n * 9, std::numeric_limits<double>::quiet_NaN());
  std::vector<std::string> status(n);
  {
    py::gil_scoped_release release;
    if (is_delta()) {
      const delta::Model<double> model(d_.delta);
      delta::Configuration<double> config;
      delta::VelocityKinematics<double> vel;
      for (std::size_t r = 0; r < n; ++r) {
        const Vec3<double> p(rows[r][0], rows[r][1], rows[r][2]);
        KinematicsStatus s = delta::compute_inverse_kinematics(model, p, config);
        if (s == KinematicsStatus::kOk) s = delta::compute_velocity_kinematics(model, config, vel);
        status[r] = std::string(to_string(s));
        if (s == KinematicsStatus::kOk) store(vel.J_h_p, J.data() + 9 * r);
      }
    } else {
      const prs3::Model<double> model(d_.prs3);
      prs3::Configuration<double> config;
      prs3::VelocityKinematics<double> vel;
      for (std::size_t r = 0; r < n; ++r) {
        const Vec3<double> qr(rows[r][0], rows[r][1], rows[r][2]);
        KinematicsStatus s = prs3::compute_inverse_kinematics(model, qr, config);
        if (s == KinematicsStatus::kOk) s = prs3::compute_velocity_kinematics(model, config, vel);
        status[r] = std::string(to_string(s));
        if (s == KinematicsStatus::kOk) store(vel.J_h_q, J.data() + 9 * r);
      }
    }
  }
  py::array_t<double> out({static_cast<py::ssize_t>(n), py::ssize_t{3}, py::ssize_t{3}});
  std::copy(J.begin(), J.end(), out.mutable_data());
  py::array_t<bool> ok(static_cast<py::ssize_t>(n));
  for (std::size_t r = 0; r < n; ++r) ok.mutable_data()[r] = status[r] == to_string(KinematicsStatus::kOk);
  return py::make_tuple(out, ok, status);
}

py::object make_robot(io::RobotDescription description) { return py::cast(Robot(std::move(description))); }

void require_prs3(const Robot& robot, const char* method) {
  if (robot.is_delta()) {
    throw py::value_error(robot.description().source_path + " is a linear_delta3: " + method +
                          " supports prs3 robots only");
  }
}

std::vector<std::vector<std::vector<double>>> same_length_rows(
    const char* method, const std::vector<std::pair<const Array*, const char*>>& arrays) {
  std::vector<std::vector<std::vector<double>>> rows;
  for (const auto& [a, name] : arrays) rows.push_back(rows_of(*a, 3, (std::string(method) + ": " + name).c_str()));
  for (const auto& r : rows) {
    if (r.size() == rows.front().size()) continue;
    std::string names, counts;
    for (std::size_t k = 0; k < arrays.size(); ++k) {
      names += std::string(k == 0 ? "" : k + 1 == arrays.size() ? " and " : ", ") + arrays[k].second;
      counts += (k == 0 ? "" : ", ") + std::to_string(rows[k].size());
    }
    throw py::value_error(std::string(method) + ": " + names + " must have the same number of rows (" + counts + ")");
  }
  return rows;
}

/// Writes a 3-PRS robot file (io::save_robot: re-loaded before it replaces path).
void save_robot(const Robot& robot, const std::string& path, const std::string& comment) {
  require_prs3(robot, "save");
  py::gil_scoped_release release;
  io::save_robot(robot.description().prs3, path, comment);
}

namespace {

Robot load_robot(const std::string& path_or_name) {
  const std::string path = resolve_robot_path(path_or_name);
  // A bare name that is no file and no shipped robot: the closest name and the
  // shipped list, as `pkm --robot` says it (io::unknown_robot_message).
  std::error_code ec;
  if (path == path_or_name && path_or_name.find('/') == std::string::npos &&
      !std::filesystem::exists(path_or_name, ec)) {
    throw io::RobotFileError(path_or_name, "", io::unknown_robot_message(path_or_name, robot_directories()));
  }
  py::gil_scoped_release release;
  return Robot(io::load_robot(path));
}

// ---- run ----------------------------------------------------------------

/// The CSV columns of `pkm run --out`, in order, each with its value of a record.
struct RecordColumn {
  std::string name;
  double (*value)(const rt::CycleRecord&);
};

std::vector<RecordColumn> record_columns(const rt::AxisNames& axes) {
  using R = rt::CycleRecord;
  std::vector<double (*)(const R&)> f = {
      [](const R& r) { return r.t_s; },
      [](const R& r) { return r.q_ref[0]; }, [](const R& r) { return r.q_ref[1]; }, [](const R& r) { return r.q_ref[2]; },
      [](const R& r) { return r.q[0]; }, [](const R& r) { return r.q[1]; }, [](const R& r) { return r.q[2]; },
      [](const R& r) { return r.h_m[0]; }, [](const R& r) { return r.h_m[1]; }, [](const R& r) { return r.h_m[2]; },
      [](const R& r) { return r.force_N[0]; }, [](const R& r) { return r.force_N[1]; }, [](const R& r) { return r.force_N[2]; },
      [](const R& r) { return r.wake_latency_us; }, [](const R& r) { return r.compute_us; },
      [](const R& r) { return r.torque_Nm[0]; }, [](const R& r) { return r.torque_Nm[1]; }, [](const R& r) { return r.torque_Nm[2]; },
      [](const R& r) { return r.error[0]; }, [](const R& r) { return r.error[1]; }, [](const R& r) { return r.error[2]; },
      [](const R& r) { return r.surface[0]; }, [](const R& r) { return r.surface[1]; }, [](const R& r) { return r.surface[2]; },
      [](const R& r) { return r.q_true[0]; }, [](const R& r) { return r.q_true[1]; }, [](const R& r) { return r.q_true[2]; },
      [](const R& r) { return r.h_ref_m[0]; }, [](const R& r) { return r.h_ref_m[1]; }, [](const R& r) { return r.h_ref_m[2]; },
      [](const R& r) { return double(r.limit_flags); }, [](const R& r) { return double(r.stop_reason); },
      [](const R& r) { return double(r.late); }, [](const R& r) { return double(r.skipped_before); },
      [](const R& r) { return double(r.cycle); },
  };
  std::vector<RecordColumn> out;
  std::stringstream header(rt::telemetry_csv_header(axes));
  std::string name;
  std::size_t k = 0;
  while (std::getline(header, name, ',')) {
    if (k >= f.size()) throw std::logic_error("pkmcore: telemetry header has more columns than the bindings know");
    out.push_back({name, f[k++]});
  }
  if (k != f.size()) throw std::logic_error("pkmcore: telemetry header has fewer columns than the bindings know");
  return out;
}

py::array_t<double> vec3(const Vec3<double>& v) { return to_array({v[0], v[1], v[2]}); }

py::dict run(const std::string& run_file, std::optional<double> duration, std::optional<std::string> plant) {
  std::vector<rt::CycleRecord> records;
  runs::RunConfig cfg;
  rt::SessionResult session;
  rt::TrackingSummary summary;
  bool is_delta = false;
  runs::RunOptions options;
  if (plant) {
    if (*plant == "ida") {
      options.plant = runs::PlantChoice::kIda;
    } else if (*plant == "ode") {
      options.plant = runs::PlantChoice::kOde;
    } else {
      throw py::value_error("run: plant must be None (the run file's), 'ida' or 'ode', got '" + *plant + "'");
    }
  }
  {
    py::gil_scoped_release release;
    cfg = runs::load_run_config(run_file, robot_directories());
    if (duration) {
      if (const std::string why = runs::run_length_problem(*duration, cfg.rate_hz); !why.empty()) {
        throw py::value_error("run: duration: " + why);
      }
      cfg.duration_s = *duration;
    }
    is_delta = cfg.robot.mechanism == io::Mechanism::kLinearDelta3;
    // As `pkm run`: a delta always runs on the run file's delta plant.
    if (is_delta) options.plant = runs::PlantChoice::kFromRunFile;
    if (is_delta) summary = rt::TrackingSummary(Vec3<double>::Constant(1e-5), 0.02);
    const std::unique_ptr<runs::AssembledRun> assembled = runs::assemble_run(cfg, options);
    const double expected = cfg.duration_s * cfg.rate_hz + 2;
    if (expected > 0 && expected < 1e8) records.reserve(static_cast<std::size_t>(expected));
    const runs::RunOutcome outcome = runs::execute_run(*assembled, [&](const rt::CycleRecord& r) {
      summary.add(r);
      records.push_back(r);
    });
    session = outcome.session;
  }
  const rt::AxisNames axes = is_delta ? rt::delta_axis_names() : rt::prs3_axis_names();
  py::dict columns;
  for (const RecordColumn& c : record_columns(axes)) {
    py::array_t<double> a(static_cast<py::ssize_t>(records.size()));
    double* o = a.mutable_data();
    for (std::size_t r = 0; r < records.size(); ++r) o[r] = c.value(records[r]);
    columns[py::str(c.name)] = a;
  }
  py::list stop_names;
  for (std::uint16_t b = 1; b != 0 && b <= rt::kStopHighestBit; b = static_cast<std::uint16_t>(b << 1)) {
    if (session.stop_reason & b) stop_names.append(std::string(rt::stop_reason_name(b)));
  }
  // An axis still outside its band at the end has no settling time: NaN, and settled False
  // (`pkm run` prints "not settled"; rt::TrackingSummary::settled()).
  Vec3<double> settling_s = summary.settling_time();
  py::list settled;
  for (int i = 0; i < 3; ++i) {
    const bool done = summary.settled()[static_cast<std::size_t>(i)];
    settled.append(done);
    if (!done) settling_s[i] = std::numeric_limits<double>::quiet_NaN();
  }
  py::dict s("run"_a = cfg.name, "robot"_a = cfg.robot.name,
             "controller"_a = std::string(rt::to_string(cfg.loop.controller)), "axes"_a = axis_names(cfg.robot.mechanism),
             "cycles"_a = session.cycles, "rate_hz"_a = cfg.rate_hz, "duration_s"_a = cfg.duration_s,
             "from_truth"_a = summary.from_truth(), "rms"_a = vec3(summary.rms()),
             "max_abs"_a = vec3(summary.max_abs()), "initial_error"_a = vec3(summary.initial_error()),
             "settling_time_s"_a = vec3(settling_s), "settled"_a = settled, "band"_a = vec3(summary.band()),
             "peak_force_N"_a = summary.peak_force(), "peak_torque_Nm"_a = summary.peak_torque(),
             "stop_reason"_a = session.stop_reason, "stop_reasons"_a = stop_names,
             "stop_time_s"_a = session.stop_time_s, "plant_fault"_a = session.plant_fault,
             "ring_drops"_a = session.ring_drops);
  return py::dict("records"_a = columns, "summary"_a = s);
}

}  // namespace

}  // namespace pkm::python

PYBIND11_MODULE(pkmcore, m) {
  using namespace pkm::python;
  m.doc() =
      "pkmcore: kinematics, dynamics, forward simulation, closed-loop runs and identification of "
      "parallel kinematic machines (3-PRS and linear delta). NumPy in and out; results equal the C++ "
      "library and the `pkm` command line bit for bit. See docs/python.md.";
  m.attr("__version__") = PKM_VERSION;

  g_error = add_exception(m, "Error", PyExc_RuntimeError, "Base class of the errors pkmcore raises from the library.");
  g_robot_file_error = add_exception(m, "RobotFileError", g_error, "A malformed, inconsistent or missing robot file.");
  g_csv_error = add_exception(m, "CsvError", g_error, "A missing column or malformed table.");
  g_run_config_error = add_exception(m, "RunConfigError", g_error, "A malformed or inconsistent run file.");
  g_run_setup_error = add_exception(m, "RunSetupError", g_error,
                                    "A run that cannot be assembled (reference out of the workspace, ...).");
  py::register_exception_translator(&translate_exceptions);

  py::class_<Table>(m, "Table",
                    "Rows of a batch result. Each column is a 1-D float64 array, as attribute or item "
                    "(t.h1, t['h1']); groups of three columns are (N, 3) arrays (t.h, t.theta, t.q, and "
                    "t.force, t.torque for inverse dynamics); reachable is a bool array; reason lists "
                    "why each row failed ('' where it was solved).")
      .def("__len__", &Table::rows)
      .def_property_readonly("columns", &Table::columns, "dict column name -> 1-D float64 array, in the CLI's order")
      .def_property_readonly("names", &Table::names, "column names, in the CLI's order")
      .def_property_readonly("reason", &Table::reasons, "per row: why it was not solved, '' where it was")
      .def("__getitem__", &Table::get)
      .def("__contains__", &Table::has)
      .def("__getattr__",
           [](const Table& t, const std::string& name) -> py::object {
             if (!t.has(name)) {
               throw py::attribute_error("pkmcore.Table has no column or group '" + name + "'");
             }
             return t.get(name);
           })
      .def("__dir__", &Table::attributes)
      .def("stack", &Table::stack, "names"_a, "the named columns as an (N, len(names)) array")
      .def_property_readonly("summary", &Table::summary,
                             "dict of what is not per row (simulate, excitation); {} for the batch tables")
      .def("__repr__", [](const Table& t) {
        std::string s = "<pkmcore.Table " + std::to_string(t.rows()) + " rows: ";
        for (std::size_t k = 0; k < t.names().size(); ++k) s += (k ? "," : "") + t.names()[k];
        return s + ">";
      });

  py::class_<Result>(m, "Result",
                     "Values of a result that are not rows of a table (dynamics terms, identification): by "
                     "attribute or item (r.M, r['M']); keys() lists them.")
      .def("keys", &Result::keys)
      .def("__getitem__", &Result::get)
      .def("__contains__", &Result::has)
      .def("__getattr__",
           [](const Result& r, const std::string& name) -> py::object {
             if (!r.has(name)) throw py::attribute_error("pkmcore.Result has no '" + name + "'");
             return r.get(name);
           })
      .def("__dir__", [](const Result& r) { return r.keys(); })
      .def("as_dict", [](const Result& r) { return py::dict(r.values()); }, "a copy of the values as a dict")
      .def("__repr__", [](const Result& r) {
        std::string s = "<pkmcore.Result " + r.kind() + ": ";
        bool first = true;
        for (auto item : r.values()) {
          s += (first ? "" : ", ") + py::str(item.first).cast<std::string>();
          first = false;
        }
        return s + ">";
      });

  py::class_<Robot> robot(m, "Robot", "A robot loaded from a robot file (docs/robot-format.md). Immutable.");
  robot.def_property_readonly("name", [](const Robot& r) { return r.description().name; })
      .def_property_readonly("mechanism", [](const Robot& r) { return mechanism_name(r.description().mechanism); },
                             "'prs3' or 'linear_delta3'")
      .def_property_readonly("source_path", [](const Robot& r) { return r.description().source_path; })
      .def_property_readonly("urdf_path", [](const Robot& r) { return r.description().urdf_path; })
      .def_property_readonly("axes", [](const Robot& r) { return axis_names(r.description().mechanism); },
                             "task coordinates: ('z', 'alpha', 'beta') or ('x', 'y', 'z')")
      .def_property_readonly("stroke", [](const Robot& r) {
        return py::make_tuple(r.limits().slider_min_m, r.limits().slider_max_m);
      }, "(slider_min, slider_max) in m (±inf when the file gives none)")
      .def_property_readonly("home_height", [](const Robot& r) { return pkm::io::home_height_m(r.description()); },
                             "platform z (m) when level, centred and the sliders at mid-stroke (0 for an infinite stroke)")
      .def("inverse_kinematics", &Robot::inverse_kinematics, "q"_a,
           "Inverse kinematics of each row of q: (N, 3) of (z, alpha, beta) [m, rad] for a 3-PRS, "
           "(x, y, z) [m] for a delta. Returns a Table: h (N, 3) slider heights [m], theta (N, 3) rod "
           "angles [rad], for a 3-PRS the parasitic x, y, gamma; reachable (N,) bool, reason. "
           "As `pkm ik`.")
      .def("forward_kinematics", &Robot::forward_kinematics, "h"_a, py::kw_only(), "guess"_a = py::none(),
           "Forward kinematics of each row of h (N, 3) [m]. Returns a Table with q (N, 3), reachable, "
           "reason, for a 3-PRS x, y, gamma and iterations, for a delta theta. A 3-PRS row starts from "
           "the previous row's solution; the first one, and any after a failure, from guess = "
           "(z [m], alpha [rad], beta [rad]) when given, else from the cold start (level platform at the "
           "mean slider height): the start picks the assembly (docs/kinematics.md §6). As `pkm fk "
           "[--guess]`.")
      .def("jacobian", &Robot::jacobian, "q"_a,
           "Actuation Jacobian of each row: dh/dq (3-PRS, q = z, alpha, beta) or dh/dp (delta). Returns "
           "(J (N, 3, 3), ok (N,) bool, status list of str); J is NaN where ok is False.")
      .def("inverse_dynamics", &Robot::inverse_dynamics, "q"_a, "qd"_a, "qdd"_a, py::kw_only(), "friction"_a = true,
           "payload_mass"_a = py::none(), "max_iterations"_a = 30, "tolerance"_a = 1e-10,
           "Inverse dynamics with joint reactions and friction (3-PRS) of each row of q, qd, qdd "
           "(N, 3 each). Returns a Table: force (N, 3) drive forces [N], torque (N, 3) motor torques "
           "[N m], the reactions P1..3, R1..3, S1..3, MP1..3, MR1..3, the friction terms fricP1..3, "
           "fricR1..3, fricS1..3, friction_iterations, friction_converged, reachable, reason. As `pkm id`.")
      .def("workspace", &Robot::workspace, py::kw_only(), "z"_a = py::none(), "first"_a = py::none(),
           "second"_a = py::none(),
           "Workspace map at height z (default home_height) over the grid first x second, each "
           "(start, stop, count): (alpha, beta) [rad] for a 3-PRS, (x, y) [m] for a delta (default "
           "±45 deg / ±l/2, 91 x 91). Returns a Table (z, alpha|x, beta|y, reachable, reason code, "
           "rcond, h1..h3); Table.reason names the code. As `pkm workspace`.")
      .def("ici", &Robot::ici, py::kw_only(), "alpha"_a, "beta"_a, "z"_a,
           "Inertia-coupling indices (3-PRS) over the grid alpha x beta x z, each (start, stop, count). "
           "Returns a Table (alpha, beta, z, ici1..3, reachable). As `pkm ici`.")
      .def("save", &save_robot, "path"_a, "comment"_a = "",
           "Writes this 3-PRS as a robot file (YAML, 17 digits; docs/robot-format.md), e.g. an identified one; "
           "the file is loaded back before it replaces path (raises RobotFileError when it does not load).")
      .def("__repr__", [](const Robot& r) {
        return "<pkmcore.Robot " + r.description().name + " (" + mechanism_name(r.description().mechanism) + ")>";
      });
  add_dynamics(m, robot);
  add_simulation(m, robot);
#ifdef PKM_PYTHON_IDENT
  add_identification(m, robot);
#endif

  m.def("load_robot", &load_robot, "path_or_name"_a,
        "Loads a robot file (YAML, docs/robot-format.md). A name without '/' that is not a file "
        "('huang2025') is looked up in the shipped config/robots. Raises pkmcore.RobotFileError.");
  m.def("robot_directories", &robot_directories, "Where load_robot looks up robot names.");
  m.def("run", &run, "run_file"_a, py::kw_only(), "duration"_a = py::none(), "plant"_a = py::none(),
        "A lock-step closed-loop run from a run file (config/runs/*.yaml) on the simulated plant, as "
        "`pkm run --lockstep`. duration overrides the run file's (s); plant 'ida' or 'ode' overrides a "
        "3-PRS run file's plant.method. Returns {'records': dict of 1-D arrays with the columns of "
        "`pkm run --out`, 'summary': dict (cycles, rms, max_abs, settling_time_s (NaN: not settled), settled, peak_force_N, "
        "stop_reasons, ...)}. The GIL is released while it runs.");
}
