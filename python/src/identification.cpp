/// \file identification.cpp
/// pkmcore.Robot's identification of inertial, friction and drive-gain
/// parameters (ident::identify: linear IDIM-WLS, then Ceres on the full model;
/// docs/identification.md) from arrays or from motion logs as `pkm identify
/// --log` reads them, and excitation trajectories as `pkm excite`
/// (ident::optimise_excitation, ident::sample_trajectory). docs/python.md
/// "Identification". The GIL is released while the library computes; a log
/// that does not excite the robot raises pkmcore.NotExcitingError.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "pkm/ident/base_parameters.hpp"
#include "pkm/ident/excitation.hpp"
#include "pkm/ident/identify.hpp"
#include "pkm/ident/motion_data.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::python {

using namespace pybind11::literals;

namespace {

PyObject* g_not_exciting_error = nullptr;

void translate_not_exciting(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const ident::NotExcitingError& e) {
    PyErr_SetString(g_not_exciting_error, e.what());
  }
}

/// The options of `pkm identify` (and the library's) a call gives.
struct IdentifyArguments {
  std::string friction{"load"};
  std::string smoothing_velocity{"data"};
  bool huber{false};
  bool nonlinear{true};
  bool drive_gain{true};
  int max_iterations{60};
  int threads{2};
  bool covariance{true};
  double max_condition_number{1e8};

  ident::IdentificationOptions options() const {
    ident::IdentificationOptions o;
    o.friction = ident::parse_friction_model(friction);  // std::invalid_argument → ValueError
    if (smoothing_velocity == "data") {
      o.smoothing_velocity = ident::SmoothingVelocitySource::kFromData;
    } else if (smoothing_velocity == "file") {
      o.smoothing_velocity = ident::SmoothingVelocitySource::kFromRobotFile;
    } else {
      throw py::value_error("identify: smoothing_velocity must be 'data' or 'file', got '" + smoothing_velocity + "'");
    }
    if (max_iterations < 0) throw py::value_error("identify: max_iterations must be >= 0");
    if (threads < 1) throw py::value_error("identify: threads must be >= 1");
    o.huber = huber;
    o.nonlinear = nonlinear;
    o.identify_drive_gain = drive_gain;
    o.max_iterations = max_iterations;
    o.num_threads = threads;
    o.covariance = covariance;
    o.max_condition_number = max_condition_number;
    return o;
  }
};

py::dict estimate_dict(const ident::ParameterEstimate& e) {
  return py::dict("name"_a = e.name, "initial"_a = e.initial, "stage1"_a = e.stage1, "value"_a = e.value,
                  "sigma"_a = e.sigma, "relative_sigma"_a = e.relative_sigma(), "identifiable"_a = e.identifiable);
}

Result identification_result(const Robot& robot, const ident::IdentificationResult& r) {
  io::RobotDescription identified = robot.description();
  identified.prs3 = r.parameters;
  identified.name = robot.description().name + "-identified";
  identified.source_path = "<identified from " + robot.description().source_path + ">";
  py::list estimates, base, friction;
  py::dict values, sigma;
  auto add = [&](const ident::ParameterEstimate& e, py::list& group) {
    group.append(estimate_dict(e));
    estimates.append(estimate_dict(e));
    values[py::str(e.name)] = e.value;
    sigma[py::str(e.name)] = e.sigma;
  };
  for (const auto& e : r.base_estimates) add(e, base);
  for (const auto& e : r.friction_estimates) add(e, friction);
  py::object efficiency = py::none();
  if (r.efficiency) {
    py::list unused;
    add(*r.efficiency, unused);
    efficiency = estimate_dict(*r.efficiency);
  }
  const Eigen::MatrixXd& C = r.base_covariance;
  py::array_t<double> cov({static_cast<py::ssize_t>(C.rows()), static_cast<py::ssize_t>(C.cols())});
  for (Eigen::Index i = 0; i < C.rows(); ++i)
    for (Eigen::Index k = 0; k < C.cols(); ++k) cov.mutable_at(i, k) = C(i, k);
  py::dict d("robot"_a = make_robot(std::move(identified)), "parameters"_a = values, "sigma"_a = sigma,
             "estimates"_a = estimates, "base"_a = base, "friction"_a = friction, "efficiency"_a = efficiency,
             "not_identifiable"_a = r.not_identifiable, "smoothing_velocity"_a = r.smoothing_velocity_m_s,
             "smoothing_velocity_resolved"_a = r.smoothing_velocity_resolved,
             "condition_number"_a = r.condition_number, "noise_sigma"_a = vec3_array(r.noise_sigma_N),
             "rms_residual"_a = vec3_array(r.rms_residual_N), "samples"_a = r.samples,
             "ceres_iterations"_a = r.ceres_iterations, "ceres_report"_a = r.ceres_report,
             "converged"_a = r.converged, "physically_consistent"_a = r.physically_consistent,
             "consistency_miss_sigma"_a = r.consistency_miss_sigma, "base_covariance"_a = cov,
             "stage1_seconds"_a = r.stage1_seconds, "stage2_seconds"_a = r.stage2_seconds,
             "covariance_seconds"_a = r.covariance_seconds, "total_seconds"_a = r.total_seconds);
  return Result("identification", d);
}

Result identify_arrays(const Robot& robot, const Array& q, const Array& qd, const Array& qdd,
                       const std::optional<Array>& force, const std::optional<Array>& torque,
                       const IdentifyArguments& args) {
  require_prs3(robot, "identify");
  if (force.has_value() == torque.has_value()) {
    throw py::value_error("identify: give exactly one of force (N, 3) [N] and torque (N, 3) [N m]");
  }
  const Array& measured = force ? *force : *torque;
  auto rows = same_length_rows("identify", {{&q, "q"}, {&qd, "qd"}, {&qdd, "qdd"}, {&measured, force ? "force" : "torque"}});
  const ident::IdentificationOptions options = args.options();
  ident::IdentificationResult r;
  {
    py::gil_scoped_release release;
    std::vector<ident::TaskSample> motion(rows[0].size());
    std::vector<Vec3<double>> m(rows[0].size());
    for (std::size_t k = 0; k < motion.size(); ++k) {
      motion[k] = {vec3_of(rows[0][k]), vec3_of(rows[1][k]), vec3_of(rows[2][k])};
      m[k] = vec3_of(rows[3][k]);
    }
    const std::vector<Vec3<double>> none;
    r = ident::identify(robot.description().prs3, motion, force ? m : none, force ? none : m, options);
  }
  return identification_result(robot, r);
}

Result identify_logs(const Robot& robot, const std::vector<std::string>& logs,
                     const std::optional<std::vector<double>>& payload_masses, double cutoff,
                     const IdentifyArguments& args) {
  require_prs3(robot, "identify_logs");
  if (logs.empty()) throw py::value_error("identify_logs: no logs");
  if (payload_masses && payload_masses->size() != logs.size()) {
    throw py::value_error("identify_logs: " + std::to_string(payload_masses->size()) + " payload masses for " +
                          std::to_string(logs.size()) + " logs (give one per log)");
  }
  if (payload_masses) {
    for (double m : *payload_masses) {
      if (!(std::isfinite(m) && m >= 0)) throw py::value_error("identify_logs: each payload mass must be finite and >= 0 kg");
    }
  }
  if (!(cutoff > 0)) throw py::value_error("identify_logs: cutoff must be > 0 Hz");
  const ident::IdentificationOptions options = args.options();
  const prs3::Parameters<double>& guess = robot.description().prs3;
  ident::IdentificationResult r;
  {
    py::gil_scoped_release release;
    // As `pkm identify --log`: each log's motion by forward kinematics, its
    // forces or torques as measured, its payload the file's or the one given.
    ident::FilterOptions filter;
    filter.cutoff_hz = cutoff;
    std::vector<ident::Experiment> experiments;
    for (std::size_t k = 0; k < logs.size(); ++k) {
      ident::MotionLog log = ident::read_motion_log(io::read_csv(logs[k]), guess, filter);
      ident::Experiment e;
      e.motion = ident::compute_task_motion(prs3::Model<double>(guess), log);
      e.force_N = std::move(log.F);
      e.tau_Nm = std::move(log.tau);
      e.payload = guess.payload;
      if (payload_masses) e.payload.mass_kg = (*payload_masses)[k];
      experiments.push_back(std::move(e));
    }
    r = ident::identify(guess, experiments, options);
  }
  return identification_result(robot, r);
}

Table excitation(const Robot& robot, double duration, double rate, double period, int harmonics, int iterations,
                 std::uint64_t seed) {
  require_prs3(robot, "excitation");
  if (!(std::isfinite(duration) && duration > 0)) throw py::value_error("excitation: duration must be > 0 s");
  if (!(std::isfinite(rate) && rate > 0)) throw py::value_error("excitation: rate must be > 0 Hz");
  if (duration * rate > 1e8) throw py::value_error("excitation: more than 1e8 rows (duration x rate)");
  if (!(std::isfinite(period) && period > 0)) throw py::value_error("excitation: period must be > 0 s");
  if (harmonics < 1 || harmonics > 20) throw py::value_error("excitation: harmonics must be in 1..20");
  if (iterations < 0) throw py::value_error("excitation: iterations must be >= 0");
  ident::ExcitationOptions o;
  o.period_s = period;
  o.harmonics = harmonics;
  o.iterations = iterations;
  o.seed = seed;
  io::TableResult sampled;
  ident::ExcitationResult er;
  {
    py::gil_scoped_release release;
    const prs3::Model<double> model(robot.description().prs3);
    const ident::BaseParameters base = ident::compute_base_parameters(model);
    er = ident::optimise_excitation(model, base, o);
    sampled.table = ident::sample_trajectory(model, er.trajectory, duration, rate);
  }
  std::map<std::string, std::vector<std::string>> groups = {
      {"q", {"z", "alpha", "beta"}}, {"qd", {"dz", "dalpha", "dbeta"}}, {"qdd", {"ddz", "ddalpha", "ddbeta"}},
      {"h", numbered("h")},          {"hd", numbered("dh")},            {"hdd", numbered("ddh")}};
  Table t(columns_of(sampled), std::move(groups));
  const auto& tr = er.trajectory;
  py::array_t<double> a({py::ssize_t{3}, static_cast<py::ssize_t>(tr.harmonics())});
  py::array_t<double> b({py::ssize_t{3}, static_cast<py::ssize_t>(tr.harmonics())});
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < tr.harmonics(); ++k) {
      a.mutable_at(i, k) = tr.a(i, k);
      b.mutable_at(i, k) = tr.b(i, k);
    }
  }
  t.set_summary(py::dict("condition_number"_a = er.condition_number, "in_workspace"_a = er.in_workspace,
                         "period_s"_a = tr.period_s, "harmonics"_a = tr.harmonics(), "q0"_a = vec3_array(tr.q0),
                         "a"_a = a, "b"_a = b, "force_max_N"_a = robot.description().prs3.limits.force_max_N));
  return t;
}

}  // namespace

void add_identification(py::module_& m, py::class_<Robot>& robot) {
  const std::string qualified = "pkmcore.NotExcitingError";
  g_not_exciting_error = PyErr_NewExceptionWithDoc(
      qualified.c_str(),
      "The log does not excite the robot enough for the parameters asked for (stage-1 regressor "
      "rank-deficient or its condition number above max_condition_number).",
      m.attr("Error").ptr(), nullptr);
  if (g_not_exciting_error == nullptr) throw py::error_already_set();
  m.add_object("NotExcitingError", py::handle(g_not_exciting_error));
  py::register_exception_translator(&translate_not_exciting);

  const char* options_doc =
      " Options as `pkm identify`: friction 'none' | 'viscous' | 'load' (default) | 'static'; "
      "smoothing_velocity 'data' (chosen by the stage-1 residual) | 'file'; huber (Huber loss); nonlinear "
      "(False: stage 1 only); drive_gain (identify the screw efficiency from torques); max_iterations, "
      "threads (Ceres), covariance, max_condition_number. Returns a Result: robot (a Robot with the "
      "identified parameters; robot.save(path) writes it), parameters (dict name -> value), sigma (dict "
      "name -> standard deviation), estimates / base / friction (lists of dicts name, initial, stage1, "
      "value, sigma, relative_sigma, identifiable), efficiency, not_identifiable, condition_number, "
      "noise_sigma, rms_residual (3,) [N], samples, converged, ceres_report, physically_consistent, "
      "base_covariance, ... Raises pkmcore.NotExcitingError for a log that does not excite the robot.";
  robot.def(
      "identify",
      [](const Robot& r, const Array& q, const Array& qd, const Array& qdd, const std::optional<Array>& force,
         const std::optional<Array>& torque, const std::string& friction, const std::string& smoothing_velocity,
         bool huber, bool nonlinear, bool drive_gain, int max_iterations, int threads, bool covariance,
         double max_condition_number) {
        return identify_arrays(r, q, qd, qdd, force, torque,
                               {friction, smoothing_velocity, huber, nonlinear, drive_gain, max_iterations, threads,
                                covariance, max_condition_number});
      },
      "q"_a, "qd"_a, "qdd"_a, py::kw_only(), "force"_a = py::none(), "torque"_a = py::none(), "friction"_a = "load",
      "smoothing_velocity"_a = "data", "huber"_a = false, "nonlinear"_a = true, "drive_gain"_a = true,
      "max_iterations"_a = 60, "threads"_a = 2, "covariance"_a = true, "max_condition_number"_a = 1e8,
      (std::string("Identifies the inertial (base) parameters and friction of a 3-PRS from a motion "
                   "(q, qd, qdd (N, 3) each) and the measured drive forces force (N, 3) [N] or motor torques "
                   "torque (N, 3) [N m]; the robot's payload is known. Stage 1 linear IDIM-WLS, stage 2 Ceres "
                   "(docs/identification.md).") +
       options_doc)
          .c_str());
  robot.def(
      "identify_logs",
      [](const Robot& r, const std::vector<std::string>& logs, const std::optional<std::vector<double>>& payload_masses,
         double cutoff, const std::string& friction, const std::string& smoothing_velocity, bool huber, bool nonlinear,
         bool drive_gain, int max_iterations, int threads, bool covariance, double max_condition_number) {
        return identify_logs(r, logs, payload_masses, cutoff,
                             {friction, smoothing_velocity, huber, nonlinear, drive_gain, max_iterations, threads,
                              covariance, max_condition_number});
      },
      "logs"_a, py::kw_only(), "payload_masses"_a = py::none(), "cutoff"_a = 20.0, "friction"_a = "load",
      "smoothing_velocity"_a = "data", "huber"_a = false, "nonlinear"_a = true, "drive_gain"_a = true,
      "max_iterations"_a = 60, "threads"_a = 2, "covariance"_a = true, "max_condition_number"_a = 1e8,
      (std::string("Identifies a 3-PRS from motion logs as `pkm identify --log`: logs a list of CSV paths "
                   "(t, h1..h3 or enc1..enc3, F1..F3 or tau1..tau3, optional dh, ddh; a `pkm run` log as is), "
                   "payload_masses one per log [kg] (default the file's payload), cutoff [Hz] of the "
                   "zero-phase Butterworth for derivatives the logs lack.") +
       options_doc)
          .c_str());
  robot.def("excitation", &excitation, "duration"_a, py::kw_only(), "rate"_a = 1000.0, "period"_a = 10.0,
            "harmonics"_a = 5, "iterations"_a = 400, "seed"_a = 1,
            "An optimised excitation trajectory for identification, as `pkm excite`: a Fourier series in "
            "(z, alpha, beta) around the central pose (Swevers 1997), coefficients optimised for the "
            "condition number of the column-scaled base regressor inside the workspace and |F| <= force_max, "
            "sampled over [0, duration] s at rate Hz. Returns a Table with the columns of `pkm excite` (t, z, "
            "alpha, beta, dz, ..., ddh3; groups q, qd, qdd, h, hd, hdd) and .summary (condition_number, "
            "in_workspace, period_s, harmonics, q0, a, b, force_max_N).");
}

}  // namespace pkm::python
