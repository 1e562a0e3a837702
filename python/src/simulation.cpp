/// \file simulation.cpp
/// pkmcore.Robot.simulate: open-loop forward dynamics of a 3-PRS, as
/// `pkm sim` (docs/forward-dynamics.md, docs/python.md "Forward
/// simulation"): sim::simulate_open_loop with IDA on the GGL DAE or RK4 on
/// the minimal ODE, slider forces constant or a time table
/// (sim/force_table.hpp, the interpolation `pkm sim --force-csv` uses), the
/// state every period. The options are set as `pkm sim` sets them (no encoder
/// noise, forces not clamped), so the rows equal `pkm sim --out` bit for bit.
/// The GIL is released while it integrates.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/sim/force_table.hpp"
#include "pkm/sim/open_loop.hpp"
#include "pkm/sim/status.hpp"

namespace pkm::python {

using namespace pybind11::literals;

namespace {

/// The columns of `pkm sim --out` (sim::open_loop_columns), then the task rates and the velocity-level residual.
std::vector<std::string> simulation_columns() {
  std::vector<std::string> names = sim::open_loop_columns();
  names.insert(names.end(), {"dz", "dalpha", "dbeta", "velocity_residual"});
  return names;
}

Vec3<double> three(const Array& a, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != 3) {
    throw py::value_error(std::string("simulate: ") + what + ": expected 3 values");
  }
  return {a.data()[0], a.data()[1], a.data()[2]};
}

Table simulate(const Robot& robot, double duration, const std::optional<Array>& force,
               const std::optional<Array>& force_times, const std::optional<Array>& start,
               const std::optional<Array>& start_rates, const std::string& method, double rtol, int substeps,
               bool friction, double added_mass, std::optional<double> gravity, double dt) {
  require_prs3(robot, "simulate");
  if (method != "ida" && method != "ode") {
    throw py::value_error("simulate: method must be 'ida' (GGL DAE, SUNDIALS IDA) or 'ode' (RK4), got '" + method + "'");
  }
  if (!(std::isfinite(duration) && duration > 0)) throw py::value_error("simulate: duration must be > 0 s");
  if (!(std::isfinite(dt) && dt > 0)) throw py::value_error("simulate: dt must be > 0 s");
  if (duration / dt > 1e8) throw py::value_error("simulate: more than 1e8 periods (duration / dt)");
  if (!(rtol > 0)) throw py::value_error("simulate: rtol must be > 0");
  if (substeps < 1) throw py::value_error("simulate: substeps must be >= 1");
  if (!(std::isfinite(added_mass) && added_mass >= 0)) throw py::value_error("simulate: added_mass must be >= 0 kg");
  prs3::Parameters<double> p = robot.description().prs3;
  if (gravity) {
    if (!std::isfinite(*gravity) || std::abs(*gravity) > 1000) {
      throw py::value_error("simulate: gravity must be a finite magnitude within ±1000 m/s²");
    }
    p.gravity_W = Vec3<double>(0, 0, -*gravity);
  }

  sim::ForceFunction force_fn;
  if (force_times) {
    if (!force) throw py::value_error("simulate: force_times needs force, an (M, 3) array of the forces at those times");
    if (force_times->ndim() != 1) throw py::value_error("simulate: force_times must be a 1-D array of times (s)");
    const auto rows = rows_of(*force, 3, "simulate: force");
    auto table = std::make_shared<sim::ForceTable>();
    table->t_s.assign(force_times->data(), force_times->data() + force_times->shape(0));
    for (const auto& r : rows) table->force_N.push_back(vec3_of(r));
    if (const std::string why = sim::force_table_problem(*table); !why.empty()) {
      throw py::value_error("simulate: force table (force_times, force): " + why);
    }
    force_fn = [table](double t) { return sim::interpolate_force(*table, t); };
  } else {
    Vec3<double> F = Vec3<double>::Zero();
    if (force) F = three(*force, "force (constant; for a table give force_times too)");
    if (!F.allFinite()) throw py::value_error("simulate: force is not finite");
    force_fn = [F](double) { return F; };
  }

  sim::OpenLoopOptions opt;
  opt.duration_s = duration;
  opt.dt_s = dt;
  opt.start_q = start ? three(*start, "start") : Vec3<double>(io::home_height_m(robot.description()), 0, 0);
  opt.start_qd = start_rates ? three(*start_rates, "start_rates") : Vec3<double>::Zero();
  opt.plant.method = method == "ode" ? sim::Method::kOde : sim::Method::kIda;
  opt.plant.ida.rtol = rtol;
  opt.plant.ode.substeps = substeps;
  opt.plant.friction = friction;
  opt.plant.payload_kg = added_mass;
  opt.plant.encoder_noise = false;
  opt.plant.clamp_force = false;  // open loop: the forces as given (as `pkm sim`)

  const std::vector<std::string> names = simulation_columns();
  Columns c;
  c.names = names;
  c.values.assign(names.size(), {});
  sim::OpenLoopSummary sum;
  {
    py::gil_scoped_release release;
    const std::size_t expected = static_cast<std::size_t>(duration / dt) + 2;
    for (auto& v : c.values) v.reserve(expected);
    sum = sim::simulate_open_loop(p, opt, force_fn, [&c](const sim::MechanismState& s, double work) {
      const auto row = sim::open_loop_row(s, work);
      for (std::size_t k = 0; k < row.size(); ++k) c.values[k].push_back(row[k]);
      const double rates[] = {s.qd[0], s.qd[1], s.qd[2], s.velocity_residual_m_s};
      for (std::size_t k = 0; k < std::size(rates); ++k) c.values[row.size() + k].push_back(rates[k]);
    });
  }
  c.rows = c.values[0].size();
  c.reasons.assign(c.rows, std::string());
  std::map<std::string, std::vector<std::string>> groups = {
      {"q", {"z", "alpha", "beta"}}, {"qd", {"dz", "dalpha", "dbeta"}}, {"h", numbered("h")},
      {"hd", numbered("dh")}};
  Table t(std::move(c), std::move(groups));
  const bool ida = opt.plant.method == sim::Method::kIda;
  py::dict s(
      "robot"_a = robot.description().name, "method"_a = method, "status"_a = std::string(sim::to_string(sum.status)),
      "ok"_a = sim::is_usable(sum.status), "periods"_a = sum.periods, "t_end_s"_a = sum.t_end_s,
      "integrator_steps"_a = sum.integrator_steps,
      "max_constraint_residual_m"_a = sum.max_constraint_residual_m,
      "max_velocity_residual_m_s"_a = sum.max_velocity_residual_m_s, "conservative"_a = sum.conservative,
      "end_stop_contact"_a = sum.end_stop_contact, "energy_start_J"_a = sum.energy_start_J,
      "max_energy_drift_J"_a = sum.max_energy_drift_J, "max_kinetic_J"_a = sum.max_kinetic_J,
      "energy_drift_relative"_a = sum.energy_drift_relative, "wall_time_s"_a = sum.wall_time_s,
      "real_time_factor"_a = sum.real_time_factor);
  if (ida) {
    s["ida"] = py::dict("steps"_a = sum.ida.steps, "residual_evaluations"_a = sum.ida.residual_evaluations,
                        "jacobian_evaluations"_a = sum.ida.jacobian_evaluations,
                        "nonlinear_iterations"_a = sum.ida.nonlinear_iterations,
                        "error_test_failures"_a = sum.ida.error_test_failures,
                        "convergence_failures"_a = sum.ida.convergence_failures,
                        "root_events"_a = sum.ida.root_events);
  }
  t.set_summary(std::move(s));
  return t;
}

}  // namespace

void add_simulation(py::module_& /*m*/, py::class_<Robot>& robot) {
  robot.def("simulate", &simulate, "duration"_a, py::kw_only(), "force"_a = py::none(), "force_times"_a = py::none(),
            "start"_a = py::none(), "start_rates"_a = py::none(), "method"_a = "ida", "rtol"_a = 1e-10,
            "substeps"_a = 1, "friction"_a = false, "added_mass"_a = 0.0, "gravity"_a = py::none(),
            "dt"_a = 1e-3,
            "Open-loop forward dynamics of a 3-PRS for duration s, as `pkm sim`: method 'ida' (GGL index-2 "
            "DAE, SUNDIALS IDA, relative tolerance rtol) or 'ode' (RK4 on the minimal ODE, substeps per dt). "
            "force: slider forces [N, along +Z], (3,) constant (default zero), or (M, 3) at the times "
            "force_times (M,) [s], interpolated linearly and held at the ends (`pkm sim --force-csv`); the "
            "forces act as a function of time inside the integrator. start (z, alpha, beta) [m, rad], default "
            "(home_height, 0, 0); start_rates default 0; friction: the robot file's slider friction; "
            "added_mass [kg] at the platform centre (`pkm sim --payload`); gravity [m/s^2] along -Z overrides "
            "the file's. Returns a Table, a row every dt: the columns of `pkm sim --out` (t, z, alpha, beta, x, "
            "y, gamma, h1..3, dh1..3, constraint_residual, kinetic_energy, potential_energy, work), then dz, "
            "dalpha, dbeta, velocity_residual; groups q, qd, h, hd; .summary (status, ok, periods, "
            "max_energy_drift_J, ...). A failure stops the run (summary['ok'] False, rows up to it), "
            "no exception. The GIL is released while it integrates.");
}

}  // namespace pkm::python
